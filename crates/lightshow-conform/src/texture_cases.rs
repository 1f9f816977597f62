//! Texture sampling cases: each filter mode under each address mode on a plane tilted toward
//! the horizon, mip level selection, and affine against perspective-correct mapping, all
//! verified against per-pixel bounds from [`super::texture_verify`].

use glam::{Mat4, Vec2, Vec3, Vec4};
use image::RgbaImage;

use super::CaseOutput;
use super::compare::Tolerance;
use super::renderers::{TexturedDraw, TexturedQuadRenderer, UvMapping};
use super::texture_verify::{LookupBounds, LookupOutput, LookupPrecision, QuadScene, textured_quad_bounds};
use crate::camera_frame::camera_frame;
use crate::{CaseError, Result};
use lightshow::gpu::{Format, GpuContext, SamplerCache};
use lightshow::reference::colour::unorm8_to_f32;
use lightshow::reference::mip::mip_chain;
use lightshow::reference::raster::TexturedQuad;
use lightshow::reference::texture::TextureLevel;
#[cfg(doc)]
use lightshow::reference::texture::chapter_mip_level;
use lightshow::render::{OffscreenTarget, upload_levels};
use lightshow::sampling::{AddressMode, BorderColour, MipMode, SamplerDesc};

/// One quadrant of the case images, and the target size [`tilted_plane`] is made for.
pub const TILE: (u32, u32) = (96, 72);
/// The background colour of every tile.
pub const CLEAR: [u8; 4] = [20, 24, 40, 255];
/// Why lookups get 2 codes beyond the bounds.
pub(super) const LOOKUP_TOLERANCE: &str = "2 codes beyond per-pixel bounds: the bounds already hold every λ the \
    derivatives allow (±1-pixel neighbours, the spec's ρ approximations, mipmapPrecisionBits) and coordinates moved \
    by a sub-texel step; the 2 codes are the 8-bit rounding of the result plus the 2^-subTexelPrecisionBits error of \
    the filter weights";

/// The codes [`LOOKUP_TOLERANCE`] allows beyond the bounds.
pub(crate) const LOOKUP_TOLERANCE_CODES: u8 = 2;

fn tolerance() -> Tolerance {
    Tolerance::within(LOOKUP_TOLERANCE_CODES)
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
            output: LookupOutput::Stored,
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
        checks: Vec::new(),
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
        // The chapter's rule (the integer part of log2 of the texel/pixel ratio) is Vulkan's
        // nearest-mip rounding with a bias of −½.
        (
            SamplerDesc {
                lod_bias: -0.5,
                ..nearest_mip
            },
            UvMapping::Perspective,
        ),
    ];
    let mut out = render_tiles(ctx, &banded_chain(), &tilted_plane(), &tiles)?;
    let (agree, disagree) = chapter_rule_agreement(&out, 4);
    out.checks.push(super::Check::at_least(
        "pixels_on_the_chapters_level",
        agree as f64,
        1000.0,
    ));
    out.checks.push(super::Check::equals(
        "pixels_off_the_chapters_level",
        disagree as f64,
        0.0,
    ));
    out.notes.push(format!(
        "tile 5 (nearest mip, bias -0.5): {agree} pixels read the level the chapter's rule picks, {disagree} another"
    ));
    Ok(out)
}

