//! Texture-lookup verification in the style of VK-GL-CTS's `tcuTexLookupVerifier`: instead of
//! one expected colour per pixel, the range of colours a conforming implementation may return.
//!
//! For each pixel the verifier takes the texture coordinates the rasterizer interpolates at
//! its centre and at its ±1 neighbours (so both one-sided derivatives a 2×2 quad may use),
//! bounds the scale factor ρ as the spec allows (`max(m_u, m_v) ≤ ρ ≤ m_u + m_v`), widens
//! the resulting λ range by the device's `mipmapPrecisionBits`, and evaluates the reference
//! filter at every λ that can change the result (the range ends, level boundaries, the
//! magnification/minification switch) and at texture coordinates moved by the device's
//! `subTexelPrecisionBits` in each direction. The per-channel minimum and maximum over all of
//! these are the bounds. Pixels near a triangle's shared edge take the union over both
//! triangles; pixels near the outline are skipped.

use image::RgbaImage;

use lightshow::reference::colour::unorm8;
use lightshow::reference::raster::{TexturedQuad, UvFootprint};
use lightshow::reference::texture::{
    Rgba, TextureLevel, clamp_lod, levels_for_lod, sample, scale_factor, scale_factor_bounds,
};
use lightshow::sampling::SamplerDesc;

/// The device precision the bounds allow for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LookupPrecision {
    /// `subTexelPrecisionBits`: filter weights and texel positions are exact to 2^-bits.
    pub sub_texel_bits: u32,
    /// `mipmapPrecisionBits`: λ's fraction is exact to 2^-bits.
    pub mipmap_bits: u32,
}

/// Per-pixel bounds for a textured quad, and the nominal image (the reference at the exact
/// coordinates and λ, for people to look at).
pub struct LookupBounds {
    /// The reference at the exact coordinates and λ.
    pub nominal: RgbaImage,
    /// Lowest acceptable value per channel.
    pub lo: RgbaImage,
    /// Highest acceptable value per channel.
    pub hi: RgbaImage,
    /// Pixels verified (`false`: too close to the quad's outline, or outside it).
    pub certain: Vec<bool>,
}

/// How far from the shared edge a pixel takes both triangles into account, in pixels.
const SHARED_EDGE_REACH: f64 = 1.5;
/// How far inside the outline a pixel must be to be verified, in pixels: its neighbours
/// (used for derivatives) are then covered too.
const OUTLINE_MARGIN: f64 = 1.5;

/// How a lookup's value reaches the target's 8 bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LookupOutput {
    /// Stored as it is (UNORM): the texture-quad renderer's target.
    #[default]
    Stored,
    /// Through the display transform (clamp, sRGB encoding): a scene render, whose shading
    /// passes the texel through as linear light.
    Srgb,
}

impl LookupOutput {
    fn encode(self, value: f32) -> u8 {
        match self {
            Self::Stored => unorm8(value),
            Self::Srgb => unorm8(lightshow::reference::colour::linear_to_srgb(value)),
        }
    }

    /// An RGBA lookup as the target holds it (alpha is never encoded).
    fn rgba(self, c: Rgba) -> [u8; 4] {
        [
            self.encode(c[0]),
            self.encode(c[1]),
            self.encode(c[2]),
            unorm8(c[3]),
        ]
    }
}

/// What was drawn: a textured quad over a cleared target.
#[derive(Debug, Clone, Copy)]
pub struct QuadScene<'a> {
    /// The quad.
    pub quad: &'a TexturedQuad,
    /// Target width.
    pub width: u32,
    /// Target height.
    pub height: u32,
    /// Clear colour around the quad.
    pub clear: [u8; 4],
    /// Perspective-correct (true) or affine interpolation.
    pub perspective: bool,
    /// How values reach the target (the bounds are encoded the same way, from exact values).
    pub output: LookupOutput,
}

/// Bounds for `scene`, sampling `chain` through `desc`.
pub fn textured_quad_bounds(
    scene: &QuadScene<'_>,
    chain: &[TextureLevel],
    desc: &SamplerDesc,
    precision: LookupPrecision,
) -> LookupBounds {
    let QuadScene {
        quad,
        width,
        height,
        clear,
        perspective,
        output,
    } = *scene;
    let mut nominal = RgbaImage::from_pixel(width, height, image::Rgba(clear));
    let mut lo = nominal.clone();
    let mut hi = nominal.clone();
    let mut certain = vec![false; (width * height) as usize];
    for y in 0..height {
        for x in 0..width {
            if !quad.covers(width, height, x, y, OUTLINE_MARGIN) {
                // Outside entirely (and far from the outline) the clear colour must show.
                certain[(y * width + x) as usize] = !quad.covers(width, height, x, y, -OUTLINE_MARGIN);
                continue;
            }
            let footprints = quad.footprints(width, height, x, y, perspective, SHARED_EDGE_REACH);
            let (mut min, mut max) = ([f32::MAX; 4], [f32::MIN; 4]);
            for f in &footprints {
                let (a, b) = pixel_range(f, chain, desc, precision);
                for c in 0..4 {
                    min[c] = min[c].min(a[c]);
                    max[c] = max[c].max(b[c]);
                }
            }
            if let Some(f) = footprints.first() {
                let (w, h) = (chain[0].width, chain[0].height);
                let d_dx = f.right - f.centre;
                let d_dy = f.down - f.centre;
                let rho = scale_factor(d_dx.x, d_dx.y, d_dy.x, d_dy.y, w, h);
                let lambda = clamp_lod(rho.log2() + desc.lod_bias, desc);
                nominal.put_pixel(
                    x,
                    y,
                    image::Rgba(output.rgba(sample(chain, f.centre.x, f.centre.y, lambda, desc))),
                );
                lo.put_pixel(x, y, image::Rgba(output.rgba(min)));
                hi.put_pixel(x, y, image::Rgba(output.rgba(max)));
                certain[(y * width + x) as usize] = true;
            }
        }
    }
    LookupBounds {
        nominal,
        lo,
        hi,
        certain,
    }
}

