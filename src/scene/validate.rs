//! Scene validation, with no GPU: every index in range, every number usable, every light
//! sane. Renderers call it before uploading anything; importers call it on what they made.

use glam::{Vec3, Vec4};

use super::{MAX_LIGHTS, MAX_STAGES, Scene};

/// What is wrong with a scene, naming the object.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// More lights than one light buffer holds.
    #[error("{count} lights, more than the {max} a scene may have: merge or drop some")]
    TooManyLights {
        /// Lights in the scene.
        count: usize,
        /// [`MAX_LIGHTS`].
        max: usize,
    },
    /// A light's parameters cannot be used.
    #[error("light `{light}`: {problem}")]
    Light {
        /// The light's name.
        light: String,
        /// What is wrong.
        problem: String,
    },
    /// A material names something the scene lacks or holds an unusable value.
    #[error("{material}: {problem}")]
    Material {
        /// `material `name`` or `material i`.
        material: String,
        /// What is wrong.
        problem: String,
    },
    /// An object names a mesh or material the scene lacks, or has an unusable transform.
    #[error("object {object}: {problem}")]
    Object {
        /// Index into [`Scene::objects`].
        object: usize,
        /// What is wrong.
        problem: String,
    },
    /// A mesh's indices or vertices cannot be drawn.
    #[error("mesh {mesh}: {problem}")]
    Mesh {
        /// Index into [`Scene::meshes`].
        mesh: usize,
        /// What is wrong.
        problem: String,
    },
    /// The camera cannot make a projection.
    #[error("camera: {0}")]
    Camera(String),
    /// A mirror cannot be drawn.
    #[error("mirror `{mirror}`: {problem}")]
    Mirror {
        /// The mirror's name.
        mirror: String,
        /// What is wrong.
        problem: String,
    },
    /// The environment map cannot be made.
    #[error("environment: {0}")]
    Environment(String),
    /// A fog parameter cannot be used.
    #[error("fog {parameter}: {problem}")]
    Fog {
        /// The parameter, e.g. `exp density` or `volume `blob``.
        parameter: String,
        /// What is wrong.
        problem: String,
    },
}

impl Scene {
    /// Checks everything a renderer relies on.
    pub fn validate(&self) -> Result<(), SceneError> {
        if self.lights.len() > MAX_LIGHTS {
            return Err(SceneError::TooManyLights {
                count: self.lights.len(),
                max: MAX_LIGHTS,
            });
        }
        for light in &self.lights {
            light.validate()?;
        }
        self.validate_materials()?;
        self.fog.validate()?;
        for mirror in &self.mirrors {
            mirror.validate()?;
        }
        if let Some(environment) = &self.environment {
            environment.validate(self)?;
        }
        for (i, object) in self.objects.iter().enumerate() {
            let problem = if object.mesh >= self.meshes.len() {
                Some(format!(
                    "uses mesh {}, but there are {}",
                    object.mesh,
                    self.meshes.len()
                ))
            } else if object.material >= self.materials.len() {
                Some(format!(
                    "uses material {}, but there are {}",
                    object.material,
                    self.materials.len()
                ))
            } else if !object.transform.is_finite() {
                Some("its transform is not finite".into())
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(SceneError::Object { object: i, problem });
            }
        }
        for (i, mesh) in self.meshes.iter().enumerate() {
            let problem = if let Some(&bad) = mesh
                .indices
                .iter()
                .find(|&&index| index as usize >= mesh.vertices.len())
            {
                Some(format!(
                    "index {bad} is past its {} vertices",
                    mesh.vertices.len()
                ))
            } else if mesh.indices.len() % mesh.topology.indices_per_primitive() != 0 {
                Some(format!(
                    "{} indices, not a multiple of {} ({:?})",
                    mesh.indices.len(),
                    mesh.topology.indices_per_primitive(),
                    mesh.topology
                ))
            } else if mesh
                .tangents
                .as_ref()
                .is_some_and(|t| t.len() != mesh.vertices.len())
            {
                Some("it has a tangent list of another length than its vertices".into())
            } else if mesh.vertices.iter().any(|v| {
                !(v.position.is_finite() && v.normal.is_finite() && v.uv.is_finite() && v.uv1.is_finite())
            }) {
                Some("a vertex holds a number that is not finite".into())
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(SceneError::Mesh { mesh: i, problem });
            }
        }
        let c = &self.camera;
        if !(c.near > 0.0 && c.far > c.near && c.fov_y > 0.0 && c.fov_y < std::f32::consts::PI)
            || !(c.eye.is_finite() && c.target.is_finite() && c.up.is_finite())
        {
            return Err(SceneError::Camera(format!(
                "needs finite positions, 0 < near < far and 0 < fov_y < π; got near {}, far {}, fov_y {}",
                c.near, c.far, c.fov_y
            )));
        }
        Ok(())
    }

