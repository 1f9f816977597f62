//! The GPU context: device choice, logical device, queue, allocator and command submission.

use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use super::capabilities::{Capabilities, DeviceInfo};
use super::instance::InstanceShared;
use super::pipeline_cache::PipelineCache;
use super::validation::ValidationCanary;
use crate::error::{Error, Result, vk_error};

/// Whether to load the Khronos validation layer (with synchronization validation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Validation {
    /// No validation layer.
    Off,
    /// Validation on; an error when the layer is not installed.
    Required,
    /// Validation on when the layer is installed, with a warning otherwise.
    IfAvailable,
}

/// How to create a [`GpuContext`].
#[derive(Debug, Clone)]
pub struct ContextOptions {
    /// Validation mode. Default: `IfAvailable` in debug builds, `Off` in release builds.
    pub validation: Validation,
    /// Device selector: an enumeration index or a case-insensitive name substring. Default:
    /// the `LIGHTSHOW_DEVICE` environment variable, else the best device (discrete GPU, then
    /// integrated, then virtual, then CPU).
    pub device: Option<String>,
    /// Instance extensions to enable besides lightshow's own (a window's surface
    /// extensions); with any, the device also gets `VK_KHR_swapchain`. Default: none.
    pub instance_extensions: Vec<&'static std::ffi::CStr>,
    /// Where the pipeline cache file lives (see [`super::pipeline_cache`]), and the renderer's
    /// cache of image-based lighting images beside it; `None`: the pipeline cache is kept in
    /// memory only and the lighting images are always made. Default: from
    /// `LIGHTSHOW_PIPELINE_CACHE_DIR`, `XDG_CACHE_HOME` or `~/.cache/lightshow`.
    pub pipeline_cache_dir: Option<std::path::PathBuf>,
}

impl Default for ContextOptions {
    fn default() -> Self {
        Self {
            validation: if cfg!(debug_assertions) {
                Validation::IfAvailable
            } else {
                Validation::Off
            },
            device: std::env::var("LIGHTSHOW_DEVICE")
                .ok()
                .filter(|s| !s.trim().is_empty()),
            instance_extensions: Vec::new(),
            pipeline_cache_dir: super::pipeline_cache::default_dir(),
        }
    }
}

impl ContextOptions {
    /// Options for tests and conformance runs: validation required, device from the
    /// environment.
    pub fn validated() -> Self {
        Self {
            validation: Validation::Required,
            ..Self::default()
        }
    }
}

/// The logical device and what hangs off it. Every GPU resource holds an `Arc` to it, so the
/// device is destroyed only after the last resource, and the instance after the device.
pub(crate) struct DeviceShared {
    pub(crate) instance: Arc<InstanceShared>,
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) device: ash::Device,
    pub(crate) allocator: ManuallyDrop<Mutex<Allocator>>,
    pub(crate) queue: Mutex<vk::Queue>,
    pub(crate) queue_family: u32,
    pub(crate) debug_utils: Option<ash::ext::debug_utils::Device>,
    pub(crate) info: DeviceInfo,
    /// Whether dropping this destroys the device (not when an engine's was adopted; its
    /// allocator, lightshow's own, is freed either way).
    pub(crate) owned: bool,
}

impl DeviceShared {
    /// Gives a Vulkan object a debug name that validation messages and tools show.
    pub(crate) fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(debug_utils) = &self.debug_utils else {
            return;
        };
        let Ok(name) = std::ffi::CString::new(name) else {
            return;
        };
        let info = vk::DebugUtilsObjectNameInfoEXT::default()
            .object_handle(handle)
            .object_name(&name);
        // SAFETY: the handle belongs to this device; naming is advisory.
        if let Err(e) = unsafe { debug_utils.set_debug_utils_object_name(&info) } {
            log::debug!("vkSetDebugUtilsObjectNameEXT failed: {e}");
        }
    }
}

impl Drop for DeviceShared {
    fn drop(&mut self) {
        // SAFETY: this is the last reference; every resource created from the device is gone.
        unsafe {
            let _ = self.device.device_wait_idle();
            ManuallyDrop::drop(&mut self.allocator);
            if self.owned {
                self.device.destroy_device(None);
            }
        }
    }
}

/// A Vulkan 1.3 device with dynamic rendering and synchronization2, its graphics queue, a
/// memory allocator and a command pool. Create one with [`GpuContext::new`].
pub struct GpuContext {
    pub(crate) shared: Arc<DeviceShared>,
    pub(super) command_pool: Mutex<vk::CommandPool>,
    pub(crate) pipeline_cache: PipelineCache,
}

