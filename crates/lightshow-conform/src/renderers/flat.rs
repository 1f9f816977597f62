//! Flat-coloured triangles given in NDC, as a frame graph: the GPU side of the analytic raster
//! tests.

use crate::Result;
use lightshow::blending::BlendState;
use lightshow::gpu::shaders;
use lightshow::gpu::{
    Access, Buffer, BufferUsage, ClearValue, ColourOutput, DepthState, Format, GpuContext, GraphicsPipeline,
    GraphicsPipelineDesc, LoadOp, RasterState, Recorder, SyncState, VertexAttribute, VertexFormat,
};
use lightshow::graph::{FrameGraph, GraphCache, ImageSize, QueueType, TransientImageDesc};
use lightshow::reference::colour::unorm8_to_f32;
use lightshow::reference::raster::FlatTriangle;
use lightshow::render::{OffscreenTarget, vec3_bytes};

/// Draws [`FlatTriangle`]s, with or without a depth test, for comparison with
/// [`lightshow::reference::raster::rasterize`].
pub struct FlatRenderer {
    depth_tested: GraphicsPipeline,
    untested: GraphicsPipeline,
}

/// The flat pipeline with or without a depth buffer, writing its colour as `output` says.
fn flat_pipeline(ctx: &GpuContext, depth: bool, output: ColourOutput) -> Result<GraphicsPipeline> {
    Ok(GraphicsPipeline::new(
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
            sets: &[],
            push_constant_size: lightshow::render::interface::flat::PUSH_CONSTANT_SIZE,
            colour_format: Format::Rgba8Unorm,
            depth_stencil: depth,
            constants: &[],
            colour_output: output,
            topology: lightshow::gpu::PrimitiveTopology::Triangles,
        },
    )?)
}

