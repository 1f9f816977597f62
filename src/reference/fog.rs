//! Fog, the twin of `glsl/include/fog.glsl`: the classic factors, the ground layer's optical
//! depth integrated in closed form, and fog volumes' ray-segment overlap. Evaluated in f64 (the
//! shader in f32) so the twin is also the accurate answer; the unit tests hold the closed forms
//! against ray marching.

use glam::Vec3;

use crate::scene::{Fog, FogDistance, FogMode, FogShape, HeightFog};

/// The classic mode's factor at distance `z`, clamped to [0, 1] (1 with no mode).
pub fn classic_factor(mode: FogMode, z: f32) -> f32 {
    let z = f64::from(z);
    let f = match mode {
        FogMode::None => 1.0,
        FogMode::Linear { start, end } => (f64::from(end) - z) / (f64::from(end) - f64::from(start)),
        FogMode::Exp { density } => (-f64::from(density) * z).exp(),
        FogMode::Exp2 { density } => (-(f64::from(density) * z).powi(2)).exp(),
    };
    f.clamp(0.0, 1.0) as f32
}

/// `(1 − e^(−x))/x`, with its limit 1 at 0: the series where the quotient would cancel.
fn one_minus_exp_over(x: f64) -> f64 {
    if x.abs() < 1e-3 {
        1.0 - x / 2.0 + x * x / 6.0
    } else {
        -(-x).exp_m1() / x
    }
}

/// The ground layer's optical depth from `eye` to `p`: the closed form of
/// `∫ density·exp(−falloff·(h(s) − base)) ds` over the part of the segment below the top.
/// Along the segment h(s) = h_a + s·d_y, so the integral over a piece of length ℓ starting
/// at height h_a is `density·exp(−falloff·(h_a − base))·ℓ·g(falloff·d_y·ℓ)` with
/// g(x) = (1 − e^(−x))/x, which stays finite for rays parallel to the layer (x → 0).
pub fn height_optical_depth(layer: &HeightFog, eye: Vec3, p: Vec3) -> f64 {
    let (e, p) = (eye.as_dvec3(), p.as_dvec3());
    let length = (p - e).length();
    if length == 0.0 || layer.density <= 0.0 {
        return 0.0;
    }
    let dy = (p.y - e.y) / length;
    let (mut s0, mut s1) = (0.0_f64, length);
    if let Some(top) = layer.top {
        let top = f64::from(top);
        if dy.abs() < 1e-12 {
            if e.y > top {
                return 0.0;
            }
        } else {
            let crossing = (top - e.y) / dy;
            if dy > 0.0 {
                s1 = s1.min(crossing);
            } else {
                s0 = s0.max(crossing);
            }
        }
        if s1 <= s0 {
            return 0.0;
        }
    }
    let k = f64::from(layer.falloff);
    let start_height = e.y + s0 * dy;
    let piece = s1 - s0;
    f64::from(layer.density)
        * (-k * (start_height - f64::from(layer.base))).exp()
        * piece
        * one_minus_exp_over(k * dy * piece)
}

/// The part `[t0, t1]` of the segment `eye + t·(p − eye)`, t in [0, 1], inside `shape`, or
/// `None` when the segment misses it.
pub fn segment_inside(shape: &FogShape, eye: Vec3, p: Vec3) -> Option<(f64, f64)> {
    let (e, d) = (eye.as_dvec3(), (p - eye).as_dvec3());
    let (t0, t1) = match *shape {
        FogShape::Box { centre, half_extent } => {
            let (lo, hi) = (
                (centre - half_extent).as_dvec3(),
                (centre + half_extent).as_dvec3(),
            );
            let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
            for axis in 0..3 {
                if d[axis].abs() < 1e-12 {
                    // Parallel to this pair of faces: inside the slab or never.
                    if e[axis] < lo[axis] || e[axis] > hi[axis] {
                        return None;
                    }
                } else {
                    let a = (lo[axis] - e[axis]) / d[axis];
                    let b = (hi[axis] - e[axis]) / d[axis];
                    t0 = t0.max(a.min(b));
                    t1 = t1.min(a.max(b));
                }
            }
            (t0, t1)
        }
        FogShape::Ellipsoid { centre, radii } => {
            let r = radii.as_dvec3();
            let o = (e - centre.as_dvec3()) / r;
            let v = d / r;
            let a = v.dot(v);
            if a == 0.0 {
                return (o.dot(o) <= 1.0).then_some((0.0, 1.0));
            }
            let b = o.dot(v);
            let c = o.dot(o) - 1.0;
            let disc = b * b - a * c;
            if disc <= 0.0 {
                return None;
            }
            let root = disc.sqrt();
            ((-b - root) / a, (-b + root) / a)
        }
    };
    let (t0, t1) = (t0.max(0.0), t1.min(1.0));
    (t1 > t0).then_some((t0, t1))
}

