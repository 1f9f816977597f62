//! glTF primitives to meshes: the seven primitive modes to triangle, line or point lists,
//! attributes read through [`super::accessor`], flat normals where NORMAL is missing,
//! MikkTSpace tangents where a normal map needs them and TANGENT is missing, skins and
//! morph targets.

use glam::{Vec2, Vec3, Vec4};
use gltf::mesh::Mode;

use super::GltfError;
use super::accessor::{Buffers, read_colours, read_indices, read_vectors};
use crate::scene::Mesh;
use crate::scene::{MeshSkin, MorphTarget, Topology, Vertex, mikktspace_tangents};

/// Converts one primitive; `tangents_wanted` when its material has a normal map.
pub(super) fn primitive_mesh(
    primitive: &gltf::Primitive<'_>,
    buffers: &Buffers<'_>,
    tangents_wanted: bool,
) -> Result<Mesh, GltfError> {
    let attr = |semantic: gltf::Semantic| primitive.get(&semantic);
    // What the mesh made from this primitive takes beyond the accessors' own values (charged
    // as they are read): vertices with skin, tangent and colour (160 bytes each, with the
    // copies made on the way), each morph target's offsets (36), and per index the list,
    // its copy and, for a mesh shaded flat, a vertex of its own (56).
    let vertices = attr(gltf::Semantic::Positions).map_or(0, |a| a.count());
    let indices = primitive.indices().map_or(vertices, |a| a.count());
    let targets = primitive.morph_targets().len();
    buffers
        .budget
        .charge(
            (vertices as u64).saturating_mul(160 + 36 * targets as u64) + (indices as u64).saturating_mul(56),
            || {
                format!(
                    "primitive {}'s mesh ({vertices} vertices, {indices} indices)",
                    primitive.index()
                )
            },
        )
        .map_err(|e| GltfError::Primitive {
            file: buffers.file.to_string(),
            primitive: primitive.index(),
            problem: e.to_string(),
        })?;
    let positions = match attr(gltf::Semantic::Positions) {
        Some(a) => read_vectors::<3>(&a, buffers, "POSITION")?,
        None => {
            return Err(GltfError::Primitive {
                file: buffers.file.to_string(),
                primitive: primitive.index(),
                problem: "it has no POSITION attribute".into(),
            });
        }
    };
    let n = positions.len();
    let same_count = |what: &str, len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(GltfError::Primitive {
                file: buffers.file.to_string(),
                primitive: primitive.index(),
                problem: format!("{what} has {len} elements for {n} positions"),
            })
        }
    };
    let normals = match attr(gltf::Semantic::Normals) {
        Some(a) => Some(read_vectors::<3>(&a, buffers, "NORMAL")?),
        None => None,
    };
    let uv0 = match attr(gltf::Semantic::TexCoords(0)) {
        Some(a) => Some(read_vectors::<2>(&a, buffers, "TEXCOORD_0")?),
        None => None,
    };
    let uv1 = match attr(gltf::Semantic::TexCoords(1)) {
        Some(a) => Some(read_vectors::<2>(&a, buffers, "TEXCOORD_1")?),
        None => None,
    };
    let colours = match attr(gltf::Semantic::Colors(0)) {
        Some(a) => Some(read_colours(&a, buffers)?),
        None => None,
    };
    let tangents = match attr(gltf::Semantic::Tangents) {
        Some(a) => Some(read_vectors::<4>(&a, buffers, "TANGENT")?),
        None => None,
    };
    let mut joints: Vec<[f32; 8]> = Vec::new();
    let mut weights: Vec<[f32; 8]> = Vec::new();
    for set in 0..2u32 {
        let (Some(j), Some(w)) = (
            attr(gltf::Semantic::Joints(set)),
            attr(gltf::Semantic::Weights(set)),
        ) else {
            continue;
        };
        let j = read_vectors::<4>(&j, buffers, "JOINTS")?;
        let w = read_vectors::<4>(&w, buffers, "WEIGHTS")?;
        same_count("JOINTS", j.len())?;
        same_count("WEIGHTS", w.len())?;
        if joints.is_empty() {
            joints = vec![[0.0; 8]; n];
            weights = vec![[0.0; 8]; n];
        }
        let base = set as usize * 4;
        for i in 0..n {
            joints[i][base..base + 4].copy_from_slice(&j[i]);
            weights[i][base..base + 4].copy_from_slice(&w[i]);
        }
    }
    for (what, len) in [
        ("NORMAL", normals.as_ref().map(Vec::len)),
        ("TEXCOORD_0", uv0.as_ref().map(Vec::len)),
        ("TEXCOORD_1", uv1.as_ref().map(Vec::len)),
        ("COLOR_0", colours.as_ref().map(Vec::len)),
        ("TANGENT", tangents.as_ref().map(Vec::len)),
    ] {
        if let Some(len) = len {
            same_count(what, len)?;
        }
    }
    let mut targets = Vec::new();
    for (t, target) in primitive.morph_targets().enumerate() {
        let read = |a: Option<gltf::Accessor<'_>>, what: &str| -> Result<Vec<Vec3>, GltfError> {
            match a {
                None => Ok(Vec::new()),
                Some(a) => {
                    let v = read_vectors::<3>(&a, buffers, &format!("morph target {t} {what}"))?;
                    same_count(&format!("morph target {t} {what}"), v.len())?;
                    Ok(v.into_iter().map(Vec3::from).collect())
                }
            }
        };
        targets.push(MorphTarget {
            positions: read(target.positions(), "POSITION")?,
            normals: read(target.normals(), "NORMAL")?,
            tangents: read(target.tangents(), "TANGENT")?,
        });
    }
    let indices = match primitive.indices() {
        Some(a) => read_indices(&a, buffers)?,
        None => (0..n as u32).collect(),
    };
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(GltfError::Primitive {
            file: buffers.file.to_string(),
            primitive: primitive.index(),
            problem: format!("index {bad} is past its {n} vertices"),
        });
    }
    let whole = match primitive.mode() {
        Mode::Lines => 2,
        Mode::Triangles => 3,
        _ => 1,
    };
    if indices.len() % whole != 0 {
        return Err(GltfError::Primitive {
            file: buffers.file.to_string(),
            primitive: primitive.index(),
            problem: format!(
                "{} indices do not make whole {}: the count must be a multiple of {whole}",
                indices.len(),
                if whole == 2 { "lines" } else { "triangles" }
            ),
        });
    }
    let (topology, indices) = list_indices(primitive.mode(), &indices);
    let vertices: Vec<Vertex> = (0..n)
        .map(|i| Vertex {
            position: Vec3::from(positions[i]),
            normal: normals
                .as_ref()
                .map_or(Vec3::Z, |v| Vec3::from(v[i]).normalize_or_zero()),
            uv: uv0.as_ref().map_or(Vec2::ZERO, |v| Vec2::from(v[i])),
            uv1: uv1.as_ref().map_or(Vec2::ZERO, |v| Vec2::from(v[i])),
        })
        .collect();
    let skin = (!joints.is_empty()).then(|| MeshSkin {
        joints: joints.iter().map(|j| j.map(|v| v as u16)).collect(),
        weights,
    });
    let mut mesh = Mesh {
        vertices,
        indices,
        tangents: tangents.map(|t| t.into_iter().map(Vec4::from).collect()),
        colours: colours.map(|c| c.into_iter().map(Vec4::from).collect()),
        skin,
        morph_targets: targets,
        topology,
    };
    if normals.is_none() && topology == Topology::Triangles {
        mesh = flat_shaded(&mesh);
    }
    if tangents_wanted && mesh.tangents.is_none() && topology == Topology::Triangles && uv0.is_some() {
        mesh.tangents = Some(mikktspace_tangents(&mesh));
    }
    Ok(mesh)
}

