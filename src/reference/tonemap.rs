//! The display transform: tone mapping of linear light, then sRGB encoding into 8 bits.
//! Twins of `glsl/include/tonemap.glsl` and `glsl/output.frag`.

use glam::{Mat3, Vec3, Vec4};

use super::colour::{linear_to_srgb, unorm8};
use crate::scene::Tonemap;

/// Khronos PBR Neutral: colours whose largest channel stays under 0.76 (after a small black
/// offset) pass unchanged; brighter ones are compressed towards white and desaturated.
pub fn khronos_neutral(colour: Vec3) -> Vec3 {
    const START_COMPRESSION: f32 = 0.8 - 0.04;
    const DESATURATION: f32 = 0.15;
    let x = colour.min_element();
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let colour = colour - Vec3::splat(offset);
    let peak = colour.max_element();
    if peak < START_COMPRESSION {
        return colour;
    }
    let d = 1.0 - START_COMPRESSION;
    let new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION);
    let colour = colour * (new_peak / peak);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    colour.lerp(Vec3::splat(new_peak), g)
}

/// ACES filmic, Stephen Hill's fit of the reference rendering and output transforms.
pub fn aces(colour: Vec3) -> Vec3 {
    // Column-major, as GLSL's mat3 constructor takes them.
    let to_aces = Mat3::from_cols_array(&[
        0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823, 0.01566, 0.83777,
    ]);
    let from_aces = Mat3::from_cols_array(&[
        1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276, -0.07367, -0.00605, 1.07602,
    ]);
    let v = to_aces * colour;
    let a = v * (v + Vec3::splat(0.0245786)) - Vec3::splat(0.000090537);
    let b = v * (0.983729 * v + Vec3::splat(0.432_951)) + Vec3::splat(0.238081);
    from_aces * (a / b)
}

/// The operator, then a clamp to 0..1.
pub fn tonemap(op: Tonemap, colour: Vec3) -> Vec3 {
    let mapped = match op {
        Tonemap::None => colour,
        Tonemap::KhronosNeutral => khronos_neutral(colour),
        Tonemap::Aces => aces(colour),
    };
    mapped.clamp(Vec3::ZERO, Vec3::ONE)
}

/// Linear RGBA as the HDR target (RGBA16F) holds it: each channel rounded to the nearest half
/// float. (Vulkan lets a device round float conversions toward zero instead, which can move
/// a value sitting on a code boundary by one code after encoding.)
pub fn stored_in_hdr(colour: Vec4) -> Vec4 {
    Vec4::from_array(colour.to_array().map(|c| half::f16::from_f32(c).to_f32()))
}

/// What the output pass stores for `colour` as the HDR target holds it (see
/// [`stored_in_hdr`]): tone mapped, clamped, sRGB-encoded 8-bit colour, alpha clamped.
pub fn display_from_hdr(op: Tonemap, colour: Vec4) -> [u8; 4] {
    display(op, stored_in_hdr(colour))
}

/// What the output pass stores for linear RGBA `colour`: tone mapped, clamped, sRGB-encoded
/// 8-bit colour, and alpha clamped.
pub fn display(op: Tonemap, colour: Vec4) -> [u8; 4] {
    let c = tonemap(op, colour.truncate());
    [
        unorm8(linear_to_srgb(c.x)),
        unorm8(linear_to_srgb(c.y)),
        unorm8(linear_to_srgb(c.z)),
        unorm8(colour.w),
    ]
}

/// What the output pass stores for premultiplied RGBA `colour` when it keeps alpha
/// ([`crate::render::FramePlan::transparent`]): colour divided by the clamped alpha (black
/// where alpha is 0), then as [`display`].
pub fn display_straight(op: Tonemap, colour: Vec4) -> [u8; 4] {
    let alpha = colour.w.clamp(0.0, 1.0);
    let straight = if alpha > 0.0 {
        colour.truncate() / alpha
    } else {
        glam::Vec3::ZERO
    };
    display(op, straight.extend(alpha))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn none_clamps_and_encodes() {
        assert_eq!(
            display(Tonemap::None, Vec4::new(0.0, 1.0, 3.0, 1.0)),
            [0, 255, 255, 255]
        );
        // sRGB 128 is linear 0.2158.
        assert_eq!(
            display(Tonemap::None, Vec4::new(0.2158, 0.2158, 0.2158, 0.5))[0],
            128
        );
        assert_eq!(display(Tonemap::None, Vec4::new(-1.0, 0.5, 0.5, 2.0))[0], 0);
    }

    #[test]
    fn the_hdr_target_rounds_to_half_float() {
        // sRGB 0.1 in linear light (0.0100228) sits on a code boundary: the nearest half
        // float (0.0100250) encodes to 25.503, rounding to 26; rounding toward zero (0.0100174,
        // which Vulkan also allows) would give 25.488, so 25.
        let linear = crate::reference::colour::srgb_to_linear(0.1);
        assert_eq!(stored_in_hdr(Vec4::splat(1.0)), Vec4::splat(1.0));
        assert!((stored_in_hdr(Vec4::splat(linear)).x - 0.010025).abs() < 1e-6);
        assert_eq!(
            display_from_hdr(Tonemap::None, Vec4::new(linear, 0.0, 0.0, 1.0))[0],
            26
        );
    }

    #[test]
    fn neutral_keeps_mid_tones_and_compresses_highlights() {
        // Grey 0.5: the 0.04 black offset, then under the compression start.
        assert!(
            (khronos_neutral(Vec3::splat(0.5)) - Vec3::splat(0.46))
                .abs()
                .max_element()
                < 1e-6
        );
        // Dark colours lose x - 6.25 x² instead.
        let dark = khronos_neutral(Vec3::splat(0.04));
        assert!((dark.x - (0.04 - (0.04 - 6.25 * 0.04 * 0.04))).abs() < 1e-6);
        // Highlights approach but never pass 1, and stay monotonic.
        let (a, b) = (
            khronos_neutral(Vec3::splat(2.0)),
            khronos_neutral(Vec3::splat(20.0)),
        );
        assert!(a.x < b.x && b.x < 1.0 && a.x > 0.76, "{a} {b}");
        // Saturated highlights are pulled towards white.
        let red = khronos_neutral(Vec3::new(4.0, 0.1, 0.1));
        assert!(red.y > 0.1 && red.x < 1.0, "{red}");
    }

    #[test]
    fn aces_is_a_filmic_curve() {
        let at = |v: f32| aces(Vec3::splat(v)).x;
        assert!(at(0.0).abs() < 0.01, "black stays near black: {}", at(0.0));
        assert!(at(0.18) > 0.1 && at(0.18) < 0.3, "mid grey {}", at(0.18));
        assert!(
            at(1.0) < at(4.0) && at(16.0) > 0.95,
            "{} {} {}",
            at(1.0),
            at(4.0),
            at(16.0)
        );
    }
}
