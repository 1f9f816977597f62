//! CPU mirrors of the shader blocks in `glsl/include/frame.glsl` and
//! `glsl/include/lighting.glsl` (std430), each written field by field at the offset the GLSL
//! layout gives it.

use glam::{Mat3, Mat4, Vec3, Vec4};

use crate::scene::{
    AlphaMode, CombineOp, EnvironmentLookup, Light, LightKind, Material, SpotFalloff, UvTransform,
};

/// Little helper that appends std430 fields and checks offsets as it goes.
pub(super) struct Std430 {
    bytes: Vec<u8>,
    /// Where this block starts in `bytes` (blocks may be appended to earlier ones).
    base: usize,
}

impl Std430 {
    pub(super) fn new() -> Self {
        Self::appending(Vec::new())
    }

    /// A block appended to `bytes`, its offsets counted from their end.
    pub(super) fn appending(bytes: Vec<u8>) -> Self {
        let base = bytes.len();
        Self { bytes, base }
    }

    pub(super) fn at(&mut self, offset: usize) -> &mut Self {
        assert_eq!(self.bytes.len() - self.base, offset, "std430 field offset");
        self
    }

    pub(super) fn f32s(&mut self, values: impl IntoIterator<Item = f32>) -> &mut Self {
        for v in values {
            self.bytes.extend(v.to_ne_bytes());
        }
        self
    }

    pub(super) fn u32s(&mut self, values: impl IntoIterator<Item = u32>) -> &mut Self {
        for v in values {
            self.bytes.extend(v.to_ne_bytes());
        }
        self
    }

    pub(super) fn mat4(&mut self, m: Mat4) -> &mut Self {
        self.f32s(m.to_cols_array())
    }

    /// The bytes, this block's last (`size` of them).
    pub(super) fn finish(&mut self, size: usize) -> Vec<u8> {
        assert_eq!(self.bytes.len() - self.base, size, "std430 block size");
        std::mem::take(&mut self.bytes)
    }
}

/// One view (`View` in frame.glsl): 160 bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpuView {
    /// World to clip.
    pub view_proj: Mat4,
    /// World to view.
    pub view: Mat4,
    /// The eye in world space.
    pub eye: Vec3,
    /// World-space plane `(n, d)`: points with `n·p + d < 0` are clipped; `None`: no clip.
    pub clip_plane: Option<Vec4>,
}

impl GpuView {
    /// Bytes of one view.
    pub const SIZE: u64 = 160;

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        Std430::new()
            .at(0)
            .mat4(self.view_proj)
            .at(64)
            .mat4(self.view)
            .at(128)
            .f32s(self.eye.to_array())
            .at(140)
            .u32s([u32::from(self.clip_plane.is_some())])
            .at(144)
            .f32s(self.clip_plane.unwrap_or(Vec4::ZERO).to_array())
            .finish(Self::SIZE as usize)
    }
}

/// One placed object (`Object` in frame.glsl): 160 bytes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GpuObject {
    /// Model to world.
    pub model: Mat4,
    /// Where its deformation lies.
    pub deform: ObjectDeform,
}

/// Where an object's skin and morph data lie in the scene's and the frame's buffers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ObjectDeform {
    /// First of its joint matrices in the frame's joint buffer.
    pub joint_first: u32,
    /// Its joints (0: not skinned).
    pub joint_count: u32,
    /// Its mesh's first vertex in the scene's skin buffer.
    pub skin_first: u32,
    /// Its mesh's morph targets (0: none).
    pub morph_count: u32,
    /// Its mesh's first delta in the scene's morph buffer.
    pub morph_first: u32,
    /// Vertices per target.
    pub morph_vertices: u32,
    /// First of its weights in the frame's weight buffer.
    pub weight_first: u32,
}

impl GpuObject {
    /// Bytes of one object.
    pub const SIZE: u64 = 160;

    /// The block's bytes: the model matrix, the inverse transpose of its upper 3×3
    /// (normals stay perpendicular under non-uniform scale; made once here, not per vertex),
    /// and the deformation's offsets.
    pub fn to_bytes(&self) -> Vec<u8> {
        self.append_to(Vec::with_capacity(Self::SIZE as usize))
    }

