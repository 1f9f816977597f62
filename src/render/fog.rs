//! The frame's fog buffer (`FogData` in `glsl/include/fog.glsl`, std430): a scene's fog with
//! its volumes placed at the frame's time.

use super::interface::mesh as glsl;
use crate::scene::{Fog, FogDistance, FogMode, FogShape, MAX_FOG_VOLUMES};

/// The fog block: a header, then its volumes.
pub struct GpuFog;

impl GpuFog {
    /// Bytes of the header.
    pub const HEADER: u64 = glsl::FogData::VOLUMES_OFFSET as u64;
    /// Bytes of one volume.
    pub const VOLUME: u64 = glsl::FogData::VOLUMES_STRIDE as u64;
    /// Bytes of a buffer holding [`MAX_FOG_VOLUMES`] volumes.
    pub const CAPACITY: u64 = Self::HEADER + MAX_FOG_VOLUMES as u64 * Self::VOLUME;

    /// The block for `fog` at `time` seconds (drifting volumes moved there).
    pub fn bytes(fog: &Fog, time: f32) -> Vec<u8> {
        let (mode, start, end, density) = match fog.mode {
            FogMode::None => (0, 0.0, 1.0, 0.0),
            FogMode::Linear { start, end } => (1, start, end, 0.0),
            FogMode::Exp { density } => (2, 0.0, 1.0, density),
            FogMode::Exp2 { density } => (3, 0.0, 1.0, density),
        };
        let distance = match fog.distance {
            FogDistance::Radial => 0,
            FogDistance::ViewDepth => 1,
        };
        let height = fog.height;
        let volumes = fog.volumes.len().min(MAX_FOG_VOLUMES);
        let header = glsl::FogDataHeader {
            colour: fog.colour.to_array(),
            mode,
            start,
            end,
            density,
            distance,
            height_enabled: u32::from(height.is_some()),
            height_density: height.map_or(0.0, |h| h.density),
            height_falloff: height.map_or(0.0, |h| h.falloff),
            height_base: height.map_or(0.0, |h| h.base),
            height_topped: u32::from(height.is_some_and(|h| h.top.is_some())),
            height_top: height.and_then(|h| h.top).unwrap_or(0.0),
            volume_count: volumes as u32,
            any: u32::from(!fog.is_none()),
        };
        let mut bytes = bytemuck::bytes_of(&header).to_vec();
        for volume in fog.volumes.iter().take(MAX_FOG_VOLUMES) {
            let shape = volume.shape_at(time);
            let code = match shape {
                FogShape::Box { .. } => 0,
                FogShape::Ellipsoid { .. } => 1,
            };
            let block = glsl::FogVolume {
                centre: shape.centre().to_array(),
                shape: code,
                size: shape.size().to_array(),
                density: volume.density,
            };
            bytes.extend_from_slice(bytemuck::bytes_of(&block));
        }
        bytes
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::scene::{FogVolume, HeightFog};

    #[test]
    fn the_block_follows_the_shader_layout() {
        let fog = Fog {
            colour: Vec3::new(0.1, 0.2, 0.3),
            mode: FogMode::Exp2 { density: 0.25 },
            distance: FogDistance::ViewDepth,
            height: Some(HeightFog {
                density: 0.5,
                falloff: 2.0,
                base: -1.0,
                top: Some(4.0),
            }),
            volumes: vec![FogVolume {
                name: "box".into(),
                shape: FogShape::between(Vec3::ZERO, Vec3::new(2.0, 4.0, 6.0)),
                density: 0.75,
                drift: None,
            }],
        };
        let bytes = GpuFog::bytes(&fog, 0.0);
        assert_eq!(bytes.len() as u64, GpuFog::HEADER + GpuFog::VOLUME);
        let word = |i: usize| u32::from_ne_bytes(bytes[i * 4..i * 4 + 4].try_into().unwrap());
        let float = |i: usize| f32::from_bits(word(i));
        assert_eq!((float(0), float(2), word(3)), (0.1, 0.3, 3), "colour, mode");
        assert_eq!((float(6), word(7)), (0.25, 1), "density, distance");
        assert_eq!(
            (word(8), float(9), float(10), float(11)),
            (1, 0.5, 2.0, -1.0),
            "layer"
        );
        assert_eq!(
            (word(12), float(13), word(14), word(15)),
            (1, 4.0, 1, 1),
            "top, count, any"
        );
        assert_eq!(
            (float(16), float(18), word(19)),
            (1.0, 3.0, 0),
            "volume centre, box"
        );
        assert_eq!(
            (float(20), float(22), float(23)),
            (1.0, 3.0, 0.75),
            "half extent, density"
        );
        assert_eq!(word(15), 1);
        assert_eq!(
            u32::from_ne_bytes(GpuFog::bytes(&Fog::none(), 0.0)[60..64].try_into().unwrap()),
            0,
            "no fog: nothing to do"
        );
    }
}
