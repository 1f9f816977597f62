//! The `lightshow` binary end to end: a real render, `info`, and each kind of bad input
//! exiting non-zero with a clear message and no output file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lightshow(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_lightshow"));
    command.args(args).env_remove("LIGHTSHOW_DEVICE");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("the lightshow binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightshow-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The directory holds nothing at all: no output, no temporary.
fn assert_empty(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
}

fn assert_fails_with(output: &Output, needle: &str) {
    assert!(
        !output.status.success(),
        "expected failure, got success; stderr: {}",
        stderr(output)
    );
    assert!(
        stderr(output).contains(needle),
        "stderr lacks `{needle}`:\n{}",
        stderr(output)
    );
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = scratch("render");
    let path = dir.join("scene.png");
    let output = lightshow(
        &[
            "--validate",
            "render",
            "-o",
            path.to_str().unwrap(),
            "--width",
            "200",
            "--height",
            "120",
        ],
        &[],
    );
    assert!(output.status.success(), "render failed: {}", stderr(&output));
    let image = image::open(&path).unwrap().to_rgba8();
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
    let path = dir.join("missing-dir").join("out.png");
    let output = lightshow(&["render", "-o", path.to_str().unwrap()], &[]);
    assert_fails_with(&output, "missing-dir");
    assert_empty(&dir);
    // A directory where the file should be.
    let output = lightshow(&["render", "-o", dir.to_str().unwrap()], &[]);
    assert_fails_with(&output, "is a directory");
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
    for needle in [
        "1. forward (Graphics)",
        "2. post Grayscale (Graphics)",
        "3. readback (Transfer)",
        "barrier:",
        "depth v1",
    ] {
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
