//! The offscreen target frames end in: an 8-bit colour image the output pass writes, and
//! the buffer it is read back through.

use crate::error::Result;
use crate::gpu::{Format, GpuContext, Image, ImageDesc, ImageUsage, Readback, SyncState};
use crate::graph::{FrameGraph, ImageNode};

/// An RGBA8 colour target (display-referred: sRGB-encoded by the output pass) and the buffer
/// it is read back through; or an engine's image, adopted, which frames leave in the state
/// the engine asked for. Depth and the HDR image are frame-graph transients.
pub struct OffscreenTarget {
    /// RGBA8 colour attachment, also a copy source for readback.
    pub colour: Image,
    /// Host-visible copy of `colour` after a frame (none for an adopted image).
    pub readback: Option<Readback>,
    /// The state `colour` is in when a frame starts (`UNDEFINED`: its contents are dropped).
    initial: SyncState,
    /// The state a frame leaves `colour` in, for an adopted image.
    final_state: Option<SyncState>,
    /// When asked for, a host-visible copy of the frame's linear HDR image (RGBA16F), as it
    /// was before the output transform.
    pub hdr: Option<Readback>,
}

impl OffscreenTarget {
    /// Creates a target; fails with [`crate::Error::InvalidSize`] for a zero size or one over
    /// the device's `maxImageDimension2D`.
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Result<Self> {
        let colour = Self::colour_image(ctx, width, height)?;
        let readback = Readback::new(ctx, width, height)?;
        Ok(Self {
            colour,
            readback: Some(readback),
            initial: SyncState::UNDEFINED,
            final_state: None,
            hdr: None,
        })
    }

    /// A target of lightshow's own that is not read back: frames leave its colour image in
    /// `final_state` for whatever comes next in the same command buffer (a blit into a
    /// swapchain image, say).
    pub fn without_readback(
        ctx: &GpuContext,
        width: u32,
        height: u32,
        final_state: SyncState,
    ) -> Result<Self> {
        Self::adopt(
            Self::colour_image(ctx, width, height)?,
            SyncState::UNDEFINED,
            final_state,
        )
    }

    fn colour_image(ctx: &GpuContext, width: u32, height: u32) -> Result<Image> {
        ctx.check_image_size(width, height)?;
        Image::new(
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
        )
    }

    /// A target drawing into an engine's image (see [`Image::from_raw`]): RGBA8 UNORM with
    /// colour-attachment usage. Each frame finds it in `initial` — `SyncState::UNDEFINED`
    /// when its contents may be dropped — and leaves it in `final_state` (for the engine's
    /// next pass, or for presenting). Nothing is read back.
    pub fn adopt(image: Image, initial: SyncState, final_state: SyncState) -> Result<Self> {
        if image.format() != Format::Rgba8Unorm || !image.usage().contains(ImageUsage::COLOUR_ATTACHMENT) {
            return Err(crate::Error::AdoptedTargetUnsuitable {
                format: format!("{:?}", image.format()),
                usage: format!("{:?}", image.usage()),
            });
        }
        Ok(Self {
            colour: image,
            readback: None,
            initial,
            final_state: Some(final_state),
            hdr: None,
        })
    }

    /// The last frame's image, read back.
    ///
    /// # Panics
    ///
    /// For an adopted target, which is not read back: the engine owns its pixels.
    pub fn rgba8(&self) -> image::RgbaImage {
        self.readback
            .as_ref()
            .expect("an adopted target is not read back; read the engine's image instead")
            .rgba8()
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

    /// Imports the colour image into `graph`, in the state frames find it in and (for an
    /// adopted image) the state they leave it in.
    pub fn import_colour<'a>(&'a self, graph: &mut FrameGraph<'a>) -> ImageNode {
        graph.import_image("target colour", &self.colour, self.initial, self.final_state)
    }

    /// Adds the pass that copies `colour` (a version of this target's colour image) into the
    /// readback buffer, which ends the frame ready for the host to read; nothing for an
    /// adopted image.
    pub fn add_readback_pass<'a>(&'a self, graph: &mut FrameGraph<'a>, colour: ImageNode) {
        if let Some(readback) = &self.readback {
            super::passes::readback::add_readback_pass(graph, colour, readback);
        }
    }
}
