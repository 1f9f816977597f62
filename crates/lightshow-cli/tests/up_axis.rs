//! `--up +Z` against its meaning, with no lightshow code in the oracle: a +Z-up file is a
//! +Y-up file turned 90° about X, so the turned file rendered with `--up +Z` must look like
//! the original rendered as it is, framing, orbits, turntables, headlight and sky included.

mod bin_support;
// GLB reading and writing, shared with the core crate's glTF tests.
#[path = "../../../tests/glb/mod.rs"]
mod glb;

use std::path::{Path, PathBuf};

use bin_support::{lightshow, scratch, stderr};
use glb::{glb, glb_chunks};

fn model(name: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf")
        .join(name)
        .join("glTF-Binary")
        .join(format!("{name}.glb"))
}

/// `name` made +Z up: its scene's roots under a new root node turned +90° about X, which
/// takes +Y to +Z.
fn z_up_copy(name: &str, dir: &Path) -> PathBuf {
    let (mut json, bin) = glb_chunks(&std::fs::read(model(name)).unwrap());
    let scene = json["scene"].as_u64().unwrap_or(0) as usize;
    let root = json["nodes"].as_array().unwrap().len();
    let roots = json["scenes"][scene]["nodes"].clone();
    let half = std::f64::consts::FRAC_1_SQRT_2;
    json["nodes"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({ "name": "z up", "children": roots, "rotation": [half, 0.0, 0.0, half] }));
    json["scenes"][scene]["nodes"] = serde_json::json!([root]);
    let path = dir.join(format!("{name}-z-up.glb"));
    std::fs::write(&path, glb(&json, &bin)).unwrap();
    path
}

fn render(path: &Path, out: &Path, extra: &[&str]) -> Vec<image::RgbaImage> {
    let mut args = vec![
        "--validate",
        "render",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--resolution",
        "160,120",
    ];
    args.extend_from_slice(extra);
    let output = lightshow(&args, &[]);
    assert!(
        output.status.success(),
        "render {args:?} failed: {}",
        stderr(&output)
    );
    let dir = out.parent().unwrap();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let stem = out
                .file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .split('{')
                .next()
                .unwrap();
            p.file_name().unwrap().to_str().unwrap().starts_with(stem)
        })
        .collect();
    files.sort();
    files.iter().map(|p| image::open(p).unwrap().to_rgba8()).collect()
}

/// Pixels whose channels differ by more than 3 codes.
fn differing(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 3))
        .count()
}

#[test]
fn z_up_files_with_up_z_render_as_y_up_files_do() {
    let dir = scratch("up-axis");
    let turned = z_up_copy("BoxTextured", &dir);
    let original = model("BoxTextured");
    // An environment lopsided every way: warm above, cold below, brighter towards +X of the
    // image's longitude, so a sky left +Y up in a +Z world lights the box otherwise.
    let hdri = dir.join("lopsided.png");
    image::RgbaImage::from_fn(64, 32, |x, y| {
        let side = (x * 255 / 63) as u8;
        if y < 16 {
            image::Rgba([255, 160, side, 255])
        } else {
            image::Rgba([side / 4, 20, 90, 255])
        }
    })
    .save(&hdri)
    .unwrap();
    let hdri = hdri.to_str().unwrap();
    // Each view as a pair: the original as it is, the turned copy with --up +Z.
    let views: [(&str, &[&str]); 4] = [
        ("front", &[]),
        ("orbit", &["--orbit", "35,25"]),
        ("turntable-{view}", &["--turntable", "3"]),
        ("hdri", &["--orbit", "-30,40", "--hdri", hdri]),
    ];
    for (name, flags) in views {
        let y = render(&original, &dir.join(format!("y-{name}.png")), flags);
        let mut z_flags = flags.to_vec();
        z_flags.extend(["--up", "+Z"]);
        let z = render(&turned, &dir.join(format!("z-{name}.png")), &z_flags);
        assert_eq!(y.len(), z.len(), "{name}");
        for (k, (y, z)) in y.iter().zip(&z).enumerate() {
            let lit = y.pixels().filter(|p| p.0[..3].iter().any(|&c| c > 40)).count();
            assert!(lit > 2000, "{name} {k}: only {lit} pixels show the model");
            // Turning the vertices by a quaternion rounds them: a few edge pixels may differ.
            let off = differing(y, z);
            assert!(
                off <= 40,
                "{name} {k}: {off} pixels differ between +Y and turned +Z"
            );
        }
    }
    // A placed camera: the turned file's coordinates are the original's turned (x, y, z) →
    // (x, −z, y), and its view up defaults to the up axis, +Z, the original's +Y turned.
    let y = &render(
        &original,
        &dir.join("y-placed.png"),
        &["--camera-position", "3,2,4", "--camera-focal-point", "0,0.5,0"],
    )[0];
    let z = &render(
        &turned,
        &dir.join("z-placed.png"),
        &[
            "--camera-position",
            "3,-4,2",
            "--camera-focal-point",
            "0,0,0.5",
            "--up",
            "+Z",
        ],
    )[0];
    let off = differing(y, z);
    assert!(
        off <= 40,
        "a placed camera: {off} pixels differ (--camera-view-up's default)"
    );
    // Without --up the turned file is seen from the side: the flag is what makes them agree.
    let y = &render(&original, &dir.join("y-plain.png"), &[])[0];
    let z = &render(&turned, &dir.join("z-plain.png"), &[])[0];
    let off = differing(y, z);
    assert!(
        off > 2000,
        "the turned file renders like the original without --up ({off} pixels differ)"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn up_takes_plus_y_or_plus_z() {
    let out = scratch("up-axis-bad").join("x.png");
    let output = lightshow(&["render", "-o", out.to_str().unwrap(), "--up", "-X"], &[]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("the up axis is +Y or +Z"),
        "{}",
        stderr(&output)
    );
}
