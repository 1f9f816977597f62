//! Command recording: a thin, typed layer over a `VkCommandBuffer` in the recording state.

use ash::vk;

use super::buffer::Buffer;
use super::context::DeviceShared;
use super::descriptors::BindableSet;
use super::image::Image;
use super::layout::Pipeline;
use super::query::TimestampQueries;
use super::raster_state::RasterState;
use super::shaders::ShaderStage;
use super::sync::{Access, BufferBarrier, ImageBarrier, Subresources, SyncState};

/// A state an image is in between commands, for recording outside the frame graph. Each is
/// an [`Access`]'s state (or nothing yet); transitions derive the barrier from the two.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageState {
    /// Contents undefined (freshly created, or about to be overwritten whole).
    Undefined,
    /// Destination of a copy.
    TransferDst,
    /// Source of a copy.
    TransferSrc,
    /// Colour attachment, read (blending, load) and written.
    ColourAttachment,
    /// Depth-stencil attachment, tested and written.
    DepthStencilAttachment,
    /// Sampled by fragment shaders.
    FragmentSampled,
}

impl ImageState {
    /// The synchronization state.
    pub fn sync(self) -> SyncState {
        match self {
            Self::Undefined => SyncState::UNDEFINED,
            Self::TransferDst => Access::TransferDst.state(),
            Self::TransferSrc => Access::TransferSrc.state(),
            Self::ColourAttachment => Access::ColourAttachment.state(),
            Self::DepthStencilAttachment => Access::DepthStencilWrite.state(),
            Self::FragmentSampled => Access::SampledRead(ShaderStage::Fragment).state(),
        }
    }
}

/// What a render pass does with an attachment's earlier contents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadOp {
    /// Clear to a value.
    Clear(ClearValue),
    /// Keep the contents.
    Load,
    /// Earlier contents are never needed.
    DontCare,
}

impl std::fmt::Display for LoadOp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Clear(value) => write!(f, "clear to {value}"),
            Self::Load => f.write_str("load"),
            Self::DontCare => f.write_str("don't care"),
        }
    }
}

impl std::fmt::Display for ClearValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Colour([r, g, b, a]) => write!(f, "colour ({r:.3}, {g:.3}, {b:.3}, {a:.3})"),
            Self::DepthStencil(d, s) => write!(f, "depth {d}, stencil {s}"),
            Self::Depth(d) => write!(f, "depth {d}"),
            Self::Stencil(s) => write!(f, "stencil {s}"),
        }
    }
}

/// What a render pass does with what it wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StoreOp {
    /// Keep it for later readers.
    Store,
    /// Nobody reads it.
    DontCare,
}

/// A clear value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClearValue {
    /// RGBA colour.
    Colour([f32; 4]),
    /// Depth and stencil.
    DepthStencil(f32, u32),
    /// Depth only: the stencil keeps its contents.
    Depth(f32),
    /// Stencil only: the depth keeps its contents.
    Stencil(u32),
}

impl ClearValue {
    /// Whether every aspect is cleared, so earlier contents are discarded whole.
    pub fn discards_all(self) -> bool {
        matches!(self, Self::Colour(_) | Self::DepthStencil(..))
    }

    /// Whether the depth aspect is cleared.
    pub fn clears_depth(self) -> bool {
        matches!(self, Self::DepthStencil(..) | Self::Depth(_))
    }

    /// Whether the stencil aspect is cleared.
    pub fn clears_stencil(self) -> bool {
        matches!(self, Self::DepthStencil(..) | Self::Stencil(_))
    }
}

/// One attachment of a dynamic-rendering pass (one mip level of one layer).
#[derive(Clone, Copy)]
pub struct Attachment<'a> {
    /// The image, already in the attachment layout.
    pub image: &'a Image,
    /// Mip level rendered to.
    pub level: u32,
    /// Array layer (cube face) rendered to.
    pub layer: u32,
    /// Load op (of the depth aspect, for a depth-stencil attachment).
    pub load: LoadOp,
    /// Store op (likewise).
    pub store: StoreOp,
    /// Load op of the stencil aspect of a depth-stencil attachment.
    pub stencil_load: LoadOp,
    /// Store op of the stencil aspect.
    pub stencil_store: StoreOp,
    /// Whether the pass only tests depth (read-only depth-stencil layout).
    pub read_only: bool,
}

