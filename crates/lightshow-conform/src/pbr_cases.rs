//! glTF metallic-roughness cases: spheres of four materials lit by a directional and a point
//! light against the BRDF's twin, pixel by pixel; the white furnace (a uniform environment
//! of radiance 1 must come back as 1 from metals and dielectrics at every roughness, which
//! the split sum only manages with its multiple-scattering compensation); and image-based
//! light from a smooth environment against the twin's irradiance and prefiltered integrals.

use glam::Vec3;
use image::RgbaImage;

use super::compare::Tolerance;
use super::environment_cases::{
    SIZE, direction_colour, direction_faces, env_scene, float_texture, render, sphere_hit, unit_sphere,
};
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::reference::clearcoat::{coat_direct, coat_fresnel, coat_ibl_weight, coat_roughness, coated};
use lightshow::reference::lighting::light_arriving;
use lightshow::reference::pbr::{
    Surface, brdf_lookup, brdf_table, direct, ibl_weights, irradiance, prefiltered,
};
use lightshow::reference::tonemap::display;
use lightshow::render::passes::ibl::{
    BRDF_TABLE_SAMPLES, BRDF_TABLE_SIZE, IRRADIANCE_GRID, PREFILTER_SAMPLES,
};
use lightshow::scene::{
    Attenuation, Environment, EnvironmentSource, Light, LightKind, Material, Scene, ShadingModel, Texture,
    Tonemap, UpAxis,
};

/// A PBR material of `base` colour, metalness and roughness.
pub(super) fn pbr(base: Vec3, metallic: f32, roughness: f32) -> Material {
    Material {
        shading: ShadingModel::Pbr,
        metallic,
        roughness,
        ..Material::coloured(base.extend(1.0))
    }
}

fn surface(m: &Material) -> Surface {
    Surface {
        base: m.base_colour.truncate(),
        metallic: m.metallic,
        roughness: m.roughness,
        dielectric_f0: m.dielectric_f0,
        specular_weight: m.dielectric_specular.weight,
        specular_colour: m.dielectric_specular.colour,
    }
}

/// One unit sphere of `material` at the origin in `scene`'s environment.
fn sphere_scene(material: Material, textures: Vec<Texture>, environment: Option<Environment>) -> Scene {
    let mut scene = env_scene(
        textures,
        environment.clone().unwrap_or(Environment {
            source: EnvironmentSource::Faces([0; 6]),
            size: 1,
            sphere_map: None,
            up: UpAxis::Y,
            background: false,
        }),
        vec![material],
        unit_sphere(),
    );
    scene.environment = environment;
    // Finer than the environment cases' sphere: a tight GGX lobe falls by 20× per radian of
    // normal, so the interpolated normals' error must stay well under 1e-3 rad.
    scene.meshes[0] = lightshow::scene::Mesh::sphere(1.0, 192, 96);
    scene
}

/// Expected and actual HDR colours of one sphere render, with the pixels both sides agree
/// are certain: on the sphere with all four neighbours on it too and not seen at a grazing
/// angle, or off it with all four off (the silhouette is skipped).
pub(super) struct Tile {
    pub(super) expected: Vec<Vec3>,
    pub(super) actual: Vec<Vec3>,
    pub(super) certain: Vec<bool>,
}

fn tile(ctx: &GpuContext, scene: &Scene, shade: impl Fn(Vec3, Vec3) -> Vec3) -> Result<Tile> {
    let (_, hdr, _) = render(ctx, scene)?;
    let background = Vec3::from_slice(&scene.background[..3]);
    let hit = |x: i32, y: i32| sphere_hit(scene, x as f32 + 0.5, y as f32 + 0.5);
    let mut t = Tile {
        expected: Vec::new(),
        actual: Vec::new(),
        certain: Vec::new(),
    };
    for y in 0..SIZE as i32 {
        for x in 0..SIZE as i32 {
            let centre = hit(x, y);
            let neighbours = [(1, 0), (-1, 0), (0, 1), (0, -1)].map(|(dx, dy)| hit(x + dx, y + dy).is_some());
            // Grazing views (n·v < 0.2) are skipped too: there the tessellated sphere's
            // normals, off by up to 5e-4 rad, move the visibility term by several percent.
            let grazing = centre.is_some_and(|(p, d)| -d.dot(p.normalize()) < 0.2);
            t.certain
                .push(!grazing && neighbours.iter().all(|&n| n == centre.is_some()));
            t.expected.push(match centre {
                Some((p, d)) => shade(p.normalize(), -d),
                None => background,
            });
            t.actual
                .push(Vec3::from_slice(&hdr[(y as u32 * SIZE + x as u32) as usize][..3]));
        }
    }
    Ok(t)
}

