//! Mirror cases: a stencil mirror's image against a direct render of the scene transformed
//! by the mirror matrix (winding flipped, lights mirrored too), what lies behind the mirror
//! kept out of it (by clip distance and by the oblique near plane), facing mirrors nesting
//! exactly N images at depth N, and fog in a mirror measured over the whole path.

use glam::{Mat4, Vec3, Vec4};
use image::RgbaImage;

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::reference::raster::{FlatTriangle, rasterize};
use lightshow::reference::tonemap::display;
use lightshow::render::{
    FramePlan, MirrorClipping, OffscreenTarget, SceneRenderer, View, Viewport, mirror_matrix_of,
    screen_bounds,
};
use lightshow::scene::{
    Attenuation, Camera, Fog, FogDistance, FogMode, HeightFog, Light, LightKind, Material, Mesh, Mirror,
    Object, Reflections, Scene, ShadingModel, Tonemap, checker_texture,
};

const SIZE: (u32, u32) = (96, 72);

/// The HDR image of a frame, row-major linear RGBA.
type Hdr = Vec<[f32; 4]>;

/// A mirror on the wall at z = −3 facing the room, slightly green.
fn wall_mirror() -> Mirror {
    Mirror {
        tint: Vec3::new(0.85, 0.95, 0.88),
        absorption: 0.1,
        ..Mirror::rectangle("wall", Vec3::new(0.0, 1.3, -3.0), Vec3::X * 1.8, Vec3::Y * 1.1)
    }
}

/// A lit room in front of the mirror: a checkered floor, a glossy cube and a plain one, a
/// point light and a sun, seen from the front and to the side. Nothing stands between the
/// camera and the mirror, so the mirror shows wherever its outline lands.
fn room(mirrors: Vec<Mirror>, fog: Fog) -> Scene {
    Scene {
        meshes: vec![Mesh::plane(12.0, 6.0), Mesh::cube(1.0)],
        textures: vec![checker_texture(
            "floor",
            64,
            8,
            [220, 220, 200, 255],
            [60, 70, 110, 255],
        )],
        materials: vec![
            Material::textured(0),
            Material {
                specular: Vec3::splat(0.6),
                shininess: 25.0,
                ..Material::coloured(Vec4::new(0.8, 0.25, 0.1, 1.0))
            },
            Material::coloured(Vec4::new(0.15, 0.4, 0.8, 1.0)),
            Material {
                shading: ShadingModel::Unlit,
                ..Material::coloured(Vec4::new(1.0, 0.0, 1.0, 1.0))
            },
        ],
        objects: vec![
            Object {
                mesh: 0,
                material: 0,
                transform: Mat4::from_translation(Vec3::new(0.0, 0.0, 3.0)),
            },
            Object {
                mesh: 1,
                material: 1,
                transform: Mat4::from_translation(Vec3::new(-2.0, 0.5, 1.2)) * Mat4::from_rotation_y(0.5),
            },
            Object {
                mesh: 1,
                material: 2,
                transform: Mat4::from_translation(Vec3::new(2.2, 0.4, 0.8))
                    * Mat4::from_scale(Vec3::splat(0.8))
                    * Mat4::from_rotation_y(-0.3),
            },
        ],
        camera: Camera {
            eye: Vec3::new(0.8, 1.4, 1.0),
            target: Vec3::new(-0.2, 1.1, -3.0),
            up: Vec3::Y,
            fov_y: 55f32.to_radians(),
            near: 0.1,
            far: 60.0,
            orthographic: None,
        },
        lights: vec![
            Light {
                name: "ambient".into(),
                colour: Vec3::splat(0.08),
                kind: LightKind::Ambient,
                range: None,
            },
            Light {
                name: "sun".into(),
                colour: Vec3::splat(0.6),
                kind: LightKind::Directional {
                    direction: Vec3::new(0.4, 1.0, 0.7),
                },
                range: None,
            },
            Light {
                name: "bulb".into(),
                colour: Vec3::new(0.9, 0.7, 0.5),
                kind: LightKind::Point {
                    position: Vec3::new(-1.5, 2.0, 0.5),
                    attenuation: Attenuation {
                        constant: 1.0,
                        linear: 0.2,
                        quadratic: 0.1,
                    },
                },
                range: None,
            },
        ],
        background: [0.1, 0.12, 0.15, 1.0],
        tonemap: Tonemap::None,
        fog,
        mirrors,
        reflections: Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    }
}