/// What [`Recorder::begin_rendering`] does with the colour target's earlier contents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColourLoad {
    /// Clear to this RGBA value.
    Clear([f32; 4]),
    /// Keep the contents.
    Load,
}

/// Records commands into one command buffer. Obtained from
/// [`GpuContext::submit_and_wait`](super::GpuContext::submit_and_wait).
pub struct Recorder<'a> {
    shared: &'a DeviceShared,
    cmd: vk::CommandBuffer,
}

impl<'a> Recorder<'a> {
    pub(crate) fn new(shared: &'a DeviceShared, cmd: vk::CommandBuffer) -> Self {
        Self { shared, cmd }
    }

    fn device(&self) -> &ash::Device {
        &self.shared.device
    }

    /// Opens a debug-utils label (shown by validation messages and capture tools).
    pub fn begin_label(&mut self, name: &str) {
        let (Some(debug_utils), Ok(name)) = (&self.shared.debug_utils, std::ffi::CString::new(name)) else {
            return;
        };
        let label = vk::DebugUtilsLabelEXT::default().label_name(&name);
        // SAFETY: recording command buffer of this device.
        unsafe { debug_utils.cmd_begin_debug_utils_label(self.cmd, &label) };
    }

    /// Closes the innermost label.
    pub fn end_label(&mut self) {
        if let Some(debug_utils) = &self.shared.debug_utils {
            // SAFETY: paired with `begin_label` by every caller in this crate.
            unsafe { debug_utils.cmd_end_debug_utils_label(self.cmd) };
        }
    }

    /// Moves every subresource of `image` from one state to another, with one
    /// synchronization2 barrier whose masks are exactly those of the two states.
    ///
    /// # Safety
    /// Every subresource of `image` must be in `from` (its layout and last access) when the
    /// barrier runs. In a frame-graph pass the graph makes every transition instead.
    pub unsafe fn transition(&mut self, image: &Image, from: ImageState, to: ImageState) {
        let range = Subresources::all(image.mip_levels(), image.layers());
        // SAFETY: the caller's precondition is this barrier's.
        unsafe {
            self.barriers(
                &[(
                    image,
                    ImageBarrier {
                        src: from.sync(),
                        dst: to.sync(),
                        range,
                    },
                )],
                &[],
            )
        };
    }

    /// Records one `vkCmdPipelineBarrier2` holding every given barrier.
    ///
    /// # Safety
    /// Each image barrier's `src` layout must be the layout its subresources are in when it
    /// runs (buffers have no layout: a buffer-only call has no precondition).
    pub unsafe fn barriers(
        &mut self,
        images: &[(&Image, ImageBarrier)],
        buffers: &[(&Buffer, BufferBarrier)],
    ) {
        if images.is_empty() && buffers.is_empty() {
            return;
        }
        let image_barriers: Vec<_> = images
            .iter()
            .map(|(image, b)| {
                vk::ImageMemoryBarrier2::default()
                    .src_stage_mask(b.src.stage)
                    .src_access_mask(b.src.access)
                    .dst_stage_mask(b.dst.stage)
                    .dst_access_mask(b.dst.access)
                    .old_layout(b.src.layout)
                    .new_layout(b.dst.layout)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .image(image.raw)
                    .subresource_range(vk::ImageSubresourceRange {
                        aspect_mask: image.aspect,
                        base_mip_level: b.range.base_level,
                        level_count: b.range.level_count,
                        base_array_layer: b.range.base_layer,
                        layer_count: b.range.layer_count,
                    })
            })
            .collect();
        let buffer_barriers: Vec<_> = buffers
            .iter()
            .map(|(buffer, b)| {
                vk::BufferMemoryBarrier2::default()
                    .src_stage_mask(b.src.stage)
                    .src_access_mask(b.src.access)
                    .dst_stage_mask(b.dst.stage)
                    .dst_access_mask(b.dst.access)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .buffer(buffer.raw)
                    .offset(0)
                    .size(vk::WHOLE_SIZE)
            })
            .collect();
        let dependency = vk::DependencyInfo::default()
            .image_memory_barriers(&image_barriers)
            .buffer_memory_barriers(&buffer_barriers);
        // SAFETY: recording command buffer; every resource belongs to this device.
        unsafe { self.device().cmd_pipeline_barrier2(self.cmd, &dependency) };
    }

