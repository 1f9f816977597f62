//! Flat-coloured triangles given in NDC: the GPU side of the analytic raster tests.

use super::target::OffscreenTarget;
use super::uniforms::vec3_bytes;
use crate::error::Result;
use crate::gpu::shaders;
use crate::gpu::{
    Buffer, BufferUsage, ColourLoad, DepthTest, Format, GpuContext, GraphicsPipeline, GraphicsPipelineDesc,
    ImageState, VertexAttribute, VertexFormat,
};
use crate::reference::colour::unorm8_to_f32;
use crate::reference::raster::FlatTriangle;

/// Draws [`FlatTriangle`]s, with or without a depth test, for comparison with
/// [`crate::reference::raster::rasterize`].
pub struct FlatRenderer {
    depth_tested: GraphicsPipeline,
    untested: GraphicsPipeline,
}

impl FlatRenderer {
    /// Creates both pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let pipeline = |depth| {
            GraphicsPipeline::new(
                ctx,
                &GraphicsPipelineDesc {
                    name: "flat",
                    vertex: &shaders::FLAT_VERT,
                    fragment: &shaders::FLAT_FRAG,
                    vertex_stride: 12,
                    attributes: &[VertexAttribute {
                        location: 0,
                        format: VertexFormat::Float3,
                        offset: 0,
                    }],
                    bindings: &[],
                    push_constant_size: 16,
                    colour_format: Format::Rgba8Unorm,
                    depth,
                    cull_back_faces: false,
                },
            )
        };
        Ok(Self {
            depth_tested: pipeline(Some(DepthTest { write: true }))?,
            untested: pipeline(None)?,
        })
    }

    /// Clears `target` to `clear`, draws `triangles` in order and reads the result back.
    pub fn render(
        &self,
        ctx: &GpuContext,
        target: &OffscreenTarget,
        clear: [u8; 4],
        triangles: &[FlatTriangle],
        depth_test: bool,
    ) -> Result<image::RgbaImage> {
        let vertices = Buffer::with_data(
            ctx,
            "flat triangles",
            &vec3_bytes(triangles.iter().flat_map(|t| t.positions)),
            BufferUsage::VERTEX,
        )?;
        let pipeline = if depth_test {
            &self.depth_tested
        } else {
            &self.untested
        };
        ctx.submit_and_wait("flat triangles", |rec| {
            rec.transition(
                &target.colour,
                ImageState::Undefined,
                ImageState::ColourAttachment,
            );
            if depth_test {
                rec.transition(
                    &target.depth,
                    ImageState::Undefined,
                    ImageState::DepthStencilAttachment,
                );
            }
            let depth = depth_test.then_some((&target.depth, 1.0));
            rec.begin_rendering(&target.colour, ColourLoad::Clear(clear.map(unorm8_to_f32)), depth);
            rec.bind_pipeline(pipeline);
            rec.bind_vertex_buffer(&vertices);
            for (i, triangle) in triangles.iter().enumerate() {
                let colour: Vec<u8> = triangle
                    .colour
                    .iter()
                    .flat_map(|&c| unorm8_to_f32(c).to_ne_bytes())
                    .collect();
                rec.push_constants(pipeline, &colour);
                rec.draw_range(3, 3 * i as u32);
            }
            rec.end_rendering();
            rec.transition(
                &target.colour,
                ImageState::ColourAttachment,
                ImageState::TransferSrc,
            );
            target.readback.record(rec, &target.colour);
            Ok(())
        })?;
        Ok(target.readback.rgba8())
    }
}