/// The λ range one footprint allows, over both one-sided derivatives on each axis.
fn lod_range(
    f: &UvFootprint,
    width: u32,
    height: u32,
    desc: &SamplerDesc,
    precision: LookupPrecision,
) -> (f32, f32) {
    let (mut rho_lo, mut rho_hi) = (f32::MAX, 0.0f32);
    // Fine derivatives (the pixel's own row and column, either side) and coarse ones (either
    // row or column of its 2×2 quad, which a random case found lavapipe using).
    let [qx0, qx1] = f.quad_dx;
    let [qy0, qy1] = f.quad_dy;
    for dx in [f.right - f.centre, f.centre - f.left, qx0, qx1] {
        for dy in [f.down - f.centre, f.centre - f.up, qy0, qy1] {
            let (a, b) = scale_factor_bounds(dx.x, dx.y, dy.x, dy.y, width, height);
            rho_lo = rho_lo.min(a);
            rho_hi = rho_hi.max(b);
        }
    }
    let error = 2f32.powi(-(precision.mipmap_bits as i32));
    // The clamp is widened by the same error, as VK-GL-CTS's `clampLodBounds` does: a λ
    // clamped to maxLod = 1.5 may come out a step above it and round to level 2 (a random
    // case found the verifier stricter than that).
    let (min, max) = (clamp_lod(f32::MIN, desc), clamp_lod(f32::MAX, desc));
    let lo = (rho_lo.max(1e-12).log2() + desc.lod_bias - error).clamp(min - error, max - error);
    let hi = (rho_hi.max(1e-12).log2() + desc.lod_bias + error).clamp(min + error, max + error);
    (lo, hi)
}

/// Every λ in `lo..=hi` where the filtered result can change shape: the ends, integer
/// levels, the nearest-mip rounding points, and both sides of the magnification switch.
fn critical_lods(lo: f32, hi: f32) -> Vec<f32> {
    let mut lods = vec![lo, hi];
    let mut k = lo.floor();
    while k <= hi.ceil() {
        for candidate in [k, k + 0.5 - 1e-4, k + 0.5 + 1e-4] {
            if (lo..=hi).contains(&candidate) {
                lods.push(candidate);
            }
        }
        k += 1.0;
    }
    if lo <= 0.0 && hi > 0.0 {
        lods.extend([0.0, 1e-4f32.min(hi)]);
    }
    lods
}

fn pixel_range(
    f: &UvFootprint,
    chain: &[TextureLevel],
    desc: &SamplerDesc,
    precision: LookupPrecision,
) -> (Rgba, Rgba) {
    let (lambda_lo, lambda_hi) = lod_range(f, chain[0].width, chain[0].height, desc, precision);
    let (mut min, mut max) = ([f32::MAX; 4], [f32::MIN; 4]);
    for lambda in critical_lods(lambda_lo, lambda_hi) {
        // Coordinate error: a sub-texel step of the coarsest level read (relative to 1).
        let levels = levels_for_lod(lambda, chain.len(), desc.mip_mode);
        let step = 2f32.powi(-(precision.sub_texel_bits as i32));
        let (eu, ev) = levels.iter().fold((0.0f32, 0.0f32), |(eu, ev), &(l, _)| {
            (
                eu.max(step / chain[l].width as f32),
                ev.max(step / chain[l].height as f32),
            )
        });
        // Interpolation in f32 adds a little more; 1e-5 is far above its error at these sizes.
        let (eu, ev) = (eu + 1e-5, ev + 1e-5);
        for du in [-eu, 0.0, eu] {
            for dv in [-ev, 0.0, ev] {
                let c = sample(chain, f.centre.x + du, f.centre.y + dv, lambda, desc);
                for k in 0..4 {
                    min[k] = min[k].min(c[k]);
                    max[k] = max[k].max(c[k]);
                }
            }
        }
    }
    (min, max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_lods_cover_level_switches() {
        let lods = critical_lods(0.8, 2.2);
        for needed in [0.8, 1.0, 2.0, 2.2] {
            assert!(lods.contains(&needed), "{needed} missing from {lods:?}");
        }
        assert!(
            lods.iter().any(|&l| (l - 1.5).abs() < 1e-3),
            "nearest-mip switch at 1.5"
        );
        assert!(critical_lods(-1.0, 0.5).contains(&0.0), "mag/min switch at 0");
    }
}