    /// Makes copy writes to `buffer` visible to the host (before a CPU read after the fence).
    pub fn buffer_to_host(&mut self, buffer: &Buffer) {
        let barrier = BufferBarrier {
            src: Access::TransferDst.state().write_part(),
            dst: Access::HostRead.state(),
        };
        // SAFETY: buffers only; they have no layout.
        unsafe { self.barriers(&[], &[(buffer, barrier)]) };
    }

    /// Copies all of `src` (level 0, layer 0, in `TRANSFER_SRC_OPTIMAL`) into all of `dst`
    /// (in `TRANSFER_DST_OPTIMAL`), scaled with a linear filter and converted between their
    /// formats (RGBA into a BGRA swapchain image, say).
    ///
    /// # Safety
    /// `src` must be in `TRANSFER_SRC_OPTIMAL` and `dst` in `TRANSFER_DST_OPTIMAL`; a
    /// frame-graph pass gets that by declaring them `TransferSrc` and `TransferDst` and
    /// calling [`PassContext::blit_image`](crate::graph::PassContext::blit_image).
    pub unsafe fn blit_image(&mut self, src: &Image, dst: &Image) {
        let layers = |image: &Image| vk::ImageSubresourceLayers {
            aspect_mask: image.aspect,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        };
        let corner = |image: &Image| vk::Offset3D {
            x: image.width() as i32,
            y: image.height() as i32,
            z: 1,
        };
        let region = [vk::ImageBlit2::default()
            .src_subresource(layers(src))
            .src_offsets([vk::Offset3D::default(), corner(src)])
            .dst_subresource(layers(dst))
            .dst_offsets([vk::Offset3D::default(), corner(dst)])];
        let info = vk::BlitImageInfo2::default()
            .src_image(src.raw)
            .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .dst_image(dst.raw)
            .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .regions(&region)
            .filter(vk::Filter::LINEAR);
        // SAFETY: recording command buffer; the caller put the images in the named layouts.
        unsafe { self.shared.device.cmd_blit_image2(self.cmd, &info) };
    }

    /// Blits mip `level - 1` (in TRANSFER_SRC_OPTIMAL) to `level` (in TRANSFER_DST_OPTIMAL)
    /// of a colour image, halving it with linear filtering.
    ///
    /// # Safety
    /// The two levels must be in those layouts, and the format must support linear blits
    /// (see [`PassContext::blit_mip`](crate::graph::PassContext::blit_mip)).
    pub unsafe fn blit_mip(&mut self, image: &Image, level: u32) {
        let size = |l: u32| vk::Offset3D {
            x: (image.width() >> l).max(1) as i32,
            y: (image.height() >> l).max(1) as i32,
            z: (image.depth() >> l).max(1) as i32,
        };
        let layers = |mip_level| vk::ImageSubresourceLayers {
            aspect_mask: image.aspect,
            mip_level,
            base_array_layer: 0,
            layer_count: image.layers(),
        };
        let region = [vk::ImageBlit2::default()
            .src_subresource(layers(level - 1))
            .src_offsets([vk::Offset3D::default(), size(level - 1)])
            .dst_subresource(layers(level))
            .dst_offsets([vk::Offset3D::default(), size(level)])];
        let info = vk::BlitImageInfo2::default()
            .src_image(image.raw)
            .src_image_layout(vk::ImageLayout::TRANSFER_SRC_OPTIMAL)
            .dst_image(image.raw)
            .dst_image_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .regions(&region)
            .filter(vk::Filter::LINEAR);
        // SAFETY: recording command buffer; the caller put the levels in the named layouts
        // and checked the format's linear-blit support.
        unsafe { self.device().cmd_blit_image2(self.cmd, &info) };
    }

    /// Resets `count` timestamp queries from `first`.
    pub fn reset_timestamps(&mut self, pool: &TimestampQueries, first: u32, count: u32) {
        // SAFETY: recording command buffer; the range lies in the pool.
        unsafe {
            self.device()
                .cmd_reset_query_pool(self.cmd, pool.raw, first, count)
        };
    }

