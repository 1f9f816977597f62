//! Adopting an engine's device: the test plays the engine, creating its own instance (with
//! validation and synchronization validation) and device on lavapipe, hands them to
//! `GpuContext::from_raw`, and checks lightshow renders as on its own device, leaves the
//! handles alive and leaks nothing into them.

mod one_device;

use std::ffi::{CStr, CString, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};

use ash::vk;
use lightshow::gpu::{ContextOptions, EnabledFeatures, GpuContext, Ownership, RawDevice};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};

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
    let mut slot = renderer.new_slot(ctx, target).unwrap();
    renderer
        .render(ctx, &scene, &FramePlan::camera(), &mut slot)
        .unwrap()
        .0
}

#[test]
fn adopt_an_engines_device_renders_as_lightshows_own() {
    let _one_device = one_device::one_at_a_time();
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
    let _one_device = one_device::one_at_a_time();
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
    let _one_device = one_device::one_at_a_time();
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb");
    let mut model = lightshow::scene::gltf::GltfModel::load(&file).unwrap();
    model.frame(4.0 / 3.0, 0.0, 0.0);
    let scene = model.scene.clone();
    let draw = |ctx: &GpuContext| {
        let target = OffscreenTarget::new(ctx, 160, 120).unwrap();
        let mut renderer = SceneRenderer::new(ctx, &scene).unwrap();
        let mut slot = renderer.new_slot(ctx, target).unwrap();
        let image = renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut slot)
            .unwrap()
            .0;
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

/// An image and a readback buffer the engine made with its own memory.
struct EngineTarget {
    image: vk::Image,
    image_memory: vk::DeviceMemory,
    buffer: vk::Buffer,
    buffer_memory: vk::DeviceMemory,
}

impl Engine {
    fn memory_type(&self, bits: u32, wanted: vk::MemoryPropertyFlags) -> u32 {
        // SAFETY: a plain query.
        let props = unsafe { self.instance.get_physical_device_memory_properties(self.physical) };
        (0..props.memory_type_count)
            .find(|&i| bits & (1 << i) != 0 && props.memory_types[i as usize].property_flags.contains(wanted))
            .expect("a suitable memory type")
    }

    /// An RGBA8 colour target (copyable) and a host-visible buffer to copy it into.
    fn target(&self, width: u32, height: u32) -> EngineTarget {
        let d = &self.device;
        // SAFETY: create infos point at locals; memory is bound before use.
        unsafe {
            let image = d
                .create_image(
                    &vk::ImageCreateInfo::default()
                        .image_type(vk::ImageType::TYPE_2D)
                        .format(vk::Format::R8G8B8A8_UNORM)
                        .extent(vk::Extent3D {
                            width,
                            height,
                            depth: 1,
                        })
                        .mip_levels(1)
                        .array_layers(1)
                        .samples(vk::SampleCountFlags::TYPE_1)
                        .usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC),
                    None,
                )
                .unwrap();
            let req = d.get_image_memory_requirements(image);
            let image_memory = d
                .allocate_memory(
                    &vk::MemoryAllocateInfo::default()
                        .allocation_size(req.size)
                        .memory_type_index(
                            self.memory_type(req.memory_type_bits, vk::MemoryPropertyFlags::DEVICE_LOCAL),
                        ),
                    None,
                )
                .unwrap();
            d.bind_image_memory(image, image_memory, 0).unwrap();
            let buffer = d
                .create_buffer(
                    &vk::BufferCreateInfo::default()
                        .size(width as u64 * height as u64 * 4)
                        .usage(vk::BufferUsageFlags::TRANSFER_DST),
                    None,
                )
                .unwrap();
            let req = d.get_buffer_memory_requirements(buffer);
            let buffer_memory = d
                .allocate_memory(
                    &vk::MemoryAllocateInfo::default()
                        .allocation_size(req.size)
                        .memory_type_index(self.memory_type(
                            req.memory_type_bits,
                            vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT,
                        )),
                    None,
                )
                .unwrap();
            d.bind_buffer_memory(buffer, buffer_memory, 0).unwrap();
            EngineTarget {
                image,
                image_memory,
                buffer,
                buffer_memory,
            }
        }
    }

    fn read(&self, target: &EngineTarget, width: u32, height: u32) -> image::RgbaImage {
        let size = width as usize * height as usize * 4;
        // SAFETY: the copy into the buffer has finished (its fence was waited on).
        let bytes = unsafe {
            let p = self
                .device
                .map_memory(target.buffer_memory, 0, size as u64, vk::MemoryMapFlags::empty())
                .unwrap();
            let bytes = std::slice::from_raw_parts(p as *const u8, size).to_vec();
            self.device.unmap_memory(target.buffer_memory);
            bytes
        };
        image::RgbaImage::from_raw(width, height, bytes).unwrap()
    }

    fn destroy(&self, target: EngineTarget) {
        // SAFETY: the GPU is done with them (fences waited on) and lightshow's wrapper of the
        // image was dropped first.
        unsafe {
            self.device.destroy_image(target.image, None);
            self.device.free_memory(target.image_memory, None);
            self.device.destroy_buffer(target.buffer, None);
            self.device.free_memory(target.buffer_memory, None);
        }
    }
}