/// Lists for a primitive mode: triangles for TRIANGLES, TRIANGLE_STRIP (alternate
/// triangles reversed to keep the winding) and TRIANGLE_FAN; lines for LINES, LINE_STRIP
/// and LINE_LOOP (closed); points.
pub(super) fn list_indices(mode: Mode, indices: &[u32]) -> (Topology, Vec<u32>) {
    match mode {
        Mode::Points => (Topology::Points, indices.to_vec()),
        Mode::Lines => (Topology::Lines, indices[..indices.len() / 2 * 2].to_vec()),
        Mode::LineStrip => (
            Topology::Lines,
            indices.windows(2).flat_map(|w| [w[0], w[1]]).collect(),
        ),
        Mode::LineLoop => {
            let mut out: Vec<u32> = indices.windows(2).flat_map(|w| [w[0], w[1]]).collect();
            if indices.len() > 2 {
                out.extend([indices[indices.len() - 1], indices[0]]);
            }
            (Topology::Lines, out)
        }
        Mode::Triangles => (Topology::Triangles, indices[..indices.len() / 3 * 3].to_vec()),
        Mode::TriangleStrip => (
            Topology::Triangles,
            (0..indices.len().saturating_sub(2))
                .flat_map(|i| {
                    if i % 2 == 0 {
                        [indices[i], indices[i + 1], indices[i + 2]]
                    } else {
                        [indices[i + 1], indices[i], indices[i + 2]]
                    }
                })
                .collect(),
        ),
        Mode::TriangleFan => (
            Topology::Triangles,
            (1..indices.len().saturating_sub(1))
                .flat_map(|i| [indices[0], indices[i], indices[i + 1]])
                .collect(),
        ),
    }
}

