//! A clear coat's layer (glTF's `KHR_materials_clearcoat`): twins of
//! `glsl/include/clearcoat.glsl`. The coat is a dielectric of index 1.5 whose GGX lobe (no
//! Fresnel in it) replaces `factor · F(N_c·V)` of the light the material under it sends:
//! the specification's `fresnel_coat`, which also darkens the emission under the coat.

use glam::{Vec2, Vec3};

use super::pbr::{MIN_ROUGHNESS, distribution_ggx, visibility};

/// The coat's reflectance at normal incidence: an index of refraction of 1.5.
pub const COAT_F0: f32 = 0.04;

/// How much of the coat's light replaces the base's, before its factor: Schlick's Fresnel
/// from [`COAT_F0`] at `|N_c·V|` (the specification's `clearcoat_fresnel`).
pub fn coat_fresnel(n_coat: Vec3, v: Vec3) -> f32 {
    let c = n_coat.dot(v).abs().min(1.0);
    COAT_F0 + (1.0 - COAT_F0) * (1.0 - c).powi(5)
}

/// The coat's perceptual roughness as the shader uses it: clamped to [`MIN_ROUGHNESS`].
pub fn coat_roughness(roughness: f32) -> f32 {
    roughness.clamp(MIN_ROUGHNESS, 1.0)
}

/// Radiance the coat's lobe sends towards `v` from light of `radiance` arriving along `l`:
/// Smith's visibility times GGX at α = roughness², times N_c·L.
pub fn coat_direct(n_coat: Vec3, v: Vec3, l: Vec3, radiance: Vec3, roughness: f32) -> Vec3 {
    let alpha = coat_roughness(roughness).powi(2);
    let n_dot_l = n_coat.dot(l).clamp(0.0, 1.0);
    if n_dot_l <= 0.0 {
        return Vec3::ZERO;
    }
    let h = (l + v).normalize();
    let n_dot_v = n_coat.dot(v).clamp(0.0, 1.0);
    radiance
        * (visibility(n_dot_l, n_dot_v, alpha)
            * distribution_ggx(n_coat.dot(h).clamp(0.0, 1.0), alpha)
            * n_dot_l)
}

/// The weight of the prefiltered radiance for the coat's lobe, with `ab` the BRDF table at
/// (N_c·V, roughness): the lobe's directional albedo `A + B` (the split sum with F = 1).
pub fn coat_ibl_weight(ab: Vec2) -> f32 {
    ab.x + ab.y
}

/// The coated surface: `mix(under, coat, factor · fresnel)`, where `under` is all the
/// material sends (its emission too) and `coat` the coat lobe's light.
pub fn coated(under: Vec3, coat: Vec3, factor: f32, fresnel: f32) -> Vec3 {
    under.lerp(coat, factor * fresnel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_coat_reflects_four_percent_head_on_and_all_at_grazing() {
        assert!((coat_fresnel(Vec3::Z, Vec3::Z) - 0.04).abs() < 1e-7);
        assert!((coat_fresnel(Vec3::Z, Vec3::X) - 1.0).abs() < 1e-6);
        // |N·V|: seen from behind, as from the front.
        assert_eq!(coat_fresnel(Vec3::Z, -Vec3::Z), coat_fresnel(Vec3::Z, Vec3::Z));
    }

    #[test]
    fn without_a_coat_the_material_is_unchanged() {
        let under = Vec3::new(0.3, 0.2, 0.1);
        assert_eq!(coated(under, Vec3::ONE, 0.0, 0.7), under);
        assert_eq!(coated(under, Vec3::ONE, 1.0, 1.0), Vec3::ONE);
    }
}
