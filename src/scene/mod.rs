//! The CPU-side scene model: meshes, materials, textures, a camera and lights, and its
//! validation ([`Scene::validate`]). It knows nothing of Vulkan; `render` turns it into GPU
//! work, and importers make it.

mod bounds;
mod camera;
mod clearcoat;
pub(crate) mod decode;
mod environment;
mod fog;
#[cfg(feature = "gltf")]
pub mod gltf;
mod light;
mod mesh;
mod mirror;
mod sky;
mod specular;
mod tangents;
pub(crate) mod texture;
mod validate;

pub use camera::{Camera, UpAxis};
pub use clearcoat::Clearcoat;
pub use environment::{Environment, EnvironmentLookup, EnvironmentSource, SphereMap};
pub use fog::{Fog, FogDistance, FogDrift, FogMode, FogShape, FogVolume, HeightFog, MAX_FOG_VOLUMES};
pub use light::{Attenuation, Light, LightKind, SpotFalloff};
pub use mesh::{MAX_JOINTS, Mesh, MeshSkin, MorphTarget, Topology, Vertex};
pub use mirror::{MAX_MIRROR_DEPTH, Mirror, Reflections};
pub use sky::{preetham, preetham_sky};
pub use specular::DielectricSpecular;
pub use tangents::{chapter_tangents, mikktspace_tangents};
pub use texture::{
    DEFAULT_SAMPLER, Texture, TextureEncoding, TexturePixels, TextureRole, checker_texture, load_texture,
    load_texture_with, load_texture_within,
};
pub use validate::SceneError;

use glam::{Mat4, Vec2, Vec3, Vec4};

/// The dielectric reflectance at normal incidence of glTF's default index of refraction,
/// 1.5: `((1.5 − 1)/(1.5 + 1))² = 0.04`.
pub const DIELECTRIC_F0: f32 = 0.04;

/// The dielectric reflectance at normal incidence for an index of refraction `ior` against
/// air (`KHR_materials_ior`): `((ior − 1)/(ior + 1))²` (0 gives 1, the extension's
/// specular-glossiness case).
pub fn dielectric_f0_of(ior: f32) -> f32 {
    ((ior - 1.0) / (ior + 1.0)).powi(2)
}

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
    /// Metalness for [`ShadingModel::Pbr`], 0 (dielectric) to 1 (metal); times the blue
    /// channel of `metallic_roughness_map`.
    pub metallic: f32,
    /// Perceptual roughness for PBR, 0 (mirror-smooth) to 1; times the map's green channel.
    pub roughness: f32,
    /// For PBR, the dielectric part's reflectance at normal incidence: 0.04 (an index of
    /// refraction of 1.5) unless glTF's `KHR_materials_ior` gives `((ior − 1)/(ior + 1))²`.
    /// Fresnel only: it does not refract (that is [`ior`](Self::ior)).
    pub dielectric_f0: f32,
    /// For PBR, the dielectric reflection's strength and tint (`KHR_materials_specular`).
    pub dielectric_specular: DielectricSpecular,
    /// For PBR, a clear coat over it (`KHR_materials_clearcoat`; none by default).
    pub clearcoat: Clearcoat,
    /// glTF's metallic-roughness texture (roughness in green, metalness in blue; linear).
    pub metallic_roughness_map: Option<usize>,
    /// Ambient occlusion in the red channel of this texture (linear), for PBR.
    pub occlusion_map: Option<usize>,
    /// How much the occlusion map darkens: `1 + strength·(occlusion − 1)`.
    pub occlusion_strength: f32,
    /// Scales the normal map's x and y (glTF's `normalTexture.scale`).
    pub normal_scale: f32,
    /// How alpha is used.
    pub alpha: AlphaMode,
    /// Draw both faces (lit from whichever side faces the viewer); `false`: back faces are
    /// culled.
    pub double_sided: bool,
    /// A texture transform (KHR_texture_transform) and UV set per map.
    pub uv_transforms: MapTransforms,
}

/// How a material's alpha is used (glTF's `alphaMode`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AlphaMode {
    /// Alpha is ignored: the surface is opaque.
    #[default]
    Opaque,
    /// Fragments with alpha below the cutoff are discarded; the rest are opaque.
    Mask(f32),
    /// Blended over what lies behind, drawn after the opaque surfaces, back to front.
    Blend,
}