/// Every triangle's corners made their own vertices, with the face normal (glTF: a missing
/// NORMAL means flat normals); per-vertex data and morph targets follow.
fn flat_shaded(mesh: &Mesh) -> Mesh {
    let pick = |v: &[Vec3]| -> Vec<Vec3> {
        if v.is_empty() {
            Vec::new()
        } else {
            mesh.indices.iter().map(|&i| v[i as usize]).collect()
        }
    };
    let mut vertices = Vec::with_capacity(mesh.indices.len());
    for tri in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.vertices[tri[k] as usize]);
        let n = (b.position - a.position)
            .cross(c.position - a.position)
            .normalize_or_zero();
        for v in [a, b, c] {
            vertices.push(Vertex { normal: n, ..v });
        }
    }
    Mesh {
        indices: (0..vertices.len() as u32).collect(),
        vertices,
        tangents: mesh
            .tangents
            .as_ref()
            .map(|t| mesh.indices.iter().map(|&i| t[i as usize]).collect()),
        colours: mesh
            .colours
            .as_ref()
            .map(|c| mesh.indices.iter().map(|&i| c[i as usize]).collect()),
        skin: mesh.skin.as_ref().map(|s| MeshSkin {
            joints: mesh.indices.iter().map(|&i| s.joints[i as usize]).collect(),
            weights: mesh.indices.iter().map(|&i| s.weights[i as usize]).collect(),
        }),
        morph_targets: mesh
            .morph_targets
            .iter()
            .map(|t| MorphTarget {
                positions: pick(&t.positions),
                normals: pick(&t.normals),
                tangents: pick(&t.tangents),
            })
            .collect(),
        topology: mesh.topology,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_become_lists_with_the_winding_kept() {
        let idx = [0, 1, 2, 3, 4];
        assert_eq!(
            list_indices(Mode::TriangleStrip, &idx),
            (Topology::Triangles, vec![0, 1, 2, 2, 1, 3, 2, 3, 4])
        );
        assert_eq!(
            list_indices(Mode::TriangleFan, &idx),
            (Topology::Triangles, vec![0, 1, 2, 0, 2, 3, 0, 3, 4])
        );
        assert_eq!(
            list_indices(Mode::LineLoop, &[0, 1, 2]),
            (Topology::Lines, vec![0, 1, 1, 2, 2, 0])
        );
        assert_eq!(
            list_indices(Mode::LineStrip, &[0, 1, 2]),
            (Topology::Lines, vec![0, 1, 1, 2])
        );
        assert_eq!(
            list_indices(Mode::Points, &[4, 5]),
            (Topology::Points, vec![4, 5])
        );
        assert_eq!(
            list_indices(Mode::Triangles, &[0, 1, 2, 3]).1,
            vec![0, 1, 2],
            "a stray index is dropped"
        );
    }

    #[test]
    fn flat_normals_are_per_face() {
        let v = |x: f32, y: f32, z: f32| Vertex {
            position: Vec3::new(x, y, z),
            normal: Vec3::ZERO,
            uv: Vec2::ZERO,
            uv1: Vec2::ZERO,
        };
        let mesh = Mesh {
            vertices: vec![
                v(0.0, 0.0, 0.0),
                v(1.0, 0.0, 0.0),
                v(0.0, 1.0, 0.0),
                v(0.0, 0.0, -1.0),
            ],
            indices: vec![0, 1, 2, 0, 1, 3],
            ..Mesh::default()
        };
        let flat = flat_shaded(&mesh);
        assert_eq!(flat.vertices.len(), 6);
        assert_eq!(flat.vertices[0].normal, Vec3::Z);
        assert_eq!(flat.vertices[3].normal, Vec3::Y);
    }
}
