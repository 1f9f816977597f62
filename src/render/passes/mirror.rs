//! Mirror passes, the stencil technique's steps as frame-graph passes (planned by
//! [`crate::render::MirrorPlan`]): **enter** marks a mirror where it shows in its parent view
//! (stencil L → L+1, colour off, depth tested), clears colour to the background and depth to
//! the far plane inside it, then the reflected view is an ordinary opaque pass at stencil L+1; **leave** multiplies the
//! mirror's reflectance into the reflection, writes the mirror's own depth (so what stands
//! in front of it occludes its reflection in later passes) and returns the stencil to L;
//! **opaque** draws mirrors at the last level in their reflectance. Every draw is scissored
//! to the mirror's bounds and uses the scene's frame data (set 0), so the three pipelines
//! serve every mirror at every level.

use glam::Vec4;

use super::super::frame_data::{FrameData, MAX_MIRROR_VERTICES};
use super::super::mirrors::ReflectedView;
use super::super::view::{View, Viewport};
use super::opaque::{OpaqueTargets, SceneInputs, TargetLoad, add_opaque_pass};
use super::post::HDR_FORMAT;
use crate::error::Result;
use crate::gpu::shaders::mirror_vert;
use crate::gpu::{
    Access, ColourOutput, CompareOp, CullMode, DepthState, GpuContext, GraphicsPipeline,
    GraphicsPipelineDesc, RasterState, Recorder, ShaderStage, StencilOp, StencilState, VertexAttribute,
    VertexFormat,
};
use crate::graph::{FrameGraph, QueueType};
use crate::render::interface;
use crate::scene::Mirror;

/// The mirror shaders' push constant (`MirrorDraw` in `glsl/include/mirror_draw.glsl`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MirrorDraw {
    /// The view drawn through.
    pub view: u32,
    /// At depth 1 (the depth reset).
    pub at_far: bool,
    /// Linear RGBA written or multiplied in.
    pub colour: Vec4,
}

impl MirrorDraw {
    /// Bytes of the block.
    pub const SIZE: u32 = interface::mirror::PUSH_CONSTANT_SIZE;

    fn to_bytes(self) -> Vec<u8> {
        let block = interface::mirror::MirrorDraw {
            view: self.view,
            at_far: u32::from(self.at_far),
            pad0: 0,
            pad1: 0,
            colour: self.colour.to_array(),
        };
        bytemuck::bytes_of(&block).to_vec()
    }
}

/// The three mirror pipelines: stencil and depth (no colour), the tint multiplied over a
/// reflection, and the opaque tint of the last level.
pub struct MirrorPipelines {
    stencil: GraphicsPipeline,
    surface: GraphicsPipeline,
    opaque: GraphicsPipeline,
}

impl MirrorPipelines {
    /// Creates them; `clip_distance` when the device writes clip distances.
    pub fn new(ctx: &GpuContext, clip_distance: bool) -> Result<Self> {
        let key = mirror_vert::Key {
            clip: if clip_distance {
                mirror_vert::Clip::Plane
            } else {
                mirror_vert::Clip::None
            },
        };
        let make = |name: &str, colour_output| {
            GraphicsPipeline::new(
                ctx,
                &GraphicsPipelineDesc {
                    name,
                    vertex: key.shader(),
                    fragment: &crate::gpu::shaders::MIRROR_FRAG,
                    vertex_stride: 12,
                    attributes: &[VertexAttribute {
                        location: 0,
                        format: VertexFormat::Float3,
                        offset: 0,
                    }],
                    sets: &[&super::super::mesh_pipelines::FRAME_BINDINGS],
                    push_constant_size: MirrorDraw::SIZE,
                    colour_format: HDR_FORMAT,
                    depth_stencil: true,
                    constants: &[],
                    colour_output,
                    topology: crate::gpu::PrimitiveTopology::Triangles,
                },
            )
        };
        Ok(Self {
            stencil: make("mirror stencil", ColourOutput::Off)?,
            surface: make("mirror surface", ColourOutput::Multiply)?,
            opaque: make("mirror opaque", ColourOutput::Write)?,
        })
    }
}

/// A mirror pass's view of the scene: its inputs, the mirrors, and the pipelines.
#[derive(Clone, Copy)]
pub struct MirrorInputs<'a, 'n> {
    /// What the opaque passes read.
    pub scene: SceneInputs<'a, 'n>,
    /// The scene's mirrors (the frame data holds their outlines).
    pub mirrors: &'a [Mirror],
    /// The mirror pipelines.
    pub pipelines: &'a MirrorPipelines,
    /// Linear RGBA a reflected view starts from where it draws nothing (the scene's
    /// background).
    pub background: Vec4,
}

