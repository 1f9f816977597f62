//! What lights cost: a grid of 144 Phong spheres lit by 1, 8, 64 and 256 point lights in a
//! ring above them, the steady frame at 1920×1080 in one process (run with `cargo bench
//! --bench lights`), as ratios against the frame with one light. Under `cargo test` it runs
//! once, small, as a smoke test.

use std::time::{Duration, Instant};

use glam::{Mat4, Vec3, Vec4};
use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::graph::GraphCache;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Attenuation, Camera, Light, LightKind, Material, Mesh, Object, Scene, ShadingModel};

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

/// 144 spheres on a 12 × 12 grid, seen from above and in front, with `count` white point
/// lights on a circle of radius 6 at height 2 (their sum as bright for any count).
fn spheres_lit_by(count: usize) -> Scene {
    let camera = Camera {
        eye: Vec3::new(0.0, 9.0, 14.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y: 45f32.to_radians(),
        near: 0.1,
        far: 100.0,
        orthographic: None,
    };
    let plastic = Material {
        name: "plastic".into(),
        shading: ShadingModel::Phong,
        specular: Vec3::splat(0.5),
        shininess: 32.0,
        ..Material::coloured(Vec4::new(0.8, 0.5, 0.3, 1.0))
    };
    let objects = (0..144)
        .map(|i| Object {
            mesh: 0,
            material: 0,
            transform: Mat4::from_scale_rotation_translation(
                Vec3::splat(0.35),
                glam::Quat::IDENTITY,
                Vec3::new((i % 12) as f32 - 5.5, 0.35, (i / 12) as f32 - 5.5) * Vec3::new(0.9, 1.0, 0.9),
            ),
        })
        .collect();
    let lights = (0..count)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / count as f32;
            Light {
                name: format!("point {k}"),
                colour: Vec3::splat(1.5 / count as f32),
                kind: LightKind::Point {
                    position: Vec3::new(6.0 * a.cos(), 2.0, 6.0 * a.sin()),
                    attenuation: Attenuation {
                        constant: 1.0,
                        linear: 0.1,
                        quadratic: 0.02,
                    },
                },
                range: None,
            }
        })
        .collect();
    Scene {
        meshes: vec![Mesh::sphere(1.0, 32, 16)],
        materials: vec![plastic],
        objects,
        lights,
        ..Scene::with_camera(camera)
    }
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let ((width, height), runs) = if full { ((1920, 1080), 3) } else { ((160, 90), 1) };
    let ctx = GpuContext::new(&ContextOptions {
        validation: Validation::Off,
        ..ContextOptions::default()
    })
    .expect("a Vulkan device");
    let target = OffscreenTarget::new(&ctx, width, height).expect("target");
    // Lights are frame data: one upload draws every count.
    let mut renderer = SceneRenderer::new(&ctx, &spheres_lit_by(1)).expect("upload");
    let mut slot = renderer.new_slot(&ctx, target).expect("slot");
    println!(
        "144 Phong spheres at {width}x{height} on {}, steady frame (median of {runs})",
        ctx.device_info().name
    );
    let mut baseline = None;
    for count in [1, 8, 64, 256] {
        let scene = spheres_lit_by(count);
        // A fresh cache per case, as a new caller's first frames would have.
        slot = slot.with_cache(GraphCache::default());
        let plan = FramePlan::camera();
        // Warm up: pipelines, transients, the compiled graph.
        renderer.render(&ctx, &scene, &plan, &mut slot).expect("frame");
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let t = Instant::now();
                renderer.render(&ctx, &scene, &plan, &mut slot).expect("frame");
                t.elapsed()
            })
            .collect();
        let frame = median(times);
        let base = *baseline.get_or_insert(frame);
        println!(
            "  {count:>3} point lights {:>9.1} ms  {:>6.2}x",
            frame.as_secs_f64() * 1e3,
            frame.as_secs_f64() / base.as_secs_f64(),
        );
    }
}
