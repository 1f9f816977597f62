//! Colour conversions as Vulkan performs them.

/// Float to 8-bit UNORM: clamp to 0..1, scale by 255, round to nearest (Vulkan spec,
/// "Conversion from Floating-Point to Normalized Fixed-Point").
pub fn unorm8(value: f32) -> u8 {
    (value.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// An RGBA float colour as 8-bit UNORM texels.
pub fn rgba8(colour: [f32; 4]) -> [u8; 4] {
    colour.map(unorm8)
}

/// 8-bit UNORM to float.
pub fn unorm8_to_f32(value: u8) -> f32 {
    f32::from(value) / 255.0
}

/// The chapter's intensity (grey level) of an RGB colour: `0.299 R + 0.587 G + 0.114 B`
/// (Rec. 601 luma). Twin: `intensity` in `glsl/include/colour.glsl`.
pub fn intensity(rgb: glam::Vec3) -> f32 {
    rgb.dot(glam::Vec3::new(0.299, 0.587, 0.114))
}

/// sRGB-encoded value to linear (IEC 61966-2-1).
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear value to sRGB encoding (IEC 61966-2-1), clamped to 0..1.
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The linear RGBA whose display transform (no tone mapping) is the 8-bit colour `rgba8`:
/// its colour decoded from sRGB, its alpha as it is. A scene whose background is this
/// renders `rgba8` exactly.
pub fn linear_of_display(rgba8: [u8; 4]) -> [f32; 4] {
    let [r, g, b, a] = rgba8.map(unorm8_to_f32);
    [srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b), a]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unorm8_round_trips_every_code() {
        for code in 0..=255u8 {
            assert_eq!(unorm8(unorm8_to_f32(code)), code);
        }
        assert_eq!(unorm8(-1.0), 0);
        assert_eq!(unorm8(2.0), 255);
        assert_eq!(unorm8(0.5), 128);
    }

    #[test]
    fn srgb_encoding_round_trips_and_clamps() {
        for code in 0..=255u8 {
            let v = unorm8_to_f32(code);
            assert_eq!(unorm8(linear_to_srgb(srgb_to_linear(v))), code);
        }
        // The linear segment and the knee.
        assert!((linear_to_srgb(0.002) - 0.002 * 12.92).abs() < 1e-7);
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
        assert!((linear_to_srgb(2.0) - 1.0).abs() < 1e-6, "over 1 clamps");
        assert_eq!(linear_to_srgb(-1.0), 0.0, "below 0 clamps");
    }
}
