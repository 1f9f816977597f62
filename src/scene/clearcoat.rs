//! A clear coat over a PBR material (glTF's `KHR_materials_clearcoat`): a thin, smooth or
//! rough dielectric layer (F0 0.04, an index of refraction of 1.5) with a normal of its own,
//! reflecting by its GGX lobe and weighting the material under it by what it lets through.

/// The coat of a [`ShadingModel::Pbr`](super::ShadingModel) material. With `factor` 0 (the
/// default) there is none and nothing of it is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearcoat {
    /// `clearcoatFactor`, 0 to 1: how much of the surface is coated.
    pub factor: f32,
    /// `clearcoatTexture`: scales `factor` by its red channel (linear).
    pub factor_map: Option<usize>,
    /// `clearcoatRoughnessFactor`, 0 to 1: the coat's perceptual roughness (clamped to the
    /// shader's minimum, as the base's is).
    pub roughness: f32,
    /// `clearcoatRoughnessTexture`: scales `roughness` by its green channel (linear).
    pub roughness_map: Option<usize>,
    /// `clearcoatNormalTexture`: the coat's own tangent-space normal map (linear). Without
    /// one the coat takes the geometry's normal, not the base's normal map.
    pub normal_map: Option<usize>,
    /// Scales the coat's normal map's x and y (`clearcoatNormalTexture.scale`).
    pub normal_scale: f32,
}

impl Clearcoat {
    /// No coat.
    pub const NONE: Self = Self {
        factor: 0.0,
        factor_map: None,
        roughness: 0.0,
        roughness_map: None,
        normal_map: None,
        normal_scale: 1.0,
    };
}

impl Default for Clearcoat {
    fn default() -> Self {
        Self::NONE
    }
}
