//! The present pass: the frame's finished image blitted into a swapchain image (scaled and
//! converted, RGBA into BGRA), which the graph then leaves ready for presentation.

use crate::gpu::Access;
use crate::graph::{FrameGraph, ImageNode, QueueType};

/// Adds a transfer pass blitting all of `frame` into all of `swapchain_image`; the latter
/// becomes the written version.
pub fn add_present_pass(graph: &mut FrameGraph<'_>, frame: ImageNode, swapchain_image: &mut ImageNode) {
    let destination = *swapchain_image;
    graph
        .pass("present blit", QueueType::Transfer)
        .read(frame, Access::TransferSrc)
        .write(swapchain_image, Access::TransferDst)
        .record(move |pass| {
            pass.blit_image(frame, destination);
            Ok(())
        });
}