    /// Writes a timestamp once all earlier commands have finished (`end` true) or as the
    /// next commands begin (`end` false).
    pub fn write_timestamp(&mut self, pool: &TimestampQueries, index: u32, end: bool) {
        let stage = if end {
            vk::PipelineStageFlags2::ALL_COMMANDS
        } else {
            vk::PipelineStageFlags2::TOP_OF_PIPE
        };
        // SAFETY: recording command buffer; the query was reset earlier in this buffer.
        unsafe {
            self.device()
                .cmd_write_timestamp2(self.cmd, stage, pool.raw, index)
        };
    }

    /// Copies tightly packed texels from `buffer` (at `offset`) into mip `level` of `image`
    /// (every layer and slice), which must be in TRANSFER_DST_OPTIMAL.
    ///
    /// # Safety
    /// That level of `image` must be in `TRANSFER_DST_OPTIMAL` when the copy runs (see
    /// [`PassContext::copy_buffer_to_image`](crate::graph::PassContext::copy_buffer_to_image)),
    /// and `buffer` must hold the level's texels from `offset`.
    pub unsafe fn copy_buffer_to_image(&mut self, buffer: &Buffer, offset: u64, image: &Image, level: u32) {
        let region = [level_region(image, level).buffer_offset(offset)];
        // SAFETY: recording command buffer; the caller put the image in TRANSFER_DST_OPTIMAL.
        unsafe {
            self.device().cmd_copy_buffer_to_image(
                self.cmd,
                buffer.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &region,
            )
        };
    }

    /// Copies mip 0 of a colour `image` (in TRANSFER_SRC_OPTIMAL) into `buffer`, tightly
    /// packed.
    ///
    /// # Safety
    /// Level 0 of `image` must be in `TRANSFER_SRC_OPTIMAL` when the copy runs (see
    /// [`PassContext::copy_image_to_buffer`](crate::graph::PassContext::copy_image_to_buffer)),
    /// and `buffer` must be large enough.
    pub unsafe fn copy_image_to_buffer(&mut self, image: &Image, buffer: &Buffer) {
        // SAFETY: the caller's precondition.
        unsafe { self.copy_level_to_buffer(image, 0, buffer) };
    }

    /// Copies mip `level` (every layer and slice) of a colour `image` (in
    /// TRANSFER_SRC_OPTIMAL) into `buffer`, tightly packed.
    ///
    /// # Safety
    /// That level must be in `TRANSFER_SRC_OPTIMAL` when the copy runs (see
    /// [`PassContext::copy_level_to_buffer`](crate::graph::PassContext::copy_level_to_buffer)),
    /// and `buffer` must be large enough.
    pub unsafe fn copy_level_to_buffer(&mut self, image: &Image, level: u32, buffer: &Buffer) {
        let region = [level_region(image, level)];
        // SAFETY: recording command buffer; the caller put the level in TRANSFER_SRC_OPTIMAL.
        unsafe {
            self.device().cmd_copy_image_to_buffer(
                self.cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw,
                &region,
            )
        };
    }

    /// Begins dynamic rendering into `colour` (in [`ImageState::ColourAttachment`]) and
    /// optionally `depth` (in [`ImageState::DepthStencilAttachment`], cleared to the given
    /// depth and stencil 0, not stored), and sets a full-target viewport and scissor.
    ///
    /// # Safety
    /// The images must be in those layouts when rendering begins. A frame-graph pass with
    /// attachments is begun by the graph instead.
    pub unsafe fn begin_rendering(&mut self, colour: &Image, load: ColourLoad, depth: Option<(&Image, f32)>) {
        let colour = Attachment {
            image: colour,
            level: 0,
            layer: 0,
            load: match load {
                ColourLoad::Clear(rgba) => LoadOp::Clear(ClearValue::Colour(rgba)),
                ColourLoad::Load => LoadOp::Load,
            },
            store: StoreOp::Store,
            stencil_load: LoadOp::DontCare,
            stencil_store: StoreOp::DontCare,
            read_only: false,
        };
        let depth = depth.map(|(image, value)| Attachment {
            image,
            level: 0,
            layer: 0,
            load: LoadOp::Clear(ClearValue::DepthStencil(value, 0)),
            store: StoreOp::DontCare,
            stencil_load: LoadOp::Clear(ClearValue::DepthStencil(value, 0)),
            stencil_store: StoreOp::DontCare,
            read_only: false,
        });
        // SAFETY: the caller's precondition.
        unsafe { self.begin_rendering_with(&[colour], depth) };
    }