/// The tiles side by side as displayed images (expected, actual), certain masks joined.
fn join(tiles: &[Tile]) -> (RgbaImage, RgbaImage, Vec<bool>) {
    let width = SIZE * tiles.len() as u32;
    let pick = |f: &dyn Fn(&Tile, usize) -> Vec3| {
        RgbaImage::from_fn(width, SIZE, |x, y| {
            let (t, i) = (&tiles[(x / SIZE) as usize], (y * SIZE + x % SIZE) as usize);
            image::Rgba(display(Tonemap::None, f(t, i).extend(1.0)))
        })
    };
    let expected = pick(&|t, i| t.expected[i]);
    let actual = pick(&|t, i| t.actual[i]);
    let certain = (0..width * SIZE)
        .map(|i| {
            let (x, y) = (i % width, i / width);
            tiles[(x / SIZE) as usize].certain[(y * SIZE + x % SIZE) as usize]
        })
        .collect();
    (expected, actual, certain)
}

/// The largest HDR error over certain pixels, relative to max(expected, `floor`) per
/// channel, and where it is.
fn worst_relative(tiles: &[Tile], floor: f32) -> (f64, String) {
    let (mut worst, mut at) = (0.0f32, String::new());
    for (k, t) in tiles.iter().enumerate() {
        for i in 0..t.expected.len() {
            let e = (t.actual[i] - t.expected[i]).abs() / t.expected[i].max(Vec3::splat(floor));
            if t.certain[i] && e.max_element() > worst {
                worst = e.max_element();
                at = format!(
                    "worst HDR error in tile {k} at ({}, {}): expected {:.4}, actual {:.4}",
                    i as u32 % SIZE,
                    i as u32 / SIZE,
                    t.expected[i],
                    t.actual[i]
                );
            }
        }
    }
    (f64::from(worst), at)
}

/// Two directional lights: a sun from the upper right, and a rim light from behind and
/// above, where v·h is small and Schlick's Fresnel dominates.
pub(super) fn sun_and_rim() -> Vec<Light> {
    vec![
        Light {
            name: "sun".into(),
            colour: Vec3::splat(1.2),
            kind: LightKind::Directional {
                direction: Vec3::new(0.5, 0.6, 0.8).normalize(),
            },
            range: None,
        },
        Light {
            name: "rim".into(),
            colour: Vec3::splat(1.5),
            kind: LightKind::Directional {
                direction: Vec3::new(0.0, 0.9, -0.45).normalize(),
            },
            range: None,
        },
    ]
}

pub(super) fn direct_lights(ctx: &GpuContext) -> Result<CaseOutput> {
    // Four materials spanning the model (a rough and a smooth dielectric, two metals) lit
    // only by punctual lights: a directional light from the upper right, a rim light from
    // behind, and a point light with 1/(a+bd+cd²) to the left. No environment, so image-based light is black.
    let materials = [
        pbr(Vec3::new(0.8, 0.1, 0.1), 0.0, 0.35),
        pbr(Vec3::new(1.0, 0.78, 0.34), 1.0, 0.3),
        pbr(Vec3::new(0.9, 0.9, 0.9), 0.0, 0.9),
        pbr(Vec3::new(0.95, 0.64, 0.54), 1.0, 0.6),
    ];
    let mut lights = sun_and_rim();
    lights.extend([Light {
        name: "lamp".into(),
        colour: Vec3::new(1.2, 1.4, 2.0),
        kind: LightKind::Point {
            position: Vec3::new(-2.0, -0.5, 2.0),
            attenuation: Attenuation {
                constant: 1.0,
                linear: 0.1,
                quadratic: 0.05,
            },
        },
        range: None,
    }]);
    let mut tiles = Vec::new();
    for m in materials {
        let mut scene = sphere_scene(m.clone(), Vec::new(), None);
        scene.lights = lights.clone();
        let s = surface(&m);
        let lights = &scene.lights;
        tiles.push(tile(ctx, &scene, |n, v| {
            lights
                .iter()
                .filter_map(|light| light_arriving(light, n))
                .map(|(l, radiance)| direct(n, v, l, radiance, s))
                .sum()
        })?);
    }
    Ok(tiles_output(&tiles, Vec::new(), Vec::new()))
}

/// Six faces of one radiance.
fn uniform_faces(radiance: f32) -> Vec<Texture> {
    (0..6)
        .map(|i| {
            float_texture(&format!("face {i}"), 16, 16, |_, _| {
                [radiance, radiance, radiance, 1.0]
            })
        })
        .collect()
}

fn faces(size: u32) -> Environment {
    Environment {
        source: EnvironmentSource::Faces([0, 1, 2, 3, 4, 5]),
        size,
        sphere_map: None,
        up: UpAxis::Y,
        background: false,
    }
}

