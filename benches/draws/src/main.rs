//! P4: submitting 10,000 small draws per frame, lightshow against wgpu, side by side in one
//! process on the same Vulkan device (lavapipe on CI machines).
//!
//! Both draw the same frame: a 100 × 100 grid of quads (two triangles each, a few pixels on
//! screen) seen from above through the same orthographic camera, each quad with its own
//! model matrix from a storage buffer written every frame, depth-tested into a 512 × 512
//! target, then read back to host memory. wgpu makes one draw per quad; lightshow one
//! instanced draw per mesh and material (its draw list names each instance's object, so the
//! alternating materials of the second row sort into two draws). lightshow draws them through its frame graph as a
//! scene of 10,000 unlit objects (its HDR target, output pass and readback); wgpu through one
//! render pass into an RGBA8 target and a copy to a mapped buffer, one `draw_indexed` per quad
//! with the quad's index as its instance. A frame is timed from the first CPU work to pixels
//! in host memory; throughput is frames per second, so the ratio is wgpu's frame time over
//! lightshow's (≥ 1: lightshow at least as fast).
//!
//! ```text
//! cargo run --release --manifest-path benches/draws/Cargo.toml [-- --quick]
//! ```
//!
//! It lives in a crate of its own so that wgpu never becomes a dependency of lightshow.

#[path = "../../harness/mod.rs"]
mod harness;
mod wgpu_side;

use glam::{Mat4, Vec3, Vec4};
use harness::{Report, Row, Stats, Target};
use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::graph::GraphCache;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Camera, Material, Mesh, Object, Scene, ShadingModel};

/// The target's side in pixels.
pub const SIDE: u32 = 512;
/// Quads per row and column.
pub const GRID: u32 = 100;
/// One quad's side in world units (the grid spans 2 × 2).
pub const QUAD: f32 = 0.012;

/// The camera both sides use: above the grid, looking down, orthographic over [-1, 1]².
pub fn camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 5.0, 0.0),
        target: Vec3::ZERO,
        up: Vec3::NEG_Z,
        fov_y: 1.0,
        near: 0.1,
        far: 10.0,
        orthographic: Some(1.0),
    }
}

/// Quad `i`'s model matrix: its place in the grid.
pub fn model(i: u32) -> Mat4 {
    let step = 2.0 / GRID as f32;
    let (x, z) = (i % GRID, i / GRID);
    let centre = |k: u32| -1.0 + step * (k as f32 + 0.5);
    Mat4::from_translation(Vec3::new(centre(x), 0.0, centre(z)))
}

/// The colour of every quad (linear; the background is black).
pub const COLOUR: Vec4 = Vec4::new(0.8, 0.3, 0.1, 1.0);

/// The grid as a lightshow scene: quad `i` has material `i % materials`, all of one colour.
fn grid_scene(count: u32, materials: u32) -> Scene {
    let material = Material {
        shading: ShadingModel::Unlit,
        fogged: false,
        ..Material::coloured(COLOUR)
    };
    Scene {
        meshes: vec![Mesh::plane(QUAD, 1.0)],
        materials: vec![material; materials as usize],
        objects: (0..count)
            .map(|i| Object {
                mesh: 0,
                material: (i % materials) as usize,
                transform: model(i),
            })
            .collect(),
        ..Scene::with_camera(camera())
    }
}

/// Pixels brighter than the background: how much of the grid a frame shows.
pub fn lit_pixels(rgba: &[u8]) -> usize {
    rgba.chunks_exact(4).filter(|p| p[0] > 16).count()
}

/// One comparison: the grid with `materials` alternating materials, each side's frame timed.
fn compare(report: &mut Report, materials: u32, (warmup, runs): (usize, usize), dir: &std::path::Path) {
    let count = GRID * GRID;
    // lightshow: the frame graph, a scene of `count` objects.
    let ctx = GpuContext::new(&ContextOptions {
        validation: Validation::Off,
        ..ContextOptions::default()
    })
    .expect("a Vulkan device for lightshow");
    let device = ctx.device_info().name.clone();
    let scene = grid_scene(count, materials);
    let target = OffscreenTarget::new(&ctx, SIDE, SIDE).expect("target");
    let mut renderer = SceneRenderer::with_anisotropy(&ctx, &scene, 1.0).expect("upload");
    let mut slot = renderer.new_slot(&ctx, target).expect("slot");
    let plan = FramePlan::camera();
    let mut lightshow_pixels = Vec::new();
    let lightshow = Stats::time(warmup, runs, || {
        let (image, _) = renderer
            .render(&ctx, &scene, &plan, &mut slot)
            .expect("lightshow frame");
        lightshow_pixels = image.into_raw();
    });
    drop((slot, renderer, ctx));

    // wgpu: the same grid through one render pass.
    let mut peer = wgpu_side::Peer::new(count, materials);
    let adapter = peer.adapter_name();
    let mut wgpu_pixels = Vec::new();
    let wgpu = Stats::time(warmup, runs, || {
        wgpu_pixels = peer.frame();
    });

    let (ours, theirs) = (lit_pixels(&lightshow_pixels), lit_pixels(&wgpu_pixels));
    let expected = (count as f64 * f64::from(QUAD / 2.0 * SIDE as f32 / 2.0).powi(2) * 4.0) as usize;
    for (name, pixels) in [("lightshow", &lightshow_pixels), ("wgpu", &wgpu_pixels)] {
        let png = dir.join(format!("draws-{materials}-{name}.png"));
        image::RgbaImage::from_raw(SIDE, SIDE, pixels.clone())
            .expect("a whole frame")
            .save(&png)
            .expect("writing the frame");
    }
    // Both must have drawn the grid, or the timing compares different work.
    let agree = ours.abs_diff(theirs) * 20 <= theirs && ours * 2 >= expected;
    assert!(
        agree,
        "the two frames differ in what they drew ({ours} and {theirs} lit pixels, about {expected} expected): see {}",
        dir.display()
    );
    // Throughput: frames per second, so the ratio is the baseline's frame time over ours.
    let per_second = |s: &Stats| Stats::of(s.samples.iter().map(|t| 1.0 / t).collect());
    let what = if materials == 1 {
        format!("{count} quads/frame, one material, frames/s")
    } else {
        format!("{count} quads/frame, {materials} materials alternating, frames/s")
    };
    let how = if materials == 1 {
        "lightshow draws the objects of one mesh and material as one instanced draw; wgpu makes one draw per quad"
    } else {
        "lightshow sorts the draws by material and makes one instanced draw per material; wgpu makes one draw per quad, binding its material's group before each"
    };
    report.add(
        Row::new("P4", &what, "fps", per_second(&lightshow))
            .against("wgpu 30", per_second(&wgpu))
            .target(Target::RatioAtLeast(1.0))
            .note(format!(
                "lightshow on {device}, wgpu on {adapter}, {SIDE}x{SIDE}; frame: lightshow {:.1} ms, wgpu {:.1} ms (medians of {runs}); {ours} and {theirs} lit pixels; {how}",
                lightshow.median() * 1e3,
                wgpu.median() * 1e3
            )),
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { (1, 3) } else { (3, 15) };
    println!("{} on {}", harness::machine(), harness::date());
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench");
    std::fs::create_dir_all(&dir).expect("bench output folder");
    let mut report = Report::default();
    compare(&mut report, 1, runs, &dir);
    compare(&mut report, 2, runs, &dir);
    report.write_json("draws");
}
