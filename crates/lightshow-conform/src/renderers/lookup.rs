//! Full-screen lookups of 1D, 3D, cube and array textures, for the texture-shape cases.

use crate::Result;
use lightshow::gpu::shaders;
use lightshow::gpu::{
    Access, ClearValue, ColourOutput, Format, GpuContext, GraphicsPipeline, GraphicsPipelineDesc, Image,
    Sampler, ShaderStage,
};
use lightshow::graph::{Bind, FrameGraph, GraphCache, QueueType};
use lightshow::render::OffscreenTarget;

/// Which texture shape a lookup reads, and how its coordinates come from the pixel position
/// f (0..1 across the target): see `glsl/lookup.frag`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LookupShape {
    /// `u = f.x · a.x + a.y` into a 1D texture.
    Ramp1D,
    /// `a + f.x · b + f.y · c` into a 3D texture: an oblique slice.
    Volume3D,
    /// A 3×2 grid of tiles, one per cube axis.
    Cube,
    /// `a.x` tiles across, tile i reading layer coordinate `i + a.y` of a 2D array.
    Array,
}

/// One pipeline per shape.
pub struct LookupRenderer {
    pipelines: Vec<(LookupShape, GraphicsPipeline)>,
}

impl LookupRenderer {
    /// Creates the pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let shapes = [
            (LookupShape::Ramp1D, &shaders::LOOKUP_FRAG_RAMP_1D),
            (LookupShape::Volume3D, &shaders::LOOKUP_FRAG_VOLUME_3D),
            (LookupShape::Cube, &shaders::LOOKUP_FRAG_CUBE),
            (LookupShape::Array, &shaders::LOOKUP_FRAG_ARRAY),
        ];
        let pipelines = shapes
            .into_iter()
            .map(|(shape, fragment)| {
                let desc = GraphicsPipelineDesc {
                    name: &format!("lookup {shape:?}"),
                    vertex: &shaders::FULLSCREEN_VERT,
                    fragment,
                    vertex_stride: 0,
                    attributes: &[],
                    sets: &[&lightshow::render::interface::lookup::Set0::<()>::KINDS],
                    push_constant_size: lightshow::render::interface::lookup::PUSH_CONSTANT_SIZE,
                    colour_format: Format::Rgba8Unorm,
                    depth_stencil: false,
                    constants: &[],
                    colour_output: ColourOutput::Write,
                    topology: lightshow::gpu::PrimitiveTopology::Triangles,
                };
                Ok((shape, GraphicsPipeline::new(ctx, &desc)?))
            })
            .collect::<Result<_>>()?;
        Ok(Self { pipelines })
    }

    /// Fills `target` with lookups of `texture` (fragment-sampled) through `sampler`; `params`
    /// are the shape's a, b, c vectors.
    pub fn render(
        &self,
        ctx: &GpuContext,
        target: &OffscreenTarget,
        shape: LookupShape,
        texture: &Image,
        sampler: &Sampler,
        params: [[f32; 4]; 3],
    ) -> Result<image::RgbaImage> {
        let pipeline = &self
            .pipelines
            .iter()
            .find(|(s, _)| *s == shape)
            .expect("one pipeline per shape")
            .1;
        let push = lightshow::render::interface::lookup::Lookup {
            a: params[0],
            b: params[1],
            c: params[2],
            size: [target.width() as f32, target.height() as f32, 0.0, 0.0],
        };
        let sampled = Access::SampledRead(ShaderStage::Fragment);
        let mut graph = FrameGraph::new(target.width(), target.height());
        let mut colour = target.import_colour(&mut graph);
        let texture_node =
            graph.import_image("lookup texture", texture, sampled.state(), Some(sampled.state()));
        let push = bytemuck::bytes_of(&push);
        let (pass, set) = graph
            .pass(&format!("lookup {shape:?}"), QueueType::Graphics)
            .clear(
                &mut colour,
                Access::ColourAttachment,
                ClearValue::Colour([0.0, 0.0, 0.0, 1.0]),
            )
            .bind(
                lightshow::render::interface::lookup::Set0 {
                    lookup_texture: Bind::sampled(texture_node, ShaderStage::Fragment, sampler),
                }
                .into_array(),
            );
        pass.record(move |pass| {
            let set = pass.bound_set(pipeline, 0, &set)?;
            let rec = pass.recorder();
            rec.bind_pipeline(pipeline);
            rec.bind_descriptor_set(pipeline, 0, &set);
            rec.push_constants(pipeline, push);
            rec.draw_range(3, 0);
            Ok(())
        });
        target.add_readback_pass(&mut graph, colour);
        graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
        Ok(target.rgba8())
    }
}
