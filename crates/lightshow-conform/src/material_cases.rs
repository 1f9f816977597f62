//! Material cases: texture combiners, light, gloss and emission maps, and a normal-mapped
//! bump, on the floor of [`super::lighting_cases`], against the CPU reference.

use glam::{Vec2, Vec3, Vec4};
use image::RgbaImage;

use super::CaseOutput;
use super::compare::Tolerance;
use super::lighting_cases::{
    BACKGROUND, LinearMargin, TILE, floor_bounds, floor_image, floor_scene, grey, shade, side_by_side,
    side_by_side_bounded,
};
use crate::Result;
use crate::camera_frame::camera_frame;
use lightshow::gpu::GpuContext;
use lightshow::reference::colour::{unorm8, unorm8_to_f32};
use lightshow::reference::lighting::{SurfaceLight, light_surface};
use lightshow::reference::tonemap::display;
use lightshow::render::{OffscreenTarget, SceneRenderer};
use lightshow::scene::{AlphaMode, Light, LightKind, Material, Scene, ShadingModel, Tonemap};

/// A `size`×`size` texture from a function of the texel.
fn texture_from(name: &str, size: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> lightshow::scene::Texture {
    let image = RgbaImage::from_fn(size, size, |x, y| image::Rgba(f(x, y)));
    lightshow::scene::Texture::rgba8(name, image, lightshow::scene::TextureEncoding::Linear)
}

fn render_tile_isotropic(ctx: &GpuContext, scene: &Scene) -> Result<RgbaImage> {
    let target = OffscreenTarget::new(ctx, TILE.0, TILE.1)?;
    // Isotropic, so the reference's bilinear lookups at magnification are what the GPU does.
    let mut renderer = SceneRenderer::with_anisotropy(ctx, scene, 1.0)?;
    Ok(camera_frame(ctx, &mut renderer, scene, target)?.0)
}

pub(super) fn combiners(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::reference::combine::combine;
    use lightshow::scene::{CombineOp, TextureStage};
    // Unlit floors, one per op: base colour × a base texture, then one stage. The textures
    // are single colours, so the results are the formulas alone.
    let base = [200u8, 120, 60, 255];
    let stage = [90u8, 180, 240, 160];
    let mut tiles = Vec::new();
    // Twice: opaque (the combined alpha is not written: coverage is 1), and masked at 0.8,
    // where the combined alpha decides coverage (modulate and replace give 0.63 and are
    // cut; decal and add keep the base's 1).
    for alpha in [AlphaMode::Opaque, AlphaMode::Mask(0.8)] {
        for op in [
            CombineOp::Modulate,
            CombineOp::Decal,
            CombineOp::Add,
            CombineOp::Replace,
        ] {
            let material = Material {
                shading: ShadingModel::Unlit,
                stages: vec![TextureStage {
                    texture: 1,
                    uv_set: 0,
                    op,
                }],
                alpha,
                ..Material::textured(0)
            };
            let mut scene = floor_scene(vec![], material);
            scene.textures = vec![
                texture_from("base", 4, |_, _| base),
                texture_from("stage", 4, |_, _| stage),
            ];
            let colour = |c: [u8; 4]| Vec4::from_array(c.map(unorm8_to_f32));
            let combined = combine(op, colour(base), colour(stage));
            let expected_colour = match alpha {
                AlphaMode::Mask(cutoff) if combined.w < cutoff => BACKGROUND,
                _ => display(Tonemap::None, combined.truncate().extend(1.0)),
            };
            let (expected, certain) = floor_image(|_, _, _| Some(expected_colour));
            tiles.push((expected, render_tile_isotropic(ctx, &scene)?, certain));
        }
    }
    let mut out = side_by_side(&tiles);
    out.tolerance = Tolerance {
        max_channel_error: 1,
        max_outliers: 0,
    };
    out.notes
        .push("modulate, decal, add, replace of (200,120,60,255) with (90,180,240,160); opaque, then masked at alpha 0.8".into());
    Ok(out)
}

pub(super) fn maps(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::reference::texture::{TextureLevel, sample_bilinear};
    use lightshow::sampling::SamplerDesc;
    use lightshow::scene::{CombineOp, TextureStage};
    // Three floors: a light map on the second UV set (a ramp with one dark corner: no
    // symmetry hides a wrong UV set) modulating a grey base; a gloss map (bright left, dull
    // right) scaling a highlight; an emission map.
    let lightmap = texture_from("light map", 4, |x, y| {
        if x == 0 && y == 0 {
            [30, 40, 60, 255]
        } else {
            [(120 + x * 45) as u8, (255 - y * 40) as u8, 200, 255]
        }
    });
    let gloss = texture_from(
        "gloss map",
        4,
        |x, _| if x < 2 { [255; 4] } else { [40, 40, 40, 255] },
    );
    let emission = texture_from("emission map", 4, |x, y| {
        [(x * 80) as u8, (y * 80) as u8, 200, 255]
    });
    let grey = texture_from("grey", 4, |_, _| [180, 180, 180, 255]);
    let sun = Light {
        name: "sun".into(),
        colour: Vec3::splat(0.6),
        kind: LightKind::Directional {
            direction: Vec3::new(0.0, 1.0, -0.9).normalize(),
        },
        range: None,
    };
    let sky = Light {
        name: "sky".into(),
        colour: Vec3::splat(0.3),
        kind: LightKind::Ambient,
        range: None,
    };
    let bilinear = SamplerDesc::BILINEAR;
    let level = |t: &lightshow::scene::Texture| TextureLevel::from_rgba8(&t.pixels.to_rgba8());
    let (lightmap_level, gloss_level, emission_level, grey_level) =
        (level(&lightmap), level(&gloss), level(&emission), level(&grey));

    let setups: [(&str, Material, Vec<Light>); 3] = [
        (
            "light map",
            Material {
                shading: ShadingModel::Unlit,
                stages: vec![TextureStage {
                    texture: 1,
                    uv_set: 1,
                    op: CombineOp::Modulate,
                }],
                ..Material::textured(0)
            },
            vec![],
        ),
        (
            "gloss map",
            Material {
                specular: Vec3::splat(0.9),
                shininess: 30.0,
                gloss_map: Some(2),
                ..Material::coloured(Vec4::new(0.3, 0.4, 0.8, 1.0))
            },
            vec![sky.clone(), sun],
        ),
        (
            "emission map",
            Material {
                emission: Vec3::new(1.0, 0.9, 0.8),
                emission_map: Some(3),
                ..Material::coloured(Vec4::ONE)
            },
            vec![],
        ),
    ];
    let mut tiles = Vec::new();
    let margin = LinearMargin::texel(ctx);
    for (what, material, lights) in setups {
        let mut scene = floor_scene(lights, material.clone());
        scene.textures = vec![grey.clone(), lightmap.clone(), gloss.clone(), emission.clone()];
        let actual = render_tile_isotropic(ctx, &scene)?;
        let reference = floor_bounds(margin, |p, uv, uv1| {
            let at = |level: &TextureLevel, uv: Vec2| {
                Vec4::from_array(sample_bilinear(level, uv.x, uv.y, &bilinear))
            };
            let sample = |level: &TextureLevel| at(level, uv);
            let lit = light_surface(
                &scene.lights,
                p,
                Vec3::Y,
                scene.camera.eye,
                material.shininess,
                false,
            );
            let c = match what {
                "light map" => (sample(&grey_level) * at(&lightmap_level, uv1)).truncate(),
                "gloss map" => {
                    material.base_colour.truncate() * lit.diffuse
                        + material.specular * lit.specular * sample(&gloss_level).x
                }
                _ => material.emission * sample(&emission_level).truncate(),
            };
            Some(c.extend(1.0))
        });
        tiles.push((reference, actual));
    }
    let mut out = side_by_side_bounded(&tiles, 1);
    out.notes
        .push("light map (uv1, modulate), gloss map, emission map on a floor".into());
    Ok(out)
}

pub(super) fn normal_mapped_bump(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::reference::normal_map::{NormalMapParams, build_normal_map};
    // A hemisphere bump in a height map, made into a normal map by the chapter's builder and
    // lit on the floor (dot3 in tangent space), against Lambert with the bump's analytic
    // normals.
    const SIZE: u32 = 64;
    let (centre, radius, amplitude, strength) = (Vec2::new(32.0, 18.0), 14.0f32, 0.8f32, 2.0f32);
    let height = |x: f32, y: f32| {
        let r2 = (Vec2::new(x, y) - centre).length_squared();
        if r2 < radius * radius {
            amplitude * (radius * radius - r2).sqrt() / radius
        } else {
            0.0
        }
    };
    let height_map = RgbaImage::from_fn(SIZE, SIZE, |x, y| {
        let v = unorm8(height(x as f32, y as f32));
        image::Rgba([v, v, v, 255])
    });
    let params = NormalMapParams {
        strength,
        ..NormalMapParams::default()
    };
    let normal_map = lightshow::scene::Texture::rgba8(
        "bump normals",
        build_normal_map(&height_map, &params),
        lightshow::scene::TextureEncoding::Linear,
    );
    let sun = Light {
        name: "sun".into(),
        colour: Vec3::splat(0.85),
        kind: LightKind::Directional {
            direction: Vec3::new(-0.6, 0.7, 0.4).normalize(),
        },
        range: None,
    };
    let sky = Light {
        name: "sky".into(),
        colour: Vec3::splat(0.1),
        kind: LightKind::Ambient,
        range: None,
    };
    let material = Material {
        normal_map: Some(0),
        ..grey()
    };
    let mut scene = floor_scene(vec![sky, sun], material.clone());
    scene.textures = vec![normal_map];
    let actual = render_tile_isotropic(ctx, &scene)?;
    let (expected, certain) = floor_image(|p, uv, _| {
        let texel = uv * SIZE as f32 - Vec2::splat(0.5);
        let r = (texel - centre).length();
        // At the rim the height field has a kink the differences smear over ~2 texels.
        if (r - radius).abs() < 2.5 {
            return None;
        }
        // The chapter's differences are 2 texels wide, so the tangent-space normal is
        // (−2S ∂h/∂x, 2S ∂h/∂row, 1) (y up the texture is minus the row direction).
        let (hx, hy) = if r < radius {
            let s = (radius * radius - r * r).sqrt();
            (
                -amplitude * (texel.x - centre.x) / (radius * s),
                -amplitude * (texel.y - centre.y) / (radius * s),
            )
        } else {
            (0.0, 0.0)
        };
        let n_t = Vec3::new(-2.0 * strength * hx, 2.0 * strength * hy, 1.0).normalize();
        // Tangent +x, bitangent up the texture (+z on this floor), normal +y.
        let n = Vec3::new(n_t.x, n_t.z, n_t.y);
        let lit = light_surface(&scene.lights, p, n, scene.camera.eye, 1.0, false);
        Some(shade(
            &material,
            SurfaceLight {
                specular: Vec3::ZERO,
                ..lit
            },
        ))
    });
    let mut out = side_by_side(&[(expected, actual, certain)]);
    out.tolerance = Tolerance {
        max_channel_error: 4,
        max_outliers: 0,
    };
    out.notes.push(format!(
        "hemisphere of radius {radius} texels, amplitude {amplitude}, strength {strength}"
    ));
    Ok(out)
}
