//! Texture shapes beyond 2D: a 1D ramp, an oblique slice through a 3D texture, cube-map face
//! selection and orientation, and 2D-array layer selection. Each pixel's coordinate is a
//! closed-form function of its position (twin of `glsl/lookup.frag`); the bounds are the
//! reference lookups at that coordinate moved by a sub-texel step along each axis.

use glam::{Vec2, Vec3};
use image::RgbaImage;

use super::CaseOutput;
use super::compare::Tolerance;
use super::renderers::{LookupRenderer, LookupShape};
use crate::Result;
use lightshow::gpu::{Format, GpuContext, ImageDesc, ImageDimension, ImageUsage, Sampler};
use lightshow::reference::colour::unorm8;
use lightshow::reference::texture::{
    Rgba, TextureLevel, Volume, array_layer, cube_face, sample_bilinear, sample_nearest,
};
use lightshow::render::{OffscreenTarget, upload_cube, upload_image};
use lightshow::sampling::{AddressMode, SamplerDesc};

/// Why the shape lookups get 2 codes beyond their bounds.
pub(super) const SHAPE_TOLERANCE: &str = "2 codes beyond bounds that hold the coordinate moved a sub-texel step \
    each way: the 8-bit rounding plus the filter-weight precision (subTexelPrecisionBits)";

fn tolerance() -> Tolerance {
    Tolerance {
        max_channel_error: 2,
        max_outliers: 0,
    }
}

/// Bounds from `lookups(f)`, which returns the candidate results at pixel position `f`
/// (0..1), or `None` where the result may go either way.
fn bounds(
    width: u32,
    height: u32,
    lookups: impl Fn(Vec2) -> Option<Vec<Rgba>>,
) -> (RgbaImage, RgbaImage, RgbaImage, Vec<bool>) {
    let mut lo = RgbaImage::new(width, height);
    let mut hi = RgbaImage::new(width, height);
    let mut nominal = RgbaImage::new(width, height);
    let mut certain = vec![false; (width * height) as usize];
    for y in 0..height {
        for x in 0..width {
            let f = Vec2::new((x as f32 + 0.5) / width as f32, (y as f32 + 0.5) / height as f32);
            let Some(candidates) = lookups(f) else { continue };
            let (mut min, mut max) = ([f32::MAX; 4], [f32::MIN; 4]);
            for c in &candidates {
                for k in 0..4 {
                    min[k] = min[k].min(c[k]);
                    max[k] = max[k].max(c[k]);
                }
            }
            nominal.put_pixel(x, y, image::Rgba(candidates[0].map(unorm8)));
            lo.put_pixel(x, y, image::Rgba(min.map(unorm8)));
            hi.put_pixel(x, y, image::Rgba(max.map(unorm8)));
            certain[(y * width + x) as usize] = true;
        }
    }
    (nominal, lo, hi, certain)
}

/// The centre and the six points a step `e` away along each axis; the centre first.
fn jitter3(p: Vec3, e: Vec3) -> [Vec3; 7] {
    [
        p,
        p + Vec3::X * e.x,
        p - Vec3::X * e.x,
        p + Vec3::Y * e.y,
        p - Vec3::Y * e.y,
        p + Vec3::Z * e.z,
        p - Vec3::Z * e.z,
    ]
}

fn sub_texel(ctx: &GpuContext) -> f32 {
    2f32.powi(-(ctx.capabilities().sub_texel_precision_bits as i32)) + 1e-4
}

fn output(actual: RgbaImage, b: (RgbaImage, RgbaImage, RgbaImage, Vec<bool>), note: String) -> CaseOutput {
    CaseOutput {
        expected: b.0,
        actual,
        certain: Some(b.3),
        bounds: Some((b.1, b.2)),
        tolerance: tolerance(),
        checks: Vec::new(),
        notes: vec![note],
    }
}