/// Where the frame data's mirror vertex buffer holds each mirror: (first vertex, count).
pub(crate) fn mirror_ranges(mirrors: &[Mirror]) -> Vec<(u32, u32)> {
    let mut first = 0;
    mirrors
        .iter()
        .map(|m| {
            let count = 3 * (m.outline.len() as u32).saturating_sub(2);
            let range = (first, count);
            first += count;
            range
        })
        .collect()
}

/// The mirrors' outlines as triangle lists (fans), world space, for the vertex buffer.
pub(crate) fn mirror_triangles(mirrors: &[Mirror]) -> Vec<f32> {
    let mut out = Vec::new();
    for m in mirrors {
        for i in 1..m.outline.len().saturating_sub(1) {
            for p in [m.outline[0], m.outline[i], m.outline[i + 1]] {
                out.extend(p.to_array());
            }
        }
    }
    debug_assert!(out.len() / 3 <= MAX_MIRROR_VERTICES);
    out
}

/// Rendering state of one mirror draw: no culling (mirrors are only drawn from the front),
/// `depth`, and the stencil compared against `level`.
fn mirror_state(depth: DepthState, level: u32, pass: StencilOp) -> RasterState {
    RasterState {
        cull: CullMode::None,
        depth,
        stencil: Some(StencilState {
            compare: CompareOp::Equal,
            reference: level,
            compare_mask: 0xff,
            write_mask: 0xff,
            pass,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
        }),
        ..RasterState::default()
    }
}

/// Sets `view`'s viewport and limits draws to `scissor`.
fn scissor_to(rec: &mut Recorder<'_>, view: &View, scissor: Viewport) {
    if let Some(v) = view.viewport {
        rec.set_viewport(v.x, v.y, v.width, v.height);
    }
    rec.set_scissor(scissor.x, scissor.y, scissor.width, scissor.height);
}

/// Draws mirror `index` through `pipeline` with `draw`'s push constant and `state`.
fn draw_mirror(
    rec: &mut Recorder<'_>,
    frame: &FrameData,
    pipeline: &GraphicsPipeline,
    index: usize,
    draw: MirrorDraw,
    state: &RasterState,
) {
    let (first, count) = frame.mirror_range(index);
    rec.set_raster_state(state);
    rec.push_constants(pipeline, &draw.to_bytes());
    rec.draw_range(count, first);
}

/// Adds the passes that enter `node`: mark the mirror in the parent view and reset depth
/// behind it (one pass), then draw the reflected view `child` (an opaque pass).
pub fn add_mirror_enter_passes<'a>(
    graph: &mut FrameGraph<'a>,
    inputs: MirrorInputs<'a, '_>,
    node: ReflectedView,
    parent: &View,
    child: &View,
    targets: &mut OpaqueTargets,
) {
    let name = &inputs.mirrors[node.mirror].name;
    let colour_range = targets.colour_range();
    let vertices = inputs.scene.frame_nodes.mirror_vertices;
    let views = inputs.scene.frame_nodes.views;
    let parent = *parent;
    let (stencil, opaque) = (&inputs.pipelines.stencil, &inputs.pipelines.opaque);
    let frame = inputs.scene.frame;
    let background = inputs.background;
    graph
        .pass(
            &format!("mirror {name} L{} mark", node.level),
            QueueType::Graphics,
        )
        .write_range(&mut targets.colour, Access::ColourAttachment, colour_range)
        .write(&mut targets.depth, Access::DepthStencilWrite)
        .read(vertices, Access::VertexBuffer)
        .read(views, Access::StorageRead(ShaderStage::Vertex))
        .record(move |pass| {
            let rec = pass.recorder();
            scissor_to(rec, &parent, node.scissor);
            rec.bind_vertex_buffer(frame.mirror_vertices());
            rec.bind_pipeline(stencil);
            rec.bind_descriptor_set(stencil, 0, frame.set());
            let mark = mirror_state(
                DepthState {
                    test: true,
                    write: false,
                    compare: CompareOp::LessOrEqual,
                },
                node.level - 1,
                StencilOp::IncrementClamp,
            );
            let draw = MirrorDraw {
                view: node.parent,
                at_far: false,
                colour: Vec4::ZERO,
            };
            draw_mirror(rec, frame, stencil, node.mirror, draw, &mark);
            // Inside the mark: the background's colour at the far plane, what the reflected
            // view draws over.
            rec.bind_pipeline(opaque);
            rec.bind_descriptor_set(opaque, 0, frame.set());
            let reset = mirror_state(
                DepthState {
                    test: true,
                    write: true,
                    compare: CompareOp::Always,
                },
                node.level,
                StencilOp::Keep,
            );
            let draw = MirrorDraw {
                at_far: true,
                colour: background,
                ..draw
            };
            draw_mirror(rec, frame, opaque, node.mirror, draw, &reset);
            Ok(())
        });
    add_opaque_pass(graph, inputs.scene, node.view, child, targets, TargetLoad::Keep);
}

