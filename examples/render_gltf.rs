//! Renders a glTF model to a PNG from code: the quick start of the README.
//!
//! ```text
//! cargo run --example render_gltf -- tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb box.png
//! ```
//!
//! The model is loaded with the default `LoadOptions` (its buffers and images read only
//! under its own folder, within a quarter of the machine's memory), framed from the front when
//! it has no camera of its own, posed at the start of its first animation, and drawn offscreen
//! on the first Vulkan device (lavapipe where there is no GPU). This file is also the whole of
//! `src/main.rs` in CI's test of lightshow as a dependency of a crate outside the repository.

use std::path::Path;

use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::gltf::GltfModel;

const WIDTH: u32 = 640;
const HEIGHT: u32 = 480;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let input = args
        .next()
        .ok_or("usage: render_gltf MODEL.gltf|MODEL.glb [OUTPUT.png]")?;
    let output = args.next().unwrap_or_else(|| "model.png".into());

    let mut model = GltfModel::load(Path::new(&input))?;
    if !model.has_camera() {
        // Framed on its bounds from the front, for this image's aspect.
        model.frame(WIDTH as f32 / HEIGHT as f32, 0.0, 0.0);
    }
    let animation = (!model.animations.is_empty()).then_some(0);
    let scene = model.pose(animation, 0.0);

    let ctx = GpuContext::new(&ContextOptions::default())?;
    let mut renderer = SceneRenderer::new(&ctx, &scene)?;
    // The frame's own resources: its target, graph cache and per-frame buffers.
    let mut slot = renderer.new_slot(&ctx, OffscreenTarget::new(&ctx, WIDTH, HEIGHT)?)?;
    let (image, _timings) = renderer.render(&ctx, &scene, &FramePlan::camera(), &mut slot)?;
    lightshow::output::write_png_atomic(Path::new(&output), &image)?;
    println!(
        "{input}: {} object(s), {} texture(s) on {} -> {output} ({WIDTH}x{HEIGHT})",
        scene.objects.len(),
        scene.textures.len(),
        ctx.device_info().name
    );
    Ok(())
}
