//! The opaque pass: every object of a scene drawn through one view, into a colour image (a
//! layer of it, for cube faces) and a depth-stencil image, with the view's winding, stencil
//! test and viewport as dynamic state, so every view shares the scene's pipelines.

use super::super::frame_data::{FrameData, FrameNodes};
use super::super::layouts::DrawIndices;
use super::super::mesh_pipelines::MeshShaders;
use super::super::scene_gpu::{DrawItem, SceneGpu, SceneNodes};
use super::super::view::View;
use super::post::HDR_FORMAT;
use crate::gpu::{Access, ClearValue, CullMode, DepthState, Format, RasterState, ShaderStage, Subresources};
use crate::graph::{FrameGraph, ImageNode, ImageSize, QueueType, SetRead, TransientImageDesc};
use crate::render::interface;

/// What an opaque pass draws into; each node moves to the version the pass writes.
#[derive(Debug, Clone, Copy)]
pub struct OpaqueTargets {
    /// An [`HDR_FORMAT`] colour image.
    pub colour: ImageNode,
    /// The layer of `colour` drawn into (a cube face; 0 for a plain image).
    pub layer: u32,
    /// A depth-stencil image of the same size.
    pub depth: ImageNode,
}

impl OpaqueTargets {
    /// The part of `colour` drawn into: level 0 of `layer`.
    pub fn colour_range(&self) -> Subresources {
        Subresources {
            base_level: 0,
            level_count: 1,
            base_layer: self.layer,
            layer_count: 1,
        }
    }

    /// A new HDR colour transient and depth-stencil transient of `size` in `graph`, drawn
    /// into at layer 0.
    pub fn transient(graph: &mut FrameGraph<'_>, size: ImageSize) -> Self {
        Self {
            colour: graph.create_image("scene colour", TransientImageDesc::new(size, HDR_FORMAT)),
            layer: 0,
            depth: graph.create_image("depth", TransientImageDesc::new(size, Format::DepthStencil)),
        }
    }
}

/// What the pass does with its targets' earlier contents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetLoad {
    /// Clear colour to this linear RGBA, depth to 1 and stencil to 0.
    Clear([f32; 4]),
    /// Keep them (a second view drawing beside or over the first).
    Keep,
    /// Keep colour and stencil, clear depth to 1: a view drawn through a stencil mask over
    /// what is there, whose own geometry lies behind what the mask's pass drew.
    ClearDepth,
}

/// The scene, its frame data and their nodes in the graph, as an opaque pass reads them.
#[derive(Clone, Copy)]
pub struct SceneInputs<'a, 'n> {
    /// The scene on the GPU.
    pub scene: &'a SceneGpu,
    /// This frame's views, objects and lights.
    pub frame: &'a FrameData,
    /// The scene's nodes in the graph.
    pub scene_nodes: &'n SceneNodes,
    /// The frame data's nodes.
    pub frame_nodes: &'n FrameNodes,
}

impl<'a, 'n> SceneInputs<'a, 'n> {
    /// What an opaque pass reads of `scene` (a renderer's [`crate::render::SceneRenderer::scene_gpu`]) and of
    /// `frame` (a slot's frame data), whose nodes in the graph are `scene_nodes` and
    /// `frame_nodes`.
    pub fn of(
        scene: &'a SceneGpu,
        frame: &'a FrameData,
        scene_nodes: &'n SceneNodes,
        frame_nodes: &'n FrameNodes,
    ) -> Self {
        Self {
            scene,
            frame,
            scene_nodes,
            frame_nodes,
        }
    }
}

