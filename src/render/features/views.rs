//! The scene's views: an opaque pass per camera view into the frame's HDR image (with a
//! transient depth-stencil image), each followed by its mirrors' passes, whose pipelines
//! [`Mirrors`] owns.

use std::cell::OnceCell;

use super::{FrameBuilder, FrameFeature};
use crate::error::Result;
use crate::gpu::GpuContext;
use crate::graph::ImageSize;
use crate::render::mirrors::MirrorStep;
use crate::render::passes::mirror::{
    MirrorInputs, MirrorPipelines, add_mirror_enter_passes, add_mirror_leave_pass, add_mirror_opaque_pass,
};
use crate::render::passes::opaque::{OpaqueTargets, TargetLoad, add_opaque_pass};

/// The mirror pipelines, made the first time a frame has mirrors.
pub(crate) struct Mirrors {
    pipelines: OnceCell<MirrorPipelines>,
    /// Whether the device writes clip distances (the reflected views' pipelines clip).
    clip_distance: bool,
}

impl Mirrors {
    pub(crate) fn new(clip_distance: bool) -> Self {
        Self {
            pipelines: OnceCell::new(),
            clip_distance,
        }
    }

    /// The pipelines, made on first use.
    pub(crate) fn pipelines(&self, ctx: &GpuContext) -> Result<&MirrorPipelines> {
        if self.pipelines.get().is_none() {
            let _ = self.pipelines.set(MirrorPipelines::new(ctx, self.clip_distance)?);
        }
        Ok(self.pipelines.get().expect("set above"))
    }

    /// Whether they were made.
    pub(crate) fn made(&self) -> bool {
        self.pipelines.get().is_some()
    }
}

/// The camera views and their mirrors, drawn into a transient HDR image that becomes
/// [`FrameBuilder::colour`].
pub(crate) struct SceneViews;

impl FrameFeature for SceneViews {
    fn name(&self) -> &str {
        "scene views"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()> {
        let (views, scene, mirrors) = (frame.views, frame.scene, frame.mirrors);
        let (graph, inputs) = frame.parts();
        let mut targets = OpaqueTargets::transient(graph, ImageSize::Output);
        for (i, view) in views.all[..views.cameras].iter().enumerate() {
            let load = if i == 0 {
                TargetLoad::Clear(scene.background)
            } else {
                TargetLoad::Keep
            };
            add_opaque_pass(graph, inputs, i as u32, view, &mut targets, load);
            let Some(pipelines) = mirrors else {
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
                        graph,
                        mirror_inputs,
                        *node,
                        &views.all[node.parent as usize],
                        &views.all[node.view as usize],
                        &mut targets,
                    ),
                    MirrorStep::Leave(node) => add_mirror_leave_pass(
                        graph,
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
                        graph,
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
        frame.colour = Some(targets.colour);
        Ok(())
    }
}
