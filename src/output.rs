//! Writing images to disk atomically: a reader never sees a half-written file, and a failed
//! write leaves nothing behind.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use image::RgbaImage;

use crate::error::{Error, Result};

/// Encodes `image` as PNG into a temporary file beside `path`, then renames it over `path`.
pub fn write_png_atomic(path: &Path, image: &RgbaImage) -> Result<()> {
    write_atomic(path, image::ImageFormat::Png, |writer, format| {
        image.write_to(writer, format)
    })
}

/// Writes linear RGBA as OpenEXR (32-bit float channels, uncompressed scanlines as the image
/// crate's encoder writes them) atomically, as [`write_png_atomic`] does.
pub fn write_exr_atomic(path: &Path, image: &image::Rgba32FImage) -> Result<()> {
    write_atomic(path, image::ImageFormat::OpenExr, |writer, format| {
        image.write_to(writer, format)
    })
}

/// Encodes into a temporary file beside `path` (a hidden name with the process id), syncs it
/// and renames it over `path`; on any failure the temporary is removed.
fn write_atomic(
    path: &Path,
    format: image::ImageFormat,
    encode: impl FnOnce(&mut BufWriter<File>, image::ImageFormat) -> image::ImageResult<()>,
) -> Result<()> {
    let io_error = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let file_name = path.file_name().ok_or_else(|| {
        io_error(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the output path names no file",
        ))
    })?;
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let temp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    remove_stale_temporaries(&dir, &file_name.to_string_lossy());
    let result = (|| {
        let file = File::create(&temp).map_err(io_error)?;
        let mut writer = BufWriter::new(file);
        encode(&mut writer, format).map_err(|source| Error::Image {
            path: path.to_path_buf(),
            source,
        })?;
        let file = writer.into_inner().map_err(|e| io_error(e.into_error()))?;
        file.sync_all().map_err(io_error)?;
        std::fs::rename(&temp, path).map_err(io_error)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// Removes temporaries a killed writer of `name` left in `dir` (`.NAME.PID.tmp` whose
/// process no longer runs; where `/proc` is missing, liveness cannot be told and nothing is
/// removed).
fn remove_stale_temporaries(dir: &Path, name: &str) {
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return;
    }
    let prefix = format!(".{name}.");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name();
        let file = file.to_string_lossy();
        let Some(pid) = file
            .strip_prefix(&prefix)
            .and_then(|rest| rest.strip_suffix(".tmp"))
        else {
            continue;
        };
        if pid.parse::<u32>().is_ok() && pid != std::process::id().to_string() && !proc.join(pid).exists() {
            log::info!(
                "removing {}, left by a writer that was killed",
                entry.path().display()
            );
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Reads a PNG (or any format `image` decodes) as RGBA8.
pub fn read_png(path: &Path) -> Result<RgbaImage> {
    image::open(path)
        .map(|i| i.to_rgba8())
        .map_err(|source| Error::Image {
            path: path.to_path_buf(),
            source,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lightshow-output-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn writes_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let path = dir.join("out.png");
        let image = RgbaImage::from_pixel(3, 2, image::Rgba([1, 2, 3, 4]));
        write_png_atomic(&path, &image).unwrap();
        assert_eq!(read_png(&path).unwrap(), image);
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.png")]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_killed_writers_temporary_is_removed_by_the_next_write() {
        let dir = scratch("stale");
        // No process has this id (above Linux's pid_max).
        let stale = dir.join(".out.png.4294967295.tmp");
        std::fs::write(&stale, b"half a PNG").unwrap();
        let other = dir.join(".other.png.4294967295.tmp");
        std::fs::write(&other, b"someone else's").unwrap();
        write_png_atomic(&dir.join("out.png"), &RgbaImage::new(2, 2)).unwrap();
        assert!(!stale.exists(), "the stale temporary is still there");
        assert!(other.exists(), "another file's temporary was removed");
    }

    #[test]
    fn failure_names_the_path_and_writes_nothing() {
        let dir = scratch("missing");
        let path = dir.join("no-such-dir").join("out.png");
        let err = write_png_atomic(&path, &RgbaImage::new(1, 1)).unwrap_err();
        assert!(err.to_string().contains("no-such-dir/out.png"), "{err}");
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
