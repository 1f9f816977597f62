//! The scene drawn twice in one frame: the showcase's camera on the left and a second camera
//! on the right, side by side in one target. Both views live in the frame's view buffer and
//! share the scene's pipelines; each is one opaque pass with its own viewport (the second
//! keeps what the first drew).
//!
//! `cargo run --example two_views -- out.png`

use glam::Vec3;
use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::graph::GraphCache;
use lightshow::output::write_png_atomic;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer, View, Viewport};
use lightshow::scene::Camera;
use lightshow::showcase::default_scene;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "two_views.png".into());
    let ctx = GpuContext::new(&ContextOptions {
        validation: Validation::IfAvailable,
        ..ContextOptions::default()
    })?;
    let scene = default_scene();
    let (half_width, height) = (480, 360);
    let target = OffscreenTarget::new(&ctx, half_width * 2, height)?;
    let mut renderer = SceneRenderer::new(&ctx, &scene)?;
    println!("pipelines after upload: {}", renderer.pipeline_count());

    // The second camera looks at the same point from the other side, lower down.
    let eye = scene.camera.eye;
    let other = Camera {
        eye: Vec3::new(-eye.x, eye.y * 0.6, eye.z * 1.1),
        ..scene.camera
    };
    let views: Vec<View> = [scene.camera, other]
        .iter()
        .enumerate()
        .map(|(i, camera)| {
            let viewport = Viewport {
                x: i as u32 * half_width,
                y: 0,
                width: half_width,
                height,
            };
            View::in_viewport(camera, viewport)
        })
        .collect();

    // A slot whose cache keeps GPU timestamps, for the per-pass times below.
    let mut slot = renderer
        .new_slot(&ctx, target)?
        .with_cache(GraphCache::default().with_timing(true));
    let (image, report) = renderer.render(&ctx, &scene, &FramePlan::views(views), &mut slot)?;
    for pass in &report.passes {
        println!("pass {:<16} {:?}", pass.name, pass.gpu);
    }
    println!(
        "pipelines after a two-view frame: {} (views are data and dynamic state, not pipelines)",
        renderer.pipeline_count()
    );
    write_png_atomic(path.as_ref(), &image)?;
    println!("wrote {path}");
    Ok(())
}
