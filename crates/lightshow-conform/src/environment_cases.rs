//! Environment mapping and refraction cases: a chrome sphere in a six-colour cube map (each
//! face hit along its axis), an equirectangular image resampled into a cube, a captured cube
//! against six direct renders, refraction through tilted slabs (Snell, Schlick, total
//! internal reflection), and the classic sphere map made and looked up.

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use image::RgbaImage;

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::{Access, GpuContext, Image, Readback, SyncState};
use lightshow::graph::{FrameGraph, GraphCache, QueueType};
use lightshow::reference::environment::{
    cube_direction, equirect_uv, refraction_split, sphere_map_direction, sphere_map_uv,
};
use lightshow::reference::texture::{TextureLevel, cube_face, sample_bilinear};
use lightshow::reference::tonemap::display;
use lightshow::render::{CubeFace, FramePlan, HDR_FORMAT, OffscreenTarget, SceneRenderer, View};
use lightshow::sampling::{AddressMode, SamplerDesc};
use lightshow::scene::{
    Attenuation, Camera, Environment, EnvironmentLookup, EnvironmentSource, Fog, Light, LightKind, Material,
    Mesh, Object, Reflections, Scene, ShadingModel, SphereMap, Texture, TextureEncoding, TexturePixels,
    Tonemap, UpAxis,
};

/// Linear colours of the six faces, +X … −Z.
const FACE_COLOURS: [Vec3; 6] = [
    Vec3::new(0.9, 0.1, 0.1),
    Vec3::new(0.1, 0.8, 0.8),
    Vec3::new(0.1, 0.85, 0.1),
    Vec3::new(0.8, 0.1, 0.8),
    Vec3::new(0.1, 0.1, 0.9),
    Vec3::new(0.85, 0.85, 0.1),
];

const FACE_SIDE: u32 = 64;

pub(super) fn float_texture(
    name: &str,
    width: u32,
    height: u32,
    texel: impl Fn(u32, u32) -> [f32; 4],
) -> Texture {
    Texture {
        name: name.into(),
        pixels: TexturePixels::Rgba32F(std::sync::Arc::new(image::Rgba32FImage::from_fn(
            width,
            height,
            |x, y| image::Rgba(texel(x, y)),
        ))),
        encoding: TextureEncoding::Linear,
        sampler: lightshow::scene::DEFAULT_SAMPLER,
    }
}

/// Six solid faces in [`FACE_COLOURS`].
fn solid_faces() -> Vec<Texture> {
    FACE_COLOURS
        .iter()
        .enumerate()
        .map(|(i, c)| {
            float_texture(&format!("face {i}"), FACE_SIDE, FACE_SIDE, |_, _| {
                c.extend(1.0).to_array()
            })
        })
        .collect()
}

/// Six faces holding their direction as colour, (d + 1)/2, at each texel's centre: a smooth
/// environment whose exact value along any direction is known.
pub(super) fn direction_faces() -> Vec<Texture> {
    (0..6)
        .map(|face| {
            float_texture(&format!("face {face}"), FACE_SIDE, FACE_SIDE, |x, y| {
                let (s, t) = (
                    (x as f32 + 0.5) / FACE_SIDE as f32,
                    (y as f32 + 0.5) / FACE_SIDE as f32,
                );
                direction_colour(cube_direction(face, s, t)).to_array()
            })
        })
        .collect()
}

pub(super) fn direction_colour(d: Vec3) -> Vec4 {
    ((d.normalize() + Vec3::ONE) / 2.0).extend(1.0)
}

/// A scene of `objects` (meshes: 0 a sphere, 1 a unit square facing +Z) under a camera on
/// +Z, in `environment` made from `textures`.
pub(super) fn env_scene(
    textures: Vec<Texture>,
    environment: Environment,
    materials: Vec<Material>,
    objects: Vec<Object>,
) -> Scene {
    Scene {
        meshes: vec![Mesh::sphere(1.0, 96, 48), Mesh::plane(1.0, 1.0)],
        textures,
        materials,
        objects,
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 3.2),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 45f32.to_radians(),
            near: 0.1,
            far: 50.0,
            orthographic: None,
        },
        lights: vec![Light {
            name: "sun".into(),
            colour: Vec3::splat(0.5),
            kind: LightKind::Directional { direction: Vec3::Y },
            range: None,
        }],
        background: [0.0, 0.0, 0.0, 1.0],
        tonemap: Tonemap::None,
        fog: Fog::none(),
        mirrors: Vec::new(),
        reflections: Reflections::default(),
        environment: Some(environment),
        deformations: Vec::new(),
    }
}

