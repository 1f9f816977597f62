//! What the CPU writes into the shader blocks of `glsl/include/frame.glsl` and
//! `glsl/include/lighting.glsl`: each block is the `Pod` struct build.rs generates from the
//! shaders' SPIR-V ([`interface::mesh`](super::interface::mesh)), so its offsets and size are
//! the shaders' own, and a field added in GLSL fails to compile here until it is written.

use glam::{Mat3, Mat4, Vec3, Vec4};

use super::interface::mesh as glsl;
use crate::scene::{
    AlphaMode, CombineOp, EnvironmentLookup, Light, LightKind, Material, SpotFalloff, UvTransform,
};

/// One view (`View` in frame.glsl).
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
    pub const SIZE: u64 = glsl::View::SIZE as u64;

    /// The block.
    pub fn block(&self) -> glsl::View {
        glsl::View {
            view_proj: self.view_proj.to_cols_array_2d(),
            view: self.view.to_cols_array_2d(),
            eye: self.eye.to_array(),
            clip_enabled: u32::from(self.clip_plane.is_some()),
            clip_plane: self.clip_plane.unwrap_or(Vec4::ZERO).to_array(),
        }
    }

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        bytemuck::bytes_of(&self.block()).to_vec()
    }
}

/// One placed object (`Object` in frame.glsl).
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
    pub const SIZE: u64 = glsl::Object::SIZE as u64;

    /// The block's bytes: the model matrix, the inverse transpose of its upper 3×3
    /// (normals stay perpendicular under non-uniform scale; made once here, not per vertex),
    /// and the deformation's offsets.
    pub fn to_bytes(&self) -> Vec<u8> {
        self.append_to(Vec::with_capacity(Self::SIZE as usize))
    }

    /// `bytes` with this object's block appended: a frame writes all its objects into one
    /// vector, without a vector of each.
    pub fn append_to(&self, mut bytes: Vec<u8>) -> Vec<u8> {
        let normal = Mat4::from_mat3(Mat3::from_mat4(self.model).inverse().transpose());
        let d = self.deform;
        let block = glsl::Object {
            model: self.model.to_cols_array_2d(),
            normal_matrix: normal.to_cols_array_2d(),
            joint_first: d.joint_first,
            joint_count: d.joint_count,
            skin_first: d.skin_first,
            morph_count: d.morph_count,
            morph_first: d.morph_first,
            morph_vertices: d.morph_vertices,
            weight_first: d.weight_first,
            pad: 0,
        };
        bytes.extend_from_slice(bytemuck::bytes_of(&block));
        bytes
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

/// One material as the shaders read it (`Material` in frame.glsl, std430): named fields.
pub struct GpuMaterial;

/// A texture transform as two rows of `uv' = M·uv + t`, the UV set in the first row's w.
fn uv_rows(t: &UvTransform) -> glsl::UvTransform {
    let (s, c) = t.rotation.sin_cos();
    glsl::UvTransform {
        row0: [c * t.scale.x, s * t.scale.y, t.offset.x, f32::from(t.uv_set)],
        row1: [-s * t.scale.x, c * t.scale.y, t.offset.y, 0.0],
    }
}

impl GpuMaterial {
    /// Bytes of one material.
    pub const SIZE: u64 = glsl::Material::SIZE as u64;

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
        let specular = &material.dielectric_specular;
        let coat = &material.clearcoat;
        let block = glsl::Material {
            base_colour: material.base_colour.to_array(),
            specular: material.specular.to_array(),
            shininess: material.shininess,
            emission: material.emission.to_array(),
            stage_count: material.stages.len().min(3) as u32,
            stage_op,
            stage_uv_set,
            gloss_mapped: u32::from(material.gloss_map.is_some()),
            emission_mapped: u32::from(material.emission_map.is_some()),
            normal_mapped: u32::from(material.normal_map.is_some()),
            fogged: u32::from(material.fogged),
            alpha_mode,
            alpha_cutoff,
            metallic: material.metallic,
            roughness: material.roughness,
            ior: material.ior.unwrap_or(0.0),
            reflectivity: material.reflectivity,
            environment_lookup,
            environment_blur: material.environment_blur,
            metallic_roughness_mapped: u32::from(material.metallic_roughness_map.is_some()),
            occlusion_mapped: u32::from(material.occlusion_map.is_some()),
            occlusion_strength: material.occlusion_strength,
            normal_scale: material.normal_scale,
            double_sided: u32::from(material.double_sided),
            dielectric_f0: material.dielectric_f0,
            specular_colour: specular.colour.to_array(),
            specular_weight: specular.weight,
            specular_weight_mapped: u32::from(specular.weight_map.is_some()),
            specular_colour_mapped: u32::from(specular.colour_map.is_some()),
            specular_pad: [0; 2],
            clearcoat_factor: coat.factor,
            clearcoat_roughness: coat.roughness,
            clearcoat_normal_scale: coat.normal_scale,
            clearcoat_factor_mapped: u32::from(coat.factor_map.is_some()),
            clearcoat_roughness_mapped: u32::from(coat.roughness_map.is_some()),
            clearcoat_normal_mapped: u32::from(coat.normal_map.is_some()),
            clearcoat_pad: [0; 2],
            base_uv: uv_rows(&t.base),
            metallic_roughness_uv: uv_rows(&t.metallic_roughness),
            normal_uv: uv_rows(&t.normal),
            occlusion_uv: uv_rows(&t.occlusion),
            emission_uv: uv_rows(&t.emission),
            specular_uv: uv_rows(&t.specular),
            specular_colour_uv: uv_rows(&t.specular_colour),
            clearcoat_uv: uv_rows(&t.clearcoat),
            clearcoat_roughness_uv: uv_rows(&t.clearcoat_roughness),
            clearcoat_normal_uv: uv_rows(&t.clearcoat_normal),
        };
        bytemuck::bytes_of(&block).to_vec()
    }
}

/// The light buffer: a count, then [`GpuLight`]s from offset 16.
pub struct GpuLights;

impl GpuLights {
    /// Bytes before the first light.
    pub const HEADER: u64 = glsl::Lights::LIGHTS_OFFSET as u64;

    /// The buffer's bytes for `lights`.
    pub fn bytes(lights: &[Light]) -> Vec<u8> {
        let header = glsl::LightsHeader {
            light_count: lights.len() as u32,
            _pad0: [0; 3],
        };
        let mut bytes = bytemuck::bytes_of(&header).to_vec();
        for light in lights {
            bytes.extend(GpuLight::bytes(light));
        }
        bytes
    }
}

/// One light in the light buffer (std430).
pub struct GpuLight;

impl GpuLight {
    /// Size of one light in bytes.
    pub const SIZE: u64 = glsl::Light::SIZE as u64;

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
        let block = glsl::Light {
            position_kind: position.extend(kind).to_array(),
            direction: direction.extend(exponent).to_array(),
            colour: light.colour.extend(0.0).to_array(),
            attenuation: [
                attenuation.constant,
                attenuation.linear,
                attenuation.quadratic,
                0.0,
            ],
            cone: [cone[0], cone[1], light.range.unwrap_or(0.0), 0.0],
        };
        bytemuck::bytes_of(&block).to_vec()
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
    pub const SIZE: u32 = glsl::PUSH_CONSTANT_SIZE;
    // Push constants carry indices only: at most 64 bytes.
    const _FITS: () = assert!(Self::SIZE <= 64 && Self::SIZE as usize == glsl::Draw::SIZE);

    /// The block's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let block = glsl::Draw {
            material: self.material,
            view: self.view,
        };
        bytemuck::bytes_of(&block).to_vec()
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
