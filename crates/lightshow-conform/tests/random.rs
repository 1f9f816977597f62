//! Randomized differential cases on the real device, validation required: a batch of each
//! area agrees with the oracle, and every disagreement a random run found and that was
//! resolved (in lightshow or in the oracle) stays resolved. Each file under
//! `tests/data/random/` is the shrunk reproducer `lightshow conform --random` wrote.

use std::path::Path;

use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow_conform::random::{Area, RandomRig, RandomRun, Reproducer};

fn context() -> GpuContext {
    GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device with validation (lavapipe in CI)")
}

#[test]
fn a_batch_of_every_area_agrees_with_the_oracle() {
    let ctx = context();
    let dir = tempfile::tempdir().expect("a temporary directory");
    let run = RandomRun {
        seed: 20261222,
        count: 210,
        areas: Area::ALL.to_vec(),
        max_reported: 3,
        max_shrink_steps: 100,
    };
    let summary =
        lightshow_conform::random::run(&ctx, &run, dir.path(), |_, _| {}).expect("the run finishes");
    for area in Area::ALL {
        assert_eq!(summary.ran.get(&area), Some(&30), "{area:?}");
    }
    assert!(
        summary.reproducers.is_empty(),
        "disagreements: {:#?}",
        summary.reproducers
    );
    assert_eq!(ctx.canary().count(), 0, "{:?}", ctx.canary().messages());
}

#[test]
fn disagreements_found_by_random_runs_stay_resolved() {
    let ctx = context();
    let mut rig = RandomRig::new(&ctx);
    let folder = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/random"));
    let mut files: Vec<_> = std::fs::read_dir(folder)
        .expect("the reproducers")
        .map(|e| e.expect("an entry").path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 16);
    let mut problems = Vec::new();
    for file in &files {
        let reproducer = Reproducer::read(file).expect("a reproducer");
        if let Some(problem) = rig.judge(&reproducer.case).problem {
            problems.push(format!("{}: {problem}", file.display()));
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

/// Vulkan's one rule for a pixel centre exactly on an edge two triangles share: exactly one
/// of them covers it. Drawn alone, each triangle leaves a gap at the centres the other takes:
/// the two sets of gaps together are every such centre, once.
#[test]
fn a_shared_edge_through_pixel_centres_is_covered_exactly_once() {
    use glam::Vec3;
    use lightshow::reference::raster::{FlatTriangle, shared_edge_ties};
    use lightshow::render::OffscreenTarget;
    use lightshow_conform::renderers::FlatRenderer;

    let ctx = context();
    let (clear, a, b) = ([16, 16, 32, 255], [200, 0, 0, 255], [0, 0, 200, 255]);
    let tri = |p: [(f32, f32); 3], colour| FlatTriangle {
        positions: p.map(|(x, y)| Vec3::new(x, y, 0.5)),
        colour,
    };
    // Diagonals of both slopes, so each orientation of a shared edge is met.
    for quad in [
        [
            tri([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0)], a),
            tri([(1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)], b),
        ],
        [
            tri([(1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)], a),
            tri([(-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)], b),
        ],
    ] {
        let bits = ctx.capabilities().sub_pixel_precision_bits;
        let ties = shared_edge_ties(16, 16, &quad, bits);
        assert_eq!(ties.len(), 16);
        let target = OffscreenTarget::new(&ctx, 16, 16).unwrap();
        let renderer = FlatRenderer::new(&ctx).unwrap();
        let gaps = |triangles: &[FlatTriangle]| {
            let image = renderer.render(&ctx, &target, clear, triangles, false).unwrap();
            ties.iter()
                .filter(|t| image.get_pixel(t.x, t.y).0 == clear)
                .map(|t| (t.x, t.y))
                .collect::<Vec<_>>()
        };
        let (without_second, without_first, both) = (gaps(&quad[..1]), gaps(&quad[1..]), gaps(&quad));
        assert!(both.is_empty(), "gaps on the shared edge: {both:?}");
        let mut each: Vec<_> = without_second.iter().chain(&without_first).copied().collect();
        each.sort();
        let mut all: Vec<_> = ties.iter().map(|t| (t.x, t.y)).collect();
        all.sort();
        assert_eq!(
            each, all,
            "each centre on the edge covered by exactly one triangle"
        );
    }
    assert_eq!(ctx.canary().count(), 0, "{:?}", ctx.canary().messages());
}
