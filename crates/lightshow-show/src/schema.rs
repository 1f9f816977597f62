//! The show file's schema, as serde reads it: every table refuses unknown keys, and the items
//! whose values are checked after parsing keep their place in the file ([`Spanned`]) so that
//! an error can name its line and column. `docs/show-file.md` documents each key.

use serde::Deserialize;
use toml::Spanned;

/// A whole show file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShowFile {
    pub scene: Option<SceneSpec>,
    pub output: Option<OutputSpec>,
    #[serde(default)]
    pub camera: Vec<Spanned<CameraSpec>>,
    #[serde(default)]
    pub view: Vec<Spanned<ViewSpec>>,
    #[serde(default)]
    pub light: Vec<Spanned<LightSpec>>,
    pub fog: Option<Spanned<FogSpec>>,
    #[serde(default)]
    pub mirror: Vec<Spanned<MirrorSpec>>,
    pub reflections: Option<ReflectionsSpec>,
    pub environment: Option<Spanned<EnvironmentSpec>>,
    #[serde(default)]
    pub material: Vec<Spanned<MaterialSpec>>,
    #[serde(default)]
    pub mesh: Vec<Spanned<MeshSpec>>,
}

/// What the show starts from.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// A glTF file, relative to the show file.
    pub model: Option<Spanned<String>>,
    /// `showcase` or `empty`, when there is no model.
    pub builtin: Option<Spanned<Builtin>>,
    /// Which of the model's animations plays.
    pub animation: Option<Spanned<usize>>,
    /// Drop the base scene's lights (the model's, or its default headlight and sky).
    #[serde(default)]
    pub replace_lights: bool,
    /// Clear colour.
    pub background: Option<Colour>,
}

/// A built-in base scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Builtin {
    Showcase,
    Empty,
}

/// The image.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    pub width: Option<Spanned<u32>>,
    pub height: Option<Spanned<u32>>,
    pub tonemap: Option<TonemapSpec>,
    pub time: Option<Spanned<f32>>,
    pub transparent: Option<bool>,
    pub anisotropy: Option<Spanned<f32>>,
}

/// The display transform's tone mapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TonemapSpec {
    None,
    Neutral,
    Aces,
}

/// A named camera: placed by eye and target, or orbiting the scene's bounds.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub name: String,
    pub eye: Option<[f32; 3]>,
    pub target: Option<[f32; 3]>,
    pub up: Option<[f32; 3]>,
    /// YAW, PITCH in degrees and a distance in bounding radii (the Khronos render-fidelity
    /// convention).
    pub orbit: Option<[f32; 3]>,
    /// Vertical field of view in degrees.
    pub fov: Option<f32>,
    pub near: Option<f32>,
    pub far: Option<f32>,
    /// Half the view's height: an orthographic camera.
    pub ortho_height: Option<f32>,
}

/// One image of the show: a camera by name, or an orbit.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewSpec {
    pub camera: Option<Spanned<String>>,
    pub orbit: Option<[f32; 3]>,
}

/// One of the chapter's lights.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    pub name: Option<String>,
    #[serde(rename = "type")]
    pub kind: LightType,
    pub colour: Option<Colour>,
    pub intensity: Option<f32>,
    pub direction: Option<[f32; 3]>,
    pub position: Option<[f32; 3]>,
    /// `[a, b, c]` of `1/(a + b·d + c·d²)`.
    pub attenuation: Option<[f32; 3]>,
    /// The chapter's `max(axis·l, 0)^p`.
    pub spot_exponent: Option<f32>,
    /// Inner and outer half angles in degrees (glTF's cone).
    pub cone: Option<[f32; 2]>,
    pub range: Option<f32>,
}

/// A light's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LightType {
    Ambient,
    Directional,
    Point,
    Spot,
}

/// Fog.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FogSpec {
    pub mode: Option<FogModeSpec>,
    pub start: Option<f32>,
    pub end: Option<f32>,
    pub density: Option<f32>,
    pub colour: Option<Colour>,
    pub distance: Option<FogDistanceSpec>,
    pub height: Option<HeightFogSpec>,
    #[serde(default)]
    pub volume: Vec<FogVolumeSpec>,
}

