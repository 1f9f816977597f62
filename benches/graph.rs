//! Frame-graph benchmarks (run with `cargo bench --bench graph`). Figures are printed as
//! medians and as ratios against a baseline measured in the same process.
//!
//! 1. Compile time of synthetic graphs of 10, 100 and 1,000 passes (CPU only), with the
//!    per-pass cost so linear growth shows as a flat column.
//! 2. The per-frame cost of executing a cached graph against recording the same commands by
//!    hand, on the Vulkan device (lavapipe without a GPU), validation off.

use std::time::{Duration, Instant};

use lightshow::gpu::{Access, ClearValue, ColourLoad, ContextOptions, GpuContext, ImageState, Validation};
use lightshow::graph::{FrameGraph, GraphCache, QueueType};
use lightshow::render::OffscreenTarget;

mod harness;

use harness::graphs::{formats, synthetic};

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn bench_compile(runs: usize) {
    println!("graph compile (validate, cull, order, barriers, lifetimes), median of {runs}:");
    let formats = formats();
    let mut baseline = None;
    for n in [10, 100, 1000] {
        let graph = synthetic(n);
        // Warm-up: the first compiles fault in the allocator's pages.
        for _ in 0..runs.min(10) {
            std::hint::black_box(graph.compile(&formats).expect("synthetic graphs compile"));
        }
        let samples = (0..runs)
            .map(|_| {
                let started = Instant::now();
                let compiled = graph.compile(&formats).expect("synthetic graphs compile");
                std::hint::black_box(&compiled);
                started.elapsed()
            })
            .collect();
        let t = median(samples);
        let per_pass = t.as_secs_f64() * 1e9 / n as f64;
        let base = *baseline.get_or_insert(per_pass);
        println!(
            "  {n:>5} passes: {:>9.1} us total, {per_pass:>7.0} ns/pass ({:.2}x the 10-pass cost per pass)",
            t.as_secs_f64() * 1e6,
            per_pass / base
        );
    }
}

fn bench_execute(runs: usize) {
    let ctx = match GpuContext::new(&ContextOptions {
        validation: Validation::Off,
        ..ContextOptions::default()
    }) {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("no Vulkan device for the execution benchmark: {e}");
            std::process::exit(1);
        }
    };
    let (w, h) = (256, 256);
    let target = OffscreenTarget::new(&ctx, w, h).expect("target");
    let colour = [0.2, 0.4, 0.6, 1.0];
    let by_hand = || {
        ctx.submit_and_wait("by hand", |rec| {
            // SAFETY: the layouts the graph would track, by hand: undefined to attachment,
            // rendered, attachment to transfer source, then copied.
            unsafe {
                rec.transition(
                    &target.colour,
                    ImageState::Undefined,
                    ImageState::ColourAttachment,
                );
                rec.begin_rendering(&target.colour, ColourLoad::Clear(colour), None);
            }
            rec.end_rendering();
            unsafe {
                rec.transition(
                    &target.colour,
                    ImageState::ColourAttachment,
                    ImageState::TransferSrc,
                );
                target
                    .readback
                    .as_ref()
                    .expect("an owned target")
                    .record(rec, &target.colour);
            }
            Ok(())
        })
        .expect("submit");
    };
    let mut timed_cache = GraphCache::default().with_timing(true);
    let mut untimed_cache = GraphCache::default().with_timing(false);
    let by_graph = |cache: &mut GraphCache| {
        let mut graph = FrameGraph::new(w, h);
        let mut output = target.import_colour(&mut graph);
        graph
            .pass("clear", QueueType::Graphics)
            .clear(&mut output, Access::ColourAttachment, ClearValue::Colour(colour))
            .record(|_| Ok(()));
        target.add_readback_pass(&mut graph, output);
        graph.execute(&ctx, cache).expect("execute");
    };
    // Warm up both (pipeline-free, but the first submissions allocate).
    for _ in 0..20 {
        by_hand();
        by_graph(&mut timed_cache);
        by_graph(&mut untimed_cache);
    }
    let (mut hand, mut timed, mut untimed) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..runs {
        let t = Instant::now();
        by_hand();
        hand.push(t.elapsed());
        let t = Instant::now();
        by_graph(&mut untimed_cache);
        untimed.push(t.elapsed());
        let t = Instant::now();
        by_graph(&mut timed_cache);
        timed.push(t.elapsed());
    }
    let (hand, untimed, timed) = (median(hand), median(untimed), median(timed));
    println!(
        "per frame on `{}` ({w}x{h} clear + readback, record + submit + wait), median of {runs}:",
        ctx.device_info().name
    );
    println!(
        "  recorded by hand:        {:>8.1} us (baseline)",
        hand.as_secs_f64() * 1e6
    );
    for (name, t) in [
        ("cached graph, no timing", untimed),
        ("cached graph, timestamps", timed),
    ] {
        println!(
            "  {name:<24} {:>8.1} us ({:.2}x)",
            t.as_secs_f64() * 1e6,
            t.as_secs_f64() / hand.as_secs_f64()
        );
    }
}

fn main() {
    // `cargo bench` passes --bench; under `cargo test` this runs once, briefly, as a smoke test.
    let full = std::env::args().any(|a| a == "--bench");
    bench_compile(if full { 50 } else { 1 });
    bench_execute(if full { 300 } else { 5 });
}
