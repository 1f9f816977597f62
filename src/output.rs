//! Writing files so that no reader ever sees half of one and no planted file is written
//! through: a temporary with a random name is created beside the target with `O_CREAT|O_EXCL`
//! (which refuses to follow a symlink planted at that name), written, synced and renamed over
//! the target, so a target that is a symlink is replaced as a link. A target that is a
//! character device or a FIFO (`/dev/stdout`, a pipe) is written straight to, never replaced;
//! a socket, block device or directory is refused. Temporaries still open are removed by
//! [`remove_temporaries`], which the command-line tool calls on SIGINT and SIGTERM.

use std::collections::HashSet;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use image::RgbaImage;

use crate::error::{Error, Result};

/// Where advisory locks are missing, how long a temporary may sit before a later writer takes
/// it for a killed writer's. No image or cache takes this long to write.
const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(3600);

/// The temporaries this process has open, for [`remove_temporaries`].
struct Live {
    paths: Vec<PathBuf>,
    /// Set once [`remove_temporaries`] ran: the process is exiting, no new temporary is made.
    exiting: bool,
}

static LIVE: Mutex<Live> = Mutex::new(Live {
    paths: Vec::new(),
    exiting: false,
});

/// Folders whose killed writers' temporaries this process has already looked for.
static SWEPT: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

fn live() -> std::sync::MutexGuard<'static, Live> {
    LIVE.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Removes every temporary this process is writing and refuses new ones (for a signal
/// thread, before the process exits: their writes never finish). Returns how many were
/// removed.
pub fn remove_temporaries() -> usize {
    remove_temporaries_where(|_| true, true)
}

/// Removes the live temporaries `which` selects; `exiting`: and refuses new ones.
fn remove_temporaries_where(which: impl Fn(&Path) -> bool, exiting: bool) -> usize {
    let mut live = live();
    live.exiting |= exiting;
    let (chosen, kept): (Vec<PathBuf>, Vec<PathBuf>) = live.paths.drain(..).partition(|p| which(p));
    live.paths = kept;
    chosen.iter().filter(|p| std::fs::remove_file(p).is_ok()).count()
}

/// Encodes `image` as PNG into `path` (see the module's rules).
pub fn write_png_atomic(path: &Path, image: &RgbaImage) -> Result<()> {
    write_image(path, image::ImageFormat::Png, |writer, format| {
        image.write_to(writer, format)
    })
}

/// Encodes `image`'s colour as an sRGB JPEG of `quality` (1-100) into `path`, as
/// [`write_png_atomic`] does; JPEG has no alpha, so alpha is dropped.
pub fn write_jpeg_atomic(path: &Path, image: &RgbaImage, quality: u8) -> Result<()> {
    let rgb = image::DynamicImage::ImageRgba8(image.clone()).into_rgb8();
    write_image(path, image::ImageFormat::Jpeg, |writer, _| {
        image::codecs::jpeg::JpegEncoder::new_with_quality(writer, quality.clamp(1, 100)).encode_image(&rgb)
    })
}

/// How an OpenEXR file stores its channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExrOptions {
    /// Half floats (the renderer's own precision: its HDR target is RGBA16F) or 32-bit.
    pub precision: ExrPrecision,
    /// The lossless compression of the scanline blocks.
    pub compression: ExrCompression,
}

impl Default for ExrOptions {
    /// Half floats, ZIP: what the frame holds, at about a third of float32's size.
    fn default() -> Self {
        Self {
            precision: ExrPrecision::Half,
            compression: ExrCompression::Zip,
        }
    }
}

/// An OpenEXR channel type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExrPrecision {
    /// 16-bit floats.
    Half,
    /// 32-bit floats.
    Float,
}

/// An OpenEXR compression (all lossless).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExrCompression {
    /// None.
    None,
    /// Deflate over blocks of 16 scanlines (OpenEXR's `ZIP`).
    Zip,
    /// Wavelet and Huffman coding (OpenEXR's `PIZ`), often smaller on noisy images.
    Piz,
}

/// Writes linear RGBA as OpenEXR with the default [`ExrOptions`] (half floats, ZIP) into
/// `path`, as [`write_png_atomic`] does.
pub fn write_exr_atomic(path: &Path, image: &image::Rgba32FImage) -> Result<()> {
    write_exr_atomic_with(path, image, ExrOptions::default())
}

