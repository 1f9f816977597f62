//! `examples/custom_feature.rs`, a vignette added to a glTF frame through `FrameFeature`, is
//! checked against its CPU twin: the HDR image it leaves is the frame's without it scaled by
//! `Vignette::factor` (stored as RGBA16F), and the 8-bit image is that through the output
//! transform; validation (synchronization included) stays silent.

mod one_device;

#[allow(dead_code)] // its `main` is the example's
#[path = "../examples/custom_feature.rs"]
mod custom_feature;

use std::path::Path;
use std::sync::Arc;

use custom_feature::{Vignette, model_scene, render};
use glam::Vec4;
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::reference::tonemap::{display, stored_in_hdr};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};

const SIZE: (u32, u32) = (160, 120);

#[test]
fn the_custom_feature_example_darkens_the_frame_as_its_twin_says() {
    let _one_device = one_device::one_at_a_time();
    let model =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb");
    let scene = model_scene(&model, SIZE.0, SIZE.1).unwrap();
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    let vignette = Arc::new(Vignette::new(&ctx, 0.8, 0.3, 1.0).unwrap());
    let (_, plain) = render(&ctx, &scene, &FramePlan::camera(), SIZE).unwrap();
    let plan = FramePlan::camera().with_feature(vignette.clone());
    let (image, hdr) = render(&ctx, &scene, &plan, SIZE).unwrap();

    let (mut hdr_off, mut codes_off, mut darkened) = (0.0f32, 0i32, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let i = (y * SIZE.0 + x) as usize;
            let factor = vignette.factor(x, y, SIZE.0, SIZE.1);
            let before = Vec4::from(plain[i]);
            // The shader scales in f32 what it loads from the RGBA16F image, and stores the
            // product rounded to half precision again.
            let expected = stored_in_hdr((before.truncate() * factor).extend(before.w));
            let got = Vec4::from(hdr[i]);
            // One half-precision step of the larger value: the GPU's f32 factor may differ
            // from the twin's in its last bits, and the product round to the neighbouring half.
            let step = expected.abs().max_element().max(1e-4) * 2f32.powi(-10);
            hdr_off = hdr_off.max(((got - expected).abs() / step).max_element());
            // The 8-bit image: that HDR value through the output transform.
            let want = display(scene.tonemap, expected);
            let have = image.get_pixel(x, y).0;
            let off = (0..3)
                .map(|c| (i32::from(want[c]) - i32::from(have[c])).abs())
                .max()
                .unwrap();
            codes_off = codes_off.max(off);
            if factor < 0.9 && before.truncate().max_element() > 0.05 {
                darkened += 1;
            }
        }
    }
    assert!(
        hdr_off <= 1.0,
        "HDR pixels {hdr_off} half-precision steps from the twin"
    );
    // 1 code: the output pass's f32 tone mapping and sRGB encoding against the twin's.
    assert!(codes_off <= 1, "8-bit pixels {codes_off} codes from the twin");
    // Not a rubber stamp: the corners hold lit pixels the vignette darkens by over 10%.
    assert!(darkened > 500, "only {darkened} lit pixels darkened by over 10%");
    // The centre is untouched.
    let centre = ((SIZE.1 / 2) * SIZE.0 + SIZE.0 / 2) as usize;
    assert_eq!(hdr[centre], plain[centre], "the centre changed");

    // The slot keeps a plan's features alive while its frame runs: a plan holding the only
    // reference to its vignette may go before the frame finishes.
    let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    let target = OffscreenTarget::with_hdr_readback(&ctx, SIZE.0, SIZE.1).unwrap();
    let mut slot = renderer.new_slot(&ctx, target).unwrap();
    let own = FramePlan::camera().with_feature(Arc::new(Vignette::new(&ctx, 0.8, 0.3, 1.0).unwrap()));
    let frame = renderer.submit(&ctx, &scene, &own, &mut slot).unwrap();
    drop(own);
    let (again, _) = frame.wait_rgba8().unwrap();
    assert!(again == image, "the frame whose plan went first differs");

    drop((vignette, plan, slot, renderer));
    drop(ctx);
    assert_eq!(canary.count(), 0, "validation: {:#?}", canary.messages());
}