fn faces_environment() -> Environment {
    Environment {
        source: EnvironmentSource::Faces([0, 1, 2, 3, 4, 5]),
        size: FACE_SIDE,
        sphere_map: None,
        up: UpAxis::Y,
        background: false,
    }
}

/// A material that shows only the environment (unlit black, fully reflective).
fn chrome(lookup: EnvironmentLookup) -> Material {
    Material {
        shading: ShadingModel::Unlit,
        reflectivity: 1.0,
        environment_lookup: lookup,
        ..Material::coloured(Vec4::new(0.0, 0.0, 0.0, 1.0))
    }
}

pub(super) const SIZE: u32 = 96;

/// Where the ray through pixel (x, y) of `scene`'s camera hits the unit sphere at the origin:
/// the point and the ray's direction.
pub(super) fn sphere_hit(scene: &Scene, x: f32, y: f32) -> Option<(Vec3, Vec3)> {
    let camera = &scene.camera;
    let inverse = (camera.projection(1.0) * camera.view()).inverse();
    let far = inverse.project_point3(Vec3::new(
        2.0 * x / SIZE as f32 - 1.0,
        2.0 * y / SIZE as f32 - 1.0,
        1.0,
    ));
    let (o, d) = (camera.eye, (far - camera.eye).normalize());
    let b = o.dot(d);
    let disc = b * b - (o.dot(o) - 1.0);
    (disc > 0.0).then(|| (o + d * (-b - disc.sqrt()), d))
}

/// Mesh 0 (the unit sphere) with material 0 at the origin, the only object of most cases.
pub(super) fn unit_sphere() -> Vec<Object> {
    vec![Object {
        mesh: 0,
        material: 0,
        transform: Mat4::IDENTITY,
    }]
}

/// The chrome sphere's reflection direction at pixel (x, y), if the ray hits it.
fn reflection_at(scene: &Scene, x: f32, y: f32) -> Option<Vec3> {
    let (p, d) = sphere_hit(scene, x, y)?;
    let n = p.normalize();
    Some(d - 2.0 * n.dot(d) * n)
}

/// Renders `scene` at SIZE² and returns the displayed image and the HDR one.
pub(super) fn render(ctx: &GpuContext, scene: &Scene) -> Result<(RgbaImage, Vec<[f32; 4]>, SceneRenderer)> {
    let mut renderer = SceneRenderer::with_anisotropy(ctx, scene, 1.0)?;
    let mut slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, SIZE, SIZE)?)?;
    let (image, _) = renderer.render(ctx, scene, &FramePlan::camera(), &mut slot)?;
    Ok((image, slot.target().hdr_pixels().expect("HDR readback"), renderer))
}

pub(super) fn to_display(c: Vec4) -> [u8; 4] {
    display(Tonemap::None, c)
}

pub(super) fn cube_orientation(ctx: &GpuContext) -> Result<CaseOutput> {
    // A chrome sphere in a cube map of six solid colours: every pixel shows the face its
    // reflected direction selects by the spec's table. Directions within 1.5 texels of a
    // face's edge (where seamless filtering blends faces) and silhouettes are skipped.
    let scene = env_scene(
        solid_faces(),
        faces_environment(),
        vec![chrome(EnvironmentLookup::Cube)],
        unit_sphere(),
    );
    let (actual, _, _) = render(ctx, &scene)?;
    let margin = 1.0 - 3.0 / FACE_SIDE as f32;
    let face_at = |x: f32, y: f32| -> Option<usize> {
        let r = reflection_at(&scene, x, y)?;
        let (face, s, t) = cube_face(r)?;
        let inner = (2.0 * s - 1.0).abs() < margin && (2.0 * t - 1.0).abs() < margin;
        inner.then_some(face)
    };
    let mut certain = vec![false; (SIZE * SIZE) as usize];
    let mut seen = [0usize; 6];
    let expected = RgbaImage::from_fn(SIZE, SIZE, |x, y| {
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let Some(r) = reflection_at(&scene, cx, cy) else {
            let near = [(-0.5, 0.0), (0.5, 0.0), (0.0, -0.5), (0.0, 0.5)]
                .iter()
                .any(|&(dx, dy)| sphere_hit(&scene, cx + dx, cy + dy).is_some());
            certain[(y * SIZE + x) as usize] = !near;
            return image::Rgba(to_display(Vec4::new(0.0, 0.0, 0.0, 1.0)));
        };
        // A direction exactly on a face's diagonal selects no face strictly: uncertain.
        let Some((face, _, _)) = cube_face(r) else {
            return image::Rgba([0, 0, 0, 255]);
        };
        let stable = [(-0.5, 0.0), (0.5, 0.0), (0.0, -0.5), (0.0, 0.5), (0.0, 0.0)]
            .iter()
            .all(|&(dx, dy)| face_at(cx + dx, cy + dy) == Some(face));
        if stable {
            certain[(y * SIZE + x) as usize] = true;
            seen[face] += 1;
        }
        image::Rgba(to_display(FACE_COLOURS[face].extend(1.0)))
    });
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(1));
    out.certain = Some(certain);
    let least = seen.iter().copied().min().unwrap_or(0);
    out.checks.push(Check::at_least(
        "pixels_of_the_least_seen_face",
        least as f64,
        20.0,
    ));
    out.notes
        .push(format!("certain pixels per face +X..-Z: {seen:?}"));
    Ok(out)
}

