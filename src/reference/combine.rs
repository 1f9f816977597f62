//! The chapter's texture combiners, twins of `glsl/include/combine.glsl`.

use glam::Vec4;

use crate::scene::CombineOp;

/// Combines the colour so far `c` with a stage's texel `t`.
pub fn combine(op: CombineOp, c: Vec4, t: Vec4) -> Vec4 {
    match op {
        CombineOp::Modulate => c * t,
        CombineOp::Decal => ((1.0 - t.w) * c.truncate() + t.w * t.truncate()).extend(c.w),
        CombineOp::Add => (c.truncate() + t.truncate()).extend(c.w),
        CombineOp::Replace => t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_four_ops() {
        let c = Vec4::new(0.5, 0.4, 0.2, 1.0);
        let t = Vec4::new(0.2, 1.0, 0.5, 0.25);
        assert_eq!(combine(CombineOp::Modulate, c, t), Vec4::new(0.1, 0.4, 0.1, 0.25));
        let decal = combine(CombineOp::Decal, c, t);
        assert!((decal - Vec4::new(0.425, 0.55, 0.275, 1.0)).abs().max_element() < 1e-6);
        // Where the decal's alpha is 0 the colour so far shows through untouched.
        assert_eq!(combine(CombineOp::Decal, c, t.truncate().extend(0.0)), c);
        assert_eq!(combine(CombineOp::Add, c, t), Vec4::new(0.7, 1.4, 0.7, 1.0));
        assert_eq!(combine(CombineOp::Replace, c, t), t);
    }
}
