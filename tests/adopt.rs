//! Adopting an engine's device: the test plays the engine, creating its own instance (with
//! validation and synchronization validation) and device on lavapipe, hands them to
//! `GpuContext::from_raw`, and checks lightshow renders as on its own device, leaves the
//! handles alive and leaks nothing into them.

use std::ffi::{CStr, CString, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};

use ash::vk;
use lightshow::gpu::{ContextOptions, EnabledFeatures, GpuContext, Ownership, RawDevice};
use lightshow::render::{OffscreenTarget, SceneRenderer};

static ENGINE_MESSAGES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "system" fn engine_messenger(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user: *mut c_void,
) -> vk::Bool32 {
    if severity.intersects(
        vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
    ) {
        ENGINE_MESSAGES.fetch_add(1, Ordering::SeqCst);
        // SAFETY: the layer passes a valid callback data pointer.
        let message = unsafe { CStr::from_ptr((*data).p_message) };
        eprintln!("engine's messenger: {}", message.to_string_lossy());
    }
    vk::FALSE
}

/// What the "engine" made; it destroys it itself.
struct Engine {
    entry: ash::Entry,
    instance: ash::Instance,
    debug_utils: ash::ext::debug_utils::Instance,
    messenger: vk::DebugUtilsMessengerEXT,
    physical: vk::PhysicalDevice,
    device: ash::Device,
    family: u32,
    features: EnabledFeatures,
}

impl Engine {
    fn new(synchronization2: bool) -> Self {
        // SAFETY: the test is the only user of the loader here.
        let entry = unsafe { ash::Entry::load() }.expect("a Vulkan loader");
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let extensions = [
            ash::ext::debug_utils::NAME.as_ptr(),
            ash::ext::validation_features::NAME.as_ptr(),
        ];
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut validation = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
        let info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions)
            .push_next(&mut validation);
        // SAFETY: the create info points at live locals.
        let instance = unsafe { entry.create_instance(&info, None) }.expect("an instance with validation");
        let debug_utils = ash::ext::debug_utils::Instance::new(&entry, &instance);
        let messenger_info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
            )
            .pfn_user_callback(Some(engine_messenger));
        // SAFETY: the callback is a static function.
        let messenger = unsafe { debug_utils.create_debug_utils_messenger(&messenger_info, None) }.unwrap();
        // SAFETY: plain queries.
        let physical = unsafe { instance.enumerate_physical_devices() }.unwrap()[0];
        let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
        let family = families
            .iter()
            .position(|f| {
                f.queue_flags
                    .contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
            })
            .unwrap() as u32;
        let features = EnabledFeatures {
            core: vk::PhysicalDeviceFeatures::default()
                .sampler_anisotropy(true)
                .shader_clip_distance(true),
            dynamic_rendering: true,
            synchronization2,
            maintenance4: true,
            // Not enabled here, so 8-bit indices take the widened path on the adopted device.
            index_type_uint8: false,
        };
        let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(synchronization2)
            .maintenance4(true);
        let mut features2 = vk::PhysicalDeviceFeatures2::default()
            .features(features.core)
            .push_next(&mut v13);
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        let device_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .push_next(&mut features2);
        // SAFETY: as above.
        let device = unsafe { instance.create_device(physical, &device_info, None) }.unwrap();
        Self {
            entry,
            instance,
            debug_utils,
            messenger,
            physical,
            device,
            family,
            features,
        }
    }

    fn raw(&self) -> RawDevice {
        RawDevice {
            entry: self.entry.clone(),
            instance: self.instance.clone(),
            physical_device: self.physical,
            device: self.device.clone(),
            queue_family_index: self.family,
            // SAFETY: queue 0 of the family was created.
            queue: unsafe { self.device.get_device_queue(self.family, 0) },
            instance_extensions: vec![CString::from(ash::ext::debug_utils::NAME)],
            features: self.features,
            validation: true,
            ownership: Ownership::Borrowed,
        }
    }

    /// The handles still work: a fence is made, waited on through a submit, and destroyed.
    fn still_alive(&self) {
        // SAFETY: the engine's own handles, used from this thread only.
        unsafe {
            let fence = self
                .device
                .create_fence(&vk::FenceCreateInfo::default(), None)
                .expect("the device is alive");
            let queue = self.device.get_device_queue(self.family, 0);
            self.device
                .queue_submit(queue, &[], fence)
                .expect("the queue is alive");
            self.device.wait_for_fences(&[fence], true, u64::MAX).unwrap();
            self.device.destroy_fence(fence, None);
        }
    }
}

