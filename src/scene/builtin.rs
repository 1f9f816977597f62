use glam::{Mat4, Quat, Vec3, Vec4};

use super::{
    Attenuation, Camera, Light, LightKind, Material, Mesh, Object, Scene, SpotFalloff, checker_texture,
};

/// The built-in scene: a large checker-textured floor that recedes to the horizon (mipmapped,
/// filtered anisotropically where the device can), a textured cube warmed by a point light,
/// and a glossy blue cube under a spot light, with a sun and a sky, seen in perspective from
/// above and to the side.
pub fn default_scene() -> Scene {
    let floor_texture = checker_texture("floor checker", 256, 8, [235, 235, 225, 255], [60, 70, 90, 255]);
    let cube_texture = checker_texture("cube checker", 64, 4, [255, 210, 120, 255], [200, 70, 40, 255]);
    Scene {
        meshes: vec![Mesh::plane(400.0, 200.0), Mesh::cube(1.6)],
        textures: vec![floor_texture, cube_texture],
        materials: vec![
            Material::textured(0),
            Material::textured(1),
            Material {
                specular: Vec3::splat(0.7),
                shininess: 40.0,
                ..Material::coloured(Vec4::new(0.25, 0.55, 0.9, 1.0))
            },
        ],
        objects: vec![
            Object {
                mesh: 0,
                material: 0,
                transform: Mat4::IDENTITY,
            },
            Object {
                mesh: 1,
                material: 1,
                transform: Mat4::from_rotation_translation(
                    Quat::from_rotation_y(0.6),
                    Vec3::new(-0.9, 0.8, 0.0),
                ),
            },
            Object {
                mesh: 1,
                material: 2,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::splat(0.6),
                    Quat::from_rotation_y(-0.4),
                    Vec3::new(1.5, 0.48, 1.2),
                ),
            },
        ],
        camera: Camera {
            eye: Vec3::new(4.5, 3.5, 6.0),
            target: Vec3::new(0.0, 0.4, 0.0),
            up: Vec3::Y,
            fov_y: 45f32.to_radians(),
            near: 0.1,
            far: 1000.0,
        },
        lights: vec![
            Light {
                name: "sky".into(),
                colour: Vec3::splat(0.2),
                kind: LightKind::Ambient,
            },
            Light {
                name: "sun".into(),
                colour: Vec3::splat(0.8),
                kind: LightKind::Directional {
                    direction: Vec3::new(0.35, 1.0, 0.55).normalize(),
                },
            },
            Light {
                name: "warm bulb".into(),
                colour: Vec3::new(1.0, 0.55, 0.25),
                kind: LightKind::Point {
                    position: Vec3::new(-2.6, 1.2, 1.6),
                    attenuation: Attenuation {
                        constant: 1.0,
                        linear: 0.3,
                        quadratic: 0.25,
                    },
                },
            },
            Light {
                name: "spot".into(),
                colour: Vec3::new(0.6, 0.8, 1.0),
                kind: LightKind::Spot {
                    position: Vec3::new(3.5, 4.0, 3.5),
                    direction: Vec3::new(-0.45, -1.0, -0.5),
                    falloff: SpotFalloff::Cone {
                        inner: 0.18,
                        outer: 0.32,
                    },
                    attenuation: Attenuation {
                        constant: 1.0,
                        linear: 0.0,
                        quadratic: 0.02,
                    },
                },
            },
        ],
        background: [0.1, 0.12, 0.16, 1.0],
    }
}
