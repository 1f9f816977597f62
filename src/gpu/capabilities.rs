//! What a device can do, queried once: optional features are enabled only where present.

use ash::vk;

/// Storage buffers the mesh shaders read in one stage (descriptor set 0 of
/// `render::mesh_pipelines`: views, objects, materials, lights, fog, skin vertices, morph
/// deltas, joint matrices, morph weights, the draw list). Vulkan guarantees only 4 per stage;
/// desktop drivers offer far more, lavapipe 32.
pub const STORAGE_BUFFERS_PER_STAGE: u32 = 10;

/// Optional features, formats and limits lightshow uses, as reported by one device.
#[derive(Debug, Clone, PartialEq)]
pub struct Capabilities {
    /// `dynamicRendering` (required).
    pub dynamic_rendering: bool,
    /// `synchronization2` (required).
    pub synchronization2: bool,
    /// `maintenance4` (mandatory in 1.3; relaxes vertex-output/fragment-input matching, so
    /// shader variants may leave an interpolant unread).
    pub maintenance4: bool,
    /// `samplerAnisotropy` (optional: samplers fall back to isotropic filtering).
    pub sampler_anisotropy: bool,
    /// `maxSamplerAnisotropy`.
    pub max_sampler_anisotropy: f32,
    /// `shaderClipDistance` (optional: needed for mirror clip planes).
    pub shader_clip_distance: bool,
    /// `maxClipDistances`.
    pub max_clip_distances: u32,
    /// `fillModeNonSolid` (optional: wireframe debugging).
    pub fill_mode_non_solid: bool,
    /// `shaderStorageImageExtendedFormats` (optional: storage images of formats such as
    /// RGBA16 UNORM, used by the downsample pass for 16-bit mip chains).
    pub storage_image_extended_formats: bool,
    /// `maxImageDimension2D`: the largest render target side.
    pub max_image_dimension_2d: u32,
    /// `maxPerStageDescriptorStorageBuffers` (Vulkan guarantees 4; the mesh shaders need
    /// [`STORAGE_BUFFERS_PER_STAGE`]).
    pub max_per_stage_storage_buffers: u32,
    /// `maxImageDimension3D`.
    pub max_image_dimension_3d: u32,
    /// `maxPushConstantsSize` in bytes.
    pub max_push_constants_size: u32,
    /// `subTexelPrecisionBits`.
    pub sub_texel_precision_bits: u32,
    /// `mipmapPrecisionBits`.
    pub mipmap_precision_bits: u32,
    /// `subPixelPrecisionBits` (rasterizer vertex snapping).
    pub sub_pixel_precision_bits: u32,
    /// Depth-stencil attachment format, if any with stencil (D24S8 preferred, then D32S8).
    pub depth_stencil_format: Option<vk::Format>,
    /// Whether R8G8B8A8_UNORM supports linear-filtered blits (mip generation by blit).
    pub rgba8_linear_blit: bool,
    /// Queue family with graphics (and so transfer) support.
    pub graphics_queue_family: Option<u32>,
    /// `timestampValidBits` of that family (0: no timestamps).
    pub timestamp_valid_bits: u32,
    /// `indexTypeUint8` of VK_EXT_index_type_uint8 (optional: without it 8-bit indices are
    /// widened to 16 bits).
    pub index_type_uint8: bool,
    /// `timestampPeriod` in nanoseconds per tick.
    pub timestamp_period: f32,
    /// `maxMemoryAllocationSize` (Vulkan 1.1): the largest single allocation.
    pub max_memory_allocation_size: u64,
    /// The size of the largest device-local memory heap (on a CPU driver, host memory).
    pub largest_device_heap: u64,
}

/// A device as the loader reports it.
#[derive(Debug, Clone)]
pub struct DeviceInfo {
    /// Position in the loader's enumeration (what `LIGHTSHOW_DEVICE=<index>` selects).
    pub index: usize,
    /// `deviceName`.
    pub name: String,
    /// Discrete, integrated, virtual, CPU or other.
    pub device_type: vk::PhysicalDeviceType,
    /// `apiVersion`.
    pub api_version: u32,
    /// Driver name and info, e.g. `llvmpipe / Mesa 22.3.6 (LLVM 15.0.6)`.
    pub driver: String,
    /// `driverID` as Vulkan spells it without its prefix, e.g. `MESA_LLVMPIPE`.
    pub driver_id: String,
    /// `driverName`, e.g. `llvmpipe`.
    pub driver_name: String,
    /// `driverInfo`, e.g. `Mesa 22.3.6 (LLVM 15.0.6)`.
    pub driver_info: String,
    /// What lightshow would enable and use.
    pub capabilities: Capabilities,
}