/// A uniform volume's optical depth from `eye` to `p`: density times the length inside.
pub fn volume_optical_depth(shape: &FogShape, density: f32, eye: Vec3, p: Vec3) -> f64 {
    segment_inside(shape, eye, p).map_or(0.0, |(t0, t1)| {
        f64::from(density) * (t1 - t0) * (p - eye).as_dvec3().length()
    })
}

/// The distance the classic modes measure from `eye` to `p`, with `view_depth` the depth of
/// `p` along the view axis.
pub fn fog_distance(kind: FogDistance, eye: Vec3, p: Vec3, view_depth: f32) -> f32 {
    match kind {
        FogDistance::Radial => (p - eye).length(),
        FogDistance::ViewDepth => view_depth,
    }
}

/// The fog factor at `p` seen from `eye` at `time`: the classic factor (clamped) times the
/// transmittance of the layer and every volume, clamped to [0, 1].
pub fn fog_factor(fog: &Fog, time: f32, eye: Vec3, p: Vec3, view_depth: f32) -> f32 {
    let classic = classic_factor(fog.mode, fog_distance(fog.distance, eye, p, view_depth));
    let mut tau = fog
        .height
        .as_ref()
        .map_or(0.0, |h| height_optical_depth(h, eye, p));
    for volume in &fog.volumes {
        tau += volume_optical_depth(&volume.shape_at(time), volume.density, eye, p);
    }
    (f64::from(classic) * (-tau).exp()).clamp(0.0, 1.0) as f32
}