/// `scene` with every object and light moved by `m` (no mirrors): what the mirror shows,
/// drawn directly (with the winding flipped, since `m` reverses it).
fn mirrored(scene: &Scene, m: Mat4) -> Scene {
    let mut out = scene.clone();
    out.mirrors.clear();
    for object in &mut out.objects {
        object.transform = m * object.transform;
    }
    for light in &mut out.lights {
        light.kind = match light.kind {
            LightKind::Directional { direction } => LightKind::Directional {
                direction: m.transform_vector3(direction),
            },
            LightKind::Point {
                position,
                attenuation,
            } => LightKind::Point {
                position: m.transform_point3(position),
                attenuation,
            },
            other => other,
        };
    }
    out
}

/// Renders `views` (the scene's camera when empty) of `scene` with `plan`, returning the HDR
/// image and the displayed one.
fn render(
    ctx: &GpuContext,
    renderer: &mut SceneRenderer,
    scene: &Scene,
    plan: &FramePlan,
) -> Result<(Hdr, RgbaImage)> {
    let mut slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, SIZE.0, SIZE.1)?)?;
    let (image, _) = renderer.render(ctx, scene, plan, &mut slot)?;
    Ok((slot.target().hdr_pixels().expect("made with HDR readback"), image))
}

/// Which pixels `mirror` covers in the camera's view, and which of them are certain (not
/// within a sub-pixel step of its outline), by the reference rasterizer.
fn mirror_mask(ctx: &GpuContext, scene: &Scene, mirror: &Mirror) -> (Vec<bool>, Vec<bool>) {
    let vp = View::of_camera(&scene.camera, SIZE.0, SIZE.1).view_projection();
    let ndc: Vec<Vec3> = mirror.outline.iter().map(|p| vp.project_point3(*p)).collect();
    let triangles: Vec<FlatTriangle> = (1..ndc.len() - 1)
        .map(|i| FlatTriangle {
            positions: [ndc[0], ndc[i], ndc[i + 1]],
            colour: [255; 4],
        })
        .collect();
    let raster = rasterize(
        SIZE.0,
        SIZE.1,
        [0, 0, 0, 255],
        &triangles,
        false,
        ctx.capabilities().sub_pixel_precision_bits,
    );
    let inside = raster.image.pixels().map(|p| p[0] == 255).collect();
    (inside, raster.certain)
}

fn displayed(hdr: &[[f32; 4]]) -> RgbaImage {
    RgbaImage::from_fn(SIZE.0, SIZE.1, |x, y| {
        image::Rgba(display(Tonemap::None, Vec4::from(hdr[(y * SIZE.0 + x) as usize])))
    })
}