/// What the mesh shaders' frame set (set 0, made once with the frame data, not per pass)
/// makes an opaque pass read, one value per binding of the generated set: a binding added to
/// the shaders does not compile until it is declared here. A pass that writes the environment
/// (a capture's) binds the capture set, whose environment bindings are black stand-ins.
pub fn frame_set_reads(scene: &SceneNodes, frame: &FrameNodes, capturing: bool) -> [SetRead; 15] {
    use ShaderStage::{Fragment, Vertex};
    const VERTEX: &[ShaderStage] = &[Vertex];
    const FRAGMENT: &[ShaderStage] = &[Fragment];
    const BOTH: &[ShaderStage] = &[Vertex, Fragment];
    let environment = |node: ImageNode| {
        if capturing {
            SetRead::Untracked("the capture set binds a black stand-in")
        } else {
            SetRead::Sampled(node, FRAGMENT)
        }
    };
    interface::mesh::Set0 {
        views: SetRead::Buffer(frame.views, BOTH),
        objects: SetRead::Buffer(frame.objects, VERTEX),
        materials: SetRead::Buffer(scene.materials, BOTH),
        // Vertex too: Gouraud shading lights vertices.
        lights: SetRead::Buffer(frame.lights, BOTH),
        fog: SetRead::Buffer(frame.fog, FRAGMENT),
        environment: environment(scene.environment),
        sphere_map: environment(scene.sphere_map),
        skins: SetRead::Buffer(scene.skins, VERTEX),
        morphs: SetRead::Buffer(scene.morphs, VERTEX),
        joints: SetRead::Buffer(frame.joints, VERTEX),
        weights: SetRead::Buffer(frame.weights, VERTEX),
        irradiance_map: environment(scene.ibl.irradiance),
        prefiltered_map: environment(scene.ibl.prefiltered),
        brdf_table: environment(scene.ibl.brdf_table),
        draw_objects: SetRead::Buffer(scene.draw_objects, VERTEX),
    }
    .into_array()
}

/// Adds a pass drawing every object through view `view_index` of the frame data (`view` is
/// the same view, for its state) into `targets`.
pub fn add_opaque_pass<'a>(
    graph: &mut FrameGraph<'a>,
    inputs: SceneInputs<'a, '_>,
    view_index: u32,
    view: &View,
    targets: &mut OpaqueTargets,
    load: TargetLoad,
) {
    let name = format!("opaque view {view_index}");
    add_named_opaque_pass(graph, &name, inputs, view_index, view, targets, load);
}

