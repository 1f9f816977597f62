//! The frame most cases draw: a scene once through its own camera, into a target of the
//! case's, through a new frame slot of the case's renderer.

use image::RgbaImage;
use lightshow::gpu::GpuContext;
use lightshow::graph::FrameReport;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::Scene;

use crate::Result;

/// `scene` drawn through its camera by `renderer` into `target`: the image and the report.
pub(crate) fn camera_frame(
    ctx: &GpuContext,
    renderer: &mut SceneRenderer,
    scene: &Scene,
    target: OffscreenTarget,
) -> Result<(RgbaImage, FrameReport)> {
    let mut slot = renderer.new_slot(ctx, target)?;
    Ok(renderer.render(ctx, scene, &FramePlan::camera(), &mut slot)?)
}

/// A target kept from case to case while each case draws with a renderer of its own: the
/// case's slot holds it while it draws, and hands it back.
pub(crate) struct KeptTarget {
    /// `None` only while a case draws into it, or after a case failed with it.
    target: Option<OffscreenTarget>,
    size: (u32, u32),
}

impl KeptTarget {
    /// A `width`×`height` target.
    pub(crate) fn new(ctx: &GpuContext, (width, height): (u32, u32)) -> Result<Self> {
        Ok(Self {
            target: Some(OffscreenTarget::new(ctx, width, height)?),
            size: (width, height),
        })
    }

    /// `scene` drawn through its camera by `renderer` into the kept target (a new one when
    /// the last case failed with it).
    pub(crate) fn draw(
        &mut self,
        ctx: &GpuContext,
        renderer: &mut SceneRenderer,
        scene: &Scene,
    ) -> Result<(RgbaImage, FrameReport)> {
        let target = match self.target.take() {
            Some(target) => target,
            None => OffscreenTarget::new(ctx, self.size.0, self.size.1)?,
        };
        let mut slot = renderer.new_slot(ctx, target)?;
        let frame = renderer.render(ctx, scene, &FramePlan::camera(), &mut slot);
        self.target = Some(slot.into_parts().0);
        Ok(frame?)
    }
}
