//! Light sources and shading models on analytic geometry, against the CPU lighting
//! reference: a floor plane (point-light attenuation, spot fall-off, Phong against Gouraud)
//! and a flat-shaded cube.

use glam::{Mat4, Vec2, Vec3, Vec4};
use image::RgbaImage;

use super::CaseOutput;
use super::compare::Tolerance;
use crate::camera_frame::camera_frame;
use crate::{CaseError, Result};
use lightshow::gpu::GpuContext;
use lightshow::reference::colour::linear_of_display;
use lightshow::reference::lighting::{SurfaceLight, light_surface};
use lightshow::reference::raster::TexturedQuad;
use lightshow::reference::tonemap::{display, display_from_hdr};
use lightshow::render::{OffscreenTarget, SceneRenderer};
use lightshow::scene::{
    Attenuation, Camera, Light, LightKind, Material, Mesh, Object, Scene, ShadingModel, SpotFalloff, Tonemap,
    Vertex,
};

/// One tile of the case images.
pub(super) const TILE: (u32, u32) = (96, 72);
pub(super) const BACKGROUND: [u8; 4] = [10, 12, 20, 255];
const HALF: f32 = 4.0;
/// Why the lighting cases get 2 codes.
pub(super) const LIGHTING_TOLERANCE: &str = "2 codes: the GPU interpolates world positions and normals in f32 and \
    evaluates pow/normalize with its own precision; the 8-bit rounding adds half a code";

pub(super) fn camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 5.0, 6.0),
        target: Vec3::new(0.0, 0.0, -0.5),
        up: Vec3::Y,
        fov_y: 50f32.to_radians(),
        near: 0.1,
        far: 100.0,
        orthographic: None,
    }
}

/// A floor square of side 2·HALF as two large triangles; its second UV set is the first
/// turned a quarter and scaled (see [`floor_uv1`]), so a stage reading the wrong set shows.
fn floor_mesh() -> Mesh {
    let corners = [(-HALF, HALF), (HALF, HALF), (HALF, -HALF), (-HALF, -HALF)];
    Mesh {
        vertices: corners
            .iter()
            .map(|&(x, z)| {
                let p = Vec3::new(x, 0.0, z);
                Vertex {
                    position: p,
                    normal: Vec3::Y,
                    uv: floor_uv(p),
                    uv1: floor_uv1(p),
                }
            })
            .collect(),
        indices: vec![0, 1, 2, 0, 2, 3],
        tangents: None,
        ..Default::default()
    }
}

pub(super) fn floor_scene(lights: Vec<Light>, material: Material) -> Scene {
    Scene {
        meshes: vec![floor_mesh()],
        textures: vec![],
        materials: vec![material],
        objects: vec![Object {
            mesh: 0,
            material: 0,
            transform: Mat4::IDENTITY,
        }],
        camera: camera(),
        lights,
        background: linear_of_display(BACKGROUND),
        tonemap: Tonemap::None,
        fog: lightshow::scene::Fog::none(),
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    }
}

pub(super) fn view_proj() -> Mat4 {
    camera().view_projection(TILE.0 as f32 / TILE.1 as f32)
}

/// The floor as the lookup verifier's quad (for coverage).
pub(super) fn floor_quad() -> TexturedQuad {
    let vp = view_proj();
    let corners = [(-HALF, HALF), (HALF, HALF), (HALF, -HALF), (-HALF, -HALF)];
    TexturedQuad {
        clip: corners.map(|(x, z)| vp * Vec4::new(x, 0.0, z, 1.0)),
        uv: [Vec2::ZERO; 4],
    }
}

/// Where the ray through pixel (x, y)'s centre meets the floor plane.
pub(super) fn floor_point(x: u32, y: u32) -> Vec3 {
    floor_point_at(x as f32 + 0.5, y as f32 + 0.5)
}

/// Where the ray through screen point (x, y), in pixels, meets the floor plane.
pub(super) fn floor_point_at(x: f32, y: f32) -> Vec3 {
    let inverse = view_proj().inverse();
    let ndc = Vec2::new(x / TILE.0 as f32 * 2.0 - 1.0, y / TILE.1 as f32 * 2.0 - 1.0);
    let near = inverse.project_point3(ndc.extend(0.0));
    let far = inverse.project_point3(ndc.extend(1.0));
    near + (far - near) * (near.y / (near.y - far.y))
}

