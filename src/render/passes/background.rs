//! The environment drawn as the background (`Environment::background`): a triangle at the
//! far plane over each view, first in the view's opaque pass, with the view's own raster
//! state (so a mirror's stencil level shows the reflected sky), depth tested less-or-equal
//! and never written, so that everything the pass draws after it lies in front.

use super::post::HDR_FORMAT;
use crate::error::Result;
use crate::gpu::{
    ColourOutput, CompareOp, CullMode, DepthState, GpuContext, GraphicsPipeline, GraphicsPipelineDesc,
    RasterState, Recorder,
};
use crate::render::layouts::DrawIndices;

/// The background's pipeline: the frame's set 0 (views and the environment cube), the mesh
/// shaders' push constant (its view), no vertex buffer.
pub(crate) fn background_pipeline(ctx: &GpuContext) -> Result<GraphicsPipeline> {
    GraphicsPipeline::new(
        ctx,
        &GraphicsPipelineDesc {
            name: "environment background",
            vertex: &crate::gpu::shaders::BACKGROUND_VERT,
            fragment: &crate::gpu::shaders::BACKGROUND_FRAG,
            vertex_stride: 0,
            attributes: &[],
            sets: &[&crate::render::mesh_pipelines::FRAME_BINDINGS],
            push_constant_size: crate::render::interface::background::PUSH_CONSTANT_SIZE,
            colour_format: HDR_FORMAT,
            depth_stencil: true,
            constants: &[],
            colour_output: ColourOutput::Write,
            topology: crate::gpu::PrimitiveTopology::Triangles,
        },
    )
}

/// Records the background of view `view` with `frame_set` (set 0) bound, under the view's
/// `raster` state with the depth test turned to less-or-equal against the far plane and
/// writes off. Leaves the state it set; the caller sets its own again.
pub(crate) fn record_background(
    rec: &mut Recorder<'_>,
    pipeline: &GraphicsPipeline,
    frame_set: &crate::gpu::DescriptorSet,
    view: u32,
    raster: RasterState,
) {
    rec.set_raster_state(&RasterState {
        cull: CullMode::None,
        depth: DepthState {
            test: true,
            write: false,
            compare: CompareOp::LessOrEqual,
        },
        ..raster
    });
    rec.bind_pipeline(pipeline);
    rec.bind_descriptor_set(pipeline, 0, frame_set);
    rec.push_constants(pipeline, &DrawIndices { material: 0, view }.to_bytes());
    rec.draw_range(3, 0);
}
