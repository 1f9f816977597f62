//! The built-in showcase scene, the one `lightshow render` draws without a scene file. It
//! lives outside `scene` because it uses the library's CPU tools (the normal-map builder) to
//! make its textures.

use glam::{Mat4, Quat, Vec3, Vec4};

use crate::reference::normal_map::{NormalMapParams, build_normal_map};
use crate::scene::{
    Attenuation, Camera, CombineOp, Environment, EnvironmentSource, Fog, FogDistance, FogDrift, FogMode,
    FogShape, FogVolume, HeightFog, Light, LightKind, Material, Mesh, Mirror, Object, Reflections, Scene,
    SpotFalloff, Texture, TextureEncoding, TextureStage, Tonemap, UpAxis, checker_texture,
};

/// A mirror of half-size `half` facing `normal` (horizontal) from `centre`.
fn facing_mirror(name: &str, centre: Vec3, normal: Vec3, half: (f32, f32)) -> Mirror {
    let n = normal.normalize();
    Mirror::rectangle(name, centre, Vec3::Y.cross(n) * half.0, Vec3::Y * half.1)
}

/// The mirror the camera looks into, beside the wall, turned towards the cubes.
fn north_mirror() -> Mirror {
    facing_mirror(
        "north mirror",
        Vec3::new(4.4, 1.45, -1.6),
        Vec3::new(-0.45, 0.0, 1.0),
        (1.5, 1.3),
    )
}

/// The mirror facing it, behind and left of the camera: the two reflect each other.
fn south_mirror() -> Mirror {
    facing_mirror(
        "south mirror",
        Vec3::new(0.2, 1.45, 7.8),
        Vec3::new(0.45, 0.0, -1.0),
        (1.9, 1.3),
    )
}

/// A slab of green glass `margin` wider than `mirror`, just behind it: its edge.
fn mirror_edge(mirror: &Mirror, margin: f32) -> Object {
    let n = mirror.normal();
    let width = (mirror.outline[1] - mirror.outline[0]).length() + 2.0 * margin;
    let height = (mirror.outline[3] - mirror.outline[0]).length() + 2.0 * margin;
    Object {
        mesh: 1,
        material: 6,
        transform: Mat4::from_scale_rotation_translation(
            Vec3::new(width, height, 0.04) / 1.6,
            Quat::from_rotation_y(n.x.atan2(n.z)),
            mirror.centre() - n * 0.03,
        ),
    }
}

/// Where the chrome ball sits, and where the environment is captured from.
const CHROME_CENTRE: Vec3 = Vec3::new(2.3, 0.66, 2.6);

/// The sky, and the colour the fog tends to: distant floor fades into it.
const HAZE: [f32; 4] = [0.34, 0.38, 0.45, 1.0];

/// Thin distance haze, ground fog that hugs the floor, a bank of fog in the corner by the
/// wall's left end, and a blob drifting to the right of the cubes (with `--time`).
fn showcase_fog() -> Fog {
    Fog {
        colour: Vec3::new(HAZE[0], HAZE[1], HAZE[2]),
        mode: FogMode::Exp { density: 0.012 },
        distance: FogDistance::Radial,
        height: Some(HeightFog {
            density: 0.7,
            falloff: 2.5,
            base: 0.0,
            top: Some(1.2),
        }),
        volumes: vec![
            FogVolume {
                name: "corner bank".into(),
                shape: FogShape::between(Vec3::new(-6.5, 0.0, 0.5), Vec3::new(-3.5, 2.2, 3.5)),
                density: 0.4,
                drift: None,
            },
            FogVolume {
                name: "drifting blob".into(),
                shape: FogShape::Ellipsoid {
                    centre: Vec3::new(2.6, 1.3, -1.2),
                    radii: Vec3::new(1.0, 0.55, 0.8),
                },
                density: 0.6,
                drift: Some(FogDrift {
                    amplitude: Vec3::new(1.4, 0.25, 0.7),
                    angular_frequency: Vec3::new(0.6, 1.1, 0.8),
                    phase: Vec3::new(0.0, 0.5, 1.0),
                    size_amplitude: 0.25,
                    size_frequency: 0.9,
                }),
            },
        ],
    }
}

