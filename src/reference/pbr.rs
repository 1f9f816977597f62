//! glTF's metallic-roughness BRDF (the specification's appendix B) and the split-sum
//! image-based lighting integrals: twins of `glsl/include/pbr.glsl`, `glsl/include/ibl.glsl`
//! and the three IBL compute shaders, in the same order of operations.

use glam::{Vec2, Vec3};

use std::f32::consts::PI;

/// The shader's lower bound on perceptual roughness (a perfect mirror's GGX lobe is a
/// delta the lights would miss).
pub const MIN_ROUGHNESS: f32 = 0.03;

/// Trowbridge-Reitz (GGX) with `alpha` = roughness².
pub fn distribution_ggx(n_dot_h: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d)
}

/// Smith's height-correlated visibility V = G / (4 |n·l| |n·v|).
pub fn visibility(n_dot_l: f32, n_dot_v: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let ggx_v = n_dot_l * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt();
    let ggx_l = n_dot_v * (n_dot_l * n_dot_l * (1.0 - a2) + a2).sqrt();
    let sum = ggx_v + ggx_l;
    if sum > 0.0 { 0.5 / sum } else { 0.0 }
}

/// Schlick's Fresnel.
pub fn fresnel(f0: Vec3, v_dot_h: f32) -> Vec3 {
    fresnel_to(f0, 1.0, v_dot_h)
}

/// Schlick's Fresnel from `f0` at normal incidence to `f90` at grazing incidence.
pub fn fresnel_to(f0: Vec3, f90: f32, v_dot_h: f32) -> Vec3 {
    f0 + (Vec3::splat(f90) - f0) * (1.0 - v_dot_h).clamp(0.0, 1.0).powi(5)
}

/// A metallic-roughness surface's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Base colour (linear).
    pub base: Vec3,
    /// Metalness, 0 to 1.
    pub metallic: f32,
    /// Perceptual roughness, 0 to 1 (clamped to [`MIN_ROUGHNESS`] as the shader does).
    pub roughness: f32,
    /// The dielectric part's reflectance at normal incidence from its index of refraction
    /// (0.04 for 1.5; `KHR_materials_ior`).
    pub dielectric_f0: f32,
    /// The dielectric lobe's strength, 0 to 1 (`KHR_materials_specular`'s `specularFactor`):
    /// it scales the dielectric reflectance at every angle.
    pub specular_weight: f32,
    /// The tint of the dielectric reflectance at normal incidence (`specularColorFactor`).
    pub specular_colour: Vec3,
}

impl Surface {
    /// A surface with the default dielectric lobe (weight 1, untinted).
    pub fn new(base: Vec3, metallic: f32, roughness: f32, dielectric_f0: f32) -> Self {
        Self {
            base,
            metallic,
            roughness,
            dielectric_f0,
            specular_weight: 1.0,
            specular_colour: Vec3::ONE,
        }
    }

    /// The dielectric lobe's reflectance at normal incidence, as `KHR_materials_specular`
    /// gives it: `min(F0(ior) · specularColor, 1) · specular`. At grazing incidence it is
    /// `specular` ([`specular_weight`](Self::specular_weight)).
    pub fn dielectric_f0_colour(&self) -> Vec3 {
        (self.dielectric_f0 * self.specular_colour).min(Vec3::ONE) * self.specular_weight
    }

    /// The diffuse colour: the base colour for dielectrics, black for metals.
    pub fn c_diff(&self) -> Vec3 {
        self.base.lerp(Vec3::ZERO, self.metallic)
    }

    fn clamped(self) -> Self {
        Self {
            roughness: self.roughness.clamp(MIN_ROUGHNESS, 1.0),
            metallic: self.metallic.clamp(0.0, 1.0),
            ..self
        }
    }
}

