//! Post effects, twins of `glsl/include/post.glsl`, on linear RGBA as the GPU's HDR images
//! hold it (before the output transform).

use glam::{Vec3, Vec4};

use super::colour::intensity;

/// The chapter's intensity (Rec. 601 weights) of linear light, in every channel; alpha kept.
pub fn grayscale(colour: Vec4) -> Vec4 {
    Vec3::splat(intensity(colour.truncate())).extend(colour.w)
}

/// 1 − rgb; alpha kept.
pub fn invert(colour: Vec4) -> Vec4 {
    (Vec3::ONE - colour.truncate()).extend(colour.w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grayscale_of_primaries_and_white() {
        let grey = |c: [f32; 4]| grayscale(Vec4::from_array(c));
        assert!((grey([1.0, 0.0, 0.0, 1.0]).x - 0.299).abs() < 1e-6);
        assert!((grey([0.0, 1.0, 0.0, 1.0]).y - 0.587).abs() < 1e-6);
        assert!((grey([0.0, 0.0, 1.0, 1.0]).z - 0.114).abs() < 1e-6);
        let white = grey([1.0, 1.0, 1.0, 0.25]);
        assert!((white.x - 1.0).abs() < 1e-6 && white.w == 0.25);
    }

    #[test]
    fn invert_twice_is_identity() {
        let c = Vec4::new(0.2, 0.7, 1.5, 0.5);
        assert!((invert(invert(c)) - c).abs().max_element() < 1e-6);
        assert_eq!(invert(c).w, 0.5);
    }
}