/// The linear light of `material` lit by `light`: albedo × diffuse + specular colour ×
/// specular.
pub(super) fn shade_linear(material: &Material, light: SurfaceLight) -> Vec4 {
    let c = material.base_colour.truncate() * light.diffuse + material.specular * light.specular;
    c.extend(material.base_colour.w)
}

/// What the renderer stores for `material` lit by `light`: [`shade_linear`], then the
/// display transform (no tone mapping).
pub(super) fn shade(material: &Material, light: SurfaceLight) -> [u8; 4] {
    display_from_hdr(Tonemap::None, shade_linear(material, light))
}

/// The floor's first texture coordinate at a floor point, as `floor_mesh` maps it.
fn floor_uv(p: Vec3) -> Vec2 {
    Vec2::new((p.x + HALF) / (2.0 * HALF), (HALF - p.z) / (2.0 * HALF))
}

/// The floor's second texture coordinate: the first turned a quarter and scaled, u1 = 0.2 +
/// 0.6 v and v1 = 0.1 + 0.8 u (linear in the position, so interpolation keeps it exact).
fn floor_uv1(p: Vec3) -> Vec2 {
    let uv = floor_uv(p);
    Vec2::new(0.2 + 0.6 * uv.y, 0.1 + 0.8 * uv.x)
}

/// The mask of the floor's checked pixels: the background far enough outside the floor, and
/// each pixel far enough inside it for which `inside(x, y)` says it is checked (having written
/// its references).
pub(super) fn floor_mask(mut inside: impl FnMut(u32, u32) -> bool) -> Vec<bool> {
    let quad = floor_quad();
    let mut certain = vec![false; (TILE.0 * TILE.1) as usize];
    for y in 0..TILE.1 {
        for x in 0..TILE.0 {
            let i = (y * TILE.0 + x) as usize;
            certain[i] = if quad.covers(TILE.0, TILE.1, x, y, 1.0) {
                inside(x, y)
            } else {
                !quad.covers(TILE.0, TILE.1, x, y, -1.0)
            };
        }
    }
    certain
}

/// A reference image of the floor: `colour_at(point, uv, uv1)` for pixels far enough inside
/// it (`None` leaves a pixel unchecked), the background far enough outside, and the mask of
/// the pixels checked.
pub(super) fn floor_image(colour_at: impl Fn(Vec3, Vec2, Vec2) -> Option<[u8; 4]>) -> (RgbaImage, Vec<bool>) {
    let mut image = RgbaImage::from_pixel(TILE.0, TILE.1, image::Rgba(BACKGROUND));
    let certain = floor_mask(|x, y| {
        let p = floor_point(x, y);
        let colour = colour_at(p, floor_uv(p), floor_uv1(p));
        if let Some(colour) = colour {
            image.put_pixel(x, y, image::Rgba(colour));
        }
        colour.is_some()
    });
    (image, certain)
}

/// The floor lit per pixel (Phong or Blinn-Phong).
pub(super) fn floor_reference(scene: &Scene) -> (RgbaImage, Vec<bool>) {
    let material = &scene.materials[0];
    let blinn = material.shading == ShadingModel::BlinnPhong;
    floor_image(|p, _, _| {
        let lit = light_surface(
            &scene.lights,
            p,
            Vec3::Y,
            scene.camera.eye,
            material.shininess,
            blinn,
        );
        Some(shade(material, lit))
    })
}

pub(super) fn render_tile(ctx: &GpuContext, scene: &Scene) -> Result<RgbaImage> {
    let target = OffscreenTarget::new(ctx, TILE.0, TILE.1)?;
    let mut renderer = SceneRenderer::new(ctx, scene)?;
    Ok(camera_frame(ctx, &mut renderer, scene, target)?.0)
}

/// Tiles side by side, with their masks.
pub(super) fn side_by_side(tiles: &[(RgbaImage, RgbaImage, Vec<bool>)]) -> CaseOutput {
    CaseOutput {
        expected: mosaic(&tiles.iter().map(|t| &t.0).collect::<Vec<_>>()),
        actual: mosaic(&tiles.iter().map(|t| &t.1).collect::<Vec<_>>()),
        certain: Some(mosaic_mask(&tiles.iter().map(|t| &t.2[..]).collect::<Vec<_>>())),
        bounds: None,
        tolerance: Tolerance {
            max_channel_error: 2,
            max_outliers: 0,
        },
        checks: Vec::new(),
        notes: Vec::new(),
    }
}

