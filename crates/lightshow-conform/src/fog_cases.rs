//! Fog cases: each mode on a ground plane with boxes at known distances, every pixel against
//! the twin (`reference::fog`) at the point a ray from the eye through the pixel's centre
//! hits. The surfaces are unlit, so a pixel's expected colour is its material's colour
//! fogged. Each case renders the same scene without fog through the same renderer too: fog
//! must change the image and add no pass; switching the mode must add no pipeline.

use glam::{Mat4, Vec3, Vec4};
use image::RgbaImage;

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::graph::FrameReport;
use lightshow::reference::fog::{apply_fog, fog_factor};
use lightshow::reference::tonemap::display_from_hdr;
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::{
    Camera, Fog, FogDistance, FogDrift, FogMode, FogShape, FogVolume, HeightFog, Material, Mesh, Object,
    Scene, ShadingModel, Tonemap,
};

pub(super) const SIZE: (u32, u32) = (96, 64);

/// Why the fog cases allow what they allow.
pub(super) const FOG_TOLERANCE: &str = "1 code (measured 1), rounded once after the sRGB encoding: the shader fogs \
    in float32 at the interpolated world position, the twin in float64 at the exact hit of the pixel's centre ray; \
    pixels whose centre lies within a tenth of a pixel of an edge are skipped";
const GROUND_HALF: f32 = 30.0;

/// A box of the test scene: centre, half extent, linear colour, fogged.
pub(super) struct Block {
    pub(super) centre: Vec3,
    half: Vec3,
    pub(super) colour: Vec3,
    pub(super) fogged: bool,
}

/// Boxes at 3, 7, 12 and 20 units in front of the camera, the nearest opting out of fog.
pub(super) fn blocks() -> [Block; 4] {
    [
        Block {
            centre: Vec3::new(-1.6, 0.5, 1.0),
            half: Vec3::new(0.5, 0.5, 0.5),
            colour: Vec3::new(0.9, 0.2, 0.1),
            fogged: false,
        },
        Block {
            centre: Vec3::new(1.5, 0.75, -3.0),
            half: Vec3::new(0.75, 0.75, 0.75),
            colour: Vec3::new(0.1, 0.7, 0.2),
            fogged: true,
        },
        Block {
            centre: Vec3::new(-2.5, 1.0, -8.0),
            half: Vec3::new(1.0, 1.0, 1.0),
            colour: Vec3::new(0.2, 0.3, 0.9),
            fogged: true,
        },
        Block {
            centre: Vec3::new(3.0, 1.5, -16.0),
            half: Vec3::new(1.5, 1.5, 1.5),
            colour: Vec3::new(0.9, 0.8, 0.2),
            fogged: true,
        },
    ]
}

pub(super) const GROUND: Vec3 = Vec3::new(0.12, 0.2, 0.1);
const BACKGROUND: [f32; 4] = [0.05, 0.1, 0.3, 1.0];

fn unlit(colour: Vec3, fogged: bool) -> Material {
    Material {
        shading: ShadingModel::Unlit,
        fogged,
        ..Material::coloured(colour.extend(1.0))
    }
}

/// The ground, the boxes and a camera 4 units behind the origin, with `fog`.
pub(super) fn fog_scene(eye: Vec3, fog: Fog) -> Scene {
    let mut materials = vec![unlit(GROUND, true)];
    let mut objects = vec![Object {
        mesh: 0,
        material: 0,
        transform: Mat4::IDENTITY,
    }];
    for (i, b) in blocks().iter().enumerate() {
        materials.push(unlit(b.colour, b.fogged));
        objects.push(Object {
            mesh: 1,
            material: i + 1,
            transform: Mat4::from_translation(b.centre) * Mat4::from_scale(b.half * 2.0),
        });
    }
    Scene {
        meshes: vec![Mesh::plane(GROUND_HALF * 2.0, 1.0), Mesh::cube(1.0)],
        textures: Vec::new(),
        materials,
        objects,
        camera: Camera {
            eye,
            target: Vec3::new(0.0, 0.6, -12.0),
            up: Vec3::Y,
            fov_y: 60f32.to_radians(),
            near: 0.1,
            far: 100.0,
            orthographic: None,
        },
        lights: Vec::new(),
        background: BACKGROUND,
        tonemap: Tonemap::None,
        fog,
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    }
}

