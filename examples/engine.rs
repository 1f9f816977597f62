//! An engine that owns Vulkan and uses lightshow inside its frame: it creates its own
//! instance, device and colour image with ash, hands the device to lightshow
//! (`GpuContext::from_raw`, borrowed), imports its image into lightshow's frame graph
//! (`Image::from_raw`, `OffscreenTarget::adopt`), has lightshow record the showcase frame
//! into the engine's own command buffer (`GpuContext::recorder_for`,
//! `SceneRenderer::record` into a frame slot holding that image) followed by the engine's own copy, submits it with its own
//! fence, and writes the result.
//!
//! ```text
//! cargo run --example engine -- engine.png
//! ```

use std::error::Error;
use std::ffi::CString;

use ash::vk;
use lightshow::gpu::{
    EnabledFeatures, Format, GpuContext, Image, ImageDesc, ImageDimension, ImageUsage, Ownership, RawDevice,
    SyncState,
};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};

const WIDTH: u32 = 640;
const HEIGHT: u32 = 360;

fn memory_type(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    bits: u32,
    wanted: vk::MemoryPropertyFlags,
) -> u32 {
    // SAFETY: a plain query.
    let props = unsafe { instance.get_physical_device_memory_properties(physical) };
    (0..props.memory_type_count)
        .find(|&i| bits & (1 << i) != 0 && props.memory_types[i as usize].property_flags.contains(wanted))
        .expect("a suitable memory type")
}