/// Tiles of `TILE` size side by side in one image.
fn mosaic(tiles: &[&RgbaImage]) -> RgbaImage {
    let mut out = RgbaImage::new(TILE.0 * tiles.len() as u32, TILE.1);
    for (t, tile) in tiles.iter().enumerate() {
        image::imageops::replace(&mut out, *tile, i64::from(t as u32 * TILE.0), 0);
    }
    out
}

/// Their masks side by side, as [`mosaic`] lays the tiles.
fn mosaic_mask(masks: &[&[bool]]) -> Vec<bool> {
    let width = TILE.0 * masks.len() as u32;
    let mut certain = vec![false; (width * TILE.1) as usize];
    for (t, mask) in masks.iter().enumerate() {
        for (i, &m) in mask.iter().enumerate() {
            let (x, y) = (i as u32 % TILE.0 + t as u32 * TILE.0, i as u32 / TILE.0);
            certain[(y * width + x) as usize] = m;
        }
    }
    certain
}

/// How far a textured floor's linear light may stray before the display transform: texture
/// filtering weights are exact to `2^-subTexelPrecisionBits`, so a bilinear lookup may move by
/// that much of a unit texel range, and the half-float target rounds by 2^-11 relative. The
/// bounds go through the sRGB encoding, whose slope near black magnifies them: an error made
/// in linear light is judged in linear light.
#[derive(Debug, Clone, Copy)]
pub(super) struct LinearMargin {
    /// Absolute, in linear light.
    pub(super) abs: f32,
    /// Relative to the value.
    pub(super) rel: f32,
}

impl LinearMargin {
    /// The margin of filtered texture lookups on `ctx`'s device.
    pub(super) fn texel(ctx: &GpuContext) -> Self {
        Self {
            abs: 2f32.powi(-(ctx.capabilities().sub_texel_precision_bits as i32)),
            rel: 2f32.powi(-11),
        }
    }
}

/// A floor tile's reference as per-pixel bounds: `colour_at` gives linear light (`None`
/// leaves a pixel unchecked), the bounds are it ± `margin` through the display transform.
pub(super) struct BoundedTile {
    pub(super) expected: RgbaImage,
    pub(super) lo: RgbaImage,
    pub(super) hi: RgbaImage,
    pub(super) certain: Vec<bool>,
}

pub(super) fn floor_bounds(
    margin: LinearMargin,
    colour_at: impl Fn(Vec3, Vec2, Vec2) -> Option<Vec4>,
) -> BoundedTile {
    let quad = floor_quad();
    let background = image::Rgba(BACKGROUND);
    let mut tile = BoundedTile {
        expected: RgbaImage::from_pixel(TILE.0, TILE.1, background),
        lo: RgbaImage::from_pixel(TILE.0, TILE.1, background),
        hi: RgbaImage::from_pixel(TILE.0, TILE.1, background),
        certain: vec![false; (TILE.0 * TILE.1) as usize],
    };
    for y in 0..TILE.1 {
        for x in 0..TILE.0 {
            let i = (y * TILE.0 + x) as usize;
            if !quad.covers(TILE.0, TILE.1, x, y, 1.0) {
                tile.certain[i] = !quad.covers(TILE.0, TILE.1, x, y, -1.0);
                continue;
            }
            let p = floor_point(x, y);
            if let Some(c) = colour_at(p, floor_uv(p), floor_uv1(p)) {
                let d = (c.truncate().abs() * margin.rel + Vec3::splat(margin.abs)).extend(0.0);
                tile.expected
                    .put_pixel(x, y, image::Rgba(display(Tonemap::None, c)));
                tile.lo
                    .put_pixel(x, y, image::Rgba(display(Tonemap::None, c - d)));
                tile.hi
                    .put_pixel(x, y, image::Rgba(display(Tonemap::None, c + d)));
                tile.certain[i] = true;
            }
        }
    }
    tile
}

