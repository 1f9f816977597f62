use crate::error::Result;
use crate::gpu::{Format, GpuContext, Image, ImageDesc, ImageUsage, Readback};

/// An offscreen colour + depth-stencil target and the buffer it is read back through.
pub struct OffscreenTarget {
    /// RGBA8 colour attachment, also a copy source for readback.
    pub colour: Image,
    /// Depth-stencil attachment.
    pub depth: Image,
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
                usage: ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC,
                mip_levels: 1,
            },
        )?;
        let depth = Image::new(
            ctx,
            &ImageDesc {
                name: "target depth",
                width,
                height,
                format: Format::DepthStencil,
                usage: ImageUsage::DEPTH_STENCIL_ATTACHMENT,
                mip_levels: 1,
            },
        )?;
        let readback = Readback::new(ctx, width, height)?;
        Ok(Self {
            colour,
            depth,
            readback,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.colour.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.colour.height()
    }
}
