//! A frame plan: which views are drawn, which post effects and features of the caller's follow,
//! and the output transform, turned into a frame graph by the frame's features
//! ([`super::features`]).

use std::sync::Arc;

use super::features::{FrameBuilder, FrameFeature};
use super::frame_data::{FrameData, MAX_VIEWS};
use super::mirrors::{MirrorClipping, MirrorContext, MirrorPlan, plan_mirrors};
use super::passes::post::PostEffect;
use super::renderer::SceneRenderer;
use super::target::OffscreenTarget;
use super::view::{CubeFace, View};
use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::graph::FrameGraph;
use crate::scene::Scene;

/// What one frame draws.
#[derive(Clone, Default)]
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
    /// The caller's own features, in order, after the post effects and before the output
    /// transform (see [`FrameFeature`]).
    pub features: Vec<Arc<dyn FrameFeature + Send + Sync>>,
}

impl std::fmt::Debug for FramePlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let features: Vec<&str> = self.features.iter().map(|x| x.name()).collect();
        f.debug_struct("FramePlan")
            .field("views", &self.views)
            .field("post", &self.post)
            .field("time", &self.time)
            .field("mirror_clipping", &self.mirror_clipping)
            .field("transparent", &self.transparent)
            .field("features", &features)
            .finish()
    }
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

    /// The same plan with `feature` added after the post effects (and after the features
    /// added before it), before the output transform.
    pub fn with_feature(mut self, feature: Arc<dyn FrameFeature + Send + Sync>) -> Self {
        self.features.push(feature);
        self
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

    /// The frame's graph, built by its features in order: the environment capture (on the
    /// frame it is due), the scene's views with their mirrors into an HDR transient, the
    /// plan's post effects, the plan's own features ([`with_feature`](Self::with_feature)),
    /// the HDR readback (when the target has one), the output transform into `target` and
    /// the readback. `frame` (a slot's frame data) must hold `views` already.
    pub fn build<'a>(
        &'a self,
        renderer: &'a SceneRenderer,
        ctx: &GpuContext,
        scene: &'a Scene,
        frame: &'a FrameData,
        target: &'a OffscreenTarget,
        views: &FrameViews,
    ) -> Result<FrameGraph<'a>> {
        let mirrors = if views.all.len() > views.cameras || views.mirrors.iter().any(|m| !m.steps.is_empty())
        {
            Some(renderer.mirror_pipelines(ctx)?)
        } else {
            None
        };
        let mut graph = FrameGraph::new(target.width(), target.height());
        let output = target.import_colour(&mut graph);
        let scene_nodes = renderer.scene_gpu().import(&mut graph);
        let frame_nodes = frame.import(&mut graph);
        let mut builder = FrameBuilder {
            ctx,
            graph: &mut graph,
            scene,
            plan: self,
            views,
            target,
            gpu: renderer.scene_gpu(),
            frame,
            scene_nodes,
            frame_nodes,
            mirrors,
            colour: None,
            output,
        };
        for feature in renderer.features(self) {
            feature.add_passes(&mut builder)?;
        }
        Ok(graph)
    }
}
