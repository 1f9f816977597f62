//! The show's lights, fog, mirrors and environment, from their tables to the scene's types;
//! each returns what is wrong as a message the caller places at the item.

use glam::{Vec3, Vec4};
use toml::Spanned;

use super::ShowError;
use super::build::Source;
use super::materials::TextureLoader;
use super::schema::*;
use lightshow::scene::{
    Attenuation, Environment, EnvironmentSource, Fog, FogDistance, FogDrift, FogMode, FogShape, FogVolume,
    HeightFog, Light, LightKind, Mirror, SphereMap, SpotFalloff, TextureRole, UpAxis,
};

pub(super) fn light(spec: &LightSpec) -> Result<Light, String> {
    let name = spec
        .name
        .clone()
        .unwrap_or_else(|| format!("{:?} light", spec.kind).to_lowercase());
    let need = |v: Option<[f32; 3]>, what: &str| {
        v.map(Vec3::from)
            .ok_or_else(|| format!("light `{name}`: a {:?} light needs `{what}`", spec.kind).to_lowercase())
    };
    let refuse = |given: bool, what: &str| {
        if given {
            Err(format!("light `{name}`: a {:?} light has no `{what}`", spec.kind).to_lowercase())
        } else {
            Ok(())
        }
    };
    let attenuation = spec
        .attenuation
        .map_or(Attenuation::NONE, |[a, b, c]| Attenuation {
            constant: a,
            linear: b,
            quadratic: c,
        });
    let kind = match spec.kind {
        LightType::Ambient => {
            refuse(spec.position.is_some(), "position")?;
            refuse(spec.direction.is_some(), "direction")?;
            refuse(spec.attenuation.is_some(), "attenuation")?;
            LightKind::Ambient
        }
        LightType::Directional => {
            refuse(spec.position.is_some(), "position")?;
            refuse(spec.attenuation.is_some(), "attenuation")?;
            LightKind::Directional {
                direction: need(spec.direction, "direction")?,
            }
        }
        LightType::Point => {
            refuse(spec.direction.is_some(), "direction")?;
            LightKind::Point {
                position: need(spec.position, "position")?,
                attenuation,
            }
        }
        LightType::Spot => LightKind::Spot {
            position: need(spec.position, "position")?,
            direction: need(spec.direction, "direction")?,
            falloff: match (spec.spot_exponent, spec.cone) {
                (Some(p), None) => SpotFalloff::Exponent(p),
                (None, Some([inner, outer])) => SpotFalloff::Cone {
                    inner: inner.to_radians(),
                    outer: outer.to_radians(),
                },
                _ => {
                    return Err(format!(
                        "light `{name}`: a spot light needs `spot_exponent` (the chapter's cos^p) or `cone` = [inner, outer] degrees, one of the two"
                    ));
                }
            },
            attenuation,
        },
    };
    if spec.kind != LightType::Spot {
        refuse(spec.spot_exponent.is_some(), "spot_exponent")?;
        refuse(spec.cone.is_some(), "cone")?;
    }
    // The chapter's lights are meant to stay within 1 (a ≥ 1); said once, when the show
    // loads, and only for the lights it writes (a glTF light falls off by 1/d² by design).
    if spec.attenuation.is_some() && attenuation.constant < 1.0 {
        log::warn!(
            "light `{name}`: attenuation a = {} < 1, so intensity exceeds 1 near the light",
            attenuation.constant
        );
    }
    let colour = spec.colour.map_or(Vec3::ONE, |c| Vec4::from(c.0).truncate());
    Ok(Light {
        name,
        colour: colour * spec.intensity.unwrap_or(1.0),
        kind,
        range: spec.range,
    })
}