impl Drop for Engine {
    fn drop(&mut self) {
        // SAFETY: lightshow's context is gone; the engine tears down its own objects. Any
        // object lightshow leaked into the device is reported by the layer here.
        unsafe {
            self.device.device_wait_idle().unwrap();
            self.device.destroy_device(None);
            self.debug_utils
                .destroy_debug_utils_messenger(self.messenger, None);
            self.instance.destroy_instance(None);
        }
    }
}

fn showcase(ctx: &GpuContext) -> image::RgbaImage {
    let scene = lightshow::showcase::default_scene();
    let target = OffscreenTarget::new(ctx, 160, 90).unwrap();
    let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
    renderer.render(ctx, &scene, &target).unwrap().0
}

#[test]
fn adopt_an_engines_device_renders_as_lightshows_own() {
    let own = {
        let ctx = GpuContext::new(&ContextOptions::validated()).unwrap();
        showcase(&ctx)
    };
    let engine = Engine::new(true);
    let before = ENGINE_MESSAGES.load(Ordering::SeqCst);
    {
        // SAFETY: the engine's handles outlive the context (dropped at the end of this block).
        let ctx = unsafe { GpuContext::from_raw(engine.raw()) }.expect("an adoptable device");
        assert!(
            ctx.validation_enabled(),
            "lightshow does not hear the engine's validation layer"
        );
        let canary = ctx.canary();
        let adopted = showcase(&ctx);
        let differing = adopted.pixels().zip(own.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing, 0,
            "the adopted device renders the showcase differently on {differing} pixels"
        );
        drop(ctx);
        assert_eq!(
            canary.count(),
            0,
            "validation through lightshow's messenger: {:#?}",
            canary.messages()
        );
    }
    engine.still_alive();
    drop(engine);
    assert_eq!(
        ENGINE_MESSAGES.load(Ordering::SeqCst),
        before,
        "the engine's messenger saw validation messages (leaks at teardown?)"
    );
}

#[test]
fn adopt_names_a_missing_feature() {
    let engine = Engine::new(false);
    // SAFETY: as above; the call fails before using the device.
    let error = unsafe { GpuContext::from_raw(engine.raw()) }.unwrap_err();
    assert!(error.to_string().contains("synchronization2"), "{error}");
    engine.still_alive();
}

/// glTF's 8-bit indices: kept 8-bit on lightshow's own device (lavapipe has
/// VK_EXT_index_type_uint8), widened on the engine's device that did not enable it; both
/// draw the same pixels.
#[test]
fn adopt_without_uint8_indices_widens_them_and_draws_the_same() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb");
    let mut model = lightshow::scene::gltf::GltfModel::load(&file).unwrap();
    model.frame(4.0 / 3.0, 0.0, 0.0);
    let scene = model.scene.clone();
    let draw = |ctx: &GpuContext| {
        let target = OffscreenTarget::new(ctx, 160, 120).unwrap();
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let image = renderer.render(ctx, &scene, &target).unwrap().0;
        (image, renderer.scene_gpu().index_widths())
    };
    let (own, own_widths) = {
        let ctx = GpuContext::new(&ContextOptions::validated()).unwrap();
        assert!(
            ctx.capabilities().index_type_uint8,
            "lavapipe offers indexTypeUint8"
        );
        draw(&ctx)
    };
    assert!(
        own_widths.contains(&lightshow::gpu::IndexWidth::U8),
        "no mesh kept 8-bit indices: {own_widths:?}"
    );
    let engine = Engine::new(true);
    let (adopted, adopted_widths) = {
        // SAFETY: as above.
        let ctx = unsafe { GpuContext::from_raw(engine.raw()) }.unwrap();
        let canary = ctx.canary();
        let out = draw(&ctx);
        drop(ctx);
        assert_eq!(canary.count(), 0, "{:#?}", canary.messages());
        out
    };
    assert!(
        !adopted_widths.contains(&lightshow::gpu::IndexWidth::U8),
        "8-bit indices without the feature"
    );
    assert!(own == adopted, "8-bit and widened indices draw different pixels");
}
