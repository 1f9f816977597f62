//! A textured quad in clip space, perspective-correct or affine, with any sampler: the GPU
//! side of the texture-sampling conformance cases.

use crate::Result;
use lightshow::gpu::shaders;
use lightshow::gpu::{
    Access, Buffer, BufferUsage, ClearValue, ColourOutput, Format, GpuContext, GraphicsPipeline,
    GraphicsPipelineDesc, Image, Sampler, ShaderStage, SyncState, VertexAttribute, VertexFormat,
};
use lightshow::graph::{Bind, FrameGraph, GraphCache, QueueType};
use lightshow::reference::raster::TexturedQuad;
use lightshow::render::{OffscreenTarget, f32_bytes};

/// How texture coordinates are interpolated across a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UvMapping {
    /// Perspective-correct (u/w, v/w, 1/w linear in screen space).
    Perspective,
    /// Affine (u, v linear in screen space), as old software rasterizers did; made from
    /// perspective-correct interpolation of uv·w, so it is right on every driver.
    Affine,
    /// Affine through GLSL `noperspective`: the driver's own, for checking drivers only
    /// (lavapipe 22.3.6 gets it wrong, see the `texture_noperspective` case).
    DriverNoPerspective,
}

/// One textured quad to draw.
#[derive(Clone, Copy)]
pub struct TexturedDraw<'a> {
    /// Geometry and texture coordinates.
    pub quad: &'a TexturedQuad,
    /// The texture, in fragment-sampled state.
    pub texture: &'a Image,
    /// How it is sampled.
    pub sampler: &'a Sampler,
    /// How coordinates are interpolated.
    pub mapping: UvMapping,
    /// Clear colour around the quad.
    pub clear: [f32; 4],
}

/// Pipelines for both mappings.
pub struct TexturedQuadRenderer {
    perspective: GraphicsPipeline,
    affine: GraphicsPipeline,
    noperspective: GraphicsPipeline,
}

impl TexturedQuadRenderer {
    /// Creates both pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let pipeline = |mapping: UvMapping| {
            let (vertex, fragment) = match mapping {
                UvMapping::Perspective => (
                    &shaders::TEXTURED_VERT_PERSPECTIVE,
                    &shaders::TEXTURED_FRAG_PERSPECTIVE,
                ),
                UvMapping::Affine => (&shaders::TEXTURED_VERT_AFFINE, &shaders::TEXTURED_FRAG_AFFINE),
                UvMapping::DriverNoPerspective => (
                    &shaders::TEXTURED_VERT_NOPERSPECTIVE,
                    &shaders::TEXTURED_FRAG_NOPERSPECTIVE,
                ),
            };
            GraphicsPipeline::new(
                ctx,
                &GraphicsPipelineDesc {
                    name: &format!("textured quad {mapping:?}"),
                    vertex,
                    fragment,
                    vertex_stride: 24,
                    attributes: &[
                        VertexAttribute {
                            location: 0,
                            format: VertexFormat::Float4,
                            offset: 0,
                        },
                        VertexAttribute {
                            location: 1,
                            format: VertexFormat::Float2,
                            offset: 16,
                        },
                    ],
                    sets: &[&lightshow::render::interface::textured::Set0::<()>::KINDS],
                    push_constant_size: lightshow::render::interface::textured::PUSH_CONSTANT_SIZE,
                    colour_format: Format::Rgba8Unorm,
                    depth_stencil: false,
                    constants: &[],
                    colour_output: ColourOutput::Write,
                    topology: lightshow::gpu::PrimitiveTopology::Triangles,
                },
            )
        };
        Ok(Self {
            perspective: pipeline(UvMapping::Perspective)?,
            affine: pipeline(UvMapping::Affine)?,
            noperspective: pipeline(UvMapping::DriverNoPerspective)?,
        })
    }

    /// Clears `target`, draws the quad sampling its texture, and reads the result back.
    pub fn render(
        &self,
        ctx: &GpuContext,
        target: &OffscreenTarget,
        draw: &TexturedDraw<'_>,
    ) -> Result<image::RgbaImage> {
        let TexturedDraw {
            quad,
            texture,
            sampler,
            mapping,
            clear,
        } = *draw;
        let vertices: Vec<f32> = [0, 1, 2, 0, 2, 3]
            .iter()
            .flat_map(|&i| quad.clip[i].to_array().into_iter().chain(quad.uv[i].to_array()))
            .collect();
        let vertices = Buffer::with_data(ctx, "textured quad", &f32_bytes(vertices), BufferUsage::VERTEX)?;
        let pipeline = match mapping {
            UvMapping::Perspective => &self.perspective,
            UvMapping::Affine => &self.affine,
            UvMapping::DriverNoPerspective => &self.noperspective,
        };
        let sampled = Access::SampledRead(ShaderStage::Fragment);
        let mut graph = FrameGraph::new(target.width(), target.height());
        let mut colour = target.import_colour(&mut graph);
        let texture_node = graph.import_image("texture", texture, sampled.state(), Some(sampled.state()));
        let vertex_input = graph.import_buffer("quad vertices", &vertices, SyncState::UNDEFINED, None);
        let (pass, set) = graph
            .pass("textured quad", QueueType::Graphics)
            .clear(&mut colour, Access::ColourAttachment, ClearValue::Colour(clear))
            .bind(
                lightshow::render::interface::textured::Set0 {
                    base_texture: Bind::sampled(texture_node, ShaderStage::Fragment, sampler),
                }
                .into_array(),
            );
        pass.read(vertex_input, Access::VertexBuffer).record(move |pass| {
            let set = pass.bound_set(pipeline, 0, &set)?;
            let vertices = pass.buffer(vertex_input);
            let rec = pass.recorder();
            rec.bind_pipeline(pipeline);
            rec.bind_descriptor_set(pipeline, 0, &set);
            rec.bind_vertex_buffer(vertices);
            rec.draw_range(6, 0);
            Ok(())
        });
        target.add_readback_pass(&mut graph, colour);
        graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
        Ok(target.rgba8())
    }
}
