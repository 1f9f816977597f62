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
