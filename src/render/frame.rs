//! A frame plan: which views are drawn, which post effects follow, and the output transform,
//! turned into a frame graph from the pass functions of [`super::passes`].

use super::frame_data::{FrameData, MAX_VIEWS};
use super::mirrors::{MirrorClipping, MirrorContext, MirrorPlan, MirrorStep, plan_mirrors};
use super::passes::mirror::{
    MirrorInputs, add_mirror_enter_passes, add_mirror_leave_pass, add_mirror_opaque_pass,
};
use super::passes::opaque::{OpaqueTargets, SceneInputs, TargetLoad, add_named_opaque_pass, add_opaque_pass};
use super::passes::output::{OutputTransform, add_output_pass};
use super::passes::post::{PostEffect, add_post_pass};
use super::passes::readback::add_readback_pass;
use super::renderer::SceneRenderer;
use super::target::OffscreenTarget;
use super::view::{CubeFace, View};
use crate::error::{Error, Result};
use crate::gpu::{Format, GpuContext};
use crate::graph::{FrameGraph, ImageSize, TransientImageDesc};
use crate::scene::Scene;

/// What one frame draws.
#[derive(Debug, Clone, Default)]
pub struct FramePlan {
    /// The views, drawn in order into the one HDR target (the first clears it); empty: the
    /// scene's camera over the whole target.
    pub views: Vec<View>,
    /// Post effects on the HDR image, in order, before the output transform.
    pub post: Vec<PostEffect>,
    /// The frame's time in seconds (drifting fog volumes move with it).
    pub time: f32,
    /// How reflected views clip what lies behind their mirrors.
    pub mirror_clipping: MirrorClipping,
    /// The output keeps alpha: the HDR image's premultiplied colour is divided by its alpha
    /// before the display transform, so the 8-bit image holds straight alpha (what PNG
    /// means). Set it with a background of alpha 0 for a transparent image.
    pub transparent: bool,
}

/// Every view of one frame: the camera views, then the reflected views their mirrors make,
/// with the mirror plan of each camera view.
#[derive(Debug, Clone, Default)]
pub struct FrameViews {
    /// All views, in the order of the frame's view buffer.
    pub all: Vec<View>,
    /// How many of them (the first) are camera views.
    pub cameras: usize,
    /// The mirror plan of each camera view.
    pub mirrors: Vec<MirrorPlan>,
    /// The six views (indices into `all`) that capture the environment this frame, in
    /// face order; empty when it is not captured this frame.
    pub captures: Vec<u32>,
}

impl FramePlan {
    /// The scene's camera over the whole target, no post effects.
    pub fn camera() -> Self {
        Self::default()
    }

    /// These views, no post effects.
    pub fn views(views: Vec<View>) -> Self {
        Self {
            views,
            ..Self::default()
        }
    }

    /// The same plan at `time` seconds.
    pub fn at_time(self, time: f32) -> Self {
        Self { time, ..self }
    }

    /// The same plan, keeping alpha in the output or not (see [`FramePlan::transparent`]).
    pub fn with_transparency(self, transparent: bool) -> Self {
        Self { transparent, ..self }
    }

    /// The same plan with `post` effects after the views.
    pub fn with_post(self, post: &[PostEffect]) -> Self {
        Self {
            post: post.to_vec(),
            ..self
        }
    }

    /// The camera views drawn for `scene` into `target`: the plan's, or the scene's camera.
    pub fn resolved_views(&self, scene: &Scene, target: &OffscreenTarget) -> Vec<View> {
        if self.views.is_empty() {
            vec![View::of_camera(&scene.camera, target.width(), target.height())]
        } else {
            self.views.clone()
        }
    }

