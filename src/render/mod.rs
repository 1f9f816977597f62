//! Turns scenes into frame-graph passes. [`SceneGpu`] holds a scene's data on the GPU
//! (meshes, textures with their samplers, the material buffer, pipelines), [`FrameData`] the
//! per-frame views, transforms and lights, and [`passes`] one file per kind of pass; a
//! [`FramePlan`] composes them into a frame, and [`SceneRenderer`] runs it into a
//! [`FrameSlot`].
//!
//! Colour: shading runs in linear light into an RGBA16F target
//! ([`HDR_FORMAT`]); post effects work there too; one output pass
//! applies the display transform, the scene's tone mapping then sRGB encoding, into the
//! 8-bit target. sRGB textures are decoded by the sampler.

mod deform;
mod driver_quirks;
mod environment;
pub mod features;
mod fog;
mod frame;
mod frame_data;
mod ibl;
mod ibl_cache;
mod in_flight;
pub mod interface;
mod layouts;
mod light_kinds;
mod mesh_pipelines;
mod mirrors;
pub mod passes;
mod renderer;
mod scene_gpu;
mod slot;
mod target;
mod textures;
mod view;
#[cfg(feature = "window")]
mod window;

pub use deform::{FrameDeform, MAX_FRAME_JOINTS, MAX_FRAME_WEIGHTS, SceneDeform};
pub use driver_quirks::{ANISOTROPY_WORSE_THAN_TRILINEAR, DriverQuirk, default_anisotropy};
pub use environment::EnvironmentGpu;
pub use features::{FrameBuilder, FrameFeature};
pub use fog::GpuFog;
pub use frame::{FramePlan, FrameViews};
pub use frame_data::{FrameData, FrameNodes, MAX_VIEWS};
pub use ibl::IblNodes;
pub use in_flight::{FinishedFrame, FramesInFlight};
pub use layouts::{DrawIndices, GpuLight, GpuLights, GpuMaterial, GpuObject, GpuView, ObjectDeform};
pub use layouts::{f32_bytes, vec3_bytes};
pub use light_kinds::LightKinds;
pub use mesh_pipelines::{MaterialFeatures, MaterialPipelines, MeshFeatures, MeshShaders};
pub use mirrors::{
    MirrorClipping, MirrorContext, MirrorPlan, MirrorStep, ReflectedView, mirror_matrix_of, plan_mirrors,
    reflected_view, screen_bounds,
};
pub use passes::mips::{
    ComputeMips, MipGenerator, MipMethod, MipPreference, MipSource, add_mip_chain_passes, add_mip_passes,
    blit_mips_unsupported, compute_mips_unsupported, plan_mips,
};
pub use passes::normal_map::NormalMapBuilder;
pub use passes::post::{HDR_FORMAT, PostEffect, PostPipelines};
pub use renderer::SceneRenderer;
pub use scene_gpu::{SceneGpu, SceneNodes, UploadOptions};
pub use slot::{FrameSlot, SubmittedFrame};
pub use target::OffscreenTarget;
pub use textures::{
    TextureUploader, check_cube_faces, full_mip_levels, single_texel, texture_format, upload_cube,
    upload_image, upload_levels, upload_texture, upload_volume,
};
pub use view::{CubeFace, View, Viewport};
#[cfg(feature = "window")]
pub use window::WindowRenderer;
