//! [`FrameSlot`]: everything one frame in flight owns — its target, its graph cache
//! (transients, descriptor sets, timestamps) and its per-frame buffers — made by the
//! renderer that draws into it, and [`SubmittedFrame`], a frame on the GPU that holds its
//! slot until it has finished.

use std::sync::Arc;

use super::features::FrameFeature;
use super::frame_data::FrameData;
use super::target::OffscreenTarget;
use crate::error::Result;
use crate::graph::{FrameReport, GraphCache, PendingFrame};

/// One frame's own resources: its [`OffscreenTarget`], its [`GraphCache`] and the per-frame
/// buffers (views, objects, lights, fog) the renderer writes before each frame. Made by
/// [`SceneRenderer::new_slot`](super::SceneRenderer::new_slot); a renderer refuses slots of
/// another renderer ([`crate::Error::ForeignFrameSlot`]). Frames in flight at once each need
/// a slot of their own: [`SceneRenderer::submit`](super::SceneRenderer::submit) borrows the
/// slot until its frame is waited for, so the compiler refuses a second frame into it.
pub struct FrameSlot {
    /// Field order matters: the cache goes first, since dropping it waits for the frame
    /// submitted through it; then what that frame used.
    pub(super) cache: GraphCache,
    pub(super) data: FrameData,
    /// The features of the plan of the slot's last frame: their pipelines live until the
    /// slot's next frame (or its drop), whoever holds the plan.
    pub(super) features: Vec<Arc<dyn FrameFeature + Send + Sync>>,
    pub(super) target: OffscreenTarget,
    /// The renderer that made it ([`super::SceneRenderer`]'s id).
    pub(super) renderer: u64,
    /// The renderer's instance generation `data` was made for: after
    /// `update_instances` the object buffer is made again on the slot's next frame.
    pub(super) instances: u64,
}

impl FrameSlot {
    pub(super) fn new(data: FrameData, target: OffscreenTarget, renderer: u64, instances: u64) -> Self {
        Self {
            cache: GraphCache::default(),
            data,
            features: Vec::new(),
            target,
            renderer,
            instances,
        }
    }

    /// The same slot drawing through `cache` (one with GPU timestamps, say:
    /// `GraphCache::default().with_timing(true)`) instead of its own (which, dropped, waits
    /// for its last frame).
    pub fn with_cache(mut self, cache: GraphCache) -> Self {
        self.cache = cache;
        self
    }

    /// The image its frames end in.
    pub fn target(&self) -> &OffscreenTarget {
        &self.target
    }

    /// The graph cache its frames run through (compiles, aliasing, the last compiled graph).
    pub fn cache(&self) -> &GraphCache {
        &self.cache
    }

    /// Its per-frame buffers, as the last [`prepare`](super::SceneRenderer::prepare) wrote
    /// them; a hand-built frame imports them with [`FrameData::import`].
    pub fn frame_data(&self) -> &FrameData {
        &self.data
    }

    /// Its parts, for a caller that keeps the target after the slot: the target and the cache.
    pub fn into_parts(self) -> (OffscreenTarget, GraphCache) {
        (self.target, self.cache)
    }
}

/// A frame submitted through a slot, still on the GPU. It holds the slot: nothing else can
/// draw into it, or drop it, until [`wait`](Self::wait) (dropping it waits too). Should it
/// be leaked instead (`mem::forget`), the slot's next frame, and its drop, still wait for it.
///
/// Two frames in flight need two slots; a second frame into a slot whose frame has not been
/// waited for does not compile:
///
/// ```compile_fail,E0499
/// # use lightshow::gpu::{ContextOptions, GpuContext};
/// # use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
/// # fn main() -> lightshow::Result<()> {
/// # let ctx = GpuContext::new(&ContextOptions::default())?;
/// # let scene = lightshow::showcase::default_scene();
/// let mut renderer = SceneRenderer::new(&ctx, &scene)?;
/// let mut slot = renderer.new_slot(&ctx, OffscreenTarget::new(&ctx, 64, 64)?)?;
/// let first = renderer.submit(&ctx, &scene, &FramePlan::camera(), &mut slot)?;
/// let second = renderer.submit(&ctx, &scene, &FramePlan::camera(), &mut slot)?; // refused
/// first.wait()?;
/// # Ok(())
/// # }
/// ```
///
/// With a slot each, both are in flight at once:
///
/// ```
/// # use lightshow::gpu::{ContextOptions, GpuContext};
/// # use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
/// # fn main() -> lightshow::Result<()> {
/// # let ctx = GpuContext::new(&ContextOptions::default())?;
/// # let scene = lightshow::showcase::default_scene();
/// let mut renderer = SceneRenderer::new(&ctx, &scene)?;
/// let mut a = renderer.new_slot(&ctx, OffscreenTarget::new(&ctx, 64, 64)?)?;
/// let mut b = renderer.new_slot(&ctx, OffscreenTarget::new(&ctx, 64, 64)?)?;
/// let first = renderer.submit(&ctx, &scene, &FramePlan::camera().at_time(0.0), &mut a)?;
/// let second = renderer.submit(&ctx, &scene, &FramePlan::camera().at_time(0.5), &mut b)?;
/// let (image_a, _) = first.wait_rgba8()?;
/// let (image_b, _) = second.wait_rgba8()?;
/// assert_eq!(image_a.dimensions(), image_b.dimensions());
/// # Ok(())
/// # }
/// ```
pub struct SubmittedFrame<'c, 's> {
    pending: PendingFrame<'c>,
    slot: &'s mut FrameSlot,
}

impl<'c, 's> SubmittedFrame<'c, 's> {
    pub(super) fn new(pending: PendingFrame<'c>, slot: &'s mut FrameSlot) -> Self {
        Self { pending, slot }
    }

    /// Waits for the frame and reports its passes (with GPU times when the slot's cache
    /// keeps timestamps); the slot is free again, its target holding the frame.
    pub fn wait(self) -> Result<FrameReport> {
        self.pending.wait(&self.slot.cache)
    }

    /// Waits for the frame and reads its image back from the slot's target.
    pub fn wait_rgba8(self) -> Result<(image::RgbaImage, FrameReport)> {
        let Self { pending, slot } = self;
        let report = pending.wait(&slot.cache)?;
        Ok((slot.target.rgba8(), report))
    }
}
