//! Colour blending as the Vulkan specification defines it (§ Blend Factors, Blend
//! Operations) for a fixed-point (UNORM) attachment: the fragment's and the attachment's
//! values are clamped to [0, 1] first, the result after.

use crate::blending::{BlendFactor, BlendOp, BlendState};

/// RGBA, linear, in 0..1.
pub type Rgba = [f64; 4];

/// The factor's value for channel `c` (0..3 colour, 3 alpha).
fn factor(f: BlendFactor, src: Rgba, dst: Rgba, c: usize) -> f64 {
    match f {
        BlendFactor::Zero => 0.0,
        BlendFactor::One => 1.0,
        BlendFactor::SrcColour => src[c],
        BlendFactor::OneMinusSrcColour => 1.0 - src[c],
        BlendFactor::DstColour => dst[c],
        BlendFactor::OneMinusDstColour => 1.0 - dst[c],
        BlendFactor::SrcAlpha => src[3],
        BlendFactor::OneMinusSrcAlpha => 1.0 - src[3],
        BlendFactor::DstAlpha => dst[3],
        BlendFactor::OneMinusDstAlpha => 1.0 - dst[3],
        BlendFactor::SrcAlphaSaturate if c == 3 => 1.0,
        BlendFactor::SrcAlphaSaturate => src[3].min(1.0 - dst[3]),
    }
}

/// What the attachment holds after `src` is blended over `dst` by `state`.
pub fn blend(state: &BlendState, src: Rgba, dst: Rgba) -> Rgba {
    let (src, dst) = (src.map(|v| v.clamp(0.0, 1.0)), dst.map(|v| v.clamp(0.0, 1.0)));
    std::array::from_fn(|c| {
        let eq = if c == 3 { state.alpha } else { state.colour };
        let (s, d) = (
            src[c] * factor(eq.src, src, dst, c),
            dst[c] * factor(eq.dst, src, dst, c),
        );
        let v = match eq.op {
            BlendOp::Add => s + d,
            BlendOp::Subtract => s - d,
            BlendOp::ReverseSubtract => d - s,
            BlendOp::Min => src[c].min(dst[c]),
            BlendOp::Max => src[c].max(dst[c]),
        };
        v.clamp(0.0, 1.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blending::BlendEquation;

    fn state(src: BlendFactor, dst: BlendFactor, op: BlendOp) -> BlendState {
        let eq = BlendEquation { src, dst, op };
        BlendState {
            colour: eq,
            alpha: eq,
        }
    }

    #[test]
    fn alpha_blending_over_is_the_textbook_mix() {
        let s = state(BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendOp::Add);
        let out = blend(&s, [1.0, 0.0, 0.0, 0.25], [0.0, 0.0, 1.0, 1.0]);
        assert_eq!(out, [0.25, 0.0, 0.75, 0.25 * 0.25 + 0.75]);
    }

    #[test]
    fn min_and_max_ignore_the_factors_and_subtraction_clamps() {
        let min = state(BlendFactor::Zero, BlendFactor::Zero, BlendOp::Min);
        assert_eq!(
            blend(&min, [0.2, 0.9, 0.5, 1.0], [0.4, 0.1, 0.5, 0.0]),
            [0.2, 0.1, 0.5, 0.0]
        );
        let sub = state(BlendFactor::One, BlendFactor::One, BlendOp::Subtract);
        assert_eq!(
            blend(&sub, [0.2, 0.9, 0.5, 1.0], [0.4, 0.1, 0.5, 0.0]),
            [0.0, 0.8, 0.0, 1.0]
        );
    }

    #[test]
    fn alpha_saturate_is_one_for_alpha() {
        let s = state(BlendFactor::SrcAlphaSaturate, BlendFactor::Zero, BlendOp::Add);
        let out = blend(&s, [1.0, 1.0, 1.0, 0.75], [0.0, 0.0, 0.0, 0.5]);
        assert_eq!(out, [0.5, 0.5, 0.5, 0.75]);
    }
}