/// In tile `tile` of a mip-selection output (banded levels, level k's red = 45·k), how many
/// pixels read the level [`chapter_mip_level`] picks from the texel/pixel ratio, and how
/// many another; pixels where the ratios from the one-sided derivatives pick different
/// levels, or lie within ¼ of a level switch in log2 (where a device's ρ approximation may
/// pick either), are left out.
fn chapter_rule_agreement(out: &CaseOutput, tile: u32) -> (usize, usize) {
    use lightshow::reference::texture::{chapter_mip_level, scale_factor};
    let quad = tilted_plane();
    let (x0, y0) = ((tile % 2) * TILE.0, (tile / 2) * TILE.1);
    let width = out.actual.width();
    let (mut agree, mut disagree) = (0, 0);
    for y in 0..TILE.1 {
        for x in 0..TILE.0 {
            if !out
                .certain
                .as_ref()
                .is_some_and(|c| c[((y0 + y) * width + x0 + x) as usize])
            {
                continue;
            }
            let Some(f) = quad
                .footprints(TILE.0, TILE.1, x, y, true, 0.0)
                .into_iter()
                .next()
            else {
                continue;
            };
            // Both one-sided derivatives on each axis (a 2x2 quad uses one of them); the
            // pixel counts only where every ratio they give is clear of a level switch.
            let ratios: Vec<f32> = [f.right - f.centre, f.centre - f.left]
                .iter()
                .flat_map(|dx| {
                    [f.down - f.centre, f.centre - f.up]
                        .map(|dy| scale_factor(dx.x, dx.y, dy.x, dy.y, 32, 32))
                })
                .collect();
            let clear = |r: f32| r <= 1.0 || (0.25..=0.75).contains(&r.log2().fract());
            let chapter = chapter_mip_level(ratios[0], 6);
            if !ratios
                .iter()
                .all(|&r| clear(r) && chapter_mip_level(r, 6) == chapter)
            {
                continue;
            }
            let level = (f32::from(out.actual.get_pixel(x0 + x, y0 + y)[0]) / 45.0).round() as usize;
            if level == chapter {
                agree += 1;
            } else {
                disagree += 1;
            }
        }
    }
    (agree, disagree)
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
        return Err(CaseError::CheckFailed(format!(
            "affine and perspective mapping differ on only {differing} of {covered} covered pixels"
        )));
    }
    let mut out = out;
    out.notes.push(format!(
        "affine differs from perspective on {differing} of {covered} covered pixels"
    ));
    Ok(out)
}

pub(super) fn noperspective(ctx: &GpuContext) -> Result<CaseOutput> {
    // A vertex left of and below the viewport: the case the defect needs. Left: lightshow's
    // own affine mapping (uv·w); right: the driver's `noperspective`. Both are checked
    // against the affine reference.
    let chain = test_chain();
    let tiles = [
        (SamplerDesc::TRILINEAR, UvMapping::Affine),
        (SamplerDesc::TRILINEAR, UvMapping::DriverNoPerspective),
    ];
    render_tiles(ctx, &chain, &corner_quad(), &tiles)
}

/// A quad with its first vertex left of and below the viewport and a different w at every
/// corner, so affine and perspective-correct mapping differ across it.
pub fn corner_quad() -> TexturedQuad {
    let ndc = [
        Vec2::new(-1.6, 1.6),
        Vec2::new(0.9, 0.8),
        Vec2::new(0.8, -0.9),
        Vec2::new(-0.7, -0.6),
    ];
    let w = [1.0, 2.5, 4.0, 1.5];
    TexturedQuad {
        clip: std::array::from_fn(|i| Vec4::new(ndc[i].x * w[i], ndc[i].y * w[i], 0.5 * w[i], w[i])),
        uv: [
            Vec2::new(0.0, 1.5),
            Vec2::new(1.5, 1.5),
            Vec2::new(1.5, 0.0),
            Vec2::new(0.0, 0.0),
        ],
    }
}

