//! Frames in flight: a ring of [`FrameSlot`]s, each with its own graph cache (transients,
//! descriptor sets, timestamps), offscreen target and per-frame buffers, so
//! that the CPU builds and records frame i+1 — and reads back and hands on frame i+1−N —
//! while the GPU still runs frame i. Nothing waits for the device as a whole; a slot waits
//! only for its own previous frame.

use super::frame::FramePlan;
use super::renderer::SceneRenderer;
use super::slot::FrameSlot;
use super::target::OffscreenTarget;
use crate::error::Result;
use crate::gpu::GpuContext;
use crate::graph::{FrameReport, PendingFrame};
use crate::scene::Scene;

/// A finished frame, read back.
pub struct FinishedFrame {
    /// What the caller tagged it with at submission.
    pub tag: u64,
    /// The display-referred 8-bit image.
    pub image: image::RgbaImage,
    /// The linear HDR image, row-major, when the ring reads it back.
    pub hdr: Option<Vec<[f32; 4]>>,
    /// Its passes and GPU times.
    pub report: FrameReport,
}

// Field order matters: a pending frame waits for the GPU when dropped, before the slot it
// uses is destroyed.
struct Slot<'c> {
    pending: Option<(u64, PendingFrame<'c>)>,
    frame: FrameSlot,
}

/// Up to `count` frames of one renderer in flight at once, through slots of that renderer.
pub struct FramesInFlight<'c> {
    slots: Vec<Slot<'c>>,
    next: usize,
}

impl<'c> FramesInFlight<'c> {
    /// `count` slots (at least 1) of `renderer`, drawing into `width`×`height` targets and
    /// reading back the HDR image too when `hdr`.
    pub fn new(
        ctx: &'c GpuContext,
        renderer: &SceneRenderer,
        count: usize,
        width: u32,
        height: u32,
        hdr: bool,
    ) -> Result<Self> {
        let slots = (0..count.max(1))
            .map(|_| {
                let target = if hdr {
                    OffscreenTarget::with_hdr_readback(ctx, width, height)?
                } else {
                    OffscreenTarget::new(ctx, width, height)?
                };
                Ok(Slot {
                    pending: None,
                    frame: renderer.new_slot(ctx, target)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self { slots, next: 0 })
    }

    /// How many frames may be in flight.
    pub fn count(&self) -> usize {
        self.slots.len()
    }

    /// Submits a frame of `scene` as `plan` says, tagged `tag`. When its slot still holds the
    /// frame submitted `count` frames ago, that one is waited for and returned first.
    pub fn submit(
        &mut self,
        ctx: &'c GpuContext,
        renderer: &mut SceneRenderer,
        scene: &Scene,
        plan: &FramePlan,
        tag: u64,
    ) -> Result<Option<FinishedFrame>> {
        let index = self.next;
        self.next = (self.next + 1) % self.slots.len();
        let earlier = Self::collect(&mut self.slots[index])?;
        let slot = &mut self.slots[index];
        // On an error the frame collected above is lost with it: the caller stops anyway.
        let pending = renderer.submit_pending(ctx, scene, plan, &mut slot.frame)?;
        slot.pending = Some((tag, pending));
        Ok(earlier)
    }

    /// Waits for every frame still in flight and returns them, oldest first.
    pub fn finish(&mut self) -> Result<Vec<FinishedFrame>> {
        let n = self.slots.len();
        let mut out = Vec::new();
        for k in 0..n {
            let index = (self.next + k) % n;
            if let Some(frame) = Self::collect(&mut self.slots[index])? {
                out.push(frame);
            }
        }
        Ok(out)
    }

    fn collect(slot: &mut Slot<'c>) -> Result<Option<FinishedFrame>> {
        let Some((tag, pending)) = slot.pending.take() else {
            return Ok(None);
        };
        let report = pending.wait(slot.frame.cache())?;
        let target = slot.frame.target();
        Ok(Some(FinishedFrame {
            tag,
            image: target.rgba8(),
            hdr: target.hdr_pixels(),
            report,
        }))
    }
}
