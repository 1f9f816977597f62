//! The CPU-side scene model: meshes, materials, textures, a camera and lights. It knows
//! nothing of Vulkan; `render` turns it into GPU work.

mod builtin;
mod camera;
mod mesh;
mod texture;

pub use builtin::default_scene;
pub use camera::Camera;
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

/// A directional light (the sun): parallel rays, no attenuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// Unit vector from surfaces towards the light.
    pub direction: Vec3,
    /// Diffuse intensity per channel.
    pub colour: Vec3,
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
    /// The key light.
    pub light: DirectionalLight,
    /// Ambient intensity per channel.
    pub ambient: Vec3,
    /// Clear colour (RGBA, 0..1).
    pub background: [f32; 4],
}