pub(super) fn blurred_reflection(ctx: &GpuContext) -> Result<CaseOutput> {
    // The same chrome sphere with its lookups 3 mip levels blurrier: the environment gets a
    // mip chain, and the bands where faces blend widen. Against the sharp render: the faces'
    // pure colours must give way to blends on many more pixels, and each face must still
    // show its own colour at its centre.
    let sphere = unit_sphere();
    // Both scenes hold a blurring material, so both cubes have the same mip chain: only the
    // lookups' bias differs.
    let unused_blur = Material {
        environment_blur: 3.0,
        ..chrome(EnvironmentLookup::Cube)
    };
    let sharp = env_scene(
        solid_faces(),
        faces_environment(),
        vec![chrome(EnvironmentLookup::Cube), unused_blur],
        sphere.clone(),
    );
    let blurred_material = Material {
        environment_blur: 3.0,
        ..chrome(EnvironmentLookup::Cube)
    };
    let blurred = env_scene(solid_faces(), faces_environment(), vec![blurred_material], sphere);
    let (sharp_image, sharp_hdr, _) = render(ctx, &sharp)?;
    let (blurred_image, blurred_hdr, renderer) = render(ctx, &blurred)?;
    let levels = renderer.scene_gpu().environment().cube().mip_levels();
    let pure = |c: &[f32; 4]| {
        FACE_COLOURS
            .iter()
            .any(|f| (Vec3::new(c[0], c[1], c[2]) - *f).abs().max_element() < 0.01)
    };
    let on_sphere = |i: usize| {
        reflection_at(
            &sharp,
            (i as u32 % SIZE) as f32 + 0.5,
            (i as u32 / SIZE) as f32 + 0.5,
        )
        .is_some()
    };
    let blends = |hdr: &[[f32; 4]]| (0..hdr.len()).filter(|&i| on_sphere(i) && !pure(&hdr[i])).count();
    let (sharp_blends, blurred_blends) = (blends(&sharp_hdr), blends(&blurred_hdr));
    // The reflection straight back (+Z, the sphere's centre) is far from every face edge.
    let centre = (SIZE / 2 * SIZE + SIZE / 2) as usize;
    let mut out = CaseOutput::images(sharp_image, blurred_image, Tolerance::EXACT);
    out.certain = Some(vec![false; (SIZE * SIZE) as usize]);
    out.checks.extend([
        Check::equals(
            "environment_mip_levels",
            f64::from(levels),
            f64::from(32 - FACE_SIDE.leading_zeros()),
        ),
        Check::at_least(
            "blended_pixels_blurred_over_sharp",
            blurred_blends as f64 / sharp_blends.max(1) as f64,
            3.0,
        ),
        Check::equals(
            "centre_stays_pure_blue",
            f64::from(u8::from(pure(&blurred_hdr[centre]))),
            1.0,
        ),
    ]);
    out.notes.push(format!(
        "pixels on the sphere blending faces: sharp {sharp_blends}, blurred {blurred_blends}; expected image: the sharp render"
    ));
    Ok(out)
}

