//! Khronos sample models (copied into `tests/data/gltf/` with their licences) rendered on the
//! real Vulkan device with validation on. Every file must import, render with no validation
//! message and draw something; the test models with a visible pass/fail sign are checked for
//! it in pixels (the sign each model's `SOURCE.md` describes), and animated models are posed
//! at two times that must differ.

mod common;
mod one_device;

use std::path::{Path, PathBuf};

use common::{SAMPLE_FILES, data};
use image::RgbaImage;
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::reference::deform::deform;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::Scene;
use lightshow::scene::gltf::GltfModel;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;

fn artifacts() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
    let dir = target.join("gltf-artifacts");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// How a model is looked at: its own camera, or framed from an orbit angle.
#[derive(Clone, Copy)]
struct Shot {
    orbit: Option<(f32, f32)>,
    animation: Option<usize>,
    time: f32,
}

const REST: Shot = Shot {
    orbit: None,
    animation: None,
    time: 0.0,
};

/// `file`'s scene posed for `shot`.
fn posed(file: &str, shot: Shot) -> Scene {
    let mut model = GltfModel::load(&data(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
    match shot.orbit {
        Some((yaw, pitch)) => model.frame(WIDTH as f32 / HEIGHT as f32, yaw, pitch),
        None if !model.has_camera() => model.frame(WIDTH as f32 / HEIGHT as f32, 0.0, 0.0),
        None => {}
    }
    model.pose(shot.animation, shot.time)
}

/// Renders `file` with validation on and returns the image; the image is kept under
/// `target/gltf-artifacts/` so a failing check can be looked at.
fn render(file: &str, shot: Shot, label: &str) -> RgbaImage {
    render_scene(file, &posed(file, shot), shot.time, label)
}

fn render_scene(file: &str, scene: &Scene, time: f32, label: &str) -> RgbaImage {
    render_scene_sized(file, scene, time, label, (WIDTH, HEIGHT), 16.0)
}

/// [`render_scene`] at `size` with `max_anisotropy` (16: `SceneRenderer::new`'s).
fn render_scene_sized(
    file: &str,
    scene: &Scene,
    time: f32,
    label: &str,
    size: (u32, u32),
    max_anisotropy: f32,
) -> RgbaImage {
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    assert!(ctx.validation_enabled(), "validation layer missing");
    let canary = ctx.canary();
    let target = OffscreenTarget::new(&ctx, size.0, size.1).unwrap();
    let mut renderer =
        SceneRenderer::with_anisotropy(&ctx, scene, max_anisotropy).unwrap_or_else(|e| panic!("{file}: {e}"));
    let plan = FramePlan::camera().at_time(time);
    let mut slot = renderer.new_slot(&ctx, target).unwrap();
    let (image, _) = renderer
        .render(&ctx, scene, &plan, &mut slot)
        .unwrap_or_else(|e| panic!("{file}: {e}"));
    drop(renderer);
    drop(slot);
    drop(ctx);
    let path = artifacts().join(format!("{label}.png"));
    image.save(&path).unwrap();
    assert_eq!(
        canary.count(),
        0,
        "{file}: validation messages: {:#?} (image: {})",
        canary.messages(),
        path.display()
    );
    image
}

fn artifact(label: &str) -> String {
    artifacts().join(format!("{label}.png")).display().to_string()
}

/// Pixels that differ from the background (the corner pixel) by more than a rounding step.
fn covered(image: &RgbaImage) -> usize {
    let bg = image.get_pixel(0, 0).0;
    image
        .pixels()
        .filter(|p| (0..3).any(|c| p.0[c].abs_diff(bg[c]) > 6))
        .count()
}

/// Mean colour of a square window centred at a fraction of the image.
fn mean_at(image: &RgbaImage, fx: f32, fy: f32, half: u32) -> [f32; 3] {
    let (cx, cy) = (
        (fx * image.width() as f32) as u32,
        (fy * image.height() as f32) as u32,
    );
    let mut sum = [0.0f32; 3];
    let mut n = 0.0;
    for y in cy - half..=cy + half {
        for x in cx - half..=cx + half {
            let p = image.get_pixel(x, y).0;
            for c in 0..3 {
                sum[c] += p[c] as f32;
            }
            n += 1.0;
        }
    }
    sum.map(|s| s / n)
}

/// Every sample file in every form it ships in imports, renders without a validation
/// message and covers a real part of the image.
#[test]
fn every_sample_model_renders_with_clean_validation() {
    let _one_device = one_device::one_at_a_time();
    let files = SAMPLE_FILES;
    for file in files {
        let label = file.replace('/', "_");
        let image = render(file, REST, &label);
        let share = covered(&image) as f32 / (WIDTH * HEIGHT) as f32;
        // The smallest framed model (SimpleMorph's one triangle, MeshPrimitiveModes' points
        // and lines) still covers well over 0.5% of a framed image.
        assert!(
            share > 0.005,
            "{file} covers {:.2}% of the image ({})",
            share * 100.0,
            artifact(&label)
        );
    }
}

/// The two forms of the same model (binary and base64-embedded) render identically.
#[test]
fn binary_and_embedded_forms_render_the_same() {
    let _one_device = one_device::one_at_a_time();
    let a = render("Box/glTF-Binary/Box.glb", REST, "box_glb");
    let b = render("Box/glTF-Embedded/Box.gltf", REST, "box_embedded");
    assert!(
        a == b,
        "Box.glb and Box.gltf differ ({} / {})",
        artifact("box_glb"),
        artifact("box_embedded")
    );
}

/// KHR_materials_emissive_strength: five cubes whose emission is multiplied by 1, 2, 4, 8
/// and 16 get brighter from left to right (until the display transform saturates them).
#[test]
fn emissive_strength_brightens_left_to_right() {
    let _one_device = one_device::one_at_a_time();
    let image = render(
        "EmissiveStrengthTest/glTF-Binary/EmissiveStrengthTest.glb",
        REST,
        "emissive",
    );
    let at = artifact("emissive");
    // Cube centres as fractions of the framed image (the model's own layout).
    let brightness: Vec<f32> = [0.194, 0.35, 0.506, 0.662, 0.818]
        .iter()
        .map(|&fx| mean_at(&image, fx, 0.435, 3).iter().sum())
        .collect();
    for pair in brightness.windows(2) {
        assert!(
            pair[1] > pair[0] + 3.0,
            "not brightening left to right: {brightness:?} ({at})"
        );
    }
}

/// Animated models move: the same file at two times renders differently, and at a full
/// period comes back to where it started.
#[test]
fn animations_move_the_models() {
    let _one_device = one_device::one_at_a_time();
    for (file, times, label) in [
        (
            "AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf",
            (0.0, 0.25),
            "anim_triangle",
        ),
        ("AnimatedCube/glTF/AnimatedCube.gltf", (0.0, 0.5), "anim_cube"),
        ("BoxAnimated/glTF-Binary/BoxAnimated.glb", (0.0, 1.5), "anim_box"),
        (
            "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
            (0.0, 1.0),
            "anim_morph",
        ),
        (
            "SimpleSkin/glTF-Embedded/SimpleSkin.gltf",
            (0.0, 1.0),
            "anim_skin",
        ),
        (
            "RiggedSimple/glTF-Binary/RiggedSimple.glb",
            (0.0, 1.0),
            "anim_rigged",
        ),
    ] {
        // A fixed framing (of the rest pose), so only the animation changes the picture.
        let shot = |time| Shot {
            orbit: Some((20.0, 15.0)),
            animation: Some(0),
            time,
        };
        let a = render(file, shot(times.0), &format!("{label}_a"));
        let b = render(file, shot(times.1), &format!("{label}_b"));
        let changed = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        assert!(
            changed > 200,
            "{file}: only {changed} pixels change between t={} and t={} ({} / {})",
            times.0,
            times.1,
            artifact(&format!("{label}_a")),
            artifact(&format!("{label}_b"))
        );
    }
}

/// The vertex shader's skinning and morphing against the twin: each model posed mid-animation
/// renders as the same pose deformed on the CPU and drawn as static meshes.
#[test]
fn deformations_match_the_cpu_twin() {
    let _one_device = one_device::one_at_a_time();
    for (file, time, label) in [
        ("SimpleSkin/glTF-Embedded/SimpleSkin.gltf", 1.5, "deform_skin"),
        ("RiggedSimple/glTF-Binary/RiggedSimple.glb", 1.2, "deform_rigged"),
        (
            "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
            1.0,
            "deform_morph",
        ),
        (
            "SimpleMorph/glTF-Embedded/SimpleMorph.gltf",
            0.0,
            "deform_simple_morph",
        ),
    ] {
        let shot = Shot {
            orbit: Some((20.0, 15.0)),
            animation: Some(0),
            time,
        };
        let mut scene = posed(file, shot);
        assert!(
            !scene.deformations.is_empty(),
            "{file}: no deformation at t={time}"
        );
        // A tiny static cube with the first deformed object's material: its draw sorts before
        // every deformed one (a pipeline without skin or morph code sorts first), so a
        // deformation found through the wrong draw shows.
        let first = scene.objects[scene.deformations[0].object].clone();
        scene.meshes.push(lightshow::scene::Mesh::cube(0.001));
        scene.objects.push(lightshow::scene::Object {
            mesh: scene.meshes.len() - 1,
            ..first
        });
        let mut twin = scene.clone();
        for d in std::mem::take(&mut twin.deformations) {
            let mesh = deform(&scene.meshes[scene.objects[d.object].mesh], &d);
            twin.meshes.push(mesh);
            twin.objects[d.object].mesh = twin.meshes.len() - 1;
        }
        let gpu = render_scene(file, &scene, time, label);
        let cpu = render_scene(file, &twin, time, &format!("{label}_twin"));
        // Both draw the same triangles, transformed in a different order (joint blend then
        // model on the GPU, pre-blended positions on the CPU): float rounding can move an edge
        // across a pixel centre, so a handful of edge pixels may differ; interiors must not.
        let diff: Vec<u8> = gpu
            .pixels()
            .zip(cpu.pixels())
            .map(|(a, b)| (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap())
            .collect();
        let outliers = diff.iter().filter(|&&d| d > 2).count();
        assert!(
            outliers <= 12,
            "{file}: {outliers} pixels differ by more than 2 codes from the CPU-deformed pose ({} / {})",
            artifact(label),
            artifact(&format!("{label}_twin"))
        );
        let moved = render(file, Shot { time: 0.0, ..shot }, &format!("{label}_rest"));
        let changed = moved.pixels().zip(gpu.pixels()).filter(|(p, q)| p != q).count();
        assert!(
            changed > 100 || time == 0.0,
            "{file}: the pose at t={time} looks like the rest pose"
        );
    }
}

/// Runs of consecutive indices where `filled` holds, as (first, last).
fn runs(filled: impl Iterator<Item = bool>) -> Vec<(u32, u32)> {
    let mut out: Vec<(u32, u32)> = Vec::new();
    let mut start = None;
    for (i, f) in filled.chain(std::iter::once(false)).enumerate() {
        match (f, start) {
            (true, None) => start = Some(i as u32),
            (false, Some(s)) => {
                out.push((s, i as u32 - 1));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// NormalTangentTest: in each pair the left sphere's shading comes from a normal map on
/// geometry without tangents (MikkTSpace generated), the right one's from geometry; they
/// match when the tangents and the map's +Y-green convention are right.
#[test]
fn normal_mapped_spheres_match_their_geometric_twins() {
    let _one_device = one_device::one_at_a_time();
    // Orthographic, so both spheres of a pair are seen along the same direction (in
    // perspective their reflections differ by the angle between them).
    let file = "NormalTangentTest/glTF-Binary/NormalTangentTest.glb";
    let mut scene = posed(file, REST);
    let camera = &mut scene.camera;
    let distance = (camera.eye - camera.target).length();
    camera.orthographic = Some(distance * (camera.fov_y / 2.0).tan());
    let image = render_scene(file, &scene, 0.0, "normal_tangent");
    let at = artifact("normal_tangent");
    let bg = image.get_pixel(0, 0).0;
    let lit = |x: u32, y: u32| (0..3).any(|c| image.get_pixel(x, y).0[c].abs_diff(bg[c]) > 6);
    // Tiles: 6 columns (three pairs) by 5 rows (the "Front" label under them is smaller).
    let columns = runs((0..WIDTH).map(|x| (0..HEIGHT).filter(|&y| lit(x, y)).count() > 30));
    let rows = runs((0..HEIGHT).map(|y| (0..WIDTH).filter(|&x| lit(x, y)).count() > 60));
    assert_eq!(
        columns.len(),
        6,
        "expected 6 tile columns, found {columns:?} ({at})"
    );
    assert!(rows.len() >= 5, "expected 5 tile rows, found {rows:?} ({at})");
    for pair in 0..3 {
        let (left, right) = (columns[2 * pair], columns[2 * pair + 1]);
        let width = (left.1 - left.0).min(right.1 - right.0);
        for &(top, bottom) in &rows[..5] {
            // Mean absolute difference over the tile's inner half (the sphere), per channel.
            let (mut sum, mut n) = (0.0f32, 0.0f32);
            for y in top + (bottom - top) / 4..bottom - (bottom - top) / 4 {
                for dx in width / 4..width - width / 4 {
                    let (a, b) = (
                        image.get_pixel(left.0 + dx, y).0,
                        image.get_pixel(right.0 + dx, y).0,
                    );
                    sum += (0..3).map(|c| a[c].abs_diff(b[c]) as f32).sum::<f32>() / 3.0;
                    n += 1.0;
                }
            }
            // Measured: 2.3-3.0 codes for the two dielectric pairs, 6.6-7.5 for the chrome pair
            // (a sharp reflection magnifies the map's 8-bit texels). With the green channel
            // read the wrong way: 7.7-22.5 and 31-62.
            let allowed = if pair == 2 { 12.0 } else { 5.0 };
            let difference = sum / n;
            assert!(
                difference < allowed,
                "pair {pair}, row at y={top}: the normal-mapped sphere differs from its twin by {difference:.1} codes on average ({at})"
            );
        }
    }
}

/// The models without a built-in pass/fail sign against goldens reviewed by eye (rendered on
/// lavapipe, each checked against the model's reference screenshot: see the issue note).
/// `LIGHTSHOW_BLESS=1` rewrites them after a deliberate change; look at them before
/// committing.
#[test]
fn models_without_a_sign_match_their_goldens() {
    let _one_device = one_device::one_at_a_time();
    let goldens = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/gltf");
    let bless = std::env::var("LIGHTSHOW_BLESS").is_ok_and(|v| v == "1");
    let mut failures = Vec::new();
    for (file, shot, name) in [
        (
            "AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb",
            REST,
            "AlphaBlendModeTest",
        ),
        (
            "AnimatedCube/glTF/AnimatedCube.gltf",
            Shot {
                orbit: Some((30.0, 20.0)),
                animation: Some(0),
                time: 0.4,
            },
            "AnimatedCube",
        ),
        (
            "Box/glTF-Binary/Box.glb",
            Shot {
                orbit: Some((30.0, 20.0)),
                ..REST
            },
            "Box",
        ),
        (
            "BoxTextured/glTF-Binary/BoxTextured.glb",
            Shot {
                orbit: Some((30.0, 20.0)),
                ..REST
            },
            "BoxTextured",
        ),
        (
            "BoxAnimated/glTF-Binary/BoxAnimated.glb",
            Shot {
                orbit: Some((20.0, 10.0)),
                animation: Some(0),
                time: 1.5,
            },
            "BoxAnimated",
        ),
        (
            "InterpolationTest/glTF-Binary/InterpolationTest.glb",
            Shot {
                animation: Some(0),
                time: 0.6,
                ..REST
            },
            "InterpolationTest",
        ),
        (
            "MeshPrimitiveModes/glTF-Embedded/MeshPrimitiveModes.gltf",
            REST,
            "MeshPrimitiveModes",
        ),
        (
            "OrientationTest/glTF-Binary/OrientationTest.glb",
            Shot {
                orbit: Some((35.0, 25.0)),
                ..REST
            },
            "OrientationTest",
        ),
        (
            "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
            REST,
            "SimpleSparseAccessor",
        ),
        (
            "TextureTransformTest/glTF/TextureTransformTest.gltf",
            REST,
            "TextureTransformTest",
        ),
    ] {
        let actual = render(file, shot, &format!("golden_{name}"));
        let path = goldens.join(format!("{name}.png"));
        if bless {
            std::fs::create_dir_all(&goldens).unwrap();
            actual.save(&path).unwrap();
            continue;
        }
        let expected = image::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .to_rgba8();
        // 2 codes, and up to 0.5% of pixels beyond: lavapipe is deterministic for one Mesa
        // and LLVM build; the margin admits other builds' float rounding and the odd edge
        // pixel whose coverage flips. A wrong texture, transform or material moves far more.
        let outliers = actual
            .pixels()
            .zip(expected.pixels())
            .filter(|(a, b)| (0..3).any(|c| a.0[c].abs_diff(b.0[c]) > 2))
            .count();
        if outliers > (WIDTH * HEIGHT / 200) as usize {
            let diff = RgbaImage::from_fn(WIDTH, HEIGHT, |x, y| {
                let (a, b) = (actual.get_pixel(x, y).0, expected.get_pixel(x, y).0);
                let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
                image::Rgba([d.saturating_mul(8), 0, 0, 255])
            });
            let diff_path = artifacts().join(format!("golden_{name}_difference.png"));
            diff.save(&diff_path).unwrap();
            failures.push(format!(
                "{name}: {outliers} pixels over 2 codes (expected {}, actual {}, difference {})",
                path.display(),
                artifact(&format!("golden_{name}")),
                diff_path.display()
            ));
        }
    }
    assert!(failures.is_empty(), "goldens differ:\n{}", failures.join("\n"));
}

/// SpecularTest as its README says it must look: each texture row draws as the factor row
/// above it (row 2 as 1, 4 as 3, 6 as 5: the textures hold the factors' values, and row 2's
/// purple RGB must not be read), and the first row's first sphere is perfectly black. The
/// spheres lie on the file's grid: row 1's nodes give the columns, rows are 0.11 apart.
#[test]
fn specular_test_texture_rows_match_their_factor_rows() {
    let _one_device = one_device::one_at_a_time();
    let file = "SpecularTest/glTF-Binary/SpecularTest.glb";
    let scene = posed(file, REST);
    // Large enough that each sphere's cell of the maps' grid is sampled at full resolution
    // (at 320×240 the mip chain blends neighbouring cells into a sphere), and isotropic, as
    // `lightshow render` filters on lavapipe: its anisotropic filtering speckles these
    // spheres (the known defects behind `render::default_anisotropy`).
    let image = render_scene_sized(file, &scene, 0.0, "specular_test", (4 * WIDTH, 4 * HEIGHT), 1.0);
    let at = artifact("specular_test");
    let place = |prefix: &str| -> Vec<glam::Vec3> {
        let mut p: Vec<glam::Vec3> = scene
            .objects
            .iter()
            .filter(|o| scene.materials[o.material].name.starts_with(prefix))
            .map(|o| o.transform.w_axis.truncate())
            .collect();
        p.sort_by(|a, b| a.x.total_cmp(&b.x));
        p
    };
    let (row1, row3) = (place("M1."), place("M3."));
    assert_eq!((row1.len(), row3.len()), (5, 5), "five spheres a row");
    for (a, b) in row1.iter().zip(&row3) {
        assert!(
            (*a - *b - glam::Vec3::new(0.0, 0.22, 0.0)).length() < 1e-5,
            "the grid"
        );
    }
    let view_proj = scene.camera.projection(WIDTH as f32 / HEIGHT as f32) * scene.camera.view();
    let pixel = |p: glam::Vec3| {
        let ndc = view_proj.project_point3(p);
        ((ndc.x + 1.0) / 2.0, (ndc.y + 1.0) / 2.0)
    };
    let radius = (
        pixel(row1[0] + glam::Vec3::new(0.04, 0.0, 0.0)).0 - pixel(row1[0]).0,
        pixel(row1[0]).1 - pixel(row1[0] + glam::Vec3::new(0.0, 0.04, 0.0)).1,
    );
    // Near normal incidence (0.35 of a radius up and left of the centre, where the sky is
    // reflected: the centre holds the headlight's highlight, which lands on another pixel
    // of each row's tessellation) and near grazing (0.8 of a radius to the left), as mean
    // colours of 3×3 windows.
    let samples = |row: usize, column: usize| {
        let centre = row1[column] - glam::Vec3::new(0.0, 0.11 * (row - 1) as f32, 0.0);
        let (fx, fy) = pixel(centre);
        [
            mean_at(&image, fx - 0.35 * radius.0, fy - 0.35 * radius.1, 1),
            mean_at(&image, fx - 0.8 * radius.0, fy, 1),
        ]
    };
    let mut worst = 0.0f32;
    // The colour rows near normal incidence only: towards the silhouette the maps' UVs
    // change fast and trilinear filtering blends in the grid's neighbouring cells (row 6's
    // fourth sphere then differs by 3.1 codes). The weight row near grazing too, where its
    // weight is f90. 3 codes: the maps hold the factors as 8-bit texels (13/255 for
    // 0.051269), and the rows are different meshes, so their normals differ slightly.
    for (texture_row, factor_row, points) in [(2, 1, 2), (4, 3, 1), (6, 5, 1)] {
        for column in 0..5 {
            let (t, f) = (samples(texture_row, column), samples(factor_row, column));
            let (t, f) = (&t[..points], &f[..points]);
            for (a, b) in t.iter().zip(f) {
                for c in 0..3 {
                    worst = worst.max((a[c] - b[c]).abs());
                }
            }
            assert!(
                t.iter()
                    .zip(f)
                    .all(|(a, b)| (0..3).all(|c| (a[c] - b[c]).abs() <= 3.0)),
                "row {texture_row} sphere {column} {t:?}, row {factor_row}'s {f:?} ({at})"
            );
        }
    }
    eprintln!("largest row difference: {worst} codes");
    let black = samples(1, 0);
    assert!(
        black.iter().all(|m| m.iter().all(|&c| c == 0.0)),
        "the first sphere is not black: {black:?} ({at})"
    );
    // And the rows differ along their length (the maps are read at all).
    let (first, last) = (samples(2, 0)[1], samples(2, 4)[1]);
    assert!(
        last.iter().sum::<f32>() > first.iter().sum::<f32>() + 30.0,
        "row 2 does not brighten: {first:?} to {last:?} ({at})"
    );
}

/// ClearCoatTest as its README reads: the middle column is the outer two combined, and "if
/// the center column appears to have exactly the same reflections as the left column" the
/// coat is not applied. With every coat's factor set to 0 (as a viewer without the
/// extension draws it), each row's coated sample must change markedly, and nothing else may
/// change at all: the coat is applied exactly where the file puts one.
#[test]
fn clear_coat_test_coats_exactly_its_coated_column() {
    let _one_device = one_device::one_at_a_time();
    let file = "ClearCoatTest/glTF-Binary/ClearCoatTest.glb";
    let size = (2 * WIDTH, 2 * HEIGHT);
    let scene = posed(file, REST);
    let coated = render_scene_sized(file, &scene, 0.0, "clear_coat_test", size, 1.0);
    let mut uncoated_scene = scene.clone();
    for m in &mut uncoated_scene.materials {
        m.clearcoat.factor = 0.0;
    }
    let uncoated = render_scene_sized(file, &uncoated_scene, 0.0, "clear_coat_test_off", size, 1.0);
    let at = artifact("clear_coat_test");
    let view_proj = scene.camera.projection(size.0 as f32 / size.1 as f32) * scene.camera.view();
    let mut rows = 0;
    for object in &scene.objects {
        let name = &scene.materials[object.material].name;
        let centre = object.transform.w_axis.truncate();
        let ndc = view_proj.project_point3(centre);
        let (fx, fy) = ((ndc.x + 1.0) / 2.0, (ndc.y + 1.0) / 2.0);
        let a = mean_at(&coated, fx, fy, 12);
        let b = mean_at(&uncoated, fx, fy, 12);
        let change: f32 = (0..3).map(|c| (a[c] - b[c]).abs()).sum();
        if name.ends_with("_Coated") {
            eprintln!("{name}: {change:.1} codes");
            rows += 1;
            assert!(
                change > 6.0,
                "{name}: the coat changes its sample by only {change} codes ({at})"
            );
        }
    }
    assert_eq!(rows, 6, "six rows of coated samples");
    // Every pixel outside the coated samples is untouched.
    let coated_only: Vec<(u32, u32)> = coated
        .enumerate_pixels()
        .zip(uncoated.pixels())
        .filter(|((_, _, a), b)| a != b)
        .map(|((x, y, _), _)| (x, y))
        .collect();
    let columns: Vec<f32> = scene
        .objects
        .iter()
        .filter(|o| scene.materials[o.material].name.ends_with("_Coated"))
        .map(|o| (view_proj.project_point3(o.transform.w_axis.truncate()).x + 1.0) / 2.0 * size.0 as f32)
        .collect();
    let (left, right) = columns
        .iter()
        .fold((f32::MAX, f32::MIN), |(l, r), &x| (l.min(x), r.max(x)));
    let half_width = size.0 as f32 / 10.0;
    let stray = coated_only
        .iter()
        .filter(|&&(x, _)| (x as f32) < left - half_width || (x as f32) > right + half_width)
        .count();
    assert_eq!(
        stray, 0,
        "{stray} pixels changed outside the coated column ({at})"
    );
}
