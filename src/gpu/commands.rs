//! Command recording: a thin, typed layer over a `VkCommandBuffer` in the recording state.

use ash::vk;

use super::context::DeviceShared;
use super::memory::{Buffer, Image};
use super::pipeline::{DescriptorSet, GraphicsPipeline};

/// A state an image is in between commands: its layout and the stages and accesses that use
/// it there. Transitions between states derive the narrowest correct barrier.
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
    fn sync(self) -> (vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2) {
        use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
        match self {
            Self::Undefined => (L::UNDEFINED, S::NONE, A::NONE),
            Self::TransferDst => (L::TRANSFER_DST_OPTIMAL, S::COPY, A::TRANSFER_WRITE),
            Self::TransferSrc => (L::TRANSFER_SRC_OPTIMAL, S::COPY, A::TRANSFER_READ),
            Self::ColourAttachment => (
                L::COLOR_ATTACHMENT_OPTIMAL,
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            ),
            Self::DepthStencilAttachment => (
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
            Self::FragmentSampled => (
                L::SHADER_READ_ONLY_OPTIMAL,
                S::FRAGMENT_SHADER,
                A::SHADER_SAMPLED_READ,
            ),
        }
    }

    /// The image layout of this state.
    pub(crate) fn layout(self) -> vk::ImageLayout {
        self.sync().0
    }
}