/// Where a texture is looked up: `uv' = offset + R(rotation)·(scale ⊙ uv)` on a UV set
/// (KHR_texture_transform).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvTransform {
    /// Added last.
    pub offset: Vec2,
    /// Radians, counter-clockwise in UV space.
    pub rotation: f32,
    /// Applied first.
    pub scale: Vec2,
    /// 0: `uv`; 1: `uv1`.
    pub uv_set: u8,
}

impl UvTransform {
    /// No transform, on `uv`.
    pub const IDENTITY: Self = Self {
        offset: Vec2::ZERO,
        rotation: 0.0,
        scale: Vec2::ONE,
        uv_set: 0,
    };

    /// The transformed coordinate (glTF: translation × rotation × scale).
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let (s, c) = self.rotation.sin_cos();
        let v = uv * self.scale;
        self.offset + Vec2::new(c * v.x + s * v.y, -s * v.x + c * v.y)
    }
}

impl Default for UvTransform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// The UV transform of each map a PBR material reads.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MapTransforms {
    /// The base texture.
    pub base: UvTransform,
    /// The metallic-roughness map.
    pub metallic_roughness: UvTransform,
    /// The normal map.
    pub normal: UvTransform,
    /// The occlusion map.
    pub occlusion: UvTransform,
    /// The emission map.
    pub emission: UvTransform,
    /// The specular weight map ([`DielectricSpecular::weight_map`]).
    pub specular: UvTransform,
    /// The specular colour map ([`DielectricSpecular::colour_map`]).
    pub specular_colour: UvTransform,
    /// The clear coat's factor map ([`Clearcoat::factor_map`]).
    pub clearcoat: UvTransform,
    /// The clear coat's roughness map ([`Clearcoat::roughness_map`]).
    pub clearcoat_roughness: UvTransform,
    /// The clear coat's normal map ([`Clearcoat::normal_map`]).
    pub clearcoat_normal: UvTransform,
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
            dielectric_f0: DIELECTRIC_F0,
            dielectric_specular: DielectricSpecular::DEFAULT,
            clearcoat: Clearcoat::NONE,
            environment_lookup: EnvironmentLookup::Cube,
            environment_blur: 0.0,
            metallic: 0.0,
            roughness: 1.0,
            metallic_roughness_map: None,
            occlusion_map: None,
            occlusion_strength: 1.0,
            normal_scale: 1.0,
            alpha: AlphaMode::Opaque,
            double_sided: false,
            uv_transforms: MapTransforms::default(),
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
    /// glTF's metallic-roughness model (the specification's appendix B: GGX, Smith
    /// height-correlated visibility, Schlick's Fresnel), lit by the punctual lights and the
    /// scene's environment (image-based lighting).
    Pbr,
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
    /// This frame's skin poses and morph weights, per deformed object.
    pub deformations: Vec<Deformation>,
}

impl Scene {
    /// An empty stage seen through `camera`: no meshes, textures, materials, objects or
    /// lights, a black background, no fog, mirrors or environment, no tone mapping. Fill in
    /// the fields that matter with struct update syntax.
    pub fn with_camera(camera: Camera) -> Self {
        Self {
            meshes: Vec::new(),
            textures: Vec::new(),
            materials: Vec::new(),
            objects: Vec::new(),
            camera,
            lights: Vec::new(),
            background: [0.0, 0.0, 0.0, 1.0],
            tonemap: Tonemap::None,
            fog: Fog::none(),
            mirrors: Vec::new(),
            reflections: Reflections::default(),
            environment: None,
            deformations: Vec::new(),
        }
    }
}

/// One object's deformation for a frame: its skin's joint matrices (in the object's space:
/// the inverse of its transform × the joint's world transform × the inverse bind matrix)
/// and its mesh's morph weights.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Deformation {
    /// Index into [`Scene::objects`].
    pub object: usize,
    /// One per joint the mesh's skin names (empty: not skinned).
    pub joint_matrices: Vec<Mat4>,
    /// One per morph target of the mesh (empty: the targets' rest weights of 0).
    pub morph_weights: Vec<f32>,
}
