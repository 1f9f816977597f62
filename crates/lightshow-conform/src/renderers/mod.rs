//! Renderers only the conformance cases use: flat-coloured triangles for the raster cases,
//! a textured quad for the sampling cases, and full-screen lookups of the other texture
//! shapes. Each builds a one-pass frame graph and reads the target back.

mod flat;
mod lookup;
mod textured;

pub use flat::FlatRenderer;
pub use lookup::{LookupRenderer, LookupShape};
pub use textured::{TexturedDraw, TexturedQuadRenderer, UvMapping};