/// Bounded tiles side by side with what the device rendered; `tolerance` codes beyond the
/// bounds (the final rounding).
pub(super) fn side_by_side_bounded(tiles: &[(BoundedTile, RgbaImage)], tolerance: u8) -> CaseOutput {
    let row = |pick: &dyn Fn(&(BoundedTile, RgbaImage)) -> &RgbaImage| {
        mosaic(&tiles.iter().map(pick).collect::<Vec<_>>())
    };
    CaseOutput {
        expected: row(&|t| &t.0.expected),
        actual: row(&|t| &t.1),
        certain: Some(mosaic_mask(
            &tiles.iter().map(|t| &t.0.certain[..]).collect::<Vec<_>>(),
        )),
        bounds: Some((row(&|t| &t.0.lo), row(&|t| &t.0.hi))),
        tolerance: Tolerance {
            max_channel_error: tolerance,
            max_outliers: 0,
        },
        checks: Vec::new(),
        notes: Vec::new(),
    }
}

pub(super) fn grey() -> Material {
    Material::coloured(Vec4::new(0.9, 0.9, 0.9, 1.0))
}

pub(super) fn point_attenuation(ctx: &GpuContext) -> Result<CaseOutput> {
    // Three attenuations of one coloured point light 2 units above the floor.
    let tiles = [
        Attenuation {
            constant: 1.0,
            linear: 0.0,
            quadratic: 0.0,
        },
        Attenuation {
            constant: 1.0,
            linear: 0.5,
            quadratic: 0.0,
        },
        Attenuation {
            constant: 1.0,
            linear: 0.2,
            quadratic: 0.3,
        },
    ]
    .iter()
    .map(|&attenuation| {
        let light = Light {
            name: "bulb".into(),
            colour: Vec3::new(1.0, 0.8, 0.6),
            kind: LightKind::Point {
                position: Vec3::new(0.5, 2.0, -0.5),
                attenuation,
            },
            range: None,
        };
        let scene = floor_scene(vec![light], grey());
        let (expected, certain) = floor_reference(&scene);
        Ok((expected, render_tile(ctx, &scene)?, certain))
    })
    .collect::<Result<Vec<_>>>()?;
    let mut out = side_by_side(&tiles);
    out.notes
        .push("attenuation (1,0,0), (1,0.5,0), (1,0.2,0.3) of a point light 2 units up".into());
    Ok(out)
}

pub(super) fn spot_falloff(ctx: &GpuContext) -> Result<CaseOutput> {
    // The chapter's exponent for p = 1, 10 and 100, and glTF's cone, pointing down at an
    // angle; outside each cone the floor must be black.
    let spot = |falloff| Light {
        name: "spot".into(),
        colour: Vec3::ONE,
        kind: LightKind::Spot {
            position: Vec3::new(-0.5, 3.0, 0.5),
            direction: Vec3::new(0.2, -1.0, -0.2),
            falloff,
            attenuation: Attenuation::NONE,
        },
        range: None,
    };
    let falloffs = [
        SpotFalloff::Exponent(1.0),
        SpotFalloff::Exponent(10.0),
        SpotFalloff::Exponent(100.0),
        SpotFalloff::Cone {
            inner: 0.2,
            outer: 0.45,
        },
    ];
    let mut dark_outside = 0usize;
    let mut tiles = Vec::new();
    for falloff in falloffs {
        let scene = floor_scene(vec![spot(falloff)], grey());
        let (expected, certain) = floor_reference(&scene);
        let actual = render_tile(ctx, &scene)?;
        if let SpotFalloff::Cone { outer, .. } = falloff {
            // Pixels whose floor point lies outside the outer cone are exactly black.
            let LightKind::Spot {
                position, direction, ..
            } = scene.lights[0].kind
            else {
                unreachable!()
            };
            for (i, &c) in certain.iter().enumerate() {
                let (x, y) = (i as u32 % TILE.0, i as u32 / TILE.0);
                if !c || !floor_quad().covers(TILE.0, TILE.1, x, y, 1.0) {
                    continue;
                }
                let p = floor_point(x, y);
                if direction.normalize().dot((p - position).normalize()) < outer.cos() - 1e-3 {
                    if actual.get_pixel(x, y).0[..3] != [0, 0, 0] {
                        return Err(CaseError::CheckFailed(format!(
                            "light outside the spot's outer cone at pixel ({x}, {y})"
                        )));
                    }
                    dark_outside += 1;
                }
            }
        }
        tiles.push((expected, actual, certain));
    }
    let mut out = side_by_side(&tiles);
    out.notes.push(format!(
        "p = 1, 10, 100 and a cone (0.2, 0.45 rad); {dark_outside} floor pixels outside the cone, all black"
    ));
    Ok(out)
}