/// The mirror image of `scene` against its twin: outside the mirror the scene without it,
/// inside the reflectance times the direct render of the mirrored scene.
fn equivalence(
    ctx: &GpuContext,
    scene: &Scene,
    plan: &FramePlan,
    excluded_behind: &[usize],
) -> Result<CaseOutput> {
    let mirror = &scene.mirrors[0];
    let mut renderer = SceneRenderer::with_anisotropy(ctx, scene, 1.0)?;
    let (actual_hdr, actual) = render(ctx, &mut renderer, scene, plan)?;
    let plain = Scene {
        mirrors: Vec::new(),
        ..scene.clone()
    };
    let (plain_hdr, _) = render(ctx, &mut renderer, &plain, &FramePlan::camera())?;
    // The mirrored scene, minus what lies behind the mirror (the mirror must not show it).
    let mut direct_scene = mirrored(scene, mirror_matrix_of(mirror));
    for &o in excluded_behind {
        direct_scene.objects[o].transform = Mat4::from_translation(Vec3::splat(1e4));
    }
    let flipped = View::of_camera(&scene.camera, SIZE.0, SIZE.1).with_front_face_flipped();
    let (direct_hdr, _) = if scene.reflections.cheap_shading {
        // Reflections shaded per vertex: the direct render's materials are Gouraud too.
        for material in &mut direct_scene.materials {
            if matches!(material.shading, ShadingModel::Phong | ShadingModel::BlinnPhong) {
                material.shading = ShadingModel::Gouraud;
            }
        }
        let mut gouraud = SceneRenderer::with_anisotropy(ctx, &direct_scene, 1.0)?;
        render(ctx, &mut gouraud, &direct_scene, &FramePlan::views(vec![flipped]))?
    } else {
        render(
            ctx,
            &mut renderer,
            &direct_scene,
            &FramePlan::views(vec![flipped]),
        )?
    };
    let (inside, certain) = mirror_mask(ctx, scene, mirror);
    let reflectance = mirror.reflectance();
    let expected_hdr: Hdr = (0..actual_hdr.len())
        .map(|i| {
            if inside[i] {
                let d = Vec4::from(direct_hdr[i]);
                (d.truncate() * reflectance).extend(d.w).to_array()
            } else {
                plain_hdr[i]
            }
        })
        .collect();
    let inside_count = inside.iter().filter(|&&m| m).count();
    let mut out = CaseOutput::images(
        displayed(&expected_hdr),
        actual,
        Tolerance {
            max_channel_error: 2,
            max_outliers: inside_count / 100,
        },
    );
    out.certain = Some(certain);
    out.checks.push(Check::at_least(
        "pixels_inside_the_mirror",
        inside_count as f64,
        f64::from(SIZE.0 * SIZE.1) / 8.0,
    ));
    let reflected_differs = (0..actual_hdr.len())
        .filter(|&i| inside[i] && plain_hdr[i] != actual_hdr[i])
        .count();
    out.checks.push(Check::at_least(
        "mirror_pixels_unlike_the_wall_behind",
        reflected_differs as f64,
        inside_count as f64 * 0.9,
    ));
    out.notes.push(
        "expected: the scene without its mirror, and inside it the mirrored scene times the tint".into(),
    );
    Ok(out)
}

/// A mirror on screen with its back to the camera: it must show nothing (the scene behind
/// it stays as it is).
fn back_turned_mirror() -> Mirror {
    Mirror::rectangle(
        "back turned",
        Vec3::new(1.6, 1.0, -1.6),
        -Vec3::Z * 0.5,
        Vec3::Y * 0.5,
    )
}

pub(super) fn equivalent_to_the_mirrored_scene(ctx: &GpuContext) -> Result<CaseOutput> {
    let scene = room(vec![wall_mirror(), back_turned_mirror()], Fog::none());
    let mut out = equivalence(ctx, &scene, &FramePlan::camera(), &[])?;
    let view = View::of_camera(&scene.camera, SIZE.0, SIZE.1);
    let full = Viewport {
        x: 0,
        y: 0,
        width: SIZE.0,
        height: SIZE.1,
    };
    let on_screen = screen_bounds(&scene.mirrors[1], &view, full, full).is_some();
    let from_behind = scene.mirrors[1].plane().dot(scene.camera.eye.extend(1.0)) < 0.0;
    out.checks.push(Check::equals(
        "back_turned_mirror_on_screen_from_behind",
        f64::from(u8::from(on_screen && from_behind)),
        1.0,
    ));
    Ok(out)
}

pub(super) fn cheap_shading(ctx: &GpuContext) -> Result<CaseOutput> {
    // Reflections shaded per vertex: the mirror shows the mirrored scene with its Phong
    // materials drawn Gouraud, and the camera's view keeps Phong.
    let mut scene = room(vec![wall_mirror()], Fog::none());
    scene.reflections.cheap_shading = true;
    equivalence(ctx, &scene, &FramePlan::camera(), &[])
}

