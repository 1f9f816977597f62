//! Access kinds and the synchronization2 state (stages, accesses, image layout) each implies.
//! The frame graph reasons in [`Access`] and [`SyncState`]; only this module knows their
//! Vulkan masks.

use ash::vk;

use super::shaders::ShaderStage;

/// How a pass uses a resource.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Access {
    /// Sampled (texture lookup) by shaders of a stage.
    SampledRead(ShaderStage),
    /// Storage image or buffer read by a stage.
    StorageRead(ShaderStage),
    /// Storage image or buffer written (and possibly read) by a stage.
    StorageWrite(ShaderStage),
    /// Colour attachment (written; read too when blending or loading).
    ColourAttachment,
    /// Depth-stencil attachment, tested but not written.
    DepthStencilRead,
    /// Depth-stencil attachment, tested and written.
    DepthStencilWrite,
    /// Copy or blit source.
    TransferSrc,
    /// Copy or blit destination.
    TransferDst,
    /// Vertex buffer.
    VertexBuffer,
    /// Index buffer.
    IndexBuffer,
    /// Uniform buffer read by a stage.
    UniformBuffer(ShaderStage),
    /// Indirect draw/dispatch arguments.
    IndirectBuffer,
    /// Read by the host after the submission completes.
    HostRead,
}

impl Access {
    /// Whether the access writes.
    pub fn is_write(self) -> bool {
        matches!(
            self,
            Self::StorageWrite(_) | Self::ColourAttachment | Self::DepthStencilWrite | Self::TransferDst
        )
    }

    /// Whether the access applies to images (some apply to both images and buffers).
    pub fn applies_to_images(self) -> bool {
        !matches!(
            self,
            Self::VertexBuffer
                | Self::IndexBuffer
                | Self::UniformBuffer(_)
                | Self::IndirectBuffer
                | Self::HostRead
        )
    }

    /// Whether the access applies to buffers.
    pub fn applies_to_buffers(self) -> bool {
        !matches!(
            self,
            Self::SampledRead(_) | Self::ColourAttachment | Self::DepthStencilRead | Self::DepthStencilWrite
        )
    }

    /// Whether the access is a render-pass attachment.
    pub fn is_attachment(self) -> bool {
        matches!(
            self,
            Self::ColourAttachment | Self::DepthStencilRead | Self::DepthStencilWrite
        )
    }

    /// The stages, accesses and layout this access implies.
    pub fn state(self) -> SyncState {
        use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
        let shader = |stage: ShaderStage| match stage {
            ShaderStage::Vertex => S::VERTEX_SHADER,
            ShaderStage::Fragment => S::FRAGMENT_SHADER,
            ShaderStage::Compute => S::COMPUTE_SHADER,
        };
        let (stage, access, layout) = match self {
            Self::SampledRead(s) => (shader(s), A::SHADER_SAMPLED_READ, L::SHADER_READ_ONLY_OPTIMAL),
            Self::StorageRead(s) => (shader(s), A::SHADER_STORAGE_READ, L::GENERAL),
            Self::StorageWrite(s) => (
                shader(s),
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
                L::GENERAL,
            ),
            Self::ColourAttachment => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
                L::COLOR_ATTACHMENT_OPTIMAL,
            ),
            Self::DepthStencilRead => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            ),
            Self::DepthStencilWrite => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            ),
            // COPY covers vkCmdCopy*; blits run in the BLIT stage.
            Self::TransferSrc => (S::COPY | S::BLIT, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
            Self::TransferDst => (S::COPY | S::BLIT, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
            Self::VertexBuffer => (S::VERTEX_ATTRIBUTE_INPUT, A::VERTEX_ATTRIBUTE_READ, L::UNDEFINED),
            Self::IndexBuffer => (S::INDEX_INPUT, A::INDEX_READ, L::UNDEFINED),
            Self::UniformBuffer(s) => (shader(s), A::UNIFORM_READ, L::UNDEFINED),
            Self::IndirectBuffer => (S::DRAW_INDIRECT, A::INDIRECT_COMMAND_READ, L::UNDEFINED),
            Self::HostRead => (S::HOST, A::HOST_READ, L::UNDEFINED),
        };
        SyncState {
            stage,
            access,
            layout,
        }
    }
}

/// A point in the synchronization timeline of one subresource: the pipeline stages that touch
/// it, with which memory accesses, in which image layout (`UNDEFINED` for buffers).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct SyncState {
    pub(crate) stage: vk::PipelineStageFlags2,
    pub(crate) access: vk::AccessFlags2,
    pub(crate) layout: vk::ImageLayout,
}

const WRITE_ACCESSES: vk::AccessFlags2 = vk::AccessFlags2::from_raw(
    vk::AccessFlags2::SHADER_STORAGE_WRITE.as_raw()
        | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE.as_raw()
        | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw()
        | vk::AccessFlags2::TRANSFER_WRITE.as_raw()
        | vk::AccessFlags2::HOST_WRITE.as_raw()
        | vk::AccessFlags2::MEMORY_WRITE.as_raw(),
);

impl SyncState {
    /// Nothing yet: no stage, no access, undefined contents.
    pub const UNDEFINED: Self = Self {
        stage: vk::PipelineStageFlags2::NONE,
        access: vk::AccessFlags2::NONE,
        layout: vk::ImageLayout::UNDEFINED,
    };