fn plain_desc(
    name: &str,
    width: u32,
    height: u32,
    dimension: ImageDimension,
    layers: u32,
    depth: u32,
) -> ImageDesc<'_> {
    ImageDesc {
        name,
        width,
        height,
        format: Format::Rgba8Unorm,
        usage: ImageUsage::SAMPLED,
        mip_levels: 1,
        layers,
        dimension,
        depth,
    }
}

pub(super) fn ramp_1d(ctx: &GpuContext) -> Result<CaseOutput> {
    // The chapter's 1D texture: a ramp from bright to black, indexed by one coordinate.
    const TEXELS: u32 = 64;
    let ramp = RgbaImage::from_fn(TEXELS, 1, |x, _| {
        image::Rgba([255 - x as u8 * 4, 200 - x as u8 * 3, (x * x % 256) as u8, 255])
    });
    let texture = upload_image(
        ctx,
        &plain_desc("ramp", TEXELS, 1, ImageDimension::D1, 1, 1),
        ramp.as_raw(),
    )?;
    let desc = SamplerDesc::BILINEAR.with_address(AddressMode::ClampToEdge);
    let sampler = Sampler::new(ctx, &desc)?;
    let target = OffscreenTarget::new(ctx, 256, 16)?;
    // u from −0.125 to 1.125: clamping shows at both ends.
    let (scale, offset) = (1.25, -0.125);
    let actual = LookupRenderer::new(ctx)?.render(
        ctx,
        &target,
        LookupShape::Ramp1D,
        &texture,
        &sampler,
        [[scale, offset, 0.0, 0.0], [0.0; 4], [0.0; 4]],
    )?;
    let level = TextureLevel::from_rgba8(&ramp);
    let e = sub_texel(ctx) / TEXELS as f32;
    let b = bounds(256, 16, |f| {
        let u = f.x * scale + offset;
        Some(
            [u, u - e, u + e]
                .iter()
                .map(|&u| sample_bilinear(&level, u, 0.5, &desc))
                .collect(),
        )
    });
    Ok(output(
        actual,
        b,
        format!("{TEXELS}-texel ramp, bilinear, clamp to edge"),
    ))
}

pub(super) fn volume_3d(ctx: &GpuContext) -> Result<CaseOutput> {
    // The chapter's 3D texture: colour as a function of position, here cut by an oblique
    // plane (a chipped rock shows its inside).
    const SIDE: u32 = 16;
    let volume = Volume::from_fn(SIDE, SIDE, SIDE, |x, y, z| {
        let h = (x.wrapping_mul(73) ^ y.wrapping_mul(151) ^ z.wrapping_mul(283)) % 61;
        [(x * 15) as u8, (y * 15) as u8, (z * 15) as u8, 194 + h as u8]
    });
    let texture = upload_image(
        ctx,
        &plain_desc("volume", SIDE, SIDE, ImageDimension::D3, 1, SIDE),
        &volume.to_rgba8_bytes(),
    )?;
    let desc = SamplerDesc::BILINEAR.with_address(AddressMode::ClampToEdge);
    let sampler = Sampler::new(ctx, &desc)?;
    let (a, b, c) = (
        Vec3::new(0.1, 0.2, 0.05),
        Vec3::new(0.8, 0.1, 0.6),
        Vec3::new(0.05, 0.7, 0.3),
    );
    let target = OffscreenTarget::new(ctx, 128, 128)?;
    let params = [
        a.extend(0.0).to_array(),
        b.extend(0.0).to_array(),
        c.extend(0.0).to_array(),
    ];
    let actual =
        LookupRenderer::new(ctx)?.render(ctx, &target, LookupShape::Volume3D, &texture, &sampler, params)?;
    let e = Vec3::splat(sub_texel(ctx) / SIDE as f32);
    let bnd = bounds(128, 128, |f| {
        let p = a + f.x * b + f.y * c;
        Some(
            jitter3(p, e)
                .iter()
                .map(|q| volume.sample_linear(q.x, q.y, q.z, &desc))
                .collect(),
        )
    });
    Ok(output(
        actual,
        bnd,
        format!("{SIDE}³ volume, linear, oblique slice"),
    ))
}