/// The engine imports its own images into lightshow's frame graph and has lightshow record
/// two frames — each into an engine-owned command buffer, between the engine's own commands,
/// through its own frame slot — then submits both with its own fences before waiting for
/// either, and copies the results out itself. They match two ordinary renders at the same
/// times, and validation (synchronization included) reports nothing.
#[test]
fn adopt_import_and_record_two_frames_into_engine_command_buffers() {
    let _one_device = one_device::one_at_a_time();
    use lightshow::gpu::{Image, ImageDesc, ImageDimension, ImageUsage, SyncState};
    use lightshow::render::{FramePlan, FrameSlot};
    let (width, height) = (160u32, 90u32);
    let times = [0.0f32, 1.5];
    let scene = lightshow::showcase::default_scene();
    let ordinary: Vec<image::RgbaImage> = {
        let ctx = GpuContext::new(&ContextOptions::validated()).unwrap();
        let target = OffscreenTarget::new(&ctx, width, height).unwrap();
        let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
        let mut slot = renderer.new_slot(&ctx, target).unwrap();
        times
            .iter()
            .map(|&t| {
                let plan = FramePlan::camera().at_time(t);
                renderer.render(&ctx, &scene, &plan, &mut slot).unwrap().0
            })
            .collect()
    };
    assert!(
        ordinary[0] != ordinary[1],
        "the fog blob does not drift between the frames"
    );

    let engine = Engine::new(true);
    let before = ENGINE_MESSAGES.load(Ordering::SeqCst);
    let d = &engine.device;
    let targets = [engine.target(width, height), engine.target(width, height)];
    // SAFETY: the engine's own pool, buffers and fences, used from this thread only.
    let (pool, cmds, fences) = unsafe {
        let pool = d
            .create_command_pool(
                &vk::CommandPoolCreateInfo::default().queue_family_index(engine.family),
                None,
            )
            .unwrap();
        let cmds = d
            .allocate_command_buffers(
                &vk::CommandBufferAllocateInfo::default()
                    .command_pool(pool)
                    .level(vk::CommandBufferLevel::PRIMARY)
                    .command_buffer_count(2),
            )
            .unwrap();
        let fences: Vec<vk::Fence> = (0..2)
            .map(|_| d.create_fence(&vk::FenceCreateInfo::default(), None).unwrap())
            .collect();
        (pool, cmds, fences)
    };
    {
        // SAFETY: the engine's handles outlive the context.
        let ctx = unsafe { GpuContext::from_raw(engine.raw()) }.unwrap();
        let canary = ctx.canary();
        let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
        let copy_source = SyncState::from_raw(
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        );
        let mut slots: Vec<FrameSlot> = targets
            .iter()
            .map(|t| {
                let desc = ImageDesc {
                    name: "engine colour target",
                    width,
                    height,
                    format: lightshow::gpu::Format::Rgba8Unorm,
                    usage: ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC,
                    mip_levels: 1,
                    layers: 1,
                    dimension: ImageDimension::D2,
                    depth: 1,
                };
                // SAFETY: the engine's live image, made with exactly this description.
                let image = unsafe { Image::from_raw(&ctx, t.image, &desc) }.unwrap();
                let target = OffscreenTarget::adopt(image, SyncState::UNDEFINED, copy_source).unwrap();
                renderer.new_slot(&ctx, target).unwrap()
            })
            .collect();
        for (k, &t) in times.iter().enumerate() {
            let cmd = cmds[k];
            // SAFETY: the engine records its buffer: begin, lightshow's frame, its own copy.
            // Slot k has no earlier frame, and is not used again before the fences' wait.
            unsafe {
                d.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default())
                    .unwrap();
                let mut rec = ctx.recorder_for(cmd);
                let plan = FramePlan::camera().at_time(t);
                let report = renderer
                    .record(&ctx, &scene, &plan, &mut slots[k], &mut rec)
                    .unwrap();
                assert!(
                    report.passes.iter().all(|p| p.gpu.is_none()),
                    "no timestamps when recording"
                );
                let region = vk::BufferImageCopy::default()
                    .image_subresource(vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: 0,
                        base_array_layer: 0,
                        layer_count: 1,
                    })
                    .image_extent(vk::Extent3D {
                        width,
                        height,
                        depth: 1,
                    });
                d.cmd_copy_image_to_buffer(
                    cmd,
                    targets[k].image,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    targets[k].buffer,
                    &[region],
                );
                // The copy's writes made visible to the host before it maps the buffer.
                let to_host = [vk::MemoryBarrier2::default()
                    .src_stage_mask(vk::PipelineStageFlags2::COPY)
                    .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                    .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                    .dst_access_mask(vk::AccessFlags2::HOST_READ)];
                d.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().memory_barriers(&to_host));
                d.end_command_buffer(cmd).unwrap();
                let queue = d.get_device_queue(engine.family, 0);
                let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
                d.queue_submit2(
                    queue,
                    &[vk::SubmitInfo2::default().command_buffer_infos(&buffers)],
                    fences[k],
                )
                .unwrap();
            }
        }
        // Both frames are in flight; the engine waits with its own fences.
        // SAFETY: the fences were submitted above.
        unsafe { d.wait_for_fences(&fences, true, u64::MAX) }.unwrap();
        for (k, expected) in ordinary.iter().enumerate() {
            let got = engine.read(&targets[k], width, height);
            let differing = got
                .pixels()
                .zip(expected.pixels())
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(
                differing, 0,
                "frame {k} recorded into the engine's buffer differs on {differing} pixels"
            );
        }
        drop(slots);
        drop(renderer);
        drop(ctx);
        assert_eq!(canary.count(), 0, "{:#?}", canary.messages());
    }
    // SAFETY: the GPU is idle (fences waited on); the engine frees what it made.
    unsafe {
        for f in fences {
            d.destroy_fence(f, None);
        }
        d.destroy_command_pool(pool, None);
    }
    for t in targets {
        engine.destroy(t);
    }
    engine.still_alive();
    drop(engine);
    assert_eq!(
        ENGINE_MESSAGES.load(Ordering::SeqCst),
        before,
        "the engine's messenger saw messages"
    );
}