/// What a ray from the eye through pixel (x, y) hits first: the point and the surface (0:
/// ground, i + 1: box i), or `None` for the background.
pub(super) fn cast(scene: &Scene, x: f32, y: f32) -> Option<(Vec3, usize)> {
    let camera = &scene.camera;
    let inverse = (camera.projection(SIZE.0 as f32 / SIZE.1 as f32) * camera.view()).inverse();
    let ndc = (2.0 * x / SIZE.0 as f32 - 1.0, 2.0 * y / SIZE.1 as f32 - 1.0);
    let far = inverse.project_point3(Vec3::new(ndc.0, ndc.1, 1.0));
    let (origin, direction) = (camera.eye, (far - camera.eye).normalize());
    let mut best: Option<(f32, usize)> = None;
    let mut consider = |t: f32, id: usize| {
        if t > 0.0 && best.is_none_or(|(b, _)| t < b) {
            best = Some((t, id));
        }
    };
    if direction.y.abs() > 1e-9 {
        let t = -origin.y / direction.y;
        let p = origin + direction * t;
        if p.x.abs() <= GROUND_HALF && p.z.abs() <= GROUND_HALF {
            consider(t, 0);
        }
    }
    for (i, b) in blocks().iter().enumerate() {
        let lo = (b.centre - b.half - origin) / direction;
        let hi = (b.centre + b.half - origin) / direction;
        let (near, far) = (lo.min(hi).max_element(), lo.max(hi).min_element());
        if near <= far {
            consider(near, i + 1);
        }
    }
    best.map(|(t, id)| (origin + direction * t, id))
}

/// The twin's image of `scene` at `time`, and the pixels whose centre rays moved by a tenth
/// of a pixel each way hit one surface (the others, whose centre lies within that of an
/// edge, may be covered either way after vertex snapping and are not compared).
pub(crate) fn reference_image(scene: &Scene, time: f32) -> (RgbaImage, Vec<bool>) {
    let view = scene.camera.view();
    let colour_of = |id: usize| if id == 0 { GROUND } else { blocks()[id - 1].colour };
    let fogged = |id: usize| id == 0 || blocks()[id - 1].fogged;
    let mut certain = vec![false; (SIZE.0 * SIZE.1) as usize];
    let image = RgbaImage::from_fn(SIZE.0, SIZE.1, |x, y| {
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let hit = cast(scene, cx, cy);
        let id = hit.map(|h| h.1);
        certain[(y * SIZE.0 + x) as usize] = [(-0.1, 0.0), (0.1, 0.0), (0.0, -0.1), (0.0, 0.1)]
            .iter()
            .all(|&(dx, dy)| cast(scene, cx + dx, cy + dy).map(|h| h.1) == id);
        let linear = match hit {
            None => Vec4::from(scene.background),
            Some((p, id)) => {
                let colour = colour_of(id);
                let depth = -(view * p.extend(1.0)).z;
                let c = if fogged(id) {
                    apply_fog(
                        &scene.fog,
                        fog_factor(&scene.fog, time, scene.camera.eye, p, depth),
                        colour,
                    )
                } else {
                    colour
                };
                c.extend(1.0)
            }
        };
        image::Rgba(display_from_hdr(Tonemap::None, linear))
    });
    (image, certain)
}

/// One render of `scene` at `time` through `renderer`.
fn render(
    ctx: &GpuContext,
    renderer: &mut SceneRenderer,
    scene: &Scene,
    time: f32,
) -> Result<(RgbaImage, FrameReport)> {
    let target = OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?;
    let plan = FramePlan::camera().at_time(time);
    Ok(renderer.render(ctx, scene, &plan, &mut renderer.new_slot(ctx, target)?)?)
}

