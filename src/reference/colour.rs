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
}
