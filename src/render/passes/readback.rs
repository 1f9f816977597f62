//! The copy of a colour image into a host-visible buffer, which ends a frame ready for the
//! host to read.

use crate::gpu::{Access, Readback, SyncState};
use crate::graph::{FrameGraph, ImageNode, QueueType};

/// Adds a transfer pass that copies `colour` (an image version of the readback's size and
/// format) into `readback`, left ready for the host.
pub fn add_readback_pass<'a>(graph: &mut FrameGraph<'a>, colour: ImageNode, readback: &'a Readback) {
    let buffer = readback.buffer();
    let mut target = graph.import_buffer(
        "readback",
        buffer,
        SyncState::UNDEFINED,
        Some(Access::HostRead.state()),
    );
    let name = if readback.format() == crate::gpu::Format::Rgba8Unorm {
        "readback"
    } else {
        "readback hdr"
    };
    graph
        .pass(name, QueueType::Transfer)
        .read(colour, Access::TransferSrc)
        .write(&mut target, Access::TransferDst)
        .record(move |pass| {
            pass.copy_image_to_buffer(colour, buffer);
            Ok(())
        });
}
