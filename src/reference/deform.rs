//! Twin of the mesh vertex shader's deformation (`glsl/mesh.vert`): morph targets add their
//! weighted deltas to position, normal and tangent, then the skin blends up to eight joint
//! matrices by the vertex's weights (glTF's skinning equation, in the object's space).

use glam::{Mat3, Mat4, Vec4};

use crate::scene::{Deformation, Mesh};

/// The weighted sum of `joints` by `weights` (zero weights skipped; an index past the last
/// joint reads the last, as the shader does).
pub fn skin_matrix(joints: &[u16; 8], weights: &[f32; 8], matrices: &[Mat4]) -> Mat4 {
    let mut skin = Mat4::ZERO;
    for k in 0..8 {
        if weights[k] > 0.0 {
            let joint = (joints[k] as usize).min(matrices.len() - 1);
            skin += matrices[joint] * weights[k];
        }
    }
    skin
}

/// `mesh` with `deformation` applied to every vertex: a static mesh (no skin, no morph
/// targets) that draws as the deformed one does.
pub fn deform(mesh: &Mesh, deformation: &Deformation) -> Mesh {
    let mut out = mesh.clone();
    let mut tangents = mesh.tangents.clone();
    for (i, v) in out.vertices.iter_mut().enumerate() {
        let (mut position, mut normal) = (v.position, v.normal);
        let mut tangent = tangents.as_ref().map(|t| t[i].truncate());
        for (target, &w) in mesh.morph_targets.iter().zip(&deformation.morph_weights) {
            if let Some(d) = target.positions.get(i) {
                position += w * *d;
            }
            if let Some(d) = target.normals.get(i) {
                normal += w * *d;
            }
            if let (Some(t), Some(d)) = (tangent.as_mut(), target.tangents.get(i)) {
                *t += w * *d;
            }
        }
        let skin = match (&mesh.skin, deformation.joint_matrices.is_empty()) {
            (Some(s), false) => skin_matrix(&s.joints[i], &s.weights[i], &deformation.joint_matrices),
            _ => Mat4::IDENTITY,
        };
        let linear = Mat3::from_mat4(skin);
        v.position = skin.transform_point3(position);
        // The shader normalizes after interpolation; the direction is what matters.
        v.normal = (linear * normal).normalize_or_zero();
        if let (Some(all), Some(t)) = (tangents.as_mut(), tangent) {
            let w = all[i].w;
            all[i] = Vec4::from(((linear * t).normalize_or_zero(), w));
        }
    }
    out.tangents = tangents;
    out.skin = None;
    out.morph_targets.clear();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{MeshSkin, MorphTarget};
    use glam::Vec3;

    #[test]
    fn weights_blend_joints_and_targets_add() {
        let mut mesh = Mesh::plane(2.0, 1.0);
        let n = mesh.vertices.len();
        mesh.skin = Some(MeshSkin {
            joints: vec![[0, 1, 0, 0, 0, 0, 0, 0]; n],
            weights: vec![[0.25, 0.75, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]; n],
        });
        mesh.morph_targets = vec![MorphTarget {
            positions: vec![Vec3::Y; n],
            ..Default::default()
        }];
        let d = Deformation {
            object: 0,
            joint_matrices: vec![Mat4::IDENTITY, Mat4::from_translation(Vec3::new(4.0, 0.0, 0.0))],
            morph_weights: vec![0.5],
        };
        let out = deform(&mesh, &d);
        for (a, b) in mesh.vertices.iter().zip(&out.vertices) {
            let expected = a.position + Vec3::new(3.0, 0.5, 0.0);
            assert!(
                (b.position - expected).length() < 1e-6,
                "{} vs {expected}",
                b.position
            );
        }
        assert!(out.skin.is_none() && out.morph_targets.is_empty());
    }
}
