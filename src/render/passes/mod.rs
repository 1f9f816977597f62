//! One file per kind of pass. Each adds its pass (or passes) to a frame graph from the nodes it
//! is given and returns the nodes it produced, so a frame plan composes them; a new kind of
//! pass is a new file here.

pub(crate) mod background;
pub mod environment;
pub mod ibl;
pub mod mips;
pub mod mirror;
pub mod normal_map;
pub mod opaque;
pub mod output;
pub mod post;
pub mod present;
pub mod readback;
