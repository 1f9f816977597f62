//! The kinds of light a frame's mesh pipelines compile the code of.

use super::mesh_pipelines::names_joined;
use crate::scene::{Light, LightKind, SpotFalloff};

/// Which kinds of light a mesh pipeline's lighting code handles: specialization constants 13
/// to 17 of `glsl/include/lighting.glsl`, in field order. Lights are frame data, so like fog
/// the kinds are the frame's: a frame whose lights have a kind no pipeline was made for makes
/// its own (`SceneRenderer::prepare`). A kind left out compiles none of its code; one kept in
/// is still chosen by each light's own kind, so a pipeline with more kinds lights exactly as
/// one with fewer. [`ALL`](Self::ALL) is the generic pipeline.
///
/// Why: CPU drivers (lavapipe) run both sides of a uniform branch under a mask, so every
/// light would pay for the ambient, directional, point, spot and cone code: a point light's
/// cost fell by a third without the others (the lights bench, 256 point lights at 1080p).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LightKinds {
    /// Ambient lights (`AMBIENT_LIGHTS`).
    pub ambient: bool,
    /// Directional lights (`DIRECTIONAL_LIGHTS`).
    pub directional: bool,
    /// Point lights (`POINT_LIGHTS`).
    pub point: bool,
    /// Spot lights with the chapter's exponent falloff (`SPOT_EXPONENT_LIGHTS`).
    pub spot_exponent: bool,
    /// Spot lights with glTF's cone falloff (`SPOT_CONE_LIGHTS`).
    pub spot_cone: bool,
}

impl LightKinds {
    /// Every kind: the generic pipeline.
    pub const ALL: Self = Self {
        ambient: true,
        directional: true,
        point: true,
        spot_exponent: true,
        spot_cone: true,
    };

    /// No kind: a frame without lights.
    pub const NONE: Self = Self {
        ambient: false,
        directional: false,
        point: false,
        spot_exponent: false,
        spot_cone: false,
    };

    /// The kinds `lights` have, as the light buffer encodes them
    /// ([`GpuLight`](super::GpuLight)).
    pub fn of(lights: &[Light]) -> Self {
        lights.iter().fold(Self::NONE, |kinds, light| match light.kind {
            LightKind::Ambient => Self {
                ambient: true,
                ..kinds
            },
            LightKind::Directional { .. } => Self {
                directional: true,
                ..kinds
            },
            LightKind::Point { .. } => Self { point: true, ..kinds },
            LightKind::Spot {
                falloff: SpotFalloff::Exponent(_),
                ..
            } => Self {
                spot_exponent: true,
                ..kinds
            },
            LightKind::Spot {
                falloff: SpotFalloff::Cone { .. },
                ..
            } => Self {
                spot_cone: true,
                ..kinds
            },
        })
    }

    /// The kinds as `(constant_id, value)` pairs.
    pub fn constants(self) -> [(u32, u32); 5] {
        [
            (13, u32::from(self.ambient)),
            (14, u32::from(self.directional)),
            (15, u32::from(self.point)),
            (16, u32::from(self.spot_exponent)),
            (17, u32::from(self.spot_cone)),
        ]
    }

    /// The kinds it has, for pipeline names ("no lights" without any).
    pub(crate) fn describe(self) -> String {
        let names = [
            (self.ambient, "ambient"),
            (self.directional, "directional"),
            (self.point, "point"),
            (self.spot_exponent, "spot"),
            (self.spot_cone, "cone"),
        ];
        names_joined(&names).map_or_else(|| "no lights".into(), |kinds| format!("{kinds} lights"))
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::render::GpuLight;
    use crate::scene::Attenuation;

    /// The kind code the light buffer holds for `light` (`position_kind.w`, a float).
    fn buffer_kind(light: &Light) -> u32 {
        let bytes = GpuLight::bytes(light);
        f32::from_ne_bytes(bytes[12..16].try_into().expect("four bytes")) as u32
    }

    fn light(kind: LightKind) -> Light {
        Light {
            name: "test".into(),
            colour: Vec3::ONE,
            kind,
            range: None,
        }
    }

    #[test]
    fn each_kind_sets_the_constant_of_the_code_the_buffer_selects() {
        let at = Vec3::new(1.0, 2.0, 3.0);
        let attenuation = Attenuation::NONE;
        let lights = [
            light(LightKind::Ambient),
            light(LightKind::Directional { direction: Vec3::Y }),
            light(LightKind::Point {
                position: at,
                attenuation,
            }),
            light(LightKind::Spot {
                position: at,
                direction: Vec3::NEG_Y,
                falloff: SpotFalloff::Exponent(8.0),
                attenuation,
            }),
            light(LightKind::Spot {
                position: at,
                direction: Vec3::NEG_Y,
                falloff: SpotFalloff::Cone {
                    inner: 0.2,
                    outer: 0.4,
                },
                attenuation,
            }),
        ];
        for light in &lights {
            // lighting.glsl's LIGHT_* codes 0-4 are constants 13-17, in order.
            let wanted = 13 + buffer_kind(light);
            let on: Vec<u32> = LightKinds::of(std::slice::from_ref(light))
                .constants()
                .iter()
                .filter(|&&(_, value)| value == 1)
                .map(|&(id, _)| id)
                .collect();
            assert_eq!(on, [wanted], "{:?}", light.kind);
        }
        assert_eq!(LightKinds::of(&lights), LightKinds::ALL);
        assert_eq!(LightKinds::of(&[]), LightKinds::NONE);
        assert_eq!(LightKinds::NONE.describe(), "no lights");
        assert_eq!(
            LightKinds::of(&lights[1..3]).describe(),
            "directional, point lights"
        );
    }
}
