//! Tangent frames for normal mapping: the chapter's per-triangle solve, accumulated per
//! vertex, Gram-Schmidt orthogonalised, handedness in w; and MikkTSpace (what glTF requires)
//! through the `bevy_mikktspace` crate (a dependency-free port of the reference implementation).

use glam::{Vec2, Vec3, Vec4};

use super::Mesh;

/// Per-vertex tangents by the chapter's method: for each triangle (a, b, c), with
/// `p = b − a`, `q = c − a`, `(u1, v1) = uv_b − uv_a`, `(u2, v2) = uv_c − uv_a`, solve
/// `p = u1·t + v1·b`, `q = u2·t + v2·b` for t and b (a 2×2 inverse); sum over the triangles
/// around each vertex, orthogonalise t against the normal (Gram-Schmidt), and store in w the
/// handedness the glTF way: `n × t · w` is the bitangent pointing up the texture (towards
/// decreasing v), the direction a normal map's green channel points (−1: mirrored UVs). Triangles with
/// degenerate UVs contribute nothing; a vertex left without a tangent gets any unit vector
/// perpendicular to its normal, never NaN.
pub fn chapter_tangents(mesh: &Mesh) -> Vec<Vec4> {
    let n = mesh.vertices.len();
    let (mut ts, mut bs) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
    for tri in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| &mesh.vertices[tri[k] as usize]);
        let (p, q) = (b.position - a.position, c.position - a.position);
        let (d1, d2): (Vec2, Vec2) = (b.uv - a.uv, c.uv - a.uv);
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-12 {
            continue;
        }
        let r = 1.0 / det;
        let t = (p * d2.y - q * d1.y) * r;
        let bt = (q * d1.x - p * d2.x) * r;
        for &i in tri {
            ts[i as usize] += t;
            bs[i as usize] += bt;
        }
    }
    mesh.vertices
        .iter()
        .zip(ts.iter().zip(&bs))
        .map(|(v, (&t, &b))| {
            let normal = v.normal.normalize_or(Vec3::Z);
            let t = (t - normal * normal.dot(t)).normalize_or_zero();
            let t = if t == Vec3::ZERO {
                normal.any_orthonormal_vector()
            } else {
                t
            };
            // b from the solve runs along +v, which is down the image; glTF's bitangent
            // n × t · w runs up it.
            let w = if normal.cross(t).dot(-b) < 0.0 { -1.0 } else { 1.0 };
            t.extend(w)
        })
        .collect()
}

struct MikkMesh<'a> {
    mesh: &'a Mesh,
    tangents: Vec<Vec4>,
}

impl bevy_mikktspace::Geometry for MikkMesh<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.vertices[self.mesh.indices[face * 3 + vert] as usize]
            .position
            .to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.vertices[self.mesh.indices[face * 3 + vert] as usize]
            .normal
            .to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        // MikkTSpace's v runs up; glTF's (and lightshow's) runs down the image, so flip it,
        // as glTF exporters do, to get the bitangent pointing up the texture.
        let uv = self.mesh.vertices[self.mesh.indices[face * 3 + vert] as usize].uv;
        [uv.x, 1.0 - uv.y]
    }

    fn set_tangent(&mut self, tangent: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        // A vertex MikkTSpace leaves without a tangent space (degenerate) gets the default.
        let encoded = tangent.unwrap_or_default().tangent_encoded();
        self.tangents[self.mesh.indices[face * 3 + vert] as usize] = Vec4::from_array(encoded);
    }
}

/// Per-vertex MikkTSpace tangents (w: handedness), as glTF requires for meshes that come
/// without tangents. Vertices shared between faces get the tangent MikkTSpace gives their
/// last face (it agrees across faces of one smoothing group); a vertex of degenerate faces
/// only gets MikkTSpace's default, +x with w = −1.
pub fn mikktspace_tangents(mesh: &Mesh) -> Vec<Vec4> {
    let mut geometry = MikkMesh {
        mesh,
        tangents: vec![Vec4::ZERO; mesh.vertices.len()],
    };
    // The crate's error type has no values today; should one appear, the tangents stay
    // at their defaults rather than stopping a render.
    if let Err(e) = bevy_mikktspace::generate_tangents(&mut geometry) {
        log::warn!("MikkTSpace could not generate tangents: {e}");
    }
    geometry.tangents
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Vertex;
    use glam::{Mat3, Quat};

    fn quad(transform: Mat3, mirror_u: bool) -> Mesh {
        let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let vertices = corners
            .iter()
            .map(|&(x, y)| {
                let u = if mirror_u {
                    (1.0 - x) / 2.0
                } else {
                    (x + 1.0) / 2.0
                };
                let uv = Vec2::new(u, (1.0 - y) / 2.0);
                Vertex {
                    position: transform * Vec3::new(x, y, 0.0),
                    normal: transform * Vec3::Z,
                    uv,
                    uv1: uv,
                }
            })
            .collect();
        Mesh {
            vertices,
            indices: vec![0, 1, 2, 0, 2, 3],
            tangents: None,
            ..Default::default()
        }
    }

    #[test]
    fn tangents_follow_u_and_rotate_with_the_mesh() {
        let rotation = Mat3::from_quat(Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1));
        for (transform, name) in [(Mat3::IDENTITY, "plain"), (rotation, "rotated")] {
            for t in chapter_tangents(&quad(transform, false)) {
                assert!(
                    (t.truncate() - transform * Vec3::X).length() < 1e-5,
                    "{name}: {t}"
                );
                assert_eq!(t.w, 1.0, "{name}");
            }
        }
    }

    #[test]
    fn mirrored_uvs_flip_the_tangent_and_the_handedness() {
        for t in chapter_tangents(&quad(Mat3::IDENTITY, true)) {
            assert!((t.truncate() + Vec3::X).length() < 1e-5, "{t}");
            assert_eq!(t.w, -1.0, "u mirrored: the bitangent is n × t reversed");
        }
    }

    #[test]
    fn degenerate_uvs_fall_back_to_a_perpendicular_unit_vector() {
        let mut mesh = quad(Mat3::IDENTITY, false);
        for v in &mut mesh.vertices {
            v.uv = Vec2::splat(0.5);
        }
        for t in chapter_tangents(&mesh) {
            assert!(
                t.is_finite()
                    && (t.truncate().length() - 1.0).abs() < 1e-5
                    && t.truncate().dot(Vec3::Z).abs() < 1e-5
            );
        }
    }

    #[test]
    fn mikktspace_agrees_on_a_plain_quad() {
        let mesh = quad(Mat3::IDENTITY, false);
        let mikk = mikktspace_tangents(&mesh);
        for (m, c) in mikk.iter().zip(chapter_tangents(&mesh)) {
            assert!(
                (m.truncate() - c.truncate()).length() < 1e-4 && m.w == c.w,
                "{m} vs {c}"
            );
        }
    }
}
