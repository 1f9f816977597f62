//! A scene's environment map: the surroundings reflective and refractive materials see,
//! assumed infinitely far away, from six images, an equirectangular image, or captured from
//! a point by rendering the scene into six faces.

use glam::Vec3;

use super::{Scene, SceneError, UpAxis};

/// Where the environment comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum EnvironmentSource {
    /// Six square textures of one size: +X, −X, +Y, −Y, +Z, −Z (Vulkan's layer order),
    /// indices into [`Scene::textures`].
    Faces([usize; 6]),
    /// An equirectangular (2:1) texture, an index into [`Scene::textures`], converted to a
    /// cube on the GPU.
    Equirect(usize),
    /// Captured from `centre` by rendering the scene into six faces (everything but the
    /// materials that show the environment, which would see themselves).
    Captured {
        /// The capture point.
        centre: Vec3,
        /// Capture every frame (for moving scenes); `false`: on the first frame only.
        every_frame: bool,
    },
}

/// The environment map.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Its source.
    pub source: EnvironmentSource,
    /// Texels per cube face side (a power of two), for converted and captured maps; faces
    /// given as images keep their own size.
    pub size: u32,
    /// Also make a classic sphere map from it (for materials that look it up that way),
    /// with this highlight in it when given.
    pub sphere_map: Option<SphereMap>,
    /// The world axis the environment's own +Y (an equirectangular image's top row) stands
    /// for. An equirectangular source is resampled turned that way; cube faces are taken as
    /// they are, so they must be +Y up, and a captured environment is in world space already.
    pub up: UpAxis,
    /// Also draw it behind everything, as the background (instead of the scene's background
    /// colour wherever nothing is drawn), in every view but an environment capture's.
    pub background: bool,
}

/// The classic sphere map made from the cube, as seen looking down −Z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereMap {
    /// Texels per side.
    pub size: u32,
    /// The chapter's trick: a specular highlight baked into the map, from a light in this
    /// direction (towards the light) with this colour and exponent.
    pub highlight: Option<(Vec3, Vec3, f32)>,
}

/// How a material looks up the environment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum EnvironmentLookup {
    /// In the cube map along the world-space reflected (or refracted) direction.
    #[default]
    Cube,
    /// In the sphere map along the view-space reflected direction (the classic way; it
    /// follows the viewer).
    Sphere,
}

