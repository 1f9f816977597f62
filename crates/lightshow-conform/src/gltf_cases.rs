//! glTF sample models with a built-in pass/fail sign (Khronos glTF-Sample-Assets; the GLBs
//! are embedded from `tests/data/gltf/`, whose folders hold their licences): wrap modes per
//! axis and culling (green checks, never a red X), UV orientation (each corner label in its
//! corner), vertex colours (the test row tinted like the sample row) and transfer functions
//! (textured spheres matching the factor sphere). The verdict is the sign, measured in
//! pixels; the expected image is the model's reviewed golden from lavapipe, shown beside the
//! render and compared at a loose, cross-driver tolerance.

use image::RgbaImage;

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::Result;
use crate::camera_frame::camera_frame;
use lightshow::gpu::GpuContext;
use lightshow::render::{OffscreenTarget, SceneRenderer};
use lightshow::scene::gltf::GltfModel;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;

/// The model framed from the front (its own camera when it has one) at 320×240.
fn render(ctx: &GpuContext, glb: &[u8], name: &str) -> Result<RgbaImage> {
    let mut model = GltfModel::from_bytes(glb, None, name).map_err(lightshow::Error::from)?;
    if !model.has_camera() {
        model.frame(WIDTH as f32 / HEIGHT as f32, 0.0, 0.0);
    }
    let scene = model.pose(None, 0.0);
    let target = OffscreenTarget::new(ctx, WIDTH, HEIGHT)?;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    Ok(camera_frame(ctx, &mut renderer, &scene, target)?.0)
}

fn pixels(image: &RgbaImage, class: impl Fn([u8; 4]) -> bool) -> Vec<(u32, u32)> {
    image
        .enumerate_pixels()
        .filter(|(_, _, p)| class(p.0))
        .map(|(x, y, _)| (x, y))
        .collect()
}

fn centroid(points: &[(u32, u32)]) -> (f32, f32) {
    let n = points.len().max(1) as f32;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(sx, sy), &(x, y)| (sx + x as f32, sy + y as f32));
    (sx / n, sy / n)
}

fn is_red(p: [u8; 4]) -> bool {
    p[0] > 150 && p[1] < 90 && p[2] < 90
}

fn is_green(p: [u8; 4]) -> bool {
    p[1] > 150 && p[0] < 110 && p[2] < 110
}

/// The output for a sign case: the golden beside the render, compared loosely (the sign's
/// checks decide; the comparison catches a render gone wholly wrong on another driver).
fn output(golden: &[u8], actual: RgbaImage) -> Result<CaseOutput> {
    let expected = image::load_from_memory(golden)
        .map_err(|source| lightshow::error::Error::Image {
            path: "embedded golden".into(),
            source,
        })?
        .to_rgba8();
    Ok(CaseOutput::images(
        expected,
        actual,
        Tolerance {
            max_channel_error: 24,
            max_outliers: (WIDTH * HEIGHT / 50) as usize,
        },
    ))
}

pub(super) fn texture_settings(ctx: &GpuContext) -> Result<CaseOutput> {
    let image = render(
        ctx,
        include_bytes!("../../../tests/data/gltf/TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb"),
        "TextureSettingsTest.glb",
    )?;
    let red = pixels(&image, is_red).len();
    let green = pixels(&image, is_green);
    let (cx, _) = centroid(&green);
    let left = green.iter().filter(|&&(x, _)| (x as f32) < cx).count();
    let mut out = output(
        include_bytes!("../../../tests/golden/gltf/TextureSettingsTest.png"),
        image,
    )?;
    out.checks.extend([
        // A red X anywhere is a wrong wrap mode or a culled double-sided quad.
        Check::equals("red_pixels", red as f64, 0.0),
        // 16 check marks and 4 solid clamp squares make thousands of green pixels.
        Check::at_least("green_pixels", green.len() as f64, 1500.0),
        // The test column (left of the green centroid) shows its marks too.
        Check::at_least(
            "green_share_left_of_centre",
            left as f64 / green.len().max(1) as f64,
            0.4,
        ),
    ]);
    Ok(out)
}

pub(super) fn texture_coordinates(ctx: &GpuContext) -> Result<CaseOutput> {
    let image = render(
        ctx,
        include_bytes!(
            "../../../tests/data/gltf/TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb"
        ),
        "TextureCoordinateTest.glb",
    )?;
    let yellow = centroid(&pixels(&image, |p| p[0] > 200 && p[1] > 200 && p[2] < 90));
    let orange = centroid(&pixels(&image, |p| {
        p[0] > 200 && (70..170).contains(&p[1]) && p[2] < 70
    }));
    let blue = centroid(&pixels(&image, |p| {
        p[2] > 200 && p[0] < 90 && (70..170).contains(&p[1])
    }));
    let green = centroid(&pixels(&image, is_green));
    let placed = |ok: bool| if ok { 1.0 } else { 0.0 };
    let mut out = output(
        include_bytes!("../../../tests/golden/gltf/TextureCoordinateTest.png"),
        image,
    )?;
    // (0,0) is the image's top-left: yellow "top left" is up and left of the others.
    out.checks.extend([
        Check::equals(
            "top_left_is_top_left",
            placed(yellow.0 < orange.0 && yellow.1 < blue.1),
            1.0,
        ),
        Check::equals(
            "top_right_is_top_right",
            placed(orange.0 > blue.0 && orange.1 < green.1),
            1.0,
        ),
        Check::equals(
            "bottom_left_is_bottom_left",
            placed(blue.0 < green.0 && blue.1 > orange.1),
            1.0,
        ),
        Check::equals(
            "bottom_right_is_bottom_right",
            placed(green.0 > yellow.0 && green.1 > yellow.1),
            1.0,
        ),
    ]);
    out.notes.push(format!(
        "label centroids: yellow {yellow:?}, orange {orange:?}, blue {blue:?}, green {green:?}"
    ));
    Ok(out)
}