pub(super) fn fog(spec: &FogSpec) -> Result<Fog, String> {
    let mode = match spec.mode.unwrap_or(FogModeSpec::None) {
        FogModeSpec::None => FogMode::None,
        FogModeSpec::Linear => match (spec.start, spec.end) {
            (Some(start), Some(end)) => FogMode::Linear { start, end },
            _ => return Err("linear fog needs `start` and `end`".into()),
        },
        FogModeSpec::Exp => FogMode::Exp {
            density: spec.density.ok_or("exp fog needs `density`")?,
        },
        FogModeSpec::Exp2 => FogMode::Exp2 {
            density: spec.density.ok_or("exp2 fog needs `density`")?,
        },
    };
    let volumes = spec
        .volume
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let name = v.name.clone().unwrap_or_else(|| format!("fog volume {i}"));
            let shape = match (v.min, v.max, v.centre, v.radii, v.radius) {
                (Some(min), Some(max), None, None, None) => FogShape::between(min.into(), max.into()),
                (None, None, Some(c), Some(r), None) => FogShape::Ellipsoid {
                    centre: c.into(),
                    radii: r.into(),
                },
                (None, None, Some(c), None, Some(r)) => FogShape::sphere(c.into(), r),
                _ => {
                    return Err(format!(
                        "`{name}`: a volume is a box (`min`, `max`), an ellipsoid (`centre`, `radii`) or a sphere (`centre`, `radius`)"
                    ));
                }
            };
            Ok(FogVolume {
                name,
                shape,
                density: v.density,
                drift: v.drift.as_ref().map(|d| FogDrift {
                    amplitude: d.amplitude.into(),
                    angular_frequency: d.angular_frequency.into(),
                    phase: d.phase.into(),
                    size_amplitude: d.size_amplitude,
                    size_frequency: d.size_frequency,
                }),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    if volumes.len() > lightshow::scene::MAX_FOG_VOLUMES {
        return Err(format!(
            "{} fog volumes, more than the {} a scene may have",
            volumes.len(),
            lightshow::scene::MAX_FOG_VOLUMES
        ));
    }
    Ok(Fog {
        colour: spec
            .colour
            .map_or(Vec3::splat(0.5), |c| Vec4::from(c.0).truncate()),
        mode,
        distance: match spec.distance.unwrap_or(FogDistanceSpec::Radial) {
            FogDistanceSpec::Radial => FogDistance::Radial,
            FogDistanceSpec::Depth => FogDistance::ViewDepth,
        },
        height: spec.height.as_ref().map(|h| HeightFog {
            density: h.density,
            falloff: h.falloff,
            base: h.base,
            top: h.top,
        }),
        volumes,
    })
}

pub(super) fn mirror(spec: &MirrorSpec, index: usize) -> Result<Mirror, String> {
    let name = spec.name.clone().unwrap_or_else(|| format!("mirror {index}"));
    let mut mirror = match (&spec.corners, spec.centre, spec.normal, spec.size) {
        (Some(corners), None, None, None) => Mirror {
            outline: corners.iter().map(|&c| Vec3::from(c)).collect(),
            ..Mirror::rectangle(&name, Vec3::ZERO, Vec3::X, Vec3::Y)
        },
        (None, Some(centre), Some(normal), Some([w, h])) => {
            let n = Vec3::from(normal).normalize_or_zero();
            if n == Vec3::ZERO {
                return Err(format!("mirror `{name}`: its normal is zero"));
            }
            let mut up = spec.up.map_or(Vec3::Y, Vec3::from);
            if up.cross(n).length() < 1e-4 {
                if spec.up.is_some() {
                    return Err(format!("mirror `{name}`: `up` is along the normal"));
                }
                up = Vec3::Z;
            }
            let right = up.cross(n).normalize();
            let up = n.cross(right);
            Mirror::rectangle(&name, centre.into(), right * (w / 2.0), up * (h / 2.0))
        }
        _ => {
            return Err(format!(
                "mirror `{name}`: give `centre`, `normal` and `size` = [width, height], or `corners`"
            ));
        }
    };
    if spec.up.is_some() && spec.corners.is_some() {
        return Err(format!("mirror `{name}`: `up` goes with `normal`, not `corners`"));
    }
    if let Some(t) = spec.tint {
        mirror.tint = Vec4::from(t.0).truncate();
    }
    if let Some(a) = spec.absorption {
        mirror.absorption = a;
    }
    Ok(mirror)
}

pub(super) fn environment(
    src: &Source<'_>,
    textures: &mut TextureLoader<'_>,
    spec: &Spanned<EnvironmentSpec>,
) -> Result<Environment, ShowError> {
    let span = spec.span();
    let spec = spec.get_ref();
    let source = match (&spec.faces, &spec.equirect, spec.capture) {
        (Some(faces), None, None) => {
            if faces.len() != 6 {
                return Err(src.at(
                    span,
                    format!(
                        "`faces` lists {}; a cube has 6 (+X, -X, +Y, -Y, +Z, -Z)",
                        faces.len()
                    ),
                ));
            }
            let mut f = [0; 6];
            for (slot, face) in f.iter_mut().zip(faces) {
                *slot = textures.load(
                    &TextureSpec::File(face.clone()),
                    TextureRole::Colour,
                    span.clone(),
                )?;
            }
            EnvironmentSource::Faces(f)
        }
        (None, Some(file), None) => EnvironmentSource::Equirect(textures.load(
            &TextureSpec::File(file.clone()),
            TextureRole::Colour,
            span.clone(),
        )?),
        (None, None, Some(centre)) => EnvironmentSource::Captured {
            centre: centre.into(),
            every_frame: spec.every_frame,
        },
        _ => {
            return Err(src.at(
                span,
                "an environment has `faces`, `equirect` or `capture`, one of the three",
            ));
        }
    };
    let size = spec.size.unwrap_or(128);
    if !size.is_power_of_two() || size > 4096 {
        return Err(src.at(
            span,
            format!("environment size {size}: a power of two up to 4096"),
        ));
    }
    Ok(Environment {
        source,
        size,
        sphere_map: spec.sphere_map.as_ref().map(|s| SphereMap {
            size: s.size,
            highlight: s.highlight_direction.map(|d| {
                (
                    Vec3::from(d),
                    s.highlight_colour
                        .map_or(Vec3::ONE, |c| Vec4::from(c.0).truncate()),
                    s.highlight_exponent.unwrap_or(50.0),
                )
            }),
        }),
        up: UpAxis::Y,
        background: spec.background,
    })
}
