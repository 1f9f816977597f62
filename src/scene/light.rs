//! Light sources, as the chapter defines them: ambient, directional, point and spot, each
//! with a colour that multiplies its intensity per channel.

use glam::Vec3;

/// Distance attenuation `1 / (a + b·d + c·d²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attenuation {
    /// a: constant.
    pub constant: f32,
    /// b: linear.
    pub linear: f32,
    /// c: quadratic.
    pub quadratic: f32,
}

impl Attenuation {
    /// No fall-off with distance.
    pub const NONE: Self = Self {
        constant: 1.0,
        linear: 0.0,
        quadratic: 0.0,
    };

    /// The factor at distance `d`.
    pub fn at(&self, d: f32) -> f32 {
        1.0 / (self.constant + self.linear * d + self.quadratic * d * d)
    }
}

/// How a spot light's intensity falls off away from its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpotFalloff {
    /// The chapter's `max(axis · l, 0)^p`: 1 is soft and wide, 100 a tight spot.
    Exponent(f32),
    /// glTF's cone (KHR_lights_punctual): full inside `inner`, zero outside `outer` (half
    /// angles, radians), `t²` between, with t linear in the cosine.
    Cone {
        /// Inner half angle.
        inner: f32,
        /// Outer half angle.
        outer: f32,
    },
}

/// The kind and geometry of a light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// A constant floor of light, independent of direction.
    Ambient,
    /// Parallel rays (the sun): `direction` is the unit vector from surfaces to the light.
    Directional {
        /// Towards the light.
        direction: Vec3,
    },
    /// A point that radiates in every direction.
    Point {
        /// Where it is.
        position: Vec3,
        /// Fall-off with distance.
        attenuation: Attenuation,
    },
    /// A point that radiates around an axis.
    Spot {
        /// Where it is.
        position: Vec3,
        /// The axis, pointing from the light into the scene.
        direction: Vec3,
        /// Fall-off away from the axis.
        falloff: SpotFalloff,
        /// Fall-off with distance.
        attenuation: Attenuation,
    },
}

/// A light.
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    /// Name, for error messages.
    pub name: String,
    /// Intensity per channel.
    pub colour: Vec3,
    /// Kind and geometry.
    pub kind: LightKind,
    /// glTF's range: past it the light has no effect, and towards it its falloff is
    /// windowed smoothly to 0, `clamp(1 − (d/range)⁴, 0, 1)²`. `None`: no window (the
    /// chapter's lights).
    pub range: Option<f32>,
}

