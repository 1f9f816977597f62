//! Lighting formulas, twins of `glsl/include/lighting.glsl`.

use glam::Vec3;

use crate::scene::{Light, LightKind, SpotFalloff};

/// The chapter's spot factor `max(axis · l, 0)^p`, `l` the unit vector from the light to the
/// point; 0 behind the spot (axis · l ≤ 0) whatever p, so p = 0 lights the front half-space
/// only (Rust's `0.0.powf(0.0)` is 1, GLSL's `pow(0, 0)` undefined: neither is used there).
pub fn spot_exponent(axis: Vec3, light_to_point: Vec3, p: f32) -> f32 {
    let c = axis.dot(light_to_point);
    if c > 0.0 { c.powf(p) } else { 0.0 }
}

/// A highlight term `s^m`, and 0 where s ≤ 0 (facing away from the reflection) whatever m.
pub fn highlight(s: f32, m: f32) -> f32 {
    if s > 0.0 { s.powf(m) } else { 0.0 }
}

/// glTF's cone: `t = clamp((cos − cos_outer) / (cos_inner − cos_outer), 0, 1)`, then `t²`.
pub fn spot_cone(axis: Vec3, light_to_point: Vec3, cos_inner: f32, cos_outer: f32) -> f32 {
    let t = ((axis.dot(light_to_point) - cos_outer) / (cos_inner - cos_outer)).clamp(0.0, 1.0);
    t * t
}

/// Light reaching a surface point, split as the shader splits it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceLight {
    /// Σ ambient + Σ colour·intensity·max(N·L, 0): multiplies the albedo.
    pub diffuse: Vec3,
    /// Σ colour·intensity·max(R·V, 0)^m (or (N·H)^m): multiplies the specular colour.
    pub specular: Vec3,
}

/// The light `lights` bring to point `p` with unit normal `n`, seen from `eye`: Lambert
/// diffuse, and specular from the reflection vector of the light about n (Blinn's half
/// vector with `blinn`) with exponent `m`. Lights behind the surface bring nothing.
pub fn light_surface(lights: &[Light], p: Vec3, n: Vec3, eye: Vec3, m: f32, blinn: bool) -> SurfaceLight {
    let v = (eye - p).normalize();
    let mut out = SurfaceLight::default();
    for light in lights {
        let Some((l, c)) = light_arriving(light, p) else {
            out.diffuse += light.colour;
            continue;
        };
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 {
            continue;
        }
        out.diffuse += c * n_dot_l;
        let s = if blinn {
            n.dot((l + v).normalize())
        } else {
            reflect(-l, n).dot(v)
        };
        out.specular += c * highlight(s, m);
    }
    out
}

/// glTF's range window `clamp(1 − (d/range)⁴, 0, 1)²`; 1 without a range.
pub fn range_window(d: f32, range: Option<f32>) -> f32 {
    match range {
        Some(r) if r > 0.0 => {
            let x = d / r;
            (1.0 - x.powi(4)).clamp(0.0, 1.0).powi(2)
        }
        _ => 1.0,
    }
}

/// What `light` brings to point `p`: the unit direction towards it and its colour times the
/// attenuation, spot and range falloffs; `None` for an ambient light (no direction).
pub fn light_arriving(light: &Light, p: Vec3) -> Option<(Vec3, Vec3)> {
    let (l, intensity) = match light.kind {
        LightKind::Ambient => return None,
        LightKind::Directional { direction } => (direction.normalize(), 1.0),
        LightKind::Point {
            position,
            attenuation,
        } => {
            let to_light = position - p;
            let d = to_light.length();
            (to_light / d, attenuation.at(d) * range_window(d, light.range))
        }
        LightKind::Spot {
            position,
            direction,
            falloff,
            attenuation,
        } => {
            let to_light = position - p;
            let d = to_light.length();
            let l = to_light / d;
            let axis = direction.normalize();
            let spot = match falloff {
                SpotFalloff::Exponent(e) => spot_exponent(axis, -l, e),
                SpotFalloff::Cone { inner, outer } => spot_cone(axis, -l, inner.cos(), outer.cos()),
            };
            (l, attenuation.at(d) * spot * range_window(d, light.range))
        }
    };
    Some((l, light.colour * intensity))
}