/// Tile k of the 3×2 cube grid looks along `MAJOR[k]`; twin of `glsl/include/lookup_coords.glsl`.
const MAJOR: [Vec3; 6] = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];
const CUBE_U: [Vec3; 6] = [Vec3::NEG_Z, Vec3::Z, Vec3::X, Vec3::X, Vec3::X, Vec3::NEG_X];
const CUBE_V: [Vec3; 6] = [
    Vec3::NEG_Y,
    Vec3::NEG_Y,
    Vec3::Z,
    Vec3::NEG_Z,
    Vec3::NEG_Y,
    Vec3::NEG_Y,
];

/// The direction a cube-lookup pixel at `f` looks along.
pub fn cube_tile_direction(f: Vec2) -> Vec3 {
    let cell = f * Vec2::new(3.0, 2.0);
    let k = cell.x.floor() as usize + 3 * cell.y.floor() as usize;
    let local = (cell.fract() * 2.0 - Vec2::ONE) * 0.95;
    MAJOR[k] + local.x * CUBE_U[k] + local.y * CUBE_V[k]
}

/// Face k: its own colour, a gradient along s (red) and t (green) that shows any flip, and an
/// "L" in the (s, t) = (0, 0) corner that shows any rotation.
fn cube_face_image(k: usize, side: u32) -> RgbaImage {
    const COLOURS: [[u8; 3]; 6] = [
        [200, 40, 40],
        [40, 200, 40],
        [40, 40, 200],
        [200, 200, 40],
        [200, 40, 200],
        [40, 200, 200],
    ];
    RgbaImage::from_fn(side, side, |s, t| {
        let marker = (s < 2 && t < 6) || (s < 5 && t < 2);
        if marker {
            image::Rgba([255, 255, 255, 255])
        } else {
            let c = COLOURS[k];
            image::Rgba([c[0] / 2 + (s * 6) as u8, c[1] / 2 + (t * 6) as u8, c[2], 255])
        }
    })
}

pub(super) fn cube_faces(ctx: &GpuContext) -> Result<CaseOutput> {
    const SIDE: u32 = 16;
    let faces: Vec<RgbaImage> = (0..6).map(|k| cube_face_image(k, SIDE)).collect();
    let texture = upload_cube(ctx, "labelled cube", Format::Rgba8Unorm, &faces)?;
    let desc = SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge);
    let sampler = Sampler::new(ctx, &desc)?;
    let target = OffscreenTarget::new(ctx, 192, 128)?;
    let actual = LookupRenderer::new(ctx)?.render(
        ctx,
        &target,
        LookupShape::Cube,
        &texture,
        &sampler,
        [[0.0; 4]; 3],
    )?;
    let levels: Vec<TextureLevel> = faces.iter().map(TextureLevel::from_rgba8).collect();
    let e = sub_texel(ctx) / SIDE as f32;
    let bnd = bounds(192, 128, |f| {
        let direction = cube_tile_direction(f);
        let (face, s, t) = cube_face(direction)?;
        // Tile borders sit on cell edges, where the rounding of f picks the tile.
        let cell = f * Vec2::new(3.0, 2.0);
        if (cell.fract() - Vec2::splat(0.5)).abs().max_element() > 0.48 {
            return None;
        }
        let level = &levels[face];
        Some(
            [(0.0, 0.0), (e, 0.0), (-e, 0.0), (0.0, e), (0.0, -e)]
                .iter()
                .map(|&(ds, dt)| sample_nearest(level, s + ds, t + dt, &desc))
                .collect(),
        )
    });
    Ok(output(
        actual,
        bnd,
        "6 labelled faces, looked up along ±x, ±y, ±z".into(),
    ))
}