/// The built-in scene: a large checker-textured floor that recedes to the horizon (mipmapped,
/// filtered anisotropically where the device can), a textured cube warmed by a point light,
/// a glossy blue cube under a spot light, and behind them a brick wall bump-mapped from a
/// height map built at load time, with a wet glossy patch and a neon sign, under a sun and a
/// hazy sky, in ground fog with a fog bank in one corner and a blob of fog that drifts with
/// time, seen in perspective from above and to the side.
pub fn default_scene() -> Scene {
    let floor_texture = checker_texture("floor checker", 256, 8, [235, 235, 225, 255], [60, 70, 90, 255]);
    let cube_texture = checker_texture("cube checker", 64, 4, [255, 210, 120, 255], [200, 70, 40, 255]);
    Scene {
        meshes: vec![
            Mesh::plane(400.0, 200.0),
            Mesh::cube(1.6),
            Mesh::plane(1.0, 1.0),
            Mesh::sphere(1.0, 64, 32),
        ],
        textures: vec![
            floor_texture,
            cube_texture,
            wall_colour(),
            wall_normals(),
            wall_gloss(),
            sign_glow(),
            rug_weave(),
            rug_light_map(),
        ],
        materials: vec![
            Material::textured(0),
            Material::textured(1),
            Material {
                specular: Vec3::splat(0.7),
                shininess: 40.0,
                ..Material::coloured(srgb(0.25, 0.55, 0.9))
            },
            // A brick wall, bump-mapped from a height map built at load time, with a wet,
            // glossy patch from a gloss map.
            Material {
                name: "brick wall".into(),
                normal_map: Some(3),
                gloss_map: Some(4),
                specular: Vec3::splat(0.6),
                shininess: 30.0,
                ..Material::textured(2)
            },
            // A neon sign: dark glass, emission from an emission map.
            Material {
                name: "sign".into(),
                emission: Vec3::new(1.0, 0.35, 0.8),
                emission_map: Some(5),
                ..Material::coloured(srgb(0.05, 0.05, 0.06))
            },
            // A rug whose corners a light map darkens (second UV set, modulate).
            Material {
                name: "rug".into(),
                stages: vec![TextureStage {
                    texture: 7,
                    uv_set: 1,
                    op: CombineOp::Modulate,
                }],
                ..Material::textured(6)
            },
            // Green glass: the edges of the mirrors.
            Material {
                name: "mirror glass edge".into(),
                specular: Vec3::splat(0.8),
                shininess: 60.0,
                ..Material::coloured(srgb(0.35, 0.6, 0.45))
            },
            // Chrome, reflecting the environment captured from its centre.
            Material {
                name: "chrome".into(),
                reflectivity: 0.9,
                specular: Vec3::splat(0.9),
                shininess: 90.0,
                ..Material::coloured(srgb(0.2, 0.2, 0.22))
            },
            // Glass, refracting it (Fresnel reflection at grazing angles).
            Material {
                name: "glass".into(),
                ior: Some(1.5),
                specular: Vec3::splat(0.9),
                shininess: 120.0,
                ..Material::coloured(Vec4::new(0.92, 1.0, 0.95, 1.0))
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
            Object {
                mesh: 2,
                material: 5,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::new(5.0, 1.0, 4.0),
                    Quat::IDENTITY,
                    Vec3::new(-0.4, 0.01, 0.6),
                ),
            },
            // The plane faces +Y; stand it up facing +Z behind the cubes.
            Object {
                mesh: 2,
                material: 3,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::new(7.0, 1.0, 2.4),
                    Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                    Vec3::new(-0.8, 1.2, -2.6),
                ),
            },
            Object {
                mesh: 2,
                material: 4,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::new(1.8, 1.0, 0.5),
                    Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                    Vec3::new(1.4, 1.75, -2.55),
                ),
            },
            // The mirrors' green glass edges, a little behind them.
            mirror_edge(&north_mirror(), 0.15),
            Object {
                mesh: 3,
                material: 7,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::splat(0.65),
                    Quat::IDENTITY,
                    CHROME_CENTRE,
                ),
            },
            Object {
                mesh: 3,
                material: 8,
                transform: Mat4::from_scale_rotation_translation(
                    Vec3::splat(0.55),
                    Quat::IDENTITY,
                    Vec3::new(-2.6, 0.56, 1.9),
                ),
            },
            mirror_edge(&south_mirror(), 0.15),
        ],
        camera: Camera {
            eye: Vec3::new(3.2, 3.3, 7.4),
            target: Vec3::new(0.9, 0.7, 0.0),
            up: Vec3::Y,
            fov_y: 45f32.to_radians(),
            near: 0.1,
            far: 1000.0,
            orthographic: None,
        },
        lights: vec![
            Light {
                name: "sky".into(),
                colour: Vec3::splat(0.05),
                kind: LightKind::Ambient,
                range: None,
            },
            Light {
                name: "sun".into(),
                colour: Vec3::splat(0.8),
                kind: LightKind::Directional {
                    direction: Vec3::new(0.35, 1.0, 0.55).normalize(),
                },
                range: None,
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
                range: None,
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
                range: None,
            },
        ],
        background: HAZE,
        tonemap: Tonemap::None,
        fog: showcase_fog(),
        mirrors: vec![north_mirror(), south_mirror()],
        reflections: Reflections {
            depth: 3,
            ..Reflections::default()
        },
        environment: Some(Environment {
            source: EnvironmentSource::Captured {
                centre: CHROME_CENTRE,
                every_frame: false,
            },
            size: 128,
            sphere_map: None,
            up: UpAxis::Y,
            background: false,
        }),
        deformations: Vec::new(),
    }
}

