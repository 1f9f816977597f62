//! The offscreen target frames end in: an 8-bit colour image the output pass writes, and
//! the buffer it is read back through.

use crate::error::Result;
use crate::gpu::{Format, GpuContext, Image, ImageDesc, ImageUsage, Readback, SyncState};
use crate::graph::{FrameGraph, ImageNode};

/// An offscreen RGBA8 colour target (display-referred: sRGB-encoded by the output pass) and
/// the buffer it is read back through. Depth and the HDR image are frame-graph transients.
pub struct OffscreenTarget {
    /// RGBA8 colour attachment, also a copy source for readback.
    pub colour: Image,
    /// Host-visible copy of `colour` after a frame.
    pub readback: Readback,
    /// When asked for, a host-visible copy of the frame's linear HDR image (RGBA16F), as it
    /// was before the output transform.
    pub hdr: Option<Readback>,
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
        Ok(Self {
            colour,
            readback,
            hdr: None,
        })
    }

    /// [`new`](Self::new), and frames also copy their linear HDR image into
    /// [`hdr`](Self::hdr) (for checking the output transform, and for HDR file formats).
    pub fn with_hdr_readback(ctx: &GpuContext, width: u32, height: u32) -> Result<Self> {
        Ok(Self {
            hdr: Some(Readback::of_format(
                ctx,
                width,
                height,
                super::passes::post::HDR_FORMAT,
            )?),
            ..Self::new(ctx, width, height)?
        })
    }

    /// The linear RGBA of the last frame's HDR image, row-major (when made
    /// [`with_hdr_readback`](Self::with_hdr_readback)).
    pub fn hdr_pixels(&self) -> Option<Vec<[f32; 4]>> {
        self.hdr.as_ref().map(Readback::rgba_f32)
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
    pub fn import_colour<'a>(&'a self, graph: &mut FrameGraph<'a>) -> ImageNode {
        graph.import_image("target colour", &self.colour, SyncState::UNDEFINED, None)
    }

    /// Adds the pass that copies `colour` (a version of this target's colour image) into the
    /// readback buffer, which ends the frame ready for the host to read.
    pub fn add_readback_pass<'a>(&'a self, graph: &mut FrameGraph<'a>, colour: ImageNode) {
        super::passes::readback::add_readback_pass(graph, colour, &self.readback);
    }
}
