//! The strength and tint of a PBR material's dielectric reflection (glTF's
//! `KHR_materials_specular`): how much of the base layer's light the dielectric lobe
//! reflects, and its colour at normal incidence, each a factor times an optional map. The
//! metal lobe is not affected.

use glam::Vec3;

/// The dielectric lobe's strength and tint for [`ShadingModel::Pbr`](super::ShadingModel).
/// Its reflectance runs from `min(F0(ior) · colour, 1) · weight` at normal incidence to
/// `weight` at grazing incidence, and the diffuse layer under it keeps `1 − max(F)` of the
/// light (`KHR_materials_specular`'s `fresnel_mix`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DielectricSpecular {
    /// `specularFactor`, 0 to 1: scales the dielectric reflectance at every angle; 0 leaves
    /// only the diffuse layer.
    pub weight: f32,
    /// `specularColorFactor`, linear RGB and at least 0: tints the reflectance at normal
    /// incidence only (grazing reflection stays white). It may exceed 1: its product with
    /// F0 is clamped to 1.
    pub colour: Vec3,
    /// `specularTexture`: scales `weight` by its alpha channel (linear; its RGB is not
    /// read). Looked up with [`MapTransforms::specular`](super::MapTransforms::specular).
    pub weight_map: Option<usize>,
    /// `specularColorTexture`: scales `colour` by its RGB (sRGB-encoded; its alpha is not
    /// read). Looked up with [`MapTransforms::specular_colour`](super::MapTransforms::specular_colour).
    pub colour_map: Option<usize>,
}

impl DielectricSpecular {
    /// Weight 1, untinted: the core glTF material.
    pub const DEFAULT: Self = Self {
        weight: 1.0,
        colour: Vec3::ONE,
        weight_map: None,
        colour_map: None,
    };
}

impl Default for DielectricSpecular {
    fn default() -> Self {
        Self::DEFAULT
    }
}
