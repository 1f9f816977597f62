//! The performance table of issue 16 (`cargo bench --bench peers`): each row measured side by
//! side with its baseline in this one run, on this machine, as medians with min/max, printed
//! and written to `target/bench/peers.json`. No row asserts a time.
//!
//! - P1: the whole `lightshow render` process at 1920×1080 → PNG for three Khronos models,
//!   wall time and peak RSS, against F3D (`f3d --output`, under an Xvfb started once).
//! - P2: the showcase's steady 1080p frame against a minimal hand-written ash loop that
//!   submits the same commands (recorded once by lightshow into the loop's command buffer)
//!   on its own device: the graph's whole per-frame cost.
//! - P3: frame-graph compile of 10, 100 and 1,000 passes.
//! - P5: transient memory of the showcase graph (mirrors, fog, a post pass) with aliasing
//!   against without.
//! - P6: a 60-frame 1080p sequence to PNG against the steady frame.
//!
//! P4 (10,000 draws against wgpu) is a crate of its own, so that wgpu never becomes a
//! dependency of lightshow: `cargo run --release --manifest-path benches/draws/Cargo.toml`.

// The benchmark harness shared with the core crate's benches.
#[path = "../../../benches/harness/mod.rs"]
mod harness;

use std::path::{Path, PathBuf};

use harness::{Report, Row, Stats, Target, process_stats, run_process};
use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::graph::GraphCache;
use lightshow::render::{FramePlan, OffscreenTarget, PostEffect, SceneRenderer};

const MODELS: [&str; 3] = [
    "NormalTangentTest/glTF-Binary/NormalTangentTest.glb",
    "BoxTextured/glTF-Binary/BoxTextured.glb",
    "AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb",
];

fn lightshow_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_lightshow"))
}

/// An Xvfb server for F3D, stopped on drop.
struct Xvfb(std::process::Child, String);