pub(super) fn array_layers(ctx: &GpuContext) -> Result<CaseOutput> {
    const LAYERS: u32 = 4;
    const SIDE: u32 = 16;
    let layers: Vec<RgbaImage> = (0..LAYERS)
        .map(|l| {
            RgbaImage::from_fn(SIDE, SIDE, |x, y| {
                image::Rgba([(l * 60) as u8, (x * 15) as u8, (y * 15) as u8, 255])
            })
        })
        .collect();
    let texels: Vec<u8> = layers.iter().flat_map(|l| l.as_raw().iter().copied()).collect();
    let texture = upload_image(
        ctx,
        &plain_desc("layers", SIDE, SIDE, ImageDimension::D2, LAYERS, 1),
        &texels,
    )?;
    let desc = SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge);
    let sampler = Sampler::new(ctx, &desc)?;
    let target = OffscreenTarget::new(ctx, 256, 64)?;
    // Tile i reads layer coordinate i + 0.3, which must round to layer i.
    let offset = 0.3;
    let params = [[LAYERS as f32, offset, 0.0, 0.0], [0.0; 4], [0.0; 4]];
    let actual =
        LookupRenderer::new(ctx)?.render(ctx, &target, LookupShape::Array, &texture, &sampler, params)?;
    let levels: Vec<TextureLevel> = layers.iter().map(TextureLevel::from_rgba8).collect();
    let e = sub_texel(ctx) / SIDE as f32;
    let bnd = bounds(256, 64, |f| {
        let cell = f.x * LAYERS as f32;
        if (cell.fract() - 0.5).abs() > 0.48 {
            return None;
        }
        let layer = array_layer(cell.floor() + offset, LAYERS) as usize;
        let (u, v) = (cell.fract(), f.y);
        Some(
            [(0.0, 0.0), (e, 0.0), (-e, 0.0), (0.0, e), (0.0, -e)]
                .iter()
                .map(|&(du, dv)| sample_nearest(&levels[layer], u + du, v + dv, &desc))
                .collect(),
        )
    });
    Ok(output(
        actual,
        bnd,
        format!("{LAYERS} layers, tile i reads layer coordinate i + {offset}"),
    ))
}

/// A height field with a round bump, a ridge and fine noise.
pub fn bump_height_map(width: u32, height: u32) -> RgbaImage {
    RgbaImage::from_fn(width, height, |x, y| {
        let (fx, fy) = (x as f32 / width as f32 - 0.5, y as f32 / height as f32 - 0.5);
        let bump = (1.0 - (fx * fx + fy * fy) * 8.0).max(0.0).sqrt();
        let ridge = ((x as f32) * 0.7).sin() * 0.1;
        let noise = ((x.wrapping_mul(73) ^ y.wrapping_mul(151)) % 13) as f32 / 13.0 * 0.05;
        let v = unorm8((bump * 0.8 + ridge + noise).clamp(0.0, 1.0));
        image::Rgba([v, v / 2 + 60, v, 255])
    })
}

pub(super) fn normal_map_gpu(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::reference::normal_map::{HeightEdges, NormalMapParams, build_normal_map};
    use lightshow::render::NormalMapBuilder;
    let height_map = bump_height_map(48, 40);
    let builder = NormalMapBuilder::new(ctx)?;
    let settings = [
        NormalMapParams {
            strength: 4.0,
            edges: HeightEdges::Wrap,
            invert_y: false,
        },
        NormalMapParams {
            strength: 8.0,
            edges: HeightEdges::Clamp,
            invert_y: true,
        },
    ];
    let mut expected = RgbaImage::new(96, 40);
    let mut actual = RgbaImage::new(96, 40);
    for (i, params) in settings.iter().enumerate() {
        let x = i64::from(i as u32 * 48);
        image::imageops::replace(&mut expected, &build_normal_map(&height_map, params), x, 0);
        image::imageops::replace(&mut actual, &builder.build(ctx, &height_map, *params)?, x, 0);
    }
    Ok(CaseOutput {
        expected,
        actual,
        certain: None,
        bounds: None,
        tolerance: Tolerance {
            max_channel_error: 1,
            max_outliers: 0,
        },
        checks: Vec::new(),
        notes: vec!["left: wrap, strength 4; right: clamp, strength 8, y inverted".into()],
    })
}