pub(super) fn vertex_colours(ctx: &GpuContext) -> Result<CaseOutput> {
    let image = render(
        ctx,
        include_bytes!("../../../tests/data/gltf/VertexColorTest/glTF-Binary/VertexColorTest.glb"),
        "VertexColorTest.glb",
    )?;
    let panel = pixels(&image, |p| p[2] > 150 && p[0] < 60 && p[1] < 60);
    let (_, mid) = centroid(&panel);
    // Per colour, the test row's pixels over the sample row's: 1 when COLOR_0 tints the
    // test row's white checks as the sample row's textures are coloured.
    let ratio = |class: fn([u8; 4]) -> bool| {
        let points = pixels(&image, class);
        let top = points.iter().filter(|&&(_, y)| (y as f32) < mid).count() as f64;
        top / (points.len() as f64 - top).max(1.0)
    };
    let (red, green) = (ratio(is_red), ratio(is_green));
    let mut out = output(
        include_bytes!("../../../tests/golden/gltf/VertexColorTest.png"),
        image,
    )?;
    for (name, r) in [("red_test_over_sample", red), ("green_test_over_sample", green)] {
        out.checks.push(Check::at_least(name, r, 0.75));
        out.checks.push(Check::at_most(name, r, 1.25));
    }
    Ok(out)
}

/// Mean colour of a 7×7 window centred at a fraction of the image.
fn mean_at(image: &RgbaImage, fx: f32, fy: f32) -> [f32; 3] {
    let (cx, cy) = (
        (fx * image.width() as f32) as u32,
        (fy * image.height() as f32) as u32,
    );
    let mut sum = [0.0f32; 3];
    for y in cy - 3..=cy + 3 {
        for x in cx - 3..=cx + 3 {
            let p = image.get_pixel(x, y).0;
            for c in 0..3 {
                sum[c] += p[c] as f32 / 49.0;
            }
        }
    }
    sum
}

pub(super) fn texture_encodings(ctx: &GpuContext) -> Result<CaseOutput> {
    let image = render(
        ctx,
        include_bytes!("../../../tests/data/gltf/TextureEncodingTest/glTF-Binary/TextureEncodingTest.glb"),
        "TextureEncodingTest.glb",
    )?;
    // Sphere centres as fractions of the framed image (the model's own layout): per row
    // (base colour, emissive, metallic-roughness), the factor sphere then three textured
    // ones (plain, custom gAMA, ICC profile).
    let columns = [0.35, 0.512, 0.675, 0.85];
    let rows = [
        ("base_colour", 0.35, 6.0),
        ("emissive", 0.567, 6.0),
        ("metallic_roughness", 0.783, 14.0),
    ];
    let mut worst = Vec::new();
    for (name, fy, allowed) in rows {
        let reference = mean_at(&image, columns[0], fy);
        let w = columns[1..]
            .iter()
            .map(|&fx| {
                let m = mean_at(&image, fx, fy);
                (0..3).map(|c| (m[c] - reference[c]).abs()).fold(0.0, f32::max)
            })
            .fold(0.0, f32::max);
        worst.push((name, w, allowed, reference));
    }
    let mut out = output(
        include_bytes!("../../../tests/golden/gltf/TextureEncodingTest.png"),
        image,
    )?;
    for (name, w, allowed, reference) in worst {
        // A wrong transfer function moves mid greens by ~40 codes; filtering and 8-bit
        // texels stay within 6; the metal spheres reflect the environment from a view that
        // differs per column (14).
        out.checks.push(Check::at_most(
            match name {
                "base_colour" => "base_colour_worst_difference",
                "emissive" => "emissive_worst_difference",
                _ => "metallic_roughness_worst_difference",
            },
            f64::from(w),
            allowed,
        ));
        out.checks.push(Check::at_least(
            match name {
                "base_colour" => "base_colour_factor_sphere_brightest_channel",
                "emissive" => "emissive_factor_sphere_brightest_channel",
                _ => "metallic_roughness_factor_sphere_brightest_channel",
            },
            f64::from(reference.iter().cloned().fold(0.0, f32::max)),
            40.0,
        ));
    }
    Ok(out)
}
