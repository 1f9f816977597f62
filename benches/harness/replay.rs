//! P2's baseline: a minimal hand-written ash loop on its own instance and device. lightshow
//! (adopting that device, borrowed) records one showcase frame into the loop's command
//! buffer; from then on the loop alone draws it: submit the same commands, wait on a fence,
//! read the pixels from a mapped buffer. No graph, no recording, no per-frame uploads: the
//! least any hand-written loop drawing the same geometry with the same shaders can do per
//! frame, so the ratio against lightshow's own frame is what the graph costs at most.

use std::ffi::CString;

use ash::vk;
use lightshow::gpu::{
    EnabledFeatures, Format, GpuContext, Image, ImageDesc, ImageDimension, ImageUsage, Ownership, RawDevice,
    SyncState,
};
use lightshow::render::{FramePlan, FrameSlot, OffscreenTarget, SceneRenderer};
use lightshow::scene::Scene;

/// The loop's Vulkan objects.
pub struct RawLoop {
    instance: ash::Instance,
    physical: vk::PhysicalDevice,
    family: u32,
    device: ash::Device,
    queue: vk::Queue,
    image: vk::Image,
    image_memory: vk::DeviceMemory,
    buffer: vk::Buffer,
    buffer_memory: vk::DeviceMemory,
    mapped: *const u8,
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
    width: u32,
    height: u32,
    /// Whether the command buffer holds a recorded frame.
    recorded: std::cell::Cell<bool>,
    entry: ash::Entry,
}

/// Memory for `req` with the `wanted` properties.
///
/// # Safety
/// The handles must be live and of one device.
unsafe fn allocate(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    device: &ash::Device,
    req: vk::MemoryRequirements,
    wanted: vk::MemoryPropertyFlags,
) -> vk::DeviceMemory {
    // SAFETY: plain queries and an allocation on a live device (the caller's promise).
    unsafe {
        let props = instance.get_physical_device_memory_properties(physical);
        let index = (0..props.memory_type_count)
            .find(|&i| {
                req.memory_type_bits & (1 << i) != 0
                    && props.memory_types[i as usize].property_flags.contains(wanted)
            })
            .expect("a suitable memory type");
        let info = vk::MemoryAllocateInfo::default()
            .allocation_size(req.size)
            .memory_type_index(index);
        device.allocate_memory(&info, None).expect("memory")
    }
}

