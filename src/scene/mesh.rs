use glam::{Vec2, Vec3};

/// A vertex: position, normal and texture coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// Object-space position.
    pub position: Vec3,
    /// Object-space unit normal.
    pub normal: Vec3,
    /// Texture coordinate.
    pub uv: Vec2,
    /// Second texture coordinate (light maps).
    pub uv1: Vec2,
}

/// What a mesh's indices make.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Topology {
    /// Triangles, three indices each, counter-clockwise in front.
    #[default]
    Triangles,
    /// Line segments, two indices each.
    Lines,
    /// Points, one index each.
    Points,
}

impl Topology {
    /// Indices per primitive: 3, 2 or 1.
    pub fn indices_per_primitive(self) -> usize {
        match self {
            Topology::Triangles => 3,
            Topology::Lines => 2,
            Topology::Points => 1,
        }
    }
}

/// The most joints one skin may have.
pub const MAX_JOINTS: usize = 256;

/// Per-vertex skinning: up to eight joints (indices into the object's joint matrices) and
/// their weights (glTF's JOINTS_0/WEIGHTS_0, then _1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshSkin {
    /// Joint indices per vertex.
    pub joints: Vec<[u16; 8]>,
    /// Weights per vertex (summing to 1).
    pub weights: Vec<[f32; 8]>,
}

/// A morph target: offsets added to each vertex, times the target's weight.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MorphTarget {
    /// Position offsets (one per vertex, or none).
    pub positions: Vec<Vec3>,
    /// Normal offsets (one per vertex, or none).
    pub normals: Vec<Vec3>,
    /// Tangent offsets (one per vertex, or none).
    pub tangents: Vec<Vec3>,
}

/// An indexed mesh: a triangle list with counter-clockwise front faces (or lines or
/// points), with optional per-vertex colours, skinning and morph targets.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Indices (three per triangle, two per line, one per point).
    pub indices: Vec<u32>,
    /// Per-vertex tangents (xyz, handedness in w) for normal mapping; when `None` the
    /// renderer makes them with [`super::chapter_tangents`].
    pub tangents: Option<Vec<glam::Vec4>>,
    /// Per-vertex linear RGBA multiplying the base colour (glTF's COLOR_0); `None`: white.
    pub colours: Option<Vec<glam::Vec4>>,
    /// Skinning data.
    pub skin: Option<MeshSkin>,
    /// Morph targets.
    pub morph_targets: Vec<MorphTarget>,
    /// What the indices make.
    pub topology: Topology,
}

impl Mesh {
    /// A square in the XZ plane centred on the origin, facing +Y, with texture coordinates
    /// running 0..`uv_repeat` across it (the second set 0..1, for a light map).
    pub fn plane(size: f32, uv_repeat: f32) -> Self {
        let h = size / 2.0;
        let corners = [
            (-h, h, 0.0, 0.0),
            (h, h, 1.0, 0.0),
            (h, -h, 1.0, 1.0),
            (-h, -h, 0.0, 1.0),
        ];
        let vertices = corners
            .iter()
            .map(|&(x, z, u, v)| Vertex {
                position: Vec3::new(x, 0.0, z),
                normal: Vec3::Y,
                uv: Vec2::new(u, v) * uv_repeat,
                uv1: Vec2::new(u, v),
            })
            .collect();
        Self {
            vertices,
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Self::default()
        }
    }

    /// An axis-aligned cube of side `size` centred on the origin: 24 vertices so each face
    /// has its own normal and a full 0..1 texture square.
    pub fn cube(size: f32) -> Self {
        let h = size / 2.0;
        let mut mesh = Self::default();
        for normal in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
            // Two tangents spanning the face with `u × v = normal` (counter-clockwise).
            let u = if normal.y.abs() > 0.5 {
                Vec3::X
            } else {
                normal.cross(Vec3::Y)
            };
            let v = normal.cross(u);
            let base = mesh.vertices.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.vertices.push(Vertex {
                    position: (normal + u * su + v * sv) * h,
                    normal,
                    uv: Vec2::new((su + 1.0) / 2.0, (1.0 - sv) / 2.0),
                    uv1: Vec2::new((su + 1.0) / 2.0, (1.0 - sv) / 2.0),
                });
            }
            mesh.indices
                .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        mesh
    }
}

