//! The display transform, the frame's one output pass: linear HDR light, tone mapped by the
//! scene's operator, clamped and sRGB-encoded into the 8-bit target. Twin:
//! [`crate::reference::tonemap::display`].

use super::post::{fullscreen_pipeline, fullscreen_sampler};
use crate::error::Result;
use crate::gpu::shaders;
use crate::gpu::{Access, Format, GpuContext, GraphicsPipeline, Sampler, ShaderStage};
use crate::graph::{Bind, FrameGraph, ImageNode, QueueType};
use crate::render::interface;
use crate::scene::Tonemap;

/// The output pipeline and the sampler it reads the HDR image through.
pub struct OutputPipeline {
    pipeline: GraphicsPipeline,
    sampler: Sampler,
}

impl OutputPipeline {
    /// Creates the pipeline (writing [`Format::Rgba8Unorm`]).
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            pipeline: fullscreen_pipeline(
                ctx,
                "output",
                &shaders::OUTPUT_FRAG,
                Format::Rgba8Unorm,
                &[&interface::output::Set0::<()>::KINDS],
                interface::output::PUSH_CONSTANT_SIZE,
            )?,
            sampler: fullscreen_sampler(ctx)?,
        })
    }
}

/// The shader's code for an operator (`glsl/include/tonemap.glsl`).
fn tonemap_code(tonemap: Tonemap) -> u32 {
    match tonemap {
        Tonemap::None => 0,
        Tonemap::KhronosNeutral => 1,
        Tonemap::Aces => 2,
    }
}

/// What the output pass does to the HDR image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OutputTransform {
    /// The tone mapping.
    pub tonemap: Tonemap,
    /// Divide colour by alpha first (the HDR image is premultiplied; 8-bit outputs with alpha
    /// hold straight alpha). `false`: colour as it is, which for opaque images is the same.
    pub straight_alpha: bool,
}

impl From<Tonemap> for OutputTransform {
    fn from(tonemap: Tonemap) -> Self {
        Self {
            tonemap,
            straight_alpha: false,
        }
    }
}

/// Adds the pass writing all of `target` (RGBA8 UNORM, its contents discarded) from the HDR
/// image `hdr` through the tone mapping and sRGB encoding; `target` becomes the written
/// version.
pub fn add_output_pass<'a>(
    graph: &mut FrameGraph<'a>,
    output: &'a OutputPipeline,
    transform: impl Into<OutputTransform>,
    hdr: ImageNode,
    target: &mut ImageNode,
) {
    let transform = transform.into();
    let push = interface::output::Output {
        tonemap: tonemap_code(transform.tonemap),
        straight_alpha: u32::from(transform.straight_alpha),
    };
    let (pass, set) = graph.pass("output", QueueType::Graphics).bind(
        interface::output::Set0 {
            hdr: Bind::sampled(hdr, ShaderStage::Fragment, &output.sampler),
        }
        .into_array(),
    );
    pass.write(target, Access::ColourAttachment).record(move |pass| {
        let set = pass.bound_set(&output.pipeline, 0, &set)?;
        let rec = pass.recorder();
        rec.bind_pipeline(&output.pipeline);
        rec.bind_descriptor_set(&output.pipeline, 0, &set);
        rec.push_constants(&output.pipeline, bytemuck::bytes_of(&push));
        rec.draw_range(3, 0);
        Ok(())
    });
}