/// The case's output for `fog` seen from `eye` at each of `times` (side by side), with the
/// checks every fog case makes: fog changes at least `min_changed` pixels at every time,
/// and adds no pass or pipeline.
pub(super) fn fog_case(
    ctx: &GpuContext,
    eye: Vec3,
    fog: Fog,
    times: &[f32],
    min_changed: u32,
) -> Result<CaseOutput> {
    let scene = fog_scene(eye, fog);
    let clear = Scene {
        fog: Fog::none(),
        ..scene.clone()
    };
    // Uploaded fogged: its pipelines are made fogged; the clear frame makes fogless ones.
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let fogged_pipelines = renderer.pipeline_count();
    let (unfogged, clear_report) = render(ctx, &mut renderer, &clear, 0.0)?;
    let pipelines = renderer.pipeline_count();
    let width = SIZE.0 * times.len() as u32;
    let mut expected = RgbaImage::new(width, SIZE.1);
    let mut actual = expected.clone();
    let mut certain = vec![false; (width * SIZE.1) as usize];
    let mut fogged_pixels = usize::MAX;
    let mut same_passes = true;
    for (k, &time) in times.iter().enumerate() {
        let (image, report) = render(ctx, &mut renderer, &scene, time)?;
        let (reference, mask) = reference_image(&scene, time);
        let changed = image
            .pixels()
            .zip(unfogged.pixels())
            .filter(|(a, b)| a != b)
            .count();
        fogged_pixels = fogged_pixels.min(changed);
        let names = |r: &FrameReport| r.passes.iter().map(|p| p.name.clone()).collect::<Vec<_>>();
        same_passes &= names(&report) == names(&clear_report);
        let x0 = k as u32 * SIZE.0;
        image::imageops::replace(&mut actual, &image, i64::from(x0), 0);
        image::imageops::replace(&mut expected, &reference, i64::from(x0), 0);
        for (i, &m) in mask.iter().enumerate() {
            let (x, y) = (i as u32 % SIZE.0 + x0, i as u32 / SIZE.0);
            certain[(y * width + x) as usize] = m;
        }
    }
    // Another mode and other volumes, in a frame of their own: data only, so no pipeline.
    let after_fogged_frames = renderer.pipeline_count();
    let switched = Scene {
        fog: Fog {
            mode: FogMode::Exp2 { density: 0.05 },
            volumes: Vec::new(),
            ..scene.fog.clone()
        },
        ..scene.clone()
    };
    render(ctx, &mut renderer, &switched, 0.0)?;
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(1));
    out.certain = Some(certain);
    out.checks.extend([
        Check::at_least("pixels_fog_changes", fogged_pixels as f64, f64::from(min_changed)),
        Check::equals("passes_as_without_fog", f64::from(u8::from(same_passes)), 1.0),
        Check::equals(
            "pipelines_made_by_fogged_frames",
            (after_fogged_frames - pipelines) as f64,
            0.0,
        ),
        Check::equals(
            "pipelines_made_by_a_mode_switch",
            (renderer.pipeline_count() - after_fogged_frames) as f64,
            0.0,
        ),
        // Fog is compiled in or out per pipeline (a specialization constant), never per mode:
        // the fogless frame makes one pipeline for each fogged one (the output pipeline, 1 of
        // the count, is neither).
        Check::equals(
            "fogless_pipelines_per_fogged_one",
            (pipelines - fogged_pipelines) as f64 / (fogged_pipelines - 1) as f64,
            1.0,
        ),
    ]);
    Ok(out)
}

pub(super) const EYE: Vec3 = Vec3::new(0.0, 1.6, 4.0);
/// The pixels distance and ground fog must change: a third of the image.
const MOST: u32 = SIZE.0 * SIZE.1 / 3;
pub(super) const FOG_COLOUR: Vec3 = Vec3::new(0.7, 0.72, 0.75);

pub(super) fn classic(mode: FogMode, distance: FogDistance) -> Fog {
    Fog {
        colour: FOG_COLOUR,
        mode,
        distance,
        ..Fog::none()
    }
}

pub(super) fn linear(ctx: &GpuContext) -> Result<CaseOutput> {
    let fog = classic(
        FogMode::Linear {
            start: 3.0,
            end: 24.0,
        },
        FogDistance::Radial,
    );
    fog_case(ctx, EYE, fog, &[0.0], MOST)
}

pub(super) fn exp(ctx: &GpuContext) -> Result<CaseOutput> {
    fog_case(
        ctx,
        EYE,
        classic(FogMode::Exp { density: 0.09 }, FogDistance::Radial),
        &[0.0],
        MOST,
    )
}

pub(super) fn exp2(ctx: &GpuContext) -> Result<CaseOutput> {
    fog_case(
        ctx,
        EYE,
        classic(FogMode::Exp2 { density: 0.07 }, FogDistance::Radial),
        &[0.0],
        MOST,
    )
}

pub(super) fn exp_view_depth(ctx: &GpuContext) -> Result<CaseOutput> {
    // View depth is less than the radial distance off the view axis: compare both
    // references so a shader that ignores the choice fails.
    let fog = classic(FogMode::Exp { density: 0.09 }, FogDistance::ViewDepth);
    let mut out = fog_case(ctx, EYE, fog.clone(), &[0.0], MOST)?;
    let radial = reference_image(
        &fog_scene(
            EYE,
            Fog {
                distance: FogDistance::Radial,
                ..fog
            },
        ),
        0.0,
    )
    .0;
    let differing = radial
        .pixels()
        .zip(out.expected.pixels())
        .filter(|(a, b)| a != b)
        .count();
    out.checks.push(Check::at_least(
        "pixels_where_radial_differs",
        differing as f64,
        f64::from(SIZE.0 * SIZE.1) / 10.0,
    ));
    Ok(out)
}

