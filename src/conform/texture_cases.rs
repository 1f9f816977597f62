//! Texture sampling cases: each filter mode under each address mode on a plane tilted toward
//! the horizon, mip level selection, and affine against perspective-correct mapping, all
//! verified against per-pixel bounds from [`super::texture_verify`].

use glam::{Mat4, Vec2, Vec3, Vec4};
use image::RgbaImage;

use super::CaseOutput;
use super::compare::Tolerance;
use super::texture_verify::{LookupBounds, LookupPrecision, QuadScene, textured_quad_bounds};
use crate::error::{Error, Result};
use crate::gpu::{Format, GpuContext, SamplerCache};
use crate::reference::colour::unorm8_to_f32;
use crate::reference::mip::mip_chain;
use crate::reference::raster::TexturedQuad;
use crate::reference::texture::TextureLevel;
use crate::render::{OffscreenTarget, TexturedDraw, TexturedQuadRenderer, UvMapping, upload_levels};
use crate::sampling::{AddressMode, BorderColour, MipMode, SamplerDesc};

/// One quadrant of the case images, and the target size [`tilted_plane`] is made for.
pub const TILE: (u32, u32) = (96, 72);
/// The background colour of every tile.
pub const CLEAR: [u8; 4] = [20, 24, 40, 255];
/// Why lookups get 2 codes beyond the bounds.
pub(super) const LOOKUP_TOLERANCE: &str = "2 codes beyond per-pixel bounds: the bounds already hold every λ the \
    derivatives allow (±1-pixel neighbours, the spec's ρ approximations, mipmapPrecisionBits) and coordinates moved \
    by a sub-texel step; the 2 codes are the 8-bit rounding of the result plus the 2^-subTexelPrecisionBits error of \
    the filter weights";

fn tolerance() -> Tolerance {
    Tolerance {
        max_channel_error: 2,
        max_outliers: 0,
    }
}

/// A floor plane receding to the horizon, for a 96×72 target, with coordinates running past
/// 0..1 on both axes so every address mode shows.
pub fn tilted_plane() -> TexturedQuad {
    let view =
        glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 1.2, 2.5), Vec3::new(0.0, 0.0, -4.0), Vec3::Y);
    let projection = glam::camera::rh::proj::vulkan::perspective(
        60f32.to_radians(),
        TILE.0 as f32 / TILE.1 as f32,
        0.1,
        100.0,
    );
    let view_proj: Mat4 = projection * view;
    let corners = [(-1.5, 1.0), (1.5, 1.0), (1.5, -12.0), (-1.5, -12.0)];
    TexturedQuad {
        clip: corners.map(|(x, z)| view_proj * Vec4::new(x, 0.0, z, 1.0)),
        uv: corners.map(|(x, z)| Vec2::new((x + 1.5) / 3.0 * 1.5 - 0.25, (1.0 - z) / 13.0 * 3.0 - 0.25)),
    }
}

/// 16×16 texels of distinct colours in a checker-like layout, and its box-filtered chain.
pub fn test_chain() -> Vec<RgbaImage> {
    let base = RgbaImage::from_fn(16, 16, |x, y| {
        let h = x.wrapping_mul(2_654_435_761).rotate_left(7) ^ y.wrapping_mul(40_503);
        let bright = (x + y) % 2 == 0;
        let base = if bright { 150 } else { 20 };
        image::Rgba([
            base + (h % 100) as u8,
            base + ((h >> 8) % 100) as u8,
            base + ((h >> 16) % 100) as u8,
            255,
        ])
    });
    mip_chain(&base)
}

/// Renders `quad` with each sampler, left to right, top to bottom in a 2×2 mosaic, and builds
/// the bounds for each.
fn render_tiles(
    ctx: &GpuContext,
    chain: &[RgbaImage],
    quad: &TexturedQuad,
    tiles: &[(SamplerDesc, UvMapping)],
) -> Result<CaseOutput> {
    let (texture, _) = upload_levels(ctx, "lookup test", Format::Rgba8Unorm, chain)?;
    let levels: Vec<TextureLevel> = chain.iter().map(TextureLevel::from_rgba8).collect();
    let renderer = TexturedQuadRenderer::new(ctx)?;
    let samplers = SamplerCache::default();
    let target = OffscreenTarget::new(ctx, TILE.0, TILE.1)?;
    let caps = ctx.capabilities();
    let precision = LookupPrecision {
        sub_texel_bits: caps.sub_texel_precision_bits,
        mipmap_bits: caps.mipmap_precision_bits,
    };
    let mut parts: Vec<(RgbaImage, LookupBounds)> = Vec::new();
    for (desc, mapping) in tiles {
        let sampler = samplers.get(ctx, desc)?;
        let draw = TexturedDraw {
            quad,
            texture: &texture,
            sampler: &sampler,
            mapping: *mapping,
            clear: CLEAR.map(unorm8_to_f32),
        };
        let actual = renderer.render(ctx, &target, &draw)?;
        let scene = QuadScene {
            quad,
            width: TILE.0,
            height: TILE.1,
            clear: CLEAR,
            perspective: *mapping == UvMapping::Perspective,
        };
        let bounds = textured_quad_bounds(&scene, &levels, desc, precision);
        parts.push((actual, bounds));
    }
    let grid = |pick: &dyn Fn(&(RgbaImage, LookupBounds)) -> &RgbaImage| {
        let mut out = RgbaImage::new(TILE.0 * 2, TILE.1 * tiles.len().div_ceil(2) as u32);
        for (i, part) in parts.iter().enumerate() {
            let (x, y) = ((i as u32 % 2) * TILE.0, (i as u32 / 2) * TILE.1);
            image::imageops::replace(&mut out, pick(part), i64::from(x), i64::from(y));
        }
        out
    };
    let mut certain = vec![false; (TILE.0 * 2 * TILE.1 * tiles.len().div_ceil(2) as u32) as usize];
    for (i, (_, b)) in parts.iter().enumerate() {
        let (x0, y0) = ((i as u32 % 2) * TILE.0, (i as u32 / 2) * TILE.1);
        for y in 0..TILE.1 {
            for x in 0..TILE.0 {
                certain[((y0 + y) * TILE.0 * 2 + x0 + x) as usize] = b.certain[(y * TILE.0 + x) as usize];
            }
        }
    }
    Ok(CaseOutput {
        expected: grid(&|p| &p.1.nominal),
        actual: grid(&|p| &p.0),
        certain: Some(certain),
        bounds: Some((grid(&|p| &p.1.lo), grid(&|p| &p.1.hi))),
        tolerance: tolerance(),
        notes: vec![format!("{} distinct samplers made", samplers.len())],
    })
}