/// Adds the pass that leaves `node`: the mirror's reflectance multiplied into its
/// reflection, its depth written, its stencil returned to the parent's level.
pub fn add_mirror_leave_pass<'a>(
    graph: &mut FrameGraph<'a>,
    inputs: MirrorInputs<'a, '_>,
    node: ReflectedView,
    parent: &View,
    targets: &mut OpaqueTargets,
) {
    let mirror = &inputs.mirrors[node.mirror];
    let colour = mirror.reflectance().extend(1.0);
    let colour_range = targets.colour_range();
    let vertices = inputs.scene.frame_nodes.mirror_vertices;
    let views = inputs.scene.frame_nodes.views;
    let parent = *parent;
    let pipeline = &inputs.pipelines.surface;
    let frame = inputs.scene.frame;
    graph
        .pass(
            &format!("mirror {} L{} surface", mirror.name, node.level),
            QueueType::Graphics,
        )
        .write_range(&mut targets.colour, Access::ColourAttachment, colour_range)
        .write(&mut targets.depth, Access::DepthStencilWrite)
        .read(vertices, Access::VertexBuffer)
        .read(views, Access::StorageRead(ShaderStage::Vertex))
        .record(move |pass| {
            let rec = pass.recorder();
            scissor_to(rec, &parent, node.scissor);
            rec.bind_pipeline(pipeline);
            rec.bind_descriptor_set(pipeline, 0, frame.set());
            rec.bind_vertex_buffer(frame.mirror_vertices());
            let state = mirror_state(
                DepthState {
                    test: true,
                    write: true,
                    compare: CompareOp::Always,
                },
                node.level,
                StencilOp::DecrementClamp,
            );
            let draw = MirrorDraw {
                view: node.parent,
                at_far: false,
                colour,
            };
            draw_mirror(rec, frame, pipeline, node.mirror, draw, &state);
            Ok(())
        });
}

/// Adds the pass that draws `mirrors` opaque in their reflectance in view `view_index`
/// (`view`), where the stencil holds `level`: the last level of recursion.
#[allow(clippy::too_many_arguments)]
pub fn add_mirror_opaque_pass<'a>(
    graph: &mut FrameGraph<'a>,
    inputs: MirrorInputs<'a, '_>,
    view_index: u32,
    view: &View,
    level: u32,
    mirrors: &[usize],
    scissor: Viewport,
    targets: &mut OpaqueTargets,
) {
    let colour_range = targets.colour_range();
    let vertices = inputs.scene.frame_nodes.mirror_vertices;
    let views = inputs.scene.frame_nodes.views;
    let view = *view;
    let pipeline = &inputs.pipelines.opaque;
    let frame = inputs.scene.frame;
    let draws: Vec<(usize, Vec4)> = mirrors
        .iter()
        .map(|&m| (m, inputs.mirrors[m].reflectance().extend(1.0)))
        .collect();
    graph
        .pass(&format!("mirrors L{level} opaque"), QueueType::Graphics)
        .write_range(&mut targets.colour, Access::ColourAttachment, colour_range)
        .write(&mut targets.depth, Access::DepthStencilWrite)
        .read(vertices, Access::VertexBuffer)
        .read(views, Access::StorageRead(ShaderStage::Vertex))
        .record(move |pass| {
            let rec = pass.recorder();
            scissor_to(rec, &view, scissor);
            rec.bind_pipeline(pipeline);
            rec.bind_descriptor_set(pipeline, 0, frame.set());
            rec.bind_vertex_buffer(frame.mirror_vertices());
            let depth = DepthState {
                test: true,
                write: true,
                compare: CompareOp::LessOrEqual,
            };
            let state = mirror_state(depth, level, StencilOp::Keep);
            for (m, colour) in draws {
                let draw = MirrorDraw {
                    view: view_index,
                    at_far: false,
                    colour,
                };
                draw_mirror(rec, frame, pipeline, m, draw, &state);
            }
            Ok(())
        });
}