impl RawLoop {
    /// An instance, device, RGBA8 colour image, host-visible readback buffer, command buffer
    /// and fence, all created with ash.
    pub fn new(width: u32, height: u32) -> Self {
        // SAFETY: the loop's own objects, destroyed in `Drop` in reverse order.
        unsafe {
            let entry = ash::Entry::load().expect("the Vulkan loader");
            let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
            let instance = entry
                .create_instance(&vk::InstanceCreateInfo::default().application_info(&app), None)
                .expect("an instance");
            let physical = instance.enumerate_physical_devices().expect("devices")[0];
            let family = instance
                .get_physical_device_queue_family_properties(physical)
                .iter()
                .position(|f| {
                    f.queue_flags
                        .contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
                })
                .expect("a graphics and compute queue family") as u32;
            let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
                .dynamic_rendering(true)
                .synchronization2(true);
            let priorities = [1.0];
            let queues = [vk::DeviceQueueCreateInfo::default()
                .queue_family_index(family)
                .queue_priorities(&priorities)];
            let device = instance
                .create_device(
                    physical,
                    &vk::DeviceCreateInfo::default()
                        .queue_create_infos(&queues)
                        .push_next(&mut v13),
                    None,
                )
                .expect("a device");
            let queue = device.get_device_queue(family, 0);
            let image = device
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
                .expect("the colour image");
            let req = device.get_image_memory_requirements(image);
            let local = vk::MemoryPropertyFlags::DEVICE_LOCAL;
            let image_memory = allocate(&instance, physical, &device, req, local);
            device.bind_image_memory(image, image_memory, 0).expect("bound");
            let size = u64::from(width) * u64::from(height) * 4;
            let buffer = device
                .create_buffer(
                    &vk::BufferCreateInfo::default()
                        .size(size)
                        .usage(vk::BufferUsageFlags::TRANSFER_DST),
                    None,
                )
                .expect("the readback buffer");
            let req = device.get_buffer_memory_requirements(buffer);
            let host = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
            let buffer_memory = allocate(&instance, physical, &device, req, host);
            device
                .bind_buffer_memory(buffer, buffer_memory, 0)
                .expect("bound");
            let mapped = device
                .map_memory(buffer_memory, 0, size, vk::MemoryMapFlags::empty())
                .expect("mapped") as *const u8;
            let pool = device
                .create_command_pool(
                    &vk::CommandPoolCreateInfo::default()
                        .queue_family_index(family)
                        .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER),
                    None,
                )
                .expect("a command pool");
            let cmd = device
                .allocate_command_buffers(
                    &vk::CommandBufferAllocateInfo::default()
                        .command_pool(pool)
                        .level(vk::CommandBufferLevel::PRIMARY)
                        .command_buffer_count(1),
                )
                .expect("a command buffer")[0];
            let fence = device
                .create_fence(&vk::FenceCreateInfo::default(), None)
                .expect("a fence");
            Self {
                entry,
                instance,
                physical,
                family,
                device,
                queue,
                image,
                image_memory,
                buffer,
                buffer_memory,
                mapped,
                pool,
                cmd,
                fence,
                width,
                height,
                recorded: std::cell::Cell::new(false),
            }
        }
    }

    /// lightshow on this device, borrowed: it destroys nothing of the loop's.
    ///
    /// # Safety
    /// The context, and everything made with it, must be dropped before the loop.
    pub unsafe fn lightshow(&self) -> GpuContext {
        // SAFETY: the handles are live; the caller drops the context first.
        unsafe {
            GpuContext::from_raw(RawDevice {
                entry: self.entry.clone(),
                instance: self.instance.clone(),
                physical_device: self.physical,
                device: self.device.clone(),
                queue_family_index: self.family,
                queue: self.queue,
                instance_extensions: Vec::<CString>::new(),
                features: EnabledFeatures {
                    dynamic_rendering: true,
                    synchronization2: true,
                    ..EnabledFeatures::default()
                },
                validation: false,
                ownership: Ownership::Borrowed,
            })
            .expect("lightshow adopts the loop's device")
        }
    }

    /// The loop's colour image as a lightshow target, left ready for the loop's copy.
    ///
    /// # Safety
    /// The target must be dropped before the loop.
    pub unsafe fn target(&self, ctx: &GpuContext) -> OffscreenTarget {
        // SAFETY: the image is the loop's and live; the caller drops the target first.
        let colour = unsafe {
            Image::from_raw(
                ctx,
                self.image,
                &ImageDesc {
                    name: "loop colour",
                    width: self.width,
                    height: self.height,
                    format: Format::Rgba8Unorm,
                    usage: ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC,
                    mip_levels: 1,
                    layers: 1,
                    dimension: ImageDimension::D2,
                    depth: 1,
                },
            )
        }
        .expect("the loop's image imports");
        let copy_source = SyncState::from_raw(
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        );
        OffscreenTarget::adopt(colour, SyncState::UNDEFINED, copy_source).expect("an RGBA8 target")
    }

    /// Records one frame of `scene` into the loop's command buffer: lightshow's passes, then
    /// the loop's copy into its readback buffer. The recording uses `slot`'s descriptor sets,
    /// transients and per-frame buffers: resubmitting it stays valid while `slot` runs no
    /// other frame.
    pub fn record(
        &self,
        ctx: &GpuContext,
        renderer: &mut SceneRenderer,
        scene: &Scene,
        slot: &mut FrameSlot,
    ) {
        // SAFETY: the command buffer is not in flight (every submit is waited for), and no
        // frame recorded into `slot` before is either.
        unsafe {
            self.device
                .reset_command_buffer(self.cmd, vk::CommandBufferResetFlags::empty())
                .expect("reset");
            self.device
                .begin_command_buffer(self.cmd, &vk::CommandBufferBeginInfo::default())
                .expect("begin");
            let mut rec = ctx.recorder_for(self.cmd);
            renderer
                .record(ctx, scene, &FramePlan::camera(), slot, &mut rec)
                .expect("lightshow records the frame");
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D {
                    width: self.width,
                    height: self.height,
                    depth: 1,
                });
            self.device.cmd_copy_image_to_buffer(
                self.cmd,
                self.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.buffer,
                &[region],
            );
            // The copy's writes made visible to the host (a fence wait alone does not).
            let to_host = [vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::COPY)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ)];
            self.device
                .cmd_pipeline_barrier2(self.cmd, &vk::DependencyInfo::default().memory_barriers(&to_host));
            self.device.end_command_buffer(self.cmd).expect("end");
        }
        self.recorded.set(true);
    }

    /// The loop's frame: submit the recorded commands, wait, copy the pixels out.
    pub fn submit(&self) -> Vec<u8> {
        assert!(self.recorded.get(), "RawLoop::submit before RawLoop::record");
        // SAFETY: the command buffer was recorded and its last submission waited for; the
        // mapping covers the whole readback buffer, written by the waited-for copy.
        unsafe {
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(self.cmd)];
            self.device
                .queue_submit2(
                    self.queue,
                    &[vk::SubmitInfo2::default().command_buffer_infos(&buffers)],
                    self.fence,
                )
                .expect("submit");
            self.device
                .wait_for_fences(&[self.fence], true, u64::MAX)
                .expect("wait");
            self.device.reset_fences(&[self.fence]).expect("reset the fence");
            let len = self.width as usize * self.height as usize * 4;
            std::slice::from_raw_parts(self.mapped, len).to_vec()
        }
    }
}

impl Drop for RawLoop {
    fn drop(&mut self) {
        // SAFETY: nothing is in flight (every submit is waited for) and lightshow's objects on
        // this device are gone (the caller drops them first).
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_fence(self.fence, None);
            self.device.destroy_command_pool(self.pool, None);
            self.device.unmap_memory(self.buffer_memory);
            self.device.destroy_buffer(self.buffer, None);
            self.device.free_memory(self.buffer_memory, None);
            self.device.destroy_image(self.image, None);
            self.device.free_memory(self.image_memory, None);
            self.device.destroy_device(None);
            self.instance.destroy_instance(None);
        }
    }
}
