//! Output names and formats as users expect them: the format follows `-o`'s extension (a
//! `--format` that contradicts it is refused), templates fill `{model}`, `{view}` and
//! `{frame}` / `{frame:0N}` and refuse anything else, missing folders are made, and two
//! images that would get one name are refused before anything renders.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// What an image is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImageFormat {
    /// 8-bit sRGB PNG (straight alpha).
    Png,
    /// 8-bit sRGB JPEG (quality 92; no alpha).
    Jpeg,
    /// Linear HDR OpenEXR, before tone mapping (see `--exr-precision`, `--exr-compression`).
    Exr,
}

impl ImageFormat {
    fn of_extension(extension: &str) -> Option<Self> {
        match extension.to_ascii_lowercase().as_str() {
            "png" => Some(Self::Png),
            "jpg" | "jpeg" => Some(Self::Jpeg),
            "exr" => Some(Self::Exr),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Jpeg => "jpeg",
            Self::Exr => "exr",
        }
    }
}

/// The format `output` is written in: its extension's, which a `--format` must agree with.
/// `-` (stdout), a character device and a FIFO are PNG unless `--format` says otherwise; a
/// name without an extension needs `--format`.
pub fn format_of(output: &str, flag: Option<ImageFormat>) -> Result<ImageFormat> {
    if output == "-" {
        return Ok(flag.unwrap_or(ImageFormat::Png));
    }
    let extension = Path::new(output).extension().and_then(|e| e.to_str());
    match (extension.and_then(ImageFormat::of_extension), flag) {
        (Some(by_name), Some(asked)) if by_name != asked => bail!(
            "-o {output} names a .{} file but --format says {}: drop --format (the extension decides) or rename the output",
            extension.unwrap_or_default(),
            asked.name()
        ),
        (Some(by_name), _) => Ok(by_name),
        // No extension: a name the format cannot come from, so --format says it; a device or
        // FIFO (`/dev/null`, a pipe to an encoder) takes PNG, as stdout does.
        (None, Some(asked)) if extension.is_none() => Ok(asked),
        (None, None) if extension.is_none() && is_stream(Path::new(output)) => Ok(ImageFormat::Png),
        (None, _) => bail!(
            "-o {output}: {}; name it .png, .jpg/.jpeg or .exr (the extension decides the format)",
            match extension {
                Some(e) => format!("`.{e}` is not a format lightshow writes"),
                None => "the name has no extension".to_string(),
            }
        ),
    }
}

/// Whether `path` is a character device or a FIFO (followed through links).
fn is_stream(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device() || m.file_type().is_fifo())
}

/// One piece of a template: literal text or a placeholder.
enum Piece<'a> {
    Text(&'a str),
    Model,
    View,
    /// `{frame}` (width 0) or `{frame:0N}`.
    Frame(usize),
}

/// Parses an output template; anything in braces but `{model}`, `{view}`, `{frame}` and
/// `{frame:0N}` is refused, saying what is allowed.
fn pieces(template: &str) -> Result<Vec<Piece<'_>>> {
    let mut out = Vec::new();
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push(Piece::Text(&rest[..open]));
        let close = rest[open..]
            .find('}')
            .with_context(|| format!("-o {template}: a `{{` without its `}}`"))?;
        let name = &rest[open + 1..open + close];
        out.push(match name {
            "model" => Piece::Model,
            "view" => Piece::View,
            "frame" => Piece::Frame(0),
            _ => match name.strip_prefix("frame:") {
                Some(spec) if spec.starts_with('0') && spec.len() > 1 => {
                    let width: usize = spec[1..]
                        .parse()
                        .ok()
                        .filter(|w| (1..=12).contains(w))
                        .with_context(|| format!("-o {template}: `{{{name}}}`: the width must be 1 to 12"))?;
                    Piece::Frame(width)
                }
                Some(spec) => bail!(
                    "-o {template}: `{{{name}}}` would pad with spaces; write `{{frame:0{spec}}}` for zeros \
                     (file names sort by them)"
                ),
                None => bail!(
                    "-o {template}: `{{{name}}}` is not a placeholder; the placeholders are {{model}}, {{view}}, \
                     {{frame}} and {{frame:04}}"
                ),
            },
        });
        rest = &rest[open + close + 1..];
    }
    if rest.contains('}') {
        bail!("-o {template}: a `}}` without its `{{`");
    }
    out.push(Piece::Text(rest));
    Ok(out)
}