/// Writes linear RGBA as OpenEXR (channels R, G, B, A; scanlines top to bottom) stored as
/// `options` say into `path`, as [`write_png_atomic`] does.
pub fn write_exr_atomic_with(path: &Path, image: &image::Rgba32FImage, options: ExrOptions) -> Result<()> {
    use exr::prelude::{
        Blocks, Compression, Encoding, Image, Layer, LayerAttributes, LineOrder, SpecificChannels, Vec2,
        WritableImage, f16,
    };
    let encoding = Encoding {
        compression: match options.compression {
            ExrCompression::None => Compression::Uncompressed,
            ExrCompression::Zip => Compression::ZIP16,
            ExrCompression::Piz => Compression::PIZ,
        },
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let size = (image.width() as usize, image.height() as usize);
    let texel = |Vec2(x, y): Vec2<usize>| image.get_pixel(x as u32, y as u32).0;
    write_with(path, |writer| {
        let written = match options.precision {
            ExrPrecision::Half => Image::from_layer(Layer::new(
                size,
                LayerAttributes::default(),
                encoding,
                SpecificChannels::rgba(|at| texel(at).map(f16::from_f32).into()),
            ))
            .write()
            .to_buffered(&mut *writer),
            ExrPrecision::Float => Image::from_layer(Layer::new(
                size,
                LayerAttributes::default(),
                encoding,
                SpecificChannels::rgba(|at| texel(at).into()),
            ))
            .write()
            .to_buffered(&mut *writer),
        };
        written.map_err(|e| match e {
            exr::error::Error::Io(io) => io_error(path, io),
            other => io_error(path, std::io::Error::other(format!("OpenEXR encoding: {other}"))),
        })
    })
}

/// Writes `bytes` into `path` (see the module's rules); the folder is made when missing.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    write_with(path, |writer| {
        writer.write_all(bytes).map_err(|e| io_error(path, e))
    })
}

fn io_error(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn write_image<W>(path: &Path, format: image::ImageFormat, encode: W) -> Result<()>
where
    W: FnOnce(&mut BufWriter<&mut File>, image::ImageFormat) -> image::ImageResult<()>,
{
    write_with(path, |writer| {
        encode(writer, format).map_err(|e| {
            // The disk, not the codec, when an I/O error lies under it (the image crate
            // reports the OpenEXR encoder's write failures as "decoding" errors).
            let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(&e);
            while let Some(c) = cause {
                if let Some(io) = c.downcast_ref::<std::io::Error>() {
                    return io_error(path, std::io::Error::new(io.kind(), io.to_string()));
                }
                cause = c.source();
            }
            let message = match &e {
                image::ImageError::IoError(_) => e.to_string(),
                // What went wrong, without the crate's "decoding" label.
                image::ImageError::Decoding(d) => {
                    std::error::Error::source(d).map_or_else(|| e.to_string(), ToString::to_string)
                }
                _ => e.to_string(),
            };
            Error::Encode {
                path: path.to_path_buf(),
                format: format!("{format:?}"),
                message,
            }
        })
    })
}

/// A character device or FIFO: written straight to.
fn is_stream(kind: std::fs::FileType) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        kind.is_char_device() || kind.is_fifo()
    }
    #[cfg(not(unix))]
    {
        let _ = kind;
        false
    }
}

/// What the target is, and so how it is written.
enum Target {
    /// Missing, a regular file or a symlink: a temporary renamed over it.
    Replace,
    /// A character device or FIFO: written straight to.
    Stream,
}

fn target_of(path: &Path) -> Result<Target> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Target::Replace),
        Err(e) => return Err(io_error(path, e)),
    };
    let mut kind = meta.file_type();
    if kind.is_symlink() {
        // `/dev/stdout` is a link to the process's descriptor: what it names decides. A link
        // to anything else (or to nothing) is replaced as a link.
        match std::fs::metadata(path) {
            Ok(target) if is_stream(target.file_type()) => return Ok(Target::Stream),
            _ => return Ok(Target::Replace),
        }
    }
    if kind.is_file() {
        return Ok(Target::Replace);
    }
    if is_stream(kind) {
        return Ok(Target::Stream);
    }
    kind = meta.file_type();
    let what = if kind.is_dir() {
        "a directory"
    } else {
        "a socket or block device"
    };
    Err(io_error(
        path,
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("it is {what}: lightshow writes files, character devices and FIFOs only"),
        ),
    ))
}