impl FlatRenderer {
    /// Creates both pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            depth_tested: flat_pipeline(ctx, true, ColourOutput::Write)?,
            untested: flat_pipeline(ctx, false, ColourOutput::Write)?,
        })
    }

    /// A pipeline that blends flat triangles by `state`, for [`Self::render_blended`].
    pub fn blend_pipeline(ctx: &GpuContext, state: BlendState) -> Result<GraphicsPipeline> {
        flat_pipeline(ctx, false, ColourOutput::Blend(state))
    }

    /// Clears `target` to `clear`, draws `under` (written, no depth test), then `over`
    /// through `blended` (a [`Self::blend_pipeline`]) in a second pass, and reads the result
    /// back.
    pub fn render_blended(
        &self,
        ctx: &GpuContext,
        target: &OffscreenTarget,
        clear: [u8; 4],
        under: &[FlatTriangle],
        over: &[FlatTriangle],
        blended: &GraphicsPipeline,
    ) -> Result<image::RgbaImage> {
        let vertices = Buffer::with_data(
            ctx,
            "flat triangles",
            &vec3_bytes(under.iter().chain(over).flat_map(|t| t.positions)),
            BufferUsage::VERTEX,
        )?;
        let mut graph = FrameGraph::new(target.width(), target.height());
        let mut colour = target.import_colour(&mut graph);
        let vertex_input = graph.import_buffer("flat triangles", &vertices, SyncState::UNDEFINED, None);
        let written = &self.untested;
        graph
            .pass("flat triangles under", QueueType::Graphics)
            .clear(
                &mut colour,
                Access::ColourAttachment,
                ClearValue::Colour(clear.map(unorm8_to_f32)),
            )
            .read(vertex_input, Access::VertexBuffer)
            .record(move |pass| {
                let vertices = pass.buffer(vertex_input);
                let rec = pass.recorder();
                rec.bind_pipeline(written);
                rec.bind_vertex_buffer(vertices);
                record_triangles(rec, written, under, 0);
                Ok(())
            });
        let first = 3 * under.len() as u32;
        graph
            .pass("flat triangles blended over", QueueType::Graphics)
            .write(&mut colour, Access::ColourAttachment)
            .read(vertex_input, Access::VertexBuffer)
            .record(move |pass| {
                let vertices = pass.buffer(vertex_input);
                let rec = pass.recorder();
                rec.bind_pipeline(blended);
                rec.bind_vertex_buffer(vertices);
                record_triangles(rec, blended, over, first);
                Ok(())
            });
        target.add_readback_pass(&mut graph, colour);
        graph.execute(ctx, &mut GraphCache::default())?;
        Ok(target.rgba8())
    }

    /// Clears `target` to `clear` in a first pass drawing `passes[0]`, then draws each later
    /// slice in a pass of its own over what the earlier ones left (no depth test), and reads
    /// the result back. Returns the image and the load op the graph chose for the colour
    /// attachment of each pass.
    pub fn render_in_passes(
        &self,
        ctx: &GpuContext,
        target: &OffscreenTarget,
        clear: [u8; 4],
        passes: &[&[FlatTriangle]],
    ) -> Result<(image::RgbaImage, Vec<LoadOp>)> {
        let vertices = Buffer::with_data(
            ctx,
            "flat triangles",
            &vec3_bytes(passes.iter().flat_map(|p| p.iter().flat_map(|t| t.positions))),
            BufferUsage::VERTEX,
        )?;
        let mut graph = FrameGraph::new(target.width(), target.height());
        let mut colour = target.import_colour(&mut graph);
        let vertex_input = graph.import_buffer("flat triangles", &vertices, SyncState::UNDEFINED, None);
        let mut first_vertex = 0;
        for (i, &triangles) in passes.iter().enumerate() {
            let pass = graph.pass(&format!("flat triangles {i}"), QueueType::Graphics);
            let pass = if i == 0 {
                let clear = ClearValue::Colour(clear.map(unorm8_to_f32));
                pass.clear(&mut colour, Access::ColourAttachment, clear)
            } else {
                pass.write(&mut colour, Access::ColourAttachment)
            };
            let pipeline = &self.untested;
            pass.read(vertex_input, Access::VertexBuffer).record(move |pass| {
                let vertices = pass.buffer(vertex_input);
                let rec = pass.recorder();
                rec.bind_pipeline(pipeline);
                rec.bind_vertex_buffer(vertices);
                record_triangles(rec, pipeline, triangles, first_vertex);
                Ok(())
            });
            first_vertex += 3 * triangles.len() as u32;
        }
        target.add_readback_pass(&mut graph, colour);
        let mut cache = GraphCache::default();
        graph.execute(ctx, &mut cache)?;
        let loads = cache
            .compiled()
            .map(|c| {
                c.passes
                    .iter()
                    .filter_map(|p| p.attachments.first().map(|a| a.load))
                    .collect()
            })
            .unwrap_or_default();
        Ok((target.rgba8(), loads))
    }

    /// Clears `target` to `clear`, draws `triangles` in order (with a transient depth buffer
    /// when `depth_test`) and reads the result back.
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
        let mut graph = FrameGraph::new(target.width(), target.height());
        let mut colour = target.import_colour(&mut graph);
        let vertex_input = graph.import_buffer("flat triangles", &vertices, SyncState::UNDEFINED, None);
        let mut depth = graph.create_image(
            "depth",
            TransientImageDesc::new(ImageSize::Output, Format::DepthStencil),
        );
        let mut pass = graph.pass("flat triangles", QueueType::Graphics).clear(
            &mut colour,
            Access::ColourAttachment,
            ClearValue::Colour(clear.map(unorm8_to_f32)),
        );
        if depth_test {
            pass = pass.clear(
                &mut depth,
                Access::DepthStencilWrite,
                ClearValue::DepthStencil(1.0, 0),
            );
        }
        let state = RasterState {
            depth: if depth_test {
                DepthState::LESS_WRITE
            } else {
                DepthState::OFF
            },
            ..RasterState::default()
        };
        pass.read(vertex_input, Access::VertexBuffer).record(move |pass| {
            let vertices = pass.buffer(vertex_input);
            let rec = pass.recorder();
            rec.bind_pipeline(pipeline);
            rec.set_raster_state(&state);
            rec.bind_vertex_buffer(vertices);
            record_triangles(rec, pipeline, triangles, 0);
            Ok(())
        });
        target.add_readback_pass(&mut graph, colour);
        graph.execute(ctx, &mut GraphCache::default())?;
        Ok(target.rgba8())
    }
}

/// One draw per triangle, its colour in push constants; vertices from `first_vertex` on.
fn record_triangles(
    rec: &mut Recorder<'_>,
    pipeline: &GraphicsPipeline,
    triangles: &[FlatTriangle],
    first_vertex: u32,
) {
    for (i, triangle) in triangles.iter().enumerate() {
        let colour = lightshow::render::interface::flat::Flat {
            colour: triangle.colour.map(unorm8_to_f32),
        };
        rec.push_constants(pipeline, bytemuck::bytes_of(&colour));
        rec.draw_range(3, first_vertex + 3 * i as u32);
    }
}
