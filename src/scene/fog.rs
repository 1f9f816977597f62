//! Fog: the chapter's classic modes over distance, a ground layer whose density falls with
//! height, and fog volumes (boxes and ellipsoids, which may drift with time), all in one
//! colour. The fog factor f (1: clear, 0: only fog) is the classic mode's f, clamped to
//! [0, 1], times the transmittance `exp(−τ)` of the layer and the volumes, where τ is their
//! density integrated along the ray from the eye to the fragment; a fragment's colour
//! becomes `f·colour + (1−f)·fog colour`. Twins: [`crate::reference::fog`].

use glam::Vec3;

use super::SceneError;

/// The most fog volumes a scene may have (the fragment shader visits each one).
pub const MAX_FOG_VOLUMES: usize = 16;

/// What the classic modes take as a fragment's distance z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FogDistance {
    /// Distance from the eye: fog does not change as the camera turns, and a mirrored view
    /// (whose eye is the reflected eye) measures the whole path, eye to mirror to object.
    #[default]
    Radial,
    /// Depth along the view axis, as fixed-function OpenGL's eye-plane fog did: cheaper, but
    /// objects at the edge of the view gain fog as the camera turns away from them.
    ViewDepth,
}

/// The chapter's classic fog modes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FogMode {
    /// No distance fog.
    #[default]
    None,
    /// `f = (end − z)/(end − start)`: clear up to `start`, opaque from `end` (fog parameters,
    /// not the frustum's planes).
    Linear {
        /// Where fog begins.
        start: f32,
        /// Where fog is complete.
        end: f32,
    },
    /// `f = exp(−density·z)`.
    Exp {
        /// Per unit of distance, ≥ 0.
        density: f32,
    },
    /// `f = exp(−(density·z)²)`.
    Exp2 {
        /// Per unit of distance, ≥ 0.
        density: f32,
    },
}

/// Ground fog: density `density·exp(−falloff·(h − base))` at height h, hugging the ground,
/// up to an optional top above which there is none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeightFog {
    /// Density at the base height, ≥ 0.
    pub density: f32,
    /// How fast density falls with height (per unit), ≥ 0; 0 is a uniform layer.
    pub falloff: f32,
    /// The height where density is `density`.
    pub base: f32,
    /// No fog above this height; `None`: the layer thins out forever.
    pub top: Option<f32>,
}

/// The shape of a fog volume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FogShape {
    /// An axis-aligned box.
    Box {
        /// Its centre.
        centre: Vec3,
        /// Half its size along each axis (all > 0).
        half_extent: Vec3,
    },
    /// An axis-aligned ellipsoid (a sphere when the radii are equal).
    Ellipsoid {
        /// Its centre.
        centre: Vec3,
        /// Its radius along each axis (all > 0).
        radii: Vec3,
    },
}

impl FogShape {
    /// A sphere.
    pub fn sphere(centre: Vec3, radius: f32) -> Self {
        Self::Ellipsoid {
            centre,
            radii: Vec3::splat(radius),
        }
    }

    /// A box between two corners.
    pub fn between(min: Vec3, max: Vec3) -> Self {
        Self::Box {
            centre: (min + max) / 2.0,
            half_extent: (max - min) / 2.0,
        }
    }

    /// The centre.
    pub fn centre(&self) -> Vec3 {
        match *self {
            Self::Box { centre, .. } | Self::Ellipsoid { centre, .. } => centre,
        }
    }

    /// Half-extent or radii.
    pub fn size(&self) -> Vec3 {
        match *self {
            Self::Box { half_extent, .. } => half_extent,
            Self::Ellipsoid { radii, .. } => radii,
        }
    }

    /// The same shape moved to `centre` and scaled by `scale` about it.
    fn placed(&self, centre: Vec3, scale: f32) -> Self {
        match *self {
            Self::Box { half_extent, .. } => Self::Box {
                centre,
                half_extent: half_extent * scale,
            },
            Self::Ellipsoid { radii, .. } => Self::Ellipsoid {
                centre,
                radii: radii * scale,
            },
        }
    }
}

