//! Shading-model edge cases: flat shading (one colour per triangle, lit at its provoking
//! vertex with the face normal) and exponents of 0 (the spot's p and the highlight's m), where
//! the shader and the twin must agree on what `pow(0, 0)` would leave undefined.

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::lighting_cases::{
    BACKGROUND, TILE, camera, floor_image, floor_scene, render_tile, shade, side_by_side, view_proj,
};
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::reference::lighting::{SurfaceLight, light_surface, reflect};
use lightshow::reference::raster::{FlatTriangle, Raster, rasterize};
use lightshow::scene::{
    Attenuation, Light, LightKind, Material, Mesh, Object, Scene, ShadingModel, SpotFalloff, Vertex,
};

/// The reference for flat shading: every front-facing triangle of `object` in the colour of
/// its provoking (first) vertex lit with the face normal, no highlight, depth-tested.
fn flat_reference(ctx: &GpuContext, scene: &Scene) -> Raster {
    let vp = view_proj();
    let mut triangles = Vec::new();
    for object in &scene.objects {
        let (mesh, material) = (&scene.meshes[object.mesh], &scene.materials[object.material]);
        for tri in mesh.indices.chunks(3) {
            let world = [0, 1, 2].map(|k| {
                object
                    .transform
                    .transform_point3(mesh.vertices[tri[k] as usize].position)
            });
            let normal = (world[1] - world[0]).cross(world[2] - world[0]).normalize();
            if normal.dot(scene.camera.eye - world[0]) <= 0.0 {
                continue;
            }
            let lit = light_surface(&scene.lights, world[0], normal, scene.camera.eye, 1.0, false);
            let colour = shade(
                material,
                SurfaceLight {
                    specular: Vec3::ZERO,
                    ..lit
                },
            );
            triangles.push(FlatTriangle {
                positions: world.map(|p| vp.project_point3(p)),
                colour,
            });
        }
    }
    rasterize(
        TILE.0,
        TILE.1,
        BACKGROUND,
        &triangles,
        true,
        ctx.capabilities().sub_pixel_precision_bits,
    )
}