impl Environment {
    /// Checks the source against the scene's textures and the sizes.
    pub fn validate(&self, scene: &Scene) -> Result<(), SceneError> {
        let bad = |problem: String| Err(SceneError::Environment(problem));
        let texture = |i: usize| {
            scene.textures.get(i).ok_or_else(|| {
                SceneError::Environment(format!(
                    "it names texture {i}, but the scene has {} textures",
                    scene.textures.len()
                ))
            })
        };
        match &self.source {
            EnvironmentSource::Faces(faces) => {
                if self.up != UpAxis::Y {
                    return bad(format!(
                        "cube faces are taken as they are, +Y up, but the world is {:?} up: give an equirectangular image instead, or faces turned to the world",
                        self.up
                    ));
                }
                let first = texture(faces[0])?.pixels.dimensions();
                for (k, &f) in faces.iter().enumerate() {
                    let t = texture(f)?;
                    let size = t.pixels.dimensions();
                    if size.0 != size.1 || size != first {
                        return bad(format!(
                            "cube face {k} (`{}`) is {}x{}; all six must be square and of one size ({}x{})",
                            t.name, size.0, size.1, first.0, first.1
                        ));
                    }
                }
            }
            EnvironmentSource::Equirect(i) => {
                let t = texture(*i)?;
                let (w, h) = t.pixels.dimensions();
                if w != 2 * h {
                    return bad(format!(
                        "equirectangular image `{}` is {w}x{h}; its width must be twice its height",
                        t.name
                    ));
                }
            }
            EnvironmentSource::Captured { centre, .. } => {
                if !centre.is_finite() {
                    return bad("the capture point is not finite".into());
                }
            }
        }
        if !self.size.is_power_of_two() || self.size > 4096 {
            return bad(format!(
                "face size {} must be a power of two up to 4096",
                self.size
            ));
        }
        if let Some(s) = &self.sphere_map {
            if !s.size.is_power_of_two() || s.size > 4096 {
                return bad(format!(
                    "sphere map size {} must be a power of two up to 4096",
                    s.size
                ));
            }
            if let Some((d, c, m)) = s.highlight {
                if !d.is_finite() || d.length_squared() < 1e-12 || !c.is_finite() || !m.is_finite() || m < 0.0
                {
                    return bad(
                        "the sphere map's highlight needs a direction, a colour and an exponent ≥ 0".into(),
                    );
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use glam::{Mat4, Vec4};

    use super::*;
    use crate::scene::{Camera, Fog, Material, Mesh, Object, Reflections, TextureEncoding, Tonemap};

    fn scene_with(textures: Vec<(u32, u32)>, source: EnvironmentSource) -> Scene {
        Scene {
            meshes: vec![Mesh::cube(1.0)],
            textures: textures
                .iter()
                .enumerate()
                .map(|(i, &(w, h))| {
                    crate::scene::Texture::rgba8(
                        &format!("t{i}"),
                        image::RgbaImage::new(w, h),
                        TextureEncoding::Srgb,
                    )
                })
                .collect(),
            materials: vec![Material {
                reflectivity: 0.5,
                ..Material::coloured(Vec4::ONE)
            }],
            objects: vec![Object {
                mesh: 0,
                material: 0,
                transform: Mat4::IDENTITY,
            }],
            camera: Camera {
                eye: Vec3::new(0.0, 0.0, 4.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                fov_y: 1.0,
                near: 0.1,
                far: 10.0,
                orthographic: None,
            },
            lights: Vec::new(),
            background: [0.0; 4],
            tonemap: Tonemap::None,
            fog: Fog::none(),
            mirrors: Vec::new(),
            reflections: Reflections::default(),
            environment: Some(Environment {
                source,
                size: 32,
                sphere_map: None,
                up: UpAxis::Y,
                background: false,
            }),
            deformations: Vec::new(),
        }
    }

    fn problem(scene: &Scene) -> String {
        scene.validate().expect_err("refused").to_string()
    }

    #[test]
    fn environment_images_must_fit_their_layout() {
        let square = vec![(8, 8); 6];
        assert!(
            scene_with(square.clone(), EnvironmentSource::Faces([0, 1, 2, 3, 4, 5]))
                .validate()
                .is_ok()
        );
        let mut uneven = square.clone();
        uneven[3] = (8, 4);
        let message = problem(&scene_with(uneven, EnvironmentSource::Faces([0, 1, 2, 3, 4, 5])));
        assert!(
            message.contains("cube face 3") && message.contains("8x4"),
            "{message}"
        );
        let message = problem(&scene_with(vec![(64, 64)], EnvironmentSource::Equirect(0)));
        assert!(
            message.contains("equirectangular") && message.contains("twice"),
            "{message}"
        );
        assert!(
            scene_with(vec![(64, 32)], EnvironmentSource::Equirect(0))
                .validate()
                .is_ok()
        );
        let message = problem(&scene_with(vec![(64, 32)], EnvironmentSource::Equirect(3)));
        assert!(message.contains("texture 3"), "{message}");
    }

    #[test]
    fn reflective_materials_need_an_environment() {
        let mut scene = scene_with(vec![(64, 32)], EnvironmentSource::Equirect(0));
        scene.environment = None;
        assert!(problem(&scene).contains("no environment"));
        let mut scene = scene_with(vec![(64, 32)], EnvironmentSource::Equirect(0));
        scene.materials[0].ior = Some(-1.0);
        assert!(problem(&scene).contains("index of refraction"));
    }
}
