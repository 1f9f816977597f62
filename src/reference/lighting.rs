//! Lighting formulas, twins of `glsl/include/lighting.glsl`.

use glam::Vec3;

/// Lambert diffuse with an ambient term: `albedo * (ambient + light * max(N·L, 0))`.
/// `normal` and `to_light` are unit vectors.
pub fn lambert(albedo: Vec3, normal: Vec3, to_light: Vec3, light_colour: Vec3, ambient: Vec3) -> Vec3 {
    albedo * (ambient + light_colour * normal.dot(to_light).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambert_follows_the_cosine_law_and_clamps_behind() {
        let albedo = Vec3::new(1.0, 0.5, 0.25);
        let light = Vec3::ONE;
        let head_on = lambert(albedo, Vec3::Y, Vec3::Y, light, Vec3::ZERO);
        assert_eq!(head_on, albedo);
        let sixty = lambert(
            albedo,
            Vec3::Y,
            Vec3::new(3f32.sqrt() / 2.0, 0.5, 0.0),
            light,
            Vec3::ZERO,
        );
        assert!((sixty - albedo * 0.5).abs().max_element() < 1e-6);
        let behind = lambert(albedo, Vec3::Y, -Vec3::Y, light, Vec3::splat(0.2));
        assert!((behind - albedo * 0.2).abs().max_element() < 1e-6);
    }
}