/// The classic fog modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FogModeSpec {
    None,
    Linear,
    Exp,
    Exp2,
}

/// What fog measures distance by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FogDistanceSpec {
    Radial,
    Depth,
}

/// Ground fog.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightFogSpec {
    pub density: f32,
    pub falloff: f32,
    #[serde(default)]
    pub base: f32,
    pub top: Option<f32>,
}

/// A fog volume: a box, an ellipsoid or a sphere.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FogVolumeSpec {
    pub name: Option<String>,
    pub density: f32,
    pub min: Option<[f32; 3]>,
    pub max: Option<[f32; 3]>,
    pub centre: Option<[f32; 3]>,
    pub radii: Option<[f32; 3]>,
    pub radius: Option<f32>,
    pub drift: Option<FogDriftSpec>,
}

/// How a fog volume drifts with time.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FogDriftSpec {
    pub amplitude: [f32; 3],
    pub angular_frequency: [f32; 3],
    #[serde(default)]
    pub phase: [f32; 3],
    #[serde(default)]
    pub size_amplitude: f32,
    #[serde(default)]
    pub size_frequency: f32,
}

/// A planar mirror: a rectangle (centre, normal, size) or an outline of corners.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MirrorSpec {
    pub name: Option<String>,
    pub centre: Option<[f32; 3]>,
    pub normal: Option<[f32; 3]>,
    pub up: Option<[f32; 3]>,
    pub size: Option<[f32; 2]>,
    pub corners: Option<Vec<[f32; 3]>>,
    pub tint: Option<Colour>,
    pub absorption: Option<f32>,
}

/// How deep mirrors recurse.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReflectionsSpec {
    pub depth: Option<u32>,
    pub max_views: Option<usize>,
    pub cheap_shading: Option<bool>,
}

/// The environment map.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Six images: +X, −X, +Y, −Y, +Z, −Z.
    pub faces: Option<Vec<String>>,
    /// One equirectangular image.
    pub equirect: Option<String>,
    /// Captured from this point.
    pub capture: Option<[f32; 3]>,
    #[serde(default)]
    pub every_frame: bool,
    pub size: Option<u32>,
    pub sphere_map: Option<SphereMapSpec>,
    /// Drawn behind everything, instead of the background colour.
    #[serde(default)]
    pub background: bool,
}

/// A classic sphere map made from the cube.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereMapSpec {
    pub size: u32,
    pub highlight_direction: Option<[f32; 3]>,
    pub highlight_colour: Option<Colour>,
    pub highlight_exponent: Option<f32>,
}

/// A material: an override of the base scene's material of that name, or a new one for the
/// show's meshes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub name: Spanned<String>,
    pub shading: Option<ShadingSpec>,
    pub base_colour: Option<Colour>,
    pub texture: Option<TextureSpec>,
    pub mapping: Option<MappingSpec>,
    pub specular: Option<Colour>,
    pub shininess: Option<f32>,
    pub stages: Option<Vec<StageSpec>>,
    /// Sugar for a modulate stage on the second UV set.
    pub light_map: Option<TextureSpec>,
    pub gloss_map: Option<TextureSpec>,
    pub emission: Option<Colour>,
    pub emission_map: Option<TextureSpec>,
    pub normal_map: Option<TextureSpec>,
    /// A height map turned into the normal map when the show loads.
    pub height_map: Option<HeightMapSpec>,
    pub reflectivity: Option<f32>,
    pub ior: Option<f32>,
    pub environment_lookup: Option<LookupSpec>,
    pub environment_blur: Option<f32>,
    pub metallic: Option<f32>,
    pub roughness: Option<f32>,
    pub fogged: Option<bool>,
    pub double_sided: Option<bool>,
    pub alpha: Option<AlphaSpec>,
    pub alpha_cutoff: Option<f32>,
}

/// The chapter's shading models and glTF's PBR.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingSpec {
    Unlit,
    Flat,
    Gouraud,
    Phong,
    BlinnPhong,
    Pbr,
}

/// Texture coordinate interpolation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MappingSpec {
    Perspective,
    Affine,
}

/// Environment lookups.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LookupSpec {
    Cube,
    Sphere,
}

/// Alpha use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlphaSpec {
    Opaque,
    Mask,
    Blend,
}