/// Reads level 0 of every layer of `image` (RGBA16F, `side`² faces) back.
fn read_layers(ctx: &GpuContext, image: &Image) -> Result<Vec<[f32; 4]>> {
    let readback = Readback::of_format(ctx, image.width(), image.height() * image.layers(), HDR_FORMAT)?;
    let mut graph = FrameGraph::new(image.width(), image.height());
    let sampled = Access::SampledRead(lightshow::gpu::ShaderStage::Fragment).state();
    let node = graph.import_image("read", image, sampled, Some(sampled));
    let buffer = readback.buffer();
    let mut target = graph.import_buffer(
        "readback",
        buffer,
        SyncState::UNDEFINED,
        Some(Access::HostRead.state()),
    );
    graph
        .pass("read layers", QueueType::Transfer)
        .read(node, Access::TransferSrc)
        .write(&mut target, Access::TransferDst)
        .record(move |pass| {
            pass.copy_image_to_buffer(node, buffer);
            Ok(())
        });
    graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
    Ok(readback.rgba_f32())
}

/// Faces side by side, displayed.
fn faces_image(texels: &[[f32; 4]], side: u32) -> RgbaImage {
    RgbaImage::from_fn(side * 6, side, |x, y| {
        let (face, fx) = (x / side, x % side);
        image::Rgba(to_display(Vec4::from(
            texels[(face * side * side + y * side + fx) as usize],
        )))
    })
}

pub(super) fn equirect_to_cube(ctx: &GpuContext) -> Result<CaseOutput> {
    equirect_to_cube_up(ctx, UpAxis::Y)
}

/// [`equirect_to_cube`] in a +Z-up world: the image's +Y stands for world +Z.
pub(super) fn equirect_to_cube_z_up(ctx: &GpuContext) -> Result<CaseOutput> {
    equirect_to_cube_up(ctx, UpAxis::Z)
}

fn equirect_to_cube_up(ctx: &GpuContext, up: UpAxis) -> Result<CaseOutput> {
    // A 64x32 equirectangular image holding each texel's direction as colour, resampled on
    // the GPU into 16² faces: each cube texel against the bilinear lookup (repeating in
    // longitude) of the image at its direction's coordinates, turned into the image's frame.
    let (w, h) = (64, 32);
    let texel_direction = |x: u32, y: u32| {
        lightshow::reference::environment::equirect_direction(glam::Vec2::new(
            (x as f32 + 0.5) / w as f32,
            (y as f32 + 0.5) / h as f32,
        ))
    };
    let equirect = float_texture("equirect", w, h, |x, y| {
        direction_colour(texel_direction(x, y)).to_array()
    });
    let texels: Vec<[f32; 4]> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| direction_colour(texel_direction(x, y)).to_array())
        .collect();
    let level = TextureLevel::from_texels(w, h, texels);
    let side = 16;
    let scene = env_scene(
        vec![equirect],
        Environment {
            source: EnvironmentSource::Equirect(0),
            size: side,
            sphere_map: None,
            up,
            background: false,
        },
        vec![Material::coloured(Vec4::ONE)],
        vec![Object {
            mesh: 1,
            material: 0,
            transform: Mat4::IDENTITY,
        }],
    );
    let renderer = SceneRenderer::new(ctx, &scene)?;
    let actual = read_layers(ctx, renderer.scene_gpu().environment().cube())?;
    let desc = SamplerDesc {
        address: [
            AddressMode::Repeat,
            AddressMode::ClampToEdge,
            AddressMode::ClampToEdge,
        ],
        ..SamplerDesc::BILINEAR
    };
    let expected: Vec<[f32; 4]> = (0..6 * side * side)
        .map(|i| {
            let (face, texel) = (i / (side * side), i % (side * side));
            let (s, t) = (
                ((texel % side) as f32 + 0.5) / side as f32,
                ((texel / side) as f32 + 0.5) / side as f32,
            );
            let uv = equirect_uv(up.to_environment() * cube_direction(face as usize, s, t));
            let c = sample_bilinear(&level, uv.x, uv.y, &desc);
            [c[0], c[1], c[2], 1.0]
        })
        .collect();
    let worst = actual
        .iter()
        .zip(&expected)
        .flat_map(|(a, e)| (0..3).map(move |c| (a[c] - e[c]).abs()))
        .fold(0.0, f32::max);
    let mut out = CaseOutput::images(
        faces_image(&expected, side),
        faces_image(&actual, side),
        Tolerance::within(1),
    );
    // Filter weights are exact to 2^-subTexelPrecisionBits of neighbouring texels' difference
    // (at most 0.1 here), and the cube holds half floats.
    let bound = 0.1 * 2f32.powi(-(ctx.capabilities().sub_texel_precision_bits as i32)) + 1e-3;
    out.checks.push(Check::at_most(
        "largest_linear_error",
        f64::from(worst),
        f64::from(bound),
    ));
    // Apart from the twin's turn: the face centred on the world's up shows the image's top
    // (the direction +Y as colour), and the face on the world's front its +Z.
    let centre_of = |face: usize| {
        let (x, y) = (side / 2, side / 2);
        Vec4::from(actual[face * (side * side) as usize + (y * side + x) as usize]).truncate()
    };
    let face_of = |d: Vec3| match (d.x as i32, d.y as i32, d.z as i32) {
        (1, 0, 0) => 0,
        (-1, 0, 0) => 1,
        (0, 1, 0) => 2,
        (0, -1, 0) => 3,
        (0, 0, 1) => 4,
        _ => 5,
    };
    let (top, front) = (centre_of(face_of(up.up())), centre_of(face_of(up.front())));
    let off = |c: Vec3, d: Vec3| f64::from((c - direction_colour(d).truncate()).abs().max_element());
    // A face's central texel is within half a texel of its axis: 0.1 in these colours.
    out.checks.push(Check::at_most(
        "up_face_shows_the_image_top",
        off(top, Vec3::Y),
        0.1,
    ));
    out.checks.push(Check::at_most(
        "front_face_shows_the_image_front",
        off(front, Vec3::Z),
        0.1,
    ));
    out.notes
        .push("faces left to right: +X, -X, +Y, -Y, +Z, -Z".into());
    Ok(out)
}

