//! The image-based lighting images of a static environment kept on disk between runs: their
//! compute passes take about 70 ms of a process on lavapipe, and every glTF model rendered
//! under the default sky makes the same ones.
//!
//! A file is named after a key that hashes what the images are made from: the environment
//! cube's texels (every mip level, read back once it is built), its sampler and the images'
//! formats, the passes' shaders and the Rust that drives them (sizes, sample counts, the
//! roughness of each level), and the device and driver (vendor, device, `pipelineCacheUUID`,
//! name, driver version and info: lavapipe's results depend on its LLVM and vector width,
//! which only its name and driver info record). A change to any of them makes another file.
//! Cubes over [`MAX_CACHED_SIDE`] are not cached (their readback would cost more than the
//! passes). At most [`MAX_FILES`] files are kept; the oldest go first. The file is a magic,
//! the key, the payload's length and its CRC-32, then the irradiance cube, the prefiltered
//! cube (every level) and the BRDF table, tightly packed. A missing file is made; one that is
//! truncated, corrupt or not a lightshow IBL file is ignored with a warning and replaced.
//! It lives beside the pipeline cache (`LIGHTSHOW_PIPELINE_CACHE_DIR`; `off` turns both
//! off).

use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};

use super::ibl::IblImages;
use super::passes::ibl::{
    BRDF_TABLE_SAMPLES, BRDF_TABLE_SIZE, IRRADIANCE_GRID, IRRADIANCE_SIDE, PREFILTER_SAMPLES,
    PREFILTERED_MIPS, PREFILTERED_SIDE,
};
use crate::error::Result;
use crate::gpu::{
    Access, Buffer, BufferMemory, BufferUsage, GpuContext, Image, Sampler, ShaderStage, SyncState, shaders,
};
use crate::graph::{FrameGraph, GraphCache, ImageNode, QueueType};

const MAGIC: &[u8; 8] = b"LSIBL\0\0\x01";
/// Environment cubes with larger faces are not cached.
pub(crate) const MAX_CACHED_SIDE: u32 = 512;
/// IBL files kept in the cache directory.
pub(crate) const MAX_FILES: usize = 16;
/// Magic, key, payload length, CRC-32.
const ENVELOPE: usize = 8 + 8 + 8 + 4;

/// Where a static environment's IBL images are cached, and under which key.
pub(crate) struct IblCacheFile {
    pub(crate) path: PathBuf,
    key: u64,
}

/// Bytes of every level of `image` (all layers), tightly packed, level by level.
fn level_sizes(image: &Image) -> Vec<usize> {
    (0..image.mip_levels())
        .map(|l| {
            let side = |s: u32| u64::from((s >> l).max(1));
            (side(image.width())
                * side(image.height())
                * u64::from(image.layers())
                * image.format().texel_bytes()) as usize
        })
        .collect()
}

/// The three images' levels in payload order.
fn payload_images(ibl: &IblImages) -> [&Image; 3] {
    [&ibl.irradiance, &ibl.prefiltered, &ibl.brdf_table]
}

fn payload_len(ibl: &IblImages) -> usize {
    payload_images(ibl).iter().flat_map(|i| level_sizes(i)).sum()
}

impl IblCacheFile {
    /// The file for an environment whose cube is `cube` (sampled through `sampler`) making
    /// `ibl`, on `ctx`'s device, in the directory of its pipeline cache; `None` when caching
    /// is off or the cube is too large to be worth it. Reads the cube back (every level), so
    /// call it once the cube is made.
    pub(crate) fn for_cube(
        ctx: &GpuContext,
        cube: &Image,
        sampler: &Sampler,
        ibl: &IblImages,
    ) -> Result<Option<Self>> {
        let Some(dir) = ctx.pipeline_cache_path().and_then(Path::parent) else {
            return Ok(None);
        };
        if cube.width() > MAX_CACHED_SIDE {
            return Ok(None);
        }
        let mut hasher = std::hash::DefaultHasher::new();
        "lightshow image-based lighting 1".hash(&mut hasher);
        for shader in [
            &shaders::IBL_BRDF_COMP,
            &shaders::IBL_IRRADIANCE_COMP,
            &shaders::IBL_PREFILTER_COMP,
        ] {
            shader.spirv.hash(&mut hasher);
        }
        // The Rust that sizes the images and pushes each pass's constants.
        include_bytes!("passes/ibl.rs").hash(&mut hasher);
        include_bytes!("ibl.rs").hash(&mut hasher);
        (
            IRRADIANCE_SIDE,
            IRRADIANCE_GRID,
            PREFILTERED_SIDE,
            PREFILTERED_MIPS,
            PREFILTER_SAMPLES,
            BRDF_TABLE_SIZE,
            BRDF_TABLE_SAMPLES,
        )
            .hash(&mut hasher);
        format!("{:?}", sampler.desc()).hash(&mut hasher);
        for image in [cube].into_iter().chain(payload_images(ibl)) {
            format!("{:?} {} {}", image.format(), image.width(), image.mip_levels()).hash(&mut hasher);
        }
        let identity = ctx.pipeline_cache_identity();
        (identity.vendor_id, identity.device_id, identity.uuid).hash(&mut hasher);
        let device = ctx.device_info();
        (
            &device.name,
            &device.driver,
            &device.driver_id,
            &device.driver_info,
        )
            .hash(&mut hasher);
        read_levels(ctx, &[cube], |level| level.hash(&mut hasher))?;
        let key = hasher.finish();
        Ok(Some(Self {
            path: dir.join(format!("ibl-{key:016x}.bin")),
            key,
        }))
    }