/// Radiance leaving towards `v` from light of `radiance` arriving along `l` (unit, towards
/// the light) at normal `n`: the specification's `mix(dielectric_brdf, metal_brdf,
/// metallic)`, where the dielectric's Fresnel `F_d` runs from
/// [`Surface::dielectric_f0_colour`] to the specular weight and weights the diffuse lobe by
/// `1 − max(F_d)` (`fresnel_mix` of `KHR_materials_specular`), and the metal's runs from the
/// base colour to 1.
pub fn direct(n: Vec3, v: Vec3, l: Vec3, radiance: Vec3, surface: Surface) -> Vec3 {
    let s = surface.clamped();
    let n_dot_l = n.dot(l).clamp(0.0, 1.0);
    if n_dot_l <= 0.0 {
        return Vec3::ZERO;
    }
    let alpha = s.roughness * s.roughness;
    let h = (l + v).normalize();
    let n_dot_v = n.dot(v).clamp(0.0, 1.0);
    let v_dot_h = v.dot(h).clamp(0.0, 1.0);
    let f_dielectric = fresnel_to(s.dielectric_f0_colour(), s.specular_weight, v_dot_h);
    let f_metal = fresnel(s.base, v_dot_h);
    let f = f_dielectric.lerp(f_metal, s.metallic);
    let diffuse = (1.0 - f_dielectric.max_element()) * s.c_diff() / PI;
    let specular =
        f * visibility(n_dot_l, n_dot_v, alpha) * distribution_ggx(n.dot(h).clamp(0.0, 1.0), alpha);
    (diffuse + specular) * radiance * n_dot_l
}

/// One lobe's split-sum energy for a BRDF table entry `ab`, Fresnel from `f0` to `f90`:
/// (single-scattered FssEss, multiple-scattered FmsEms), after Fdez-Agüera.
pub fn split_sum(n_dot_v: f32, ab: Vec2, roughness: f32, f0: Vec3, f90: f32) -> (Vec3, Vec3) {
    let fr = Vec3::splat(f90 * (1.0 - roughness)).max(f0) - f0;
    let k_s = f0 + fr * (1.0 - n_dot_v).powi(5);
    let fss_ess = k_s * ab.x + Vec3::splat(f90 * ab.y);
    let ems = 1.0 - (ab.x + ab.y);
    let f_avg = f0 + (Vec3::splat(f90) - f0) / 21.0;
    // Guarded as the shader is: a white metal channel with no energy in the table is 0/0.
    let fms_ems = ems * fss_ess * f_avg / (Vec3::ONE - f_avg * ems).max(Vec3::splat(1e-4));
    (fss_ess, fms_ems)
}

/// The split sum's weights for a BRDF table entry `ab` at `n_dot_v`: (the weight of the
/// prefiltered radiance, the weight of the irradiance). Each lobe's energy is
/// [`split_sum`]'s (Fdez-Agüera's multiple scattering, its FmsEms on the irradiance); the
/// lobes mix by metalness, and the dielectric's diffuse keeps what its lobe leaves,
/// `1 − max(FssEss + FmsEms)`, as in [`direct`].
pub fn ibl_weights(n_dot_v: f32, ab: Vec2, surface: Surface) -> (Vec3, Vec3) {
    let s = surface.clamped();
    let (fss_d, fms_d) = split_sum(
        n_dot_v,
        ab,
        s.roughness,
        s.dielectric_f0_colour(),
        s.specular_weight,
    );
    let (fss_m, fms_m) = split_sum(n_dot_v, ab, s.roughness, s.base, 1.0);
    let specular = fss_d.lerp(fss_m, s.metallic);
    let diffuse = fms_d.lerp(fms_m, s.metallic) + s.c_diff() * (1.0 - (fss_d + fms_d).max_element());
    (specular, diffuse)
}

/// The `i`-th of `n` Hammersley points: (i/n, the radical inverse of i in base 2).
pub fn hammersley(i: u32, n: u32) -> Vec2 {
    Vec2::new(i as f32 / n as f32, i.reverse_bits() as f32 * 2.328_306_4e-10)
}