/// How a fog volume drifts: its centre moves by `amplitude · sin(angular_frequency·t +
/// phase)` per axis, and its size scales by `1 + size_amplitude · cos(size_frequency·t)`,
/// with t the frame's time in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FogDrift {
    /// How far the centre swings along each axis.
    pub amplitude: Vec3,
    /// Radians per second, per axis.
    pub angular_frequency: Vec3,
    /// Radians, per axis.
    pub phase: Vec3,
    /// How much the size breathes, as a fraction in [0, 1).
    pub size_amplitude: f32,
    /// Radians per second.
    pub size_frequency: f32,
}

/// A region of uniform fog.
#[derive(Debug, Clone, PartialEq)]
pub struct FogVolume {
    /// Name, for error messages.
    pub name: String,
    /// Where it is (at time 0, when it drifts).
    pub shape: FogShape,
    /// Optical depth per unit of path inside it, ≥ 0.
    pub density: f32,
    /// How it moves with time; `None`: it stays.
    pub drift: Option<FogDrift>,
}

impl FogVolume {
    /// Its shape at time `time` (seconds).
    pub fn shape_at(&self, time: f32) -> FogShape {
        match &self.drift {
            None => self.shape,
            Some(d) => {
                let angle = d.angular_frequency * time + d.phase;
                let offset = d.amplitude * Vec3::new(angle.x.sin(), angle.y.sin(), angle.z.sin());
                let scale = 1.0 + d.size_amplitude * (d.size_frequency * time).cos();
                self.shape.placed(self.shape.centre() + offset, scale)
            }
        }
    }
}

/// A scene's fog.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fog {
    /// Linear RGB the fog tends to.
    pub colour: Vec3,
    /// Distance fog.
    pub mode: FogMode,
    /// What the distance fog measures.
    pub distance: FogDistance,
    /// Ground fog.
    pub height: Option<HeightFog>,
    /// Fog volumes (at most [`MAX_FOG_VOLUMES`]); their optical depths add up.
    pub volumes: Vec<FogVolume>,
}

impl Fog {
    /// No fog.
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether it fogs anything.
    pub fn is_none(&self) -> bool {
        self.mode == FogMode::None && self.height.is_none() && self.volumes.is_empty()
    }

