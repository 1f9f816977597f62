//! The CPU-side scene model: meshes, materials, textures, a camera and lights, and its
//! validation ([`Scene::validate`]). It knows nothing of Vulkan; `render` turns it into GPU
//! work, and importers make it.

mod camera;
mod environment;
mod fog;
mod light;
mod mesh;
mod mirror;
mod tangents;
mod texture;
mod validate;

pub use camera::Camera;
pub use environment::{Environment, EnvironmentLookup, EnvironmentSource, SphereMap};
pub use fog::{Fog, FogDistance, FogDrift, FogMode, FogShape, FogVolume, HeightFog, MAX_FOG_VOLUMES};
pub use light::{Attenuation, Light, LightKind, SpotFalloff};
pub use mesh::{Mesh, Vertex};
pub use mirror::{MAX_MIRROR_DEPTH, Mirror, Reflections};
pub use tangents::{chapter_tangents, mikktspace_tangents};
pub use texture::{
    DEFAULT_SAMPLER, Texture, TextureEncoding, TexturePixels, TextureRole, checker_texture, load_texture,
};
pub use validate::SceneError;

use glam::{Mat4, Vec3, Vec4};

/// How a texture stage combines with the colour so far (the chapter's multitexturing).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CombineOp {
    /// `c · t`: light maps, spot halos (black in either gives black).
    Modulate,
    /// `(1 − t.a)·c + t.a·t`: the stage's texture painted over where its alpha is 1.
    Decal,
    /// `c + t`.
    Add,
    /// `t`.
    Replace,
}

/// One texture stage: a texture, which UV set it reads, and how it combines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TextureStage {
    /// Index into [`Scene::textures`].
    pub texture: usize,
    /// 0: the vertex's `uv`; 1: its `uv1` (light maps).
    pub uv_set: u8,
    /// How it combines with the colour so far.
    pub op: CombineOp,
}

/// The most texture stages after the base texture.
pub const MAX_STAGES: usize = 3;

/// A surface's appearance: a base colour times an optional base texture, then up to
/// [`MAX_STAGES`] texture stages applied in order, then lighting (with an optional gloss map
/// scaling the highlight), then emission added, then the scene's fog.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name, for error messages (may be empty).
    pub name: String,
    /// Linear RGBA multiplier (the texture, when present, is multiplied by it).
    pub base_colour: Vec4,
    /// Index into [`Scene::textures`].
    pub base_texture: Option<usize>,
    /// How texture coordinates are interpolated across its triangles.
    pub mapping: TextureMapping,
    /// How it is lit.
    pub shading: ShadingModel,
    /// Specular colour (zero: no highlight).
    pub specular: Vec3,
    /// Specular exponent m: 1 lights almost the whole object, 50 a tight spot.
    pub shininess: f32,
    /// Texture stages after the base texture, applied in order to the colour so far.
    pub stages: Vec<TextureStage>,
    /// Scales the specular term per texel (its red channel), on `uv`.
    pub gloss_map: Option<usize>,
    /// Emitted light, added after lighting (times `emission_map` on `uv` when present).
    pub emission: Vec3,
    /// Emission per texel.
    pub emission_map: Option<usize>,
    /// A tangent-space normal map (green up), for dot3 bump mapping with Phong and
    /// Blinn-Phong shading.
    pub normal_map: Option<usize>,
    /// Whether the scene's fog applies to it (true by default; a sky or a backdrop opts out).
    pub fogged: bool,
    /// How much of the scene's environment it reflects, 0 (none) to 1 (chrome): the colour
    /// becomes `mix(lit colour, environment along the reflected view, reflectivity)`.
    pub reflectivity: f32,
    /// An index of refraction (water 4/3, glass 1.5) makes it refract the environment:
    /// Schlick's Fresnel mixes the refracted and reflected lookups, and total internal
    /// reflection falls back to reflection. `None`: opaque.
    pub ior: Option<f32>,
    /// How environment lookups are made.
    pub environment_lookup: EnvironmentLookup,
    /// Mip levels added to environment lookups (0: sharp; more: a rougher reflection).
    pub environment_blur: f32,
}

impl Material {
    /// A Phong-shaded material of one colour, no texture, no highlight.
    pub fn coloured(base_colour: Vec4) -> Self {
        Self {
            name: String::new(),
            base_colour,
            base_texture: None,
            mapping: TextureMapping::Perspective,
            shading: ShadingModel::Phong,
            specular: Vec3::ZERO,
            shininess: 1.0,
            stages: Vec::new(),
            gloss_map: None,
            emission: Vec3::ZERO,
            emission_map: None,
            normal_map: None,
            fogged: true,
            reflectivity: 0.0,
            ior: None,
            environment_lookup: EnvironmentLookup::Cube,
            environment_blur: 0.0,
        }
    }

    /// A Phong-shaded textured material, no highlight.
    pub fn textured(texture: usize) -> Self {
        Self {
            base_texture: Some(texture),
            ..Self::coloured(Vec4::ONE)
        }
    }
}

/// How a material is lit (the chapter's shading models).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ShadingModel {
    /// No lighting: the base colour as is.
    Unlit,
    /// Lambert with the face normal: one colour per polygon (no highlight).
    Flat,
    /// Lit per vertex (diffuse and specular), colour interpolated across the triangle.
    Gouraud,
    /// Lit per pixel from the interpolated normal, specular from the reflection vector.
    #[default]
    Phong,
    /// As Phong, with Blinn's half-vector highlight.
    BlinnPhong,
}

/// How texture coordinates are interpolated across a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TextureMapping {
    /// Perspective-correct: u/w, v/w and 1/w interpolated linearly in screen space.
    #[default]
    Perspective,
    /// Affine: u and v interpolated linearly in screen space, as early software rasterizers
    /// did; wrong under perspective, kept for comparison.
    Affine,
}

/// One placed mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// Model-to-world transform.
    pub transform: Mat4,
}

/// The most lights a scene may have: what one light buffer holds (256 × 80 bytes = 20 KiB;
/// the real bound is the shader's per-fragment loop, not Vulkan's buffer limits).
pub const MAX_LIGHTS: usize = 256;

/// The tone mapping of the display transform: how linear light, which may exceed 1, becomes
/// a displayable value before sRGB encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Tonemap {
    /// Clamp to 0..1: the chapter's classic models, whose lights are set so that nothing
    /// should exceed 1.
    #[default]
    None,
    /// Khronos PBR Neutral: keeps base colours up to 0.8 as they are and compresses highlights
    /// towards white (the default for glTF).
    KhronosNeutral,
    /// ACES filmic, Stephen Hill's fit of the reference rendering and output transforms.
    Aces,
}

/// Everything needed to render one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Geometry.
    pub meshes: Vec<Mesh>,
    /// Images referenced by materials.
    pub textures: Vec<Texture>,
    /// Materials referenced by objects.
    pub materials: Vec<Material>,
    /// The placed objects.
    pub objects: Vec<Object>,
    /// The viewpoint.
    pub camera: Camera,
    /// The lights (up to [`MAX_LIGHTS`]).
    pub lights: Vec<Light>,
    /// Clear colour (linear RGBA, 0..1).
    pub background: [f32; 4],
    /// The display transform's tone mapping.
    pub tonemap: Tonemap,
    /// Fog (none: [`Fog::none`]).
    pub fog: Fog,
    /// Planar mirrors.
    pub mirrors: Vec<Mirror>,
    /// How deep mirrors reflect each other.
    pub reflections: Reflections,
    /// What reflective and refractive materials see.
    pub environment: Option<Environment>,
}