/// A GGX-distributed half vector about `n` for `alpha` at Hammersley point `xi`.
pub fn importance_sample_ggx(xi: Vec2, n: Vec3, alpha: f32) -> Vec3 {
    let phi = 2.0 * PI * xi.x;
    let cos_theta = ((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y)).sqrt();
    let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
    let h = Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
    let up = if n.z.abs() < 0.999 { Vec3::Z } else { Vec3::X };
    let t = up.cross(n).normalize();
    let b = n.cross(t);
    (t * h.x + b * h.y + n * h.z).normalize()
}

/// The BRDF table's entry (scale A, bias B of f0) at `n_dot_v` and perceptual `roughness`,
/// by `samples` importance samples, as `ibl_brdf.comp` computes it.
pub fn brdf_table_entry(n_dot_v: f32, roughness: f32, samples: u32) -> Vec2 {
    let alpha = roughness * roughness;
    let v = Vec3::new((1.0 - n_dot_v * n_dot_v).sqrt(), 0.0, n_dot_v);
    let (mut a, mut b) = (0.0, 0.0);
    for i in 0..samples {
        let h = importance_sample_ggx(hammersley(i, samples), Vec3::Z, alpha);
        let l = 2.0 * v.dot(h) * h - v;
        let n_dot_l = l.z.clamp(0.0, 1.0);
        let n_dot_h = h.z.clamp(0.0, 1.0);
        let v_dot_h = v.dot(h).clamp(0.0, 1.0);
        if n_dot_l > 0.0 {
            let g = visibility(n_dot_l, n_dot_v, alpha) * 4.0 * v_dot_h * n_dot_l / n_dot_h;
            let fc = (1.0 - v_dot_h).powi(5);
            a += (1.0 - fc) * g;
            b += fc * g;
        }
    }
    Vec2::new(a / samples as f32, b / samples as f32)
}

/// The BRDF table as the GPU makes it, `size`² entries, row-major with roughness down:
/// each entry at its texel centre.
pub fn brdf_table(size: u32, samples: u32) -> Vec<Vec2> {
    (0..size * size)
        .map(|i| {
            let (x, y) = (i % size, i / size);
            brdf_table_entry(
                (x as f32 + 0.5) / size as f32,
                (y as f32 + 0.5) / size as f32,
                samples,
            )
        })
        .collect()
}

/// Bilinear lookup of `table` (`size`² entries, clamped) at (n·v, roughness), as the GPU's
/// sampler reads the table.
pub fn brdf_lookup(table: &[Vec2], size: u32, n_dot_v: f32, roughness: f32) -> Vec2 {
    let texel = |x: i32, y: i32| {
        let (x, y) = (x.clamp(0, size as i32 - 1), y.clamp(0, size as i32 - 1));
        table[(y as u32 * size + x as u32) as usize]
    };
    let (fx, fy) = (n_dot_v * size as f32 - 0.5, roughness * size as f32 - 0.5);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let (x0, y0) = (x0 as i32, y0 as i32);
    let top = texel(x0, y0).lerp(texel(x0 + 1, y0), tx);
    let bottom = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), tx);
    top.lerp(bottom, ty)
}

/// The irradiance about `n` of an environment `radiance(direction)`, divided by π, by the
/// (θ, φ) grid of `ibl_irradiance.comp` weighted by cos θ sin θ (without its mip choice:
/// exact for environments smooth at the grid's scale).
pub fn irradiance(radiance: impl Fn(Vec3) -> Vec3, n: Vec3, theta_steps: u32, phi_steps: u32) -> Vec3 {
    let up = if n.y.abs() < 0.999 { Vec3::Y } else { Vec3::X };
    let t = up.cross(n).normalize();
    let b = n.cross(t);
    let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
    for i in 0..theta_steps {
        let theta = (i as f32 + 0.5) / theta_steps as f32 * std::f32::consts::FRAC_PI_2;
        let w = theta.cos() * theta.sin();
        for j in 0..phi_steps {
            let phi = (j as f32 + 0.5) / phi_steps as f32 * std::f32::consts::TAU;
            let d = t * (theta.sin() * phi.cos()) + b * (theta.sin() * phi.sin()) + n * theta.cos();
            sum += radiance(d) * w;
            weight += w;
        }
    }
    sum / weight
}

