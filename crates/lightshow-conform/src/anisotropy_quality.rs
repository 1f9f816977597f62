//! Anisotropic filtering's quality against the truth: the tilted plane filtered by each
//! pixel's area, supersampled on the CPU, against the device's isotropic trilinear and 16×
//! anisotropic renders. The measurement behind `lightshow render`'s default anisotropy
//! ([`default_anisotropy`]): the case fails when the default is not the filter nearer the
//! truth on this device.

use image::RgbaImage;

use super::compare::Tolerance;
use super::texture_cases::{CLEAR, TILE, anisotropy_run, difference_stats, test_chain, tilted_plane};
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::reference::colour::unorm8;
use lightshow::reference::texture::{TextureLevel, sample};
use lightshow::render::default_anisotropy;
use lightshow::sampling::SamplerDesc;

/// Samples per pixel along each axis of the supersampled reference.
pub(super) const SUBSAMPLES: u32 = 16;

/// The tilted plane as its pixels' areas see it: each pixel of its far two thirds (where the
/// footprint is long; inside `mask`) the mean of SUBSAMPLES² bilinear lookups of the base
/// level at points spread evenly over the pixel, and the mask of pixels made.
pub(super) fn supersampled_plane(mask: &[bool]) -> (RgbaImage, Vec<bool>) {
    let base = [TextureLevel::from_rgba8(&test_chain()[0])];
    let quad = tilted_plane();
    // Level 0 alone, filtered bilinearly, addressed as the renders' sampler addresses it.
    let bilinear = SamplerDesc::TRILINEAR;
    let mut image = RgbaImage::from_pixel(TILE.0, TILE.1, image::Rgba(CLEAR));
    let mut made = vec![false; (TILE.0 * TILE.1) as usize];
    let n = f64::from(SUBSAMPLES);
    for y in 0..TILE.1 * 2 / 3 {
        for x in 0..TILE.0 {
            let i = (y * TILE.0 + x) as usize;
            if !mask[i] {
                continue;
            }
            let mut sum = [0.0f64; 4];
            let mut count = 0u32;
            for sy in 0..SUBSAMPLES {
                for sx in 0..SUBSAMPLES {
                    let q = (
                        f64::from(x) + (f64::from(sx) + 0.5) / n,
                        f64::from(y) + (f64::from(sy) + 0.5) / n,
                    );
                    let Some(uv) = quad.uv_at(TILE.0, TILE.1, q, true) else {
                        continue;
                    };
                    let texel = sample(&base, uv.x, uv.y, 0.0, &bilinear);
                    for (s, t) in sum.iter_mut().zip(texel) {
                        *s += f64::from(t);
                    }
                    count += 1;
                }
            }
            if count == SUBSAMPLES * SUBSAMPLES {
                let mean = sum.map(|s| (s / f64::from(count)) as f32);
                image.put_pixel(x, y, image::Rgba(mean.map(unorm8)));
                made[i] = true;
            }
        }
    }
    (image, made)
}

pub(super) fn anisotropy_quality(ctx: &GpuContext) -> Result<CaseOutput> {
    let run = anisotropy_run(ctx)?;
    let (truth, compared) = supersampled_plane(&run.masks[1]);
    let trilinear = &run.iso[1];
    let anisotropic = &run.aniso[2].1[1];
    let (trilinear_error, _) = difference_stats(trilinear, &truth, &compared, 8);
    let (anisotropic_error, _) = difference_stats(anisotropic, &truth, &compared, 8);
    let (default, defect) = default_anisotropy(ctx.device_info());
    let anisotropic_nearer = anisotropic_error < trilinear_error;
    let default_is_anisotropic = default > 1.0;
    let mut notes = run.notes();
    notes.push(format!(
        "mean distance from the supersampled plane ({SUBSAMPLES}x{SUBSAMPLES} per pixel, far two thirds, {} pixels): \
         trilinear {trilinear_error:.2} codes, anisotropic 16 {anisotropic_error:.2} codes; default anisotropy {default}{}",
        compared.iter().filter(|&&c| c).count(),
        defect.map_or_else(String::new, |d| format!(" (known defect {d})"))
    ));
    let mut out = CaseOutput {
        expected: truth,
        actual: if default_is_anisotropic {
            anisotropic.clone()
        } else {
            trilinear.clone()
        },
        certain: Some(compared),
        bounds: None,
        tolerance: Tolerance {
            max_channel_error: QUALITY_BAND.0,
            max_outliers: QUALITY_BAND.1,
        },
        checks: Vec::new(),
        notes,
    };
    out.checks.extend([
        Check::at_most(
            "trilinear_mean_distance_from_the_truth",
            trilinear_error,
            TRILINEAR_MEAN,
        ),
        Check::equals(
            "default_is_the_filter_nearer_the_truth",
            f64::from(u8::from(default_is_anisotropic == anisotropic_nearer)),
            1.0,
        ),
    ]);
    Ok(out)
}

/// Per-pixel codes the default filter may be from the supersampled plane, and on how many
/// of its 546 compared pixels more.
const QUALITY_BAND: (u8, usize) = (60, 55);
/// The largest mean distance of trilinear from the supersampled plane.
const TRILINEAR_MEAN: f64 = 30.0;