/// A small room to capture: a floor, three coloured boxes, and a chrome ball at the
/// capture point (which the capture must leave out).
fn capture_scene(centre: Vec3) -> Scene {
    let coloured = |c: Vec3| Material::coloured(c.extend(1.0));
    Scene {
        meshes: vec![Mesh::plane(10.0, 1.0), Mesh::cube(1.0), Mesh::sphere(1.0, 32, 16)],
        textures: Vec::new(),
        materials: vec![
            coloured(Vec3::new(0.5, 0.5, 0.45)),
            coloured(Vec3::new(0.8, 0.2, 0.1)),
            coloured(Vec3::new(0.1, 0.6, 0.2)),
            coloured(Vec3::new(0.2, 0.3, 0.8)),
            Material {
                reflectivity: 0.9,
                ..coloured(Vec3::splat(0.1))
            },
        ],
        objects: vec![
            Object {
                mesh: 0,
                material: 0,
                transform: Mat4::IDENTITY,
            },
            Object {
                mesh: 1,
                material: 1,
                transform: Mat4::from_translation(Vec3::new(2.0, 0.5, 0.0)),
            },
            Object {
                mesh: 1,
                material: 2,
                transform: Mat4::from_translation(Vec3::new(-1.5, 0.75, -1.5))
                    * Mat4::from_scale(Vec3::splat(1.5)),
            },
            Object {
                mesh: 1,
                material: 3,
                transform: Mat4::from_translation(Vec3::new(0.0, 2.5, 2.0)),
            },
            Object {
                mesh: 2,
                material: 4,
                transform: Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(0.4)),
            },
        ],
        camera: Camera {
            eye: Vec3::new(3.0, 2.0, 4.0),
            target: centre,
            up: Vec3::Y,
            fov_y: 50f32.to_radians(),
            near: 0.1,
            far: 40.0,
            orthographic: None,
        },
        lights: vec![
            Light {
                name: "ambient".into(),
                colour: Vec3::splat(0.1),
                kind: LightKind::Ambient,
                range: None,
            },
            Light {
                name: "lamp".into(),
                colour: Vec3::splat(0.9),
                kind: LightKind::Point {
                    position: Vec3::new(0.5, 3.0, 0.5),
                    attenuation: Attenuation {
                        constant: 1.0,
                        linear: 0.1,
                        quadratic: 0.05,
                    },
                },
                range: None,
            },
        ],
        background: [0.05, 0.07, 0.1, 1.0],
        tonemap: Tonemap::None,
        fog: Fog::none(),
        mirrors: Vec::new(),
        reflections: Reflections::default(),
        environment: Some(Environment {
            source: EnvironmentSource::Captured {
                centre,
                every_frame: false,
            },
            size: 32,
            sphere_map: None,
            up: UpAxis::Y,
            background: false,
        }),
        deformations: Vec::new(),
    }
}

