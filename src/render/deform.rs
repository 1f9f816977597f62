//! Skinning and morph targets on the GPU: the scene's per-vertex joints and weights and its
//! per-target deltas in two storage buffers (uploaded once), and each frame's joint
//! matrices and morph weights in two more (written before the frame). The vertex shader
//! finds an object's data through the offsets in its [`ObjectDeform`].

use glam::Vec3;

use super::layouts::{ObjectDeform, f32_bytes};
use crate::error::{Error, FrameCapacity, Result};
use crate::gpu::{Buffer, BufferMemory, BufferUsage, GpuContext};
use crate::scene::{MAX_JOINTS, Mesh, Scene};

/// The most joint matrices one frame holds, all skinned objects together.
pub const MAX_FRAME_JOINTS: usize = 16 * MAX_JOINTS;
/// The most morph weights one frame holds, all morphed objects together.
pub const MAX_FRAME_WEIGHTS: usize = 4096;

/// Bytes of one skin vertex (`SkinVertex` in frame.glsl).
const SKIN_VERTEX: usize = 48;
/// Bytes of one morph delta (`MorphDelta` in frame.glsl).
const MORPH_DELTA: usize = 48;

/// Where one mesh's data lies in the scene's deformation buffers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct MeshDeform {
    /// First vertex in the skin buffer (meaningful with a skin).
    skin_first: u32,
    /// Whether the mesh is skinned.
    skinned: bool,
    /// First delta in the morph buffer.
    morph_first: u32,
    /// Its morph targets.
    morph_count: u32,
    /// Its vertices.
    vertices: u32,
}

/// The scene's skin vertices and morph deltas.
pub struct SceneDeform {
    pub(crate) skins: Buffer,
    pub(crate) morphs: Buffer,
    meshes: Vec<MeshDeform>,
}

fn skin_bytes(mesh: &Mesh, out: &mut Vec<u8>) {
    let Some(skin) = &mesh.skin else { return };
    for (j, w) in skin.joints.iter().zip(&skin.weights) {
        for pair in j.chunks_exact(2) {
            out.extend((u32::from(pair[0]) | (u32::from(pair[1]) << 16)).to_ne_bytes());
        }
        out.extend(f32_bytes(w.iter().copied()));
    }
}

fn morph_bytes(mesh: &Mesh, out: &mut Vec<u8>) {
    let n = mesh.vertices.len();
    for target in &mesh.morph_targets {
        let get = |v: &[Vec3], i: usize| v.get(i).copied().unwrap_or(Vec3::ZERO);
        for i in 0..n {
            for d in [
                get(&target.positions, i),
                get(&target.normals, i),
                get(&target.tangents, i),
            ] {
                out.extend(f32_bytes(d.extend(0.0).to_array()));
            }
        }
    }
}

impl SceneDeform {
    /// Uploads the skins and morph targets of `scene`'s meshes.
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self> {
        let (mut skins, mut morphs) = (Vec::new(), Vec::new());
        let mut meshes = Vec::new();
        for mesh in &scene.meshes {
            let entry = MeshDeform {
                skin_first: (skins.len() / SKIN_VERTEX) as u32,
                skinned: mesh.skin.is_some(),
                morph_first: (morphs.len() / MORPH_DELTA) as u32,
                morph_count: mesh.morph_targets.len() as u32,
                vertices: mesh.vertices.len() as u32,
            };
            skin_bytes(mesh, &mut skins);
            morph_bytes(mesh, &mut morphs);
            meshes.push(entry);
        }
        // Vulkan has no empty buffers.
        for bytes in [&mut skins, &mut morphs] {
            if bytes.is_empty() {
                bytes.resize(48, 0);
            }
        }
        Ok(Self {
            skins: Buffer::with_data(ctx, "skin vertices", &skins, BufferUsage::STORAGE)?,
            morphs: Buffer::with_data(ctx, "morph deltas", &morphs, BufferUsage::STORAGE)?,
            meshes,
        })
    }
}

/// This frame's joint matrices and morph weights.
pub struct FrameDeform {
    pub(crate) joints: Buffer,
    pub(crate) weights: Buffer,
}

impl FrameDeform {
    /// Host-visible buffers for [`MAX_FRAME_JOINTS`] joints and [`MAX_FRAME_WEIGHTS`]
    /// weights.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let upload =
            |name: &str, size: u64| Buffer::new(ctx, name, size, BufferUsage::STORAGE, BufferMemory::Upload);
        Ok(Self {
            joints: upload("joint matrices", MAX_FRAME_JOINTS as u64 * 64)?,
            weights: upload("morph weights", MAX_FRAME_WEIGHTS as u64 * 4)?,
        })
    }

    /// Writes `scene`'s deformations and returns each object's offsets (`mesh_of(object)`
    /// tells which of `scene_deform`'s meshes it draws, `None` for a copy without
    /// deformation data).
    pub(crate) fn write(
        &mut self,
        scene: &Scene,
        scene_deform: &SceneDeform,
        mesh_of: impl Fn(usize) -> Option<usize>,
    ) -> Result<Vec<ObjectDeform>> {
        let mut out = vec![ObjectDeform::default(); scene.objects.len()];
        let (mut joints, mut weights) = (Vec::new(), Vec::new());
        for d in &scene.deformations {
            let Some(mesh) = mesh_of(d.object) else { continue };
            let m = scene_deform.meshes[mesh];
            let o = &mut out[d.object];
            if m.skinned && !d.joint_matrices.is_empty() {
                o.joint_first = (joints.len() / 64) as u32;
                o.joint_count = d.joint_matrices.len() as u32;
                o.skin_first = m.skin_first;
                for j in &d.joint_matrices {
                    joints.extend(f32_bytes(j.to_cols_array()));
                }
            }
            if m.morph_count > 0 {
                o.morph_count = m.morph_count;
                o.morph_first = m.morph_first;
                o.morph_vertices = m.vertices;
                o.weight_first = (weights.len() / 4) as u32;
                let w: Vec<f32> = (0..m.morph_count as usize)
                    .map(|t| d.morph_weights.get(t).copied().unwrap_or(0.0))
                    .collect();
                weights.extend(f32_bytes(w));
            }
        }
        for (capacity, needed, limit) in [
            (FrameCapacity::JointMatrices, joints.len() / 64, MAX_FRAME_JOINTS),
            (FrameCapacity::MorphWeights, weights.len() / 4, MAX_FRAME_WEIGHTS),
        ] {
            if needed > limit {
                return Err(Error::OverFrameCapacity {
                    what: "scene",
                    capacity,
                    needed,
                    limit,
                });
            }
        }
        self.joints.write(0, &joints);
        self.weights.write(0, &weights);
        Ok(out)
    }
}