/// Writes through `write` into `path`: straight into a device or FIFO, else through a
/// temporary renamed into place (removed on any failure).
fn write_with(path: &Path, write: impl FnOnce(&mut BufWriter<&mut File>) -> Result<()>) -> Result<()> {
    let file_name = path.file_name().ok_or_else(|| {
        io_error(
            path,
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "the output path names no file"),
        )
    })?;
    if let Target::Stream = target_of(path)? {
        return write_stream(path, write);
    }
    let dir = crate::files::folder_of(path).to_path_buf();
    sweep_once(&dir);
    let prefix = format!(".{}.", file_name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp").rand_bytes(12);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // As `File::create` would make it: the umask decides.
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut temp = locked_temporary(&builder, &dir).map_err(|e| io_error(path, e))?;
    let temp_path = temp.path().to_path_buf();
    {
        let mut live = live();
        if live.exiting {
            // The process is exiting on a signal: no new output (`temp` is removed on drop).
            return Err(io_error(
                path,
                std::io::Error::new(std::io::ErrorKind::Interrupted, "interrupted by a signal"),
            ));
        }
        live.paths.push(temp_path.clone());
    }
    let result = (|| {
        let mut writer = BufWriter::new(temp.as_file_mut());
        write(&mut writer)?;
        writer.flush().map_err(|e| io_error(path, e))?;
        drop(writer);
        temp.as_file().sync_all().map_err(|e| io_error(path, e))?;
        let file = temp.persist(path).map_err(|e| io_error(path, e.error))?;
        // The new name survives a crash once the folder is synced too (best effort: some
        // file systems refuse to sync a folder).
        if let Ok(folder) = File::open(&dir) {
            let _ = folder.sync_all();
        }
        // Unlocked only now, renamed.
        drop(file);
        Ok(())
    })();
    live().paths.retain(|p| p != &temp_path);
    // On failure the temporary was dropped (and removed) with `temp`, or kept by a failed
    // `persist`, which this removes.
    if result.is_err() {
        let _ = std::fs::remove_file(&temp_path);
    }
    result
}

/// A new temporary in `dir`, locked. The lock is held until after the rename (the descriptor
/// stays open through it) or the process's death: a later writer tells a killed writer's
/// temporary (lock free) from a live one's, in any PID namespace. Another process's sweep may
/// take the file in the moment between its creation and the lock; then it is gone from its
/// name, and another is made.
fn locked_temporary(
    builder: &tempfile::Builder<'_, '_>,
    dir: &Path,
) -> std::io::Result<tempfile::NamedTempFile> {
    let mut tries = 0;
    loop {
        let temp = builder.tempfile_in(dir)?;
        lock(temp.as_file(), false);
        let still_ours = temp
            .as_file()
            .metadata()
            .is_ok_and(|opened| same_file(temp.path(), &opened));
        tries += 1;
        if still_ours || tries == 3 {
            return Ok(temp);
        }
    }
}

/// Writes into a character device or FIFO as it is: opened for writing without creating or
/// truncating anything; a FIFO nobody reads is refused rather than waited on.
fn write_stream(path: &Path, write: impl FnOnce(&mut BufWriter<&mut File>) -> Result<()>) -> Result<()> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let mut file = options.open(path).map_err(|e| {
        if e.raw_os_error() == Some(libc::ENXIO) {
            io_error(
                path,
                std::io::Error::new(e.kind(), "it is a FIFO that no process is reading"),
            )
        } else {
            io_error(path, e)
        }
    })?;
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        // Blocking writes from here on: a pipe's reader sets the pace.
        // SAFETY: fcntl on a descriptor this function owns.
        unsafe {
            let flags = libc::fcntl(file.as_raw_fd(), libc::F_GETFL);
            if flags >= 0 {
                libc::fcntl(file.as_raw_fd(), libc::F_SETFL, flags & !libc::O_NONBLOCK);
            }
        }
    }
    // What was opened, not what the name was when it was checked: a regular file swapped in
    // since would be overwritten in place, so it is refused.
    let kind = file.metadata().map_err(|e| io_error(path, e))?.file_type();
    if !is_stream(kind) {
        return Err(io_error(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "it changed from a device or FIFO to something else while it was opened",
            ),
        ));
    }
    let mut writer = BufWriter::new(&mut file);
    write(&mut writer)?;
    writer.flush().map_err(|e| io_error(path, e))
}

/// Takes an exclusive advisory lock on `file` (`try`: without waiting); whether it was taken.
fn lock(file: &File, try_only: bool) -> bool {
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        let flags = libc::LOCK_EX | if try_only { libc::LOCK_NB } else { 0 };
        // SAFETY: flock on a descriptor the caller owns.
        unsafe { libc::flock(file.as_raw_fd(), flags) == 0 }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, try_only);
        false
    }
}

