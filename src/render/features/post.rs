//! The built-in post effects ([`PostEffect`]) the plan lists, in order, on the HDR image.

use std::cell::OnceCell;

use super::{FrameBuilder, FrameFeature};
use crate::error::Result;
use crate::gpu::GpuContext;
use crate::render::passes::post::{PostEffect, PostPipelines, add_post_pass};

/// The plan's post effects, with their pipelines (made the first time a frame has one).
#[derive(Default)]
pub struct PostFeature {
    pipelines: OnceCell<PostPipelines>,
}

impl PostFeature {
    /// The pipelines, made on first use.
    pub fn pipelines(&self, ctx: &GpuContext) -> Result<&PostPipelines> {
        if self.pipelines.get().is_none() {
            let _ = self.pipelines.set(PostPipelines::new(ctx)?);
        }
        Ok(self.pipelines.get().expect("set above"))
    }
}

impl FrameFeature for PostFeature {
    fn name(&self) -> &str {
        "post effects"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()> {
        let effects: &'a [PostEffect] = &frame.plan.post;
        if effects.is_empty() {
            return Ok(());
        }
        let pipelines = self.pipelines(frame.ctx)?;
        let mut colour = frame.hdr(self.name())?;
        for &effect in effects {
            add_post_pass(frame.graph, pipelines, effect, &mut colour);
        }
        frame.colour = Some(colour);
        Ok(())
    }
}