/// The room with a magenta box behind the mirror, in front of the reflected camera.
fn with_box_behind() -> (Scene, usize) {
    let mut scene = room(vec![wall_mirror()], Fog::none());
    scene.objects.push(Object {
        mesh: 1,
        material: 3,
        transform: Mat4::from_translation(Vec3::new(0.2, 1.2, -4.2))
            * Mat4::from_scale(Vec3::new(1.5, 1.0, 0.8)),
    });
    let index = scene.objects.len() - 1;
    (scene, index)
}

fn clip_behind(ctx: &GpuContext, clipping: MirrorClipping) -> Result<CaseOutput> {
    let (scene, behind) = with_box_behind();
    let plan = FramePlan {
        mirror_clipping: clipping,
        ..FramePlan::camera()
    };
    let mut out = equivalence(ctx, &scene, &plan, &[behind])?;
    let (inside, _) = mirror_mask(ctx, &scene, &scene.mirrors[0]);
    let magenta = out
        .actual
        .pixels()
        .zip(&inside)
        .filter(|(p, m)| **m && p[0] > 150 && p[2] > 150 && p[1] < 90)
        .count();
    out.checks
        .push(Check::equals("magenta_pixels_in_the_mirror", magenta as f64, 0.0));
    Ok(out)
}

pub(super) fn clip_behind_by_clip_distance(ctx: &GpuContext) -> Result<CaseOutput> {
    if !ctx.capabilities().shader_clip_distance {
        return Err(lightshow::Error::Unsupported {
            device: ctx.device_info().name.clone(),
            what: "shaderClipDistance".into(),
        }
        .into());
    }
    clip_behind(ctx, MirrorClipping::Auto)
}

pub(super) fn clip_behind_by_oblique_near_plane(ctx: &GpuContext) -> Result<CaseOutput> {
    clip_behind(ctx, MirrorClipping::ObliqueNearPlane)
}

pub(super) fn fogged_by_the_whole_path(ctx: &GpuContext) -> Result<CaseOutput> {
    // Radial exponential fog and a ground layer: the reflected eye makes the distance the
    // whole path, and a vertical mirror keeps heights, so the direct render of the mirrored
    // scene with the same fog is the twin.
    let fog = Fog {
        colour: Vec3::new(0.5, 0.52, 0.55),
        mode: FogMode::Exp { density: 0.08 },
        distance: FogDistance::Radial,
        height: Some(HeightFog {
            density: 0.4,
            falloff: 1.5,
            base: 0.0,
            top: None,
        }),
        volumes: Vec::new(),
    };
    equivalence(ctx, &room(vec![wall_mirror()], fog), &FramePlan::camera(), &[])
}

/// Two mirrors facing each other across z = ±3, each in an unlit frame (red behind A, blue
/// behind B), seen from between them looking into A, recursing `depth` levels.
fn corridor(depth: u32) -> Scene {
    let frame = |colour: Vec4| Material {
        shading: ShadingModel::Unlit,
        ..Material::coloured(colour)
    };
    let tint = Vec3::new(0.8, 1.0, 0.8);
    let mirror = |name: &str, z: f32, right: Vec3| Mirror {
        tint,
        absorption: 0.0,
        ..Mirror::rectangle(name, Vec3::new(0.0, 1.5, z), right, Vec3::Y)
    };
    Scene {
        meshes: vec![Mesh::cube(1.0)],
        textures: Vec::new(),
        materials: vec![
            frame(Vec4::new(1.0, 0.0, 0.0, 1.0)),
            frame(Vec4::new(0.0, 0.0, 1.0, 1.0)),
        ],
        objects: vec![
            Object {
                mesh: 0,
                material: 0,
                transform: Mat4::from_translation(Vec3::new(0.0, 1.5, -3.1))
                    * Mat4::from_scale(Vec3::new(4.4, 4.4, 0.1)),
            },
            Object {
                mesh: 0,
                material: 1,
                transform: Mat4::from_translation(Vec3::new(0.0, 1.5, 3.1))
                    * Mat4::from_scale(Vec3::new(4.4, 4.4, 0.1)),
            },
        ],
        camera: Camera {
            eye: Vec3::new(0.35, 1.5, 1.0),
            target: Vec3::new(0.0, 1.5, -3.0),
            up: Vec3::Y,
            fov_y: 70f32.to_radians(),
            near: 0.05,
            far: 200.0,
            orthographic: None,
        },
        lights: Vec::new(),
        background: [0.15, 0.15, 0.15, 1.0],
        tonemap: Tonemap::None,
        fog: Fog::none(),
        mirrors: vec![mirror("A", -3.0, Vec3::X), mirror("B", 3.0, -Vec3::X)],
        reflections: Reflections {
            depth,
            ..Reflections::default()
        },
        environment: None,
        deformations: Vec::new(),
    }
}

