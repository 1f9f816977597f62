//! A `VkPipelineCache` kept on disk between runs, so that a real GPU's driver compiles each
//! pipeline once rather than per process. The file is lightshow's envelope — a magic, the
//! payload's length and its CRC-32 — around the driver's cache data, whose Vulkan header
//! (size, version, vendor, device, `pipelineCacheUUID`) must match this device. A file that
//! is missing, truncated, corrupt or from another device or driver is ignored with a warning
//! and replaced when the context drops; it is never fatal. Writes go through a temporary
//! name and a rename.
//!
//! The file lives in `$LIGHTSHOW_PIPELINE_CACHE_DIR`, else `$XDG_CACHE_HOME/lightshow`, else
//! `~/.cache/lightshow`, named after the vendor and device IDs;
//! `LIGHTSHOW_PIPELINE_CACHE_DIR=off` turns it off. (On lavapipe the driver's data is small:
//! Mesa keeps its compiled shaders in its own disk cache, `MESA_SHADER_CACHE_DIR`.)

use std::path::{Path, PathBuf};

use ash::vk;

use super::context::DeviceShared;
use crate::error::{Result, vk_error};

const MAGIC: &[u8; 8] = b"LSPIPE\0\x01";
const ENVELOPE: usize = 8 + 8 + 4;
/// The largest pipeline cache file read (lavapipe's for every pipeline of the suite is some
/// 30 MiB); a larger one is ignored and rewritten.
const MAX_FILE_BYTES: u64 = 256 << 20;

/// The directory cache files go in, from the environment (see the module docs); `None`
/// when turned off or when there is no home directory.
pub fn default_dir() -> Option<PathBuf> {
    let var = std::env::var_os;
    dir_from(
        var("LIGHTSHOW_PIPELINE_CACHE_DIR"),
        var("XDG_CACHE_HOME"),
        var("HOME"),
    )
}

/// [`default_dir`] from the three variables' values.
fn dir_from(
    own: Option<std::ffi::OsString>,
    xdg: Option<std::ffi::OsString>,
    home: Option<std::ffi::OsString>,
) -> Option<PathBuf> {
    match own {
        // Empty is off too: never the current folder.
        Some(v) if v == "off" || v.is_empty() => None,
        Some(v) => Some(PathBuf::from(v)),
        None => xdg
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
            .or_else(|| home.map(|h| PathBuf::from(h).join(".cache")))
            .map(|d| d.join("lightshow")),
    }
}

/// What a cache file must match: the device's identity as the Vulkan header records it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CacheIdentity {
    /// `VkPhysicalDeviceProperties::vendorID`.
    pub vendor_id: u32,
    /// `VkPhysicalDeviceProperties::deviceID`.
    pub device_id: u32,
    /// `VkPhysicalDeviceProperties::pipelineCacheUUID`.
    pub uuid: [u8; 16],
}

/// The driver's cache data in `file`, or why the file cannot be used.
pub fn check_file(file: &[u8], identity: &CacheIdentity) -> std::result::Result<Vec<u8>, String> {
    if file.len() < ENVELOPE || &file[..8] != MAGIC {
        return Err("it is not a lightshow pipeline cache (bad magic or too short)".into());
    }
    let len = u64::from_le_bytes(file[8..16].try_into().expect("8 bytes")) as usize;
    let crc = u32::from_le_bytes(file[16..20].try_into().expect("4 bytes"));
    let payload = &file[ENVELOPE..];
    if payload.len() != len {
        return Err(format!(
            "it holds {} bytes of data where its header says {len} (truncated?)",
            payload.len()
        ));
    }
    if crc32fast::hash(payload) != crc {
        return Err("its checksum does not match (corrupt)".into());
    }
    // The Vulkan header: length, version (ONE), vendor, device, UUID.
    if payload.len() < 32 {
        return Err("its Vulkan header is short".into());
    }
    let word = |i: usize| u32::from_le_bytes(payload[i..i + 4].try_into().expect("4 bytes"));
    let (header_len, version, vendor, device) = (word(0), word(4), word(8), word(12));
    if header_len < 32
        || header_len as usize > payload.len()
        || version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32
    {
        return Err(format!(
            "its Vulkan header is malformed (length {header_len}, version {version})"
        ));
    }
    if vendor != identity.vendor_id || device != identity.device_id || payload[16..32] != identity.uuid {
        return Err(format!(
            "it was written for another device or driver (vendor {vendor:#x}, device {device:#x})"
        ));
    }
    Ok(payload.to_vec())
}