impl Xvfb {
    fn start() -> Option<Self> {
        let display = format!(":{}", 90 + std::process::id() % 100);
        let child = std::process::Command::new("Xvfb")
            .args([
                display.as_str(),
                "-screen",
                "0",
                "1920x1080x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .ok()?;
        std::thread::sleep(std::time::Duration::from_millis(800));
        Some(Self(child, display))
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn p1(report: &mut Report, runs: usize, scratch: &Path) {
    let data = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("tests/data/gltf");
    let f3d = Path::new("/usr/bin/f3d");
    let xvfb = if f3d.exists() { Xvfb::start() } else { None };
    for model in MODELS {
        let path = data.join(model);
        let name = Path::new(model)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let out = scratch.join(format!("{name}.png"));
        let ours = process_stats(runs, || {
            run_process(
                &lightshow_bin(),
                &[
                    "render",
                    path.to_str().unwrap(),
                    "-o",
                    out.to_str().unwrap(),
                    "--width",
                    "1920",
                    "--height",
                    "1080",
                ],
                &[],
            )
        })
        .expect("lightshow renders the model");
        let theirs = xvfb.as_ref().and_then(|x| {
            let out = scratch.join(format!("{name}-f3d.png"));
            process_stats(runs, || {
                run_process(
                    f3d,
                    &[
                        "--output",
                        out.to_str().unwrap(),
                        "--resolution",
                        "1920,1080",
                        path.to_str().unwrap(),
                    ],
                    &[("DISPLAY", x.1.as_str())],
                )
            })
        });
        let (wall, rss) = ours;
        match theirs {
            Some((f_wall, f_rss)) => {
                report.add(
                    Row::new("P1", &format!("{name}: whole process wall, 1080p PNG"), "s", wall)
                        .against("F3D", f_wall)
                        .target(Target::RatioAtMost(0.25)),
                );
                report.add(
                    Row::new("P1", &format!("{name}: peak RSS"), "MiB", rss)
                        .against("F3D", f_rss)
                        .target(Target::RatioAtMost(0.25)),
                );
            }
            None => {
                report.add(
                    Row::new("P1", &format!("{name}: whole process wall, 1080p PNG"), "s", wall)
                        .note("F3D or Xvfb is not installed here (apt-get install f3d xvfb): no baseline"),
                );
                report.add(Row::new("P1", &format!("{name}: peak RSS"), "MiB", rss));
            }
        }
    }
}

fn p2(report: &mut Report, runs: usize, (width, height): (u32, u32)) {
    let raw = harness::replay::RawLoop::new(width, height);
    // SAFETY: the context, target and everything made with them are dropped at the end of
    // this function, before `raw`.
    let ctx = unsafe { raw.lightshow() };
    let scene = lightshow::showcase::default_scene();
    // Anisotropy 1, lightshow's default on lavapipe; both sides use the same pipelines anyway.
    let mut renderer = SceneRenderer::with_anisotropy(&ctx, &scene, 1.0).expect("upload");
    let own_target = OffscreenTarget::new(&ctx, width, height).expect("target");
    let mut own_slot = renderer.new_slot(&ctx, own_target).expect("slot");
    // lightshow's frame as `lightshow render` makes it: frame data, graph, recording,
    // submission, readback into an image.
    let mut ours = Vec::new();
    let graph = Stats::time(2, runs, || {
        let (image, _) = renderer
            .render(&ctx, &scene, &FramePlan::camera(), &mut own_slot)
            .expect("frame");
        ours = image.into_raw();
    });
    // The same frame recorded once into the loop's command buffer, then only submitted.
    // SAFETY: as for the context.
    let loop_target = unsafe { raw.target(&ctx) };
    let mut loop_slot = renderer.new_slot(&ctx, loop_target).expect("slot");
    raw.record(&ctx, &mut renderer, &scene, &mut loop_slot);
    let mut theirs = Vec::new();
    let replay = Stats::time(2, runs, || theirs = raw.submit());
    // The comparison holds only if both drew the same thing.
    let differing = ours
        .chunks_exact(4)
        .zip(theirs.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(
        differing, 0,
        "the loop's frame differs from lightshow's in {differing} pixels"
    );
    report.add(
        Row::new(
            "P2",
            &format!("showcase steady frame {width}x{height}, lightshow"),
            "s",
            graph,
        )
        .against("ash loop", replay)
        .target(Target::RatioAtMost(1.05))
        .note("the loop submits lightshow's recorded commands: its frame is identical, pixel for pixel"),
    );
    drop((loop_slot, own_slot, renderer, ctx));
}

fn p3(report: &mut Report, runs: usize) {
    let mut per_pass = Vec::new();
    for n in [10usize, 100, 1000] {
        // The graph is built once: only the compile is timed.
        let graph = harness::graphs::synthetic(n);
        let formats = harness::graphs::formats();
        let stats = Stats::time(2, runs, || {
            std::hint::black_box(graph.compile(&formats).expect("compiles"));
        });
        per_pass.push((n, stats.median() / n as f64));
        let row = Row::new("P3", &format!("frame-graph compile, {n} passes"), "s", stats);
        report.add(if n == 1000 {
            row.target(Target::AtMost(0.3e-3))
        } else {
            row
        });
    }
    let growth = per_pass[2].1 / per_pass[0].1;
    println!(
        "     per pass: {}; 1,000 passes cost {growth:.2}x per pass what 10 do (1.0 is linear)",
        per_pass
            .iter()
            .map(|(n, t)| format!("{n}: {:.2} us", t * 1e6))
            .collect::<Vec<_>>()
            .join(", ")
    );
}

fn p5(report: &mut Report, ctx: &GpuContext) {
    let scene = lightshow::showcase::default_scene();
    let mut renderer = SceneRenderer::with_anisotropy(ctx, &scene, 1.0).unwrap();
    let plan = FramePlan::camera().with_post(&[PostEffect::Grayscale]);
    let slot = |renderer: &SceneRenderer, cache| {
        let target = OffscreenTarget::new(ctx, 1920, 1080).unwrap();
        renderer.new_slot(ctx, target).unwrap().with_cache(cache)
    };
    // A first frame captures the environment (with transients of its own): both figures
    // below are of the steady frame after it.
    let mut first = slot(&renderer, GraphCache::default());
    renderer.render(ctx, &scene, &plan, &mut first).unwrap();
    let mut bytes = |aliasing: bool| {
        let mut slot = slot(&renderer, GraphCache::new(aliasing));
        let (_, frame) = renderer.render(ctx, &scene, &plan, &mut slot).unwrap();
        frame.transient_bytes_allocated as f64 / (1024.0 * 1024.0)
    };
    let aliased = bytes(true);
    let plain = bytes(false);
    report.add(
        Row::new(
            "P5",
            "showcase transients (mirrors, fog, post), aliasing on",
            "MiB",
            Stats::of(vec![aliased]),
        )
        .against("aliasing off", Stats::of(vec![plain]))
        .target(Target::RatioAtMost(0.6))
        .note("post effects rewrite the HDR image in place, so no two transients of this graph have disjoint lifetimes"),
    );
}

fn p6(report: &mut Report, scratch: &Path) {
    let steady = std::process::Command::new(lightshow_bin())
        .args([
            "render",
            "-o",
            scratch.join("steady.png").to_str().unwrap(),
            "--width",
            "1920",
            "--height",
            "1080",
            "--timings",
        ])
        .output()
        .expect("lightshow runs");
    let text = String::from_utf8_lossy(&steady.stderr);
    let steady_ms: f64 = text
        .lines()
        .find(|l| l.contains("steady frame"))
        .and_then(|l| l.split_whitespace().rev().nth(1))
        .and_then(|v| v.parse().ok())
        .expect("--timings prints the steady frame");
    let frames = scratch.join("seq");
    std::fs::create_dir_all(&frames).unwrap();
    let template = frames.join("{frame:04}.png");
    let run = run_process(
        &lightshow_bin(),
        &[
            "render",
            "-o",
            template.to_str().unwrap(),
            "--width",
            "1920",
            "--height",
            "1080",
            "--frames",
            "0..59",
        ],
        &[],
    );
    assert!(run.ok, "the sequence renders");
    report.add(
        Row::new(
            "P6",
            "60-frame 1080p sequence to PNG, per frame",
            "s",
            Stats::of(vec![run.wall / 60.0]),
        )
        .against("steady frame", Stats::of(vec![steady_ms / 1e3]))
        .target(Target::RatioAtMost(1.0 / 0.9))
        .note("throughput against the steady rate is 1 / ratio; the target is >= 0.9x"),
    );
}

fn main() {
    // `cargo bench` passes --bench; under `cargo test` this is a short smoke run. Row names
    // (`cargo bench --bench peers -- P2 P5`) run only those rows.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let full = args.iter().any(|a| a == "--bench");
    let chosen: Vec<&str> = args
        .iter()
        .map(String::as_str)
        .filter(|a| a.starts_with('P'))
        .collect();
    let wanted = |row: &str| chosen.is_empty() || chosen.contains(&row);
    let scratch = std::env::temp_dir().join(format!("lightshow-bench-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    println!("machine: {}", harness::machine());
    println!(
        "{:<4} {:<58} {:<34} {:<44} {:>8}",
        "row", "what", "median [min .. max]", "baseline", "ratio"
    );
    let mut report = Report::default();
    if full && wanted("P1") {
        p1(&mut report, 5, &scratch);
    }
    if wanted("P2") {
        p2(
            &mut report,
            if full { 5 } else { 1 },
            if full { (1920, 1080) } else { (160, 90) },
        );
    }
    if wanted("P3") {
        p3(&mut report, if full { 50 } else { 1 });
    }
    if wanted("P4") {
        println!(
            "P4   10,000 small draws against wgpu: cargo run --release --manifest-path benches/draws/Cargo.toml"
        );
    }
    if wanted("P5") {
        let ctx = GpuContext::new(&ContextOptions {
            validation: Validation::Off,
            ..ContextOptions::default()
        })
        .expect("a Vulkan device");
        p5(&mut report, &ctx);
    }
    if full && wanted("P6") {
        p6(&mut report, &scratch);
    }
    if full {
        report.write_json("peers");
    }
    let _ = std::fs::remove_dir_all(&scratch);
}
