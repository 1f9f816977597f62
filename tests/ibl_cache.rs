//! The image-based lighting cache: a glTF model (PBR under the default sky) renders the same
//! whether its irradiance, prefiltered and BRDF images were made by their compute passes or
//! read from the cache file; a missing file is made, and a garbage, truncated, corrupt or
//! foreign one is ignored (a warning, never an error) and replaced, so the next run reads it.

use std::path::{Path, PathBuf};

use glam::Vec3;
use image::RgbaImage;
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::gltf::GltfModel;
use lightshow::scene::{Environment, EnvironmentSource, preetham_sky};

const SIZE: u32 = 96;

/// Renders BoxTextured with caches in `dir` under the default sky, or under another sun
/// (`other_sky`): the image, and whether its image-based lighting came from the cache.
fn render_under(dir: &Path, other_sky: bool) -> (RgbaImage, bool) {
    let ctx = GpuContext::new(&ContextOptions {
        pipeline_cache_dir: Some(dir.to_path_buf()),
        ..ContextOptions::validated()
    })
    .expect("a context, whatever the cache files hold");
    let canary = ctx.canary();
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb");
    let mut model = GltfModel::load(&file).expect("BoxTextured imports");
    model.frame(1.0, 0.6, 0.3);
    let mut scene = model.pose(None, 0.0);
    // Shiny metal: the box then reads the prefiltered cube's sharper levels (1 and 2) as well
    // as the irradiance and the BRDF table; at its own roughness 1 it would read level 4 only.
    for material in &mut scene.materials {
        material.metallic = 0.9;
        material.roughness = 0.3;
    }
    if other_sky {
        // The same sizes, other texels: only the cube's contents tell the two apart.
        let Some(Environment {
            source: EnvironmentSource::Equirect(sky),
            ..
        }) = scene.environment
        else {
            panic!("a glTF model is lit by the default sky");
        };
        scene.textures[sky] = preetham_sky(256, Vec3::new(-0.5, 0.5, 0.2), 3.0, 0.5, 0.3);
    }
    let target = OffscreenTarget::new(&ctx, SIZE, SIZE).unwrap();
    let mut renderer = SceneRenderer::new(&ctx, &scene).expect("a bad cache file is never fatal");
    let cached = renderer.scene_gpu().environment().image_based_lighting_cached();
    let mut slot = renderer.new_slot(&ctx, target).unwrap();
    let (image, _) = renderer
        .render(&ctx, &scene, &FramePlan::camera(), &mut slot)
        .unwrap();
    drop((renderer, slot));
    drop(ctx);
    assert_eq!(canary.count(), 0, "{:#?}", canary.messages());
    (image, cached)
}

fn render(dir: &Path) -> (RgbaImage, bool) {
    render_under(dir, false)
}

fn ibl_files(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("ibl-"))
        })
        .collect()
}

#[test]
fn image_based_lighting_is_cached_and_bad_files_replaced() {
    let dir = std::env::temp_dir().join(format!("lightshow-ibl-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (made, cached) = render(&dir);
    assert!(!cached, "an empty cache cannot hold the images");
    let files = ibl_files(&dir);
    assert_eq!(files.len(), 1, "one cache file: {files:?}");
    let path = files[0].clone();
    let good = std::fs::read(&path).unwrap();
    assert!(good.len() > 100_000, "{} bytes: the three images", good.len());
    let (read, cached) = render(&dir);
    assert!(cached, "the second run reads the cache");
    assert_eq!(read, made, "images from the cache render exactly as made ones");

    let mut flipped = good.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x5a;
    let mut foreign = good.clone();
    foreign[8] ^= 0xff; // another key: another environment, device or shader
    let bad: [(&str, Vec<u8>); 4] = [
        ("garbage", b"not an image-based lighting cache".to_vec()),
        ("truncated", good[..good.len() / 2].to_vec()),
        ("corrupt", flipped),
        ("foreign", foreign),
    ];
    for (what, bytes) in bad {
        std::fs::write(&path, &bytes).unwrap();
        let (image, cached) = render(&dir);
        assert!(!cached, "a {what} file was used");
        assert_eq!(image, made, "after a {what} file");
        assert_eq!(
            std::fs::read(&path).unwrap(),
            good,
            "a {what} file is replaced by a good one"
        );
        let (_, cached) = render(&dir);
        assert!(
            cached,
            "after a {what} file the next run reads the rewritten cache"
        );
    }
    // Another sky is another cube, so another file, never this one.
    let (other, cached) = render_under(&dir, true);
    assert!(!cached, "another sky's images came from the cache");
    assert_ne!(other, made, "the other sky lights the box differently");
    assert_eq!(ibl_files(&dir).len(), 2, "a file per environment");
    assert!(
        render_under(&dir, true).1,
        "the other sky's file is read next time"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        left.len(),
        3,
        "the pipeline cache and two IBL caches, no temporaries: {left:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