pub(super) fn white_furnace(ctx: &GpuContext) -> Result<CaseOutput> {
    // White metals and dielectrics in a uniform environment of radiance 1 with no lights:
    // energy conservation says each comes back as 1 everywhere. The twin is the split sum
    // with the twin's BRDF table: prefiltered radiance and irradiance are both exactly 1.
    let table = brdf_table(BRDF_TABLE_SIZE, BRDF_TABLE_SAMPLES);
    let mut tiles = Vec::new();
    let mut furnace = Vec::new();
    for (metallic, roughness) in [
        (1.0, 0.1),
        (1.0, 0.5),
        (1.0, 1.0),
        (0.0, 0.1),
        (0.0, 0.5),
        (0.0, 1.0),
    ] {
        let m = pbr(Vec3::ONE, metallic, roughness);
        let mut scene = sphere_scene(m.clone(), uniform_faces(1.0), Some(faces(16)));
        scene.lights.clear();
        let s = surface(&m);
        let t = tile(ctx, &scene, |n, v| {
            let n_dot_v = n.dot(v).clamp(0.0, 1.0);
            let ab = brdf_lookup(&table, BRDF_TABLE_SIZE, n_dot_v, roughness.max(0.03));
            let (specular, diffuse) = ibl_weights(n_dot_v, ab, s);
            specular + diffuse
        })?;
        // The GPU's mean over the sphere's certain pixels, the furnace's figure.
        let on: Vec<f32> = (0..t.actual.len())
            .filter(|&i| {
                t.certain[i]
                    && sphere_hit(
                        &scene,
                        (i as u32 % SIZE) as f32 + 0.5,
                        (i as u32 / SIZE) as f32 + 0.5,
                    )
                    .is_some()
            })
            .map(|i| t.actual[i].x)
            .collect();
        furnace.push((
            metallic,
            roughness,
            on.iter().sum::<f32>() / on.len().max(1) as f32,
            on.iter().cloned().fold(f32::MAX, f32::min),
        ));
        tiles.push(t);
    }
    let (worst, at) = worst_relative(&tiles, 0.05);
    let lowest_mean = furnace.iter().map(|f| f.2).fold(f32::MAX, f32::min);
    let highest_mean = furnace.iter().map(|f| f.2).fold(f32::MIN, f32::max);
    let (expected, actual, certain) = join(&tiles);
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(2));
    out.certain = Some(certain);
    out.checks.extend([
        Check::at_most("worst_relative_hdr_error", worst, 0.02),
        Check::at_least("lowest_mean_radiance", f64::from(lowest_mean), 0.99),
        Check::at_most("highest_mean_radiance", f64::from(highest_mean), 1.01),
    ]);
    out.notes.push(at);
    out.notes.push(format!(
        "mean (lowest) returned radiance per (metallic, roughness): {}",
        furnace
            .iter()
            .map(|(m, r, mean, low)| format!("({m}, {r}): {mean:.4} ({low:.4})"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    Ok(out)
}

pub(super) fn smooth_environment(ctx: &GpuContext) -> Result<CaseOutput> {
    // Image-based light from an environment holding each direction as colour, (d+1)/2: its
    // irradiance and GGX-prefiltered radiance vary smoothly, so the twin's integrals of the
    // exact function predict the device's cubes made from texels. Three materials: a rough
    // dielectric (mostly irradiance), a half-metal and a polished metal (mostly the
    // prefiltered cube, at three of its mips).
    let table = brdf_table(BRDF_TABLE_SIZE, BRDF_TABLE_SAMPLES);
    let radiance = |d: Vec3| direction_colour(d).truncate();
    let mut tiles = Vec::new();
    for m in [
        pbr(Vec3::new(0.9, 0.9, 0.9), 0.0, 0.8),
        pbr(Vec3::new(0.7, 0.8, 0.9), 0.5, 0.5),
        pbr(Vec3::new(0.95, 0.95, 0.95), 1.0, 0.25),
    ] {
        let mut scene = sphere_scene(m.clone(), direction_faces(), Some(faces(64)));
        scene.lights.clear();
        let s = surface(&m);
        tiles.push(tile(ctx, &scene, |n, v| {
            let n_dot_v = n.dot(v).clamp(0.0, 1.0);
            let ab = brdf_lookup(&table, BRDF_TABLE_SIZE, n_dot_v, m.roughness);
            let (specular, diffuse) = ibl_weights(n_dot_v, ab, s);
            let r = 2.0 * n.dot(v) * n - v;
            let e = irradiance(radiance, n, IRRADIANCE_GRID.0, IRRADIANCE_GRID.1 / 4);
            specular * prefiltered(radiance, r, m.roughness, PREFILTER_SAMPLES / 4) + diffuse * e
        })?);
    }
    let (worst, at) = worst_relative(&tiles, 0.25);
    let (expected, actual, certain) = join(&tiles);
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(6));
    out.certain = Some(certain);
    out.checks
        .push(Check::at_most("worst_relative_hdr_error", worst, 0.03));
    out.notes.push(at);
    Ok(out)
}

/// Two tiles of a sphere of `m`, each against the twin: under `lights` alone, then in a
/// uniform environment of radiance 1 alone (the split sum, with the BRDF `table`); each with
/// its emission, and its clear coat over both when it has one (on the sphere's own normal).
pub(super) fn lit_and_ambient_tiles(
    ctx: &GpuContext,
    m: &Material,
    table: &[glam::Vec2],
    lights: &[Light],
) -> Result<[Tile; 2]> {
    let s = surface(m);
    let coat = m.clearcoat;
    let mut lit = sphere_scene(m.clone(), Vec::new(), None);
    lit.lights = lights.to_vec();
    let arriving = &lit.lights;
    let lit_tile = tile(ctx, &lit, |n, v| {
        let (mut under, mut layer) = (Vec3::ZERO, Vec3::ZERO);
        for (l, radiance) in arriving.iter().filter_map(|light| light_arriving(light, n)) {
            under += direct(n, v, l, radiance, s);
            layer += coat_direct(n, v, l, radiance, coat.roughness);
        }
        coated(under + m.emission, layer, coat.factor, coat_fresnel(n, v))
    })?;
    let mut ambient = sphere_scene(m.clone(), uniform_faces(1.0), Some(faces(16)));
    ambient.lights.clear();
    let ambient_tile = tile(ctx, &ambient, |n, v| {
        let n_dot_v = n.dot(v).clamp(0.0, 1.0);
        let ab = brdf_lookup(table, BRDF_TABLE_SIZE, n_dot_v, m.roughness);
        let (specular, diffuse) = ibl_weights(n_dot_v, ab, s);
        let coat_ab = brdf_lookup(table, BRDF_TABLE_SIZE, n_dot_v, coat_roughness(coat.roughness));
        coated(
            specular + diffuse + m.emission,
            Vec3::splat(coat_ibl_weight(coat_ab)),
            coat.factor,
            coat_fresnel(n, v),
        )
    })?;
    Ok([lit_tile, ambient_tile])
}

/// The output of a case made of `tiles`: every tile against the twin within 2 codes and 2%
/// of HDR radiance, then `checks`; where the worst pixel is, then `notes`.
pub(super) fn tiles_output(tiles: &[Tile], checks: Vec<Check>, notes: Vec<String>) -> CaseOutput {
    let (worst, at) = worst_relative(tiles, 0.05);
    let (expected, actual, certain) = join(tiles);
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(2));
    out.certain = Some(certain);
    out.checks
        .push(Check::at_most("worst_relative_hdr_error", worst, 0.02));
    out.checks.extend(checks);
    out.notes.push(at);
    out.notes.extend(notes);
    out
}

/// The note naming the materials of tiles made in (direct lights, uniform environment) pairs.
pub(super) fn pairs_note(names: &[&str]) -> String {
    format!(
        "tiles in pairs (direct lights, uniform environment): {}",
        names.join("; ")
    )
}

/// KHR_materials_ior: dielectric spheres whose index of refraction sets Fresnel's F0 as
/// `((ior − 1)/(ior + 1))²`: ior 1 (no specular reflection at normal incidence), 1.33
/// (water), 1.5 (the default, 0.04) and 2.5 (0.184), under the direct lights of
/// `direct_lights` and then in a uniform environment (the split sum's F0 too), each pixel
/// against the twin.
pub(super) fn dielectric_ior(ctx: &GpuContext) -> Result<CaseOutput> {
    let table = brdf_table(BRDF_TABLE_SIZE, BRDF_TABLE_SAMPLES);
    let lights = sun_and_rim();
    let mut tiles = Vec::new();
    let mut f0s = Vec::new();
    for ior in [1.0, 1.33, 1.5, 2.5] {
        let m = Material {
            dielectric_f0: lightshow::scene::dielectric_f0_of(ior),
            ..pbr(Vec3::new(0.2, 0.35, 0.8), 0.0, 0.3)
        };
        f0s.push(format!("{ior}: {:.4}", m.dielectric_f0));
        tiles.extend(lit_and_ambient_tiles(ctx, &m, &table, &lights)?);
    }
    Ok(tiles_output(
        &tiles,
        Vec::new(),
        vec![format!(
            "tiles in pairs (direct lights, uniform environment) per ior; F0 per ior: {}",
            f0s.join(", ")
        )],
    ))
}
