//! An oracle written apart: F3D (VTK's renderer, which shares no code with lightshow) rendered
//! the silhouettes of the animated, skinned, morphed and transformed sample models at several
//! times through fixed cameras (`scripts/make-reference-masks.sh`, F3D 4.0.0 on llvmpipe;
//! `tests/data/reference-masks/manifest.json` lists models, times and cameras). lightshow
//! renders the same models at the same times through the same cameras with a transparent
//! background, and its coverage must equal F3D's: a wrong skin matrix, morph weight,
//! interpolation or node transform moves the silhouette, whatever lightshow's own CPU twin says
//! (the twin is fed the same joint matrices and weights as the GPU, so it cannot see those).
//!
//! Tolerance: none inside or outside the shapes. Pixels on the silhouette's one-pixel border
//! (a pixel whose 3×3 neighbourhood in F3D's mask holds both covered and uncovered pixels) may
//! differ, because the two rasterizers round edge positions differently; at most 1% of the
//! covered pixels. Measured on lavapipe against F3D 4.0.0 on llvmpipe: 0 pixels differ, on the
//! border or off it, in every mask.

mod one_device;

use std::path::Path;

use glam::Vec3;
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::Camera;
use lightshow::scene::gltf::GltfModel;

struct Entry {
    model: String,
    mask: String,
    animation: Option<usize>,
    time: f32,
    camera: Camera,
}

fn manifest() -> (String, u32, u32, Vec<Entry>) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference-masks");
    let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let v3 = |v: &serde_json::Value| {
        let a: Vec<f32> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        Vec3::new(a[0], a[1], a[2])
    };
    let entries = json["entries"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            let (eye, target) = (v3(&e["eye"]), v3(&e["target"]));
            let distance = (eye - target).length();
            Entry {
                model: e["model"].as_str().unwrap().to_string(),
                mask: e["mask"].as_str().unwrap().to_string(),
                animation: e["animation"].as_u64().map(|a| a as usize),
                time: e["time"].as_f64().unwrap() as f32,
                camera: Camera {
                    eye,
                    target,
                    up: v3(&e["up"]),
                    fov_y: (e["fov_degrees"].as_f64().unwrap() as f32).to_radians(),
                    // F3D fits its clipping range to the scene; any range that holds the
                    // whole model gives the same silhouette.
                    near: distance / 100.0,
                    far: distance * 100.0,
                    orthographic: None,
                },
            }
        })
        .collect();
    let size = &json["size"];
    (
        json["renderer"].as_str().unwrap().to_string(),
        size[0].as_u64().unwrap() as u32,
        size[1].as_u64().unwrap() as u32,
        entries,
    )
}

/// Pixels where the masks differ: (inside or outside both shapes' borders, on F3D's border).
fn differences(reference: &image::GrayImage, actual: &[bool], width: u32, height: u32) -> (usize, usize) {
    let at = |x: i64, y: i64| {
        let (x, y) = (
            x.clamp(0, width as i64 - 1) as u32,
            y.clamp(0, height as i64 - 1) as u32,
        );
        reference.get_pixel(x, y).0[0] > 127
    };
    let (mut away, mut border) = (0, 0);
    for y in 0..height as i64 {
        for x in 0..width as i64 {
            let want = at(x, y);
            if actual[(y * width as i64 + x) as usize] == want {
                continue;
            }
            let on_border = (-1..=1).any(|dy| (-1..=1).any(|dx| at(x + dx, y + dy) != want));
            if on_border {
                border += 1;
            } else {
                away += 1;
            }
        }
    }
    (away, border)
}

#[test]
fn silhouettes_match_f3d_through_the_same_cameras() {
    let _one = one_device::one_at_a_time();
    let (renderer_name, width, height, entries) = manifest();
    assert!(
        entries.len() >= 40,
        "the manifest lists only {} masks",
        entries.len()
    );
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let artifacts = dir.join("target/reference-mask-artifacts");
    std::fs::create_dir_all(&artifacts).unwrap();
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for e in &entries {
        let model = GltfModel::load(&dir.join("tests/data/gltf").join(&e.model)).unwrap();
        let mut scene = model.pose(e.animation, e.time);
        scene.camera = e.camera;
        // As `lightshow render --transparent` does.
        scene.background = [0.0; 4];
        let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
        let plan = FramePlan::camera().at_time(e.time).with_transparency(true);
        let target = OffscreenTarget::new(&ctx, width, height).unwrap();
        let mut slot = renderer.new_slot(&ctx, target).unwrap();
        let (image, _) = renderer.render(&ctx, &scene, &plan, &mut slot).unwrap();
        drop((renderer, slot));
        let actual: Vec<bool> = image.pixels().map(|p| p.0[3] > 0).collect();
        let reference = image::open(dir.join("tests/data/reference-masks").join(&e.mask))
            .unwrap()
            .to_luma8();
        assert_eq!(reference.dimensions(), (width, height), "{}", e.mask);
        let covered = reference.pixels().filter(|p| p.0[0] > 127).count();
        assert!(
            covered > 200,
            "{}: F3D's mask covers only {covered} pixels",
            e.mask
        );
        let (away, border) = differences(&reference, &actual, width, height);
        report.push(format!(
            "{}: {covered} covered, {away} away from the border, {border} on it",
            e.mask
        ));
        if away > 0 || border * 100 > covered {
            let mask = image::GrayImage::from_fn(width, height, |x, y| {
                image::Luma([if actual[(y * width + x) as usize] { 255 } else { 0 }])
            });
            let path = artifacts.join(format!("lightshow_{}", e.mask));
            mask.save(&path).unwrap();
            failures.push(format!(
                "{}: {away} pixels differ away from the silhouette's border, {border} on it (of {covered}); lightshow's mask: {}",
                e.mask,
                path.display()
            ));
        }
    }
    drop(ctx);
    assert_eq!(canary.count(), 0, "validation: {:#?}", canary.messages());
    println!("against {renderer_name}:\n{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "against {renderer_name}:\n{}",
        failures.join("\n")
    );
}