    /// `bytes` with this object's block appended: a frame writes all its objects into one
    /// vector, without a vector of each.
    pub fn append_to(&self, bytes: Vec<u8>) -> Vec<u8> {
        let normal = Mat4::from_mat3(Mat3::from_mat4(self.model).inverse().transpose());
        let d = self.deform;
        Std430::appending(bytes)
            .at(0)
            .mat4(self.model)
            .at(64)
            .mat4(normal)
            .at(128)
            .u32s([
                d.joint_first,
                d.joint_count,
                d.skin_first,
                d.morph_count,
                d.morph_first,
                d.morph_vertices,
                d.weight_first,
                0,
            ])
            .finish(Self::SIZE as usize)
    }
}

/// The shader's code for a combine op (`glsl/include/combine.glsl`).
fn op_code(op: CombineOp) -> u32 {
    match op {
        CombineOp::Modulate => 0,
        CombineOp::Decal => 1,
        CombineOp::Add => 2,
        CombineOp::Replace => 3,
    }
}

/// One material as the shaders read it (`Material` in frame.glsl, std430): 528 bytes of
/// named fields.
pub struct GpuMaterial;

/// A texture transform as two rows of `uv' = M·uv + t`, the UV set in the first row's w.
fn uv_rows(t: &UvTransform) -> [f32; 8] {
    let (s, c) = t.rotation.sin_cos();
    [
        c * t.scale.x,
        s * t.scale.y,
        t.offset.x,
        f32::from(t.uv_set),
        -s * t.scale.x,
        c * t.scale.y,
        t.offset.y,
        0.0,
    ]
}

impl GpuMaterial {
    /// Bytes of one material.
    pub const SIZE: u64 = 528;

    /// The shader's code for an alpha mode (`ALPHA_*` in frame.glsl) and its cutoff.
    fn alpha(mode: AlphaMode) -> (u32, f32) {
        match mode {
            AlphaMode::Opaque => (0, 0.5),
            AlphaMode::Mask(cutoff) => (1, cutoff),
            AlphaMode::Blend => (2, 0.5),
        }
    }

    /// `material`'s block.
    pub fn bytes(material: &Material) -> Vec<u8> {
        let mut stage_op = [0; 3];
        let mut stage_uv_set = [0; 3];
        for (k, stage) in material.stages.iter().take(3).enumerate() {
            stage_op[k] = op_code(stage.op);
            stage_uv_set[k] = u32::from(stage.uv_set);
        }
        let environment_lookup = if material.reflectivity > 0.0 || material.ior.is_some() {
            match material.environment_lookup {
                EnvironmentLookup::Cube => 1,
                EnvironmentLookup::Sphere => 2,
            }
        } else {
            0
        };
        let (alpha_mode, alpha_cutoff) = Self::alpha(material.alpha);
        let t = &material.uv_transforms;
        let coat = &material.clearcoat;
        let mut block = Std430::new();
        block
            .at(0)
            .f32s(material.base_colour.to_array())
            .at(16)
            .f32s(material.specular.to_array())
            .f32s([material.shininess])
            .at(32)
            .f32s(material.emission.to_array())
            .u32s([material.stages.len().min(3) as u32])
            .at(48)
            .u32s(stage_op)
            .at(60)
            .u32s(stage_uv_set)
            .at(72)
            .u32s([
                u32::from(material.gloss_map.is_some()),
                u32::from(material.emission_map.is_some()),
                u32::from(material.normal_map.is_some()),
                u32::from(material.fogged),
                alpha_mode,
            ])
            .f32s([
                alpha_cutoff,
                material.metallic,
                material.roughness,
                material.ior.unwrap_or(0.0),
                material.reflectivity,
            ])
            .at(112)
            .u32s([environment_lookup])
            .f32s([material.environment_blur])
            .u32s([
                u32::from(material.metallic_roughness_map.is_some()),
                u32::from(material.occlusion_map.is_some()),
            ])
            .at(128)
            .f32s([material.occlusion_strength, material.normal_scale])
            .u32s([u32::from(material.double_sided)])
            .f32s([material.dielectric_f0])
            .at(144)
            .f32s(material.dielectric_specular.colour.to_array())
            .f32s([material.dielectric_specular.weight])
            .u32s([
                u32::from(material.dielectric_specular.weight_map.is_some()),
                u32::from(material.dielectric_specular.colour_map.is_some()),
                0,
                0,
            ])
            .at(176)
            .f32s([coat.factor, coat.roughness, coat.normal_scale])
            .u32s([
                u32::from(coat.factor_map.is_some()),
                u32::from(coat.roughness_map.is_some()),
                u32::from(coat.normal_map.is_some()),
                0,
                0,
            ])
            .at(208);
        for uv in [
            &t.base,
            &t.metallic_roughness,
            &t.normal,
            &t.occlusion,
            &t.emission,
            &t.specular,
            &t.specular_colour,
            &t.clearcoat,
            &t.clearcoat_roughness,
            &t.clearcoat_normal,
        ] {
            block.f32s(uv_rows(uv));
        }
        block.finish(Self::SIZE as usize)
    }
}

