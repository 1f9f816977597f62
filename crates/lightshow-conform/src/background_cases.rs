//! The environment drawn as the background (`Environment::background`, `--hdri`): every
//! pixel shows the environment along its own ray. The rays are made here from the camera
//! alone (its eye, target, up and field of view), not from lightshow's view matrices, and
//! the environment holds each direction as its colour, so the expected image needs neither
//! the renderer's projection nor its cube.

use glam::{Mat4, Vec3};
use image::RgbaImage;

use super::compare::Tolerance;
use super::environment_cases::{direction_colour, env_scene, float_texture, to_display};
use super::{CaseOutput, Check};
use crate::Result;
use crate::camera_frame::camera_frame;
use lightshow::gpu::GpuContext;
use lightshow::render::{OffscreenTarget, SceneRenderer};
use lightshow::scene::{Camera, Environment, EnvironmentSource, Material, Object, UpAxis};

const SIZE: (u32, u32) = (96, 64);

/// The ray through pixel (x, y)'s centre of `camera` in an image of `SIZE`: the pinhole
/// camera, with +y up the image.
fn ray(camera: &Camera, x: u32, y: u32) -> Vec3 {
    let forward = (camera.target - camera.eye).normalize();
    let right = forward.cross(camera.up).normalize();
    let up = right.cross(forward);
    let half_height = (camera.fov_y / 2.0).tan();
    let half_width = half_height * SIZE.0 as f32 / SIZE.1 as f32;
    let u = (2.0 * (x as f32 + 0.5) / SIZE.0 as f32 - 1.0) * half_width;
    let v = (1.0 - 2.0 * (y as f32 + 0.5) / SIZE.1 as f32) * half_height;
    (forward + right * u + up * v).normalize()
}

pub(super) fn environment_background(ctx: &GpuContext) -> Result<CaseOutput> {
    // The equirect of direction colours, 256x128, resampled into a 128² cube.
    let (w, h) = (256, 128);
    let equirect = float_texture("directions", w, h, |x, y| {
        let d = lightshow::reference::environment::equirect_direction(glam::Vec2::new(
            (x as f32 + 0.5) / w as f32,
            (y as f32 + 0.5) / h as f32,
        ));
        direction_colour(d).to_array()
    });
    // Nothing in view (the one object lies well behind the camera): every pixel is background,
    // looking up and to the side so that all three channels vary.
    let mut scene = env_scene(
        vec![equirect],
        Environment {
            source: EnvironmentSource::Equirect(0),
            size: 128,
            sphere_map: None,
            up: UpAxis::Y,
            background: true,
        },
        vec![Material::coloured(glam::Vec4::ONE)],
        vec![Object {
            mesh: 1,
            material: 0,
            transform: Mat4::from_translation(Vec3::new(3.0, -1.5, 40.0)),
        }],
    );
    // The eye away from the origin: the background depends on the ray's direction only.
    scene.camera = Camera {
        eye: Vec3::new(3.0, -1.5, 2.0),
        target: Vec3::new(3.6, -1.15, 1.0),
        up: Vec3::Y,
        fov_y: 70f32.to_radians(),
        near: 0.1,
        far: 20.0,
        orthographic: None,
    };
    let target = OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let (actual, _) = camera_frame(ctx, &mut renderer, &scene, target)?;
    let expected = RgbaImage::from_fn(SIZE.0, SIZE.1, |x, y| {
        image::Rgba(to_display(direction_colour(ray(&scene.camera, x, y))))
    });
    // The background colour (black) must show nowhere.
    let black = actual.pixels().filter(|p| p.0[..3] == [0, 0, 0]).count();
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(2));
    out.checks.push(Check::at_most(
        "pixels_left_the_background_colour",
        black as f64,
        0.0,
    ));
    out.notes.push(
        "rays from the camera's eye, target, up and field of view; each direction d shows as (d + 1) / 2"
            .into(),
    );
    Ok(out)
}