pub(super) fn dynamic_capture(ctx: &GpuContext) -> Result<CaseOutput> {
    // The first frame captures the environment from the ball's centre into the cube's six
    // faces; each must equal a direct render of the same face view (the ball left out)
    // into a plain 2D target.
    let centre = Vec3::new(0.3, 0.8, 0.2);
    let scene = capture_scene(centre);
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let mut camera_slot = renderer.new_slot(ctx, OffscreenTarget::new(ctx, 64, 48)?)?;
    let (_, report) = renderer.render(ctx, &scene, &FramePlan::camera(), &mut camera_slot)?;
    let captures = report
        .passes
        .iter()
        .filter(|p| p.name.starts_with("environment capture"))
        .count();
    let side = renderer.scene_gpu().environment().side();
    let captured = read_layers(ctx, renderer.scene_gpu().environment().cube())?;
    let mut face_slot = renderer.new_slot(ctx, OffscreenTarget::with_hdr_readback(ctx, side, side)?)?;
    let mut direct = Vec::new();
    for face in CubeFace::ALL {
        let view = View::cube_face(centre, face, 0.05, scene.camera.far).capturing_environment();
        renderer.render(ctx, &scene, &FramePlan::views(vec![view]), &mut face_slot)?;
        direct.extend(face_slot.target().hdr_pixels().expect("HDR readback"));
    }
    let (_, second) = renderer.render(ctx, &scene, &FramePlan::camera(), &mut camera_slot)?;
    let differing = captured.iter().zip(&direct).filter(|(a, b)| a != b).count();
    // The environment drawn as the camera's background is drawn in no capture view (it
    // would be the black stand-in there): the cube captured with `background` on is the
    // cube captured without it, texel for texel.
    let mut with_background = scene.clone();
    if let Some(environment) = with_background.environment.as_mut() {
        environment.background = true;
    }
    let mut background_renderer = SceneRenderer::new(ctx, &with_background)?;
    let mut background_slot = background_renderer.new_slot(ctx, OffscreenTarget::new(ctx, 64, 48)?)?;
    background_renderer.render(ctx, &with_background, &FramePlan::camera(), &mut background_slot)?;
    let captured_with_background = read_layers(ctx, background_renderer.scene_gpu().environment().cube())?;
    let differing_with_background = captured
        .iter()
        .zip(&captured_with_background)
        .filter(|(a, b)| a != b)
        .count();
    let mut out = CaseOutput::images(
        faces_image(&direct, side),
        faces_image(&captured, side),
        Tolerance::EXACT,
    );
    out.checks.extend([
        Check::equals("hdr_texels_differing_from_direct_renders", differing as f64, 0.0),
        Check::equals(
            "hdr_texels_differing_with_the_environment_as_background",
            differing_with_background as f64,
            0.0,
        ),
        Check::equals("capture_passes_on_the_first_frame", captures as f64, 6.0),
        Check::equals(
            "capture_passes_on_the_second_frame",
            second
                .passes
                .iter()
                .filter(|p| p.name.starts_with("environment capture"))
                .count() as f64,
            0.0,
        ),
    ]);
    out.notes
        .push("faces left to right: +X, -X, +Y, -Y, +Z, -Z".into());
    Ok(out)
}

/// Tilted glass slabs (unit squares facing the camera, turned about y): the left of index
/// 1.5, the right of 0.75 (thinner than air, so total internal reflection past 48.6°).
fn slabs() -> [(Mat4, f32); 2] {
    [
        (
            Mat4::from_scale_rotation_translation(
                Vec3::splat(1.3),
                Quat::from_rotation_y(0.5) * Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                Vec3::new(-0.75, 0.0, 0.0),
            ),
            1.5,
        ),
        (
            Mat4::from_scale_rotation_translation(
                Vec3::splat(1.3),
                Quat::from_rotation_y(-1.1) * Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                Vec3::new(0.8, 0.0, 0.0),
            ),
            0.75,
        ),
    ]
}

