//! Reading the files that files from strangers name: a glTF file's buffers and images, a show
//! file's model and textures, and lightshow's own caches.
//!
//! A render farm runs uploaded files and an engine loads players' mods, so a reference inside a
//! file is untrusted (`docs/security.md` in the repository gives the threat model):
//!
//! - **Confined.** A reference resolves inside the folder of the file that names it, with
//!   symlinks followed, unless [`LoadOptions::allow_paths`] widens it ([`ReadScope`]).
//!   Absolute paths, `file:` and other schemes, NUL bytes and malformed percent-escapes are
//!   refused, naming the reference and the rule.
//! - **Regular files only, bounded.** [`read_regular`] opens without blocking, so a FIFO cannot
//!   hang the load, refuses anything but a regular file, and never reads past a limit.
//! - **Budgeted.** One [`MemoryBudget`] per load is charged before anything large is
//!   allocated: decoded texels, vertices, nodes.

mod budget;
mod read;
mod scope;

pub use budget::{MemoryBudget, default_memory_budget};
pub use read::{open_regular, read_regular, read_regular_exact};
pub use scope::{ReadScope, percent_decode, percent_decode_bytes};

use std::path::PathBuf;

/// Why a file named by an input cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The reference leaves the folders reads are confined to.
    #[error(
        "`{reference}` resolves to {}, outside {}: a file may only read files under its own folder \
         (widen this for trusted inputs with --allow-path DIR, LIGHTSHOW_ALLOW_PATH or LoadOptions::allow_paths)",
        resolved.display(),
        roots_text(roots)
    )]
    Outside {
        /// The reference as the file spells it.
        reference: String,
        /// Where it resolves, symlinks followed.
        resolved: PathBuf,
        /// The folders reads are allowed in.
        roots: Vec<PathBuf>,
    },
    /// An absolute path, which only an allowed folder may hold.
    #[error(
        "`{reference}` is an absolute path: a file may only name files relative to its own folder \
         (an absolute path is read only inside a folder given with --allow-path, LIGHTSHOW_ALLOW_PATH or LoadOptions::allow_paths)"
    )]
    Absolute {
        /// The reference.
        reference: String,
    },
    /// A URI with a scheme (`file:`, `http:`, ...) other than an embedded `data:` URI.
    #[error("`{reference}` is a `{scheme}:` URI: only relative references and embedded data: URIs are read")]
    Scheme {
        /// The reference.
        reference: String,
        /// Its scheme.
        scheme: String,
    },
    /// The reference is not a well-formed relative reference.
    #[error("`{reference}` cannot be used as a file name: {problem}")]
    Malformed {
        /// The reference (non-UTF-8 bytes shown escaped).
        reference: String,
        /// What is wrong with it.
        problem: String,
    },
    /// The file is a directory, device, FIFO or socket.
    #[error("{} is {kind}, not a regular file: only regular files are read", path.display())]
    NotRegular {
        /// The file.
        path: PathBuf,
        /// What it is.
        kind: &'static str,
    },
    /// The file is longer than what may be read of it.
    #[error("{} holds {size} bytes, more than the {limit} that may be read of it ({why})", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// What may be read.
        limit: u64,
        /// Where the limit comes from.
        why: String,
    },
    /// The file is shorter than the length its reference declares.
    #[error("{} holds {size} bytes where {declared} are declared (truncated?)", path.display())]
    TooShort {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// The declared length.
        declared: u64,
    },
    /// The operating system refused.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Its reason.
        source: std::io::Error,
    },
    /// The load would take more memory than its budget allows.
    #[error(
        "{what} needs {} more, with {} already used of the {} allowed: raise the budget with --max-memory \
         or LoadOptions::max_memory if the file is trusted",
        bytes_text(*needed),
        bytes_text(*used),
        bytes_text(*allowed)
    )]
    OverBudget {
        /// What was to be allocated.
        what: String,
        /// Its size in bytes.
        needed: u64,
        /// What the load had taken before it.
        used: u64,
        /// The budget.
        allowed: u64,
    },
}

fn roots_text(roots: &[PathBuf]) -> String {
    roots
        .iter()
        .map(|r| r.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The folder `path` lies in: its parent, or `.` for a bare name.
pub fn folder_of(path: &std::path::Path) -> &std::path::Path {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => std::path::Path::new("."),
    }
}

/// A byte count for people: `512.0 MiB`, `3.25 GiB`, `700 bytes`.
pub fn bytes_text(bytes: u64) -> String {
    const KIB: f64 = 1024.0;
    let b = bytes as f64;
    if b >= KIB * KIB * KIB {
        format!("{:.2} GiB", b / (KIB * KIB * KIB))
    } else if b >= KIB * KIB {
        format!("{:.1} MiB", b / (KIB * KIB))
    } else if b >= KIB {
        format!("{:.1} KiB", b / KIB)
    } else {
        format!("{bytes} bytes")
    }
}

/// How files from strangers are loaded: where their references may read, how much memory a load
/// may take, and whether broken images are tolerated.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// Folders a file's references may read besides the file's own folder (for trusted inputs
    /// that share textures, say). Empty by default.
    pub allow_paths: Vec<PathBuf>,
    /// The memory one load may take for file bytes, decoded texels, vertices and nodes, in
    /// bytes ([`default_memory_budget`] unless set).
    pub max_memory: u64,
    /// Decode truncated or corrupt images as far as they go, with a warning, instead of
    /// refusing them. Off by default.
    pub lenient_images: bool,
    /// Which of a glTF file's scenes a model shows (`None`: its default scene, else its
    /// first).
    pub scene: Option<SceneChoice>,
    /// The `KHR_materials_variants` variant a glTF model shows, by name (`None`: the
    /// primitives' own materials).
    pub variant: Option<String>,
}

/// A glTF scene by its index in the file or by its name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SceneChoice {
    /// `scenes[i]`.
    Index(usize),
    /// The scene with this `name`.
    Name(String),
}

impl SceneChoice {
    /// A number is an index, anything else a name (as `lightshow render --scene` takes it).
    pub fn parse(text: &str) -> Self {
        text.parse()
            .map_or_else(|_| Self::Name(text.to_string()), Self::Index)
    }
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            allow_paths: Vec::new(),
            max_memory: default_memory_budget(),
            lenient_images: false,
            scene: None,
            variant: None,
        }
    }
}

impl LoadOptions {
    /// These options with `dir` also readable.
    pub fn allow_path(mut self, dir: impl Into<PathBuf>) -> Self {
        self.allow_paths.push(dir.into());
        self
    }

    /// These options with a budget of `bytes`.
    pub fn with_max_memory(mut self, bytes: u64) -> Self {
        self.max_memory = bytes;
        self
    }

    /// These options showing scene `choice` of a glTF file instead of its default.
    pub fn with_scene(mut self, choice: SceneChoice) -> Self {
        self.scene = Some(choice);
        self
    }

    /// These options showing a glTF file's material variant `name`.
    pub fn with_variant(mut self, name: impl Into<String>) -> Self {
        self.variant = Some(name.into());
        self
    }

    /// These options with broken images decoded as far as they go (`true`) or refused.
    pub fn with_lenient_images(mut self, lenient: bool) -> Self {
        self.lenient_images = lenient;
        self
    }
}

#[cfg(test)]
mod tests;