/// A floor of `n`×`n` quads (two triangles each) of side 8, facing up.
fn grid_floor(n: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let step = 8.0 / n as f32;
    for j in 0..=n {
        for i in 0..=n {
            let p = Vec3::new(-4.0 + i as f32 * step, 0.0, 4.0 - j as f32 * step);
            let uv = Vec2::new(i as f32, j as f32) / n as f32;
            mesh.vertices.push(Vertex {
                position: p,
                normal: Vec3::Y,
                uv,
                uv1: uv,
            });
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            // Alternate the diagonal so provoking vertices differ between neighbours.
            if (i + j) % 2 == 0 {
                mesh.indices
                    .extend([a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
            } else {
                mesh.indices
                    .extend([a + 1, a + n + 2, a + n + 1, a + 1, a + n + 1, a]);
            }
        }
    }
    mesh
}

pub(super) fn flat_shading(ctx: &GpuContext) -> Result<CaseOutput> {
    let flat = |colour| Material {
        shading: ShadingModel::Flat,
        ..Material::coloured(colour)
    };
    let sky = Light {
        name: "sky".into(),
        colour: Vec3::splat(0.15),
        kind: LightKind::Ambient,
        range: None,
    };
    // Left: a cube under a sun, so each face is one Lambert colour.
    let sun = Light {
        name: "sun".into(),
        colour: Vec3::splat(0.8),
        kind: LightKind::Directional {
            direction: Vec3::new(0.4, 1.0, 0.7).normalize(),
        },
        range: None,
    };
    let cube = Scene {
        meshes: vec![Mesh::cube(1.0)],
        textures: vec![],
        materials: vec![flat(Vec4::new(0.9, 0.6, 0.3, 1.0))],
        objects: vec![Object {
            mesh: 0,
            material: 0,
            transform: Mat4::from_rotation_y(0.5) * Mat4::from_scale(Vec3::splat(3.0)),
        }],
        camera: camera(),
        lights: vec![sky.clone(), sun],
        background: lightshow::reference::colour::linear_of_display(BACKGROUND),
        tonemap: lightshow::scene::Tonemap::None,
        fog: lightshow::scene::Fog::none(),
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    };
    // Right: a 4x4 grid floor under a close point light, where lighting each fragment at its
    // own position (or a triangle at another vertex) shows.
    let bulb = Light {
        name: "bulb".into(),
        colour: Vec3::new(1.0, 0.85, 0.7),
        kind: LightKind::Point {
            position: Vec3::new(0.7, 1.5, -0.4),
            attenuation: Attenuation {
                constant: 1.0,
                linear: 0.2,
                quadratic: 0.15,
            },
        },
        range: None,
    };
    let mut grid = floor_scene(vec![sky, bulb], flat(Vec4::new(0.8, 0.8, 0.9, 1.0)));
    grid.meshes = vec![grid_floor(4)];
    let mut tiles = Vec::new();
    let mut checks = Vec::new();
    for (scene, what) in [(&cube, "cube"), (&grid, "grid")] {
        let actual = render_tile(ctx, scene)?;
        let reference = flat_reference(ctx, scene);
        let distinct = |image: &image::RgbaImage| {
            image
                .pixels()
                .map(|p| p.0)
                .collect::<std::collections::HashSet<_>>()
                .len()
        };
        let triangles = scene.meshes[0].indices.len() / 3;
        // One colour per triangle at most, plus the background.
        checks.push(Check::at_most(
            if what == "cube" {
                "cube_distinct_colours"
            } else {
                "grid_distinct_colours"
            },
            distinct(&actual) as f64,
            (triangles + 1) as f64,
        ));
        tiles.push((reference.image, actual, reference.certain));
    }
    let mut out = side_by_side(&tiles);
    out.checks = checks;
    out.notes.push(
        "a flat cube under a sun; a 32-triangle floor under a point light, lit at each triangle's first vertex"
            .into(),
    );
    Ok(out)
}

pub(super) fn exponent_zero(ctx: &GpuContext) -> Result<CaseOutput> {
    // Left: a spot with p = 0 low over the floor, pointing along +x: the half-space in front of
    // it is lit as by a point light, the floor behind it is black. Right: a highlight with
    // m = 0 under a sun: full wherever the reflection faces the eye (r·v > 0), none elsewhere.
    let spot_position = Vec3::new(0.0, 0.5, 0.0);
    let axis = Vec3::new(1.0, -0.3, 0.0).normalize();
    let spot = Light {
        name: "spot p = 0".into(),
        colour: Vec3::new(1.0, 0.9, 0.8),
        kind: LightKind::Spot {
            position: spot_position,
            direction: axis,
            falloff: SpotFalloff::Exponent(0.0),
            attenuation: Attenuation {
                constant: 1.0,
                linear: 0.3,
                quadratic: 0.0,
            },
        },
        range: None,
    };
    let spot_scene = floor_scene(vec![spot], super::lighting_cases::grey());
    let sun_direction = Vec3::new(0.0, 1.0, 1.0).normalize();
    let sun = Light {
        name: "sun".into(),
        colour: Vec3::splat(0.7),
        kind: LightKind::Directional {
            direction: sun_direction,
        },
        range: None,
    };
    let glossy = Material {
        specular: Vec3::splat(0.5),
        shininess: 0.0,
        ..Material::coloured(Vec4::new(0.2, 0.25, 0.4, 1.0))
    };
    let gloss_scene = floor_scene(vec![sun], glossy.clone());
    let eye = spot_scene.camera.eye;
    let (behind, past_reflection) = (std::cell::Cell::new(0usize), std::cell::Cell::new(0usize));
    // Within 1% of the edge the GPU's rounding may fall either way: those pixels are skipped.
    let (spot_expected, spot_certain) = floor_image(|p, _, _| {
        let c = axis.dot((p - spot_position).normalize());
        if c.abs() < 0.01 {
            return None;
        }
        behind.set(behind.get() + usize::from(c < 0.0));
        let lit = light_surface(&spot_scene.lights, p, Vec3::Y, eye, 1.0, false);
        Some(shade(&spot_scene.materials[0], lit))
    });
    let (gloss_expected, gloss_certain) = floor_image(|p, _, _| {
        let s = reflect(-sun_direction, Vec3::Y).dot((eye - p).normalize());
        if s.abs() < 0.01 {
            return None;
        }
        past_reflection.set(past_reflection.get() + usize::from(s < 0.0));
        let lit = light_surface(&gloss_scene.lights, p, Vec3::Y, eye, 0.0, false);
        Some(shade(&glossy, lit))
    });
    let (behind, past_reflection) = (behind.get(), past_reflection.get());
    let spot_actual = render_tile(ctx, &spot_scene)?;
    let gloss_actual = render_tile(ctx, &gloss_scene)?;
    let mut out = side_by_side(&[
        (spot_expected, spot_actual, spot_certain),
        (gloss_expected, gloss_actual, gloss_certain),
    ]);
    // Both regions must be in the picture, or the case proves nothing about the edge.
    out.checks.push(Check::at_least(
        "floor_pixels_behind_the_spot",
        behind as f64,
        200.0,
    ));
    out.checks.push(Check::at_least(
        "floor_pixels_past_the_reflection",
        past_reflection as f64,
        200.0,
    ));
    out.notes.push(format!(
        "spot p = 0: {behind} floor pixels behind it (black); highlight m = 0: {past_reflection} floor pixels past \
         the reflection (no highlight)"
    ));
    Ok(out)
}