impl GpuContext {
    /// Loads Vulkan, chooses a device and creates the logical device.
    pub fn new(options: &ContextOptions) -> Result<Self> {
        let validation = match options.validation {
            Validation::Off => false,
            Validation::Required => true,
            Validation::IfAvailable => true,
        };
        let extra = &options.instance_extensions;
        let instance = match InstanceShared::new(validation, extra) {
            Err(Error::ValidationLayerMissing) if options.validation == Validation::IfAvailable => {
                log::warn!(
                    "validation layer not installed (sudo apt-get install vulkan-validationlayers); running without it"
                );
                InstanceShared::new(false, extra)?
            }
            other => other?,
        };
        let devices = instance.devices()?;
        if devices.is_empty() {
            return Err(Error::NoDevice);
        }
        let (physical, info) = choose_device(devices, options.device.as_deref())?;
        log::info!(
            "using Vulkan device {} `{}` ({})",
            info.index,
            info.name,
            info.driver
        );
        let shared = create_device(instance, physical, info, !extra.is_empty())?;
        Self::with_device(shared, options.pipeline_cache_dir.as_deref())
    }

    /// The command pool, the pipeline cache (from `cache_dir`) and the context around a
    /// device, created or adopted.
    pub(crate) fn with_device(
        shared: Arc<DeviceShared>,
        cache_dir: Option<&std::path::Path>,
    ) -> Result<Self> {
        let pipeline_cache = PipelineCache::open(&shared, cache_dir)?;
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(shared.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid device and family index.
        let command_pool = unsafe { shared.device.create_command_pool(&pool_info, None) }
            .map_err(vk_error("vkCreateCommandPool"))?;
        Ok(Self {
            shared,
            command_pool: Mutex::new(command_pool),
            pipeline_cache,
        })
    }

    /// Waits until the device has finished all work submitted to it (`vkDeviceWaitIdle`):
    /// for changes to data every frame in flight may read, such as the material buffer.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: a valid device; no queue is used from another thread by lightshow meanwhile
        // (callers hold the renderer mutably).
        unsafe { self.shared.device.device_wait_idle() }.map_err(vk_error("vkDeviceWaitIdle"))
    }

    /// The device in use.
    pub fn device_info(&self) -> &DeviceInfo {
        &self.shared.info
    }

    /// The device's optional features and limits as lightshow sees them.
    pub fn capabilities(&self) -> &Capabilities {
        &self.shared.info.capabilities
    }

    /// Whether the validation layer is loaded.
    pub fn validation_enabled(&self) -> bool {
        self.shared.instance.validation
    }

    /// Counts validation warnings and errors. Clone it to read teardown messages after the
    /// context (and every resource) is dropped.
    pub fn canary(&self) -> ValidationCanary {
        self.shared.instance.canary.clone()
    }

    /// Why a frame of `width`×`height` would not fit, if it would not. A frame's transients
    /// (HDR colour RGBA16F and depth-stencil: 12 bytes a pixel, measured on lavapipe, where
    /// 13000² renders and 13500² fails its allocation) are one allocation, so they must fit
    /// `maxMemoryAllocationSize`. The host then holds the readback, the image and the encoder's
    /// buffers (12 bytes a pixel), and on a CPU device the device memory as well (16 more: an
    /// 11800² showcase peaked at 3.4 GB, 24 bytes a pixel): that must fit the memory available.
    /// (lavapipe's reported 2 GiB heap is not a limit it enforces, so it is not checked.)
    fn frame_memory_problem(&self, width: u32, height: u32) -> Option<String> {
        const TRANSIENT_BYTES_PER_PIXEL: u64 = 12;
        let caps = self.capabilities();
        let pixels = u64::from(width) * u64::from(height);
        let transients = pixels * TRANSIENT_BYTES_PER_PIXEL;
        let text = crate::files::bytes_text;
        if caps.max_memory_allocation_size > 0 && transients > caps.max_memory_allocation_size {
            return Some(format!(
                "its transients take about {} in one allocation ({TRANSIENT_BYTES_PER_PIXEL} bytes a pixel), over `{}`'s maxMemoryAllocationSize of {}: render a smaller image",
                text(transients),
                self.shared.info.name,
                text(caps.max_memory_allocation_size)
            ));
        }
        let host_bytes_per_pixel = if self.shared.info.device_type == vk::PhysicalDeviceType::CPU {
            28
        } else {
            12
        };
        let host = pixels * host_bytes_per_pixel;
        match available_memory() {
            Some(available) if host > available => Some(format!(
                "it needs about {} of host memory ({host_bytes_per_pixel} bytes a pixel) where {} is available: render a smaller image",
                text(host),
                text(available)
            )),
            _ => None,
        }
    }

    /// Checks that a `width`×`height` render target is allowed: not empty, within
    /// `maxImageDimension2D`, and with an estimate of the frame's memory that fits the
    /// device's allocation limit and heap.
    pub fn check_image_size(&self, width: u32, height: u32) -> Result<()> {
        let limit = self.capabilities().max_image_dimension_2d;
        let reason = if width == 0 || height == 0 {
            Some("width and height must be at least 1".to_string())
        } else if width > limit || height > limit {
            Some(format!(
                "over the device limit maxImageDimension2D = {limit} of `{}`",
                self.shared.info.name
            ))
        } else {
            self.frame_memory_problem(width, height)
        };
        match reason {
            Some(reason) => Err(Error::InvalidSize {
                width,
                height,
                reason,
            }),
            None => Ok(()),
        }
    }
}