/// A colour picked on screen (sRGB), as the linear light the renderer works in.
fn srgb(r: f32, g: f32, b: f32) -> Vec4 {
    use crate::reference::colour::srgb_to_linear;
    Vec4::new(srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b), 1.0)
}

/// Bricks 128×64 texels, 8 courses of 4 (offset every other course), in mortar.
fn brick_layout(x: u32, y: u32) -> (bool, u32) {
    let course = y / 8;
    let shift = if course % 2 == 0 { 0 } else { 16 };
    let brick = (x + shift) / 32;
    let mortar = y % 8 == 0 || (x + shift) % 32 == 0;
    (mortar, brick * 7 + course * 13)
}

fn wall_colour() -> Texture {
    let image = image::RgbaImage::from_fn(128, 64, |x, y| {
        let (mortar, id) = brick_layout(x, y);
        if mortar {
            image::Rgba([170, 165, 155, 255])
        } else {
            let shade = (id * 37 % 40) as u8;
            image::Rgba([150 + shade, 60 + shade / 2, 45, 255])
        }
    });
    Texture::rgba8("brick colour", image, TextureEncoding::Srgb)
}

/// The bricks' height map: mortar recessed, bricks slightly uneven.
pub fn brick_heights() -> image::RgbaImage {
    image::RgbaImage::from_fn(128, 64, |x, y| {
        let (mortar, _) = brick_layout(x, y);
        let v = if mortar {
            40
        } else {
            200 + ((x * 7 + y * 13) % 9) as u8 * 3
        };
        image::Rgba([v, v, v, 255])
    })
}

/// The bricks' normal map, built from their height map when the scene loads.
fn wall_normals() -> Texture {
    let params = NormalMapParams {
        strength: 1.5,
        ..NormalMapParams::default()
    };
    Texture::rgba8(
        "brick normals",
        build_normal_map(&brick_heights(), &params),
        TextureEncoding::Linear,
    )
}

/// A wet patch: glossy in a soft disc, dull elsewhere.
fn wall_gloss() -> Texture {
    let image = image::RgbaImage::from_fn(64, 32, |x, y| {
        let d = ((x as f32 - 40.0) / 14.0).hypot((y as f32 - 20.0) / 8.0);
        let g = (255.0 * (1.0 - d).clamp(0.0, 1.0)).max(20.0) as u8;
        image::Rgba([g, g, g, 255])
    });
    Texture::rgba8("wet patch", image, TextureEncoding::Linear)
}

/// Neon strokes: a frame and three bars, glowing.
fn sign_glow() -> Texture {
    let image = image::RgbaImage::from_fn(96, 28, |x, y| {
        let frame = !(3..=92).contains(&x) || !(3..=24).contains(&y);
        let bars = (10..20).contains(&y)
            && [(14, 30), (40, 56), (66, 82)]
                .iter()
                .any(|&(a, b)| (a..b).contains(&x));
        let v = if frame || bars { 255 } else { 10 };
        image::Rgba([v, v, v, 255])
    });
    Texture::rgba8("sign glow", image, TextureEncoding::Srgb)
}

/// A woven rug: two tones in a fine diagonal weave.
fn rug_weave() -> Texture {
    let image = image::RgbaImage::from_fn(64, 64, |x, y| {
        let warp = ((x + y) / 2) % 4 < 2;
        if warp {
            image::Rgba([150, 40, 50, 255])
        } else {
            image::Rgba([200, 150, 70, 255])
        }
    });
    Texture::rgba8("rug weave", image, TextureEncoding::Srgb)
}

/// Light reaching the rug: full in the middle, falling off into its corners.
fn rug_light_map() -> Texture {
    let image = image::RgbaImage::from_fn(32, 32, |x, y| {
        let (u, v) = (
            (x as f32 + 0.5) / 32.0 * 2.0 - 1.0,
            (y as f32 + 0.5) / 32.0 * 2.0 - 1.0,
        );
        let corner = (u.abs() * v.abs()).powf(1.5);
        let l = (255.0 * (1.0 - 0.8 * corner)) as u8;
        image::Rgba([l, l, l, 255])
    });
    Texture::rgba8("rug light map", image, TextureEncoding::Linear)
}
