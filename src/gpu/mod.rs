//! The only module that calls Vulkan (through ash): instance and device choice, validation
//! and its canary, memory, images, pipelines, samplers, command recording and submission,
//! uploads and readback. The rest of lightshow uses the typed wrappers here.

mod adopt;
mod blend;
mod buffer;
mod capabilities;
mod commands;
mod compute;
mod context;
mod descriptors;
mod format;
mod image;
mod instance;
mod layout;
mod memory;
mod pipeline;
pub mod pipeline_cache;
mod query;
mod raster_state;
mod sampler;
pub mod shaders;
mod submission;
#[cfg(feature = "window")]
pub mod swapchain;
mod sync;
mod transfer;
mod validation;

pub use adopt::{EnabledFeatures, Ownership, RawDevice};
pub use buffer::{Buffer, BufferMemory, BufferUsage};
pub use capabilities::{Capabilities, DeviceInfo, STORAGE_BUFFERS_PER_STAGE};
pub use commands::{Attachment, ClearValue, ColourLoad, ImageState, IndexWidth, LoadOp, Recorder, StoreOp};
pub use compute::ComputePipeline;
pub use context::{ContextOptions, GpuContext, Validation};
pub use descriptors::{BindableSet, Descriptor, DescriptorArena, DescriptorSet, FrameSet};
pub use format::{Format, FormatFeatures};
pub use image::{Image, ImageDesc, ImageDimension, ImageUsage};
pub use instance::list_devices;
pub use layout::{BindingKind, Pipeline, PipelineLayout};
pub use memory::{MemoryBlock, MemoryRequirements};
pub use pipeline::{
    ColourOutput, GraphicsPipeline, GraphicsPipelineDesc, PrimitiveTopology, VertexAttribute, VertexFormat,
};
pub use query::TimestampQueries;
pub use raster_state::{CompareOp, CullMode, DepthState, FrontFace, RasterState, StencilOp, StencilState};
pub use sampler::{Sampler, SamplerCache};
pub use shaders::ShaderStage;
pub(crate) use submission::FenceGuard;
pub use submission::Submission;
pub use sync::{Access, BufferBarrier, ImageBarrier, Subresources, SyncState};
pub use transfer::Readback;
pub use validation::ValidationCanary;
