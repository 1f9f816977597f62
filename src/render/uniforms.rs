//! CPU mirrors of the shader interface blocks in `glsl/include/frame.glsl` and
//! `glsl/include/lighting.glsl`.

use glam::{Mat4, Vec3, Vec4};

use crate::scene::{CombineOp, Light, LightKind, Material, SpotFalloff};

/// The `Frame` uniform block (std140): 96 bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameUniforms {
    /// World-to-clip.
    pub view_proj: Mat4,
    /// Camera position.
    pub eye: Vec3,
    /// Lights in the light buffer.
    pub light_count: u32,
}

/// The `Draw` push-constant block (std430): 128 bytes, the most Vulkan guarantees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawPushConstants {
    /// Model-to-world.
    pub model: Mat4,
    /// RGBA multiplier.
    pub base_colour: Vec4,
    /// Specular colour.
    pub specular: Vec3,
    /// Specular exponent m.
    pub shininess: f32,
    /// Stage count (with bit 8 set for a gloss map and bit 9 for an emission map), then each
    /// stage as `op | uv_set << 4`.
    pub stages: [i32; 4],
    /// Emitted colour.
    pub emission: Vec3,
    /// Whether the material's normal map perturbs the normal.
    pub normal_mapped: bool,
}

/// The shader's code for a combine op (`glsl/include/combine.glsl`).
fn op_code(op: CombineOp) -> i32 {
    match op {
        CombineOp::Modulate => 0,
        CombineOp::Decal => 1,
        CombineOp::Add => 2,
        CombineOp::Replace => 3,
    }
}

fn floats_to_bytes(floats: impl IntoIterator<Item = f32>) -> Vec<u8> {
    floats.into_iter().flat_map(f32::to_ne_bytes).collect()
}

impl FrameUniforms {
    /// Size of the block in bytes.
    pub const SIZE: u64 = 96;

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut bytes = floats_to_bytes(
            self.view_proj
                .to_cols_array()
                .into_iter()
                .chain(self.eye.extend(1.0).to_array()),
        );
        for v in [self.light_count, 0, 0, 0] {
            bytes.extend(v.to_ne_bytes());
        }
        bytes
    }
}

impl DrawPushConstants {
    /// Size of the block in bytes.
    pub const SIZE: u32 = 128;

    /// The constants for drawing `material` with `model` (at most [`crate::scene::MAX_STAGES`]
    /// stages are packed; the renderer refuses more).
    pub fn new(model: Mat4, material: &Material) -> Self {
        let flags =
            i32::from(material.gloss_map.is_some()) << 8 | i32::from(material.emission_map.is_some()) << 9;
        let mut stages = [material.stages.len().min(3) as i32 | flags, 0, 0, 0];
        for (slot, stage) in stages[1..].iter_mut().zip(&material.stages) {
            *slot = op_code(stage.op) | i32::from(stage.uv_set) << 4;
        }
        Self {
            model,
            base_colour: material.base_colour,
            specular: material.specular,
            shininess: material.shininess,
            stages,
            emission: material.emission,
            normal_mapped: material.normal_map.is_some(),
        }
    }

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut bytes = floats_to_bytes(
            self.model
                .to_cols_array()
                .into_iter()
                .chain(self.base_colour.to_array())
                .chain(self.specular.extend(self.shininess).to_array()),
        );
        bytes.extend(self.stages.iter().flat_map(|v| v.to_ne_bytes()));
        bytes.extend(floats_to_bytes(
            self.emission
                .extend(if self.normal_mapped { 1.0 } else { 0.0 })
                .to_array(),
        ));
        bytes
    }
}

/// One light in the light buffer (std430): 80 bytes.
pub struct GpuLight;

impl GpuLight {
    /// Size of one light in bytes.
    pub const SIZE: u64 = 80;

    /// The light's bytes, in `glsl/include/lighting.glsl`'s `Light` layout.
    pub fn bytes(light: &Light) -> Vec<u8> {
        let none = crate::scene::Attenuation::NONE;
        let (kind, position, direction, exponent, attenuation, cone) = match light.kind {
            LightKind::Ambient => (0.0, Vec3::ZERO, Vec3::ZERO, 0.0, none, [0.0, 0.0]),
            LightKind::Directional { direction } => (1.0, Vec3::ZERO, direction, 0.0, none, [0.0, 0.0]),
            LightKind::Point {
                position,
                attenuation,
            } => (2.0, position, Vec3::ZERO, 0.0, attenuation, [0.0, 0.0]),
            LightKind::Spot {
                position,
                direction,
                falloff: SpotFalloff::Exponent(p),
                attenuation,
            } => (3.0, position, direction, p, attenuation, [0.0, 0.0]),
            LightKind::Spot {
                position,
                direction,
                falloff: SpotFalloff::Cone { inner, outer },
                attenuation,
            } => (
                4.0,
                position,
                direction,
                0.0,
                attenuation,
                [inner.cos(), outer.cos()],
            ),
        };
        floats_to_bytes([
            position.x,
            position.y,
            position.z,
            kind,
            direction.x,
            direction.y,
            direction.z,
            exponent,
            light.colour.x,
            light.colour.y,
            light.colour.z,
            0.0,
            attenuation.constant,
            attenuation.linear,
            attenuation.quadratic,
            0.0,
            cone[0],
            cone[1],
            0.0,
            0.0,
        ])
    }
}

/// Vertex positions as tightly packed `vec3`s.
pub(crate) fn vec3_bytes(points: impl IntoIterator<Item = glam::Vec3>) -> Vec<u8> {
    floats_to_bytes(points.into_iter().flat_map(|p| p.to_array()))
}

/// Any `f32` sequence as bytes (vertex data).
pub(crate) fn f32_bytes(floats: impl IntoIterator<Item = f32>) -> Vec<u8> {
    floats_to_bytes(floats)
}

/// `u32` indices as bytes.
pub(crate) fn u32_bytes(values: &[u32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_ne_bytes()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_sizes_match_the_glsl_layouts() {
        let frame = FrameUniforms {
            view_proj: Mat4::IDENTITY,
            eye: Vec3::ZERO,
            light_count: 3,
        };
        assert_eq!(frame.to_bytes().len() as u64, FrameUniforms::SIZE);
        let draw = DrawPushConstants::new(Mat4::IDENTITY, &Material::coloured(Vec4::ONE));
        assert_eq!(draw.to_bytes().len() as u32, DrawPushConstants::SIZE);
        let light = Light {
            name: "l".into(),
            colour: Vec3::ONE,
            kind: LightKind::Ambient,
        };
        assert_eq!(GpuLight::bytes(&light).len() as u64, GpuLight::SIZE);
    }
}
