//! Reading regular files only, never past a limit, never blocking on open.

use std::io::Read;
use std::path::Path;

use super::FileError;

/// What a file that is not regular is, for messages.
fn kind_of(file_type: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Opens `path` for reading without blocking (a FIFO with no writer would block `open`) and
/// checks, on the opened file, that it is a regular file; returns it with its size.
pub fn open_regular(path: &Path) -> Result<(std::fs::File, u64), FileError> {
    let io = |source| FileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NOCTTY: a terminal named as a file never becomes the controlling one.
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = options.open(path).map_err(io)?;
    // The type of what was opened, not of the name: the name may have changed since.
    let meta = file.metadata().map_err(io)?;
    if !meta.file_type().is_file() {
        return Err(FileError::NotRegular {
            path: path.to_path_buf(),
            kind: kind_of(meta.file_type()),
        });
    }
    Ok((file, meta.len()))
}

/// Reads the whole of the regular file `path`, refusing it when it is longer than `limit`
/// (`why` says where the limit comes from) or not a regular file.
pub fn read_regular(path: &Path, limit: u64, why: &str) -> Result<Vec<u8>, FileError> {
    let (file, size) = open_regular(path)?;
    if size > limit {
        return Err(FileError::TooLarge {
            path: path.to_path_buf(),
            size,
            limit,
            why: why.to_string(),
        });
    }
    read_at_most(file, path, size)
}

/// Reads the first `declared` bytes of the regular file `path` (a glTF buffer's
/// `byteLength`): a longer file is read no further, a shorter one is refused.
pub fn read_regular_exact(path: &Path, declared: u64) -> Result<Vec<u8>, FileError> {
    let (file, size) = open_regular(path)?;
    if size < declared {
        return Err(FileError::TooShort {
            path: path.to_path_buf(),
            size,
            declared,
        });
    }
    let bytes = read_at_most(file, path, declared)?;
    if (bytes.len() as u64) < declared {
        // The file shrank while it was read.
        return Err(FileError::TooShort {
            path: path.to_path_buf(),
            size: bytes.len() as u64,
            declared,
        });
    }
    Ok(bytes)
}

/// At most `limit` bytes: a file that grows while it is read is cut there.
fn read_at_most(file: std::fs::File, path: &Path, limit: u64) -> Result<Vec<u8>, FileError> {
    let mut bytes = Vec::with_capacity(usize::try_from(limit).unwrap_or(0));
    file.take(limit)
        .read_to_end(&mut bytes)
        .map_err(|source| FileError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(bytes)
}
