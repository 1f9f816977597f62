//! The `lightshow` binary end to end: a real render, `info`, and each kind of bad input
//! exiting non-zero with a clear message and no output file.

mod bin_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use bin_support::{assert_empty, assert_fails_with, lightshow, scratch, stderr};

/// Runs `lightshow normalmap` on `heights` (written as a grey PNG) with `args`, and reads the
/// result.
fn normalmap_of(name: &str, heights: &image::RgbaImage, args: &[&str]) -> image::RgbaImage {
    let dir = scratch(name);
    let input = dir.join("heights.png");
    heights.save(&input).unwrap();
    let out = dir.join("normals.png");
    let mut all = vec!["normalmap", input.to_str().unwrap(), "-o", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let output = lightshow(&all, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let normals = image::open(&out).unwrap().to_rgba8();
    std::fs::remove_dir_all(dir).unwrap();
    normals
}

/// The packed normal (n/2 + 1/2 in codes) for central differences `dx` = h(x+1) − h(x−1) and
/// `dy` = h(row above) − h(row below), at strength `s`: worked out here, apart from the tool.
fn packed(dx: f32, dy: f32, s: f32) -> [u8; 3] {
    let n = glam::Vec3::new(-dx * s, -dy * s, 1.0).normalize();
    n.to_array().map(|c| ((c * 0.5 + 0.5) * 255.0).round() as u8)
}

fn close(a: [u8; 4], b: [u8; 3]) -> bool {
    a.iter().zip(b).all(|(&a, b)| a.abs_diff(b) <= 1)
}

#[test]
fn normalmap_of_ramps_tilts_against_the_slope_with_the_chapters_values() {
    // Heights rising to the right by 10 codes a texel: h(x+1) − h(x−1) = 20/255 everywhere
    // inside, so n = (−20/255·S, 0, 1) normalised: red below 128 (facing left, down the
    // slope), green 128.
    let ramp_x = image::RgbaImage::from_fn(12, 6, |x, _| {
        let v = (40 + 10 * x) as u8;
        image::Rgba([v, v, v, 255])
    });
    let normals = normalmap_of("ramp-x", &ramp_x, &["--strength", "3", "--clamp"]);
    let expected = packed(20.0 / 255.0, 0.0, 3.0);
    assert!(expected[0] < 128 && expected[1] == 128, "{expected:?}");
    for x in 1..11 {
        for y in 0..6 {
            let p = normals.get_pixel(x, y).0;
            assert!(close(p, expected), "({x}, {y}): {p:?}, expected {expected:?}");
        }
    }
    // At the clamped edge the difference spans one texel: h(1) − h(0) = 10/255.
    assert!(close(normals.get_pixel(0, 2).0, packed(10.0 / 255.0, 0.0, 3.0)));
    // Heights rising down the image: y runs up it, so the row above is lower, the slope
    // points down and the normal up: green over 128. --invert-y flips it.
    let ramp_y = image::RgbaImage::from_fn(6, 12, |_, y| {
        let v = (40 + 10 * y) as u8;
        image::Rgba([v, v, v, 255])
    });
    let up = packed(0.0, -20.0 / 255.0, 2.0);
    assert!(up[1] > 128 && up[0] == 128, "{up:?}");
    let normals = normalmap_of("ramp-y", &ramp_y, &["--strength", "2", "--clamp"]);
    assert!(
        close(normals.get_pixel(3, 5).0, up),
        "{:?}",
        normals.get_pixel(3, 5)
    );
    let inverted = normalmap_of(
        "ramp-y-inv",
        &ramp_y,
        &["--strength", "2", "--clamp", "--invert-y"],
    );
    let down = packed(0.0, 20.0 / 255.0, 2.0);
    assert!(
        close(inverted.get_pixel(3, 5).0, down),
        "{:?}",
        inverted.get_pixel(3, 5)
    );
}

#[test]
fn normalmap_of_a_bump_points_away_from_it_on_every_side() {
    // One raised texel (height 200/255) on a flat field: its four neighbours see it across
    // one central difference each, and tilt away from it; the bump's own texel stays flat.
    let mut bump = image::RgbaImage::from_pixel(9, 9, image::Rgba([0, 0, 0, 255]));
    bump.put_pixel(4, 4, image::Rgba([200, 200, 200, 255]));
    let normals = normalmap_of("bump", &bump, &["--strength", "1"]);
    let h = 200.0 / 255.0;
    let cases = [
        ((3, 4), packed(h, 0.0, 1.0), "left: faces left"),
        ((5, 4), packed(-h, 0.0, 1.0), "right: faces right"),
        ((4, 3), packed(0.0, -h, 1.0), "above: faces up"),
        ((4, 5), packed(0.0, h, 1.0), "below: faces down"),
        ((4, 4), packed(0.0, 0.0, 1.0), "the bump itself: flat"),
        ((0, 0), packed(0.0, 0.0, 1.0), "far away: flat"),
    ];
    for ((x, y), expected, what) in cases {
        let p = normals.get_pixel(x, y).0;
        assert!(
            close(p, expected),
            "{what} at ({x}, {y}): {p:?}, expected {expected:?}"
        );
    }
    assert!(normals.get_pixel(3, 4)[0] < 128 && normals.get_pixel(5, 4)[0] > 128);
    assert!(normals.get_pixel(4, 3)[1] > 128 && normals.get_pixel(4, 5)[1] < 128);
}

/// `lightshow --validate render` of the showcase at `width`×`height` into `path`, read back.
fn render_with_validation(path: &Path, width: u32, height: u32) -> image::RgbaImage {
    render_with_validation_and(path, width, height, &[])
}

fn render_with_validation_and(path: &Path, width: u32, height: u32, extra: &[&str]) -> image::RgbaImage {
    let (w, h) = (width.to_string(), height.to_string());
    let mut args = vec![
        "--validate",
        "render",
        "-o",
        path.to_str().unwrap(),
        "--width",
        &w,
        "--height",
        &h,
    ];
    args.extend_from_slice(extra);
    let output = lightshow(&args, &[]);
    assert!(output.status.success(), "render failed: {}", stderr(&output));
    image::open(path).unwrap().to_rgba8()
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = scratch("render");
    let image = render_with_validation(&dir.join("scene.png"), 200, 120);
    assert_eq!(image.dimensions(), (200, 120));
    let distinct: std::collections::HashSet<_> = image.pixels().map(|p| p.0).collect();
    assert!(
        distinct.len() > 50,
        "only {} distinct colours: not a real render",
        distinct.len()
    );
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        vec![std::ffi::OsString::from("scene.png")],
        "a temporary was left behind"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn render_matches_the_library_and_the_showcase_golden() {
    // The binary's PNG holds exactly what the library renders on the same device (sizes,
    // readback and encoding are the CLI's only part), its corner is the background, and it
    // is the showcase (against the golden, at the cross-driver tolerance: the golden case is
    // the strict check).
    let dir = scratch("render-golden");
    // The library's default anisotropy is 16 everywhere; the CLI's is the device's.
    let cli = render_with_validation_and(&dir.join("golden-size.png"), 320, 240, &["--anisotropy", "16"]);
    std::fs::remove_dir_all(dir).unwrap();

    use lightshow::gpu::{ContextOptions, GpuContext};
    use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
    let ctx = GpuContext::new(&ContextOptions::validated()).unwrap();
    let scene = lightshow::showcase::default_scene();
    let target = OffscreenTarget::new(&ctx, 320, 240).unwrap();
    let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    let (library, _) = renderer
        .render(
            &ctx,
            &scene,
            &FramePlan::camera(),
            &mut renderer.new_slot(&ctx, target).unwrap(),
        )
        .unwrap();
    let differing = cli.pixels().zip(library.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(
        differing, 0,
        "the CLI's PNG differs from the library's render on {differing} pixels"
    );

    let background = lightshow::reference::tonemap::display_from_hdr(
        scene.tonemap,
        glam::Vec4::from_array(scene.background),
    );
    // Within a code: the half-float target may round either way (see `stored_in_hdr`).
    let corner = cli.get_pixel(0, 0).0;
    assert!(
        corner.iter().zip(background).all(|(&a, b)| a.abs_diff(b) <= 1),
        "the top-left corner shows the background: {corner:?}, expected {background:?}"
    );

    let golden = image::load_from_memory(include_bytes!("../../../tests/golden/default_scene.png"))
        .unwrap()
        .to_rgba8();
    let far_off = cli
        .pixels()
        .zip(golden.pixels())
        .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 16))
        .count();
    assert!(
        far_off <= (320 * 240 / 100),
        "{far_off} pixels more than 16 codes from the showcase golden"
    );
}

#[test]
fn info_lists_devices_with_features_and_limits() {
    let output = lightshow(&["info"], &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout);
    for needle in [
        "device 0:",
        "driver:",
        "Vulkan:",
        "samplerAnisotropy:",
        "shaderClipDistance:",
        "maxImageDimension2D:",
    ] {
        assert!(text.contains(needle), "`info` lacks {needle}:\n{text}");
    }
}

#[test]
fn unknown_device_selector_is_an_error() {
    let dir = scratch("device");
    let path = dir.join("out.png");
    let output = lightshow(
        &[
            "--device",
            "no-such-gpu-anywhere",
            "render",
            "-o",
            path.to_str().unwrap(),
        ],
        &[],
    );
    assert_fails_with(&output, "no usable Vulkan device matches `no-such-gpu-anywhere`");
    assert_empty(&dir);
    // The environment variable selects the same way.
    let output = lightshow(
        &["render", "-o", path.to_str().unwrap()],
        &[("LIGHTSHOW_DEVICE", "99")],
    );
    assert_fails_with(&output, "matches `99`");
    assert_empty(&dir);
}

#[test]
fn zero_size_is_an_error() {
    let dir = scratch("zero");
    let path = dir.join("out.png");
    let output = lightshow(&["render", "-o", path.to_str().unwrap(), "--width", "0"], &[]);
    assert_fails_with(&output, "width and height must be at least 1");
    assert_empty(&dir);
}

#[test]
fn size_over_the_device_limit_is_an_error() {
    let dir = scratch("huge");
    let path = dir.join("out.png");
    let output = lightshow(
        &[
            "render",
            "-o",
            path.to_str().unwrap(),
            "--width",
            "1000000",
            "--height",
            "16",
        ],
        &[],
    );
    assert_fails_with(&output, "maxImageDimension2D");
    assert_empty(&dir);
}

#[test]
fn unwritable_output_is_an_error() {
    let dir = scratch("unwritable");
    // A missing folder is made, as users expect.
    let made = dir.join("new").join("dir").join("out.png");
    let output = lightshow(
        &[
            "render",
            "-o",
            made.to_str().unwrap(),
            "--width",
            "32",
            "--height",
            "24",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(made.is_file());
    std::fs::remove_dir_all(dir.join("new")).unwrap();
    // A folder that cannot be made: a file stands where it would go.
    std::fs::write(dir.join("file"), b"x").unwrap();
    let path = dir.join("file").join("out.png");
    let output = lightshow(&["render", "-o", path.to_str().unwrap()], &[]);
    assert_fails_with(&output, "is not a directory");
    std::fs::remove_file(dir.join("file")).unwrap();
    assert_empty(&dir);
    // A directory where the file should be.
    let folder = dir.join("d.png");
    std::fs::create_dir(&folder).unwrap();
    let output = lightshow(&["render", "-o", folder.to_str().unwrap()], &[]);
    assert_fails_with(&output, "is a directory");
    std::fs::remove_dir(&folder).unwrap();
    assert_empty(&dir);
}

#[test]
fn missing_driver_names_the_packages() {
    let dir = scratch("nodriver");
    let path = dir.join("out.png");
    // Point the loader at no driver at all (both the old and the new variable names).
    let env = [
        ("VK_ICD_FILENAMES", "/nonexistent/icd.json"),
        ("VK_DRIVER_FILES", "/nonexistent/icd.json"),
    ];
    let output = lightshow(&["--no-validate", "render", "-o", path.to_str().unwrap()], &env);
    assert_fails_with(&output, "mesa-vulkan-drivers");
    assert_empty(&dir);
}

#[test]
fn graph_dot_describes_the_frame() {
    let output = lightshow(&["graph", "--dot", "--post", "grayscale"], &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let dot = String::from_utf8_lossy(&output.stdout);
    assert!(
        dot.starts_with("digraph frame {") && dot.trim_end().ends_with('}'),
        "{dot}"
    );
    // Passes in execution order: the first frame captures the environment (six faces),
    // then the camera's opaque pass, the mirrors' passes (the showcase's mirrors recurse),
    // the post effect, the output transform, the readback.
    let mut at = 0;
    for needle in [
        "1. environment capture +X (Graphics)",
        ". environment capture -Z (Graphics)",
        ". opaque view 0 (Graphics)",
        ". mirror north mirror L1 mark (Graphics)",
        ". opaque view 1 (Graphics)",
        ". mirror north mirror L1 surface (Graphics)",
        ". post Grayscale (Compute)",
        ". output (Graphics)",
        ". readback (Transfer)",
    ] {
        let found = dot[at..]
            .find(needle)
            .unwrap_or_else(|| panic!("dot lacks `{needle}` after byte {at}:\n{dot}"));
        at += found + needle.len();
    }
    for needle in ["barrier:", "depth v1", "stencil"] {
        assert!(dot.contains(needle), "dot lacks `{needle}`:\n{dot}");
    }
}

#[test]
fn normalmap_builds_from_a_height_map() {
    let dir = scratch("normalmap");
    let flat = dir.join("flat.png");
    image::RgbaImage::from_pixel(6, 4, image::Rgba([100, 100, 100, 255]))
        .save(&flat)
        .unwrap();
    let out = dir.join("normals.png");
    let output = lightshow(
        &[
            "normalmap",
            flat.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--strength",
            "3",
            "--clamp",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let normals = image::open(&out).unwrap().to_rgba8();
    assert!(
        normals.pixels().all(|p| p.0 == [128, 128, 255, 255]),
        "a flat height map gives straight-up normals"
    );
    // A missing input names the file and writes nothing.
    let missing = dir.join("missing.png");
    let out2 = dir.join("never.png");
    let output = lightshow(
        &[
            "normalmap",
            missing.to_str().unwrap(),
            "-o",
            out2.to_str().unwrap(),
        ],
        &[],
    );
    assert_fails_with(&output, "missing.png");
    assert!(!out2.exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn render_grayscale_is_grey() {
    let dir = scratch("grayscale");
    let path = dir.join("grey.png");
    let output = lightshow(
        &[
            "render",
            "-o",
            path.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "48",
            "--grayscale",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let image = image::open(&path).unwrap().to_rgba8();
    assert!(
        image.pixels().all(|p| p[0] == p[1] && p[1] == p[2]),
        "every pixel grey"
    );
    assert!(
        image.pixels().any(|p| p[0] != image.get_pixel(0, 0)[0]),
        "not one flat colour"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn render_time_moves_only_the_drifting_fog() {
    let dir = scratch("render-time");
    let at = |t: &str| render_with_validation_and(&dir.join(format!("t{t}.png")), 160, 90, &["--time", t]);
    let (early, late) = (at("0"), at("2.5"));
    let moved = early.pixels().zip(late.pixels()).filter(|(a, b)| a != b).count();
    let total = (160 * 90) as usize;
    assert!(
        moved > 100 && moved < total / 4,
        "{moved} of {total} pixels changed between t = 0 and 2.5: the blob should move, nothing else"
    );
    let clear = render_with_validation_and(&dir.join("clear.png"), 160, 90, &["--no-fog"]);
    let fogged = early.pixels().zip(clear.pixels()).filter(|(a, b)| a != b).count();
    assert!(fogged > total / 2, "fog changed only {fogged} of {total} pixels");
}

#[test]
fn render_time_must_be_finite() {
    let dir = scratch("render-time-nan");
    let out = dir.join("x.png");
    let output = lightshow(&["render", "-o", out.to_str().unwrap(), "--time", "NaN"], &[]);
    assert_fails_with(&output, "--time");
    assert_empty(&dir);
}

fn sample(relative: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf")
        .join(relative)
}

#[test]
fn render_of_a_gltf_model_frames_it_and_writes_a_png() {
    let dir = scratch("gltf");
    let out = dir.join("box.png");
    let model = sample("BoxTextured/glTF-Binary/BoxTextured.glb");
    let image = render_with_validation_and(&out, 160, 120, &[model.to_str().unwrap(), "--orbit", "30,-20"]);
    let background = *image.get_pixel(0, 0);
    let covered = image.pixels().filter(|&&p| p != background).count();
    assert!(
        covered > 160 * 120 / 10,
        "the framed box covers only {covered} pixels"
    );
}

#[test]
fn broken_gltf_files_fail_cleanly_with_no_output() {
    let dir = scratch("badgltf");
    let glb = std::fs::read(sample("Box/glTF-Binary/Box.glb")).unwrap();
    let truncated = dir.join("truncated.glb");
    std::fs::write(&truncated, &glb[..glb.len() / 2]).unwrap();
    let out = dir.join("out.png");
    let output = lightshow(
        &["render", truncated.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &[],
    );
    assert_fails_with(&output, "truncated.glb");
    std::fs::remove_file(&truncated).unwrap();
    assert_empty(&dir);

    let missing = dir.join("missing.gltf");
    let output = lightshow(
        &["render", missing.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &[],
    );
    assert_fails_with(&output, "missing.gltf");
    assert_empty(&dir);

    let output = lightshow(
        &[
            "render",
            sample("Box/glTF-Binary/Box.glb").to_str().unwrap(),
            "--animation",
            "3",
            "-o",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert_fails_with(&output, "has 0 animation");
    assert_empty(&dir);
}

#[test]
fn tonemap_option_changes_the_display_transform() {
    let dir = scratch("tonemap");
    let model = sample("EmissiveStrengthTest/glTF-Binary/EmissiveStrengthTest.glb");
    let model = model.to_str().unwrap();
    let neutral = render_with_validation_and(&dir.join("n.png"), 160, 120, &[model]);
    let explicit = render_with_validation_and(&dir.join("e.png"), 160, 120, &[model, "--tonemap", "neutral"]);
    let aces = render_with_validation_and(&dir.join("a.png"), 160, 120, &[model, "--tonemap", "aces"]);
    let none = render_with_validation_and(&dir.join("c.png"), 160, 120, &[model, "--tonemap", "none"]);
    assert!(
        neutral == explicit,
        "Khronos PBR Neutral is not the default for glTF"
    );
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
    };
    assert!(differ(&neutral, &aces) > 500, "ACES looks like Neutral");
    assert!(differ(&neutral, &none) > 500, "clamping looks like Neutral");
}

#[test]
fn conform_writes_every_report_form() {
    let dir = scratch("conform");
    let report = dir.join("report");
    let output = lightshow(
        &[
            "conform",
            "--filter",
            "fog_*",
            "--report",
            report.to_str().unwrap(),
            "--jobs",
            "2",
        ],
        &[],
    );
    assert!(output.status.success(), "conform failed: {}", stderr(&output));
    for file in [
        "report.html",
        "results.json",
        "junit.xml",
        "results.csv",
        "failures.csv",
    ] {
        assert!(report.join(file).is_file(), "{file} missing");
    }
    let results = std::fs::read_to_string(report.join("results.csv")).unwrap();
    let lines: Vec<&str> = results.lines().collect();
    assert!(
        lines.len() >= 5
            && lines
                .iter()
                .all(|l| l.starts_with("fog_") && l.split(',').nth(1) == Some("Pass")),
        "{results}"
    );
    let html = std::fs::read_to_string(report.join("report.html")).unwrap();
    for line in &lines {
        let name = line.split(',').next().unwrap();
        for image in ["expected.png", "actual.png", "difference.png"] {
            assert!(
                html.contains(&format!("images/{name}/{image}")),
                "{name}: no {image} in the report"
            );
            assert!(
                report.join("images").join(name).join(image).is_file(),
                "{name}/{image} missing"
            );
        }
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["cases"].as_array().unwrap().len(), lines.len());
    assert!(json["device"]["name"].is_string());
    // The run describes itself: validation on by default (this is a debug binary, but the
    // default is the same in release), the filter, a date, a commit.
    assert_eq!(
        json["run"]["validation"],
        serde_json::Value::Bool(true),
        "{}",
        json["run"]
    );
    assert_eq!(json["run"]["filters"], serde_json::json!(["fog_*"]));
    assert!(
        json["run"]["started"].as_str().unwrap().ends_with('Z'),
        "{}",
        json["run"]
    );
    assert!(!json["run"]["commit"].as_str().unwrap().is_empty());
    let junit = std::fs::read_to_string(report.join("junit.xml")).unwrap();
    assert!(
        junit.contains("<property name=\"validation\" value=\"on:"),
        "{junit}"
    );
}

#[test]
fn conform_without_validation_says_so_in_every_report() {
    let dir = scratch("conform-no-validate");
    let report = dir.join("report");
    let output = lightshow(
        &[
            "--no-validate",
            "conform",
            "--filter",
            "clear_colour",
            "--report",
            report.to_str().unwrap(),
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["run"]["validation"], serde_json::Value::Bool(false));
    let html = std::fs::read_to_string(report.join("report.html")).unwrap();
    assert!(
        html.contains("<th>validation</th><td>OFF (--no-validate)"),
        "{html}"
    );
    let junit = std::fs::read_to_string(report.join("junit.xml")).unwrap();
    assert!(junit.contains("value=\"OFF (--no-validate)"), "{junit}");
}

#[test]
fn conform_lists_at_least_sixty_cases_with_tags() {
    let output = lightshow(&["conform", "--list"], &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let listing = String::from_utf8_lossy(&output.stdout);
    assert!(listing.lines().count() >= 60, "{listing}");
    let pbr = lightshow(&["conform", "--list", "--filter", "pbr"], &[]);
    assert_eq!(String::from_utf8_lossy(&pbr.stdout).lines().count(), 6);
}

#[test]
fn conform_bad_input_is_an_error() {
    let dir = scratch("conform-bad");
    assert_fails_with(
        &lightshow(&["conform", "--filter", "no_such_case*", "--list"], &[]),
        "matches no case",
    );
    let baseline = dir.join("fails.txt");
    std::fs::write(&baseline, "fog_linear Fail\n").unwrap();
    let output = lightshow(
        &[
            "conform",
            "--filter",
            "clear*",
            "--baseline",
            baseline.to_str().unwrap(),
            "--report",
            dir.join("r").to_str().unwrap(),
        ],
        &[],
    );
    assert_fails_with(&output, "fails.txt:1");
}

#[test]
fn conform_baseline_and_skips_follow_deqp_runner() {
    let dir = scratch("conform-baseline");
    let (baseline, skips) = (dir.join("fails.txt"), dir.join("skips.txt"));
    // A passing case the baseline lists as failing is a stale baseline: deqp-runner's
    // UnexpectedImprovement(Pass), which fails the run; a skipped case is not run.
    std::fs::write(&baseline, "clear_colour,Fail\n").unwrap();
    std::fs::write(&skips, "flat_.*\n").unwrap();
    let report = dir.join("r");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "conform",
            "--filter",
            "clear_colour,flat_triangles",
            "--baseline",
            baseline.to_str().unwrap(),
            "--skips",
            skips.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        lightshow(&args, &[])
    };
    let output = run(&[]);
    assert_fails_with(&output, "unexpected improvement");
    let results = std::fs::read_to_string(report.join("results.csv")).unwrap();
    let rows: Vec<Vec<&str>> = results.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2, "{results}");
    assert_eq!(
        rows[0][..2],
        ["clear_colour", "UnexpectedImprovement(Pass)"],
        "{results}"
    );
    assert!(rows[0][2].parse::<f32>().unwrap() > 0.0, "a duration: {results}");
    assert_eq!(rows[1], ["flat_triangles", "Skip", "0"], "{results}");
    let failures = std::fs::read_to_string(report.join("failures.csv")).unwrap();
    assert_eq!(failures.trim(), "clear_colour,UnexpectedImprovement(Pass)");
    // The flag deqp-runner lacks lets an improvement through, and says so.
    let output = run(&["--allow-unexpected-improvement"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let out = String::from_utf8_lossy(&output.stdout);
    assert!(out.contains("unexpected improvement: clear_colour"), "{out}");
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn render_sequence_frames_match_single_renders() {
    let dir = scratch("sequence");
    let model = sample("AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf");
    let template = dir.join("tri_{frame:03}.png");
    let output = lightshow(
        &[
            "--validate",
            "render",
            model.to_str().unwrap(),
            "-o",
            template.to_str().unwrap(),
            "--frames",
            "0..2",
            "--fps",
            "8",
            "--width",
            "96",
            "--height",
            "72",
            // One camera for both (a default framing holds a sequence's every pose, a single
            // image's own pose: tests/framing.rs).
            "--orbit",
            "0,0,3",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(names(&dir), ["tri_000.png", "tri_001.png", "tri_002.png"]);
    for frame in 0..3 {
        let single = dir.join(format!("single_{frame}.png"));
        let time = format!("{}", frame as f32 / 8.0);
        let image = render_with_validation_and(
            &single,
            96,
            72,
            &[model.to_str().unwrap(), "--time", &time, "--orbit", "0,0,3"],
        );
        let sequenced = image::open(dir.join(format!("tri_{frame:03}.png")))
            .unwrap()
            .to_rgba8();
        assert!(
            image == sequenced,
            "frame {frame} of the sequence differs from a single render at t={time}"
        );
    }
    let first = image::open(dir.join("tri_000.png")).unwrap().to_rgba8();
    let second = image::open(dir.join("tri_001.png")).unwrap().to_rgba8();
    assert!(first != second, "the animation does not move between frames");
}

#[test]
fn render_exr_holds_the_linear_image_the_png_encodes() {
    let dir = scratch("exr");
    let (exr, png) = (dir.join("show.exr"), dir.join("show.png"));
    let output = lightshow(
        &[
            "--validate",
            "render",
            "-o",
            exr.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "64",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let png = render_with_validation_and(&png, 96, 64, &[]);
    let hdr = image::open(&exr).expect("a readable EXR").to_rgba32f();
    assert_eq!(hdr.dimensions(), (96, 64));
    // The showcase's display transform is a clamp then sRGB: encoding the EXR gives the PNG
    // within a code (the PNG is encoded from the same half floats on the GPU).
    let mut worst = 0;
    for (h, p) in hdr.pixels().zip(png.pixels()) {
        for c in 0..3 {
            let code =
                (lightshow::reference::colour::linear_to_srgb(h.0[c].clamp(0.0, 1.0)) * 255.0).round() as u8;
            worst = worst.max(code.abs_diff(p.0[c]));
        }
    }
    assert!(worst <= 1, "the EXR, encoded, is {worst} codes from the PNG");
}

#[test]
fn render_shards_split_a_sequence_and_skip_existing_resumes() {
    let dir = scratch("shards");
    let template = dir.join("f{frame}.png");
    let t = template.to_str().unwrap();
    let base = [
        "render", "-o", t, "--frames", "0..3", "--width", "32", "--height", "24",
    ];
    let run = |extra: &[&str], env: &[(&str, &str)]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let output = lightshow(&args, env);
        assert!(output.status.success(), "{}", stderr(&output));
    };
    run(&["--shard", "1/2"], &[]);
    assert_eq!(names(&dir), ["f1.png", "f3.png"]);
    run(
        &[],
        &[("JOB_COMPLETION_INDEX", "0"), ("LIGHTSHOW_SHARD_COUNT", "2")],
    );
    assert_eq!(names(&dir), ["f0.png", "f1.png", "f2.png", "f3.png"]);
    std::fs::remove_file(dir.join("f2.png")).unwrap();
    let before = std::fs::metadata(dir.join("f1.png")).unwrap().modified().unwrap();
    run(
        &["--skip-existing"],
        &[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ],
    );
    assert_eq!(names(&dir), ["f0.png", "f1.png", "f2.png", "f3.png"]);
    assert_eq!(
        std::fs::metadata(dir.join("f1.png")).unwrap().modified().unwrap(),
        before,
        "--skip-existing rewrote f1"
    );
}

#[test]
fn render_sequence_needs_distinct_names() {
    let dir = scratch("seq-names");
    let out = dir.join("same.png");
    let output = lightshow(&["render", "-o", out.to_str().unwrap(), "--frames", "0..3"], &[]);
    assert_fails_with(&output, "{frame:04}");
    assert_empty(&dir);
    assert_fails_with(
        &lightshow(&["render", "-o", out.to_str().unwrap(), "--shard", "2/2"], &[]),
        "I must be below N",
    );
    assert_empty(&dir);
}

fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    names(dir)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect()
}

/// A sequence split three ways, by flag and by each scheduler's variables, gives exactly the
/// files of one unsharded run: none missing, none twice, the same bytes.
#[test]
fn render_three_shards_give_the_unsharded_sequence() {
    let model = sample("AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf");
    let run = |dir: &Path, extra: &[&str], env: &[(&str, &str)]| {
        let template = dir.join("t{frame:02}.png");
        let mut args = vec![
            "render",
            model.to_str().unwrap(),
            "-o",
            template.to_str().unwrap(),
            "--frames",
            "0..7",
            "--fps",
            "8",
            "--width",
            "48",
            "--height",
            "36",
        ];
        args.extend_from_slice(extra);
        let output = lightshow(&args, env);
        assert!(output.status.success(), "{}", stderr(&output));
    };
    let whole = scratch("shards-whole");
    run(&whole, &[], &[]);
    assert_eq!(names(&whole).len(), 8);
    let expected = contents(&whole);
    let by_flag = scratch("shards-flag");
    for i in 0..3 {
        run(&by_flag, &["--shard", &format!("{i}/3")], &[]);
    }
    assert!(
        contents(&by_flag) == expected,
        "--shard I/3 runs differ from the whole run"
    );
    let by_k8s = scratch("shards-k8s");
    for i in 0..3 {
        run(
            &by_k8s,
            &["--shard-count", "3"],
            &[("JOB_COMPLETION_INDEX", &i.to_string())],
        );
    }
    assert!(
        contents(&by_k8s) == expected,
        "Indexed Job shards differ from the whole run"
    );
    let by_slurm = scratch("shards-slurm");
    for id in 10..13 {
        run(
            &by_slurm,
            &[],
            &[
                ("SLURM_ARRAY_TASK_ID", &id.to_string()),
                ("SLURM_ARRAY_TASK_MIN", "10"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
        );
    }
    assert!(
        contents(&by_slurm) == expected,
        "Slurm array shards differ from the whole run"
    );
}

/// SIGKILL mid-sequence leaves only whole files (and at most the temporary being written);
/// `--skip-existing` then completes it as an uninterrupted run would, temporaries gone.
#[test]
fn render_killed_mid_sequence_resumes_with_skip_existing() {
    let model = sample("AnimatedCube/glTF/AnimatedCube.gltf");
    let args = |dir: &Path| -> Vec<String> {
        [
            "render",
            model.to_str().unwrap(),
            "-o",
            dir.join("c{frame:03}.png").to_str().unwrap(),
            "--frames",
            "0..39",
            "--width",
            "160",
            "--height",
            "120",
            "--skip-existing",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let whole = scratch("killed-whole");
    let output = Command::new(env!("CARGO_BIN_EXE_lightshow"))
        .args(args(&whole))
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let killed = scratch("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_lightshow"))
        .args(args(&killed))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while names(&killed).iter().filter(|n| n.ends_with(".png")).count() < 3
        && started.elapsed().as_secs() < 60
    {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    for name in names(&killed) {
        if name.ends_with(".png") && !name.starts_with('.') {
            assert!(
                image::open(killed.join(&name)).is_ok(),
                "{name} is not a whole PNG after the kill"
            );
        }
    }
    let output = Command::new(env!("CARGO_BIN_EXE_lightshow"))
        .args(args(&killed))
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        names(&killed).iter().all(|n| !n.ends_with(".tmp")),
        "temporaries left: {:?}",
        names(&killed)
    );
    assert!(
        contents(&killed) == contents(&whole),
        "the resumed sequence differs from an uninterrupted one"
    );
}

#[test]
fn render_to_stdout_writes_the_png_bytes() {
    let dir = scratch("stdout");
    let file = render_with_validation_and(&dir.join("file.png"), 64, 48, &[]);
    let output = lightshow(
        &[
            "--validate",
            "render",
            "-o",
            "-",
            "--width",
            "64",
            "--height",
            "48",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let piped = image::load_from_memory(&output.stdout)
        .expect("a PNG on stdout")
        .to_rgba8();
    assert!(piped == file, "the PNG on stdout differs from the file");
    assert_fails_with(
        &lightshow(&["render", "-o", "-", "--frames", "0..1"], &[]),
        "stdout",
    );
}

#[test]
fn render_camera_flags_place_the_camera() {
    let dir = scratch("camera");
    let default = render_with_validation_and(&dir.join("a.png"), 64, 48, &[]);
    // The showcase's own camera, given explicitly, renders the same image.
    let same = render_with_validation_and(
        &dir.join("b.png"),
        64,
        48,
        &["--look-at", "3.2,3.3,7.4,0.9,0.7,0,0,1,0"],
    );
    assert!(
        default == same,
        "--look-at with the scene's own camera changes the image"
    );
    let narrow = render_with_validation_and(&dir.join("c.png"), 64, 48, &["--fov", "20"]);
    assert!(default != narrow, "--fov changes nothing");
    assert_fails_with(
        &lightshow(&["render", "-o", "x.png", "--look-at", "1,2"], &[]),
        "6 or 9",
    );
    assert_fails_with(
        &lightshow(&["render", "-o", "x.png", "--fov", "200"], &[]),
        "--fov",
    );
    let model = sample("Box/glTF-Binary/Box.glb");
    assert_fails_with(
        &lightshow(
            &[
                "render",
                model.to_str().unwrap(),
                "-o",
                "x.png",
                "--look-at",
                "0,0,5,0,0,0",
                "--orbit",
                "1,2",
            ],
            &[],
        ),
        "cannot be used with",
    );
}

/// `--views FILE` renders every view with one device and one upload, each equal to a single
/// run with that `--orbit`.
#[test]
fn render_views_match_single_runs() {
    let dir = scratch("views");
    let model = sample("BoxTextured/glTF-Binary/BoxTextured.glb");
    let list = dir.join("views.txt");
    std::fs::write(&list, "# yaw, pitch\n0,0\n45,20\n\n-120,-30\n").unwrap();
    let out = dir.join("v{view}.png");
    let output = lightshow(
        &[
            "--validate",
            "render",
            model.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--views",
            list.to_str().unwrap(),
            "--width",
            "80",
            "--height",
            "60",
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    for (view, orbit) in ["0,0", "45,20", "-120,-30"].iter().enumerate() {
        let single = render_with_validation_and(
            &dir.join(format!("s{view}.png")),
            80,
            60,
            &[model.to_str().unwrap(), "--orbit", orbit],
        );
        let from_list = image::open(dir.join(format!("v{view}.png"))).unwrap().to_rgba8();
        assert!(
            single == from_list,
            "view {view} ({orbit}) differs from a single run"
        );
    }
    std::fs::write(&list, "10,20,-1\n").unwrap();
    assert_fails_with(
        &lightshow(
            &[
                "render",
                model.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--views",
                list.to_str().unwrap(),
            ],
            &[],
        ),
        "views.txt:1",
    );
}

/// Without `--anisotropy`, the tool picks the device's default: 1 where a known defect makes
/// anisotropic filtering worse than trilinear (lavapipe 22.3), else 16; `info` says which.
#[test]
fn render_default_anisotropy_follows_the_device() {
    let dir = scratch("anisotropy-default");
    let default = render_with_validation(&dir.join("default.png"), 160, 120);
    let one = render_with_validation_and(&dir.join("one.png"), 160, 120, &["--anisotropy", "1"]);
    let sixteen = render_with_validation_and(&dir.join("sixteen.png"), 160, 120, &["--anisotropy", "16"]);
    let info = String::from_utf8_lossy(&lightshow(&["info"], &[]).stdout).into_owned();
    if info.contains("default anisotropy:     1 (") {
        assert!(default == one, "the default is not anisotropy 1 on this driver");
        assert!(default != sixteen, "anisotropy 16 renders like 1 here");
    } else {
        assert!(info.contains("default anisotropy:     16"), "{info}");
        assert!(
            default == sixteen,
            "the default is not anisotropy 16 on this driver"
        );
    }
}

/// `--isolate` runs each case in a child process: a case whose process aborts is a `Crash`,
/// one that hangs past `--timeout` is killed as a `Timeout`, and the run goes on to the next
/// case either way; a baseline listing the crash makes it expected. (The faults are injected
/// into the child by `LIGHTSHOW_TEST_FAULT`, the binary's test hook.)
#[test]
fn conform_isolate_records_crash_and_timeout_and_goes_on() {
    let dir = scratch("conform-isolate");
    let run = |fault: &str, extra: &[&str]| {
        let report = dir.join(fault.replace(':', "-"));
        let mut args = vec![
            "conform",
            "--isolate",
            "--timeout",
            "3",
            "--filter",
            "clear_colour,flat_triangles",
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let output = lightshow(&args, &[("LIGHTSHOW_TEST_FAULT", fault)]);
        let results = std::fs::read_to_string(report.join("results.csv")).unwrap();
        let statuses: Vec<(String, String)> = results
            .lines()
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[0].to_string(), f[1].to_string())
            })
            .collect();
        (output, statuses, report)
    };
    let pair = |a: &str, b: &str| (a.to_string(), b.to_string());
    let (output, statuses, report) = run("abort:clear_colour", &[]);
    assert_fails_with(&output, "clear_colour Crash");
    assert_eq!(
        statuses,
        [pair("clear_colour", "Crash"), pair("flat_triangles", "Pass")]
    );
    let log = std::fs::read_to_string(report.join("logs/clear_colour.log")).unwrap();
    let json = std::fs::read_to_string(report.join("results.json")).unwrap();
    assert!(
        json.contains("SIGABRT"),
        "the problem names the signal: {json} (log: {log})"
    );

    let started = std::time::Instant::now();
    let (output, statuses, _) = run("hang:flat_triangles", &[]);
    assert_fails_with(&output, "flat_triangles Timeout");
    assert_eq!(
        statuses,
        [pair("clear_colour", "Pass"), pair("flat_triangles", "Timeout")]
    );
    // Killed at the timeout, twice (the flake rerun), not left running.
    assert!(started.elapsed().as_secs_f64() < 30.0, "{:?}", started.elapsed());

    let baseline = dir.join("fails.txt");
    std::fs::write(&baseline, "clear_colour,Crash\n").unwrap();
    let (output, statuses, _) = run("abort:clear_colour", &["--baseline", baseline.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(statuses[0], pair("clear_colour", "ExpectedFail"));
}

/// deqp-runner's selection: `--fraction N --fraction-start K` take every N-th case from the
/// K-th, over the whole registry, so the parts are disjoint and together the whole list;
/// `--include-tests` keeps names an unanchored expression matches.
#[test]
fn conform_fractions_partition_the_cases() {
    let list = |extra: &[&str]| -> Vec<String> {
        let mut args = vec!["conform", "--list"];
        args.extend_from_slice(extra);
        let output = lightshow(&args, &[]);
        assert!(output.status.success(), "{}", stderr(&output));
        String::from_utf8_lossy(&output.stdout)
            .lines()
            .map(|l| l.split(' ').next().unwrap().to_string())
            .collect()
    };
    let all = list(&[]);
    let mut parts: Vec<String> = (1..=3)
        .flat_map(|k| list(&["--fraction", "3", "--fraction-start", &k.to_string()]))
        .collect();
    let first = list(&["--fraction", "3", "--fraction-start", "1"]);
    assert_eq!(first, all.iter().step_by(3).cloned().collect::<Vec<_>>());
    parts.sort();
    let mut sorted = all.clone();
    sorted.sort();
    assert_eq!(parts, sorted, "the three parts are the whole list, once each");
    let fog = list(&["--include-tests", "fog_exp"]);
    assert_eq!(fog, ["fog_exp", "fog_exp2", "fog_exp_view_depth"]);
    assert_fails_with(
        &lightshow(
            &["conform", "--list", "--fraction", "2", "--fraction-start", "3"],
            &[],
        ),
        "--fraction-start 3 is past --fraction 2",
    );
    assert_fails_with(
        &lightshow(&["conform", "--list", "--fraction", "0"], &[]),
        "--fraction",
    );
}

/// The flags users bring from F3D and the Khronos render-fidelity conventions do what
/// lightshow's own equivalents do, and what they say.
#[test]
fn peer_flags_match_their_lightshow_equivalents() {
    let dir = scratch("peer-flags");
    let model = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf/BoxAnimated/glTF-Binary/BoxAnimated.glb");
    let model = model.to_str().unwrap();
    let render = |name: &str, extra: &[&str]| -> image::RgbaImage {
        let out = dir.join(name);
        let mut args = vec!["render", model, "-o", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let output = lightshow(&args, &[]);
        assert!(output.status.success(), "{extra:?}: {}", stderr(&output));
        image::open(&out).unwrap().to_rgba8()
    };
    let size = ["--width", "64", "--height", "48"];
    let sized = render("a.png", &size);
    assert!(
        render("b.png", &["--resolution", "64,48"]) == sized,
        "--resolution"
    );
    assert_eq!(sized.dimensions(), (64, 48));
    fn at<'a>(size: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [size, extra].concat()
    }
    assert!(
        render(
            "c.png",
            &at(&size, &["--animation-time", "0.7", "--animation-index", "0"])
        ) == render("d.png", &at(&size, &["--time", "0.7", "--animation", "0"])),
        "--animation-time and --animation-index"
    );
    assert!(
        render(
            "e.png",
            &at(
                &size,
                &[
                    "--camera-position",
                    "3,2,4",
                    "--camera-focal-point",
                    "0,0.5,0",
                    "--camera-view-up",
                    "0,1,0"
                ]
            )
        ) == render("f.png", &at(&size, &["--look-at", "3,2,4,0,0.5,0,0,1,0"])),
        "--camera-position, --camera-focal-point and --camera-view-up"
    );
    // #FF4000 in sRGB is the clear colour's code where nothing covers the corner.
    let red = render(
        "g.png",
        &at(&size, &["--background", "#ff4000", "--tonemap", "none"]),
    );
    assert_eq!(red.get_pixel(0, 0).0, [255, 64, 0, 255]);
    // An environment lights and is reflected: the image changes.
    // A 2:1 equirectangular sky: warm above the horizon, dark green below.
    let hdri = dir.join("sky.png");
    image::RgbaImage::from_fn(64, 32, |_, y| {
        if y < 16 {
            image::Rgba([255, 200, 120, 255])
        } else {
            image::Rgba([20, 60, 20, 255])
        }
    })
    .save(&hdri)
    .unwrap();
    let hdri = hdri.to_str().unwrap();
    let lit = render("h.png", &at(&size, &["--hdri", hdri]));
    let changed = lit.pixels().zip(sized.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 200, "--hdri changed {changed} pixels");
    // It is the background too: the top corner is the warm sky, the bottom one the ground
    // (tone mapping off, so the codes are the image's own).
    let sky = render("i.png", &at(&size, &["--hdri", hdri, "--tonemap", "none"]));
    let (top, bottom) = (sky.get_pixel(0, 0).0, sky.get_pixel(0, 47).0);
    let near = |a: [u8; 4], b: [u8; 3]| a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= 3);
    assert!(near(top, [255, 200, 120]), "--hdri top corner {top:?}");
    assert!(near(bottom, [20, 60, 20]), "--hdri bottom corner {bottom:?}");
    // Unless a background colour is asked for, or none at all.
    let coloured = render(
        "j.png",
        &at(
            &size,
            &["--hdri", hdri, "--background", "#ff4000", "--tonemap", "none"],
        ),
    );
    assert_eq!(coloured.get_pixel(0, 0).0, [255, 64, 0, 255]);
    let clear = render("k.png", &at(&size, &["--hdri", hdri, "--transparent"]));
    assert_eq!(clear.get_pixel(0, 0).0[3], 0, "--transparent with --hdri");
    // Six cube faces instead: the camera looks down −Z, so the corner shows the NZ face.
    let colours = [
        [200, 0, 0],
        [0, 200, 0],
        [0, 0, 200],
        [200, 200, 0],
        [0, 200, 200],
        [10, 200, 30],
    ];
    let faces: Vec<String> = ["px", "nx", "py", "ny", "pz", "nz"]
        .iter()
        .zip(colours)
        .map(|(name, [r, g, b])| {
            let path = dir.join(format!("{name}.png"));
            image::RgbaImage::from_pixel(8, 8, image::Rgba([r, g, b, 255]))
                .save(&path)
                .unwrap();
            path.to_str().unwrap().to_string()
        })
        .collect();
    let faces = faces.join(",");
    let cube = render("l.png", &at(&size, &["--hdri", &faces, "--tonemap", "none"]));
    assert!(
        near(cube.get_pixel(0, 0).0, [10, 200, 30]),
        "--hdri faces corner {:?}",
        cube.get_pixel(0, 0).0
    );
    let two = format!("{hdri},{hdri}");
    assert_fails_with(
        &lightshow(
            &[
                "render",
                model,
                "-o",
                dir.join("y.png").to_str().unwrap(),
                "--hdri",
                &two,
            ],
            &[],
        ),
        "six cube faces",
    );
    let out = dir.join("x.png");
    assert_fails_with(
        &lightshow(
            &["render", model, "-o", out.to_str().unwrap(), "--resolution", "64"],
            &[],
        ),
        "--resolution takes W,H",
    );
    assert_fails_with(
        &lightshow(
            &[
                "render",
                model,
                "-o",
                out.to_str().unwrap(),
                "--background",
                "red",
            ],
            &[],
        ),
        "#RRGGBB",
    );
}

/// `--scene N|NAME` shows another of a file's scenes; the default is the file's `scene`, and
/// a scene the file lacks is refused with the ones it has.
#[test]
fn render_picks_a_scene() {
    let dir = scratch("scenes");
    let model = sample("MultipleScenes/glTF/MultipleScenes.gltf");
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "--validate",
            "render",
            model.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(&["--width", "64", "--height", "48", "--transparent"]);
        args.extend_from_slice(extra);
        let output = lightshow(&args, &[]);
        assert!(output.status.success(), "{extra:?}: {}", stderr(&output));
        image::open(&out).unwrap().to_rgba8()
    };
    let drawn = |image: &image::RgbaImage| image.pixels().filter(|p| p.0[3] > 0).count();
    let default = render("default.png", &[]);
    let one = render("one.png", &["--scene", "1"]);
    let zero = render("zero.png", &["--scene", "0"]);
    // The default scene is 1 (a square); scene 0 is a triangle, about half its area.
    assert!(default == one, "the default scene is not scene 1");
    assert!(zero != one, "scene 0 renders as scene 1");
    let (square, triangle) = (drawn(&one), drawn(&zero));
    assert!(
        square > 200 && triangle > 100,
        "{square} and {triangle} pixels drawn"
    );
    assert!(
        triangle < square,
        "the triangle ({triangle}) covers no less than the square ({square})"
    );
    let out = dir.join("none.png");
    assert_fails_with(
        &lightshow(
            &[
                "render",
                model.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--scene",
                "7",
            ],
            &[],
        ),
        "its scenes: 0, 1",
    );
    assert_fails_with(
        &lightshow(
            &[
                "render",
                model.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--scene",
                "garden",
            ],
            &[],
        ),
        "scene `garden`",
    );
}