/// A square facing the camera, minified about 4×, where anisotropic and isotropic
/// footprints coincide.
fn facing_quad() -> TexturedQuad {
    let corners = [
        Vec2::new(-0.8, 0.8),
        Vec2::new(0.8, 0.8),
        Vec2::new(0.8, -0.8),
        Vec2::new(-0.8, -0.8),
    ];
    TexturedQuad {
        clip: corners.map(|c| Vec4::new(c.x, c.y, 0.5, 1.0)),
        uv: [
            Vec2::new(0.0, 4.0),
            Vec2::new(4.0, 4.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(0.0, 0.0),
        ],
    }
}

/// Mean absolute difference per channel and the share of pixels differing by more than
/// `threshold` codes, over pixels where `mask` holds.
pub(super) fn difference_stats(a: &RgbaImage, b: &RgbaImage, mask: &[bool], threshold: u8) -> (f64, f64) {
    let (mut sum, mut over, mut n) = (0u64, 0usize, 0usize);
    for (i, (p, q)) in a.pixels().zip(b.pixels()).enumerate().filter(|(i, _)| mask[*i]) {
        let _ = i;
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        sum += u64::from(d);
        over += usize::from(d > threshold);
        n += 1;
    }
    let n = n.max(1) as f64;
    (sum as f64 / n, over as f64 / n)
}

/// Isotropic and anisotropic renders of a facing quad and the tilted plane.
pub(super) struct AnisotropyRun {
    /// Isotropic trilinear (facing quad, plane).
    pub(super) iso: [RgbaImage; 2],
    /// For 2, 4 and 16: the anisotropy in effect and the two renders.
    pub(super) aniso: Vec<(f32, [RgbaImage; 2])>,
    /// Pixels inside each quad (facing, plane).
    pub(super) masks: [Vec<bool>; 2],
}

pub(super) fn anisotropy_run(ctx: &GpuContext) -> Result<AnisotropyRun> {
    let chain = test_chain();
    let (texture, _) = upload_levels(ctx, "anisotropy test", Format::Rgba8Unorm, &chain)?;
    let renderer = TexturedQuadRenderer::new(ctx)?;
    let samplers = SamplerCache::default();
    let target = OffscreenTarget::new(ctx, TILE.0, TILE.1)?;
    let quads = [facing_quad(), tilted_plane()];
    let render = |desc: &SamplerDesc| -> Result<[RgbaImage; 2]> {
        let sampler = samplers.get(ctx, desc)?;
        let draw = |quad| TexturedDraw {
            quad,
            texture: &texture,
            sampler: &sampler,
            mapping: UvMapping::Perspective,
            clear: CLEAR.map(unorm8_to_f32),
        };
        Ok([
            renderer.render(ctx, &target, &draw(&quads[0]))?,
            renderer.render(ctx, &target, &draw(&quads[1]))?,
        ])
    };
    let iso = render(&SamplerDesc::TRILINEAR)?;
    let aniso = [2.0, 4.0, 16.0]
        .into_iter()
        .map(|a| {
            Ok((
                ctx.capabilities().clamp_anisotropy(a),
                render(&SamplerDesc::TRILINEAR.with_anisotropy(a))?,
            ))
        })
        .collect::<Result<_>>()?;
    let inside = |quad: &TexturedQuad| {
        (0..TILE.0 * TILE.1)
            .map(|i| quad.covers(TILE.0, TILE.1, i % TILE.0, i / TILE.0, 1.5))
            .collect()
    };
    Ok(AnisotropyRun {
        iso,
        aniso,
        masks: [inside(&quads[0]), inside(&quads[1])],
    })
}

impl AnisotropyRun {
    pub(super) fn notes(&self) -> Vec<String> {
        let identical = self.aniso.windows(2).all(|w| w[0].1 == w[1].1);
        vec![
            format!(
                "anisotropy in effect for 2/4/16: {:?}",
                self.aniso.iter().map(|a| a.0).collect::<Vec<_>>()
            ),
            if identical {
                "anisotropy 2, 4 and 16 render bit-identical images on this driver (on/off only)".into()
            } else {
                "anisotropy 2, 4 and 16 render different images".into()
            },
        ]
    }

    /// Isotropic (expected) and anisotropic 16 (actual) side by side, compared on `tile`.
    fn output(&self, tile: usize, tolerance: Tolerance, notes: Vec<String>) -> CaseOutput {
        let side_by_side = |images: &[RgbaImage; 2]| {
            let mut out = RgbaImage::new(TILE.0 * 2, TILE.1);
            image::imageops::replace(&mut out, &images[0], 0, 0);
            image::imageops::replace(&mut out, &images[1], i64::from(TILE.0), 0);
            out
        };
        let mut certain = vec![false; (TILE.0 * 2 * TILE.1) as usize];
        for (i, &m) in self.masks[tile].iter().enumerate() {
            let (x, y) = (i as u32 % TILE.0 + tile as u32 * TILE.0, i as u32 / TILE.0);
            certain[(y * TILE.0 * 2 + x) as usize] = m;
        }
        CaseOutput {
            expected: side_by_side(&self.iso),
            actual: side_by_side(&self.aniso[2].1),
            certain: Some(certain),
            bounds: None,
            tolerance,
            checks: Vec::new(),
            notes,
        }
    }
}

pub(super) fn anisotropy_round_footprint(ctx: &GpuContext) -> Result<CaseOutput> {
    let run = anisotropy_run(ctx)?;
    let (mean, _) = difference_stats(&run.iso[0], &run.aniso[2].1[0], &run.masks[0], 8);
    let notes = run.notes();
    let mut out = run.output(
        0,
        Tolerance {
            max_channel_error: 8,
            max_outliers: (TILE.0 * TILE.1 / 100) as usize,
        },
        notes,
    );
    out.checks
        .push(super::Check::at_most("facing_quad_mean_difference", mean, 2.0));
    Ok(out)
}

/// Per-pixel references of the tilted plane under 16x anisotropic filtering (the spec's
/// example scheme) and under isotropic trilinear, with the mask of pixels where both are
/// defined (inside the plane, its far two thirds where the footprint is long).
fn grazing_references(mask: &[bool]) -> (RgbaImage, RgbaImage, Vec<bool>) {
    use lightshow::reference::anisotropy::sample_anisotropic;
    use lightshow::reference::colour::unorm8;
    use lightshow::reference::texture::sample;
    let levels: Vec<TextureLevel> = test_chain().iter().map(TextureLevel::from_rgba8).collect();
    let quad = tilted_plane();
    let aniso_desc = SamplerDesc::TRILINEAR.with_anisotropy(16.0);
    let mut aniso = RgbaImage::from_pixel(TILE.0, TILE.1, image::Rgba(CLEAR));
    let mut iso = aniso.clone();
    let mut certain = vec![false; (TILE.0 * TILE.1) as usize];
    for y in 0..TILE.1 * 2 / 3 {
        for x in 0..TILE.0 {
            let i = (y * TILE.0 + x) as usize;
            let Some(f) = quad
                .footprints(TILE.0, TILE.1, x, y, true, 0.0)
                .into_iter()
                .next()
            else {
                continue;
            };
            if !mask[i] {
                continue;
            }
            let (d_dx, d_dy) = (f.right - f.centre, f.down - f.centre);
            let a = sample_anisotropic(&levels, f.centre, d_dx, d_dy, &aniso_desc);
            let rho = lightshow::reference::texture::scale_factor(d_dx.x, d_dx.y, d_dy.x, d_dy.y, 16, 16);
            let t = sample(
                &levels,
                f.centre.x,
                f.centre.y,
                lightshow::reference::texture::lod(rho, &SamplerDesc::TRILINEAR),
                &SamplerDesc::TRILINEAR,
            );
            aniso.put_pixel(x, y, image::Rgba(a.map(unorm8)));
            iso.put_pixel(x, y, image::Rgba(t.map(unorm8)));
            certain[i] = true;
        }
    }
    (aniso, iso, certain)
}

pub(super) fn anisotropy_grazing(ctx: &GpuContext) -> Result<CaseOutput> {
    if !ctx.capabilities().sampler_anisotropy {
        return Err(lightshow::Error::Unsupported {
            device: ctx.device_info().name.clone(),
            what: "samplerAnisotropy".into(),
        }
        .into());
    }
    let run = anisotropy_run(ctx)?;
    let actual = &run.aniso[2].1[1];
    let (aniso_ref, iso_ref, certain) = grazing_references(&run.masks[1]);
    // How far the device's anisotropic result is from the spec's scheme, and how far
    // isotropic trilinear is from it: a real anisotropic filter must sit clearly nearer.
    let (to_aniso, _) = difference_stats(actual, &aniso_ref, &certain, 8);
    let (iso_to_aniso, _) = difference_stats(&iso_ref, &aniso_ref, &certain, 8);
    let (device_iso_to_aniso, share_differing) = difference_stats(&run.iso[1], actual, &certain, 8);
    let mut notes = run.notes();
    notes.push(format!(
        "grazing plane: mean distance from the spec's anisotropic scheme {to_aniso:.2} codes (isotropic trilinear: \
         {iso_to_aniso:.2}); the device's isotropic and anisotropic renders differ by {device_iso_to_aniso:.2} \
         codes on average, {:.0}% of pixels by more than 8",
        share_differing * 100.0
    ));
    let mut out = CaseOutput {
        expected: aniso_ref,
        actual: actual.clone(),
        certain: Some(certain),
        bounds: None,
        tolerance: Tolerance {
            max_channel_error: GRAZING_BAND.0,
            max_outliers: GRAZING_BAND.1,
        },
        checks: Vec::new(),
        notes,
    };
    out.checks.push(super::Check::at_most(
        "mean_distance_from_the_anisotropic_scheme",
        to_aniso,
        GRAZING_MEAN,
    ));
    out.checks.push(super::Check::at_most(
        "anisotropic_over_isotropic_distance_ratio",
        to_aniso / iso_to_aniso.max(1e-6),
        0.6,
    ));
    Ok(out)
}

/// The grazing case's band: per-pixel codes and how many of its 546 compared pixels may be
/// over them, and the largest mean distance.
const GRAZING_BAND: (u8, usize) = (40, 55);
const GRAZING_MEAN: f64 = 6.0;

/// The tilted plane as a scene: one textured material per mapping, lit so that shading is
/// exactly the texture (light straight down at intensity 1, no ambient).
fn plane_scene(mapping: lightshow::scene::TextureMapping) -> lightshow::scene::Scene {
    use lightshow::scene::{
        Camera, Light, LightKind, Material, Mesh, Object, Scene, Texture, TextureEncoding, Vertex,
    };
    let quad = tilted_plane();
    let corners = [(-1.5, 1.0), (1.5, 1.0), (1.5, -12.0), (-1.5, -12.0)];
    let mesh = Mesh {
        vertices: corners
            .iter()
            .zip(quad.uv)
            .map(|(&(x, z), uv)| Vertex {
                position: Vec3::new(x, 0.0, z),
                normal: Vec3::Y,
                uv,
                uv1: uv,
            })
            .collect(),
        indices: vec![0, 1, 2, 0, 2, 3],
        tangents: None,
        ..Default::default()
    };
    Scene {
        meshes: vec![mesh],
        textures: vec![Texture::rgba8(
            "lookup test",
            test_chain().remove(0),
            TextureEncoding::Linear,
        )],
        materials: vec![Material {
            mapping,
            ..Material::textured(0)
        }],
        objects: vec![Object {
            mesh: 0,
            material: 0,
            transform: Mat4::IDENTITY,
        }],
        camera: Camera {
            eye: Vec3::new(0.0, 1.2, 2.5),
            target: Vec3::new(0.0, 0.0, -4.0),
            up: Vec3::Y,
            fov_y: 60f32.to_radians(),
            near: 0.1,
            far: 100.0,
            orthographic: None,
        },
        lights: vec![Light {
            name: "overhead".into(),
            colour: Vec3::ONE,
            kind: LightKind::Directional { direction: Vec3::Y },
            range: None,
        }],
        background: lightshow::reference::colour::linear_of_display(CLEAR),
        tonemap: lightshow::scene::Tonemap::None,
        fog: lightshow::scene::Fog::none(),
        mirrors: Vec::new(),
        reflections: lightshow::scene::Reflections::default(),
        environment: None,
        deformations: Vec::new(),
    }
}

pub(super) fn material_mapping(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::scene::TextureMapping;
    // The opaque pass with a material's mapping set, against the same lookup bounds as the
    // textured quad: perspective-correct on the left, affine on the right.
    let levels: Vec<TextureLevel> = test_chain().iter().map(TextureLevel::from_rgba8).collect();
    let caps = ctx.capabilities();
    let precision = LookupPrecision {
        sub_texel_bits: caps.sub_texel_precision_bits,
        mipmap_bits: caps.mipmap_precision_bits,
    };
    let quad = tilted_plane();
    let mut actual = RgbaImage::new(TILE.0 * 2, TILE.1);
    let (mut lo, mut hi, mut nominal) = (actual.clone(), actual.clone(), actual.clone());
    let mut certain = vec![false; (TILE.0 * 2 * TILE.1) as usize];
    for (i, mapping) in [TextureMapping::Perspective, TextureMapping::Affine]
        .into_iter()
        .enumerate()
    {
        let scene = plane_scene(mapping);
        let mut renderer = lightshow::render::SceneRenderer::with_anisotropy(ctx, &scene, 1.0)?;
        let target = OffscreenTarget::new(ctx, TILE.0, TILE.1)?;
        let (image, _) = camera_frame(ctx, &mut renderer, &scene, target)?;
        let perspective = mapping == TextureMapping::Perspective;
        let b = textured_quad_bounds(
            &QuadScene {
                quad: &quad,
                width: TILE.0,
                height: TILE.1,
                clear: CLEAR,
                perspective,
                output: LookupOutput::Srgb,
            },
            &levels,
            &SamplerDesc::TRILINEAR,
            precision,
        );
        let x = i64::from(i as u32 * TILE.0);
        image::imageops::replace(&mut actual, &image, x, 0);
        image::imageops::replace(&mut lo, &b.lo, x, 0);
        image::imageops::replace(&mut hi, &b.hi, x, 0);
        image::imageops::replace(&mut nominal, &b.nominal, x, 0);
        for (k, &c) in b.certain.iter().enumerate() {
            let (px, py) = (k as u32 % TILE.0 + i as u32 * TILE.0, k as u32 / TILE.0);
            certain[(py * TILE.0 * 2 + px) as usize] = c;
        }
    }
    Ok(CaseOutput {
        expected: nominal,
        actual,
        certain: Some(certain),
        bounds: Some((lo, hi)),
        tolerance: tolerance(),
        checks: Vec::new(),
        notes: vec!["a scene material with each mapping, drawn by the opaque pass".into()],
    })
}
