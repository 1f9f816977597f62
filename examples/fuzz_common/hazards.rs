//! The file-system layer under attack: references that escape, schemes, malformed or
//! non-UTF-8 escapes, NUL bytes, and a folder planted with a FIFO, symlinks out of it and to
//! devices, a symlink loop, a directory where a file is expected, and a file whose name is not
//! UTF-8. A fuzzed file loads from inside such a folder, so that every reference it makes
//! meets them.

use std::path::{Path, PathBuf};

use super::Rng;

/// References a hostile file makes. Each must be refused with an error (or, for the escaped
/// spellings of files that are there, load), never panic or hang.
pub const HOSTILE_REFERENCES: [&str; 34] = [
    "../secret.bin",
    "../../secret.bin",
    "%2e%2e/secret.bin",
    "..%2fsecret.bin",
    "sub/../../secret.bin",
    "/etc/passwd",
    "/proc/self/environ",
    "/dev/zero",
    "/dev/stdin",
    "/dev/null",
    "file:///etc/passwd",
    "file:../secret.bin",
    "FILE://secret.bin",
    "http://localhost/x.bin",
    "data:",
    "data:application/octet-stream;base64,@@@@",
    "data:application/octet-stream,%ff%00",
    "fifo.bin",
    "zero-link.bin",
    "out-link.bin",
    "loop.bin",
    "a-directory",
    "%ff%fe.bin",
    "%C3%28.bin",
    "%00.bin",
    "x%00y",
    "%zz.bin",
    "%",
    "%4",
    "",
    ".",
    "..",
    "//host/share/x.bin",
    "C:\\Windows\\win.ini",
];

/// Empties `dir` and plants the hazards: `model/` (returned) holds `fifo.bin` (a FIFO),
/// `zero-link.bin` (to /dev/zero), `out-link.bin` (to `../secret.bin`), `loop.bin` (to
/// itself), `a-directory/` and a file named by the bytes FF FE; `secret.bin` lies beside
/// `model/`, outside it.
pub fn arena(dir: &Path) -> PathBuf {
    let _ = std::fs::remove_dir_all(dir);
    let model = dir.join("model");
    std::fs::create_dir_all(model.join("a-directory")).unwrap();
    std::fs::write(dir.join("secret.bin"), vec![0x5a; 4096]).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        use std::os::unix::fs::symlink;
        let fifo = std::ffi::CString::new(model.join("fifo.bin").display().to_string()).unwrap();
        // SAFETY: a path in the fuzzer's own folder.
        unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) };
        symlink("/dev/zero", model.join("zero-link.bin")).unwrap();
        symlink("../secret.bin", model.join("out-link.bin")).unwrap();
        symlink("loop.bin", model.join("loop.bin")).unwrap();
        std::fs::write(
            model.join(std::ffi::OsStr::from_bytes(b"\xff\xfe.bin")),
            vec![0; 4096],
        )
        .unwrap();
    }
    model
}

/// Copies the files directly in `from` into `to` (a seed's neighbours: its buffers and
/// images), so that its own references still resolve inside the arena.
pub fn copy_files(from: &Path, to: &Path) {
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        if entry.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
        }
    }
}

/// A reference to put where a file names one: a hostile one, or `own` spelled with some of
/// its characters percent-escaped (which must still load).
pub fn mangle(own: &str, rng: &mut Rng) -> String {
    if own.is_empty() || own.starts_with("data:") || rng.below(2) == 0 {
        return HOSTILE_REFERENCES[rng.below(HOSTILE_REFERENCES.len())].to_string();
    }
    own.bytes()
        .map(|b| {
            if rng.below(3) == 0 {
                format!("%{b:02X}")
            } else {
                (b as char).to_string()
            }
        })
        .collect()
}
