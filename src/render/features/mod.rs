//! Frame features: each stage of a frame (the environment capture, the scene's views with
//! their mirrors, post effects, the HDR readback, the output transform and the readback) is
//! an object that owns or borrows its pipelines and adds its passes through one trait,
//! [`FrameFeature`]. [`FramePlan::build`](super::FramePlan::build) is a loop over the frame's
//! features; a caller's own features ([`FramePlan::with_feature`](super::FramePlan::with_feature))
//! run after the built-in post effects, before the output transform.
//!
//! Features see the frame through a [`FrameBuilder`]: the graph, the scene, a narrow view of
//! its GPU data and this frame's data, the views, the target and the HDR image so far — not
//! the renderer.

mod capture;
mod output;
mod post;
mod views;

pub(crate) use capture::EnvironmentCapture;
pub(crate) use output::{HdrReadback, Output, Readback};
pub use post::PostFeature;
pub(crate) use views::{Mirrors, SceneViews};

use super::FrameNodes;
use super::frame::{FramePlan, FrameViews};
use super::frame_data::FrameData;
use super::passes::mirror::MirrorPipelines;
use super::passes::opaque::SceneInputs;
use super::scene_gpu::{SceneGpu, SceneNodes};
use super::target::OffscreenTarget;
use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::graph::{FrameGraph, ImageNode};
use crate::scene::Scene;

/// One stage of a frame: it adds its passes to the frame being built.
///
/// A post effect of a caller's own is a feature that reads and rewrites
/// [`FrameBuilder::colour`]; `examples/custom_feature.rs` adds a vignette this way.
pub trait FrameFeature {
    /// The feature's name, for messages.
    fn name(&self) -> &str;

    /// Adds the feature's passes to `frame`. Passes record later, so what they use (its
    /// pipelines, say) is borrowed for the frame's lifetime `'a`.
    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()>;
}

/// A frame being built, as its features see it.
pub struct FrameBuilder<'a, 'f> {
    /// The device, for pipelines a feature makes on first use.
    pub ctx: &'f GpuContext,
    /// The frame's graph.
    pub graph: &'f mut FrameGraph<'a>,
    /// The scene this frame draws (its background, tone mapping, mirrors).
    pub scene: &'a Scene,
    /// The plan the frame follows (its post effects, transparency).
    pub plan: &'a FramePlan,
    /// Every view of the frame.
    pub views: &'f FrameViews,
    /// The target the frame ends in.
    pub target: &'a OffscreenTarget,
    /// The scene's GPU data: meshes, textures, materials, environment, pipelines.
    pub gpu: &'a SceneGpu,
    /// This frame's views, objects, lights and fog.
    pub frame: &'a FrameData,
    /// The scene's resources as graph nodes (an environment capture updates them).
    pub scene_nodes: SceneNodes,
    /// This frame's buffers as graph nodes.
    pub frame_nodes: FrameNodes,
    /// The mirror pipelines, when the frame has mirror views.
    pub mirrors: Option<&'a MirrorPipelines>,
    /// The HDR image ([`super::HDR_FORMAT`]) as the passes so far left it: set by the scene's
    /// views; a post effect reads it and sets the version it writes.
    pub colour: Option<ImageNode>,
    /// The target's colour image (imported first), as the passes so far left it.
    pub output: ImageNode,
}

impl<'a> FrameBuilder<'a, '_> {
    /// The graph, and what an opaque pass reads of the scene and this frame with their
    /// nodes: both at once, for the pass functions that take them.
    pub fn parts(&mut self) -> (&mut FrameGraph<'a>, SceneInputs<'a, '_>) {
        let inputs = SceneInputs {
            scene: self.gpu,
            frame: self.frame,
            scene_nodes: &self.scene_nodes,
            frame_nodes: &self.frame_nodes,
        };
        (&mut *self.graph, inputs)
    }

    /// The HDR image so far; an error naming `feature` when no view has drawn it yet (a
    /// feature placed before the scene's views).
    pub fn hdr(&self, feature: &str) -> Result<ImageNode> {
        self.colour.ok_or_else(|| Error::FeatureOrder {
            feature: feature.to_string(),
            needs: "the HDR image, which the scene's views draw",
        })
    }
}
