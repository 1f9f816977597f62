//! Synthetic frame graphs for the compile benchmarks.

use lightshow::gpu::{Access, ClearValue, Format, FormatFeatures, ShaderStage};
use lightshow::graph::{DeviceFormats, FrameGraph, ImageNode, ImageSize, QueueType, TransientImageDesc};

/// A device that supports everything on RGBA8, for compiling without a device.
pub fn formats() -> DeviceFormats {
    let all = FormatFeatures {
        sampled: true,
        linear_filter: true,
        storage: true,
        colour_attachment: true,
        depth_stencil_attachment: false,
        blit: true,
        transfer: true,
    };
    DeviceFormats::from_table([(Format::Rgba8Unorm, all)])
}

/// A chain of `passes` passes: each samples the previous pass's image and renders a new one;
/// every fourth pass also samples the image from three passes back, and every tenth writes
/// an image nobody reads (so culling has work).
pub fn synthetic(passes: usize) -> FrameGraph<'static> {
    let mut graph = FrameGraph::new(256, 256);
    let desc = TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm);
    let sampled = Access::SampledRead(ShaderStage::Fragment);
    let mut outputs: Vec<ImageNode> = Vec::with_capacity(passes);
    for i in 0..passes {
        if i % 10 == 9 {
            let mut unused = graph.create_image(&format!("unused {i}"), desc);
            graph
                .pass(&format!("dead {i}"), QueueType::Graphics)
                .clear(
                    &mut unused,
                    Access::ColourAttachment,
                    ClearValue::Colour([0.0; 4]),
                )
                .record(|_| Ok(()));
        }
        let mut target = graph.create_image(&format!("image {i}"), desc);
        let mut pass = graph.pass(&format!("pass {i}"), QueueType::Graphics);
        if let Some(&previous) = outputs.last() {
            pass = pass.read(previous, sampled);
        }
        if i >= 3 && i % 4 == 0 {
            pass = pass.read(outputs[i - 3], sampled);
        }
        pass.clear(
            &mut target,
            Access::ColourAttachment,
            ClearValue::Colour([0.0; 4]),
        )
        .record(|_| Ok(()));
        outputs.push(target);
    }
    graph
        .pass("present", QueueType::Graphics)
        .read(*outputs.last().unwrap(), sampled)
        .side_effect()
        .record(|_| Ok(()));
    graph
}