/// GLSL's `reflect`: `i − 2 (n·i) n`.
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * n.dot(i) * n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Attenuation;

    fn sun(direction: Vec3) -> Light {
        Light {
            name: "sun".into(),
            colour: Vec3::ONE,
            kind: LightKind::Directional { direction },
            range: None,
        }
    }

    #[test]
    fn lambert_follows_the_cosine_law_and_clamps_behind() {
        let eye = Vec3::new(0.0, 5.0, 0.0);
        let lit =
            |direction: Vec3| light_surface(&[sun(direction)], Vec3::ZERO, Vec3::Y, eye, 1.0, false).diffuse;
        assert!((lit(Vec3::Y) - Vec3::ONE).abs().max_element() < 1e-6, "head on");
        let sixty = lit(Vec3::new(3f32.sqrt() / 2.0, 0.5, 0.0));
        assert!(
            (sixty - Vec3::splat(0.5)).abs().max_element() < 1e-6,
            "cos 60° = 0.5"
        );
        assert_eq!(lit(-Vec3::Y), Vec3::ZERO, "from behind: nothing");
        assert_eq!(lit(Vec3::X), Vec3::ZERO, "grazing (N·L = 0): nothing");
        let ambient = Light {
            name: "sky".into(),
            colour: Vec3::splat(0.2),
            kind: LightKind::Ambient,
            range: None,
        };
        let with_sky = light_surface(&[ambient, sun(-Vec3::Y)], Vec3::ZERO, Vec3::Y, eye, 1.0, false);
        assert_eq!(
            with_sky.diffuse,
            Vec3::splat(0.2),
            "ambient alone reaches a surface facing away"
        );
        assert_eq!(with_sky.specular, Vec3::ZERO);
    }

    #[test]
    fn the_cone_is_full_inside_zero_outside_and_squared_between() {
        let (inner, outer) = (0.2f32.cos(), 0.4f32.cos());
        let at = |angle: f32| spot_cone(Vec3::X, Vec3::new(angle.cos(), angle.sin(), 0.0), inner, outer);
        assert_eq!(at(0.0), 1.0);
        assert_eq!(at(0.1), 1.0, "inside the inner cone: clamped to 1");
        assert_eq!(at(0.5), 0.0, "outside the outer cone: clamped to 0");
        let t = (0.3f32.cos() - outer) / (inner - outer);
        assert!((at(0.3) - t * t).abs() < 1e-6, "t² between");
    }

    #[test]
    fn point_light_attenuates_and_spots_cut_off() {
        let bulb = |kind| Light {
            name: "l".into(),
            colour: Vec3::ONE,
            kind,
            range: None,
        };
        let att = Attenuation {
            constant: 1.0,
            linear: 0.0,
            quadratic: 1.0,
        };
        let point = bulb(LightKind::Point {
            position: Vec3::new(0.0, 2.0, 0.0),
            attenuation: att,
        });
        let lit = light_surface(
            &[point],
            Vec3::ZERO,
            Vec3::Y,
            Vec3::new(0.0, 5.0, 0.0),
            1.0,
            false,
        );
        assert!(
            (lit.diffuse.x - 1.0 / 5.0).abs() < 1e-6,
            "1/(1 + 2²) head on: {}",
            lit.diffuse.x
        );
        let spot = |p| {
            bulb(LightKind::Spot {
                position: Vec3::new(0.0, 1.0, 0.0),
                direction: -Vec3::Y,
                falloff: SpotFalloff::Exponent(p),
                attenuation: Attenuation::NONE,
            })
        };
        // 45° off the axis: cos = 1/√2, so the factor is (1/√2)^p times N·L = 1/√2.
        let at = Vec3::new(1.0, 0.0, 0.0);
        for p in [1.0, 10.0, 100.0] {
            let d = light_surface(&[spot(p)], at, Vec3::Y, Vec3::Y * 3.0, 1.0, false)
                .diffuse
                .x;
            let expected = std::f32::consts::FRAC_1_SQRT_2.powf(p) * std::f32::consts::FRAC_1_SQRT_2;
            assert!((d - expected).abs() < 1e-6, "p = {p}: {d} vs {expected}");
        }
        // Behind the spot (above its position) nothing arrives.
        let behind = light_surface(
            &[spot(1.0)],
            Vec3::new(0.0, 2.0, 0.0),
            -Vec3::Y,
            Vec3::ZERO,
            1.0,
            false,
        );
        assert_eq!(behind.diffuse, Vec3::ZERO);
    }

    #[test]
    fn exponent_zero_is_one_in_front_and_zero_behind() {
        let axis = -Vec3::Y;
        assert_eq!(spot_exponent(axis, Vec3::new(0.6, -0.8, 0.0), 0.0), 1.0);
        assert_eq!(
            spot_exponent(axis, Vec3::new(1.0, 0.0, 0.0), 0.0),
            0.0,
            "on the edge"
        );
        assert_eq!(spot_exponent(axis, Vec3::Y, 0.0), 0.0, "behind");
        assert_eq!(spot_exponent(axis, Vec3::Y, 3.0), 0.0);
        assert!((spot_exponent(axis, Vec3::new(0.6, -0.8, 0.0), 2.0) - 0.64).abs() < 1e-6);
        assert_eq!(highlight(0.3, 0.0), 1.0);
        assert_eq!(highlight(0.0, 0.0), 0.0);
        assert_eq!(highlight(-0.5, 0.0), 0.0);
        assert!((highlight(0.5, 2.0) - 0.25).abs() < 1e-7);
    }

    #[test]
    fn the_highlight_peaks_on_the_mirror_direction() {
        let sun = Light {
            name: "s".into(),
            colour: Vec3::ONE,
            kind: LightKind::Directional {
                direction: Vec3::new(1.0, 1.0, 0.0).normalize(),
            },
            range: None,
        };
        let mirror_eye = Vec3::new(-10.0, 10.0, 0.0);
        let peak = light_surface(
            std::slice::from_ref(&sun),
            Vec3::ZERO,
            Vec3::Y,
            mirror_eye,
            50.0,
            false,
        )
        .specular
        .x;
        assert!((peak - 1.0).abs() < 1e-5);
        let off = light_surface(
            std::slice::from_ref(&sun),
            Vec3::ZERO,
            Vec3::Y,
            Vec3::new(-10.0, 5.0, 3.0),
            50.0,
            false,
        )
        .specular
        .x;
        assert!(off < 0.1);
        let blinn = light_surface(&[sun], Vec3::ZERO, Vec3::Y, mirror_eye, 50.0, true)
            .specular
            .x;
        assert!(
            (blinn - 1.0).abs() < 1e-5,
            "Blinn's half vector is the normal on the mirror direction"
        );
    }
}