    fn validate_materials(&self) -> Result<(), SceneError> {
        for (i, material) in self.materials.iter().enumerate() {
            let name = if material.name.is_empty() {
                format!("material {i}")
            } else {
                format!("material `{}`", material.name)
            };
            let bad = |problem: String| {
                Err(SceneError::Material {
                    material: name.clone(),
                    problem,
                })
            };
            let maps = [
                ("base texture", material.base_texture),
                ("gloss map", material.gloss_map),
                ("emission map", material.emission_map),
                ("normal map", material.normal_map),
                ("metallic-roughness map", material.metallic_roughness_map),
                ("occlusion map", material.occlusion_map),
                ("specular weight map", material.dielectric_specular.weight_map),
                ("specular colour map", material.dielectric_specular.colour_map),
                ("clear coat map", material.clearcoat.factor_map),
                ("clear coat roughness map", material.clearcoat.roughness_map),
                ("clear coat normal map", material.clearcoat.normal_map),
            ]
            .into_iter()
            .chain(material.stages.iter().enumerate().map(|(k, st)| {
                (
                    ["stage 0", "stage 1", "stage 2", "stage 3+"][k.min(3)],
                    Some(st.texture),
                )
            }));
            for (map, index) in maps {
                if let Some(t) = index.filter(|&t| t >= self.textures.len()) {
                    return bad(format!(
                        "its {map} is texture {t}, but the scene has {} textures",
                        self.textures.len()
                    ));
                }
            }
            if material.stages.len() > MAX_STAGES {
                return bad(format!(
                    "{} texture stages; at most {MAX_STAGES}",
                    material.stages.len()
                ));
            }
            if material.stages.iter().any(|st| st.uv_set > 1) {
                return bad("a stage names a UV set other than 0 or 1".into());
            }
            if !material.emission.is_finite() {
                return bad("a non-finite emission".into());
            }
            if !material.specular.is_finite() || !material.shininess.is_finite() || material.shininess < 0.0 {
                return bad(
                    "a non-finite specular colour, or a specular exponent that is not finite and ≥ 0".into(),
                );
            }
            if material.base_colour.cmplt(Vec4::ZERO).any() || !material.base_colour.is_finite() {
                return bad("a negative or non-finite base colour".into());
            }
            if !(0.0..=1.0).contains(&material.reflectivity) {
                return bad(format!(
                    "reflectivity {} must be in [0, 1]",
                    material.reflectivity
                ));
            }
            if let Some(ior) = material.ior.filter(|i| !i.is_finite() || *i <= 0.0) {
                return bad(format!("index of refraction {ior} must be finite and > 0"));
            }
            if !(0.0..=1.0).contains(&material.dielectric_f0) {
                return bad(format!(
                    "dielectric F0 {} must lie in 0..=1 (an index of refraction of 0 or at least 1 gives one)",
                    material.dielectric_f0
                ));
            }
            let coat = material.clearcoat;
            for (what, value) in [("factor", coat.factor), ("roughness", coat.roughness)] {
                if !(0.0..=1.0).contains(&value) {
                    return bad(format!(
                        "clear coat {what} {value} must lie in 0..=1 (KHR_materials_clearcoat)"
                    ));
                }
            }
            if !coat.normal_scale.is_finite() {
                return bad(format!(
                    "clear coat normal scale {} must be finite",
                    coat.normal_scale
                ));
            }
            let specular = material.dielectric_specular;
            if !(0.0..=1.0).contains(&specular.weight) {
                return bad(format!(
                    "specular weight {} must lie in 0..=1 (KHR_materials_specular's specularFactor)",
                    specular.weight
                ));
            }
            if !specular.colour.is_finite() || specular.colour.cmplt(Vec3::ZERO).any() {
                return bad(format!(
                    "specular colour {} must be finite and ≥ 0 in each channel",
                    specular.colour
                ));
            }
            if !material.environment_blur.is_finite() || material.environment_blur < 0.0 {
                return bad(format!(
                    "environment blur {} must be finite and ≥ 0",
                    material.environment_blur
                ));
            }
            let uses_environment = material.reflectivity > 0.0 || material.ior.is_some();
            if uses_environment && self.environment.is_none() {
                return bad("it reflects or refracts, but the scene has no environment map".into());
            }
            if uses_environment
                && material.environment_lookup == super::EnvironmentLookup::Sphere
                && self.environment.as_ref().is_some_and(|e| e.sphere_map.is_none())
            {
                return bad("it looks up the sphere map, but the scene's environment makes none".into());
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use glam::{Mat4, Vec3};

    use super::*;
    use crate::scene::{Attenuation, Camera, Light, LightKind, Material, Mesh, Object};

    fn scene() -> Scene {
        Scene {
            meshes: vec![Mesh::cube(1.0)],
            textures: vec![],
            materials: vec![Material::coloured(Vec4::ONE), Material::coloured(Vec4::ONE)],
            objects: vec![Object {
                mesh: 0,
                material: 1,
                transform: Mat4::IDENTITY,
            }],
            camera: Camera {
                eye: Vec3::new(0.0, 1.0, 5.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_y: 1.0,
                near: 0.1,
                far: 100.0,
                orthographic: None,
            },
            lights: vec![],
            background: [0.0, 0.0, 0.0, 1.0],
            tonemap: crate::scene::Tonemap::None,
            fog: crate::scene::Fog::none(),
            mirrors: Vec::new(),
            reflections: crate::scene::Reflections::default(),
            environment: None,
            deformations: Vec::new(),
        }
    }

    #[test]
    fn a_valid_scene_passes() {
        assert_eq!(scene().validate(), Ok(()));
    }

    #[test]
    fn specular_and_clear_coat_values_out_of_range_are_refused() {
        type Edit = fn(&mut crate::scene::Material);
        let edits: [(&str, Edit); 7] = [
            ("specular weight 1.5", |m| m.dielectric_specular.weight = 1.5),
            ("specular weight -0.5", |m| m.dielectric_specular.weight = -0.5),
            ("specular colour", |m| {
                m.dielectric_specular.colour = Vec3::new(1.0, -0.1, 1.0)
            }),
            ("specular colour", |m| {
                m.dielectric_specular.colour = Vec3::new(f32::NAN, 1.0, 1.0)
            }),
            ("clear coat factor 2", |m| m.clearcoat.factor = 2.0),
            ("clear coat roughness -1", |m| m.clearcoat.roughness = -1.0),
            ("clear coat normal scale", |m| {
                m.clearcoat.normal_scale = f32::INFINITY
            }),
        ];
        for (what, edit) in edits {
            let mut s = scene();
            edit(&mut s.materials[1]);
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("material 1") && e.contains(what), "{what}: {e}");
        }
        // A tint above 1 is allowed (the product with F0 is clamped), as are the bounds.
        let mut s = scene();
        s.materials[1].dielectric_specular.colour = Vec3::splat(25.0);
        s.materials[1].dielectric_specular.weight = 0.0;
        s.materials[1].clearcoat.factor = 1.0;
        s.materials[1].clearcoat.roughness = 0.0;
        assert_eq!(s.validate(), Ok(()));
    }

    #[test]
    fn a_missing_map_names_the_material_and_the_map() {
        let mut s = scene();
        s.materials[1].name = "blue".into();
        s.materials[1].gloss_map = Some(99);
        let e = s.validate().unwrap_err().to_string();
        assert!(
            e.contains("material `blue`") && e.contains("gloss map") && e.contains("texture 99"),
            "{e}"
        );
        let mut s = scene();
        s.materials[0].emission_map = Some(98);
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("material 0") && e.contains("emission map"), "{e}");
        // Every map a material can name is checked, the PBR ones too.
        type Edit = fn(&mut crate::scene::Material);
        let edits: [(&str, Edit); 7] = [
            ("metallic-roughness map", |m| m.metallic_roughness_map = Some(97)),
            ("occlusion map", |m| m.occlusion_map = Some(97)),
            ("specular weight map", |m| {
                m.dielectric_specular.weight_map = Some(97)
            }),
            ("specular colour map", |m| {
                m.dielectric_specular.colour_map = Some(97)
            }),
            ("clear coat map", |m| m.clearcoat.factor_map = Some(97)),
            ("clear coat roughness map", |m| {
                m.clearcoat.roughness_map = Some(97)
            }),
            ("clear coat normal map", |m| m.clearcoat.normal_map = Some(97)),
        ];
        for (map, edit) in edits {
            let mut s = scene();
            edit(&mut s.materials[0]);
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains(map) && e.contains("texture 97"), "{map}: {e}");
        }
    }

    #[test]
    fn bad_lights_objects_meshes_and_cameras_are_named() {
        let mut s = scene();
        s.lights.push(Light {
            name: "broken bulb".into(),
            colour: Vec3::ONE,
            kind: LightKind::Point {
                position: Vec3::ZERO,
                attenuation: Attenuation {
                    constant: 0.0,
                    linear: 0.0,
                    quadratic: 0.0,
                },
            },
            range: None,
        });
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("broken bulb") && e.contains("a = b = c = 0"), "{e}");

        let mut s = scene();
        s.objects[0].material = 7;
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("object 0: uses material 7")
        );
        let mut s = scene();
        s.objects[0].transform.x_axis.x = f32::NAN;
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("transform is not finite")
        );
        let mut s = scene();
        s.meshes[0].indices.push(1000);
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("mesh 0") && e.contains("index 1000"), "{e}");
        let mut s = scene();
        s.camera.near = 0.0;
        assert!(s.validate().unwrap_err().to_string().contains("camera"));
        let mut s = scene();
        s.lights = vec![
            Light {
                name: "sky".into(),
                colour: Vec3::ONE,
                kind: LightKind::Ambient,
                range: None,
            };
            MAX_LIGHTS + 1
        ];
        assert!(matches!(s.validate(), Err(SceneError::TooManyLights { .. })));
    }
}