/// [`add_opaque_pass`] under another name (an environment capture's faces, say).
pub fn add_named_opaque_pass<'a>(
    graph: &mut FrameGraph<'a>,
    name: &str,
    inputs: SceneInputs<'a, '_>,
    view_index: u32,
    view: &View,
    targets: &mut OpaqueTargets,
    load: TargetLoad,
) {
    let SceneInputs {
        scene,
        frame,
        scene_nodes,
        frame_nodes,
    } = inputs;
    let layer = targets.colour_range();
    let mut pass = graph.pass(name, QueueType::Graphics);
    pass = match load {
        TargetLoad::Clear(background) => pass
            .clear_range(
                &mut targets.colour,
                Access::ColourAttachment,
                layer,
                ClearValue::Colour(background),
            )
            .clear(
                &mut targets.depth,
                Access::DepthStencilWrite,
                ClearValue::DepthStencil(1.0, 0),
            ),
        TargetLoad::Keep => pass
            .write_range(&mut targets.colour, Access::ColourAttachment, layer)
            .write(&mut targets.depth, Access::DepthStencilWrite),
        TargetLoad::ClearDepth => pass
            .write_range(&mut targets.colour, Access::ColourAttachment, layer)
            .clear(
                &mut targets.depth,
                Access::DepthStencilWrite,
                ClearValue::Depth(1.0),
            ),
    };
    let capturing = view.skip_environment_users;
    pass = pass
        .read_set(frame_set_reads(scene_nodes, frame_nodes, capturing))
        .read_all(
            scene_nodes.textures.iter().copied(),
            Access::SampledRead(ShaderStage::Fragment),
        )
        .read_all(scene_nodes.meshes.iter().map(|m| m.0), Access::VertexBuffer)
        .read_all(scene_nodes.meshes.iter().map(|m| m.1), Access::IndexBuffer);
    let raster = view.raster_state();
    let viewport = view.viewport;
    let scissor = view.scissor;
    let cheap = view.cheap_shading;
    let eye = view.eye;
    pass.record(move |pass| {
        let rec = pass.recorder();
        if let Some(v) = viewport {
            rec.set_viewport(v.x, v.y, v.width, v.height);
        }
        if let Some(s) = scissor {
            rec.set_scissor(s.x, s.y, s.width, s.height);
        }
        rec.set_raster_state(&raster);
        let mut bound: Option<MeshShaders> = None;
        let mut bound_material: Option<u32> = None;
        let mut bound_mesh = None;
        let (fogged, lights) = (frame.fogged(), frame.light_kinds());
        let frame_set = if capturing {
            frame.capture_set()
        } else {
            frame.set()
        };
        // Opaque draws in the scene's draw order (by pipeline, material and mesh, then scene
        // order), then blended ones back to front from this view's eye (by their bounds' centres),
        // which must not hide what lies behind them.
        let (opaque, blended): (Vec<&DrawItem>, Vec<&DrawItem>) = scene
            .draws
            .iter()
            .filter(|d| !(capturing && d.uses_environment))
            .partition(|d| !d.shaders.blend);
        let mut blended: Vec<(f32, &DrawItem)> = blended
            .into_iter()
            .map(|d| (frame.centre(d.object).distance_squared(eye), d))
            .collect();
        blended.sort_by(|a, b| b.0.total_cmp(&a.0));
        let ordered: Vec<&DrawItem> = opaque
            .into_iter()
            .chain(blended.into_iter().map(|(_, d)| d))
            .collect();
        // The environment behind everything, first: what follows is nearer than the far plane.
        if let Some(background) = scene.environment.background_pipeline().filter(|_| !capturing) {
            super::background::record_background(rec, background, frame_set, view_index, raster);
            rec.set_raster_state(&raster);
        }
        let mut state = raster;
        for run in instance_runs(&ordered) {
            let draw = run[0];
            let wanted = RasterState {
                cull: if draw.double_sided {
                    CullMode::None
                } else {
                    raster.cull
                },
                depth: DepthState {
                    write: raster.depth.write && !draw.shaders.blend,
                    ..raster.depth
                },
                ..raster
            };
            if wanted != state {
                rec.set_raster_state(&wanted);
                state = wanted;
            }
            let shaders = if cheap {
                draw.shaders_in(fogged, lights).cheaper()
            } else {
                draw.shaders_in(fogged, lights)
            };
            let pipeline = scene.pipeline(shaders)?;
            // Only what changes is bound again: on drivers that translate descriptor sets at
            // bind time (lavapipe), a bind per draw costs more than the draw.
            if bound != Some(shaders) {
                rec.bind_pipeline(pipeline);
                rec.bind_descriptor_set(pipeline, 0, frame_set);
                bound = Some(shaders);
                bound_material = None;
            }
            if bound_material != Some(draw.material) {
                rec.bind_descriptor_set(pipeline, 1, &scene.material_sets[draw.material as usize]);
                bound_material = Some(draw.material);
            }
            let indices = DrawIndices {
                material: draw.material,
                view: view_index,
            };
            rec.push_constants(pipeline, &indices.to_bytes());
            if bound_mesh != Some(draw.mesh) {
                let mesh = scene.mesh(draw.mesh);
                rec.bind_vertex_buffer(&mesh.vertices);
                rec.bind_index_buffer(&mesh.indices, mesh.index_width);
                bound_mesh = Some(draw.mesh);
            }
            let index_count = scene.mesh(draw.mesh).index_count;
            rec.draw_indexed_instances(index_count, 0, draw.slot, run.len() as u32);
        }
        Ok(())
    });
}

/// `draws` split into runs that one instanced draw can make: consecutive places in the draw
/// list (the instance index is the place) with the same mesh, material and shaders.
/// Instances are drawn in order, so a run keeps the draws' order, blended ones included.
pub(crate) fn instance_runs<'d, 'a>(draws: &'d [&'a DrawItem]) -> impl Iterator<Item = &'d [&'a DrawItem]> {
    draws.chunk_by(|a, b| {
        b.slot == a.slot + 1
            && b.mesh == a.mesh
            && b.material == a.material
            && b.shaders == a.shaders
            && b.double_sided == a.double_sided
    })
}