pub(super) fn phong_against_gouraud(ctx: &GpuContext) -> Result<CaseOutput> {
    // A highlight in the middle of one large triangle: Phong shows it, Gouraud (lit at the
    // corners only) cannot.
    let sun = Light {
        name: "sun".into(),
        colour: Vec3::splat(0.6),
        kind: LightKind::Directional {
            direction: Vec3::new(0.0, 1.0, -0.9).normalize(),
        },
        range: None,
    };
    let ambient = Light {
        name: "sky".into(),
        colour: Vec3::splat(0.1),
        kind: LightKind::Ambient,
        range: None,
    };
    let material = |shading| Material {
        shading,
        specular: Vec3::splat(0.8),
        shininess: 60.0,
        ..Material::coloured(Vec4::new(0.3, 0.4, 0.8, 1.0))
    };
    let lights = vec![ambient, sun];
    let phong_scene = floor_scene(lights.clone(), material(ShadingModel::Phong));
    let (phong_expected, certain) = floor_reference(&phong_scene);
    let phong = render_tile(ctx, &phong_scene)?;
    let blinn_scene = floor_scene(lights.clone(), material(ShadingModel::BlinnPhong));
    let (blinn_expected, _) = floor_reference(&blinn_scene);
    let blinn = render_tile(ctx, &blinn_scene)?;
    let gouraud_scene = floor_scene(lights, material(ShadingModel::Gouraud));
    let gouraud_expected = gouraud_reference(&gouraud_scene);
    let gouraud = render_tile(ctx, &gouraud_scene)?;
    let peak = |image: &RgbaImage| image.pixels().map(|p| p[0]).max().unwrap_or(0);
    let (phong_peak, gouraud_peak) = (peak(&phong), peak(&gouraud));
    if phong_peak < 150 || gouraud_peak > 120 {
        return Err(CaseError::CheckFailed(format!(
            "expected a highlight with Phong and none with Gouraud; peak red {phong_peak} and {gouraud_peak}"
        )));
    }
    let mut out = side_by_side(&[
        (phong_expected, phong, certain.clone()),
        (blinn_expected, blinn, certain.clone()),
        (gouraud_expected, gouraud, certain),
    ]);
    out.notes
        .push(format!("peak red: Phong {phong_peak}, Gouraud {gouraud_peak}"));
    Ok(out)
}

/// Gouraud: the lighting at the four corners, interpolated perspective-correctly (colour is
/// a `smooth` varying, in linear light) across each triangle, then displayed.
fn gouraud_reference(scene: &Scene) -> RgbaImage {
    let material = &scene.materials[0];
    let corners = [(-HALF, HALF), (HALF, HALF), (HALF, -HALF), (-HALF, -HALF)];
    let colours: Vec<Vec3> = corners
        .iter()
        .map(|&(x, z)| {
            let lit = light_surface(
                &scene.lights,
                Vec3::new(x, 0.0, z),
                Vec3::Y,
                scene.camera.eye,
                material.shininess,
                false,
            );
            material.base_colour.truncate() * lit.diffuse + material.specular * lit.specular
        })
        .collect();
    // Interpolate (r, g) and (b, 0) as texture coordinates through the quad's footprints.
    let mut quad_rg = floor_quad();
    quad_rg.uv = std::array::from_fn(|i| Vec2::new(colours[i].x, colours[i].y));
    let mut quad_b = floor_quad();
    quad_b.uv = std::array::from_fn(|i| Vec2::new(colours[i].z, 0.0));
    RgbaImage::from_fn(TILE.0, TILE.1, |x, y| {
        let rg = quad_rg.footprints(TILE.0, TILE.1, x, y, true, 0.0);
        let b = quad_b.footprints(TILE.0, TILE.1, x, y, true, 0.0);
        match (rg.first(), b.first()) {
            (Some(rg), Some(b)) if quad_rg.covers(TILE.0, TILE.1, x, y, 0.0) => {
                // Interpolated in linear light, then the display transform.
                image::Rgba(display(
                    Tonemap::None,
                    Vec4::new(rg.centre.x, rg.centre.y, b.centre.x, 1.0),
                ))
            }
            _ => image::Rgba(BACKGROUND),
        }
    })
}