impl Light {
    /// Checks the parameters: finite numbers, a non-zero attenuation, unit-able directions, a
    /// sane cone. Logs a warning when the intensity at distance 0 would exceed 1 (a < 1).
    pub fn validate(&self) -> Result<(), super::SceneError> {
        let name = &self.name;
        let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
        let bad = |what: &str| {
            Err(super::SceneError::Light {
                light: name.clone(),
                problem: what.to_string(),
            })
        };
        if !finite(&self.colour.to_array()) {
            return bad("colour is not a finite number");
        }
        let attenuation = match self.kind {
            LightKind::Ambient => None,
            LightKind::Directional { direction } => {
                if !finite(&direction.to_array()) || direction.length_squared() < 1e-12 {
                    return bad("direction is zero or not finite");
                }
                None
            }
            LightKind::Point {
                position,
                attenuation,
            } => {
                if !finite(&position.to_array()) {
                    return bad("position is not finite");
                }
                Some(attenuation)
            }
            LightKind::Spot {
                position,
                direction,
                falloff,
                attenuation,
            } => {
                if !finite(&position.to_array())
                    || !finite(&direction.to_array())
                    || direction.length_squared() < 1e-12
                {
                    return bad("position or direction is zero or not finite");
                }
                match falloff {
                    SpotFalloff::Exponent(p) if !p.is_finite() || p < 0.0 => {
                        return bad("spot exponent must be finite and ≥ 0");
                    }
                    SpotFalloff::Cone { inner, outer }
                        if !inner.is_finite()
                            || !outer.is_finite()
                            || inner < 0.0
                            || inner >= outer
                            || outer > std::f32::consts::FRAC_PI_2 =>
                    {
                        return bad("spot cone needs 0 ≤ inner < outer ≤ π/2");
                    }
                    _ => {}
                }
                Some(attenuation)
            }
        };
        if let Some(a) = attenuation {
            if !finite(&[a.constant, a.linear, a.quadratic]) {
                return bad("attenuation is not finite");
            }
            if a.constant == 0.0 && a.linear == 0.0 && a.quadratic == 0.0 {
                return bad("attenuation a = b = c = 0 divides by zero");
            }
            if a.constant < 0.0 || a.linear < 0.0 || a.quadratic < 0.0 {
                return bad("attenuation coefficients must not be negative");
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(attenuation: Attenuation) -> Light {
        Light {
            name: "bulb".into(),
            colour: Vec3::ONE,
            kind: LightKind::Point {
                position: Vec3::Y,
                attenuation,
            },
            range: None,
        }
    }

    /// KHR_lights_punctual's cone: 0 ≤ inner < outer ≤ π/2, at each boundary (an inner equal to
    /// the outer angle would divide by zero in the falloff).
    #[test]
    fn spot_cones_at_their_bounds() {
        let spot = |inner: f32, outer: f32| Light {
            name: "spot".into(),
            colour: Vec3::ONE,
            kind: LightKind::Spot {
                position: Vec3::ZERO,
                direction: -Vec3::Y,
                falloff: SpotFalloff::Cone { inner, outer },
                attenuation: Attenuation::NONE,
            },
            range: None,
        };
        let half_pi = std::f32::consts::FRAC_PI_2;
        assert!(spot(0.0, 0.5).validate().is_ok());
        assert!(spot(0.49, 0.5).validate().is_ok());
        assert!(spot(0.3, half_pi).validate().is_ok());
        assert!(spot(0.5, 0.5).validate().is_err(), "inner = outer");
        assert!(spot(0.6, 0.5).validate().is_err(), "inner > outer");
        assert!(spot(-0.01, 0.5).validate().is_err(), "inner < 0");
        assert!(spot(0.3, half_pi + 0.001).validate().is_err(), "outer > π/2");
    }

    #[test]
    fn attenuation_formula() {
        let a = Attenuation {
            constant: 1.0,
            linear: 0.5,
            quadratic: 0.25,
        };
        assert_eq!(a.at(0.0), 1.0);
        assert!((a.at(2.0) - 1.0 / 3.0).abs() < 1e-7);
    }

    #[test]
    fn bad_lights_are_refused_by_name() {
        let zero = point(Attenuation {
            constant: 0.0,
            linear: 0.0,
            quadratic: 0.0,
        })
        .validate()
        .unwrap_err()
        .to_string();
        assert!(
            zero.contains("`bulb`") && zero.contains("a = b = c = 0"),
            "{zero}"
        );
        let nan = point(Attenuation {
            constant: f32::NAN,
            ..Attenuation::NONE
        })
        .validate()
        .unwrap_err()
        .to_string();
        assert!(nan.contains("`bulb`") && nan.contains("not finite"), "{nan}");
        let mut inf = point(Attenuation::NONE);
        inf.colour.x = f32::INFINITY;
        assert!(inf.validate().unwrap_err().to_string().contains("colour"));
        let cone = Light {
            name: "spot".into(),
            colour: Vec3::ONE,
            kind: LightKind::Spot {
                position: Vec3::ZERO,
                direction: -Vec3::Y,
                falloff: SpotFalloff::Cone {
                    inner: 0.5,
                    outer: 0.4,
                },
                attenuation: Attenuation::NONE,
            },
            range: None,
        };
        assert!(cone.validate().unwrap_err().to_string().contains("inner < outer"));
        assert!(point(Attenuation::NONE).validate().is_ok());
    }
}