    /// Checks every parameter: finite, densities ≥ 0, start < end, sizes > 0.
    pub fn validate(&self) -> Result<(), SceneError> {
        let bad = |parameter: &str, problem: String| {
            Err(SceneError::Fog {
                parameter: parameter.to_string(),
                problem,
            })
        };
        if !self.colour.is_finite() {
            return bad("colour", format!("{} is not finite", self.colour));
        }
        let density = |parameter: &str, value: f32| {
            if !value.is_finite() {
                bad(parameter, format!("{value} is not finite"))
            } else if value < 0.0 {
                bad(parameter, format!("{value} is negative; densities are ≥ 0"))
            } else {
                Ok(())
            }
        };
        match self.mode {
            FogMode::None => {}
            FogMode::Linear { start, end } => {
                if !start.is_finite() || !end.is_finite() {
                    return bad("linear start/end", format!("{start}..{end} is not finite"));
                }
                if start >= end {
                    return bad(
                        "linear start/end",
                        format!("start {start} is not before end {end}: fog needs start < end"),
                    );
                }
            }
            FogMode::Exp { density: d } => density("exp density", d)?,
            FogMode::Exp2 { density: d } => density("exp2 density", d)?,
        }
        if let Some(h) = &self.height {
            density("height density", h.density)?;
            if !h.falloff.is_finite() || h.falloff < 0.0 {
                return bad("height falloff", format!("{} must be finite and ≥ 0", h.falloff));
            }
            if !h.base.is_finite() {
                return bad("height base", format!("{} is not finite", h.base));
            }
            if let Some(top) = h.top.filter(|t| !t.is_finite()) {
                return bad("height top", format!("{top} is not finite"));
            }
        }
        if self.volumes.len() > MAX_FOG_VOLUMES {
            return bad(
                "volumes",
                format!("{} volumes; at most {MAX_FOG_VOLUMES}", self.volumes.len()),
            );
        }
        for volume in &self.volumes {
            let name = format!("volume `{}`", volume.name);
            density(&format!("{name} density"), volume.density)?;
            let (centre, size) = (volume.shape.centre(), volume.shape.size());
            if !centre.is_finite() || !size.is_finite() {
                return bad(&name, "its centre or size is not finite".into());
            }
            if size.min_element() <= 0.0 {
                return bad(&name, format!("size {size} is zero or negative on some axis"));
            }
            if let Some(d) = &volume.drift {
                let finite = d.amplitude.is_finite()
                    && d.angular_frequency.is_finite()
                    && d.phase.is_finite()
                    && d.size_frequency.is_finite();
                if !finite || !(0.0..1.0).contains(&d.size_amplitude) {
                    return bad(
                        &format!("{name} drift"),
                        "needs finite numbers and a size amplitude in [0, 1)".into(),
                    );
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fog() -> Fog {
        Fog {
            colour: Vec3::splat(0.5),
            mode: FogMode::Linear {
                start: 1.0,
                end: 10.0,
            },
            distance: FogDistance::Radial,
            height: Some(HeightFog {
                density: 0.3,
                falloff: 1.0,
                base: 0.0,
                top: Some(2.0),
            }),
            volumes: vec![FogVolume {
                name: "blob".into(),
                shape: FogShape::sphere(Vec3::ZERO, 1.0),
                density: 0.5,
                drift: Some(FogDrift {
                    amplitude: Vec3::new(1.0, 0.0, 0.5),
                    angular_frequency: Vec3::new(1.0, 0.0, 2.0),
                    phase: Vec3::ZERO,
                    size_amplitude: 0.25,
                    size_frequency: 1.0,
                }),
            }],
        }
    }

    fn problem(fog: &Fog) -> String {
        fog.validate().expect_err("must be refused").to_string()
    }

    #[test]
    fn bad_parameters_are_named() {
        assert!(fog().validate().is_ok());
        let mut f = fog();
        f.mode = FogMode::Exp { density: -1.0 };
        assert!(problem(&f).contains("exp density") && problem(&f).contains("negative"));
        let mut f = fog();
        f.mode = FogMode::Linear { start: 5.0, end: 5.0 };
        assert!(problem(&f).contains("start") && problem(&f).contains("end"));
        let mut f = fog();
        f.mode = FogMode::Exp2 { density: f32::NAN };
        assert!(problem(&f).contains("exp2 density") && problem(&f).contains("not finite"));
        let mut f = fog();
        f.height.as_mut().unwrap().falloff = f32::INFINITY;
        assert!(problem(&f).contains("height falloff"));
        let mut f = fog();
        f.volumes[0].shape = FogShape::Box {
            centre: Vec3::ZERO,
            half_extent: Vec3::new(1.0, 0.0, 1.0),
        };
        assert!(problem(&f).contains("volume `blob`") && problem(&f).contains("zero or negative"));
        let mut f = fog();
        f.volumes[0].density = -0.1;
        assert!(problem(&f).contains("volume `blob` density"));
        let mut f = fog();
        f.colour = Vec3::new(0.0, f32::NAN, 0.0);
        assert!(problem(&f).contains("colour"));
    }

    #[test]
    fn a_drifting_volume_follows_sin_and_cos_of_time() {
        let v = &fog().volumes[0];
        assert_eq!(v.shape_at(0.0), FogShape::sphere(Vec3::ZERO, 1.25));
        let t = 0.7_f32;
        let FogShape::Ellipsoid { centre, radii } = v.shape_at(t) else {
            panic!("stays an ellipsoid")
        };
        assert!((centre - Vec3::new(t.sin(), 0.0, 0.5 * (2.0 * t).sin())).length() < 1e-6);
        assert!((radii.x - (1.0 + 0.25 * t.cos())).abs() < 1e-6);
        assert_ne!(v.shape_at(0.0), v.shape_at(1.0));
    }
}