impl DeviceInfo {
    /// `apiVersion` as `major.minor.patch`.
    pub fn vulkan_version(&self) -> String {
        format!(
            "{}.{}.{}",
            vk::api_version_major(self.api_version),
            vk::api_version_minor(self.api_version),
            vk::api_version_patch(self.api_version)
        )
    }
}

impl Capabilities {
    /// The anisotropy a sampler asking for `requested` gets: 1 without `samplerAnisotropy`,
    /// else clamped to `maxSamplerAnisotropy`.
    pub fn clamp_anisotropy(&self, requested: f32) -> f32 {
        if requested <= 1.0 || !self.sampler_anisotropy {
            1.0
        } else {
            requested.min(self.max_sampler_anisotropy)
        }
    }
}

impl DeviceInfo {
    pub(crate) fn query(instance: &ash::Instance, pd: vk::PhysicalDevice, index: usize) -> Self {
        let mut v11 = vk::PhysicalDeviceVulkan11Properties::default();
        let mut v12 = vk::PhysicalDeviceVulkan12Properties::default();
        let mut props2 = vk::PhysicalDeviceProperties2::default()
            .push_next(&mut v11)
            .push_next(&mut v12);
        let mut v13_features = vk::PhysicalDeviceVulkan13Features::default();
        let mut uint8 = vk::PhysicalDeviceIndexTypeUint8FeaturesEXT::default();
        // SAFETY: `pd` came from this instance.
        let has_uint8 = unsafe { instance.enumerate_device_extension_properties(pd) }
            .unwrap_or_default()
            .iter()
            .any(|e| {
                e.extension_name_as_c_str()
                    .is_ok_and(|n| n == ash::ext::index_type_uint8::NAME)
            });
        let mut features2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut v13_features);
        if has_uint8 {
            features2 = features2.push_next(&mut uint8);
        }
        // SAFETY: `pd` came from this instance; the out-structs are valid chains.
        let (families, memory) = unsafe {
            instance.get_physical_device_properties2(pd, &mut props2);
            instance.get_physical_device_features2(pd, &mut features2);
            (
                instance.get_physical_device_queue_family_properties(pd),
                instance.get_physical_device_memory_properties(pd),
            )
        };
        let largest_device_heap = memory.memory_heaps[..memory.memory_heap_count as usize]
            .iter()
            .filter(|h| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
            .map(|h| h.size)
            .max()
            .unwrap_or(0);
        let props = props2.properties;
        let features = features2.features;
        let limits = props.limits;
        let graphics = families
            .iter()
            .position(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS))
            .map(|i| i as u32);
        let format_features = |format| {
            // SAFETY: plain query on a valid physical device.
            unsafe { instance.get_physical_device_format_properties(pd, format) }.optimal_tiling_features
        };
        let depth_stencil_format = [vk::Format::D24_UNORM_S8_UINT, vk::Format::D32_SFLOAT_S8_UINT]
            .into_iter()
            .find(|&f| format_features(f).contains(vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT));
        let rgba8 = format_features(vk::Format::R8G8B8A8_UNORM);
        let driver_name = v12
            .driver_name_as_c_str()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let driver_info = v12
            .driver_info_as_c_str()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let driver = format!("{driver_name} / {driver_info}");
        let driver_id = format!("{:?}", v12.driver_id);
        let capabilities = Capabilities {
            dynamic_rendering: v13_features.dynamic_rendering == vk::TRUE,
            synchronization2: v13_features.synchronization2 == vk::TRUE,
            maintenance4: v13_features.maintenance4 == vk::TRUE,
            sampler_anisotropy: features.sampler_anisotropy == vk::TRUE,
            max_sampler_anisotropy: limits.max_sampler_anisotropy,
            shader_clip_distance: features.shader_clip_distance == vk::TRUE,
            max_clip_distances: limits.max_clip_distances,
            fill_mode_non_solid: features.fill_mode_non_solid == vk::TRUE,
            storage_image_extended_formats: features.shader_storage_image_extended_formats == vk::TRUE,
            max_image_dimension_2d: limits.max_image_dimension2_d,
            max_per_stage_storage_buffers: limits.max_per_stage_descriptor_storage_buffers,
            max_image_dimension_3d: limits.max_image_dimension3_d,
            max_push_constants_size: limits.max_push_constants_size,
            sub_texel_precision_bits: limits.sub_texel_precision_bits,
            mipmap_precision_bits: limits.mipmap_precision_bits,
            sub_pixel_precision_bits: limits.sub_pixel_precision_bits,
            depth_stencil_format,
            rgba8_linear_blit: rgba8.contains(
                vk::FormatFeatureFlags::BLIT_SRC
                    | vk::FormatFeatureFlags::BLIT_DST
                    | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR,
            ),
            graphics_queue_family: graphics,
            timestamp_valid_bits: graphics.map_or(0, |g| families[g as usize].timestamp_valid_bits),
            timestamp_period: limits.timestamp_period,
            index_type_uint8: has_uint8 && uint8.index_type_uint8 == vk::TRUE,
            max_memory_allocation_size: v11.max_memory_allocation_size,
            largest_device_heap,
        };
        Self {
            index,
            name: props
                .device_name_as_c_str()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            device_type: props.device_type,
            api_version: props.api_version,
            driver,
            driver_id,
            driver_name,
            driver_info,
            capabilities,
        }
    }

    /// The driver's version as `major.minor.patch`, read from the first dotted number in
    /// `driverInfo` (`Mesa 22.3.6 (LLVM 15.0.6)` gives 22.3.6; a missing part is 0).
    pub fn driver_version(&self) -> Option<semver::Version> {
        parse_driver_version(&self.driver_info)
    }

    /// `apiVersion` as `major.minor.patch`.
    pub fn api_version_string(&self) -> String {
        let v = self.api_version;
        format!(
            "{}.{}.{}",
            vk::api_version_major(v),
            vk::api_version_minor(v),
            vk::api_version_patch(v)
        )
    }

    /// Whether the device is a CPU implementation (lavapipe, SwiftShader).
    pub fn is_cpu(&self) -> bool {
        self.device_type == vk::PhysicalDeviceType::CPU
    }

    /// Human-readable device type.
    pub fn device_type_name(&self) -> &'static str {
        match self.device_type {
            vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
            vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
            vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
            vk::PhysicalDeviceType::CPU => "CPU",
            _ => "other",
        }
    }

    /// What this device lacks for lightshow (Vulkan 1.3, dynamic rendering,
    /// synchronization2, a graphics queue, storage buffers enough for the mesh shaders), or
    /// `None` when it is usable.
    pub fn unusable_reason(&self) -> Option<String> {
        let caps = &self.capabilities;
        if self.api_version < vk::API_VERSION_1_3 {
            Some(format!("Vulkan {} < 1.3", self.api_version_string()))
        } else if !caps.dynamic_rendering || !caps.synchronization2 {
            Some("no dynamicRendering/synchronization2".into())
        } else if caps.graphics_queue_family.is_none() {
            Some("no graphics queue".into())
        } else if caps.max_per_stage_storage_buffers < STORAGE_BUFFERS_PER_STAGE {
            Some(format!(
                "maxPerStageDescriptorStorageBuffers {} < {STORAGE_BUFFERS_PER_STAGE} (the mesh shaders read that many storage buffers)",
                caps.max_per_stage_storage_buffers
            ))
        } else {
            None
        }
    }

    /// Preference when no selector is given: lower is better.
    pub(crate) fn preference(&self) -> u32 {
        match self.device_type {
            vk::PhysicalDeviceType::DISCRETE_GPU => 0,
            vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
            vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
            vk::PhysicalDeviceType::CPU => 3,
            _ => 4,
        }
    }

    /// Whether `selector` (an enumeration index, or a case-insensitive name substring) names
    /// this device.
    pub fn matches(&self, selector: &str) -> bool {
        match selector.trim().parse::<usize>() {
            Ok(index) => index == self.index,
            Err(_) => self.name.to_lowercase().contains(&selector.trim().to_lowercase()),
        }
    }
}

/// The first dotted number in a driver description, as a version (`535.104.05` gives
/// 535.104.5, `1.2` gives 1.2.0).
pub fn parse_driver_version(info: &str) -> Option<semver::Version> {
    info.split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .find(|token| token.contains('.') && token.starts_with(|c: char| c.is_ascii_digit()))
        .and_then(|token| {
            let mut parts = token.split('.').filter(|p| !p.is_empty()).map(str::parse::<u64>);
            let major = parts.next()?.ok()?;
            let minor = parts.next().unwrap_or(Ok(0)).ok()?;
            let patch = parts.next().unwrap_or(Ok(0)).ok()?;
            Some(semver::Version::new(major, minor, patch))
        })
}

#[cfg(test)]
mod tests {
    use super::parse_driver_version;

    #[test]
    fn driver_versions_are_read_from_driver_info() {
        let v = |s| parse_driver_version(s).map(|v| v.to_string());
        assert_eq!(v("Mesa 22.3.6 (LLVM 15.0.6)").as_deref(), Some("22.3.6"));
        assert_eq!(v("535.104.05").as_deref(), Some("535.104.5"));
        assert_eq!(v("Mesa 24.1").as_deref(), Some("24.1.0"));
        assert_eq!(v("no version here"), None);
    }
}
