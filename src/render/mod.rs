//! Turns scenes (and analytic test geometry) into frame-graph passes: the forward shading
//! pass, post effects, texture uploads with mip chains, and a flat-colour pass for raster
//! tests, drawn into an offscreen target and read back.

mod flat;
mod forward;
mod lookup;
mod normal_map;
mod post;
mod target;
mod textured;
mod textures;
mod uniforms;

pub use flat::FlatRenderer;
pub use forward::SceneRenderer;
pub use lookup::{LookupRenderer, LookupShape};
pub use normal_map::NormalMapBuilder;
pub use post::{PostEffect, PostPipelines};
pub use target::OffscreenTarget;
pub use textured::{TexturedDraw, TexturedQuadRenderer, UvMapping};
pub use textures::{
    ComputeMips, MipGenerator, MipMethod, MipSource, add_mip_chain_passes, add_mip_passes,
    blit_mips_unsupported, check_cube_faces, compute_mips_unsupported, full_mip_levels, plan_mips,
    texture_format, upload_cube, upload_image, upload_levels, upload_texture, upload_volume,
};
pub use uniforms::{DrawPushConstants, FrameUniforms, GpuLight};
