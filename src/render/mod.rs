//! Turns scenes (and analytic test geometry) into GPU work: an offscreen target, the forward
//! shading pass, and a flat-colour pass for raster tests.

mod flat;
mod forward;
mod target;
mod uniforms;

pub use flat::FlatRenderer;
pub use forward::{FrameTimings, SceneRenderer};
pub use target::OffscreenTarget;
pub use uniforms::{DrawPushConstants, FrameUniforms};
