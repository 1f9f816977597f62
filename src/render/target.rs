use crate::error::Result;
use crate::gpu::{Access, Format, GpuContext, Image, ImageDesc, ImageUsage, Readback, SyncState};
use crate::graph::{FrameGraph, Handle, QueueType};

/// An offscreen RGBA8 colour target and the buffer it is read back through. Depth and any
/// intermediate images are frame-graph transients.
pub struct OffscreenTarget {
    /// RGBA8 colour attachment, also a copy source for readback.
    pub colour: Image,
    /// Host-visible copy of `colour` after a frame.
    pub readback: Readback,
}

impl OffscreenTarget {
    /// Creates a target; fails with [`crate::Error::InvalidSize`] for a zero size or one over
    /// the device's `maxImageDimension2D`.
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Result<Self> {
        ctx.check_image_size(width, height)?;
        let colour = Image::new(
            ctx,
            &ImageDesc {
                name: "target colour",
                width,
                height,
                format: Format::Rgba8Unorm,
                usage: ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC | ImageUsage::SAMPLED,
                mip_levels: 1,
                layers: 1,
                dimension: crate::gpu::ImageDimension::D2,
                depth: 1,
            },
        )?;
        let readback = Readback::new(ctx, width, height)?;
        Ok(Self { colour, readback })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.colour.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.colour.height()
    }

    /// Imports the colour image into `graph` (contents undefined at the start of the frame).
    pub fn import_colour<'a>(&'a self, graph: &mut FrameGraph<'a>) -> Handle {
        graph.import_image("target colour", &self.colour, SyncState::UNDEFINED, None)
    }

    /// Adds the pass that copies `colour` (a version of this target's colour image) into the
    /// readback buffer, which ends the frame ready for the host to read.
    pub fn add_readback_pass<'a>(&'a self, graph: &mut FrameGraph<'a>, colour: Handle) {
        add_readback_pass(graph, colour, &self.readback);
    }
}

/// Adds a transfer pass that copies `colour` (an RGBA8 image version of the readback's size)
/// into `readback`, which ends the frame ready for the host to read.
pub(crate) fn add_readback_pass<'a>(graph: &mut FrameGraph<'a>, colour: Handle, readback: &'a Readback) {
    let buffer = readback.buffer();
    let readback = graph.import_buffer(
        "readback",
        buffer,
        SyncState::UNDEFINED,
        Some(Access::HostRead.state()),
    );
    let copy = graph.add_pass("readback", QueueType::Transfer);
    graph.read(copy, colour, Access::TransferSrc);
    graph.write(copy, readback, Access::TransferDst);
    graph.set_record(copy, move |pass| {
        let image = pass.image(colour);
        pass.recorder().copy_image_to_buffer(image, buffer);
        Ok(())
    });
}