impl Drop for GpuContext {
    fn drop(&mut self) {
        self.pipeline_cache.close(&self.shared);
        let pool = *self.command_pool.get_mut().unwrap_or_else(|e| e.into_inner());
        // SAFETY: every submission was waited on, so no buffer from the pool is pending.
        unsafe {
            let _ = self.shared.device.device_wait_idle();
            self.shared.device.destroy_command_pool(pool, None);
        }
    }
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuContext")
            .field("device", &self.shared.info.name)
            .field("validation", &self.validation_enabled())
            .finish()
    }
}

fn choose_device(
    devices: Vec<(vk::PhysicalDevice, DeviceInfo)>,
    selector: Option<&str>,
) -> Result<(vk::PhysicalDevice, DeviceInfo)> {
    let describe = |devices: &[(vk::PhysicalDevice, DeviceInfo)]| {
        devices
            .iter()
            .map(|(_, d)| match d.unusable_reason() {
                Some(why) => format!("{}: {} (unusable: {why})", d.index, d.name),
                None => format!("{}: {}", d.index, d.name),
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let available = describe(&devices);
    let mut candidates: Vec<_> = devices
        .into_iter()
        .filter(|(_, d)| selector.is_none_or(|s| d.matches(s)) && d.unusable_reason().is_none())
        .collect();
    candidates.sort_by_key(|(_, d)| (d.preference(), d.index));
    candidates
        .into_iter()
        .next()
        .ok_or_else(|| Error::DeviceNotFound {
            selector: selector.unwrap_or("(any)").to_string(),
            available,
        })
}

fn create_device(
    instance: Arc<InstanceShared>,
    physical: vk::PhysicalDevice,
    info: DeviceInfo,
    swapchain: bool,
) -> Result<Arc<DeviceShared>> {
    let caps = &info.capabilities;
    let queue_family = caps
        .graphics_queue_family
        .expect("checked by DeviceInfo::unusable_reason");
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(queue_family)
        .queue_priorities(&priorities)];
    // Optional features are enabled only where the device reports them.
    let core = vk::PhysicalDeviceFeatures::default()
        .sampler_anisotropy(caps.sampler_anisotropy)
        .shader_clip_distance(caps.shader_clip_distance)
        .fill_mode_non_solid(caps.fill_mode_non_solid)
        .shader_storage_image_extended_formats(caps.storage_image_extended_formats);
    let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
        .dynamic_rendering(true)
        .synchronization2(true)
        .maintenance4(caps.maintenance4);
    let mut uint8 = vk::PhysicalDeviceIndexTypeUint8FeaturesEXT::default().index_type_uint8(true);
    let mut features = vk::PhysicalDeviceFeatures2::default()
        .features(core)
        .push_next(&mut v13);
    let mut extensions = Vec::new();
    if swapchain {
        // SAFETY: a plain query of a device of this instance.
        let available = unsafe { instance.instance.enumerate_device_extension_properties(physical) }
            .map_err(vk_error("vkEnumerateDeviceExtensionProperties"))?;
        if !available.iter().any(|e| {
            e.extension_name_as_c_str()
                .is_ok_and(|n| n == ash::khr::swapchain::NAME)
        }) {
            return Err(Error::Unsupported {
                device: info.name.clone(),
                what: "VK_KHR_swapchain, to present to a window".into(),
            });
        }
        extensions.push(ash::khr::swapchain::NAME.as_ptr());
    }
    if caps.index_type_uint8 {
        features = features.push_next(&mut uint8);
        extensions.push(ash::ext::index_type_uint8::NAME.as_ptr());
    }
    let device_info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&extensions)
        .push_next(&mut features);
    let vk_instance = &instance.instance;
    // SAFETY: `physical` belongs to the instance; the create info points at live locals.
    let device = unsafe { vk_instance.create_device(physical, &device_info, None) }
        .map_err(vk_error("vkCreateDevice"))?;
    // SAFETY: family and index were requested at device creation.
    let queue = unsafe { device.get_device_queue(queue_family, 0) };
    let allocator = Allocator::new(&AllocatorCreateDesc {
        instance: vk_instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: Default::default(),
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    });
    let allocator = match allocator {
        Ok(allocator) => allocator,
        Err(source) => {
            // SAFETY: nothing was created from the device yet.
            unsafe { device.destroy_device(None) };
            return Err(Error::Allocation {
                what: "allocator".into(),
                source,
            });
        }
    };
    let debug_utils = instance
        .debug_utils
        .as_ref()
        .map(|_| ash::ext::debug_utils::Device::new(vk_instance, &device));
    Ok(Arc::new(DeviceShared {
        instance,
        physical,
        device,
        allocator: ManuallyDrop::new(Mutex::new(allocator)),
        queue: Mutex::new(queue),
        queue_family,
        debug_utils,
        info,
        owned: true,
    }))
}

/// `MemAvailable` from `/proc/meminfo`, where there is one.
fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