    /// Fills `ibl`'s images from the file; `false` (with a warning unless the file is simply
    /// missing) when it cannot be used.
    pub(crate) fn load(&self, ctx: &GpuContext, ibl: &IblImages) -> Result<bool> {
        let limit = (ENVELOPE + payload_len(ibl)) as u64;
        let file = match crate::files::read_regular(&self.path, limit, "the size of these images' cache") {
            Ok(file) => file,
            Err(crate::files::FileError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::NotFound =>
            {
                return Ok(false);
            }
            Err(e) => {
                log::warn!("ignoring the image-based lighting cache: {e}; making it again and replacing it");
                return Ok(false);
            }
        };
        match self.check(&file, payload_len(ibl)) {
            Ok(payload) => {
                upload_levels(ctx, ibl, payload)?;
                Ok(true)
            }
            Err(reason) => {
                log::warn!(
                    "ignoring {}: {reason}; making the image-based lighting again and replacing it",
                    self.path.display()
                );
                Ok(false)
            }
        }
    }

    /// The payload of `file`, or why it cannot be used.
    fn check<'f>(&self, file: &'f [u8], expected: usize) -> std::result::Result<&'f [u8], String> {
        if file.len() < ENVELOPE || &file[..8] != MAGIC {
            return Err("it is not a lightshow image-based lighting cache (bad magic or too short)".into());
        }
        let word = |i: usize| u64::from_le_bytes(file[i..i + 8].try_into().expect("8 bytes"));
        let (key, len) = (word(8), word(16) as usize);
        let crc = u32::from_le_bytes(file[24..28].try_into().expect("4 bytes"));
        let payload = &file[ENVELOPE..];
        if key != self.key {
            return Err(format!(
                "it was made for another environment or device (key {key:016x})"
            ));
        }
        if len != expected || payload.len() != len {
            return Err(format!(
                "it holds {} bytes of images where its header says {len} and these images take {expected} (truncated?)",
                payload.len()
            ));
        }
        if crc32fast::hash(payload) != crc {
            return Err("its checksum does not match (corrupt)".into());
        }
        Ok(payload)
    }

    /// Reads `ibl`'s images back (once made) and writes the file, through a temporary name,
    /// then removes the oldest files beyond [`MAX_FILES`]. A failure to write is a warning:
    /// the cache is an optimisation.
    pub(crate) fn store(&self, ctx: &GpuContext, ibl: &IblImages) -> Result<()> {
        let mut payload = Vec::with_capacity(payload_len(ibl));
        read_levels(ctx, &payload_images(ibl), |level| {
            payload.extend_from_slice(level)
        })?;
        let mut file = Vec::with_capacity(ENVELOPE + payload.len());
        file.extend_from_slice(MAGIC);
        file.extend_from_slice(&self.key.to_le_bytes());
        file.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        file.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        file.extend_from_slice(&payload);
        if let Err(e) = crate::output::write_bytes_atomic(&self.path, &file) {
            log::warn!(
                "cannot write {}: {e}; the image-based lighting is not cached",
                self.path.display()
            );
            return Ok(());
        }
        if let Some(dir) = self.path.parent() {
            prune(dir);
        }
        Ok(())
    }
}

/// Whether `entry` is one of this cache's files: named `ibl-<16 hex digits>.bin`, a regular
/// file (not a link), starting with the cache's magic. Nothing else in the folder is removed.
fn is_cache_file(entry: &std::fs::DirEntry) -> bool {
    let name = entry.file_name();
    let name = name.to_string_lossy();
    let well_named = name
        .strip_prefix("ibl-")
        .and_then(|r| r.strip_suffix(".bin"))
        .is_some_and(|key| key.len() == 16 && key.chars().all(|c| c.is_ascii_hexdigit()));
    if !well_named || !entry.file_type().is_ok_and(|t| t.is_file()) {
        return false;
    }
    // Opened without blocking, and regular on the descriptor: a FIFO swapped in since the
    // listing can neither hang this nor pass.
    let mut magic = [0u8; 8];
    crate::files::open_regular(&entry.path())
        .and_then(|(mut f, _)| {
            std::io::Read::read_exact(&mut f, &mut magic).map_err(|source| crate::files::FileError::Io {
                path: entry.path(),
                source,
            })
        })
        .is_ok_and(|()| &magic == MAGIC)
}

/// Removes the oldest of this cache's own files in `dir` beyond [`MAX_FILES`] (best effort).
fn prune(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut files: Vec<(std::time::SystemTime, PathBuf)> = entries
        .filter_map(|e| e.ok())
        .filter(is_cache_file)
        .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
        .collect();
    if files.len() <= MAX_FILES {
        return;
    }
    files.sort();
    for (_, path) in &files[..files.len() - MAX_FILES] {
        let _ = std::fs::remove_file(path);
    }
}