    /// Begins dynamic rendering with the given attachments (all the same size, each already
    /// in its attachment layout), sets a viewport and scissor covering them, and the default
    /// [`RasterState`] (passes set their own).
    ///
    /// # Panics
    /// With no attachment at all.
    ///
    /// # Safety
    /// Each attachment's image level must be in its attachment layout (read-only depth in
    /// the read-only one) when rendering begins.
    pub unsafe fn begin_rendering_with(&mut self, colour: &[Attachment<'_>], depth: Option<Attachment<'_>>) {
        let info = |a: &Attachment<'_>, layout, load: LoadOp, store: StoreOp| {
            let (load_op, clear) = match load {
                LoadOp::Clear(value) => (vk::AttachmentLoadOp::CLEAR, value),
                LoadOp::Load => (vk::AttachmentLoadOp::LOAD, ClearValue::Colour([0.0; 4])),
                LoadOp::DontCare => (vk::AttachmentLoadOp::DONT_CARE, ClearValue::Colour([0.0; 4])),
            };
            let clear_value = match clear {
                ClearValue::Colour(rgba) => vk::ClearValue {
                    color: vk::ClearColorValue { float32: rgba },
                },
                ClearValue::DepthStencil(depth, stencil) => vk::ClearValue {
                    depth_stencil: vk::ClearDepthStencilValue { depth, stencil },
                },
                ClearValue::Depth(depth) => vk::ClearValue {
                    depth_stencil: vk::ClearDepthStencilValue { depth, stencil: 0 },
                },
                ClearValue::Stencil(stencil) => vk::ClearValue {
                    depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil },
                },
            };
            vk::RenderingAttachmentInfo::default()
                .image_view(a.image.attachment_view(a.level, a.layer))
                .image_layout(layout)
                .load_op(load_op)
                .store_op(match store {
                    StoreOp::Store => vk::AttachmentStoreOp::STORE,
                    StoreOp::DontCare => vk::AttachmentStoreOp::DONT_CARE,
                })
                .clear_value(clear_value)
        };
        let colour_infos: Vec<_> = colour
            .iter()
            .map(|a| info(a, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, a.load, a.store))
            .collect();
        let depth_layout = |a: &Attachment<'_>| {
            let access = if a.read_only {
                Access::DepthStencilRead
            } else {
                Access::DepthStencilWrite
            };
            access.state().layout
        };
        let depth_info = depth.as_ref().map(|a| info(a, depth_layout(a), a.load, a.store));
        let stencil_info = depth
            .as_ref()
            .map(|a| info(a, depth_layout(a), a.stencil_load, a.stencil_store));
        let first = colour
            .first()
            .or(depth.as_ref())
            .expect("rendering needs an attachment");
        let (width, height) = (
            (first.image.width() >> first.level).max(1),
            (first.image.height() >> first.level).max(1),
        );
        let area = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: vk::Extent2D { width, height },
        };
        let mut rendering = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colour_infos);
        if let (Some(depth_info), Some(stencil_info), Some(depth)) =
            (depth_info.as_ref(), stencil_info.as_ref(), depth.as_ref())
        {
            rendering = rendering.depth_attachment(depth_info);
            if depth.image.aspect.contains(vk::ImageAspectFlags::STENCIL) {
                rendering = rendering.stencil_attachment(stencil_info);
            }
        }
        let viewport = [vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: width as f32,
            height: height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        // SAFETY: recording command buffer; attachments are in the layouts named above.
        unsafe {
            self.device().cmd_begin_rendering(self.cmd, &rendering);
            self.device().cmd_set_viewport(self.cmd, 0, &viewport);
            self.device().cmd_set_scissor(self.cmd, 0, &[area]);
        }
        self.set_raster_state(&RasterState::default());
    }

    /// Sets the viewport and scissor to the rectangle at (`x`, `y`) of `width`×`height` pixels
    /// (depth range 0..1).
    pub fn set_viewport(&mut self, x: u32, y: u32, width: u32, height: u32) {
        let viewport = [vk::Viewport {
            x: x as f32,
            y: y as f32,
            width: width as f32,
            height: height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        let scissor = [vk::Rect2D {
            offset: vk::Offset2D {
                x: x as i32,
                y: y as i32,
            },
            extent: vk::Extent2D { width, height },
        }];
        // SAFETY: recording command buffer inside a rendering scope.
        unsafe {
            self.device().cmd_set_viewport(self.cmd, 0, &viewport);
            self.device().cmd_set_scissor(self.cmd, 0, &scissor);
        }
    }

    /// Restricts the draws that follow to a rectangle of the target (the viewport stays).
    pub fn set_scissor(&mut self, x: u32, y: u32, width: u32, height: u32) {
        let scissor = [vk::Rect2D {
            offset: vk::Offset2D {
                x: x as i32,
                y: y as i32,
            },
            extent: vk::Extent2D { width, height },
        }];
        // SAFETY: recording command buffer inside a rendering scope.
        unsafe { self.device().cmd_set_scissor(self.cmd, 0, &scissor) };
    }

    /// Sets culling, front face, depth test and stencil test for the draws that follow
    /// (dynamic state every graphics pipeline takes).
    pub fn set_raster_state(&mut self, state: &RasterState) {
        let device = self.device();
        let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
        // SAFETY: recording command buffer; Vulkan 1.3 core dynamic state.
        unsafe {
            device.cmd_set_cull_mode(self.cmd, state.vk_cull());
            device.cmd_set_front_face(self.cmd, state.vk_front_face());
            device.cmd_set_depth_test_enable(self.cmd, state.depth.test);
            device.cmd_set_depth_write_enable(self.cmd, state.depth.write);
            device.cmd_set_depth_compare_op(self.cmd, state.depth.compare.vk());
            device.cmd_set_stencil_test_enable(self.cmd, state.stencil.is_some());
            let stencil = state.stencil.unwrap_or(crate::gpu::StencilState::equal(0));
            let (fail, pass, depth_fail, compare) = stencil.ops();
            device.cmd_set_stencil_op(self.cmd, faces, fail, pass, depth_fail, compare);
            device.cmd_set_stencil_compare_mask(self.cmd, faces, stencil.compare_mask);
            device.cmd_set_stencil_write_mask(self.cmd, faces, stencil.write_mask);
            device.cmd_set_stencil_reference(self.cmd, faces, stencil.reference);
        }
    }

    /// Ends dynamic rendering.
    pub fn end_rendering(&mut self) {
        // SAFETY: paired with `begin_rendering`.
        unsafe { self.device().cmd_end_rendering(self.cmd) };
    }

    /// Binds a graphics or compute pipeline.
    pub fn bind_pipeline(&mut self, pipeline: &impl Pipeline) {
        // SAFETY: recording command buffer; pipeline of this device.
        unsafe {
            self.device()
                .cmd_bind_pipeline(self.cmd, pipeline.layout().bind_point, pipeline.raw())
        };
    }

    /// Binds `set` as descriptor set `index` of `pipeline`.
    pub fn bind_descriptor_set(&mut self, pipeline: &impl Pipeline, index: u32, set: &impl BindableSet) {
        let layout = pipeline.layout();
        // SAFETY: the set was allocated with the pipeline's layout for that index.
        unsafe {
            self.device().cmd_bind_descriptor_sets(
                self.cmd,
                layout.bind_point,
                layout.layout,
                index,
                &[set.raw_set()],
                &[],
            )
        };
    }

    /// Sets push constants for every stage of `pipeline`.
    ///
    /// # Panics
    /// If `bytes` is longer than the pipeline's layout declares, or not whole 4-byte words.
    pub fn push_constants(&mut self, pipeline: &impl Pipeline, bytes: &[u8]) {
        let layout = pipeline.layout();
        assert!(
            bytes.len() as u64 <= u64::from(layout.push_constant_size) && bytes.len() % 4 == 0,
            "push constants: {} bytes for a layout of {}",
            bytes.len(),
            layout.push_constant_size
        );
        // SAFETY: the layout declares a range of at least this size for these stages
        // (checked above).
        unsafe {
            self.device()
                .cmd_push_constants(self.cmd, layout.layout, layout.stages, 0, bytes)
        };
    }

    /// Dispatches `x`×`y`×`z` workgroups of the bound compute pipeline.
    pub fn dispatch(&mut self, x: u32, y: u32, z: u32) {
        // SAFETY: a compute pipeline and its descriptors are bound.
        unsafe { self.device().cmd_dispatch(self.cmd, x, y, z) };
    }

    /// Binds a vertex buffer at binding 0.
    pub fn bind_vertex_buffer(&mut self, buffer: &Buffer) {
        // SAFETY: recording command buffer; buffer of this device with VERTEX usage.
        unsafe {
            self.device()
                .cmd_bind_vertex_buffers(self.cmd, 0, &[buffer.raw], &[0])
        };
    }

    /// Binds an index buffer of `width` indices (8-bit ones only where the device enabled
    /// `indexTypeUint8`).
    pub fn bind_index_buffer(&mut self, buffer: &Buffer, width: IndexWidth) {
        let index_type = match width {
            IndexWidth::U8 => vk::IndexType::UINT8_EXT,
            IndexWidth::U16 => vk::IndexType::UINT16,
            IndexWidth::U32 => vk::IndexType::UINT32,
        };
        // SAFETY: recording command buffer; buffer of this device with INDEX usage.
        unsafe {
            self.device()
                .cmd_bind_index_buffer(self.cmd, buffer.raw, 0, index_type)
        };
    }

    /// Draws `vertex_count` vertices starting at `first_vertex`.
    pub fn draw_range(&mut self, vertex_count: u32, first_vertex: u32) {
        // SAFETY: inside a render pass with a pipeline bound.
        unsafe { self.device().cmd_draw(self.cmd, vertex_count, 1, first_vertex, 0) };
    }

    /// Draws `index_count` indices starting at `first_index`.
    pub fn draw_indexed(&mut self, index_count: u32, first_index: u32) {
        self.draw_indexed_instances(index_count, first_index, 0, 1);
    }

    /// `instance_count` instances of `index_count` indices from `first_index`, numbered from
    /// `first_instance` (`gl_InstanceIndex`).
    pub fn draw_indexed_instances(
        &mut self,
        index_count: u32,
        first_index: u32,
        first_instance: u32,
        instance_count: u32,
    ) {
        // SAFETY: inside a render pass with a pipeline and index buffer bound.
        unsafe {
            self.device().cmd_draw_indexed(
                self.cmd,
                index_count,
                instance_count,
                first_index,
                0,
                first_instance,
            )
        };
    }
}

/// The whole of mip `level`, every layer (and slice), tightly packed in the buffer.
fn level_region(image: &Image, level: u32) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: image.aspect,
            mip_level: level,
            base_array_layer: 0,
            layer_count: image.layers(),
        })
        .image_extent(vk::Extent3D {
            width: (image.width() >> level).max(1),
            height: (image.height() >> level).max(1),
            depth: (image.depth() >> level).max(1),
        })
}

/// How wide a mesh's indices are stored on the GPU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IndexWidth {
    /// 8 bits (VK_EXT_index_type_uint8), for meshes of at most 256 vertices.
    U8,
    /// 16 bits, for meshes of at most 65,536 vertices.
    U16,
    /// 32 bits.
    U32,
}

impl IndexWidth {
    /// The narrowest width that addresses `vertices` vertices: 8 bits only when `uint8`
    /// (the device's `indexTypeUint8`) is enabled.
    pub fn for_vertices(vertices: usize, uint8: bool) -> Self {
        match vertices {
            0..=256 if uint8 => Self::U8,
            0..=65536 => Self::U16,
            _ => Self::U32,
        }
    }

    /// `indices` packed at this width.
    pub fn pack(self, indices: &[u32]) -> Vec<u8> {
        match self {
            Self::U8 => indices.iter().map(|&i| i as u8).collect(),
            Self::U16 => indices.iter().flat_map(|&i| (i as u16).to_ne_bytes()).collect(),
            Self::U32 => indices.iter().flat_map(|i| i.to_ne_bytes()).collect(),
        }
    }
}