pub(super) fn refraction_slabs(ctx: &GpuContext) -> Result<CaseOutput> {
    // Each pixel's ray against the slabs' planes: refraction_split gives the reflected and
    // refracted directions and Schlick's weight; the environment holds each direction as
    // colour, so the twin's lookups are exact.
    let materials = slabs()
        .iter()
        .map(|&(_, ior)| Material {
            shading: ShadingModel::Unlit,
            ior: Some(ior),
            ..Material::coloured(Vec4::ONE)
        })
        .collect();
    let objects = (0..2)
        .map(|i| Object {
            mesh: 1,
            material: i,
            transform: slabs()[i].0,
        })
        .collect();
    let scene = env_scene(direction_faces(), faces_environment(), materials, objects);
    let (actual, _, _) = render(ctx, &scene)?;
    let camera = &scene.camera;
    let inverse = (camera.projection(1.0) * camera.view()).inverse();
    let mut certain = vec![false; (SIZE * SIZE) as usize];
    let (mut total_internal, mut refracting) = (0, 0);
    let hit = |x: f32, y: f32| -> Option<(usize, Vec3, Vec3)> {
        let far = inverse.project_point3(Vec3::new(
            2.0 * x / SIZE as f32 - 1.0,
            2.0 * y / SIZE as f32 - 1.0,
            1.0,
        ));
        let (o, d) = (camera.eye, (far - camera.eye).normalize());
        let mut best: Option<(f32, usize, Vec3)> = None;
        for (i, (m, _)) in slabs().iter().enumerate() {
            let n = m.transform_vector3(Vec3::Y).normalize();
            let c = m.transform_point3(Vec3::ZERO);
            let t = (c - o).dot(n) / d.dot(n);
            let local = m.inverse().transform_point3(o + d * t);
            if t > 0.0 && local.x.abs() <= 0.5 && local.z.abs() <= 0.5 && best.is_none_or(|b| t < b.0) {
                best = Some((t, i, n));
            }
        }
        best.map(|(_, i, n)| (i, d, n))
    };
    let expected = RgbaImage::from_fn(SIZE, SIZE, |x, y| {
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let here = hit(cx, cy);
        let id = here.map(|h| h.0);
        let edge = [(-0.5, 0.0), (0.5, 0.0), (0.0, -0.5), (0.0, 0.5)]
            .iter()
            .any(|&(dx, dy)| hit(cx + dx, cy + dy).map(|h| h.0) != id);
        certain[(y * SIZE + x) as usize] = !edge;
        let Some((i, d, n)) = here else {
            return image::Rgba(to_display(Vec4::from(scene.background)));
        };
        let (reflected, refracted, fresnel) = refraction_split(d, n, slabs()[i].1);
        if !edge {
            if refracted.is_some() {
                refracting += 1;
            } else {
                total_internal += 1;
            }
        }
        let mirrored = direction_colour(reflected).truncate();
        let through = refracted.map_or(Vec3::ZERO, |t| direction_colour(t).truncate());
        image::Rgba(to_display(through.lerp(mirrored, fresnel).extend(1.0)))
    });
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(2));
    out.certain = Some(certain);
    out.checks.extend([
        Check::at_least("pixels_refracting", f64::from(refracting), 400.0),
        Check::at_least(
            "pixels_in_total_internal_reflection",
            f64::from(total_internal),
            100.0,
        ),
    ]);
    out.notes
        .push("left: index 1.5; right: index 0.75, total internal reflection on its far side".into());
    Ok(out)
}

/// A six-colour environment that also makes a 64² sphere map with a highlight baked in.
fn sphere_environment() -> Environment {
    Environment {
        sphere_map: Some(SphereMap {
            size: 64,
            highlight: Some((Vec3::new(0.3, 0.6, 0.8), Vec3::new(1.0, 0.9, 0.7), 40.0)),
        }),
        ..faces_environment()
    }
}

/// The sphere map's expected texel at `uv`: the face its direction selects, plus the
/// highlight; `None` where it is uncertain (near a face edge or the disc's rim).
fn sphere_texel(map: &SphereMap, uv: Vec2) -> Option<Vec3> {
    let r = sphere_map_direction(uv)?;
    let (face, s, t) = cube_face(r)?;
    let margin = 1.0 - 3.0 / FACE_SIDE as f32;
    if (2.0 * s - 1.0).abs() > margin || (2.0 * t - 1.0).abs() > margin {
        return None;
    }
    let (l, colour, m) = map.highlight.expect("with a highlight");
    let spec = r.dot(l.normalize()).max(0.0);
    Some(FACE_COLOURS[face] + colour * if spec > 0.0 { spec.powf(m) } else { 0.0 })
}

