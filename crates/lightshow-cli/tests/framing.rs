//! The default framing holds the model as posed, not as it rests: for one image at `--time`,
//! the pose at that time; for a sequence, every frame's pose, with one camera for all. No
//! drawn pixel may touch the image's border.

mod bin_support;

use std::path::{Path, PathBuf};

use bin_support::{lightshow, scratch, stderr};

fn model(dir: &str, file: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf")
        .join(dir)
        .join(file)
}

/// Drawn pixels (alpha > 0) on the image's outermost rows and columns.
fn on_border(image: &image::RgbaImage) -> usize {
    let (w, h) = image.dimensions();
    image
        .enumerate_pixels()
        .filter(|(x, y, p)| (*x == 0 || *y == 0 || *x == w - 1 || *y == h - 1) && p.0[3] > 0)
        .count()
}

fn render(model: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "render",
        model.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--transparent",
        "--width",
        "96",
        "--height",
        "72",
    ];
    args.extend_from_slice(extra);
    let output = lightshow(&args, &[]);
    assert!(output.status.success(), "{args:?}: {}", stderr(&output));
}

#[test]
fn posed_models_are_never_cropped() {
    let dir = scratch("framing");
    let models = [
        ("RiggedSimple", "glTF-Binary/RiggedSimple.glb"),
        ("SimpleSkin", "glTF-Embedded/SimpleSkin.gltf"),
        ("AnimatedMorphCube", "glTF-Binary/AnimatedMorphCube.glb"),
        ("BoxAnimated", "glTF-Binary/BoxAnimated.glb"),
        ("SimpleMorph", "glTF-Embedded/SimpleMorph.gltf"),
    ];
    for (name, file) in models {
        let path = model(name, file);
        // Single images at several times.
        for time in ["0", "0.6", "1.3", "2.1"] {
            let out = dir.join(format!("{name}-{time}.png"));
            render(&path, &out, &["--time", time]);
            let image = image::open(&out).unwrap().to_rgba8();
            let drawn = image.pixels().filter(|p| p.0[3] > 0).count();
            assert!(drawn > 50, "{name} at {time}: only {drawn} pixels drawn");
            assert_eq!(on_border(&image), 0, "{name} at {time}: cropped by the border");
        }
        // A sequence: every frame inside, and framed alike.
        let out = dir.join(format!("{name}-seq-{{frame:02}}.png"));
        render(&path, &out, &["--frames", "0..6", "--fps", "2"]);
        for frame in 0..6 {
            let image = image::open(dir.join(format!("{name}-seq-{frame:02}.png")))
                .unwrap()
                .to_rgba8();
            assert_eq!(
                on_border(&image),
                0,
                "{name} frame {frame}: cropped by the border"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