/// What a render pass does with an attachment's earlier contents.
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
    pub fn transition(&mut self, image: &Image, from: ImageState, to: ImageState) {
        let (old_layout, src_stage, src_access) = from.sync();
        let (new_layout, dst_stage, dst_access) = to.sync();
        let barrier = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)
            .old_layout(old_layout)
            .new_layout(new_layout)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(image.raw)
            .subresource_range(image.full_range())];
        let dependency = vk::DependencyInfo::default().image_memory_barriers(&barrier);
        // SAFETY: recording command buffer; the image belongs to this device.
        unsafe { self.device().cmd_pipeline_barrier2(self.cmd, &dependency) };
    }

    /// Makes copy writes to `buffer` visible to the host (before a CPU read after the fence).
    pub fn buffer_to_host(&mut self, buffer: &Buffer) {
        let barrier = [vk::BufferMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::COPY)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .buffer(buffer.raw)
            .offset(0)
            .size(vk::WHOLE_SIZE)];
        let dependency = vk::DependencyInfo::default().buffer_memory_barriers(&barrier);
        // SAFETY: recording command buffer; the buffer belongs to this device.
        unsafe { self.device().cmd_pipeline_barrier2(self.cmd, &dependency) };
    }

    /// Copies tightly packed texels from `buffer` (at `offset`) into mip `level` of `image`,
    /// which must be in [`ImageState::TransferDst`].
    pub fn copy_buffer_to_image(&mut self, buffer: &Buffer, offset: u64, image: &Image, level: u32) {
        let region = [vk::BufferImageCopy::default()
            .buffer_offset(offset)
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: image.aspect,
                mip_level: level,
                base_array_layer: 0,
                layer_count: 1,
            })
            .image_extent(vk::Extent3D {
                width: (image.width() >> level).max(1),
                height: (image.height() >> level).max(1),
                depth: 1,
            })];
        // SAFETY: recording command buffer; the caller put the image in TRANSFER_DST_OPTIMAL.
        unsafe {
            self.device().cmd_copy_buffer_to_image(
                self.cmd,
                buffer.raw,
                image.raw,
                ImageState::TransferDst.layout(),
                &region,
            )
        };
    }

    /// Copies mip 0 of a colour `image` (in [`ImageState::TransferSrc`]) into `buffer`,
    /// tightly packed.
    pub fn copy_image_to_buffer(&mut self, image: &Image, buffer: &Buffer) {
        let region = [vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            })
            .image_extent(vk::Extent3D {
                width: image.width(),
                height: image.height(),
                depth: 1,
            })];
        // SAFETY: recording command buffer; the caller put the image in TRANSFER_SRC_OPTIMAL.
        unsafe {
            self.device().cmd_copy_image_to_buffer(
                self.cmd,
                image.raw,
                ImageState::TransferSrc.layout(),
                buffer.raw,
                &region,
            )
        };
    }

    /// Begins dynamic rendering into `colour` (in [`ImageState::ColourAttachment`]) and
    /// optionally `depth` (in [`ImageState::DepthStencilAttachment`], cleared to the given
    /// depth and stencil 0), and sets a full-target viewport and scissor.
    pub fn begin_rendering(&mut self, colour: &Image, load: ColourLoad, depth: Option<(&Image, f32)>) {
        let (load_op, clear) = match load {
            ColourLoad::Clear(rgba) => (vk::AttachmentLoadOp::CLEAR, rgba),
            ColourLoad::Load => (vk::AttachmentLoadOp::LOAD, [0.0; 4]),
        };
        let colour_attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(colour.view)
            .image_layout(ImageState::ColourAttachment.layout())
            .load_op(load_op)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue {
                color: vk::ClearColorValue { float32: clear },
            })];
        let depth_attachment = depth.map(|(image, value)| {
            vk::RenderingAttachmentInfo::default()
                .image_view(image.view)
                .image_layout(ImageState::DepthStencilAttachment.layout())
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .clear_value(vk::ClearValue {
                    depth_stencil: vk::ClearDepthStencilValue {
                        depth: value,
                        stencil: 0,
                    },
                })
        });
        let area = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: vk::Extent2D {
                width: colour.width(),
                height: colour.height(),
            },
        };
        let mut info = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colour_attachment);
        if let Some(depth_attachment) = depth_attachment.as_ref() {
            info = info.depth_attachment(depth_attachment);
            if depth.is_some_and(|(image, _)| image.aspect.contains(vk::ImageAspectFlags::STENCIL)) {
                info = info.stencil_attachment(depth_attachment);
            }
        }
        let viewport = [vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: colour.width() as f32,
            height: colour.height() as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        // SAFETY: recording command buffer; attachments are in the layouts named above.
        unsafe {
            self.device().cmd_begin_rendering(self.cmd, &info);
            self.device().cmd_set_viewport(self.cmd, 0, &viewport);
            self.device().cmd_set_scissor(self.cmd, 0, &[area]);
        }
    }

    /// Ends dynamic rendering.
    pub fn end_rendering(&mut self) {
        // SAFETY: paired with `begin_rendering`.
        unsafe { self.device().cmd_end_rendering(self.cmd) };
    }

    /// Binds a graphics pipeline.
    pub fn bind_pipeline(&mut self, pipeline: &GraphicsPipeline) {
        // SAFETY: recording command buffer; pipeline of this device.
        unsafe {
            self.device()
                .cmd_bind_pipeline(self.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.pipeline)
        };
    }

    /// Binds descriptor set 0 for `pipeline`.
    pub fn bind_descriptor_set(&mut self, pipeline: &GraphicsPipeline, set: &DescriptorSet) {
        // SAFETY: the set was allocated with the pipeline's set layout.
        unsafe {
            self.device().cmd_bind_descriptor_sets(
                self.cmd,
                vk::PipelineBindPoint::GRAPHICS,
                pipeline.layout,
                0,
                &[set.set],
                &[],
            )
        };
    }

    /// Sets push constants (both vertex and fragment stages see them).
    pub fn push_constants(&mut self, pipeline: &GraphicsPipeline, bytes: &[u8]) {
        // SAFETY: the pipeline layout declares a vertex+fragment range of at least this size.
        unsafe {
            self.device().cmd_push_constants(
                self.cmd,
                pipeline.layout,
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                bytes,
            )
        };
    }

    /// Binds a vertex buffer at binding 0.
    pub fn bind_vertex_buffer(&mut self, buffer: &Buffer) {
        // SAFETY: recording command buffer; buffer of this device with VERTEX usage.
        unsafe {
            self.device()
                .cmd_bind_vertex_buffers(self.cmd, 0, &[buffer.raw], &[0])
        };
    }

    /// Binds a `u32` index buffer.
    pub fn bind_index_buffer(&mut self, buffer: &Buffer) {
        // SAFETY: recording command buffer; buffer of this device with INDEX usage.
        unsafe {
            self.device()
                .cmd_bind_index_buffer(self.cmd, buffer.raw, 0, vk::IndexType::UINT32)
        };
    }

    /// Draws `vertex_count` vertices starting at `first_vertex`.
    pub fn draw_range(&mut self, vertex_count: u32, first_vertex: u32) {
        // SAFETY: inside a render pass with a pipeline bound.
        unsafe { self.device().cmd_draw(self.cmd, vertex_count, 1, first_vertex, 0) };
    }

    /// Draws `index_count` indices starting at `first_index`.
    pub fn draw_indexed(&mut self, index_count: u32, first_index: u32) {
        // SAFETY: inside a render pass with a pipeline and index buffer bound.
        unsafe {
            self.device()
                .cmd_draw_indexed(self.cmd, index_count, 1, first_index, 0, 0)
        };
    }
}