    /// Handed to the presentation engine: `PRESENT_SRC_KHR`, no later stage or access (the
    /// present waits on a semaphore, not a barrier).
    pub const PRESENT: Self = Self {
        stage: vk::PipelineStageFlags2::NONE,
        access: vk::AccessFlags2::NONE,
        layout: vk::ImageLayout::PRESENT_SRC_KHR,
    };

    /// A swapchain image just acquired: contents undefined, and its first use ordered after
    /// the acquire semaphore, which frame submissions wait on at all commands.
    pub const ACQUIRED: Self = Self {
        stage: vk::PipelineStageFlags2::ALL_COMMANDS,
        access: vk::AccessFlags2::NONE,
        layout: vk::ImageLayout::UNDEFINED,
    };

    /// A state in Vulkan's own terms, for images and buffers an engine hands over: the
    /// stages and accesses that last touched it (or will touch it next), and its layout
    /// (`UNDEFINED` for buffers).
    pub fn from_raw(
        stage: vk::PipelineStageFlags2,
        access: vk::AccessFlags2,
        layout: vk::ImageLayout,
    ) -> Self {
        Self {
            stage,
            access,
            layout,
        }
    }

    /// Stages of both.
    pub fn union(self, other: Self) -> Self {
        Self {
            stage: self.stage | other.stage,
            access: self.access | other.access,
            layout: self.layout,
        }
    }

    /// Whether it includes a memory write.
    pub fn writes(self) -> bool {
        self.access.intersects(WRITE_ACCESSES)
    }

    /// The write accesses only (what a barrier must make available).
    pub fn write_part(self) -> Self {
        Self {
            access: self.access & WRITE_ACCESSES,
            ..self
        }
    }

    /// The same stages with no memory access (an execution dependency only).
    pub fn execution_only(self) -> Self {
        Self {
            access: vk::AccessFlags2::NONE,
            ..self
        }
    }

    /// The same stages and accesses, in `other`'s layout.
    pub(crate) fn with_layout_of(self, other: Self) -> Self {
        Self {
            layout: other.layout,
            ..self
        }
    }

    /// The same stages and accesses with no layout (for buffers).
    pub fn without_layout(self) -> Self {
        Self {
            layout: vk::ImageLayout::UNDEFINED,
            ..self
        }
    }

    /// Whether no stage is involved.
    pub(crate) fn is_undefined_stage(self) -> bool {
        self.stage == vk::PipelineStageFlags2::NONE
    }

    /// Whether stage, access and layout are all empty/undefined.
    pub fn is_undefined(self) -> bool {
        self == Self::UNDEFINED
    }

    /// Whether it has the same image layout as `other`.
    pub fn same_layout(self, other: Self) -> bool {
        self.layout == other.layout
    }

    /// Whether `self`'s stages and accesses include all of `other`'s.
    pub fn covers(self, other: Self) -> bool {
        self.stage.contains(other.stage) && self.access.contains(other.access)
    }

    /// Short text for the layout, e.g. `COLOR_ATTACHMENT_OPTIMAL`.
    pub fn layout_name(self) -> String {
        format!("{:?}", self.layout)
    }

    /// Short text for the stages, e.g. `COLOR_ATTACHMENT_OUTPUT`.
    pub fn stage_names(self) -> String {
        flag_names(format!("{:?}", self.stage))
    }

    /// Short text for the accesses.
    pub fn access_names(self) -> String {
        flag_names(format!("{:?}", self.access))
    }
}

fn flag_names(debug: String) -> String {
    if debug.is_empty() || debug == "0" {
        "NONE".to_string()
    } else {
        debug
    }
}

impl std::fmt::Debug for SyncState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} / {} / {}",
            self.stage_names(),
            self.access_names(),
            self.layout_name()
        )
    }
}

/// Mip levels and array layers of an image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Subresources {
    /// First mip level.
    pub base_level: u32,
    /// Number of levels.
    pub level_count: u32,
    /// First array layer.
    pub base_layer: u32,
    /// Number of layers.
    pub layer_count: u32,
}

impl Subresources {
    /// One mip level of layer 0.
    pub fn level(level: u32) -> Self {
        Self {
            base_level: level,
            level_count: 1,
            base_layer: 0,
            layer_count: 1,
        }
    }

    /// Every level and layer of an image with the given counts.
    pub fn all(levels: u32, layers: u32) -> Self {
        Self {
            base_level: 0,
            level_count: levels,
            base_layer: 0,
            layer_count: layers,
        }
    }

    /// Whether the two ranges share a subresource.
    pub fn overlaps(&self, other: &Self) -> bool {
        self.base_level < other.base_level + other.level_count
            && other.base_level < self.base_level + self.level_count
            && self.base_layer < other.base_layer + other.layer_count
            && other.base_layer < self.base_layer + self.layer_count
    }
}

/// One image barrier: a range of subresources moving from one state to another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageBarrier {
    /// What came before (its stages and the writes to make available).
    pub src: SyncState,
    /// What comes next.
    pub dst: SyncState,
    /// The subresources.
    pub range: Subresources,
}

/// One buffer barrier (whole buffer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferBarrier {
    /// What came before.
    pub src: SyncState,
    /// What comes next.
    pub dst: SyncState,
}