/// Checks a template without filling it.
pub fn check_template(template: &str) -> Result<()> {
    pieces(template).map(|_| ())
}

/// Fills `template` for one image.
pub fn expand(template: &str, model: &str, view: usize, frame: i64) -> Result<String> {
    let mut out = String::new();
    for piece in pieces(template)? {
        match piece {
            Piece::Text(t) => out.push_str(t),
            Piece::Model => out.push_str(model),
            Piece::View => out.push_str(&view.to_string()),
            Piece::Frame(width) => out.push_str(&format!("{frame:0width$}")),
        }
    }
    Ok(out)
}

/// Refuses a plan in which two images get one name, naming both (`what` describes image
/// `i`, e.g. "view 2, frame 7").
pub fn refuse_collisions(outputs: &[PathBuf], what: impl Fn(usize) -> String, template: &str) -> Result<()> {
    let mut seen: HashMap<&Path, usize> = HashMap::new();
    for (i, path) in outputs.iter().enumerate() {
        if let Some(&first) = seen.get(path.as_path()) {
            bail!(
                "-o {template}: {} and {} would both be written to {}: put {{view}} and/or {{frame:04}} \
                 (or {{model}} for several inputs) in the name",
                what(first),
                what(i),
                path.display()
            );
        }
        seen.insert(path, i);
    }
    Ok(())
}

/// Makes `output`'s folder when it is missing, and fails before any GPU work when the file
/// cannot possibly be written there.
pub fn prepare_folder(output: &Path) -> Result<()> {
    let dir = lightshow::files::folder_of(output);
    if !dir.exists() {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot write {}: cannot make {}", output.display(), dir.display()))?;
    }
    super::check_output_dir(output)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_follow_the_extension() {
        assert_eq!(format_of("a.png", None).unwrap(), ImageFormat::Png);
        assert_eq!(format_of("a.JPG", None).unwrap(), ImageFormat::Jpeg);
        assert_eq!(format_of("dir/a.jpeg", None).unwrap(), ImageFormat::Jpeg);
        assert_eq!(
            format_of("a.exr", Some(ImageFormat::Exr)).unwrap(),
            ImageFormat::Exr
        );
        assert_eq!(format_of("-", None).unwrap(), ImageFormat::Png);
        let e = format_of("box.png", Some(ImageFormat::Exr))
            .unwrap_err()
            .to_string();
        assert!(e.contains("--format says exr"), "{e}");
        for name in ["x", "x.tiff", "out/{frame:04}"] {
            let e = format_of(name, None).unwrap_err().to_string();
            assert!(e.contains(".png, .jpg/.jpeg or .exr"), "{name}: {e}");
        }
        // A name with no extension takes --format; a device takes PNG; an unknown extension
        // is never overridden.
        assert_eq!(
            format_of("x", Some(ImageFormat::Jpeg)).unwrap(),
            ImageFormat::Jpeg
        );
        assert_eq!(format_of("/dev/null", None).unwrap(), ImageFormat::Png);
        assert!(format_of("x.tiff", Some(ImageFormat::Png)).is_err());
    }

    #[test]
    fn templates_fill_known_placeholders_and_refuse_others() {
        assert_eq!(
            expand("out/{model}_{view}_{frame:04}.png", "Box", 2, 7).unwrap(),
            "out/Box_2_0007.png"
        );
        assert_eq!(expand("{frame}.exr", "m", 0, 12).unwrap(), "12.exr");
        assert_eq!(expand("{frame:03}.png", "m", 0, -4).unwrap(), "-04.png");
        for (template, says) in [
            ("{foo}.png", "`{foo}` is not a placeholder"),
            ("{frame:3}.png", "write `{frame:03}`"),
            ("{frame:0x}.png", "width must be 1 to 12"),
            ("{frame:099}.png", "width must be 1 to 12"),
            ("{view.png", "without its `}`"),
            ("view}.png", "without its `{`"),
        ] {
            let e = expand(template, "m", 0, 0).unwrap_err().to_string();
            assert!(e.contains(says), "{template}: {e}");
        }
    }

    #[test]
    fn collisions_name_both_images() {
        let paths = vec![
            PathBuf::from("a.png"),
            PathBuf::from("b.png"),
            PathBuf::from("a.png"),
        ];
        let e = refuse_collisions(&paths, |i| format!("view {i}"), "x.png")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("view 0 and view 2 would both be written to a.png"),
            "{e}"
        );
        assert!(refuse_collisions(&paths[..2], |i| format!("view {i}"), "x.png").is_ok());
    }
}