fn address_modes(desc: SamplerDesc) -> Vec<(SamplerDesc, UvMapping)> {
    [
        AddressMode::Repeat,
        AddressMode::MirroredRepeat,
        AddressMode::ClampToEdge,
        AddressMode::ClampToBorder,
    ]
    .into_iter()
    .map(|mode| {
        (
            SamplerDesc {
                border: BorderColour::OpaqueWhite,
                ..desc.with_address(mode)
            },
            UvMapping::Perspective,
        )
    })
    .collect()
}

pub(super) fn filter_nearest(ctx: &GpuContext) -> Result<CaseOutput> {
    render_tiles(
        ctx,
        &test_chain(),
        &tilted_plane(),
        &address_modes(SamplerDesc::NEAREST),
    )
}

pub(super) fn filter_bilinear(ctx: &GpuContext) -> Result<CaseOutput> {
    render_tiles(
        ctx,
        &test_chain(),
        &tilted_plane(),
        &address_modes(SamplerDesc::BILINEAR),
    )
}

pub(super) fn filter_bilinear_nearest_mip(ctx: &GpuContext) -> Result<CaseOutput> {
    let desc = SamplerDesc {
        mip_mode: MipMode::Nearest,
        ..SamplerDesc::BILINEAR
    };
    render_tiles(ctx, &test_chain(), &tilted_plane(), &address_modes(desc))
}

pub(super) fn filter_trilinear(ctx: &GpuContext) -> Result<CaseOutput> {
    render_tiles(
        ctx,
        &test_chain(),
        &tilted_plane(),
        &address_modes(SamplerDesc::TRILINEAR),
    )
}

/// Level k is one flat colour, far from every other level's in red, so the bounds of two
/// neighbouring levels never admit a third.
fn banded_chain() -> Vec<RgbaImage> {
    (0..6)
        .map(|k| {
            let size = 32 >> k;
            RgbaImage::from_pixel(
                size,
                size,
                image::Rgba([(k * 45) as u8, 255 - (k * 45) as u8, ((k % 2) * 255) as u8, 255]),
            )
        })
        .collect()
}

pub(super) fn mip_selection(ctx: &GpuContext) -> Result<CaseOutput> {
    let nearest_mip = SamplerDesc {
        mip_mode: MipMode::Nearest,
        ..SamplerDesc::NEAREST
    };
    let tiles = [
        (nearest_mip, UvMapping::Perspective),
        (
            SamplerDesc {
                lod_bias: 1.0,
                ..nearest_mip
            },
            UvMapping::Perspective,
        ),
        (
            SamplerDesc {
                min_lod: 2.0,
                ..nearest_mip
            },
            UvMapping::Perspective,
        ),
        (
            SamplerDesc {
                mip_mode: MipMode::Linear,
                ..SamplerDesc::NEAREST
            },
            UvMapping::Perspective,
        ),
    ];
    render_tiles(ctx, &banded_chain(), &tilted_plane(), &tiles)
}

pub(super) fn affine_vs_perspective(ctx: &GpuContext) -> Result<CaseOutput> {
    let chain = test_chain();
    let tiles = [
        (SamplerDesc::TRILINEAR, UvMapping::Perspective),
        (SamplerDesc::TRILINEAR, UvMapping::Affine),
    ];
    let out = render_tiles(ctx, &chain, &tilted_plane(), &tiles)?;
    // The two mappings must differ where perspective matters: count pixels whose colours
    // differ clearly between the left (perspective) and right (affine) tiles.
    let (mut differing, mut covered) = (0usize, 0usize);
    for y in 0..TILE.1 {
        for x in 0..TILE.0 {
            let both = out.certain.as_ref().is_some_and(|c| {
                c[(y * TILE.0 * 2 + x) as usize] && c[(y * TILE.0 * 2 + x + TILE.0) as usize]
            });
            let (p, a) = (out.actual.get_pixel(x, y), out.actual.get_pixel(x + TILE.0, y));
            if both && p.0 != CLEAR {
                covered += 1;
                if p.0.iter().zip(a.0).any(|(p, a)| p.abs_diff(a) > 24) {
                    differing += 1;
                }
            }
        }
    }
    if differing * 4 < covered {
        return Err(Error::CheckFailed(format!(
            "affine and perspective mapping differ on only {differing} of {covered} covered pixels"
        )));
    }
    let mut out = out;
    out.notes.push(format!(
        "affine differs from perspective on {differing} of {covered} covered pixels"
    ));
    Ok(out)
}