/// The light buffer: a count, then [`GpuLight`]s from offset 16.
pub struct GpuLights;

impl GpuLights {
    /// Bytes before the first light.
    pub const HEADER: u64 = 16;

    /// The buffer's bytes for `lights`.
    pub fn bytes(lights: &[Light]) -> Vec<u8> {
        let mut bytes = Std430::new()
            .u32s([lights.len() as u32, 0, 0, 0])
            .finish(Self::HEADER as usize);
        for light in lights {
            bytes.extend(GpuLight::bytes(light));
        }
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
        Std430::new()
            .at(0)
            .f32s(position.extend(kind).to_array())
            .at(16)
            .f32s(direction.extend(exponent).to_array())
            .at(32)
            .f32s(light.colour.extend(0.0).to_array())
            .at(48)
            .f32s([
                attenuation.constant,
                attenuation.linear,
                attenuation.quadratic,
                0.0,
            ])
            .at(64)
            .f32s([cone[0], cone[1], light.range.unwrap_or(0.0), 0.0])
            .finish(Self::SIZE as usize)
    }
}

/// The mesh shaders' push constants (`Draw` in `glsl/include/draw.glsl`): indices only, 8
/// bytes. The object is not here: the instance index
/// ([`Recorder::draw_indexed_instances`](crate::gpu::Recorder::draw_indexed_instances)) is a
/// place in the scene's draw list, which names it, so the objects of one mesh and material are
/// one instanced draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawIndices {
    /// Into the material buffer.
    pub material: u32,
    /// Into the view buffer.
    pub view: u32,
}

impl DrawIndices {
    /// Push-constant bytes.
    pub const SIZE: u32 = 8;
    // Push constants carry indices only: at most 64 bytes.
    const _FITS: () = assert!(Self::SIZE <= 64);

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        Std430::new()
            .u32s([self.material, self.view])
            .finish(Self::SIZE as usize)
    }
}

/// Any `f32` sequence as bytes (vertex data).
pub fn f32_bytes(floats: impl IntoIterator<Item = f32>) -> Vec<u8> {
    floats.into_iter().flat_map(f32::to_ne_bytes).collect()
}

/// Vertex positions as tightly packed `vec3`s.
pub fn vec3_bytes(points: impl IntoIterator<Item = Vec3>) -> Vec<u8> {
    f32_bytes(points.into_iter().flat_map(|p| p.to_array()))
}

/// `u32` indices as bytes.
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_have_their_glsl_sizes_and_offsets() {
        // Each `to_bytes` asserts its offsets and size as it writes.
        let view = GpuView {
            view_proj: Mat4::IDENTITY,
            view: Mat4::IDENTITY,
            eye: Vec3::ONE,
            clip_plane: Some(Vec4::Y),
        };
        assert_eq!(view.to_bytes().len() as u64, GpuView::SIZE);
        let object = GpuObject {
            model: Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0)),
            deform: ObjectDeform::default(),
        };
        let bytes = object.to_bytes();
        assert_eq!(bytes.len() as u64, GpuObject::SIZE);
        // The normal matrix of a stretch by 2 along x halves x.
        let normal_xx = f32::from_ne_bytes(bytes[64..68].try_into().unwrap());
        assert!((normal_xx - 0.5).abs() < 1e-6);
        let material = GpuMaterial::bytes(&Material::coloured(Vec4::ONE));
        assert_eq!(material.len() as u64, GpuMaterial::SIZE);
        let light = Light {
            name: "l".into(),
            colour: Vec3::ONE,
            kind: LightKind::Ambient,
            range: None,
        };
        assert_eq!(GpuLight::bytes(&light).len() as u64, GpuLight::SIZE);
        assert_eq!(
            GpuLights::bytes(&[light.clone(), light]).len() as u64,
            GpuLights::HEADER + 2 * GpuLight::SIZE
        );
        let push = DrawIndices { material: 2, view: 3 };
        assert_eq!(push.to_bytes().len() as u32, DrawIndices::SIZE);
    }
}