/// `data` in lightshow's envelope.
pub fn wrap(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(ENVELOPE + data.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(data.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(data).to_le_bytes());
    out.extend_from_slice(data);
    out
}

/// The device's cache, and the file it came from and goes back to.
pub(crate) struct PipelineCache {
    pub(crate) handle: vk::PipelineCache,
    pub(crate) path: Option<PathBuf>,
    pub(crate) identity: CacheIdentity,
    loaded: usize,
}

impl PipelineCache {
    /// Opens the cache for `shared`'s device from `dir` (none: an in-memory cache only).
    pub(crate) fn open(shared: &DeviceShared, dir: Option<&Path>) -> Result<Self> {
        // SAFETY: a plain query.
        let props = unsafe {
            shared
                .instance
                .instance
                .get_physical_device_properties(shared.physical)
        };
        let identity = CacheIdentity {
            vendor_id: props.vendor_id,
            device_id: props.device_id,
            uuid: props.pipeline_cache_uuid,
        };
        let path = dir.map(|d| {
            d.join(format!(
                "pipelines-{:04x}-{:04x}-{}.bin",
                identity.vendor_id,
                identity.device_id,
                identity
                    .uuid
                    .iter()
                    .map(|b| format!("{b:02x}"))
                    .collect::<String>()
            ))
        });
        let mut rejected = false;
        let initial = match &path {
            Some(p) => match crate::files::read_regular(p, MAX_FILE_BYTES, "a pipeline cache's limit") {
                Ok(bytes) => match check_file(&bytes, &identity) {
                    Ok(data) => data,
                    Err(why) => {
                        log::warn!(
                            "ignoring pipeline cache {}: {why}; it will be rewritten",
                            p.display()
                        );
                        rejected = true;
                        Vec::new()
                    }
                },
                Err(crate::files::FileError::Io { source, .. })
                    if source.kind() == std::io::ErrorKind::NotFound =>
                {
                    Vec::new()
                }
                Err(e) => {
                    log::warn!("ignoring pipeline cache: {e}; it will be rewritten");
                    rejected = true;
                    Vec::new()
                }
            },
            None => Vec::new(),
        };
        let info = vk::PipelineCacheCreateInfo::default().initial_data(&initial);
        // SAFETY: the data passed the header checks; the driver validates it further and
        // starts empty when it is incompatible.
        let handle = match unsafe { shared.device.create_pipeline_cache(&info, None) } {
            Ok(h) => h,
            Err(e) if !initial.is_empty() => {
                log::warn!("the driver refused the pipeline cache data ({e}); starting empty");
                // SAFETY: as above, with no initial data.
                unsafe {
                    shared
                        .device
                        .create_pipeline_cache(&vk::PipelineCacheCreateInfo::default(), None)
                }
                .map_err(vk_error("vkCreatePipelineCache"))?
            }
            Err(e) => return Err(vk_error("vkCreatePipelineCache")(e)),
        };
        Ok(Self {
            handle,
            path,
            identity,
            // A rejected file is rewritten even when nothing new was compiled.
            loaded: if rejected { usize::MAX } else { initial.len() },
        })
    }

    /// Writes the cache back when it grew, then destroys it. Failures are warnings.
    pub(crate) fn close(&mut self, shared: &DeviceShared) {
        // SAFETY: no pipeline creation is in flight (the context is being dropped).
        unsafe {
            if let Some(path) = &self.path {
                match shared.device.get_pipeline_cache_data(self.handle) {
                    Ok(data) if data.len() != self.loaded => {
                        // As every output: a random, exclusive temporary renamed into place.
                        if let Err(e) = crate::output::write_bytes_atomic(path, &wrap(&data)) {
                            log::warn!("could not save the pipeline cache {}: {e}", path.display());
                        }
                    }
                    Ok(_) => {}
                    Err(e) => log::warn!("could not read the pipeline cache back: {e}"),
                }
            }
            shared.device.destroy_pipeline_cache(self.handle, None);
        }
        self.handle = vk::PipelineCache::null();
    }
}

impl super::GpuContext {
    /// The pipeline cache file this context loads and saves (none when turned off).
    pub fn pipeline_cache_path(&self) -> Option<&Path> {
        self.pipeline_cache.path.as_deref()
    }

    /// The device identity a pipeline cache file must carry.
    pub fn pipeline_cache_identity(&self) -> CacheIdentity {
        self.pipeline_cache.identity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ID: CacheIdentity = CacheIdentity {
        vendor_id: 0x10005,
        device_id: 0,
        uuid: [7; 16],
    };

    fn driver_data(id: &CacheIdentity) -> Vec<u8> {
        let mut d = Vec::new();
        d.extend_from_slice(&32u32.to_le_bytes());
        d.extend_from_slice(&1u32.to_le_bytes());
        d.extend_from_slice(&id.vendor_id.to_le_bytes());
        d.extend_from_slice(&id.device_id.to_le_bytes());
        d.extend_from_slice(&id.uuid);
        d.extend_from_slice(b"the driver's own bytes");
        d
    }

    #[test]
    fn the_cache_folder_follows_the_environment() {
        let os = |s: &str| Some(std::ffi::OsString::from(s));
        assert_eq!(dir_from(os("off"), os("/x"), os("/h")), None);
        assert_eq!(
            dir_from(os(""), os("/x"), os("/h")),
            None,
            "empty must be off, not the current folder"
        );
        assert_eq!(dir_from(os("/c"), os("/x"), os("/h")), Some(PathBuf::from("/c")));
        assert_eq!(
            dir_from(None, os("/x"), os("/h")),
            Some(PathBuf::from("/x/lightshow"))
        );
        assert_eq!(
            dir_from(None, os(""), os("/h")),
            Some(PathBuf::from("/h/.cache/lightshow"))
        );
        assert_eq!(dir_from(None, None, None), None);
    }

    #[test]
    fn a_good_file_gives_back_the_drivers_data() {
        let data = driver_data(&ID);
        assert_eq!(check_file(&wrap(&data), &ID).unwrap(), data);
    }

    /// Each field that decides reuse, changed alone in an otherwise good file, refuses it: a
    /// comparison dropped from `check_file` fails its row.
    #[test]
    fn each_header_field_alone_decides_reuse() {
        let data = driver_data(&ID);
        let good = wrap(&data);
        assert!(check_file(&good, &ID).is_ok());
        type Edit = fn(&mut Vec<u8>);
        // (field, the edit on the whole file, the reason given)
        let rows: [(&str, Edit, &str); 9] = [
            ("magic", |f| f[0] ^= 1, "magic"),
            ("envelope length", |f| f[8] ^= 1, "truncated"),
            ("checksum", |f| f[16] ^= 1, "corrupt"),
            ("Vulkan header length", |f| f[ENVELOPE] = 16, "malformed"),
            ("Vulkan header version", |f| f[ENVELOPE + 4] = 2, "malformed"),
            ("vendor id", |f| f[ENVELOPE + 8] ^= 1, "another device"),
            ("device id", |f| f[ENVELOPE + 12] ^= 1, "another device"),
            ("UUID first byte", |f| f[ENVELOPE + 16] ^= 1, "another device"),
            ("UUID last byte", |f| f[ENVELOPE + 31] ^= 1, "another device"),
        ];
        for (field, edit, reason) in rows {
            let mut file = good.clone();
            edit(&mut file);
            // Re-seal the envelope when the edit is inside the driver's data, so that only
            // the field itself differs (not the checksum too).
            if field.starts_with("Vulkan") || field.contains("id") || field.starts_with("UUID") {
                file = wrap(&file[ENVELOPE..]);
            }
            let e = check_file(&file, &ID).expect_err(field);
            assert!(e.contains(reason), "{field}: {e}");
        }
    }

    #[test]
    fn corrupt_truncated_and_foreign_files_are_refused_with_a_reason() {
        let good = wrap(&driver_data(&ID));
        let mut flipped = good.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 1;
        assert!(check_file(&flipped, &ID).unwrap_err().contains("corrupt"));
        assert!(
            check_file(&good[..good.len() - 5], &ID)
                .unwrap_err()
                .contains("truncated")
        );
        assert!(check_file(&good[..10], &ID).unwrap_err().contains("magic"));
        assert!(check_file(b"garbage garbage garbage", &ID).is_err());
        let other = CacheIdentity { uuid: [8; 16], ..ID };
        assert!(
            check_file(&wrap(&driver_data(&other)), &ID)
                .unwrap_err()
                .contains("another device")
        );
        let mut bad_header = driver_data(&ID);
        bad_header[4] = 9;
        assert!(
            check_file(&wrap(&bad_header), &ID)
                .unwrap_err()
                .contains("malformed")
        );
    }
}
