//! What mirrors cost: the showcase's steady frame with its mirrors removed, with one mirror,
//! and with its two facing mirrors recursing 1 to 4 levels, all in one process (run with
//! `cargo bench --bench mirrors`), as ratios against the frame without mirrors. Under
//! `cargo test` it runs once, small, as a smoke test.

use std::time::{Duration, Instant};

use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::graph::GraphCache;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Reflections, Scene};
use lightshow::showcase::default_scene;

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let ((width, height), runs) = if full { ((1280, 720), 5) } else { ((160, 90), 1) };
    let ctx = GpuContext::new(&ContextOptions {
        validation: Validation::Off,
        ..ContextOptions::default()
    })
    .expect("a Vulkan device");
    let showcase = default_scene();
    let variant = |mirrors: usize, depth: u32| Scene {
        mirrors: showcase.mirrors[..mirrors].to_vec(),
        reflections: Reflections {
            depth,
            ..showcase.reflections
        },
        ..showcase.clone()
    };
    let cases = [
        ("no mirrors", variant(0, 1)),
        ("one mirror", variant(1, 1)),
        ("two facing, depth 1", variant(2, 1)),
        ("two facing, depth 2", variant(2, 2)),
        ("two facing, depth 3", variant(2, 3)),
        ("two facing, depth 4", variant(2, 4)),
    ];
    let target = OffscreenTarget::new(&ctx, width, height).expect("target");
    let mut renderer = SceneRenderer::new(&ctx, &showcase).expect("upload");
    let mut slot = renderer.new_slot(&ctx, target).expect("slot");
    println!(
        "showcase at {width}x{height} on {}, steady frame (median of {runs})",
        ctx.device_info().name
    );
    let mut baseline = None;
    for (name, scene) in &cases {
        // A fresh cache per case, as a new caller's first frames would have.
        slot = slot.with_cache(GraphCache::default());
        let plan = FramePlan::camera();
        // Warm up: pipelines, transients, the compiled graph.
        let (_, report) = renderer.render(&ctx, scene, &plan, &mut slot).expect("frame");
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let t = Instant::now();
                renderer.render(&ctx, scene, &plan, &mut slot).expect("frame");
                t.elapsed()
            })
            .collect();
        let frame = median(times);
        let base = *baseline.get_or_insert(frame);
        let views = report
            .passes
            .iter()
            .filter(|p| p.name.starts_with("opaque"))
            .count();
        println!(
            "  {name:<22} {:>8.1} ms  {:>5.2}x  ({views} views, {} passes)",
            frame.as_secs_f64() * 1e3,
            frame.as_secs_f64() / base.as_secs_f64(),
            report.passes.len()
        );
    }
}