/// The prefiltered radiance about `r` (taken as n = v = r) for perceptual `roughness`, by
/// `samples` GGX importance samples weighted by n·l, as `ibl_prefilter.comp` computes it
/// (without its mip choice).
pub fn prefiltered(radiance: impl Fn(Vec3) -> Vec3, r: Vec3, roughness: f32, samples: u32) -> Vec3 {
    if roughness <= 0.0 {
        return radiance(r);
    }
    let alpha = roughness * roughness;
    let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
    for i in 0..samples {
        let h = importance_sample_ggx(hammersley(i, samples), r, alpha);
        let l = 2.0 * r.dot(h) * h - r;
        let n_dot_l = r.dot(l);
        if n_dot_l > 0.0 {
            sum += radiance(l) * n_dot_l;
            weight += n_dot_l;
        }
    }
    sum / weight.max(1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface(base: f32, metallic: f32, roughness: f32) -> Surface {
        Surface::new(
            Vec3::splat(base),
            metallic,
            roughness,
            crate::scene::DIELECTRIC_F0,
        )
    }

    #[test]
    fn ggx_integrates_to_one_over_projected_area() {
        // ∫ D(h) (n·h) dω = 1 over the hemisphere, for any alpha.
        for alpha in [0.1f32, 0.3, 0.7, 1.0] {
            let steps = 4000;
            let mut sum = 0.0f64;
            for i in 0..steps {
                let theta = (i as f32 + 0.5) / steps as f32 * std::f32::consts::FRAC_PI_2;
                let d = distribution_ggx(theta.cos(), alpha) as f64;
                sum += d * (theta.cos() * theta.sin()) as f64 * (std::f64::consts::FRAC_PI_2 / steps as f64);
            }
            let total = sum * std::f64::consts::TAU;
            assert!((total - 1.0).abs() < 2e-3, "alpha {alpha}: {total}");
        }
    }

    #[test]
    fn visibility_is_smith_height_correlated() {
        // At alpha = 1 the height-correlated form is 0.5 / (n·l + n·v)... with a² = 1 each
        // root is 1: V = 0.5 / (n·l + n·v).
        let v = visibility(0.5, 0.25, 1.0);
        assert!((v - 0.5 / 0.75).abs() < 1e-6);
        assert_eq!(visibility(0.0, 0.0, 0.5), 0.0);
    }

    #[test]
    fn fresnel_runs_from_f0_to_one() {
        let f0 = Vec3::splat(0.04);
        assert_eq!(fresnel(f0, 1.0), f0);
        assert!((fresnel(f0, 0.0) - Vec3::ONE).abs().max_element() < 1e-6);
    }

    #[test]
    fn direct_light_is_lambert_for_a_rough_black_specular() {
        // A dielectric lit and seen head-on: diffuse (1 − F) c / π plus the GGX peak.
        let n = Vec3::Z;
        let s = surface(0.5, 0.0, 1.0);
        let c = direct(n, n, n, Vec3::ONE, s);
        let f = 0.04;
        let expected = (1.0 - f) * 0.5 / PI + f * visibility(1.0, 1.0, 1.0) * distribution_ggx(1.0, 1.0);
        assert!((c.x - expected).abs() < 1e-6, "{c} vs {expected}");
        assert_eq!(direct(n, n, -n, Vec3::ONE, s), Vec3::ZERO, "light from behind");
    }

    #[test]
    fn brdf_table_entries_are_the_directional_albedo() {
        // A + B is the directional albedo of a white specular-only GGX surface: at most 1,
        // close to 1 for smooth surfaces, lower (energy lost to single scattering) when rough.
        for roughness in [0.1f32, 0.5, 1.0] {
            for n_dot_v in [0.1f32, 0.5, 0.9] {
                let ab = brdf_table_entry(n_dot_v, roughness, 1024);
                assert!(ab.x >= 0.0 && ab.y >= 0.0 && ab.x + ab.y <= 1.0 + 1e-3, "{ab}");
                if roughness <= 0.1 {
                    assert!(ab.x + ab.y > 0.95, "smooth {n_dot_v}: {ab}");
                }
            }
        }
        assert!(
            brdf_table_entry(0.5, 1.0, 1024).element_sum() < 0.8,
            "rough loses energy"
        );
    }

    /// The white furnace: a white surface in a uniform white environment, whose prefiltered
    /// radiance and irradiance are both 1, returns specular weight + diffuse weight.
    fn furnace(metallic: f32, roughness: f32, n_dot_v: f32) -> f32 {
        let s = surface(1.0, metallic, roughness);
        let ab = brdf_table_entry(n_dot_v, s.clamped().roughness, 1024);
        let (spec, diff) = ibl_weights(n_dot_v, ab, s);
        (spec + diff).x
    }

    #[test]
    fn white_furnace_conserves_energy() {
        for roughness in [0.03f32, 0.25, 0.5, 0.75, 1.0] {
            for n_dot_v in [0.05f32, 0.3, 0.6, 1.0] {
                let metal = furnace(1.0, roughness, n_dot_v);
                let dielectric = furnace(0.0, roughness, n_dot_v);
                assert!(
                    metal <= 1.0 + 1e-3 && metal > 0.98,
                    "metal r {roughness} n.v {n_dot_v}: {metal}"
                );
                assert!(
                    dielectric <= 1.0 + 1e-3 && dielectric > 0.97,
                    "dielectric r {roughness} n.v {n_dot_v}: {dielectric}"
                );
            }
        }
    }

    #[test]
    fn a_uniform_environment_prefilters_and_irradiates_to_itself() {
        let white = |_: Vec3| Vec3::ONE;
        let n = Vec3::new(0.3, 0.8, -0.2).normalize();
        assert!((irradiance(white, n, 16, 64) - Vec3::ONE).abs().max_element() < 1e-5);
        assert!((prefiltered(white, n, 0.6, 256) - Vec3::ONE).abs().max_element() < 1e-5);
        // A linear gradient along y: irradiance is cosine-weighted, so its mean over the
        // hemisphere about +y is 2/3 of the way to the pole.
        let gradient = |d: Vec3| Vec3::splat(d.y);
        let e = irradiance(gradient, Vec3::Y, 256, 64).x;
        assert!((e - 2.0 / 3.0).abs() < 1e-3, "{e}");
    }

    #[test]
    fn importance_samples_lie_about_the_normal() {
        let n = Vec3::new(0.0, 1.0, 0.0);
        for i in 0..64 {
            let h = importance_sample_ggx(hammersley(i, 64), n, 0.25);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.dot(n) > 0.0);
        }
        // alpha → 0 concentrates every sample on n.
        let h = importance_sample_ggx(hammersley(7, 64), n, 1e-4);
        assert!(h.dot(n) > 0.9999);
        assert_eq!(hammersley(1, 4), Vec2::new(0.25, 0.5));
    }

    #[test]
    fn table_lookup_interpolates_between_texel_centres() {
        let table = vec![Vec2::ZERO, Vec2::ONE, Vec2::ZERO, Vec2::ONE];
        assert_eq!(brdf_lookup(&table, 2, 0.25, 0.25), Vec2::ZERO);
        assert_eq!(brdf_lookup(&table, 2, 0.5, 0.5), Vec2::splat(0.5));
        assert_eq!(brdf_lookup(&table, 2, 1.0, 0.0), Vec2::ONE, "clamped");
    }

    #[test]
    fn white_metal_with_an_empty_table_stays_finite() {
        let s = Surface::new(Vec3::new(1.0, 0.78, 0.34), 1.0, 0.3, crate::scene::DIELECTRIC_F0);
        let (specular, diffuse) = ibl_weights(0.5, Vec2::ZERO, s);
        assert!(
            specular.is_finite() && diffuse.is_finite(),
            "{specular} {diffuse}"
        );
    }
}