/// `f·colour + (1 − f)·fog colour`.
pub fn apply_fog(fog: &Fog, factor: f32, colour: Vec3) -> Vec3 {
    colour * factor + fog.colour * (1.0 - factor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// Whether `x` lies in `shape`.
    fn contains(shape: &FogShape, x: DVec3) -> bool {
        match *shape {
            FogShape::Box { centre, half_extent } => {
                ((x - centre.as_dvec3()).abs() - half_extent.as_dvec3()).max_element() <= 0.0
            }
            FogShape::Ellipsoid { centre, radii } => {
                ((x - centre.as_dvec3()) / radii.as_dvec3()).length_squared() <= 1.0
            }
        }
    }

    /// Midpoint-rule ray march of a density field from `eye` to `p`.
    fn march(density: impl Fn(DVec3) -> f64, eye: Vec3, p: Vec3, steps: usize) -> f64 {
        let (e, p) = (eye.as_dvec3(), p.as_dvec3());
        let ds = (p - e).length() / steps as f64;
        (0..steps)
            .map(|i| density(e + (p - e) * ((i as f64 + 0.5) / steps as f64)) * ds)
            .sum()
    }

    fn layer_density(layer: &HeightFog) -> impl Fn(DVec3) -> f64 + '_ {
        move |x: DVec3| {
            if layer.top.is_some_and(|t| x.y > f64::from(t)) {
                0.0
            } else {
                f64::from(layer.density) * (-f64::from(layer.falloff) * (x.y - f64::from(layer.base))).exp()
            }
        }
    }

    fn relative_error(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-12)
    }

    const STEPS: usize = 200_000;

    #[test]
    fn height_fog_matches_ray_marching() {
        let layers = [
            HeightFog {
                density: 0.4,
                falloff: 0.8,
                base: 0.0,
                top: None,
            },
            HeightFog {
                density: 0.4,
                falloff: 0.8,
                base: 0.5,
                top: Some(3.0),
            },
            HeightFog {
                density: 0.2,
                falloff: 0.0,
                base: 0.0,
                top: Some(2.0),
            },
        ];
        let rays = [
            (
                "camera above the layer, looking down",
                Vec3::new(0.0, 6.0, 8.0),
                Vec3::new(1.0, 0.0, -5.0),
            ),
            (
                "camera inside the layer",
                Vec3::new(0.0, 1.0, 4.0),
                Vec3::new(-2.0, 0.2, -20.0),
            ),
            (
                "looking up out of it",
                Vec3::new(0.0, 0.5, 0.0),
                Vec3::new(3.0, 7.0, -4.0),
            ),
            (
                "grazing, 1e-6 of slope",
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0 + 3e-5, -30.0),
            ),
            (
                "exactly level",
                Vec3::new(-5.0, 1.5, 0.0),
                Vec3::new(25.0, 1.5, 0.0),
            ),
            (
                "crossing the top from above",
                Vec3::new(0.0, 5.0, 0.0),
                Vec3::new(0.0, 1.0, -10.0),
            ),
        ];
        for layer in &layers {
            for (what, eye, p) in rays {
                let analytic = height_optical_depth(layer, eye, p);
                let marched = march(layer_density(layer), eye, p, STEPS);
                let err = relative_error(analytic, marched);
                assert!(
                    err < 1e-3,
                    "{what}, {layer:?}: analytic {analytic}, marched {marched}, error {err}"
                );
            }
        }
        // Entirely above a topped layer: no fog at all.
        let above = height_optical_depth(&layers[1], Vec3::new(0.0, 5.0, 0.0), Vec3::new(3.0, 4.0, -9.0));
        assert_eq!(above, 0.0);
    }

    #[test]
    fn volumes_match_ray_marching() {
        let shapes = [
            FogShape::between(Vec3::new(-1.0, 0.0, -6.0), Vec3::new(2.0, 1.5, -3.0)),
            FogShape::sphere(Vec3::new(0.5, 1.0, -4.0), 1.2),
            FogShape::Ellipsoid {
                centre: Vec3::new(0.0, 0.5, -5.0),
                radii: Vec3::new(2.0, 0.5, 1.0),
            },
        ];
        let rays = [
            ("through", Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.3, 0.7, -12.0)),
            (
                "ending inside",
                Vec3::new(0.0, 1.0, 2.0),
                Vec3::new(0.4, 0.8, -4.2),
            ),
            (
                "camera inside",
                Vec3::new(0.5, 0.9, -4.5),
                Vec3::new(-3.0, 0.2, -15.0),
            ),
            (
                "grazing along a face",
                Vec3::new(-3.0, 1.5 - 1e-4, -4.0),
                Vec3::new(5.0, 1.5 - 1e-4, -4.5),
            ),
        ];
        for shape in &shapes {
            let inside = |x: DVec3| if contains(shape, x) { 0.7 } else { 0.0 };
            for (what, eye, p) in rays {
                let analytic = volume_optical_depth(shape, 0.7, eye, p);
                let marched = march(inside, eye, p, STEPS);
                if marched == 0.0 {
                    assert_eq!(analytic, 0.0, "{what}, {shape:?}");
                    continue;
                }
                let err = relative_error(analytic, marched);
                assert!(
                    err < 1e-3,
                    "{what}, {shape:?}: analytic {analytic}, marched {marched}, error {err}"
                );
            }
        }
        // Rays that miss.
        let missing = [
            (Vec3::new(0.0, 5.0, 0.0), Vec3::new(0.0, 5.0, -20.0)),
            (Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.0, 1.0, 0.5)),
        ];
        for shape in &shapes {
            for (eye, p) in missing {
                assert_eq!(volume_optical_depth(shape, 0.7, eye, p), 0.0, "{shape:?}");
            }
        }
    }

    #[test]
    fn classic_factors_and_their_clamp() {
        let linear = FogMode::Linear {
            start: 2.0,
            end: 10.0,
        };
        assert_eq!(classic_factor(linear, 1.0), 1.0, "before start: clamped to 1");
        assert_eq!(classic_factor(linear, 6.0), 0.5);
        assert_eq!(classic_factor(linear, 12.0), 0.0, "past end: clamped to 0");
        let exp = classic_factor(FogMode::Exp { density: 0.1 }, 5.0);
        assert!((exp - (-0.5f32).exp()).abs() < 1e-7);
        let exp2 = classic_factor(FogMode::Exp2 { density: 0.1 }, 5.0);
        assert!((exp2 - (-0.25f32).exp()).abs() < 1e-7);
        assert_eq!(classic_factor(FogMode::None, 1e6), 1.0);
    }

    #[test]
    fn the_distances_and_the_blend() {
        let (eye, p) = (Vec3::ZERO, Vec3::new(3.0, 0.0, -4.0));
        assert_eq!(fog_distance(FogDistance::Radial, eye, p, 4.0), 5.0);
        assert_eq!(fog_distance(FogDistance::ViewDepth, eye, p, 4.0), 4.0);
        let fog = Fog {
            colour: Vec3::new(1.0, 0.5, 0.0),
            ..Fog::none()
        };
        assert_eq!(apply_fog(&fog, 0.25, Vec3::ZERO), Vec3::new(0.75, 0.375, 0.0));
        assert_eq!(fog_factor(&fog, 0.0, eye, p, 4.0), 1.0, "no fog: factor 1");
    }
}
