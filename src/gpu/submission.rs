//! Submissions that do not wait: [`GpuContext::submit`] records and submits a command buffer
//! with its own fence and returns a [`Submission`], which waits (and frees the buffer) when
//! asked or when dropped. Frames in flight are made of these.

use std::sync::Arc;

use ash::vk;

use super::commands::Recorder;
use super::context::{DeviceShared, GpuContext};
use crate::error::{Result, vk_error};

/// A submitted command buffer and the fence that signals when it has run.
#[must_use = "a submission waits for the GPU when dropped; keep it while the work is in flight"]
pub struct Submission<'c> {
    ctx: &'c GpuContext,
    cmd: vk::CommandBuffer,
    fence: FenceGuard,
    done: bool,
}

/// A submission's fence, shared with whatever must not be reused or destroyed before the
/// GPU is done with it (a graph cache's transients); destroyed with its last holder.
#[derive(Clone)]
pub(crate) struct FenceGuard(Arc<OwnedFence>);

struct OwnedFence {
    shared: Arc<DeviceShared>,
    fence: vk::Fence,
}

impl FenceGuard {
    /// Waits until the work it fences has run.
    pub(crate) fn wait(&self) -> Result<()> {
        // SAFETY: the fence is alive while any guard is.
        unsafe {
            self.0
                .shared
                .device
                .wait_for_fences(&[self.0.fence], true, u64::MAX)
        }
        .map_err(vk_error("vkWaitForFences"))
    }
}

impl Drop for OwnedFence {
    fn drop(&mut self) {
        // SAFETY: a fence may be destroyed once no queue operation on it is pending: when it
        // is signalled, or when the device is lost. Otherwise (a failed wait) it is leaked.
        unsafe {
            match self.shared.device.get_fence_status(self.fence) {
                Ok(true) | Err(vk::Result::ERROR_DEVICE_LOST) => {
                    self.shared.device.destroy_fence(self.fence, None)
                }
                _ => log::error!("a fence still pending at teardown is leaked"),
            }
        }
    }
}

impl GpuContext {
    /// Records commands with `record` and submits them to the graphics queue without waiting.
    /// Work submitted later runs after it (one queue, submission order): a later
    /// submission's barriers order it after this one.
    pub fn submit<R>(
        &self,
        label: &str,
        record: impl FnOnce(&mut Recorder<'_>) -> Result<R>,
    ) -> Result<(R, Submission<'_>)> {
        let device = &self.shared.device;
        // Recording happens under this lock (the pool must be externally synchronised), so
        // submissions do not nest: a pass must not submit work of its own.
        let pool = self.command_pool.lock().unwrap_or_else(|e| e.into_inner());
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(*pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is externally synchronised by the mutex, held while the buffer is
        // allocated, recorded and submitted.
        let cmd = unsafe { device.allocate_command_buffers(&alloc_info) }
            .map_err(vk_error("vkAllocateCommandBuffers"))?[0];
        let free = |cmd| {
            // SAFETY: the buffer is not pending (never submitted).
            unsafe { device.free_command_buffers(*pool, &[cmd]) }
        };
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: freshly allocated buffer in the initial state.
        if let Err(e) = unsafe { device.begin_command_buffer(cmd, &begin) } {
            free(cmd);
            return Err(vk_error("vkBeginCommandBuffer")(e));
        }
        let mut recorder = Recorder::new(&self.shared, cmd);
        recorder.begin_label(label);
        let recorded = record(&mut recorder);
        recorder.end_label();
        let output = match recorded {
            Ok(output) => output,
            Err(e) => {
                // SAFETY: ending a recording buffer; its result no longer matters.
                let _ = unsafe { device.end_command_buffer(cmd) };
                free(cmd);
                return Err(e);
            }
        };
        // SAFETY: `cmd` is recording; the fence is new and signalled only by this submit.
        let submitted = unsafe {
            device
                .end_command_buffer(cmd)
                .map_err(vk_error("vkEndCommandBuffer"))
                .and_then(|()| {
                    device
                        .create_fence(&vk::FenceCreateInfo::default(), None)
                        .map_err(vk_error("vkCreateFence"))
                })
                .and_then(|fence| {
                    let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
                    let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
                    let queue = self.shared.queue.lock().expect("queue lock poisoned");
                    match device.queue_submit2(*queue, &[submit], fence) {
                        Ok(()) => Ok(fence),
                        Err(e) => {
                            device.destroy_fence(fence, None);
                            Err(vk_error("vkQueueSubmit2")(e))
                        }
                    }
                })
        };
        match submitted {
            Ok(fence) => Ok((
                output,
                Submission {
                    ctx: self,
                    cmd,
                    fence: FenceGuard(Arc::new(OwnedFence {
                        shared: self.shared.clone(),
                        fence,
                    })),
                    done: false,
                },
            )),
            Err(e) => {
                free(cmd);
                Err(e)
            }
        }
    }

    /// A recorder over a command buffer someone else allocated, began and will submit — an
    /// engine's — so that lightshow's commands (a frame graph's, see
    /// [`crate::graph::FrameGraph::record`]) go into the engine's frame.
    ///
    /// # Safety
    ///
    /// `cmd` must be a primary command buffer of this context's device, in the recording
    /// state, for a queue of this context's queue family; the caller keeps its pool
    /// externally synchronised while the recorder lives, and submits it on that queue.
    pub unsafe fn recorder_for(&self, cmd: vk::CommandBuffer) -> Recorder<'_> {
        Recorder::new(&self.shared, cmd)
    }

    /// Records commands with `record`, submits them to the graphics queue and waits for them
    /// to finish.
    pub fn submit_and_wait<R>(
        &self,
        label: &str,
        record: impl FnOnce(&mut Recorder<'_>) -> Result<R>,
    ) -> Result<R> {
        let (output, submission) = self.submit(label, record)?;
        submission.wait()?;
        Ok(output)
    }
}

impl Submission<'_> {
    /// Waits until the GPU has run it.
    pub fn wait(mut self) -> Result<()> {
        self.finish()
    }

    /// Whether the GPU has run it (without waiting).
    pub fn is_done(&self) -> Result<bool> {
        // SAFETY: the fence is alive while its guard is.
        unsafe { self.ctx.shared.device.get_fence_status(self.fence.0.fence) }
            .map_err(vk_error("vkGetFenceStatus"))
    }

    /// Its fence, for holders that must wait for it before reusing what it uses.
    pub(crate) fn guard(&self) -> FenceGuard {
        self.fence.clone()
    }

    fn finish(&mut self) -> Result<()> {
        if self.done {
            return Ok(());
        }
        self.done = true;
        let waited = self.fence.wait();
        if waited.is_ok() {
            // A poisoned lock (a panic while recording elsewhere) still guards a valid pool.
            let pool = self.ctx.command_pool.lock().unwrap_or_else(|e| e.into_inner());
            // SAFETY: the fence signalled, so the buffer is no longer pending; the pool is
            // locked.
            unsafe { self.ctx.shared.device.free_command_buffers(*pool, &[self.cmd]) };
        }
        // On a failed wait (device lost) the buffer stays with the pool, which the context
        // destroys after waiting idle; the fence goes with its last guard.
        waited
    }
}

impl Drop for Submission<'_> {
    fn drop(&mut self) {
        if let Err(e) = self.finish() {
            log::error!("waiting for a dropped submission failed: {e}");
        }
    }
}