/// Every level of every image in `images` (sampled by fragment shaders before and after),
/// read back to the host and handed to `each` in order, straight from the mapped memory.
fn read_levels(ctx: &GpuContext, images: &[&Image], mut each: impl FnMut(&[u8])) -> Result<()> {
    let sampled = Access::SampledRead(ShaderStage::Fragment).state();
    let mut buffers = Vec::new();
    for (i, image) in images.iter().enumerate() {
        for (level, size) in level_sizes(image).into_iter().enumerate() {
            let buffer = Buffer::new(
                ctx,
                &format!("ibl cache readback {i} level {level}"),
                size as u64,
                BufferUsage::TRANSFER_DST,
                BufferMemory::Readback,
            )?;
            buffers.push((i, level as u32, buffer));
        }
    }
    let mut graph = FrameGraph::new(1, 1);
    let nodes: Vec<ImageNode> = images
        .iter()
        .enumerate()
        .map(|(i, image)| graph.import_image(&format!("ibl cache source {i}"), image, sampled, Some(sampled)))
        .collect();
    for (i, level, buffer) in &buffers {
        let source = nodes[*i];
        let mut target = graph.import_buffer(
            "ibl cache readback",
            buffer,
            SyncState::UNDEFINED,
            Some(Access::HostRead.state()),
        );
        graph
            .pass("ibl cache readback", QueueType::Transfer)
            .read(source, Access::TransferSrc)
            .write(&mut target, Access::TransferDst)
            .record(move |pass| {
                pass.copy_level_to_buffer(source, *level, buffer);
                Ok(())
            });
    }
    graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
    for (_, _, buffer) in &buffers {
        each(buffer.read());
    }
    Ok(())
}

/// Copies `payload` (levels in [`payload_images`] order) into `ibl`'s images.
fn upload_levels(ctx: &GpuContext, ibl: &IblImages, payload: &[u8]) -> Result<()> {
    let staging = Buffer::with_data(ctx, "ibl cache staging", payload, BufferUsage::TRANSFER_SRC)?;
    let sampled = Access::SampledRead(ShaderStage::Fragment).state();
    let mut graph = FrameGraph::new(1, 1);
    let staged = graph.import_buffer("ibl cache staging", &staging, SyncState::UNDEFINED, None);
    let mut offset = 0u64;
    for (i, image) in payload_images(ibl).into_iter().enumerate() {
        let target = graph.import_image(
            &format!("ibl cache target {i}"),
            image,
            SyncState::UNDEFINED,
            Some(sampled),
        );
        let mut written = target;
        let offsets: Vec<u64> = level_sizes(image)
            .into_iter()
            .map(|size| {
                let at = offset;
                offset += size as u64;
                at
            })
            .collect();
        graph
            .pass("ibl cache upload", QueueType::Transfer)
            .read(staged, Access::TransferSrc)
            .write(&mut written, Access::TransferDst)
            .record(move |pass| {
                let buffer = pass.buffer(staged);
                for (level, &at) in offsets.iter().enumerate() {
                    pass.copy_buffer_to_image(buffer, at, target, level as u32);
                }
                Ok(())
            });
    }
    graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file as `store` writes it, for `key` and `payload`.
    fn file(key: u64, payload: &[u8]) -> Vec<u8> {
        let mut file = Vec::new();
        file.extend_from_slice(MAGIC);
        file.extend_from_slice(&key.to_le_bytes());
        file.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        file.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
        file.extend_from_slice(payload);
        file
    }

    /// Each field that decides reuse, changed alone, refuses the file with its reason.
    #[test]
    fn each_header_field_alone_decides_reuse() {
        let cache = IblCacheFile {
            path: PathBuf::from("ibl-test.bin"),
            key: 0x1234_5678_9abc_def0,
        };
        let payload: Vec<u8> = (0..64u8).collect();
        let good = file(cache.key, &payload);
        assert_eq!(cache.check(&good, payload.len()).unwrap(), &payload[..]);
        let rows: [(&str, Vec<u8>, usize, &str); 6] = [
            (
                "magic",
                {
                    let mut f = good.clone();
                    f[3] ^= 1;
                    f
                },
                64,
                "bad magic",
            ),
            (
                "key",
                file(cache.key ^ 1, &payload),
                64,
                "another environment or device",
            ),
            (
                "declared length",
                {
                    let mut f = good.clone();
                    f[16] ^= 1;
                    f
                },
                64,
                "header says",
            ),
            ("expected length", good.clone(), 65, "these images take 65"),
            (
                "truncated payload",
                good[..good.len() - 1].to_vec(),
                64,
                "truncated",
            ),
            (
                "checksum",
                {
                    let mut f = good.clone();
                    f[24] ^= 1;
                    f
                },
                64,
                "corrupt",
            ),
        ];
        for (field, bytes, expected, reason) in rows {
            let e = cache.check(&bytes, expected).expect_err(field);
            assert!(e.contains(reason), "{field}: {e}");
        }
    }
}