/// Removes, once per folder and process, the temporaries killed writers left there:
/// regular files named `.NAME.<12 random characters>.tmp` whose lock nobody holds (a live writer holds its temporary's lock until after the rename; the
/// kernel drops a killed one's), and still the file that was opened and locked when it is
/// unlinked. Where locks are not available, those untouched for [`STALE_AFTER`].
fn sweep_once(dir: &Path) {
    let key = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    {
        let mut swept = SWEPT.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if !swept.get_or_insert_with(HashSet::new).insert(key) {
            return;
        }
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let now = std::time::SystemTime::now();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Some(random) = name
            .strip_prefix('.')
            .and_then(|r| r.strip_suffix(".tmp"))
            .and_then(|r| r.rsplit_once('.'))
            .map(|(_, random)| random)
        else {
            continue;
        };
        if random.len() != 12 || !random.chars().all(|c| c.is_ascii_alphanumeric()) {
            continue;
        }
        let path = entry.path();
        let mut options = std::fs::OpenOptions::new();
        options.read(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
        }
        let Ok(file) = options.open(&path) else {
            continue;
        };
        let Ok(meta) = file.metadata() else { continue };
        let age = meta
            .modified()
            .ok()
            .and_then(|m| now.duration_since(m).ok())
            .unwrap_or_default();
        if !meta.file_type().is_file() {
            continue;
        }
        let abandoned = if cfg!(unix) {
            lock(&file, true)
        } else {
            age > STALE_AFTER
        };
        if abandoned && same_file(&path, &meta) {
            log::info!("removing {}, left by a writer that was killed", path.display());
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// Whether `path` still names the file whose metadata is `opened`.
fn same_file(path: &Path, opened: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        path.symlink_metadata()
            .is_ok_and(|now| now.ino() == opened.ino() && now.dev() == opened.dev())
    }
    #[cfg(not(unix))]
    {
        let _ = (path, opened);
        true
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

    /// Every precision and compression reads back (through the image crate's decoder, an
    /// OpenEXR reader apart from the writer's settings) as written: exactly in float32, and
    /// within half's rounding (2^-11 relative) in half.
    #[test]
    fn exr_files_read_back_in_every_precision_and_compression() {
        let dir = std::env::temp_dir().join(format!("lightshow-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let image = image::Rgba32FImage::from_fn(37, 19, |x, y| {
            image::Rgba([
                x as f32 * 0.37,
                y as f32 * 1.9 + 0.001,
                (x * y) as f32 / 50.0,
                0.5 + x as f32 / 100.0,
            ])
        });
        let mut sizes = Vec::new();
        for precision in [ExrPrecision::Half, ExrPrecision::Float] {
            for compression in [ExrCompression::None, ExrCompression::Zip, ExrCompression::Piz] {
                let path = dir.join(format!("{precision:?}-{compression:?}.exr"));
                write_exr_atomic_with(
                    &path,
                    &image,
                    ExrOptions {
                        precision,
                        compression,
                    },
                )
                .unwrap();
                sizes.push(std::fs::metadata(&path).unwrap().len());
                let back = image::open(&path).unwrap().to_rgba32f();
                assert_eq!(back.dimensions(), image.dimensions());
                for (a, b) in image.pixels().zip(back.pixels()) {
                    for c in 0..4 {
                        let allowed = match precision {
                            ExrPrecision::Half => a.0[c].abs() * 2f32.powi(-11) + 1e-7,
                            ExrPrecision::Float => 0.0,
                        };
                        assert!(
                            (a.0[c] - b.0[c]).abs() <= allowed,
                            "{precision:?} {compression:?}: {} read back as {}",
                            a.0[c],
                            b.0[c]
                        );
                    }
                }
            }
        }
        assert!(sizes[0] < sizes[3], "half is smaller than float: {sizes:?}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lightshow-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn writes_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let path = dir.join("out.png");
        let image = RgbaImage::from_pixel(3, 2, image::Rgba([1, 2, 3, 4]));
        write_png_atomic(&path, &image).unwrap();
        assert_eq!(read_png(&path).unwrap(), image);
        assert_eq!(names(&dir), vec!["out.png".to_string()]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_killed_writers_temporary_is_removed_by_the_next_write_and_a_live_ones_kept() {
        let dir = scratch("stale");
        let minute_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(60);
        let aged = |path: &Path| {
            File::options()
                .write(true)
                .open(path)
                .unwrap()
                .set_modified(minute_ago)
                .unwrap()
        };
        // A killed writer's: nobody holds its lock.
        let stale = dir.join(".out.png.AbCdEf123456.tmp");
        std::fs::write(&stale, b"half a PNG").unwrap();
        aged(&stale);

        // A live writer's (another process, or a pod sharing the volume): its lock is held.
        let live = dir.join(".out.png.ZyXwVu987654.tmp");
        std::fs::write(&live, b"being written").unwrap();
        aged(&live);
        let held = File::open(&live).unwrap();
        assert!(lock(&held, true));
        // Another target's killed writer's: removed too (its lock is free as well).
        let other = dir.join(".other.png.AbCdEf123456.tmp");
        std::fs::write(&other, b"someone else's").unwrap();
        aged(&other);
        // A link of the same shape, and a file that is not of the shape: never touched.
        let link = dir.join(".out.png.LiNkLiNk1234.tmp");
        std::os::unix::fs::symlink(&live, &link).unwrap();
        let foreign = dir.join(".out.png.notours.tmp");
        std::fs::write(&foreign, b"a user's").unwrap();
        aged(&foreign);
        write_png_atomic(&dir.join("out.png"), &RgbaImage::new(2, 2)).unwrap();
        assert!(!stale.exists(), "the stale temporary is still there");
        assert!(!other.exists(), "another target's stale temporary is still there");
        assert!(live.exists(), "a live writer's temporary was removed");
        assert!(link.symlink_metadata().is_ok(), "a link was removed");
        assert!(foreign.exists(), "a file of another shape was removed");
        // Once per folder and process: a later stale temporary waits for the next process.
        std::fs::write(&stale, b"half a PNG").unwrap();
        aged(&stale);
        write_png_atomic(&dir.join("out.png"), &RgbaImage::new(2, 2)).unwrap();
        assert!(stale.exists(), "the folder was swept twice");
        drop(held);
        std::fs::remove_dir_all(dir).unwrap();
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

    #[cfg(unix)]
    #[test]
    fn planted_symlinks_are_never_written_through() {
        let dir = scratch("planted");
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, b"precious").unwrap();
        // Symlinks at every name an old-style temporary could have had, and at the target.
        for pid in [1, std::process::id()] {
            std::os::unix::fs::symlink(&victim, dir.join(format!(".out.png.{pid}.tmp"))).unwrap();
        }
        std::os::unix::fs::symlink(&victim, dir.join("out.png")).unwrap();
        let image = RgbaImage::from_pixel(2, 2, image::Rgba([9, 8, 7, 255]));
        write_png_atomic(&dir.join("out.png"), &image).unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        let target = dir.join("out.png").symlink_metadata().unwrap();
        assert!(
            target.file_type().is_file(),
            "the link was not replaced by the image"
        );
        assert_eq!(read_png(&dir.join("out.png")).unwrap(), image);
        write_bytes_atomic(&dir.join("cache.bin"), b"cache").unwrap();
        assert_eq!(std::fs::read(dir.join("cache.bin")).unwrap(), b"cache");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn fifos_are_written_straight_to_and_never_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = scratch("fifo");
        let fifo = dir.join("pipe.png");
        let c = std::ffi::CString::new(fifo.display().to_string()).unwrap();
        // SAFETY: a path in our scratch folder.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        // Nobody reads: refused at once, not waited on.
        let e = write_png_atomic(&fifo, &RgbaImage::new(2, 2))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no process is reading"), "{e}");
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        let image = RgbaImage::from_pixel(4, 4, image::Rgba([1, 2, 3, 255]));
        // The reader opens in its own time.
        let mut tries = 0;
        while let Err(e) = write_png_atomic(&fifo, &image) {
            tries += 1;
            assert!(tries < 500, "{e}");
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let bytes = reader.join().unwrap();
        assert_eq!(image::load_from_memory(&bytes).unwrap().to_rgba8(), image);
        assert!(fifo.symlink_metadata().unwrap().file_type().is_fifo());
        assert_eq!(names(&dir), vec!["pipe.png".to_string()]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn live_temporaries_are_removed_on_request() {
        let dir = scratch("signal");
        let path = dir.join("frame.png");
        let result = write_with(&path, |writer| {
            writer.write_all(b"half").unwrap();
            writer.flush().unwrap();
            assert_eq!(names(&dir).len(), 1, "the temporary is there while writing");
            // Only this test's: others in this process write in their own folders.
            assert_eq!(remove_temporaries_where(|p| p.starts_with(&dir), false), 1);
            assert!(names(&dir).is_empty());
            Ok(())
        });
        // The rename finds its temporary gone.
        assert!(result.is_err());
        assert!(names(&dir).is_empty());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
