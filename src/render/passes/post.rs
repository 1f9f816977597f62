//! Post effects as frame-graph passes on linear HDR light, before the output transform: each
//! a compute pass rewriting the HDR image in place, texel for texel.

use crate::error::Result;
use crate::gpu::shaders::{self, ShaderBinary};
use crate::gpu::{
    BindingKind, ColourOutput, ComputePipeline, Format, GpuContext, GraphicsPipeline, GraphicsPipelineDesc,
    Sampler, ShaderStage,
};
use crate::graph::{Bind, FrameGraph, ImageNode, QueueType};
use crate::render::interface;
use crate::sampling::{AddressMode, SamplerDesc};

/// The format of the HDR images shading and post effects write (linear light).
pub const HDR_FORMAT: Format = Format::Rgba16Float;

/// A post effect. Each has a CPU twin in [`crate::reference::post`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PostEffect {
    /// The chapter's intensity, 0.299 R + 0.587 G + 0.114 B, of linear light.
    Grayscale,
    /// 1 − rgb.
    Invert,
}

impl PostEffect {
    /// Applies the CPU twin to linear RGBA.
    pub fn reference(self, colour: glam::Vec4) -> glam::Vec4 {
        match self {
            Self::Grayscale => crate::reference::post::grayscale(colour),
            Self::Invert => crate::reference::post::invert(colour),
        }
    }

    fn shader(self) -> &'static ShaderBinary {
        match self {
            Self::Grayscale => &shaders::POST_COMP_GRAYSCALE,
            Self::Invert => &shaders::POST_COMP_INVERT,
        }
    }
}

/// A full-screen pipeline of `fragment` (its descriptor `sets` and push constants as the
/// fragment shader declares them) writing `format`.
pub(crate) fn fullscreen_pipeline(
    ctx: &GpuContext,
    name: &str,
    fragment: &'static ShaderBinary,
    format: Format,
    sets: &[&[BindingKind]],
    push_constant_size: u32,
) -> Result<GraphicsPipeline> {
    GraphicsPipeline::new(
        ctx,
        &GraphicsPipelineDesc {
            name,
            vertex: &shaders::FULLSCREEN_VERT,
            fragment,
            vertex_stride: 0,
            attributes: &[],
            sets,
            push_constant_size,
            colour_format: format,
            depth_stencil: false,
            constants: &[],
            colour_output: ColourOutput::Write,
            topology: crate::gpu::PrimitiveTopology::Triangles,
        },
    )
}

/// The sampler full-screen passes read their source through (texel fetches; the sampler is
/// only there for the combined image-sampler binding).
pub(crate) fn fullscreen_sampler(ctx: &GpuContext) -> Result<Sampler> {
    Sampler::new(ctx, &SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge))
}

/// Pipelines for every post effect.
pub struct PostPipelines {
    grayscale: ComputePipeline,
    invert: ComputePipeline,
}

impl PostPipelines {
    /// Creates the pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let pipeline = |effect: PostEffect| {
            ComputePipeline::new(
                ctx,
                &format!("post {effect:?}"),
                effect.shader(),
                &[&interface::post::Set0::<()>::KINDS],
                interface::post::PUSH_CONSTANT_SIZE,
            )
        };
        Ok(Self {
            grayscale: pipeline(PostEffect::Grayscale)?,
            invert: pipeline(PostEffect::Invert)?,
        })
    }

    fn pipeline(&self, effect: PostEffect) -> &ComputePipeline {
        match effect {
            PostEffect::Grayscale => &self.grayscale,
            PostEffect::Invert => &self.invert,
        }
    }
}

/// Adds a pass that applies `effect` to `colour` (an [`HDR_FORMAT`] image) in place: every
/// texel is read and rewritten by its own invocation, so no second image is needed; `colour`
/// becomes the written version. A transient gets the STORAGE usage this needs from the graph;
/// an imported image must have been created with it.
pub fn add_post_pass<'a>(
    graph: &mut FrameGraph<'a>,
    pipelines: &'a PostPipelines,
    effect: PostEffect,
    colour: &mut ImageNode,
) {
    let pipeline = pipelines.pipeline(effect);
    let (pass, set) = graph.pass(&format!("post {effect:?}"), QueueType::Compute).bind(
        interface::post::Set0 {
            colour: Bind::storage(colour, ShaderStage::Compute),
        }
        .into_array(),
    );
    let image = *colour;
    pass.record(move |pass| {
        let img = pass.image(image);
        let (width, height) = (img.width(), img.height());
        let set = pass.bound_set(pipeline, 0, &set)?;
        let size = interface::post::Size {
            size: [width, height],
        };
        let rec = pass.recorder();
        rec.bind_pipeline(pipeline);
        rec.bind_descriptor_set(pipeline, 0, &set);
        rec.push_constants(pipeline, bytemuck::bytes_of(&size));
        rec.dispatch(width.div_ceil(8), height.div_ceil(8), 1);
        Ok(())
    });
}
