//! Presenting to a window (the `window` feature): a surface made with ash-window from a
//! raw-window-handle window, its swapchain, and frames in flight — per frame in flight a
//! command buffer, a fence and an "image acquired" semaphore, per swapchain image a
//! "rendering finished" semaphore for the present to wait on. The swapchain is recreated
//! when the window's size changes or the presentation engine reports it out of date.

use std::ffi::CStr;
use std::sync::Arc;

use ash::vk;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::commands::Recorder;
use super::context::{DeviceShared, GpuContext};
use super::format::Format;
use super::image::{Image, ImageDesc, ImageDimension, ImageUsage};
use crate::error::{Error, Result, vk_error};

/// The instance extensions a window on `display` needs, for
/// [`super::ContextOptions::instance_extensions`].
pub fn required_extensions(display: &impl HasDisplayHandle) -> Result<Vec<&'static CStr>> {
    let handle = display
        .display_handle()
        .map_err(|e| window_error(e.to_string()))?;
    let names = ash_window::enumerate_required_extensions(handle.as_raw())
        .map_err(vk_error("vkEnumerateInstanceExtensionProperties"))?;
    // SAFETY: ash-window returns pointers to static, NUL-terminated extension names.
    Ok(names.iter().map(|&p| unsafe { CStr::from_ptr(p) }).collect())
}

fn window_error(message: String) -> Error {
    Error::WindowHandle { problem: message }
}

/// What [`Swapchain::draw`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Presented {
    /// The frame was drawn and queued for presentation.
    Frame,
    /// The window has no area (minimised): nothing was drawn.
    Skipped,
}

/// A window's surface and swapchain, with frames in flight.
pub struct Swapchain {
    shared: Arc<DeviceShared>,
    surface_fn: ash::khr::surface::Instance,
    surface: vk::SurfaceKHR,
    swapchain_fn: ash::khr::swapchain::Device,
    swapchain: vk::SwapchainKHR,
    images: Vec<Image>,
    format: Format,
    extent: (u32, u32),
    wanted: (u32, u32),
    pool: vk::CommandPool,
    commands: Vec<vk::CommandBuffer>,
    fences: Vec<vk::Fence>,
    acquired: Vec<vk::Semaphore>,
    rendered: Vec<vk::Semaphore>,
    frame: usize,
    recreations: usize,
    /// Make a new swapchain before the next frame (a resize, an out-of-date or suboptimal
    /// present, a frame abandoned after its image was acquired).
    stale: bool,
}