/// A multitexture stage.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    pub texture: TextureSpec,
    #[serde(default)]
    pub uv_set: u8,
    pub op: CombineSpec,
}

/// The chapter's combiners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CombineSpec {
    Modulate,
    Decal,
    Add,
    Replace,
}

/// A texture: a file, or a table with a file or a checker pattern and a sampler.
#[derive(Debug, Clone)]
pub enum TextureSpec {
    File(String),
    Table(TextureTable),
}

impl<'de> Deserialize<'de> for TextureSpec {
    // By hand rather than `untagged`, so that a bad key in the table form is reported as
    // that key (with its place), not as "matched no variant".
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = TextureSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a texture: a file name, or a table with `file` or `checker`")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<TextureSpec, E> {
                Ok(TextureSpec::File(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<TextureSpec, A::Error> {
                TextureTable::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(TextureSpec::Table)
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// A texture's long form.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureTable {
    pub file: Option<String>,
    pub checker: Option<CheckerSpec>,
    pub encoding: Option<EncodingSpec>,
    pub filter: Option<FilterSpec>,
    pub mipmaps: Option<MipSpec>,
    pub wrap: Option<WrapSpec>,
    pub anisotropy: Option<f32>,
}

/// A generated checkerboard.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckerSpec {
    pub size: u32,
    pub squares: u32,
    pub colours: [Colour; 2],
}

/// Whether texels are sRGB colours or linear data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EncodingSpec {
    Srgb,
    Linear,
}

/// Magnification and minification filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilterSpec {
    Nearest,
    Linear,
}

/// Mip selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MipSpec {
    None,
    Nearest,
    Linear,
}

/// Addressing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WrapSpec {
    Repeat,
    Mirror,
    Clamp,
}

/// A height map for a normal map.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightMapSpec {
    pub texture: TextureSpec,
    #[serde(default = "one")]
    pub strength: f32,
}

fn one() -> f32 {
    1.0
}

/// An extra mesh.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    pub name: Option<String>,
    pub shape: ShapeSpec,
    /// Quad and box: side; sphere: radius.
    pub size: Option<f32>,
    /// Quad: how often the texture repeats across it.
    pub uv_repeat: Option<f32>,
    pub position: Option<[f32; 3]>,
    /// Degrees about X, then Y, then Z.
    pub rotation: Option<[f32; 3]>,
    pub scale: Option<[f32; 3]>,
    pub material: Spanned<String>,
}

/// The extra meshes' shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeSpec {
    Quad,
    Box,
    Sphere,
}

/// A colour: `[r, g, b]` or `[r, g, b, a]` in linear light, or `"#rrggbb"` / `"#rrggbbaa"`
/// as sRGB (what a colour picker shows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Colour(pub [f32; 4]);

impl<'de> Deserialize<'de> for Colour {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Colour;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a colour: [r, g, b], [r, g, b, a] (linear) or \"#rrggbb\" (sRGB)")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Colour, A::Error> {
                let mut c = [0.0, 0.0, 0.0, 1.0];
                let mut n = 0;
                while let Some(v) = seq.next_element::<f32>()? {
                    if n == 4 {
                        return Err(serde::de::Error::invalid_length(5, &self));
                    }
                    c[n] = v;
                    n += 1;
                }
                if n < 3 {
                    return Err(serde::de::Error::invalid_length(n, &self));
                }
                Ok(Colour(c))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Colour, E> {
                parse_hex(v).ok_or_else(|| E::invalid_value(serde::de::Unexpected::Str(v), &self))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// `#rrggbb` or `#rrggbbaa` (sRGB, alpha linear) as linear RGBA.
fn parse_hex(text: &str) -> Option<Colour> {
    let hex = text.strip_prefix('#')?;
    if !(hex.len() == 6 || hex.len() == 8) || !hex.is_ascii() {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    let srgb = |i: usize| byte(i).map(|b| lightshow::reference::colour::srgb_to_linear(b as f32 / 255.0));
    let alpha = if hex.len() == 8 {
        byte(6)? as f32 / 255.0
    } else {
        1.0
    };
    Some(Colour([srgb(0)?, srgb(2)?, srgb(4)?, alpha]))
}
