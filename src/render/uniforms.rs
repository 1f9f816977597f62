//! CPU mirrors of the shader interface blocks in `glsl/include/frame.glsl`.

use glam::{Mat4, Vec4};

/// The `Frame` uniform block (std140): 112 bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameUniforms {
    /// World-to-clip.
    pub view_proj: Mat4,
    /// xyz: unit vector towards the light.
    pub light_direction: Vec4,
    /// rgb: light intensity.
    pub light_colour: Vec4,
    /// rgb: ambient intensity.
    pub ambient: Vec4,
}

/// The `Draw` push-constant block (std430): 80 bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawPushConstants {
    /// Model-to-world.
    pub model: Mat4,
    /// RGBA multiplier.
    pub base_colour: Vec4,
}

fn floats_to_bytes(floats: impl IntoIterator<Item = f32>) -> Vec<u8> {
    floats.into_iter().flat_map(f32::to_ne_bytes).collect()
}

impl FrameUniforms {
    /// Size of the block in bytes.
    pub const SIZE: u64 = 112;

    /// The block's bytes: every member is 16-byte aligned already, so std140 adds no padding.
    pub fn to_bytes(&self) -> Vec<u8> {
        let v = [self.light_direction, self.light_colour, self.ambient];
        floats_to_bytes(
            self.view_proj
                .to_cols_array()
                .into_iter()
                .chain(v.iter().flat_map(|v| v.to_array())),
        )
    }
}

impl DrawPushConstants {
    /// Size of the block in bytes.
    pub const SIZE: u32 = 80;

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        floats_to_bytes(
            self.model
                .to_cols_array()
                .into_iter()
                .chain(self.base_colour.to_array()),
        )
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
            light_direction: Vec4::X,
            light_colour: Vec4::ONE,
            ambient: Vec4::ZERO,
        };
        assert_eq!(frame.to_bytes().len() as u64, FrameUniforms::SIZE);
        let draw = DrawPushConstants {
            model: Mat4::IDENTITY,
            base_colour: Vec4::ONE,
        };
        assert_eq!(draw.to_bytes().len() as u32, DrawPushConstants::SIZE);
    }
}
