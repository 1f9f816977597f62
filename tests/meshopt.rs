//! `EXT_meshopt_compression`: BoxTextured written by gltfpack with meshopt streams draws
//! exactly as its source, and with gltfpack's quantization too (octahedral normals,
//! quantized positions and texture coordinates) within what quantization moves; a stream
//! that does not decode is an error naming its buffer view, never a panic or a read past it.

mod one_device;

use std::path::{Path, PathBuf};

use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::gltf::{GltfError, GltfModel};

const SIZE: (u32, u32) = (160, 120);

fn data(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/BoxTextured")
        .join(file)
}

/// `model` framed from the front and drawn at SIZE.
fn draw(ctx: &GpuContext, mut model: GltfModel) -> image::RgbaImage {
    model.frame(SIZE.0 as f32 / SIZE.1 as f32, 0.0, 0.0);
    let scene = model.pose(None, 0.0);
    let mut renderer = SceneRenderer::with_anisotropy(ctx, &scene, 1.0).unwrap();
    let mut slot = renderer
        .new_slot(ctx, OffscreenTarget::new(ctx, SIZE.0, SIZE.1).unwrap())
        .unwrap();
    renderer
        .render(ctx, &scene, &FramePlan::camera(), &mut slot)
        .unwrap()
        .0
}

/// The model's one mesh's vertices as the bits of (position, normal), sorted.
fn vertices(model: &GltfModel) -> Vec<[u32; 6]> {
    let mut all: Vec<[u32; 6]> = model.scene.meshes[0]
        .vertices
        .iter()
        .map(|v| {
            let f = [v.position.to_array(), v.normal.to_array()].concat();
            std::array::from_fn(|k| f[k].to_bits())
        })
        .collect();
    all.sort();
    all
}

/// How many pixels differ by more than `codes` in any channel.
fn differing(a: &image::RgbaImage, b: &image::RgbaImage, codes: u8) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > codes))
        .count()
}

#[test]
fn meshopt_compressed_box_draws_as_its_source() {
    let _one_device = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    let source = GltfModel::load(&data("glTF-Binary/BoxTextured.glb")).unwrap();
    let lossless = GltfModel::load(&data("glTF-Meshopt/BoxTextured-meshopt.glb")).unwrap();
    let quantized = GltfModel::load(&data("glTF-Meshopt/BoxTextured-meshopt-quantized.glb")).unwrap();
    // The decoded positions and normals are the source's, bit for bit, without quantization
    // (gltfpack reorders vertices for the vertex cache, and moves texture coordinates by
    // whole repeats, which the REPEAT sampler cannot see: the pixels below check those).
    assert_eq!(vertices(&lossless), vertices(&source));
    // Octahedral 8-bit normals of a box's axis-aligned faces decode within 1/127 of an axis.
    for v in &quantized.scene.meshes[0].vertices {
        let n = v.normal.normalize().abs();
        assert!(
            n.max_element() > 1.0 - 1.0 / 127.0,
            "normal {} off its axis",
            v.normal
        );
    }
    let (reference, exact, near) = (draw(&ctx, source), draw(&ctx, lossless), draw(&ctx, quantized));
    assert!(
        reference
            .pixels()
            .any(|p| p.0[..3] != reference.get_pixel(0, 0).0[..3]),
        "the box is not drawn"
    );
    assert_eq!(
        differing(&reference, &exact, 0),
        0,
        "the lossless file draws differently"
    );
    // Quantized texture coordinates (12 bits, scaled back by a texture transform) move each
    // lookup by up to 1/4096 of the texture, a few hundredths of a texel here: only pixels on
    // the texture's sharp edges may change, and by less than an edge's full contrast.
    let moved = differing(&reference, &near, 2);
    let total = (SIZE.0 * SIZE.1) as usize;
    assert!(
        moved * 100 < total * 3,
        "{moved} of {total} pixels moved by over 2 codes"
    );
    drop(ctx);
    assert_eq!(canary.count(), 0, "validation: {:#?}", canary.messages());
}

#[test]
fn a_meshopt_stream_that_does_not_decode_is_an_error_naming_its_view() {
    let mut bytes = std::fs::read(data("glTF-Meshopt/BoxTextured-meshopt.glb")).unwrap();
    // The first attribute stream (buffer view 1) starts at byte 4336 of the binary chunk:
    // its header byte (0xA0 | version) and the data after it, overwritten.
    let json_length = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let chunk = 20 + json_length + 8;
    for b in &mut bytes[chunk + 4336..chunk + 4336 + 16] {
        *b = 0xFF;
    }
    let e = GltfModel::from_bytes(&bytes, None, "corrupt.glb").unwrap_err();
    assert!(matches!(e, GltfError::Invalid { .. }), "{e:?}");
    let message = e.to_string();
    assert!(
        message.contains("buffer view 1") && message.contains("does not decode"),
        "{message}"
    );
}
