//! # lightshow
//!
//! An explicit-Vulkan renderer (on [ash](https://docs.rs/ash)) of the classic real-time
//! texturing and lighting techniques, where every shading formula has a pure-Rust twin in
//! [`reference`](mod@reference) and the GPU's pixels are checked against it, on lavapipe (Mesa's CPU Vulkan
//! driver) or any other Vulkan 1.3 device.
//!
//! ## Layout
//!
//! - [`gpu`]: the only module that calls Vulkan: device choice, validation canary, memory,
//!   pipelines, command recording, uploads and readback.
//! - [`scene`]: the CPU-side scene model (meshes, materials, textures, camera, lights). No
//!   Vulkan in it.
//! - [`graph`]: the frame graph all rendering goes through: passes declare accesses; the
//!   graph culls, orders, synchronises and allocates.
//! - [`render`]: turns a scene into frame-graph passes and reads the image back.
//! - [`reference`](mod@reference): CPU twins of the GPU formulas (rasterizer, colour conversion, lighting,
//!   mip reduction), used by tests and by the library's own CPU paths.
//! - [`output`]: atomic PNG writes.
//! - [`sampling`]: sampler descriptions, shared by the GPU and the CPU reference.
//!
//! ## Rendering offscreen
//!
//! ```
//! use lightshow::gpu::{ContextOptions, GpuContext};
//! use lightshow::graph::GraphCache;
//! use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
//!
//! # fn main() -> lightshow::Result<()> {
//! let ctx = GpuContext::new(&ContextOptions::default())?;
//! let scene = lightshow::showcase::default_scene();
//! let mut renderer = SceneRenderer::new(&ctx, &scene)?;
//! // A frame slot: the target, a graph cache and the per-frame buffers of one frame in flight.
//! let mut slot = renderer.new_slot(&ctx, OffscreenTarget::new(&ctx, 160, 120)?)?;
//! let (image, _) = renderer.render(&ctx, &scene, &FramePlan::camera(), &mut slot)?;
//! assert_eq!(image.dimensions(), (160, 120));
//! // Per-pass GPU times, from a cache that keeps timestamps (off by default: they cost).
//! let mut slot = slot.with_cache(GraphCache::default().with_timing(true));
//! let (_, report) = renderer.render(&ctx, &scene, &FramePlan::camera(), &mut slot)?;
//! for pass in &report.passes {
//!     println!("{}: {:?} on the GPU", pass.name, pass.gpu);
//! }
//! # Ok(())
//! # }
//! ```
//!
//! ## Features
//!
//! - `gltf` (default): the glTF importer, [`scene::gltf`]. `default-features = false` leaves
//!   it, the gltf crate, base64 and serde_json out, for an engine with its own assets.
//! - `window`: presenting to a window (`gpu::swapchain`, `render::WindowRenderer`) with
//!   ash-window and raw-window-handle; the viewer example adds winit.
//!
//! The show-file format, the conformance suite and the `lightshow` binary are the
//! `lightshow-show`, `lightshow-conform` and `lightshow-cli` crates of this workspace.
//!
//! Errors are typed ([`Error`]) and say what to do: a missing driver names the Debian
//! packages to install, an unknown device lists the devices there are, a size over the
//! device limit names the limit.

#![warn(missing_docs)]

pub mod blending;
pub mod error;
pub mod files;
pub mod gpu;
pub mod graph;
pub mod output;
pub mod reference;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod showcase;

pub use error::{Error, FrameCapacity, Result, StaleUpload, VulkanResult};

/// lightshow's version, from its `Cargo.toml`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The commit lightshow was built from when built in its own git checkout (12 hex digits);
/// `unknown` for a crate from a registry or one vendored inside another repository.
pub const COMMIT: &str = env!("LIGHTSHOW_COMMIT");