impl Mesh {
    /// A UV sphere of `radius` centred on the origin: `segments` around, `rings` from pole to
    /// pole, smooth normals, u around and v from the north pole down.
    pub fn sphere(radius: f32, segments: u32, rings: u32) -> Self {
        let mut mesh = Self::default();
        for ring in 0..=rings {
            let v = ring as f32 / rings as f32;
            let theta = v * std::f32::consts::PI;
            for segment in 0..=segments {
                let u = segment as f32 / segments as f32;
                let phi = u * std::f32::consts::TAU;
                let normal = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
                let uv = Vec2::new(u, v);
                mesh.vertices.push(Vertex {
                    position: normal * radius,
                    normal,
                    uv,
                    uv1: uv,
                });
            }
        }
        let row = segments + 1;
        for ring in 0..rings {
            for segment in 0..segments {
                let (a, b) = (ring * row + segment, (ring + 1) * row + segment);
                mesh.indices.extend([a, b, b + 1, a, b + 1, a + 1]);
            }
        }
        mesh
    }
}

impl Mesh {
    /// The same triangles with their own three vertices each, every normal the triangle's
    /// face normal (turned to the side of its first vertex's normal), in the same order: what
    /// flat shading draws, since the GPU lights each triangle at its provoking (first) vertex.
    /// Tangents, when given, are carried over.
    pub fn faceted(&self) -> Mesh {
        let mut vertices = Vec::with_capacity(self.indices.len());
        let mut tangents = self
            .tangents
            .as_ref()
            .map(|_| Vec::with_capacity(self.indices.len()));
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| self.vertices[tri[k] as usize]);
            let face = (b.position - a.position).cross(c.position - a.position);
            let face = if face.dot(a.normal) < 0.0 { -face } else { face };
            let normal = face.try_normalize().unwrap_or(a.normal);
            vertices.extend([a, b, c].map(|v| Vertex { normal, ..v }));
            if let (Some(out), Some(given)) = (tangents.as_mut(), self.tangents.as_ref()) {
                out.extend(tri.iter().map(|&i| given[i as usize]));
            }
        }
        Mesh {
            indices: (0..vertices.len() as u32).collect(),
            vertices,
            tangents,
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle winds counter-clockwise about its vertices' normal.
    fn assert_outward(mesh: &Mesh) {
        for tri in mesh.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|i| mesh.vertices[tri[i] as usize]);
            let face = (b.position - a.position).cross(c.position - a.position);
            assert!(
                face.dot(a.normal) > 0.0,
                "triangle {tri:?} winds against its normal"
            );
        }
    }

    #[test]
    fn cube_faces_wind_outward() {
        let cube = Mesh::cube(2.0);
        assert_eq!((cube.vertices.len(), cube.indices.len()), (24, 36));
        assert_outward(&cube);
        for v in &cube.vertices {
            assert!(
                (v.position.dot(v.normal) - 1.0).abs() < 1e-6,
                "vertex not on its face plane"
            );
        }
    }

    #[test]
    fn sphere_winds_outward_with_unit_normals() {
        let sphere = Mesh::sphere(2.0, 16, 8);
        for v in &sphere.vertices {
            assert!((v.normal.length() - 1.0).abs() < 1e-5 && (v.position - v.normal * 2.0).length() < 1e-5);
        }
        // Skip the degenerate triangles at the poles.
        let mut outward = sphere.clone();
        outward.indices = sphere
            .indices
            .chunks(3)
            .filter(|t| {
                let [a, b, c] = [0, 1, 2].map(|i| sphere.vertices[t[i] as usize].position);
                (b - a).cross(c - a).length() > 1e-6
            })
            .flatten()
            .copied()
            .collect();
        assert_outward(&outward);
    }

    #[test]
    fn faceted_meshes_carry_face_normals_in_the_same_order() {
        let sphere = Mesh::sphere(1.0, 8, 4);
        let faceted = sphere.faceted();
        assert_eq!(faceted.vertices.len(), sphere.indices.len());
        for (k, tri) in sphere.indices.chunks(3).enumerate() {
            let [a, b, c] = [0, 1, 2].map(|i| sphere.vertices[tri[i] as usize].position);
            let face = (b - a).cross(c - a);
            for i in 0..3 {
                let v = faceted.vertices[3 * k + i];
                assert_eq!(v.position, [a, b, c][i], "first vertex stays first");
                if face.length() > 1e-6 {
                    assert!((v.normal - face.normalize()).length() < 1e-5, "face normal");
                }
            }
        }
    }

    #[test]
    fn plane_faces_up() {
        assert_outward(&Mesh::plane(4.0, 2.0));
    }
}