/// What a corridor pixel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Marker {
    Red,
    Blue,
    /// The last level's opaque tint.
    Tint,
    Other,
}

fn marker(p: [f32; 4]) -> Marker {
    let [r, g, b, _] = p;
    if r > 3.0 * g.max(b) && r > 0.05 {
        Marker::Red
    } else if b > 3.0 * r.max(g) && b > 0.05 {
        Marker::Blue
    } else if g > 0.6 && g >= r && g >= b {
        Marker::Tint
    } else {
        Marker::Other
    }
}

const CORRIDOR: (u32, u32) = (160, 120);

fn recursion(ctx: &GpuContext, depth: u32) -> Result<CaseOutput> {
    let scene = corridor(depth);
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let target = OffscreenTarget::with_hdr_readback(ctx, CORRIDOR.0, CORRIDOR.1)?;
    let mut slot = renderer.new_slot(ctx, target)?;
    let (image, report) = renderer.render(ctx, &scene, &FramePlan::camera(), &mut slot)?;
    let hdr = slot.target().hdr_pixels().expect("made with HDR readback");
    // From the left edge along the middle row to the last level's tint: a frame per level
    // (red, blue, red, ...), then the tint.
    let (w, h) = CORRIDOR;
    let row = h / 2;
    let mut runs: Vec<Marker> = Vec::new();
    for x in 0..w {
        let m = marker(hdr[(row * w + x) as usize]);
        if m != Marker::Other && runs.last() != Some(&m) {
            runs.push(m);
        }
        if m == Marker::Tint {
            break;
        }
    }
    let frames = runs
        .iter()
        .filter(|m| matches!(m, Marker::Red | Marker::Blue))
        .count();
    let alternating = runs
        .iter()
        .filter(|m| **m != Marker::Tint)
        .enumerate()
        .all(|(i, m)| *m == if i % 2 == 0 { Marker::Red } else { Marker::Blue });
    let mirror_passes = report
        .passes
        .iter()
        .filter(|p| p.name.starts_with("mirror "))
        .count();
    let mut out = CaseOutput::images(image.clone(), image, Tolerance::EXACT);
    out.checks.extend([
        Check::equals("nested_frames", frames as f64, f64::from(depth + 1)),
        Check::equals("frames_alternate_red_blue", f64::from(u8::from(alternating)), 1.0),
        Check::equals(
            "innermost_is_the_last_levels_tint",
            f64::from(u8::from(runs.last() == Some(&Marker::Tint))),
            1.0,
        ),
        // Each level enters and leaves one mirror: a mark pass and a surface pass.
        Check::equals("mirror_passes", mirror_passes as f64, f64::from(2 * depth)),
    ]);
    out.notes
        .push(format!("markers along the middle row, edge to centre: {runs:?}"));
    Ok(out)
}

pub(super) fn recursion_depth_0(ctx: &GpuContext) -> Result<CaseOutput> {
    recursion(ctx, 0)
}

pub(super) fn recursion_depth_1(ctx: &GpuContext) -> Result<CaseOutput> {
    recursion(ctx, 1)
}

pub(super) fn recursion_depth_2(ctx: &GpuContext) -> Result<CaseOutput> {
    recursion(ctx, 2)
}

pub(super) fn recursion_depth_3(ctx: &GpuContext) -> Result<CaseOutput> {
    recursion(ctx, 3)
}