    /// The camera views, the reflected views of `scene`'s mirrors, and the six views that
    /// capture the environment from `capture` when it is given; `clip_distance` when the
    /// device writes clip distances.
    pub fn frame_views(
        &self,
        scene: &Scene,
        target: &OffscreenTarget,
        clip_distance: bool,
        capture: Option<glam::Vec3>,
    ) -> FrameViews {
        let cameras = self.resolved_views(scene, target);
        let cx = MirrorContext {
            mirrors: &scene.mirrors,
            reflections: scene.reflections,
            target: (target.width(), target.height()),
            clip_distance: clip_distance && self.mirror_clipping == MirrorClipping::Auto,
        };
        let mut all = cameras.clone();
        let mut mirrors = Vec::new();
        for (i, camera) in cameras.iter().enumerate() {
            let plan = if scene.mirrors.is_empty() {
                MirrorPlan::default()
            } else {
                plan_mirrors(&cx, camera, i as u32, all.len() as u32)
            };
            all.extend_from_slice(&plan.views);
            mirrors.push(plan);
        }
        let mut captures = Vec::new();
        if let Some(centre) = capture {
            let far = scene.camera.far;
            for face in CubeFace::ALL {
                captures.push(all.len() as u32);
                all.push(View::cube_face(centre, face, 0.05, far).capturing_environment());
            }
        }
        FrameViews {
            all,
            cameras: cameras.len(),
            mirrors,
            captures,
        }
    }

    /// Checks the views against the device and the target.
    pub(crate) fn check(
        &self,
        views: &FrameViews,
        renderer: &SceneRenderer,
        target: &OffscreenTarget,
    ) -> Result<()> {
        let views = &views.all;
        if views.len() > MAX_VIEWS {
            return Err(Error::OverFrameCapacity {
                what: "frame plan",
                capacity: crate::FrameCapacity::Views,
                needed: views.len(),
                limit: MAX_VIEWS,
            });
        }
        for (i, view) in views.iter().enumerate() {
            if view.clip_plane.is_some() && !renderer.scene_gpu().clip_planes() {
                return Err(Error::Unsupported {
                    device: "this device".into(),
                    what: format!("shaderClipDistance (view {i} has a clip plane)"),
                });
            }
            if let Some(v) = view.viewport {
                if v.width == 0
                    || v.height == 0
                    || v.x + v.width > target.width()
                    || v.y + v.height > target.height()
                {
                    return Err(Error::ViewportOutsideTarget {
                        view: i,
                        width: v.width,
                        height: v.height,
                        x: v.x,
                        y: v.y,
                        target_width: target.width(),
                        target_height: target.height(),
                    });
                }
            }
        }
        Ok(())
    }