fn ground_layer(top: Option<f32>) -> Fog {
    Fog {
        colour: FOG_COLOUR,
        height: Some(HeightFog {
            density: 0.6,
            falloff: 1.5,
            base: 0.0,
            top,
        }),
        ..Fog::none()
    }
}

pub(super) fn height_from_above(ctx: &GpuContext) -> Result<CaseOutput> {
    // The camera above a layer topped at 1.2: rays enter it from above; the farthest box's
    // top rises out of it.
    fog_case(
        ctx,
        Vec3::new(0.0, 3.5, 5.0),
        ground_layer(Some(1.2)),
        &[0.0],
        MOST,
    )
}

pub(super) fn height_inside(ctx: &GpuContext) -> Result<CaseOutput> {
    // The camera inside an untopped layer, low down: rays along the ground are nearly
    // parallel to the layer (the closed form's grazing limit).
    fog_case(ctx, Vec3::new(0.0, 0.4, 4.0), ground_layer(None), &[0.0], MOST)
}

pub(super) fn height_uniform(ctx: &GpuContext) -> Result<CaseOutput> {
    // A uniform layer (falloff 0) up to 1.5: the closed form's x = k·dy·ℓ is 0 on every ray,
    // where (1 − e^(−x))/x is 0/0 and only its series is defined.
    let fog = Fog {
        colour: FOG_COLOUR,
        height: Some(HeightFog {
            density: 0.25,
            falloff: 0.0,
            base: 0.0,
            top: Some(1.5),
        }),
        ..Fog::none()
    };
    fog_case(ctx, EYE, fog, &[0.0], MOST)
}

pub(super) fn volumes(ctx: &GpuContext) -> Result<CaseOutput> {
    // A box of fog around the second box and a sphere overlapping it (their depths add),
    // a flat ellipsoid over the ground further on; rays above them miss them all.
    let fog = Fog {
        colour: FOG_COLOUR,
        volumes: vec![
            FogVolume {
                name: "room corner".into(),
                shape: FogShape::between(Vec3::new(0.0, 0.0, -5.0), Vec3::new(3.5, 2.0, -1.0)),
                density: 0.35,
                drift: None,
            },
            FogVolume {
                name: "sphere".into(),
                shape: FogShape::sphere(Vec3::new(0.5, 1.0, -4.0), 1.6),
                density: 0.5,
                drift: None,
            },
            FogVolume {
                name: "bank".into(),
                shape: FogShape::Ellipsoid {
                    centre: Vec3::new(-2.0, 0.0, -10.0),
                    radii: Vec3::new(4.0, 1.2, 3.0),
                },
                density: 0.6,
                drift: None,
            },
        ],
        ..Fog::none()
    };
    fog_case(ctx, EYE, fog, &[0.0], 500)
}

pub(super) fn blob(ctx: &GpuContext) -> Result<CaseOutput> {
    // A drifting ellipsoid at two times: each image against its reference, and the two
    // must differ.
    let fog = Fog {
        colour: FOG_COLOUR,
        volumes: vec![FogVolume {
            name: "blob".into(),
            shape: FogShape::Ellipsoid {
                centre: Vec3::new(0.3, 1.7, -1.5),
                radii: Vec3::new(1.6, 1.0, 1.2),
            },
            density: 0.9,
            drift: Some(FogDrift {
                amplitude: Vec3::new(1.5, 0.3, 0.8),
                angular_frequency: Vec3::new(1.0, 2.0, 0.5),
                phase: Vec3::ZERO,
                size_amplitude: 0.3,
                size_frequency: 1.3,
            }),
        }],
        ..Fog::none()
    };
    let times = [0.0, 1.5];
    // Fog shows only over surfaces (the background is no fragment), so the blob changes a
    // few hundred pixels.
    let mut out = fog_case(ctx, EYE, fog, &times, 150)?;
    let (w, h) = SIZE;
    let differing = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| out.actual.get_pixel(x, y) != out.actual.get_pixel(x + w, y))
        .count();
    out.checks.push(Check::at_least(
        "pixels_differing_between_the_times",
        differing as f64,
        300.0,
    ));
    out.notes
        .push(format!("left: t = {} s, right: t = {} s", times[0], times[1]));
    Ok(out)
}
