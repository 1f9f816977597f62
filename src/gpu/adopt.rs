//! Adopting an engine's Vulkan device: [`GpuContext::from_raw`] takes the ash handles an
//! engine created (after wgpu-hal's `device_from_raw`), checks they give lightshow what it
//! needs, and with [`Ownership::Borrowed`] never destroys them. lightshow's own allocations
//! (its gpu-allocator, pools, pipelines) stay separate from the engine's and are freed when
//! the context and its resources drop.

use std::ffi::{CStr, CString};
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use super::context::{DeviceShared, GpuContext};
use super::instance::InstanceShared;
use crate::error::{Error, Result, vk_error};
use crate::gpu::capabilities::DeviceInfo;

/// Who destroys adopted handles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ownership {
    /// The engine does, after lightshow's context and every resource made from it are gone.
    Borrowed,
    /// lightshow does, when its context and last resource drop.
    Owned,
}

/// The features the engine enabled at `vkCreateDevice`, as far as lightshow uses them.
#[derive(Debug, Clone, Copy, Default)]
pub struct EnabledFeatures {
    /// `VkPhysicalDeviceFeatures` as enabled (anisotropy, clip distances, … are used only
    /// where enabled).
    pub core: vk::PhysicalDeviceFeatures,
    /// `dynamicRendering` (required).
    pub dynamic_rendering: bool,
    /// `synchronization2` (required).
    pub synchronization2: bool,
    /// `maintenance4` (optional).
    pub maintenance4: bool,
    /// `indexTypeUint8`, with VK_EXT_index_type_uint8 enabled (optional: 8-bit indices are
    /// widened without it).
    pub index_type_uint8: bool,
}

/// An engine's Vulkan objects, for [`GpuContext::from_raw`].
pub struct RawDevice {
    /// The loader entry the instance came from.
    pub entry: ash::Entry,
    /// The instance (Vulkan 1.3).
    pub instance: ash::Instance,
    /// The physical device behind `device`.
    pub physical_device: vk::PhysicalDevice,
    /// The logical device.
    pub device: ash::Device,
    /// A queue family with graphics and compute, and the queue lightshow submits to. The
    /// engine must not use the queue from another thread while lightshow submits.
    pub queue_family_index: u32,
    /// The queue.
    pub queue: vk::Queue,
    /// The instance extensions enabled (with `VK_EXT_debug_utils`, lightshow names its objects
    /// and, when `validation` is set, hears validation messages through its own messenger).
    pub instance_extensions: Vec<CString>,
    /// What was enabled on the device.
    pub features: EnabledFeatures,
    /// The engine enabled the Khronos validation layer on the instance.
    pub validation: bool,
    /// Who destroys the device and the instance.
    pub ownership: Ownership,
}

impl GpuContext {
    /// Adopts an engine's device. Fails, naming each missing item, when the device is not
    /// Vulkan 1.3, lacks `dynamicRendering` or `synchronization2`, or the queue family
    /// cannot do graphics and compute. Optional features lightshow uses (anisotropy, clip
    /// distances, wireframe, extended storage formats) count only where the engine enabled
    /// them, so cases and passes that need them degrade or report them unsupported.
    ///
    /// # Safety
    ///
    /// The handles must be valid and belong together, and stay valid until this context and
    /// every resource made from it are dropped; `features` and `instance_extensions` must say
    /// what was really enabled.
    pub unsafe fn from_raw(raw: RawDevice) -> Result<Self> {
        // SAFETY: the caller vouches for the handles.
        let physical_devices = unsafe { raw.instance.enumerate_physical_devices() }
            .map_err(vk_error("vkEnumeratePhysicalDevices"))?;
        let index = physical_devices
            .iter()
            .position(|&p| p == raw.physical_device)
            .unwrap_or(0);
        let mut info = DeviceInfo::query(&raw.instance, raw.physical_device, index);
        let mut missing = Vec::new();
        if info.api_version < vk::API_VERSION_1_3 {
            missing.push("Vulkan 1.3 (the device reports an older API version)".to_string());
        }
        if !raw.features.dynamic_rendering {
            missing.push("dynamicRendering".to_string());
        }
        if !raw.features.synchronization2 {
            missing.push("synchronization2".to_string());
        }
        // SAFETY: as above.
        let families = unsafe {
            raw.instance
                .get_physical_device_queue_family_properties(raw.physical_device)
        };
        let needed = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
        if !families
            .get(raw.queue_family_index as usize)
            .is_some_and(|f| f.queue_flags.contains(needed))
        {
            missing.push(format!(
                "a graphics and compute queue (family {} is not one)",
                raw.queue_family_index
            ));
        }
        if !missing.is_empty() {
            return Err(Error::AdoptedDeviceUnsuitable { missing });
        }
        // What the engine did not enable is not there, whatever the device could do.
        let enabled = |f: vk::Bool32| f == vk::TRUE;
        let caps = &mut info.capabilities;
        caps.sampler_anisotropy &= enabled(raw.features.core.sampler_anisotropy);
        caps.shader_clip_distance &= enabled(raw.features.core.shader_clip_distance);
        caps.fill_mode_non_solid &= enabled(raw.features.core.fill_mode_non_solid);
        caps.storage_image_extended_formats &=
            enabled(raw.features.core.shader_storage_image_extended_formats);
        caps.maintenance4 &= raw.features.maintenance4;
        caps.index_type_uint8 &= raw.features.index_type_uint8;
        caps.graphics_queue_family = Some(raw.queue_family_index);

        let owned = raw.ownership == Ownership::Owned;
        let has_debug_utils = raw
            .instance_extensions
            .iter()
            .any(|e| e.as_c_str() == ash::ext::debug_utils::NAME as &CStr);
        let instance = InstanceShared::adopt(
            raw.entry,
            raw.instance.clone(),
            has_debug_utils,
            raw.validation,
            owned,
        )?;
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: raw.instance.clone(),
            device: raw.device.clone(),
            physical_device: raw.physical_device,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|source| Error::Allocation {
            what: "allocator".into(),
            source,
        })?;
        let debug_utils = instance
            .debug_utils
            .as_ref()
            .map(|_| ash::ext::debug_utils::Device::new(&raw.instance, &raw.device));
        log::info!(
            "adopted Vulkan device `{}` ({}), {}",
            info.name,
            info.driver,
            if owned { "owned" } else { "borrowed" }
        );
        let shared = Arc::new(DeviceShared {
            instance,
            physical: raw.physical_device,
            device: raw.device,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            queue: Mutex::new(raw.queue),
            queue_family: raw.queue_family_index,
            debug_utils,
            info,
            owned,
        });
        Self::with_device(shared, super::pipeline_cache::default_dir().as_deref())
    }
}