impl Swapchain {
    /// A swapchain of `width`×`height` for `window` with `frames_in_flight` frames (1 to 4).
    /// The context must have been created with [`required_extensions`] (or, adopted, with
    /// the surface extensions and `VK_KHR_swapchain` enabled).
    ///
    /// # Safety
    ///
    /// `window` must outlive the swapchain.
    pub unsafe fn new(
        ctx: &GpuContext,
        window: &(impl HasWindowHandle + HasDisplayHandle),
        width: u32,
        height: u32,
        frames_in_flight: usize,
    ) -> Result<Self> {
        let shared = ctx.shared.clone();
        let instance = &shared.instance;
        let display = window.display_handle().map_err(|e| window_error(e.to_string()))?;
        let handle = window.window_handle().map_err(|e| window_error(e.to_string()))?;
        // SAFETY: the handles are live (the caller keeps the window alive).
        let surface = unsafe {
            ash_window::create_surface(
                &instance.entry,
                &instance.instance,
                display.as_raw(),
                handle.as_raw(),
                None,
            )
        }
        .map_err(vk_error("vkCreate*SurfaceKHR"))?;
        let surface_fn = ash::khr::surface::Instance::new(&instance.entry, &instance.instance);
        // SAFETY: valid physical device, family and surface.
        let supported = unsafe {
            surface_fn.get_physical_device_surface_support(shared.physical, shared.queue_family, surface)
        };
        if !supported.unwrap_or(false) {
            // SAFETY: the surface was made above and is not in use.
            unsafe { surface_fn.destroy_surface(surface, None) };
            return Err(Error::Unsupported {
                device: shared.info.name.clone(),
                what: "presenting to this window from its graphics queue family".into(),
            });
        }
        let swapchain_fn = ash::khr::swapchain::Device::new(&instance.instance, &shared.device);
        let n = frames_in_flight.clamp(1, 4);
        // Built empty first, so that a failure below drops it and destroys what was made.
        let mut out = Self {
            shared: shared.clone(),
            surface_fn,
            surface,
            swapchain_fn,
            swapchain: vk::SwapchainKHR::null(),
            images: Vec::new(),
            format: Format::Bgra8Unorm,
            extent: (0, 0),
            wanted: (width, height),
            pool: vk::CommandPool::null(),
            commands: Vec::new(),
            fences: Vec::new(),
            acquired: Vec::new(),
            rendered: Vec::new(),
            frame: 0,
            recreations: 0,
            stale: true,
        };
        let device = &shared.device;
        // SAFETY: plain object creation on a live device; Drop destroys whatever was made.
        unsafe {
            out.pool = device
                .create_command_pool(
                    &vk::CommandPoolCreateInfo::default()
                        .queue_family_index(shared.queue_family)
                        .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER),
                    None,
                )
                .map_err(vk_error("vkCreateCommandPool"))?;
            out.commands = device
                .allocate_command_buffers(
                    &vk::CommandBufferAllocateInfo::default()
                        .command_pool(out.pool)
                        .level(vk::CommandBufferLevel::PRIMARY)
                        .command_buffer_count(n as u32),
                )
                .map_err(vk_error("vkAllocateCommandBuffers"))?;
            for _ in 0..n {
                out.fences.push(
                    device
                        .create_fence(
                            &vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED),
                            None,
                        )
                        .map_err(vk_error("vkCreateFence"))?,
                );
                out.acquired.push(
                    device
                        .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                        .map_err(vk_error("vkCreateSemaphore"))?,
                );
            }
        }
        out.recreate()?;
        out.recreations = 0;
        Ok(out)
    }

    /// The size of its images (the window's, as the surface allows).
    pub fn extent(&self) -> (u32, u32) {
        self.extent
    }

    /// Its images' format.
    pub fn format(&self) -> Format {
        self.format
    }

    /// How many frames may be in flight.
    pub fn frames_in_flight(&self) -> usize {
        self.fences.len()
    }

    /// How many times it was recreated (resizes, out-of-date surfaces).
    pub fn recreations(&self) -> usize {
        self.recreations
    }

    /// The window's new size: the swapchain is recreated before the next frame.
    pub fn resize(&mut self, width: u32, height: u32) {
        if self.wanted != (width, height) {
            self.wanted = (width, height);
            self.stale = true;
        }
    }

    /// Draws one frame: waits until this frame slot's previous frame is done, acquires an
    /// image (recreating the swapchain first when the size changed or it is out of date),
    /// lets `record` fill the slot's command buffer — given the recorder, the slot (0 to
    /// [`frames_in_flight`](Self::frames_in_flight) − 1) and the image, which `record` must
    /// leave in `PRESENT_SRC_KHR` — then submits it (waiting for the acquire, signalling the
    /// image's "rendered" semaphore and the slot's fence) and presents.
    pub fn draw(
        &mut self,
        record: impl FnOnce(&mut Recorder<'_>, usize, &Image) -> Result<()>,
    ) -> Result<Presented> {
        if self.wanted.0 == 0 || self.wanted.1 == 0 {
            return Ok(Presented::Skipped);
        }
        if self.stale {
            self.recreate()?;
        }
        let device = &self.shared.device;
        let slot = self.frame;
        let fence = self.fences[slot];
        // SAFETY: the fence belongs to this device; waiting on it bounds the frames in flight.
        unsafe { device.wait_for_fences(&[fence], true, u64::MAX) }.map_err(vk_error("vkWaitForFences"))?;
        let index = loop {
            // SAFETY: the semaphore is unsignalled: its last acquire was waited on by a submit
            // whose fence we just waited for.
            let acquired = unsafe {
                self.swapchain_fn.acquire_next_image(
                    self.swapchain,
                    u64::MAX,
                    self.acquired[slot],
                    vk::Fence::null(),
                )
            };
            match acquired {
                Ok((index, _suboptimal)) => break index as usize,
                Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.recreate()?,
                Err(e) => return Err(vk_error("vkAcquireNextImageKHR")(e)),
            }
        };
        let device = &self.shared.device;
        let cmd = self.commands[slot];
        // SAFETY: the slot's previous submission finished (its fence), so its buffer may be
        // reset and recorded again; the pool is used from this thread only.
        let begun = unsafe {
            device
                .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
                .and_then(|()| {
                    device.begin_command_buffer(
                        cmd,
                        &vk::CommandBufferBeginInfo::default()
                            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                    )
                })
                .map_err(vk_error("vkBeginCommandBuffer"))
        };
        let recorded = begun.and_then(|()| {
            let mut recorder = Recorder::new(&self.shared, cmd);
            recorder.begin_label("window frame");
            let recorded = record(&mut recorder, slot, &self.images[index]);
            recorder.end_label();
            // SAFETY: the buffer is recording.
            let ended = unsafe { device.end_command_buffer(cmd) }.map_err(vk_error("vkEndCommandBuffer"));
            recorded.and(ended)
        });
        // The fence is reset only now, just before a submit that signals it again.
        // SAFETY: it is signalled (waited for above) and not in use.
        unsafe { device.reset_fences(&[fence]) }.map_err(vk_error("vkResetFences"))?;
        if let Err(e) = recorded {
            // Abandon the frame: an empty batch consumes the acquire and signals the fence,
            // and the next frame makes a new swapchain, which takes back the image.
            self.stale = true;
            let wait = [vk::SemaphoreSubmitInfo::default()
                .semaphore(self.acquired[slot])
                .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
            let queue = self.shared.queue.lock().unwrap_or_else(|e| e.into_inner());
            // SAFETY: the semaphore was signalled by the acquire; the fence was just reset.
            unsafe {
                device.queue_submit2(
                    *queue,
                    &[vk::SubmitInfo2::default().wait_semaphore_infos(&wait)],
                    fence,
                )
            }
            .map_err(vk_error("vkQueueSubmit2"))?;
            return Err(e);
        }
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(self.acquired[slot])
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let signals = [vk::SemaphoreSubmitInfo::default()
            .semaphore(self.rendered[index])
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        let submit = vk::SubmitInfo2::default()
            .wait_semaphore_infos(&waits)
            .command_buffer_infos(&buffers)
            .signal_semaphore_infos(&signals);
        let swapchains = [self.swapchain];
        let indices = [index as u32];
        let present_waits = [self.rendered[index]];
        let present = vk::PresentInfoKHR::default()
            .wait_semaphores(&present_waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        let presented = {
            let queue = self.shared.queue.lock().expect("queue lock poisoned");
            // SAFETY: the buffer is recorded; semaphores and fence are this slot's and image's.
            unsafe {
                device
                    .queue_submit2(*queue, &[submit], fence)
                    .map_err(vk_error("vkQueueSubmit2"))?;
                self.swapchain_fn.queue_present(*queue, &present)
            }
        };
        self.frame = (self.frame + 1) % self.fences.len();
        match presented {
            Ok(false) => {}
            // Suboptimal or out of date: make a new one before the next frame.
            Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.stale = true,
            Err(e) => return Err(vk_error("vkQueuePresentKHR")(e)),
        }
        Ok(Presented::Frame)
    }

    /// Waits for every frame in flight.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: the fences belong to this device.
        unsafe { self.shared.device.wait_for_fences(&self.fences, true, u64::MAX) }
            .map_err(vk_error("vkWaitForFences"))
    }

    fn recreate(&mut self) -> Result<()> {
        self.wait_idle()?;
        {
            // Presents may still wait on the "rendered" semaphores about to be destroyed.
            let queue = self.shared.queue.lock().unwrap_or_else(|e| e.into_inner());
            // SAFETY: the queue is locked for the wait.
            unsafe { self.shared.device.queue_wait_idle(*queue) }.map_err(vk_error("vkQueueWaitIdle"))?;
        }
        // Until this succeeds, the next frame tries again.
        self.stale = true;
        let physical = self.shared.physical;
        // SAFETY: plain queries on a live surface.
        let (caps, formats) = unsafe {
            (
                self.surface_fn
                    .get_physical_device_surface_capabilities(physical, self.surface)
                    .map_err(vk_error("vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))?,
                self.surface_fn
                    .get_physical_device_surface_formats(physical, self.surface)
                    .map_err(vk_error("vkGetPhysicalDeviceSurfaceFormatsKHR"))?,
            )
        };
        // UNORM first: lightshow's output pass has already sRGB-encoded what is blitted in.
        let chosen = [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
            .into_iter()
            .find(|f| formats.iter().any(|s| s.format == *f))
            .ok_or_else(|| Error::Unsupported {
                device: self.shared.info.name.clone(),
                what: format!(
                    "an 8-bit UNORM swapchain format (the surface offers {:?})",
                    formats.iter().map(|f| f.format).collect::<Vec<_>>()
                ),
            })?;
        let colour_space = formats
            .iter()
            .find(|s| s.format == chosen)
            .map_or(vk::ColorSpaceKHR::SRGB_NONLINEAR, |s| s.color_space);
        let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::COLOR_ATTACHMENT;
        if !caps.supported_usage_flags.contains(usage) {
            return Err(Error::Unsupported {
                device: self.shared.info.name.clone(),
                what: "swapchain images usable as blit destinations and colour attachments".into(),
            });
        }
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: self
                    .wanted
                    .0
                    .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: self
                    .wanted
                    .1
                    .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        let mut count = (caps.min_image_count + 1).max(self.fences.len() as u32);
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let old = self.swapchain;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface)
            .min_image_count(count)
            .image_format(chosen)
            .image_color_space(colour_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(vk::PresentModeKHR::FIFO)
            .clipped(true)
            .old_swapchain(old);
        // SAFETY: every frame in flight finished (waited above), so the old swapchain's
        // images and the semaphores are idle and may be destroyed or reused.
        unsafe {
            let swapchain = self
                .swapchain_fn
                .create_swapchain(&info, None)
                .map_err(vk_error("vkCreateSwapchainKHR"))?;
            self.images.clear();
            if old != vk::SwapchainKHR::null() {
                self.swapchain_fn.destroy_swapchain(old, None);
            }
            self.swapchain = swapchain;
            for s in self.rendered.drain(..) {
                self.shared.device.destroy_semaphore(s, None);
            }
            let raw_images = self
                .swapchain_fn
                .get_swapchain_images(swapchain)
                .map_err(vk_error("vkGetSwapchainImagesKHR"))?;
            self.format = Format::from_vk(chosen).expect("a format lightshow names");
            for (i, raw) in raw_images.into_iter().enumerate() {
                let desc = ImageDesc {
                    name: &format!("swapchain image {i}"),
                    width: extent.width,
                    height: extent.height,
                    format: self.format,
                    usage: ImageUsage(usage),
                    mip_levels: 1,
                    layers: 1,
                    dimension: ImageDimension::D2,
                    depth: 1,
                };
                // SAFETY: a live image of the swapchain just made, of exactly this shape.
                self.images
                    .push(Image::from_raw_shared(&self.shared, raw, &desc)?);
                self.rendered.push(
                    self.shared
                        .device
                        .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                        .map_err(vk_error("vkCreateSemaphore"))?,
                );
            }
        }
        self.extent = (extent.width, extent.height);
        self.recreations += 1;
        self.stale = false;
        Ok(())
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: every frame in flight is waited for before anything is destroyed.
        unsafe {
            let _ = self.shared.device.wait_for_fences(&self.fences, true, u64::MAX);
            // Presents may still hold the "rendered" semaphores: wait for the queue.
            {
                let queue = self.shared.queue.lock().expect("queue lock poisoned");
                let _ = self.shared.device.queue_wait_idle(*queue);
            }
            self.images.clear();
            for &s in self.rendered.iter().chain(&self.acquired) {
                self.shared.device.destroy_semaphore(s, None);
            }
            for &f in &self.fences {
                self.shared.device.destroy_fence(f, None);
            }
            self.shared.device.destroy_command_pool(self.pool, None);
            self.swapchain_fn.destroy_swapchain(self.swapchain, None);
            self.surface_fn.destroy_surface(self.surface, None);
        }
    }
}
