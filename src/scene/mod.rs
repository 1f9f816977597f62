//! The CPU-side scene model: meshes, materials, textures, a camera and lights. It knows
//! nothing of Vulkan; `render` turns it into GPU work.

mod builtin;
mod camera;
mod light;
mod mesh;
mod texture;

pub use builtin::default_scene;
pub use camera::Camera;
pub use light::{Attenuation, Light, LightKind, SpotFalloff};
pub use mesh::{Mesh, Vertex};
pub use texture::{Texture, TextureEncoding, TexturePixels, TextureRole, checker_texture, load_texture};

use glam::{Mat4, Vec3, Vec4};

/// A surface's appearance: a base colour, optionally modulated by a texture.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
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
}

impl Material {
    /// A Phong-shaded material of one colour, no texture, no highlight.
    pub fn coloured(base_colour: Vec4) -> Self {
        Self {
            base_colour,
            base_texture: None,
            mapping: TextureMapping::Perspective,
            shading: ShadingModel::Phong,
            specular: Vec3::ZERO,
            shininess: 1.0,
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

/// The most lights a scene may have: what one light buffer holds (64 × 80 bytes; the real
/// bound is the shader's loop cost, not Vulkan's buffer limits).
pub const MAX_LIGHTS: usize = 256;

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
    /// Clear colour (RGBA, 0..1).
    pub background: [f32; 4],
}