pub(super) fn sphere_lights(ctx: &GpuContext) -> Result<CaseOutput> {
    // A finely tessellated Phong sphere lit by each light type in turn, against the same
    // lights on the true sphere (ray cast per pixel).
    const RADIUS: f32 = 1.5;
    let centre = Vec3::new(0.0, 1.5, 0.0);
    let falloff = SpotFalloff::Cone {
        inner: 0.15,
        outer: 0.35,
    };
    let lights = [
        LightKind::Directional {
            direction: Vec3::new(0.5, 0.8, 0.4).normalize(),
        },
        LightKind::Point {
            position: Vec3::new(1.8, 3.0, 2.2),
            attenuation: Attenuation {
                constant: 1.0,
                linear: 0.1,
                quadratic: 0.05,
            },
        },
        LightKind::Spot {
            position: Vec3::new(-1.0, 4.5, 3.0),
            direction: (centre - Vec3::new(-1.0, 4.5, 3.0)).normalize(),
            falloff,
            attenuation: Attenuation::NONE,
        },
    ];
    let material = Material {
        specular: Vec3::splat(0.5),
        shininess: 20.0,
        ..Material::coloured(Vec4::new(0.8, 0.5, 0.3, 1.0))
    };
    let cam = camera();
    let vp = view_proj();
    let inverse = vp.inverse();
    let pixel_world = 2.0 * (cam.fov_y / 2.0).tan() / TILE.1 as f32;
    let mut tiles = Vec::new();
    for kind in lights {
        let light = Light {
            name: "light".into(),
            colour: Vec3::new(1.0, 0.95, 0.9),
            kind,
            range: None,
        };
        let scene = Scene {
            meshes: vec![Mesh::sphere(RADIUS, 96, 48)],
            textures: vec![],
            materials: vec![material.clone()],
            objects: vec![Object {
                mesh: 0,
                material: 0,
                transform: Mat4::from_translation(centre),
            }],
            camera: cam,
            lights: vec![
                Light {
                    name: "sky".into(),
                    colour: Vec3::splat(0.08),
                    kind: LightKind::Ambient,
                    range: None,
                },
                light,
            ],
            background: linear_of_display(BACKGROUND),
            tonemap: Tonemap::None,
            fog: lightshow::scene::Fog::none(),
            mirrors: Vec::new(),
            reflections: lightshow::scene::Reflections::default(),
            environment: None,
            deformations: Vec::new(),
        };
        let actual = render_tile(ctx, &scene)?;
        let mut expected = RgbaImage::from_pixel(TILE.0, TILE.1, image::Rgba(BACKGROUND));
        let mut certain = vec![true; (TILE.0 * TILE.1) as usize];
        for y in 0..TILE.1 {
            for x in 0..TILE.0 {
                let ndc = Vec2::new(
                    (x as f32 + 0.5) / TILE.0 as f32 * 2.0 - 1.0,
                    (y as f32 + 0.5) / TILE.1 as f32 * 2.0 - 1.0,
                );
                let near = inverse.project_point3(ndc.extend(0.0));
                let dir = (inverse.project_point3(ndc.extend(1.0)) - near).normalize();
                let oc = near - centre;
                let b = oc.dot(dir);
                let closest = (oc - dir * b).length();
                // Near the silhouette the tessellated outline and the true one differ.
                let slack = 2.0 * pixel_world * (centre - cam.eye).length();
                let i = (y * TILE.0 + x) as usize;
                if (closest - RADIUS).abs() < slack {
                    certain[i] = false;
                    continue;
                }
                if closest > RADIUS {
                    continue;
                }
                let t = -b - (RADIUS * RADIUS - closest * closest).sqrt();
                let p = near + dir * t;
                let n = (p - centre).normalize();
                let lit = light_surface(&scene.lights, p, n, cam.eye, material.shininess, false);
                expected.put_pixel(x, y, image::Rgba(shade(&material, lit)));
            }
        }
        let _ = vp;
        tiles.push((expected, actual, certain));
    }
    let mut out = side_by_side(&tiles);
    // The facets of a 96x48 sphere sit up to 0.05% of its radius inside the true sphere and
    // interpolate its normals: measured 1 code, as the flat cases; silhouettes are skipped.
    out.tolerance = Tolerance {
        max_channel_error: 2,
        max_outliers: 0,
    };
    out.notes
        .push("directional, point and spot (cone) light on a Phong sphere".into());
    Ok(out)
}
