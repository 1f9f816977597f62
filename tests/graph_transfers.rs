//! The frame graph's safe transfer commands: a pass copies or blits only images it declared
//! for that transfer (the graph sets layouts only for declarations), so a copy out of an
//! image the pass declared otherwise panics, naming the pass, before any Vulkan call.

mod one_device;

use lightshow::gpu::{Access, ClearValue, ContextOptions, GpuContext, Readback, ShaderStage, SyncState};
use lightshow::graph::{FrameGraph, GraphCache, ImageSize, QueueType, TransientImageDesc};

#[test]
fn copies_need_their_transfer_declared() {
    let _device = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::validated()).unwrap();
    let canary = ctx.canary();
    let readback = Readback::new(&ctx, 8, 8).unwrap();
    let run = |queue: QueueType, declared: Access| {
        let mut graph = FrameGraph::new(8, 8);
        let mut colour = graph.create_image(
            "colour",
            TransientImageDesc::new(ImageSize::Output, lightshow::gpu::Format::Rgba8Unorm),
        );
        let mut target = graph.import_buffer(
            "readback",
            readback.buffer(),
            SyncState::UNDEFINED,
            Some(Access::HostRead.state()),
        );
        graph
            .pass("clear", QueueType::Graphics)
            .clear(
                &mut colour,
                Access::ColourAttachment,
                ClearValue::Colour([1.0, 0.5, 0.25, 1.0]),
            )
            .record(|_| Ok(()));
        graph
            .pass("copy out", queue)
            .read(colour, declared)
            .write(&mut target, Access::TransferDst)
            .record(move |pass| {
                let buffer = pass.buffer(target);
                pass.copy_image_to_buffer(colour, buffer);
                Ok(())
            });
        graph.execute(&ctx, &mut GraphCache::default()).map(|_| ())
    };
    run(QueueType::Transfer, Access::TransferSrc).unwrap();
    assert_eq!(readback.rgba8().get_pixel(0, 0).0, [255, 128, 64, 255]);
    assert_eq!(canary.count(), 0, "{:?}", canary.messages());
    let refused = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run(QueueType::Compute, Access::SampledRead(ShaderStage::Compute))
    }))
    .expect_err("a copy from an image declared SampledRead must be refused");
    let message = refused.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(
        message.contains("pass `copy out`") && message.contains("TransferSrc"),
        "{message}"
    );
}

/// A pass declares the levels it transfers: a copy into mip 1 of an image the pass declared
/// `TransferDst` at mip 0 alone is refused, naming the pass.
#[test]
fn copies_need_their_level_declared() {
    let _device = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::default()).unwrap();
    let staging = lightshow::gpu::Buffer::new(
        &ctx,
        "texels",
        8 * 8 * 4,
        lightshow::gpu::BufferUsage::TRANSFER_SRC,
        lightshow::gpu::BufferMemory::Upload,
    )
    .unwrap();
    let run = |level: u32| {
        let mut graph = FrameGraph::new(8, 8);
        let mut image = graph.create_image(
            "mipped",
            TransientImageDesc::new(ImageSize::Output, lightshow::gpu::Format::Rgba8Unorm).with_mips(2),
        );
        let staged = graph.import_buffer("texels", &staging, SyncState::UNDEFINED, None);
        let target = image;
        graph
            .pass("upload", QueueType::Transfer)
            .read(staged, Access::TransferSrc)
            .write_range(
                &mut image,
                Access::TransferDst,
                lightshow::gpu::Subresources::level(0),
            )
            .side_effect()
            .record(move |pass| {
                let buffer = pass.buffer(staged);
                pass.copy_buffer_to_image(buffer, 0, target, level);
                Ok(())
            });
        graph.execute(&ctx, &mut GraphCache::default()).map(|_| ())
    };
    run(0).unwrap();
    let refused = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(1)))
        .expect_err("a copy into an undeclared level must be refused");
    let message = refused.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(
        message.contains("pass `upload`") && message.contains("level 1"),
        "{message}"
    );
}

/// A set declared with `bind` by one pass and used by another is refused the same way: its
/// image is not among what the other pass declared.
#[test]
fn a_bound_set_is_only_made_by_the_pass_that_declared_it() {
    use lightshow::gpu::{ComputePipeline, shaders};
    use lightshow::graph::Bind;
    use lightshow::render::interface::post;
    let _device = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::validated()).unwrap();
    let pipeline = ComputePipeline::new(
        &ctx,
        "invert",
        &shaders::POST_COMP_INVERT,
        &[&post::Set0::<()>::KINDS],
        post::PUSH_CONSTANT_SIZE,
    )
    .unwrap();
    let desc = TransientImageDesc::new(ImageSize::Output, lightshow::gpu::Format::Rgba16Float);
    let run = |borrowed: bool| {
        let mut graph = FrameGraph::new(8, 8);
        let (mut a, mut b) = (graph.create_image("a", desc), graph.create_image("b", desc));
        let stage = ShaderStage::Compute;
        let pipeline = &pipeline;
        let (first, set_b) = graph.pass("declares b", QueueType::Compute).bind(
            post::Set0 {
                colour: Bind::storage(&mut b, stage),
            }
            .into_array(),
        );
        first.side_effect().record(|_| Ok(()));
        let (second, set_a) = graph.pass("declares a", QueueType::Compute).bind(
            post::Set0 {
                colour: Bind::storage(&mut a, stage),
            }
            .into_array(),
        );
        let set = if borrowed { set_b } else { set_a };
        second
            .side_effect()
            .record(move |pass| pass.bound_set(pipeline, 0, &set).map(|_| ()));
        graph.execute(&ctx, &mut GraphCache::default()).map(|_| ())
    };
    let canary = ctx.canary();
    run(false).unwrap();
    assert_eq!(canary.count(), 0, "{:?}", canary.messages());
    let refused = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(true)))
        .expect_err("a set another pass declared must be refused");
    let message = refused.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(message.contains("bound_set"), "{message}");
}
