//! Full-screen post effects as frame-graph passes: each samples the previous image texel for
//! texel and writes a new one.

use std::cell::RefCell;

use crate::error::Result;
use crate::gpu::shaders::{self, ShaderBinary};
use crate::gpu::{
    Access, BindingKind, Descriptor, DescriptorSet, Format, GpuContext, GraphicsPipeline,
    GraphicsPipelineDesc, Sampler, ShaderStage,
};
use crate::graph::{FrameGraph, Handle, QueueType};
use crate::sampling::{AddressMode, SamplerDesc};

/// A post effect. Each has a CPU twin in [`crate::reference::post`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PostEffect {
    /// Rec. 601 luma.
    Grayscale,
    /// 1 − rgb.
    Invert,
}

impl PostEffect {
    fn shader(self) -> &'static ShaderBinary {
        match self {
            Self::Grayscale => &shaders::POST_FRAG_GRAYSCALE,
            Self::Invert => &shaders::POST_FRAG_INVERT,
        }
    }

    /// Applies the CPU twin.
    pub fn reference(self, image: &image::RgbaImage) -> image::RgbaImage {
        match self {
            Self::Grayscale => crate::reference::post::grayscale(image),
            Self::Invert => crate::reference::post::invert(image),
        }
    }
}

/// Pipelines for every post effect, and the sampler they read through.
pub struct PostPipelines {
    grayscale: GraphicsPipeline,
    invert: GraphicsPipeline,
    sampler: Sampler,
}

impl PostPipelines {
    /// Creates the pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let pipeline = |effect: PostEffect| {
            GraphicsPipeline::new(
                ctx,
                &GraphicsPipelineDesc {
                    name: &format!("post {effect:?}"),
                    vertex: &shaders::FULLSCREEN_VERT,
                    fragment: effect.shader(),
                    vertex_stride: 0,
                    attributes: &[],
                    bindings: &[BindingKind::SampledTexture],
                    push_constant_size: 0,
                    colour_format: Format::Rgba8Unorm,
                    depth: None,
                    cull_back_faces: false,
                },
            )
        };
        let sampler = Sampler::new(ctx, &SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge))?;
        Ok(Self {
            grayscale: pipeline(PostEffect::Grayscale)?,
            invert: pipeline(PostEffect::Invert)?,
            sampler,
        })
    }

    fn pipeline(&self, effect: PostEffect) -> &GraphicsPipeline {
        match effect {
            PostEffect::Grayscale => &self.grayscale,
            PostEffect::Invert => &self.invert,
        }
    }

    /// Adds a pass that applies `effect` to `source` and writes all of `destination`
    /// (discarding it). Descriptor sets made while recording go into `keep`, which must live
    /// until the graph has executed.
    pub fn add_pass<'a>(
        &'a self,
        ctx: &'a GpuContext,
        graph: &mut FrameGraph<'a>,
        effect: PostEffect,
        source: Handle,
        destination: Handle,
        keep: &'a RefCell<Vec<DescriptorSet>>,
    ) -> Handle {
        let pass = graph.add_pass(&format!("post {effect:?}"), QueueType::Graphics);
        graph.read(pass, source, Access::SampledRead(ShaderStage::Fragment));
        let written = graph.write(pass, destination, Access::ColourAttachment);
        let pipeline = self.pipeline(effect);
        graph.set_record(pass, move |pass| {
            let set = DescriptorSet::new(
                ctx,
                pipeline,
                &[Descriptor::Texture(pass.image(source), &self.sampler)],
            )?;
            let rec = pass.recorder();
            rec.bind_pipeline(pipeline);
            rec.bind_descriptor_set(pipeline, &set);
            rec.draw_range(3, 0);
            keep.borrow_mut().push(set);
            Ok(())
        });
        written
    }
}
