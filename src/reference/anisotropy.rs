//! Anisotropic filtering as the Vulkan spec's example scheme defines it ("Texel Anisotropic
//! Filtering", with "Scale Factor Operation" and "LOD Operation"): with ρx and ρy the
//! footprint's lengths along the screen axes (in texels), the ratio η = min(ρmax/ρmin,
//! maxAnisotropy), N = ⌈η⌉ samples along the longer axis, each a trilinear lookup at
//! λ = log2(ρmax/η), averaged:
//! `τ = 1/N Σ_{i=1..N} τ(u(x − ½ + i/(N+1)), v(x − ½ + i/(N+1)))` (or along y).
//!
//! The scheme is implementation-dependent, so a device is compared against this within a
//! band, not exactly.

use glam::Vec2;

use super::texture::{Rgba, TextureLevel, clamp_lod, sample};
use crate::sampling::SamplerDesc;

/// The sample count N and the λ (before bias and clamping) of the spec's scheme for a
/// footprint with derivatives `d_dx` and `d_dy` (in normalised texture coordinates) on a
/// `width`×`height` level 0.
pub fn anisotropic_lod(d_dx: Vec2, d_dy: Vec2, width: u32, height: u32, max_anisotropy: f32) -> (u32, f32) {
    let texels = Vec2::new(width as f32, height as f32);
    let (rho_x, rho_y) = ((d_dx * texels).length(), (d_dy * texels).length());
    let (rho_max, rho_min) = (rho_x.max(rho_y), rho_x.min(rho_y));
    // A footprint that is a line (ρmin = 0) takes the maximum ratio, a point ratio 1.
    let eta = if rho_max == 0.0 {
        1.0
    } else if rho_min == 0.0 {
        max_anisotropy.max(1.0)
    } else {
        (rho_max / rho_min).min(max_anisotropy.max(1.0))
    };
    (eta.ceil() as u32, (rho_max.max(1e-12) / eta).log2())
}

/// The spec's anisotropic lookup at `uv` with screen derivatives `d_dx`, `d_dy`.
pub fn sample_anisotropic(
    chain: &[TextureLevel],
    uv: Vec2,
    d_dx: Vec2,
    d_dy: Vec2,
    desc: &SamplerDesc,
) -> Rgba {
    let (w, h) = (chain[0].width, chain[0].height);
    let (n, lambda) = anisotropic_lod(d_dx, d_dy, w, h, desc.max_anisotropy);
    let texels = Vec2::new(w as f32, h as f32);
    // Along the screen axis whose footprint is longer.
    let axis = if (d_dx * texels).length() >= (d_dy * texels).length() {
        d_dx
    } else {
        d_dy
    };
    let lambda = clamp_lod(lambda + desc.lod_bias, desc);
    let mut sum = [0.0f32; 4];
    for i in 1..=n {
        let t = -0.5 + i as f32 / (n + 1) as f32;
        let p = uv + axis * t;
        let c = sample(chain, p.x, p.y, lambda, desc);
        for (s, c) in sum.iter_mut().zip(c) {
            *s += c / n as f32;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_round_footprint_takes_one_sample_at_the_isotropic_lod() {
        let (n, lambda) = anisotropic_lod(
            Vec2::new(4.0 / 64.0, 0.0),
            Vec2::new(0.0, 4.0 / 64.0),
            64,
            64,
            16.0,
        );
        assert_eq!(n, 1);
        assert!((lambda - 2.0).abs() < 1e-6);
    }

    #[test]
    fn a_long_footprint_takes_samples_at_a_finer_lod_up_to_the_maximum() {
        // 16 texels along x, 2 along y: η = N = 8, λ = log2(16 / 8) = 1.
        let (n, lambda) = anisotropic_lod(
            Vec2::new(16.0 / 64.0, 0.0),
            Vec2::new(0.0, 2.0 / 64.0),
            64,
            64,
            16.0,
        );
        assert_eq!(n, 8);
        assert!((lambda - 1.0).abs() < 1e-6);
        // Capped at 4: λ = log2(16 / 4) = 2.
        let (n, lambda) = anisotropic_lod(
            Vec2::new(16.0 / 64.0, 0.0),
            Vec2::new(0.0, 2.0 / 64.0),
            64,
            64,
            4.0,
        );
        assert_eq!((n, lambda), (4, 2.0));
        // A ratio of 2.5: N = 3 samples, but λ from η itself, log2(10 / 2.5) = 2.
        let (n, lambda) = anisotropic_lod(
            Vec2::new(10.0 / 64.0, 0.0),
            Vec2::new(0.0, 4.0 / 64.0),
            64,
            64,
            16.0,
        );
        assert_eq!(n, 3);
        assert!((lambda - 2.0).abs() < 1e-6);
        // A line: the maximum ratio.
        let (n, _) = anisotropic_lod(Vec2::new(10.0 / 64.0, 0.0), Vec2::ZERO, 64, 64, 8.0);
        assert_eq!(n, 8);
    }

    #[test]
    fn a_constant_texture_stays_constant() {
        let level = |size| {
            TextureLevel::from_rgba8(&image::RgbaImage::from_pixel(
                size,
                size,
                image::Rgba([90, 180, 45, 255]),
            ))
        };
        let chain: Vec<TextureLevel> = [16, 8, 4, 2, 1].into_iter().map(level).collect();
        let desc = SamplerDesc::TRILINEAR.with_anisotropy(16.0);
        let c = sample_anisotropic(
            &chain,
            Vec2::new(0.3, 0.6),
            Vec2::new(0.5, 0.1),
            Vec2::new(0.0, 0.02),
            &desc,
        );
        for (k, expected) in [90.0, 180.0, 45.0, 255.0].iter().enumerate() {
            assert!((c[k] - expected / 255.0).abs() < 1e-5, "{c:?}");
        }
    }
}