pub(super) fn sphere_map(ctx: &GpuContext) -> Result<CaseOutput> {
    // The sphere map made from the cube, texel by texel against the twin: the direction a
    // mirrored ball seen from +Z reflects there, with the chapter's baked highlight.
    let environment = sphere_environment();
    let map = environment.sphere_map.expect("asked for");
    let scene = env_scene(
        solid_faces(),
        environment,
        vec![Material::coloured(Vec4::ONE)],
        vec![Object {
            mesh: 1,
            material: 0,
            transform: Mat4::IDENTITY,
        }],
    );
    let renderer = SceneRenderer::new(ctx, &scene)?;
    let actual = read_layers(ctx, renderer.scene_gpu().environment().sphere())?;
    let side = map.size;
    let mut certain = vec![false; (side * side) as usize];
    let mut highlit = 0;
    let expected = RgbaImage::from_fn(side, side, |x, y| {
        let centre = Vec2::new((x as f32 + 0.5) / side as f32, (y as f32 + 0.5) / side as f32);
        let near_rim = [(-0.7, 0.0), (0.7, 0.0), (0.0, -0.7), (0.0, 0.7)]
            .iter()
            .any(|&(dx, dy)| sphere_map_direction(centre + Vec2::new(dx, dy) / side as f32).is_none());
        let texel = sphere_texel(&map, centre);
        let outside = sphere_map_direction(centre).is_none();
        certain[(y * side + x) as usize] = !near_rim && (outside || texel.is_some());
        let c = texel.unwrap_or(Vec3::ZERO);
        if texel.is_some_and(|t| t.max_element() > 1.2) {
            highlit += 1;
        }
        image::Rgba(to_display(c.extend(1.0)))
    });
    let displayed = RgbaImage::from_fn(side, side, |x, y| {
        image::Rgba(to_display(Vec4::from(actual[(y * side + x) as usize])))
    });
    let mut out = CaseOutput::images(expected, displayed, Tolerance::within(1));
    out.certain = Some(certain);
    out.checks.push(Check::at_least(
        "texels_in_the_highlight",
        f64::from(highlit),
        5.0,
    ));
    Ok(out)
}

pub(super) fn sphere_lookup(ctx: &GpuContext) -> Result<CaseOutput> {
    // A chrome ball looking up the sphere map the classic way, along its view-space
    // reflection: against a bilinear lookup of the map the GPU made (read back), at the
    // coordinates the twin gives the analytic sphere's reflection.
    let scene = env_scene(
        solid_faces(),
        sphere_environment(),
        vec![chrome(EnvironmentLookup::Sphere)],
        unit_sphere(),
    );
    let (actual, _, renderer) = render(ctx, &scene)?;
    let map = read_layers(ctx, renderer.scene_gpu().environment().sphere())?;
    let side = renderer.scene_gpu().environment().sphere().width();
    let level = TextureLevel::from_texels(side, side, map);
    let desc = SamplerDesc::BILINEAR.with_address(AddressMode::ClampToEdge);
    let view = scene.camera.view();
    let uv_at = |x: f32, y: f32| -> Option<Vec2> {
        let r = reflection_at(&scene, x, y)?;
        Some(sphere_map_uv(view.transform_vector3(r)))
    };
    let mut certain = vec![false; (SIZE * SIZE) as usize];
    let expected = RgbaImage::from_fn(SIZE, SIZE, |x, y| {
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let Some(uv) = uv_at(cx, cy) else {
            return image::Rgba(to_display(Vec4::new(0.0, 0.0, 0.0, 1.0)));
        };
        // Skip the silhouette, and texels where the map's own faces meet (a lookup there
        // blends two faces within a texel).
        let stable = [(-0.5, 0.0), (0.5, 0.0), (0.0, -0.5), (0.0, 0.5)]
            .iter()
            .all(|&(dx, dy)| {
                uv_at(cx + dx, cy + dy).is_some_and(|other| {
                    let a = sample_bilinear(&level, other.x, other.y, &desc);
                    let b = sample_bilinear(&level, uv.x, uv.y, &desc);
                    (0..3).all(|c| (a[c] - b[c]).abs() < 0.05)
                })
            });
        certain[(y * SIZE + x) as usize] = stable;
        let c = sample_bilinear(&level, uv.x, uv.y, &desc);
        image::Rgba(to_display(Vec4::new(c[0], c[1], c[2], 1.0)))
    });
    let compared = certain.iter().filter(|&&c| c).count();
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(2));
    out.certain = Some(certain);
    out.checks
        .push(Check::at_least("pixels_compared", compared as f64, 2000.0));
    Ok(out)
}