    /// The frame's graph: an opaque pass per camera view into an HDR transient (with a
    /// transient depth-stencil image), each followed by its mirror passes, the post passes,
    /// the output transform into `target`, and the readback. `frame` (a slot's frame data)
    /// must hold `views` already.
    pub fn build<'a>(
        &self,
        renderer: &'a SceneRenderer,
        ctx: &GpuContext,
        scene: &'a Scene,
        frame: &'a FrameData,
        target: &'a OffscreenTarget,
        views: &FrameViews,
    ) -> Result<FrameGraph<'a>> {
        let mirror_pipelines =
            if views.all.len() > views.cameras || views.mirrors.iter().any(|m| !m.steps.is_empty()) {
                Some(renderer.mirror_pipelines(ctx)?)
            } else {
                None
            };
        let post_pipelines = if self.post.is_empty() {
            None
        } else {
            Some(renderer.post_pipelines(ctx)?)
        };
        let mut graph = FrameGraph::new(target.width(), target.height());
        let mut output = target.import_colour(&mut graph);
        let mut scene_nodes = renderer.scene_gpu().import(&mut graph);
        let frame_nodes = frame.import(&mut graph);
        if !views.captures.is_empty() {
            // The environment first: six views into its faces, then its mips and sphere map.
            let environment = &renderer.scene_gpu().environment;
            let side = environment.side();
            let mut capture = OpaqueTargets {
                colour: scene_nodes.environment,
                layer: 0,
                depth: graph.create_image(
                    "capture depth",
                    TransientImageDesc::new(ImageSize::Absolute(side, side), Format::DepthStencil),
                ),
            };
            let inputs = SceneInputs::of(renderer, frame, &scene_nodes, &frame_nodes);
            // Mirrors facing the capture point show as their opaque tint (a capture has no
            // stencil levels to spare).
            let centre = views.all[views.captures[0] as usize].eye;
            let facing: Vec<usize> = (0..scene.mirrors.len())
                .filter(|&m| scene.mirrors[m].plane().dot(centre.extend(1.0)) > 0.0)
                .collect();
            for (face, &index) in views.captures.iter().enumerate() {
                capture.layer = face as u32;
                let view = &views.all[index as usize];
                let load = TargetLoad::Clear(scene.background);
                let name = format!("environment capture {}", CubeFace::ALL[face].label());
                add_named_opaque_pass(&mut graph, &name, inputs, index, view, &mut capture, load);
                if let (Some(pipelines), false) = (mirror_pipelines, facing.is_empty()) {
                    let mirror_inputs = MirrorInputs {
                        scene: inputs,
                        mirrors: &scene.mirrors,
                        pipelines,
                        background: glam::Vec4::from(scene.background),
                    };
                    let whole = super::view::Viewport {
                        x: 0,
                        y: 0,
                        width: side,
                        height: side,
                    };
                    add_mirror_opaque_pass(
                        &mut graph,
                        mirror_inputs,
                        index,
                        view,
                        0,
                        &facing,
                        whole,
                        &mut capture,
                    );
                }
            }
            let mut sphere = scene_nodes.sphere_map;
            scene_nodes.ibl =
                environment.add_maintenance_passes(&mut graph, &mut capture.colour, &mut sphere, true);
            scene_nodes.environment = capture.colour;
            scene_nodes.sphere_map = sphere;
        }
        let mut targets = OpaqueTargets::transient(&mut graph, ImageSize::Output);
        let inputs = SceneInputs::of(renderer, frame, &scene_nodes, &frame_nodes);
        for (i, view) in views.all[..views.cameras].iter().enumerate() {
            let load = if i == 0 {
                TargetLoad::Clear(scene.background)
            } else {
                TargetLoad::Keep
            };
            add_opaque_pass(&mut graph, inputs, i as u32, view, &mut targets, load);
            let Some(pipelines) = mirror_pipelines else {
                continue;
            };
            let mirror_inputs = MirrorInputs {
                scene: inputs,
                mirrors: &scene.mirrors,
                pipelines,
                background: glam::Vec4::from(scene.background),
            };
            for step in &views.mirrors[i].steps {
                match step {
                    MirrorStep::Enter(node) => add_mirror_enter_passes(
                        &mut graph,
                        mirror_inputs,
                        *node,
                        &views.all[node.parent as usize],
                        &views.all[node.view as usize],
                        &mut targets,
                    ),
                    MirrorStep::Leave(node) => add_mirror_leave_pass(
                        &mut graph,
                        mirror_inputs,
                        *node,
                        &views.all[node.parent as usize],
                        &mut targets,
                    ),
                    MirrorStep::Opaque {
                        view,
                        level,
                        mirrors,
                        scissor,
                    } => add_mirror_opaque_pass(
                        &mut graph,
                        mirror_inputs,
                        *view,
                        &views.all[*view as usize],
                        *level,
                        mirrors,
                        *scissor,
                        &mut targets,
                    ),
                }
            }
        }
        let mut colour = targets.colour;
        for &effect in &self.post {
            let pipelines = post_pipelines.expect("made above when there are post effects");
            add_post_pass(&mut graph, pipelines, effect, &mut colour);
        }
        if let Some(hdr) = &target.hdr {
            add_readback_pass(&mut graph, colour, hdr);
        }
        add_output_pass(
            &mut graph,
            renderer.output_pipeline(),
            OutputTransform {
                tonemap: scene.tonemap,
                straight_alpha: self.transparent,
            },
            colour,
            &mut output,
        );
        target.add_readback_pass(&mut graph, output);
        Ok(graph)
    }
}
