//! The only module that calls Vulkan (through ash): instance and device choice, validation
//! and its canary, memory, images, pipelines, samplers, command recording and submission,
//! uploads and readback. The rest of lightshow uses the typed wrappers here.

mod capabilities;
mod commands;
mod context;
mod instance;
mod memory;
mod pipeline;
pub mod shaders;
mod transfer;
mod validation;

pub use capabilities::{Capabilities, DeviceInfo};
pub use commands::{ColourLoad, ImageState, Recorder};
pub use context::{ContextOptions, GpuContext, Validation};
pub use instance::list_devices;
pub use memory::{Buffer, BufferMemory, BufferUsage, Format, Image, ImageDesc, ImageUsage};
pub use pipeline::{
    BindingKind, DepthTest, Descriptor, DescriptorSet, GraphicsPipeline, GraphicsPipelineDesc, Sampler,
    SamplerDesc, VertexAttribute, VertexFormat,
};
pub use transfer::{Readback, upload_texture_rgba8};
pub use validation::ValidationCanary;
