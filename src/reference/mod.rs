//! Pure-Rust twins of the GPU's formulas: colour conversion, lighting, mip reduction and a
//! small rasterizer. Tests compare lavapipe's pixels against these; the library's own CPU
//! paths (mip chains for uploads) use them too, so there is one definition of each.

pub mod anisotropy;
pub mod blend;
pub mod clearcoat;
pub mod colour;
pub mod combine;
pub mod deform;
pub mod environment;
pub mod fog;
pub mod lighting;
pub mod mip;
pub mod mirror;
pub mod normal_map;
pub mod pbr;
pub mod post;
pub mod raster;
pub mod texture;
pub mod tonemap;
