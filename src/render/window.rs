//! Drawing a scene into a window (the `window` feature): each frame in flight has its own
//! frame slot (RGBA8 target, graph cache, per-frame buffers) and present cache; lightshow's frame graph renders into the target, and a
//! second small graph imports this frame's swapchain image and blits the target into it,
//! leaving it ready to present. Both are recorded into the swapchain's command buffer for
//! the slot, which waits only for that slot's previous frame.

use super::frame::FramePlan;
use super::passes::present::add_present_pass;
use super::renderer::SceneRenderer;
use super::slot::FrameSlot;
use super::target::OffscreenTarget;
use crate::error::Result;
use crate::gpu::swapchain::{Presented, Swapchain};
use crate::gpu::{Access, GpuContext, SyncState};
use crate::graph::{FrameGraph, GraphCache};
use crate::scene::Scene;

struct WindowSlot {
    frame: Option<FrameSlot>,
    present: GraphCache,
}

/// A window's swapchain and the per-frame targets lightshow renders into before presenting.
pub struct WindowRenderer {
    swapchain: Swapchain,
    slots: Vec<WindowSlot>,
}

impl WindowRenderer {
    /// A swapchain for `window` (see [`Swapchain::new`]) with `frames_in_flight` frames.
    ///
    /// # Safety
    ///
    /// `window` must outlive the returned value.
    pub unsafe fn new(
        ctx: &GpuContext,
        window: &(impl raw_window_handle::HasWindowHandle + raw_window_handle::HasDisplayHandle),
        width: u32,
        height: u32,
        frames_in_flight: usize,
    ) -> Result<Self> {
        // SAFETY: as the caller promises.
        let swapchain = unsafe { Swapchain::new(ctx, window, width, height, frames_in_flight) }?;
        let slots = (0..swapchain.frames_in_flight())
            .map(|_| WindowSlot {
                frame: None,
                present: GraphCache::default(),
            })
            .collect();
        Ok(Self { swapchain, slots })
    }

    /// The swapchain (its size, format, recreations).
    pub fn swapchain(&self) -> &Swapchain {
        &self.swapchain
    }

    /// The window's new size; the next frame recreates the swapchain and the targets.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.swapchain.resize(width, height);
    }

    /// Renders `scene` as `plan` says and presents it.
    pub fn draw(
        &mut self,
        ctx: &GpuContext,
        renderer: &mut SceneRenderer,
        scene: &Scene,
        plan: &FramePlan,
    ) -> Result<Presented> {
        let slots = &mut self.slots;
        self.swapchain.draw(|rec, slot, image| {
            let s = &mut slots[slot];
            let (width, height) = (image.width(), image.height());
            if s.frame.as_ref().is_none_or(|f| {
                let t = f.target();
                !renderer.owns(f) || (t.width(), t.height()) != (width, height)
            }) {
                // This slot's previous frame has finished (the swapchain waited for it).
                let target =
                    OffscreenTarget::without_readback(ctx, width, height, Access::TransferSrc.state())?;
                s.frame = Some(renderer.new_slot(ctx, target)?);
                s.present = GraphCache::default();
            }
            let frame = s.frame.as_mut().expect("made above");
            // SAFETY: the swapchain waited for this command buffer's previous frame, the last
            // one recorded into this slot, and submits this one after the closure returns.
            unsafe { renderer.record(ctx, scene, plan, frame, rec) }?;
            let target = frame.target();
            let mut graph = FrameGraph::new(width, height);
            let frame = graph.import_image(
                "lightshow frame",
                &target.colour,
                Access::TransferSrc.state(),
                None,
            );
            // Its layout change follows the acquire semaphore's wait.
            let mut swapchain_image = graph.import_image(
                "swapchain image",
                image,
                SyncState::ACQUIRED,
                Some(SyncState::PRESENT),
            );
            add_present_pass(&mut graph, frame, &mut swapchain_image);
            graph.record(ctx, &mut s.present, rec)?;
            Ok(())
        })
    }

    /// Waits for every frame in flight (before dropping what they use).
    pub fn wait_idle(&self) -> Result<()> {
        self.swapchain.wait_idle()
    }
}
