//! Frames in flight give the frames of one-at-a-time rendering, pixel for pixel, with
//! synchronization validation silent: the showcase (an environment captured on the first
//! frame, recursive mirrors, drifting fog) and a skinned, animated glTF model (joint
//! matrices written per frame), over several frames at different times.

mod one_device;

use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, FramesInFlight, OffscreenTarget, SceneRenderer};
use lightshow::scene::Scene;

const WIDTH: u32 = 96;
const HEIGHT: u32 = 64;

/// Each frame's image rendered one at a time, then with `in_flight` frames in flight.
fn both_ways(
    scene_at: &dyn Fn(f32) -> Scene,
    frames: usize,
    in_flight: usize,
) -> (Vec<image::RgbaImage>, Vec<image::RgbaImage>) {
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let times: Vec<f32> = (0..frames).map(|k| 0.4 * k as f32).collect();
    let plan = |t: f32| FramePlan::camera().at_time(t);

    let mut one = SceneRenderer::new(&ctx, &scene_at(0.0)).unwrap();
    let target = OffscreenTarget::new(&ctx, WIDTH, HEIGHT).unwrap();
    let mut slot = one.new_slot(&ctx, target).unwrap();
    let sequential: Vec<_> = times
        .iter()
        .map(|&t| one.render(&ctx, &scene_at(t), &plan(t), &mut slot).unwrap().0)
        .collect();

    let mut renderer = SceneRenderer::new(&ctx, &scene_at(0.0)).unwrap();
    let mut ring = FramesInFlight::new(&ctx, &renderer, in_flight, WIDTH, HEIGHT, false).unwrap();
    assert_eq!(ring.count(), in_flight);
    let mut done = Vec::new();
    for (k, &t) in times.iter().enumerate() {
        let earlier = ring
            .submit(&ctx, &mut renderer, &scene_at(t), &plan(t), k as u64)
            .unwrap();
        if k < in_flight {
            assert!(
                earlier.is_none(),
                "frame {k}: a slot was busy before the ring filled"
            );
        }
        done.extend(earlier);
    }
    done.extend(ring.finish().unwrap());
    let tags: Vec<u64> = done.iter().map(|f| f.tag).collect();
    assert_eq!(
        tags,
        (0..frames as u64).collect::<Vec<_>>(),
        "frames come back in order"
    );
    let canary = ctx.canary();
    let in_flight_images = done.into_iter().map(|f| f.image).collect();
    drop((ring, renderer, one, slot));
    drop(ctx);
    assert_eq!(
        canary.count(),
        0,
        "validation reported {} message(s)",
        canary.count()
    );
    (sequential, in_flight_images)
}

fn assert_same(name: &str, sequential: &[image::RgbaImage], in_flight: &[image::RgbaImage]) {
    for (k, (a, b)) in sequential.iter().zip(in_flight).enumerate() {
        let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        assert_eq!(differing, 0, "{name} frame {k}: {differing} pixels differ");
    }
    assert!(
        sequential.windows(2).any(|w| w[0] != w[1]),
        "{name}: the frames do not change with time"
    );
}

#[test]
fn in_flight_showcase_frames_match_one_at_a_time() {
    let _one_device = one_device::one_at_a_time();
    let scene_at = |_t: f32| lightshow::showcase::default_scene();
    let (a, b) = both_ways(&scene_at, 5, 2);
    assert_same("showcase", &a, &b);
}

#[test]
fn in_flight_animated_skin_frames_match_one_at_a_time() {
    let _one_device = one_device::one_at_a_time();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/RiggedSimple/glTF-Binary/RiggedSimple.glb");
    let mut model = lightshow::scene::gltf::GltfModel::load(&path).unwrap();
    model.frame(WIDTH as f32 / HEIGHT as f32, 30.0, 10.0);
    let scene_at = |t: f32| model.pose(Some(0), t);
    let (a, b) = both_ways(&scene_at, 5, 3);
    assert_same("RiggedSimple", &a, &b);
}

/// Two frames submitted into two slots of one renderer, both on the GPU before either is
/// waited for, are the frames `render` draws one at a time, with validation silent.
#[test]
fn frames_submitted_into_two_slots_match_renders() {
    let _one_device = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    let scene = lightshow::showcase::default_scene();
    let plan = |t: f32| FramePlan::camera().at_time(t);
    let target = || OffscreenTarget::new(&ctx, WIDTH, HEIGHT).unwrap();

    let mut one = SceneRenderer::new(&ctx, &scene).unwrap();
    let mut slot = one.new_slot(&ctx, target()).unwrap();
    let rendered: Vec<_> = [0.0, 1.5]
        .iter()
        .map(|&t| one.render(&ctx, &scene, &plan(t), &mut slot).unwrap().0)
        .collect();
    assert!(
        rendered[0] != rendered[1],
        "the fog does not drift between the frames"
    );

    let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    let (mut a, mut b) = (
        renderer.new_slot(&ctx, target()).unwrap(),
        renderer.new_slot(&ctx, target()).unwrap(),
    );
    let first = renderer.submit(&ctx, &scene, &plan(0.0), &mut a).unwrap();
    let second = renderer.submit(&ctx, &scene, &plan(1.5), &mut b).unwrap();
    let submitted = [first.wait_rgba8().unwrap().0, second.wait_rgba8().unwrap().0];
    assert_same("two slots", &rendered, &submitted);
    // Each slot's target keeps its frame after the wait.
    assert!(a.target().rgba8() == rendered[0] && b.target().rgba8() == rendered[1]);
    drop((a, b, renderer, slot, one));
    drop(ctx);
    assert_eq!(canary.count(), 0, "{:#?}", canary.messages());
}
