//! `lightshow render --inputs LIST.txt`: one model or show a line, and an array task's index
//! picks its lines (line i goes to shard i mod N), the usual farm pattern of one model per
//! task. Each picked line renders all of its images, exactly as a run given that model alone
//! would.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

use super::sequence::Shard;

/// The most lines a list may have.
const MAX_LINES: usize = 100_000;

/// The inputs a list names: blank lines and `#` comments skipped, each path relative to the
/// list's folder unless absolute. Two lines with one file name would write over each other's
/// images (`{model}` is the file name), so they are refused.
pub fn read_list(list: &Path) -> Result<Vec<PathBuf>> {
    let bytes = lightshow::files::read_regular(list, 4 << 20, "an inputs list's limit")
        .with_context(|| format!("--inputs {}", list.display()))?;
    let text =
        String::from_utf8(bytes).with_context(|| format!("--inputs {}: not UTF-8 text", list.display()))?;
    let folder = lightshow::files::folder_of(list);
    let mut out: Vec<PathBuf> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if out.len() == MAX_LINES {
            bail!(
                "--inputs {}: more than {MAX_LINES} inputs; split the list",
                list.display()
            );
        }
        let path = Path::new(line);
        let path = if path.is_absolute() {
            path.to_path_buf()
        } else {
            folder.join(path)
        };
        if let Some(other) = out.iter().position(|p| p.file_stem() == path.file_stem()) {
            bail!(
                "--inputs {}:{}: `{line}` has the file name of line {}'s input, so both would write the same \
                 {{model}} images; rename one",
                list.display(),
                i + 1,
                other + 1
            );
        }
        out.push(path);
    }
    if out.is_empty() {
        bail!(
            "--inputs {} names no input (one model or show file a line)",
            list.display()
        );
    }
    Ok(out)
}

/// The lines `shard` renders: every `count`-th from `index`.
pub fn picked(inputs: &[PathBuf], shard: Shard) -> Vec<&PathBuf> {
    inputs
        .iter()
        .enumerate()
        .filter(|(i, _)| i % shard.count == shard.index)
        .map(|(_, p)| p)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_are_read_relative_to_their_folder_and_split_by_line() {
        let dir = std::env::temp_dir().join(format!("lightshow-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let list = dir.join("models.txt");
        std::fs::write(&list, "# models\na.glb\n\nsub/b.gltf\n/abs/c.toml\n").unwrap();
        let inputs = read_list(&list).unwrap();
        assert_eq!(
            inputs,
            [
                dir.join("a.glb"),
                dir.join("sub/b.gltf"),
                PathBuf::from("/abs/c.toml")
            ]
        );
        let shard = |index, count| Shard { index, count };
        assert_eq!(picked(&inputs, shard(1, 2)), [&inputs[1]]);
        assert_eq!(picked(&inputs, shard(0, 2)), [&inputs[0], &inputs[2]]);
        assert!(picked(&inputs, shard(3, 4)).is_empty());
        std::fs::write(&list, "a.glb\nother/a.gltf\n").unwrap();
        let e = read_list(&list).unwrap_err().to_string();
        assert!(e.contains("models.txt:2") && e.contains("line 1"), "{e}");
        std::fs::write(&list, "# nothing\n").unwrap();
        assert!(read_list(&list).is_err());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
