//! An engine's first hour with lightshow: create a context (validation on), draw the built-in
//! scene through a frame graph with a post pass of your own choosing added, see what the graph
//! decided (order, barriers, culling, per-pass GPU time), and write a PNG.
//!
//! `cargo run --example custom_pass -- out.png`

use std::cell::RefCell;

use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::graph::{DeviceFormats, GraphCache};
use lightshow::output::write_png_atomic;
use lightshow::render::{OffscreenTarget, PostEffect, SceneRenderer};
use lightshow::scene::default_scene;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "custom_pass.png".into());
    let ctx = GpuContext::new(&ContextOptions {
        validation: Validation::IfAvailable,
        ..ContextOptions::default()
    })?;
    println!(
        "device: {} ({})",
        ctx.device_info().name,
        ctx.device_info().driver
    );

    let scene = default_scene();
    let target = OffscreenTarget::new(&ctx, 640, 360)?;
    let mut renderer = SceneRenderer::new(&ctx, &scene)?;

    // Look at the frame before running it: the graph compiles without recording anything.
    let keep = RefCell::new(Vec::new());
    let frame = renderer.build_frame(&ctx, &scene, &target, &[PostEffect::Grayscale], &keep)?;
    let compiled = frame.compile(&DeviceFormats::query(&ctx))?;
    println!(
        "{} passes, {} barriers, {} culled",
        compiled.passes.len(),
        compiled.barrier_count(),
        compiled.culled.len()
    );
    drop(frame);

    // Run it twice through one cache: the second frame reuses the compiled graph and memory.
    let mut cache = GraphCache::default();
    for frame in 0..2 {
        let (image, report) =
            renderer.render_with(&ctx, &scene, &target, &[PostEffect::Grayscale], &mut cache)?;
        println!(
            "frame {frame}: recompiled {}, {:?} on the CPU",
            report.recompiled, report.cpu
        );
        for pass in &report.passes {
            println!("  {:<16} {:?} on the GPU", pass.name, pass.gpu);
        }
        if frame == 1 {
            write_png_atomic(path.as_ref(), &image)?;
        }
    }
    let canary = ctx.canary();
    drop((renderer, target, ctx));
    println!("wrote {path}; validation messages: {}", canary.count());
    Ok(())
}
