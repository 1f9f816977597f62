//! Where a file's references may read: its own folder and the folders a trusted caller allows.

use std::path::{Component, Path, PathBuf};

use super::{FileError, LoadOptions};

/// The folders one input's references resolve in: the input's own folder, then any allowed by
/// [`LoadOptions::allow_paths`], each canonical (symlinks resolved).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadScope {
    base: PathBuf,
    roots: Vec<PathBuf>,
    allowed: Vec<PathBuf>,
}

impl ReadScope {
    /// References of a file in `base` (its folder), widened by `options`. Fails when a folder
    /// cannot be resolved.
    pub fn new(base: &Path, options: &LoadOptions) -> Result<Self, FileError> {
        let canonical = |dir: &Path| {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            std::fs::canonicalize(dir).map_err(|source| FileError::Io {
                path: dir.to_path_buf(),
                source,
            })
        };
        let base = canonical(base)?;
        let allowed = options
            .allow_paths
            .iter()
            // An empty entry (`LIGHTSHOW_ALLOW_PATH=:x`) allows nothing, not the current folder.
            .filter(|d| !d.as_os_str().is_empty())
            .map(|d| canonical(d))
            .collect::<Result<Vec<_>, _>>()?;
        let mut roots = vec![base.clone()];
        roots.extend(allowed.iter().cloned());
        Ok(Self { base, roots, allowed })
    }

    /// The folder relative references start from.
    pub fn base(&self) -> &Path {
        &self.base
    }

    /// Resolves a glTF URI reference: percent-escapes decoded (to bytes, so non-UTF-8 names
    /// load), then as [`ReadScope::resolve_path`]. A scheme (`file:`, `http:`), a NUL byte or
    /// a malformed escape is refused. `data:` URIs are the caller's to decode before this.
    pub fn resolve_uri(&self, uri: &str) -> Result<PathBuf, FileError> {
        if let Some(scheme) = scheme_of(uri) {
            return Err(FileError::Scheme {
                reference: uri.to_string(),
                scheme: scheme.to_string(),
            });
        }
        // A query or fragment names no file part (RFC 3986 §3.4, §3.5).
        let path_part = uri.split(['?', '#']).next().unwrap_or_default();
        let bytes = percent_decode(path_part).map_err(|problem| FileError::Malformed {
            reference: uri.to_string(),
            problem,
        })?;
        let path = path_from_bytes(&bytes).map_err(|problem| FileError::Malformed {
            reference: uri.to_string(),
            problem,
        })?;
        self.resolve(uri, &path)
    }

    /// Resolves a path as a show file spells it (no escapes): relative to the base; absolute
    /// only inside an allowed folder. Symlinks are followed and the result must lie inside a
    /// root.
    pub fn resolve_path(&self, path: &str) -> Result<PathBuf, FileError> {
        // `file:x.png` or `http://...` in a show: a URI, not a path (one letter before the
        // colon would be a Windows drive, which is an absolute path).
        if let Some(scheme) = scheme_of(path).filter(|s| s.len() > 1) {
            return Err(FileError::Scheme {
                reference: path.to_string(),
                scheme: scheme.to_string(),
            });
        }
        if path.contains('\0') {
            return Err(FileError::Malformed {
                reference: path.to_string(),
                problem: "it holds a NUL byte".into(),
            });
        }
        self.resolve(path, Path::new(path))
    }

    fn resolve(&self, reference: &str, path: &Path) -> Result<PathBuf, FileError> {
        if path.as_os_str().is_empty() {
            return Err(FileError::Malformed {
                reference: reference.to_string(),
                problem: "it is empty".into(),
            });
        }
        let absolute = path.is_absolute() || path.components().any(|c| matches!(c, Component::Prefix(_)));
        let joined = if absolute {
            path.to_path_buf()
        } else {
            self.base.join(path)
        };
        // Symlinks followed: what is read is where the chain ends.
        let resolved = std::fs::canonicalize(&joined).map_err(|source| FileError::Io {
            path: joined.clone(),
            source,
        })?;
        let roots = if absolute { &self.allowed } else { &self.roots };
        if roots.iter().any(|root| resolved.starts_with(root)) {
            Ok(resolved)
        } else if absolute {
            Err(FileError::Absolute {
                reference: reference.to_string(),
            })
        } else {
            Err(FileError::Outside {
                reference: reference.to_string(),
                resolved,
                roots: roots.clone(),
            })
        }
    }
}

/// The scheme of an absolute URI (`file`, `http`, `data`), if it has one (RFC 3986 §3.1:
/// a letter, then letters, digits, `+`, `-` or `.`, then `:` before any `/`, `?` or `#`).
pub(crate) fn scheme_of(uri: &str) -> Option<&str> {
    let colon = uri.find(':')?;
    let scheme = &uri[..colon];
    let mut chars = scheme.chars();
    let first = chars.next()?;
    (first.is_ascii_alphabetic() && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)))
        .then_some(scheme)
}

/// Decodes `%XX` escapes to bytes for a file name; other characters stay as their UTF-8
/// bytes (glTF files in the wild hold raw spaces and non-ASCII letters). A `%` without two hex
/// digits, or an escape that decodes to NUL, is refused.
pub fn percent_decode(text: &str) -> Result<Vec<u8>, String> {
    let out = percent_decode_bytes(text)?;
    if out.contains(&0) {
        return Err("it holds a NUL byte".into());
    }
    Ok(out)
}

/// [`percent_decode`] for data, where any byte may appear (a `data:` URI's payload).
pub fn percent_decode_bytes(text: &str) -> Result<Vec<u8>, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = |b: u8| (b as char).to_digit(16);
            let (Some(hi), Some(lo)) = (
                bytes.get(i + 1).copied().and_then(hex),
                bytes.get(i + 2).copied().and_then(hex),
            ) else {
                return Err(format!(
                    "the percent-escape at byte {i} is not `%` and two hex digits"
                ));
            };
            out.push((hi * 16 + lo) as u8);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(unix)]
fn path_from_bytes(bytes: &[u8]) -> Result<PathBuf, String> {
    use std::os::unix::ffi::OsStrExt;
    Ok(PathBuf::from(std::ffi::OsStr::from_bytes(bytes)))
}

#[cfg(not(unix))]
fn path_from_bytes(bytes: &[u8]) -> Result<PathBuf, String> {
    String::from_utf8(bytes.to_vec())
        .map(PathBuf::from)
        .map_err(|_| "its escapes decode to a name that is not UTF-8".into())
}