fn main() -> Result<(), Box<dyn Error>> {
    let output = std::env::args().nth(1).unwrap_or_else(|| "engine.png".into());
    // --- The engine's Vulkan: instance, device, queue. ---
    // SAFETY: the engine's own setup; every handle is destroyed at the end, after lightshow's
    // context is gone.
    unsafe {
        let entry = ash::Entry::load()?;
        let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
        let instance =
            entry.create_instance(&vk::InstanceCreateInfo::default().application_info(&app), None)?;
        let physical = instance.enumerate_physical_devices()?[0];
        let family = instance
            .get_physical_device_queue_family_properties(physical)
            .iter()
            .position(|f| {
                f.queue_flags
                    .contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
            })
            .ok_or("no graphics and compute queue family")? as u32;
        let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(true);
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        let device = instance.create_device(
            physical,
            &vk::DeviceCreateInfo::default()
                .queue_create_infos(&queues)
                .push_next(&mut v13),
            None,
        )?;
        let queue = device.get_device_queue(family, 0);

        // --- The engine's colour target and readback buffer, with its own memory. ---
        let image = device.create_image(
            &vk::ImageCreateInfo::default()
                .image_type(vk::ImageType::TYPE_2D)
                .format(vk::Format::R8G8B8A8_UNORM)
                .extent(vk::Extent3D {
                    width: WIDTH,
                    height: HEIGHT,
                    depth: 1,
                })
                .mip_levels(1)
                .array_layers(1)
                .samples(vk::SampleCountFlags::TYPE_1)
                .usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC),
            None,
        )?;
        let req = device.get_image_memory_requirements(image);
        let image_memory = device.allocate_memory(
            &vk::MemoryAllocateInfo::default()
                .allocation_size(req.size)
                .memory_type_index(memory_type(
                    &instance,
                    physical,
                    req.memory_type_bits,
                    vk::MemoryPropertyFlags::DEVICE_LOCAL,
                )),
            None,
        )?;
        device.bind_image_memory(image, image_memory, 0)?;
        let size = WIDTH as u64 * HEIGHT as u64 * 4;
        let buffer = device.create_buffer(
            &vk::BufferCreateInfo::default()
                .size(size)
                .usage(vk::BufferUsageFlags::TRANSFER_DST),
            None,
        )?;
        let req = device.get_buffer_memory_requirements(buffer);
        let host = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let buffer_memory = device.allocate_memory(
            &vk::MemoryAllocateInfo::default()
                .allocation_size(req.size)
                .memory_type_index(memory_type(&instance, physical, req.memory_type_bits, host)),
            None,
        )?;
        device.bind_buffer_memory(buffer, buffer_memory, 0)?;
        let pool = device.create_command_pool(
            &vk::CommandPoolCreateInfo::default().queue_family_index(family),
            None,
        )?;
        let cmd = device.allocate_command_buffers(
            &vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1),
        )?[0];
        let fence = device.create_fence(&vk::FenceCreateInfo::default(), None)?;

        // --- lightshow on the engine's device. ---
        {
            let ctx = GpuContext::from_raw(RawDevice {
                entry: entry.clone(),
                instance: instance.clone(),
                physical_device: physical,
                device: device.clone(),
                queue_family_index: family,
                queue,
                instance_extensions: Vec::<CString>::new(),
                features: EnabledFeatures {
                    dynamic_rendering: true,
                    synchronization2: true,
                    ..EnabledFeatures::default()
                },
                validation: false,
                ownership: Ownership::Borrowed,
            })?;
            let scene = lightshow::showcase::default_scene();
            let mut renderer = SceneRenderer::new(&ctx, &scene)?;
            let colour = Image::from_raw(
                &ctx,
                image,
                &ImageDesc {
                    name: "engine colour",
                    width: WIDTH,
                    height: HEIGHT,
                    format: Format::Rgba8Unorm,
                    usage: ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC,
                    mip_levels: 1,
                    layers: 1,
                    dimension: ImageDimension::D2,
                    depth: 1,
                },
            )?;
            // lightshow leaves the image ready for the engine's copy.
            let copy_source = SyncState::from_raw(
                vk::PipelineStageFlags2::COPY,
                vk::AccessFlags2::TRANSFER_READ,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            );
            let target = OffscreenTarget::adopt(colour, SyncState::UNDEFINED, copy_source)?;
            // The frame slot: the adopted target, a graph cache and the per-frame buffers.
            let mut slot = renderer.new_slot(&ctx, target)?;

            device.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default())?;
            let mut rec = ctx.recorder_for(cmd);
            // This unsafe block's promise for `record`: the slot has no earlier frame.
            let report = renderer.record(&ctx, &scene, &FramePlan::camera(), &mut slot, &mut rec)?;
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D {
                    width: WIDTH,
                    height: HEIGHT,
                    depth: 1,
                });
            device.cmd_copy_image_to_buffer(
                cmd,
                image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer,
                &[region],
            );
            // The copy's writes made visible to the host before it maps the buffer.
            let to_host = [vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::COPY)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ)];
            device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().memory_barriers(&to_host));
            device.end_command_buffer(cmd)?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            device.queue_submit2(
                queue,
                &[vk::SubmitInfo2::default().command_buffer_infos(&buffers)],
                fence,
            )?;
            device.wait_for_fences(&[fence], true, u64::MAX)?;
            println!(
                "lightshow recorded {} passes into the engine's command buffer",
                report.passes.len()
            );
            // lightshow's objects go before the engine destroys its own.
            drop((slot, renderer, ctx));
        }

        let mapped = device.map_memory(buffer_memory, 0, size, vk::MemoryMapFlags::empty())?;
        let pixels = std::slice::from_raw_parts(mapped as *const u8, size as usize).to_vec();
        device.unmap_memory(buffer_memory);
        let picture =
            image::RgbaImage::from_raw(WIDTH, HEIGHT, pixels).ok_or("a readback of the wrong size")?;
        lightshow::output::write_png_atomic(std::path::Path::new(&output), &picture)?;
        println!("wrote {output}");

        device.destroy_fence(fence, None);
        device.destroy_command_pool(pool, None);
        device.destroy_buffer(buffer, None);
        device.free_memory(buffer_memory, None);
        device.destroy_image(image, None);
        device.free_memory(image_memory, None);
        device.destroy_device(None);
        instance.destroy_instance(None);
    }
    Ok(())
}
