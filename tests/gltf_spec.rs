//! glTF semantics checked against the specification, apart from the importer: small files made
//! here hold exactly what the sample models never exercise (interleaved strides, splines
//! between keys with an interval other than 1, skins whose joints and inverse bind matrices
//! do not commute, un-animated morphs, a non-uniform texture transform with a rotation, alpha
//! exactly at the cutoff), and a small evaluator written from the specification's formulas
//! (glTF 2.0 §3.6.2.4 accessors and byteStride, §3.7.3 skins, §3.7.2.2 morph targets, Appendix
//! C interpolation, KHR_texture_transform, §3.9.4 alpha coverage) gives the expected values.
//! The evaluator reads the JSON and the bytes itself and never calls the importer's math; its
//! own checks against hand-worked answers come first.

mod one_device;

use glam::{Mat4, Quat, Vec2, Vec3};
use lightshow::scene::gltf::GltfModel;
use serde_json::{Value, json};

mod glb;
use glb::{glb, glb_chunks};

// ---------------------------------------------------------------------------------------
// Making files

/// Bytes of a buffer, with the offsets where each part starts.
#[derive(Default)]
struct Bytes(Vec<u8>);

impl Bytes {
    fn floats(&mut self, values: &[f32]) -> usize {
        let at = self.0.len();
        values
            .iter()
            .for_each(|v| self.0.extend_from_slice(&v.to_le_bytes()));
        at
    }
    fn u16s(&mut self, values: &[u16]) -> usize {
        let at = self.0.len();
        values
            .iter()
            .for_each(|v| self.0.extend_from_slice(&v.to_le_bytes()));
        while self.0.len() % 4 != 0 {
            self.0.push(0);
        }
        at
    }
    fn uri(&self) -> String {
        const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut out = String::from("data:application/octet-stream;base64,");
        for chunk in self.0.chunks(3) {
            let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
            let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
            for i in 0..4 {
                out.push(if i <= chunk.len() {
                    ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char
                } else {
                    '='
                });
            }
        }
        out
    }
}

fn import(json: &Value) -> GltfModel {
    GltfModel::from_bytes(json.to_string().as_bytes(), None, "spec.gltf").unwrap_or_else(|e| panic!("{e}"))
}

// ---------------------------------------------------------------------------------------
// The evaluator: the specification's formulas, on the JSON and bytes

/// An accessor's floats, element by element, read as §3.6.2.4 says: element `i` starts at
/// `bufferView.byteOffset + accessor.byteOffset + i * stride`, where the stride is
/// `byteStride` when given and the element's size otherwise.
fn spec_floats(json: &Value, bytes: &[u8], accessor: usize) -> Vec<Vec<f32>> {
    let a = &json["accessors"][accessor];
    assert_eq!(a["componentType"], 5126, "the evaluator reads float accessors");
    let n = match a["type"].as_str().unwrap() {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        "MAT4" => 16,
        other => panic!("{other}"),
    };
    let view = &json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let start = view["byteOffset"].as_u64().unwrap_or(0) + a["byteOffset"].as_u64().unwrap_or(0);
    let stride = view["byteStride"].as_u64().unwrap_or(4 * n as u64);
    (0..a["count"].as_u64().unwrap())
        .map(|i| {
            (0..n)
                .map(|c| {
                    let at = (start + i * stride + 4 * c as u64) as usize;
                    f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
                })
                .collect()
        })
        .collect()
}

/// A node's local matrix: `matrix`, else T · R · S (§3.5.3).
fn spec_local(node: &Value) -> Mat4 {
    if let Some(m) = node.get("matrix") {
        let m: Vec<f32> = m
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap() as f32)
            .collect();
        return Mat4::from_cols_slice(&m);
    }
    let get = |key: &str, default: &[f32]| -> Vec<f32> {
        node.get(key).map_or(default.to_vec(), |v| {
            v.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap() as f32)
                .collect()
        })
    };
    let t = get("translation", &[0.0, 0.0, 0.0]);
    let r = get("rotation", &[0.0, 0.0, 0.0, 1.0]);
    let s = get("scale", &[1.0, 1.0, 1.0]);
    Mat4::from_translation(Vec3::new(t[0], t[1], t[2]))
        * Mat4::from_quat(Quat::from_xyzw(r[0], r[1], r[2], r[3]))
        * Mat4::from_scale(Vec3::new(s[0], s[1], s[2]))
}

/// Every node's world matrix: its parents' locals, root first, times its own.
fn spec_world(json: &Value) -> Vec<Mat4> {
    let nodes = json["nodes"].as_array().unwrap();
    let mut parent = vec![None; nodes.len()];
    for (p, node) in nodes.iter().enumerate() {
        for c in node
            .get("children")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            parent[c.as_u64().unwrap() as usize] = Some(p);
        }
    }
    (0..nodes.len())
        .map(|mut i| {
            let mut m = spec_local(&nodes[i]);
            while let Some(p) = parent[i] {
                m = spec_local(&nodes[p]) * m;
                i = p;
            }
            m
        })
        .collect()
}

/// Appendix C's cubic Hermite spline between keys k and k+1 at `time`, with the out-tangent
/// of key k and the in-tangent of key k+1 both scaled by the interval `t[k+1] - t[k]`.
/// `values` holds, per key, in-tangent, value, out-tangent.
fn spec_cubic(times: &[f32], values: &[Vec<f32>], time: f32) -> Vec<f32> {
    let k = times
        .windows(2)
        .position(|w| time >= w[0] && time <= w[1])
        .expect("between keys");
    let (t0, t1) = (times[k], times[k + 1]);
    let dt = t1 - t0;
    let t = (time - t0) / dt;
    let (t2, t3) = (t * t, t * t * t);
    let (p0, b0) = (&values[3 * k + 1], &values[3 * k + 2]);
    let (a1, p1) = (&values[3 * (k + 1)], &values[3 * (k + 1) + 1]);
    (0..p0.len())
        .map(|c| {
            (2.0 * t3 - 3.0 * t2 + 1.0) * p0[c]
                + (t3 - 2.0 * t2 + t) * dt * b0[c]
                + (-2.0 * t3 + 3.0 * t2) * p1[c]
                + (t3 - t2) * dt * a1[c]
        })
        .collect()
}

/// KHR_texture_transform: `uv' = T · R · S · uv`, with R rotating by `rotation` as the
/// extension's matrix `[cos sin; -sin cos]` does.
fn spec_uv(uv: Vec2, offset: Vec2, rotation: f32, scale: Vec2) -> Vec2 {
    let s = uv * scale;
    let (sin, cos) = rotation.sin_cos();
    let r = Vec2::new(cos * s.x + sin * s.y, -sin * s.x + cos * s.y);
    r + offset
}

#[test]
fn the_evaluator_gives_the_hand_worked_answers() {
    // A spline from 0 to 1 over 2 s, tangents 0 at the start and 1 per second at the end:
    // at the middle, t = 1/2: p = 1/2·0 + ... = 0.5 + (1/8 - 1/4)·2·1 = 0.25.
    let values = vec![vec![0.0], vec![0.0], vec![0.0], vec![1.0], vec![1.0], vec![0.0]];
    let v = spec_cubic(&[1.0, 3.0], &values, 2.0);
    assert!((v[0] - 0.25).abs() < 1e-6, "{v:?}");
    // At the keys, the values.
    assert_eq!(spec_cubic(&[1.0, 3.0], &values, 1.0), vec![0.0]);
    assert!((spec_cubic(&[1.0, 3.0], &values, 3.0)[0] - 1.0).abs() < 1e-6);
    // Scale (2, 1) then a quarter turn: (1, 0) → (2, 0) → (0, -2) in the extension's frame,
    // then the offset.
    let uv = spec_uv(
        Vec2::new(1.0, 0.0),
        Vec2::new(0.5, 0.5),
        std::f32::consts::FRAC_PI_2,
        Vec2::new(2.0, 1.0),
    );
    assert!((uv - Vec2::new(0.5, -1.5)).length() < 1e-6, "{uv}");
    // T · R · S with a parent: the child at (0, 2, 0) under a quarter turn about Z sits at (-2, 0).
    let nodes = json!({ "nodes": [
        { "rotation": [0.0, 0.0, 0.70710677, 0.70710677], "children": [1] },
        { "translation": [0.0, 2.0, 0.0] }
    ]});
    let world = spec_world(&nodes);
    assert!((world[1].transform_point3(Vec3::ZERO) - Vec3::new(-2.0, 0.0, 0.0)).length() < 1e-5);
    // An interleaved accessor: the second element of a stride-12 view starting at byte 4.
    let mut b = Bytes::default();
    b.floats(&[9.0, 1.0, 2.0, 7.0, 3.0, 4.0, 7.0]);
    let j = json!({ "bufferViews": [{ "buffer": 0, "byteOffset": 4, "byteStride": 12 }],
        "accessors": [{ "bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC2" }] });
    assert_eq!(spec_floats(&j, &b.0, 0), vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
}

// ---------------------------------------------------------------------------------------
// The importer against the evaluator

/// One triangle strip of two triangles (a quad), interleaved as POSITION, NORMAL, TEXCOORD_0
/// in a 32-byte stride whose fields are in an unusual order, with a leading pad.
fn interleaved() -> (Value, Vec<u8>) {
    let mut b = Bytes::default();
    b.floats(&[0.0; 3]); // a pad the view skips
    let vertices = [
        ([-1.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0]),
        ([1.0, -1.0, 0.0], [0.0, 0.6, 0.8], [1.0, 1.0]),
        ([1.0, 1.0, 0.0], [0.6, 0.0, 0.8], [1.0, 0.0]),
        ([-1.0, 1.0, 0.0], [0.0, -0.6, 0.8], [0.0, 0.0]),
    ];
    for (p, n, uv) in vertices {
        b.floats(&uv);
        b.floats(&p);
        b.floats(&n);
    }
    let indices = b.u16s(&[0, 1, 2, 0, 2, 3]);
    let json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "TEXCOORD_0": 0, "POSITION": 1, "NORMAL": 2 }, "indices": 3 }] }],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 12, "byteLength": 128, "byteStride": 32 },
            { "buffer": 0, "byteOffset": indices, "byteLength": 12 }
        ],
        "accessors": [
            { "bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC2" },
            { "bufferView": 0, "byteOffset": 8, "componentType": 5126, "count": 4, "type": "VEC3",
              "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 0, "byteOffset": 20, "componentType": 5126, "count": 4, "type": "VEC3" },
            { "bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR" }
        ]
    });
    (json, b.0)
}

#[test]
fn interleaved_attributes_are_read_at_their_byte_stride() {
    let (json, bytes) = interleaved();
    let model = import(&json);
    let mesh = &model.scene.meshes[0];
    let (uvs, positions, normals) = (
        spec_floats(&json, &bytes, 0),
        spec_floats(&json, &bytes, 1),
        spec_floats(&json, &bytes, 2),
    );
    // Corner by corner of each triangle, whatever order the importer keeps its vertices in.
    let expected_triangles = [[0, 1, 2], [0, 2, 3]];
    for (t, triangle) in expected_triangles.iter().enumerate() {
        for (c, &i) in triangle.iter().enumerate() {
            let v = &mesh.vertices[mesh.indices[3 * t + c] as usize];
            let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6);
            assert!(
                close(&v.position.to_array(), &positions[i]),
                "position {i}: {:?} vs {:?}",
                v.position,
                positions[i]
            );
            assert!(
                close(&v.normal.to_array(), &normals[i]),
                "normal {i}: {:?} vs {:?}",
                v.normal,
                normals[i]
            );
            assert!(
                close(&v.uv.to_array(), &uvs[i]),
                "uv {i}: {:?} vs {:?}",
                v.uv,
                uvs[i]
            );
        }
    }
}

#[test]
fn cubic_splines_between_keys_scale_both_tangents_by_the_interval() {
    let mut b = Bytes::default();
    let times = [1.0f32, 3.0, 3.5];
    let t_at = b.floats(&times);
    // Per key: in-tangent, value, out-tangent (VEC3). Every tangent non-zero and different,
    // so that each one's scaling shows.
    let values: [[f32; 3]; 9] = [
        [0.3, -0.2, 0.1],
        [0.0, 0.0, 0.0],
        [1.0, 0.5, -0.5],
        [-0.7, 0.9, 0.4],
        [2.0, 1.0, -1.0],
        [0.25, -0.3, 0.6],
        [0.5, 0.5, 0.5],
        [1.0, 3.0, 0.0],
        [0.0, 0.0, 0.0],
    ];
    let v_at = b.floats(values.as_flattened());
    let positions = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 2 } }] }],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": t_at, "byteLength": 12 },
            { "buffer": 0, "byteOffset": v_at, "byteLength": 108 },
            { "buffer": 0, "byteOffset": positions, "byteLength": 36 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [1.0], "max": [3.5] },
            { "bufferView": 1, "componentType": 5126, "count": 9, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] }
        ],
        "animations": [{
            "samplers": [{ "input": 0, "output": 1, "interpolation": "CUBICSPLINE" }],
            "channels": [{ "sampler": 0, "target": { "node": 0, "path": "translation" } }]
        }]
    });
    let model = import(&json);
    let spec_values = spec_floats(&json, &b.0, 1);
    for time in [1.0f32, 1.3, 2.0, 2.71, 3.0, 3.2, 3.5] {
        let expected = Vec3::from_slice(&spec_cubic(&times, &spec_values, time));
        let got = model.pose(Some(0), time).objects[0]
            .transform
            .transform_point3(Vec3::ZERO);
        assert!(
            (got - expected).length() < 1e-5,
            "at {time} s: {got} where the spline gives {expected}"
        );
    }
}

#[test]
fn skin_joint_matrices_are_the_joints_world_times_their_inverse_bind() {
    let mut b = Bytes::default();
    // Inverse bind matrices that neither commute with the joints' transforms nor are their
    // inverses: the bind pose differs from the current one.
    let ibm = [
        Mat4::from_rotation_y(0.4) * Mat4::from_translation(Vec3::new(-0.5, 0.2, 0.0)),
        Mat4::from_scale(Vec3::new(1.0, 0.5, 2.0))
            * Mat4::from_rotation_x(-0.3)
            * Mat4::from_translation(Vec3::new(0.0, -1.0, 0.3)),
    ];
    let ibm_at = b.floats(&[ibm[0].to_cols_array(), ibm[1].to_cols_array()].concat());
    let positions = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let joints_at = b.0.len();
    for _ in 0..3 {
        b.0.extend_from_slice(&[0, 1, 0, 0]);
    }
    let weights = b.floats(&[0.5, 0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0]);
    let json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0, 1] }],
        "nodes": [
            // The skinned mesh's own node is moved: the specification ignores its transform.
            { "mesh": 0, "skin": 0, "translation": [5.0, -3.0, 1.0], "rotation": [0.0, 0.38268343, 0.0, 0.9238795] },
            { "translation": [1.0, 0.0, 0.0], "rotation": [0.0, 0.0, 0.25881905, 0.9659258], "children": [2] },
            { "translation": [0.0, 2.0, 0.0], "rotation": [0.3826834, 0.0, 0.0, 0.9238795], "scale": [1.0, 1.5, 1.0] }
        ],
        "skins": [{ "joints": [1, 2], "inverseBindMatrices": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 1, "JOINTS_0": 2, "WEIGHTS_0": 3 } }] }],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": ibm_at, "byteLength": 128 },
            { "buffer": 0, "byteOffset": positions, "byteLength": 36 },
            { "buffer": 0, "byteOffset": joints_at, "byteLength": 12 },
            { "buffer": 0, "byteOffset": weights, "byteLength": 48 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 2, "type": "MAT4" },
            { "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 2, "componentType": 5121, "count": 3, "type": "VEC4" },
            { "bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4" }
        ]
    });
    let model = import(&json);
    let scene = model.pose(None, 0.0);
    let world = spec_world(&json);
    let spec_ibm = spec_floats(&json, &b.0, 0);
    let deformation = &scene.deformations[0];
    let object = &scene.objects[deformation.object];
    for (j, joint) in [1usize, 2].into_iter().enumerate() {
        // §3.7.3: a vertex goes to world space by Σ w · world(joint) · inverseBind(joint).
        let expected = world[joint] * Mat4::from_cols_slice(&spec_ibm[j]);
        // The importer's joint matrices are in the mesh node's space (its transform is
        // applied after): together they must be the specification's world-space matrix.
        let got = object.transform * deformation.joint_matrices[j];
        assert!(
            got.abs_diff_eq(expected, 1e-5),
            "joint {j}: {got:?}\nwhere the specification gives {expected:?}"
        );
    }
}

#[test]
fn morph_weights_come_from_the_node_else_the_mesh_else_zero() {
    let mut b = Bytes::default();
    let positions = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let target = b.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
    let primitive =
        json!({ "attributes": { "POSITION": 0 }, "targets": [{ "POSITION": 1 }, { "POSITION": 1 }] });
    let json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0, 1, 2] }],
        "nodes": [
            { "name": "own", "mesh": 0, "weights": [0.25, 0.5] },
            { "name": "mesh's", "mesh": 0 },
            { "name": "none", "mesh": 1 }
        ],
        "meshes": [
            { "primitives": [primitive.clone()], "weights": [0.3, 0.7] },
            { "primitives": [primitive] }
        ],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": positions, "byteLength": 36 },
            { "buffer": 0, "byteOffset": target, "byteLength": 36 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 1.0], "max": [0.0, 0.0, 1.0] }
        ]
    });
    let model = import(&json);
    let scene = model.pose(None, 0.0);
    // §3.7.2.2: node.weights, else mesh.weights, else 0 — for each node, written apart.
    let spec = |node: usize| -> Vec<f32> {
        let n = &json["nodes"][node];
        let mesh = &json["meshes"][n["mesh"].as_u64().unwrap() as usize];
        let list = |v: &Value| {
            v.as_array()
                .map(|a| a.iter().map(|x| x.as_f64().unwrap() as f32).collect())
        };
        list(&n["weights"])
            .or_else(|| list(&mesh["weights"]))
            .unwrap_or(vec![0.0, 0.0])
    };
    // The importer's nodes are in its own order: found by name.
    let weights_of = |node: usize| -> Vec<f32> {
        let name = json["nodes"][node]["name"].as_str().unwrap();
        let object = model.nodes.iter().find(|n| n.name == name).unwrap().objects[0];
        scene
            .deformations
            .iter()
            .find(|d| d.object == object)
            .map(|d| d.morph_weights.clone())
            .unwrap_or_default()
    };
    for node in 0..3 {
        let mut got = weights_of(node);
        got.resize(2, 0.0);
        assert_eq!(got, spec(node), "node {node}");
    }
}

#[test]
fn samplers_wrap_each_axis_as_named_and_texcoord_1_is_its_own() {
    // §3.8.4.4: wrapS for U, wrapT for V; §3.7.2.1: TEXCOORD_1 is the second set.
    let mut b = Bytes::default();
    let p = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let uv0 = b.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
    let uv1 = b.floats(&[0.5, 0.25, 0.75, 0.125, 0.0, 2.0]);
    let png = {
        let mut png = Vec::new();
        image::RgbaImage::from_pixel(2, 2, image::Rgba([9, 9, 9, 255]))
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        Bytes(png).uri().replace("application/octet-stream", "image/png")
    };
    let json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 2 }, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }],
        "textures": [{ "source": 0, "sampler": 0 }],
        "samplers": [{ "wrapS": 33071, "wrapT": 33648 }],
        "images": [{ "uri": png }],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": p, "byteLength": 36 },
            { "buffer": 0, "byteOffset": uv0, "byteLength": 24 },
            { "buffer": 0, "byteOffset": uv1, "byteLength": 24 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2" },
            { "bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2" }
        ]
    });
    let model = import(&json);
    let address = model.scene.textures[0].sampler.address;
    use lightshow::sampling::AddressMode;
    assert_eq!(
        (address[0], address[1]),
        (AddressMode::ClampToEdge, AddressMode::MirroredRepeat)
    );
    let spec = spec_floats(&json, &b.0, 2);
    for (v, uv) in model.scene.meshes[0].vertices.iter().zip(&spec) {
        assert!(
            (v.uv1 - Vec2::new(uv[0], uv[1])).length() < 1e-6,
            "uv1 {} for {uv:?}",
            v.uv1
        );
    }
}

#[test]
fn rgb_vertex_colours_are_opaque() {
    // §3.7.2.1: COLOR_0 as VEC3 is RGB, alpha 1.
    let mut b = Bytes::default();
    let p = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let c = b.floats(&[0.2, 0.4, 0.6, 0.1, 0.3, 0.5, 0.9, 0.8, 0.7]);
    let json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "COLOR_0": 1 } }] }],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": p, "byteLength": 36 },
            { "buffer": 0, "byteOffset": c, "byteLength": 36 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3" }
        ]
    });
    let model = import(&json);
    let colours = model.scene.meshes[0].colours.as_ref().expect("vertex colours");
    let spec = spec_floats(&json, &b.0, 1);
    for (got, rgb) in colours.iter().zip(&spec) {
        assert!(
            close4(got.to_array(), [rgb[0], rgb[1], rgb[2], 1.0]),
            "{got} for RGB {rgb:?}"
        );
    }
}

fn close4(a: [f32; 4], b: [f32; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
}

#[test]
fn the_cpu_texture_transform_is_the_extensions_formula() {
    let t = lightshow::scene::UvTransform {
        offset: Vec2::new(0.25, -0.5),
        rotation: 0.7,
        scale: Vec2::new(2.0, 0.5),
        uv_set: 0,
    };
    for uv in [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.3, 0.8),
        Vec2::new(-1.0, 2.0),
    ] {
        let (got, want) = (t.apply(uv), spec_uv(uv, t.offset, t.rotation, t.scale));
        assert!(
            (got - want).length() < 1e-6,
            "{uv}: {got} where the extension gives {want}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// What only the rendered pixels show: the texture transform's order and the alpha cutoff

use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Camera, Tonemap};

const SIDE: u32 = 64;

/// Renders `json` unlit through an orthographic camera that sees x, y in [-1, 1] on a square
/// image, with no tone mapping, saves it as `target/gltf-artifacts/spec_<label>.png` and
/// returns it.
fn render_flat(json: &Value, label: &str) -> image::RgbaImage {
    let _one = one_device::one_at_a_time();
    let model = import(json);
    let mut scene = model.pose(None, 0.0);
    scene.camera = Camera {
        eye: Vec3::new(0.0, 0.0, 2.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y: 1.0,
        near: 0.1,
        far: 10.0,
        orthographic: Some(1.0),
    };
    scene.tonemap = Tonemap::None;
    scene.background = [0.0, 0.0, 0.0, 1.0];
    scene.environment = None;
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    let target = OffscreenTarget::new(&ctx, SIDE, SIDE).unwrap();
    let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    let mut slot = renderer.new_slot(&ctx, target).unwrap();
    let (image, _) = renderer
        .render(&ctx, &scene, &FramePlan::camera(), &mut slot)
        .unwrap();
    drop(renderer);
    drop(slot);
    drop(ctx);
    assert_eq!(canary.count(), 0, "validation: {:#?}", canary.messages());
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/gltf-artifacts");
    std::fs::create_dir_all(&dir).unwrap();
    image.save(dir.join(format!("spec_{label}.png"))).unwrap();
    image
}

/// A quad over the whole view (UV (0,0) at the top left, as glTF puts it) with `material`,
/// whose base colour texture, if `texture` names one, is a data-URI PNG.
fn quad_file(material: Value, texture: Option<&image::RgbaImage>) -> Value {
    let mut b = Bytes::default();
    let p = b.floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0]);
    let uv = b.floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
    let i = b.u16s(&[0, 1, 2, 0, 2, 3]);
    let mut json = json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0] }],
        "extensionsUsed": ["KHR_materials_unlit", "KHR_texture_transform"],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "TEXCOORD_0": 1 }, "indices": 2, "material": 0 }] }],
        "materials": [material],
        "buffers": [{ "uri": b.uri(), "byteLength": b.0.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": p, "byteLength": 48 },
            { "buffer": 0, "byteOffset": uv, "byteLength": 32 },
            { "buffer": 0, "byteOffset": i, "byteLength": 12 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
              "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2" },
            { "bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR" }
        ]
    });
    if let Some(image) = texture {
        let mut png = Vec::new();
        image
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let png = Bytes(png);
        json["images"] = json!([{ "uri": png.uri().replace("application/octet-stream", "image/png") }]);
        // Nearest, clamped: a texel's colour is the texture's at the transformed UV.
        json["samplers"] = json!([{ "magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071 }]);
        json["textures"] = json!([{ "source": 0, "sampler": 0 }]);
    }
    json
}

#[test]
fn texture_transforms_apply_scale_then_rotation_then_offset() {
    // 4×4 texels, each its own colour; a non-uniform scale with a rotation, where S·R and R·S
    // differ.
    let palette = |x: u32, y: u32| {
        image::Rgba([
            40 + 60 * x as u8,
            40 + 60 * y as u8,
            200 - 40 * ((x + y) % 4) as u8,
            255,
        ])
    };
    let texture = image::RgbaImage::from_fn(4, 4, palette);
    let (offset, rotation, scale) = (Vec2::new(0.1, 0.95), 1.0f32, Vec2::new(0.6, 0.3));
    let material = json!({
        "pbrMetallicRoughness": { "baseColorTexture": { "index": 0, "extensions": { "KHR_texture_transform": {
            "offset": offset.to_array(), "rotation": rotation, "scale": scale.to_array() } } } },
        "extensions": { "KHR_materials_unlit": {} }
    });
    let image = render_flat(&quad_file(material, Some(&texture)), "texture_transform");
    let (mut checked, mut wrong) = (0, Vec::new());
    for y in 0..SIDE {
        for x in 0..SIDE {
            // The pixel centre's UV on the quad, then the extension's transform.
            let uv = Vec2::new((x as f32 + 0.5) / SIDE as f32, (y as f32 + 0.5) / SIDE as f32);
            let t = spec_uv(uv, offset, rotation, scale) * 4.0;
            // Pixels within a quarter texel of a texel edge (or past clamping) are left out:
            // rasterisation and interpolation precision decide those.
            let frac = t - t.floor();
            if frac.min_element() < 0.25 || frac.max_element() > 0.75 {
                continue;
            }
            let texel = t.floor().clamp(Vec2::ZERO, Vec2::splat(3.0));
            let expected = palette(texel.x as u32, texel.y as u32).0;
            let got = image.get_pixel(x, y).0;
            checked += 1;
            if expected.iter().zip(got).any(|(&e, g)| e.abs_diff(g) > 2) {
                wrong.push(format!("({x}, {y}): {got:?} where texel {texel} is {expected:?}"));
            }
        }
    }
    assert!(
        checked > SIDE * SIDE / 8,
        "only {checked} pixels away from texel edges"
    );
    assert!(
        wrong.is_empty(),
        "{} of {checked} pixels wrong, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(4)]
    );
}

#[test]
fn alpha_exactly_at_the_cutoff_is_opaque_and_below_it_discarded() {
    // §3.9.4: MASK renders a fragment when alpha >= alphaCutoff.
    for (alpha, visible) in [(0.5f32, true), (0.49, false), (0.75, true)] {
        let material = json!({
            "pbrMetallicRoughness": { "baseColorFactor": [1.0, 0.5, 0.25, alpha] },
            "alphaMode": "MASK", "alphaCutoff": 0.5,
            "extensions": { "KHR_materials_unlit": {} }
        });
        let image = render_flat(&quad_file(material, None), &format!("alpha_{alpha}"));
        let centre = image.get_pixel(SIDE / 2, SIDE / 2).0;
        let lit = centre[0] > 200;
        assert_eq!(
            lit, visible,
            "alpha {alpha} at cutoff 0.5: centre pixel {centre:?}"
        );
    }
}

/// KHR_texture_transform on the normal and occlusion textures, which the gltf crate gives no
/// accessor for: read from the extension's JSON, each property with the specification's
/// default when left out, `texCoord` overriding the texture's set, and a property of the
/// wrong type refused with the material named.
#[test]
fn normal_and_occlusion_textures_take_their_transforms() {
    let texture = image::RgbaImage::from_pixel(2, 2, image::Rgba([128, 128, 255, 255]));
    let material = json!({
        "normalTexture": { "index": 0, "extensions": { "KHR_texture_transform": {
            "offset": [0.25, -0.5], "rotation": 0.75, "scale": [2.0, 0.5], "texCoord": 1 } } },
        "occlusionTexture": { "index": 0, "texCoord": 1, "extensions": { "KHR_texture_transform": {
            "scale": [3.0, 3.0] } } }
    });
    let model = import(&quad_file(material, Some(&texture)));
    let scene = model.pose(None, 0.0);
    let transforms = &scene.materials[0].uv_transforms;
    let normal = transforms.normal;
    assert_eq!(
        (normal.offset, normal.rotation, normal.scale, normal.uv_set),
        (Vec2::new(0.25, -0.5), 0.75, Vec2::new(2.0, 0.5), 1),
        "normal: {normal:?}"
    );
    let occlusion = transforms.occlusion;
    assert_eq!(
        (
            occlusion.offset,
            occlusion.rotation,
            occlusion.scale,
            occlusion.uv_set
        ),
        (Vec2::ZERO, 0.0, Vec2::splat(3.0), 1),
        "occlusion (offset and rotation by default, the texture's own set): {occlusion:?}"
    );
    // Without the extension, the identity on the texture's set.
    let plain = import(&quad_file(
        json!({ "normalTexture": { "index": 0 } }),
        Some(&texture),
    ));
    let normal = plain.pose(None, 0.0).materials[0].uv_transforms.normal;
    assert_eq!(
        (normal.offset, normal.rotation, normal.scale, normal.uv_set),
        (Vec2::ZERO, 0.0, Vec2::ONE, 0)
    );
    // A rotation that is not a number is refused, naming where.
    let bad = json!({ "occlusionTexture": { "index": 0, "extensions": { "KHR_texture_transform": {
        "rotation": "quarter" } } } });
    let e = GltfModel::from_bytes(
        quad_file(bad, Some(&texture)).to_string().as_bytes(),
        None,
        "spec.gltf",
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(e.contains("occlusionTexture") && e.contains("rotation"), "{e}");
}

/// A 4×4 map (nearest, clamped) whose texel (i, j) is `texel(i, j)`.
fn map_4x4(texel: impl Fn(u32, u32) -> [u8; 4]) -> image::RgbaImage {
    image::RgbaImage::from_fn(4, 4, |i, j| image::Rgba(texel(i, j)))
}

/// `map` as the file's texture transform shows it: each texel of the result is `map`'s at
/// the transformed UV of its centre (the specification's formula, `spec_uv`): the "Sample"
/// column of TextureTransformMultiTest, made without lightshow.
fn baked(map: &image::RgbaImage, offset: Vec2, rotation: f32, scale: Vec2) -> image::RgbaImage {
    image::RgbaImage::from_fn(4, 4, |i, j| {
        let uv = Vec2::new((i as f32 + 0.5) / 4.0, (j as f32 + 0.5) / 4.0);
        let t = (spec_uv(uv, offset, rotation, scale) * 4.0)
            .floor()
            .clamp(Vec2::ZERO, Vec2::splat(3.0));
        *map.get_pixel(t.x as u32, t.y as u32)
    })
}

/// The quad of `json` rendered lit: by a slanted sun only (`sun`), or by the file's default
/// sky only (its image-based lighting: what occlusion darkens).
fn render_lit(json: &Value, sun: bool) -> image::RgbaImage {
    let _one = one_device::one_at_a_time();
    let mut scene = import(json).pose(None, 0.0);
    scene.camera = Camera {
        eye: Vec3::new(0.0, 0.0, 2.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y: 1.0,
        near: 0.1,
        far: 10.0,
        orthographic: Some(1.0),
    };
    scene.tonemap = Tonemap::None;
    if sun {
        scene.environment = None;
        scene.lights = vec![lightshow::scene::Light {
            name: "sun".into(),
            colour: Vec3::splat(2.0),
            kind: lightshow::scene::LightKind::Directional {
                direction: Vec3::new(0.5, 0.3, 1.0).normalize(),
            },
            range: None,
        }];
    } else {
        scene.lights.clear();
    }
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let canary = ctx.canary();
    let target = OffscreenTarget::new(&ctx, SIDE, SIDE).unwrap();
    let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    let mut slot = renderer.new_slot(&ctx, target).unwrap();
    let (image, _) = renderer
        .render(&ctx, &scene, &FramePlan::camera(), &mut slot)
        .unwrap();
    drop((renderer, slot));
    drop(ctx);
    assert_eq!(canary.count(), 0, "validation: {:#?}", canary.messages());
    image
}

/// TextureTransformMultiTest's transform: offset (1, 1), rotation π, scale (0.5, 1).
const TRANSFORM: (Vec2, f32, Vec2) = (Vec2::new(1.0, 1.0), std::f32::consts::PI, Vec2::new(0.5, 1.0));

/// Renders the file `file(texture_info, map)` makes three ways: `map` with [`TRANSFORM`] in
/// its texture info, the map baked by the specification's formula with none, and `map` with
/// none. The first must equal the second inside texels, and differ from the third in over a
/// quarter of them. Returns the third, for further comparisons.
fn assert_transform_draws_as_baked(
    what: &str,
    map: &image::RgbaImage,
    sun: bool,
    file: impl Fn(Value, Option<&image::RgbaImage>) -> Value,
) -> image::RgbaImage {
    let (offset, rotation, scale) = TRANSFORM;
    let transform = json!({ "offset": offset.to_array(), "rotation": rotation, "scale": scale.to_array() });
    let transformed = render_lit(
        &file(
            json!({ "index": 0, "extensions": { "KHR_texture_transform": transform } }),
            Some(map),
        ),
        sun,
    );
    let sample = render_lit(
        &file(json!({ "index": 0 }), Some(&baked(map, offset, rotation, scale))),
        sun,
    );
    let untransformed = render_lit(&file(json!({ "index": 0 }), Some(map)), sun);
    let (compared, off) = differing_inside_texels(&transformed, &sample);
    assert!(compared > 1000, "{what}: {compared} pixels compared");
    assert_eq!(
        off, 0,
        "{what}: {off} of {compared} pixels differ from the baked map's"
    );
    let (_, moved) = differing_inside_texels(&transformed, &untransformed);
    assert!(
        moved > compared / 4,
        "{what}: the transform changed only {moved} pixels"
    );
    untransformed
}

/// Pixels that differ by more than 2 codes, away from the 4×4 maps' texel edges (within 2
/// pixels of one, rasterisation and filtering precision decide).
fn differing_inside_texels(a: &image::RgbaImage, b: &image::RgbaImage) -> (usize, usize) {
    let texel = SIDE / 4;
    let (mut compared, mut off) = (0, 0);
    for (x, y, p) in a.enumerate_pixels() {
        let (fx, fy) = (x % texel, y % texel);
        if fx < 2 || fy < 2 || fx >= texel - 2 || fy >= texel - 2 {
            continue;
        }
        compared += 1;
        if p.0
            .iter()
            .zip(b.get_pixel(x, y).0)
            .any(|(&u, v)| u.abs_diff(v) > 2)
        {
            off += 1;
        }
    }
    (compared, off)
}

/// TextureTransformMultiTest's Normal and Occlusion rows, in a file of our own: a quad whose
/// map carries a transform draws as the same quad with the map baked by the specification's
/// formula and no transform; and differently from the map untransformed.
#[test]
fn transformed_normal_and_occlusion_maps_draw_as_their_baked_maps() {
    // Normals tilted differently in every texel; occlusion falling across the map.
    let normals = map_4x4(|i, j| {
        let n = Vec3::new((i as f32 - 1.5) * 0.4, (j as f32 - 1.5) * 0.4, 1.0).normalize() * 0.5 + 0.5;
        [(n.x * 255.0) as u8, (n.y * 255.0) as u8, (n.z * 255.0) as u8, 255]
    });
    let occlusion = map_4x4(|i, j| [30 + 50 * i as u8 + 10 * j as u8, 0, 0, 255]);
    for (slot, map, sun) in [
        ("normalTexture", &normals, true),
        ("occlusionTexture", &occlusion, false),
    ] {
        let base = json!({ "pbrMetallicRoughness": { "metallicFactor": 0.0, "roughnessFactor": 0.6 } });
        let with = |texture: Value| {
            let mut m = base.clone();
            m[slot] = texture;
            m
        };
        assert_transform_draws_as_baked(slot, map, sun, |texture, map| quad_file(with(texture), map));
    }
}

/// A unit quaternion (x, y, z, w) as a rotation matrix, written out.
fn spec_rotation(q: &[f32]) -> Mat4 {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    Mat4::from_cols_array(&[
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y + z * w),
        2.0 * (x * z - y * w),
        0.0,
        2.0 * (x * y - z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z + x * w),
        0.0,
        2.0 * (x * z + y * w),
        2.0 * (y * z - x * w),
        1.0 - 2.0 * (x * x + y * y),
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
    ])
}

/// EXT_mesh_gpu_instancing on SimpleInstancing: one object per instance, each placed by
/// `T · R · S` from the extension's accessors (read here by the specification, the matrix
/// written out), and all of them one instanced draw.
#[test]
fn gpu_instancing_places_every_instance_and_draws_them_once() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/SimpleInstancing/glTF-Binary/SimpleInstancing.glb");
    let bytes = std::fs::read(&path).unwrap();
    let (json, bin) = glb_chunks(&bytes);
    let attributes = &json["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"];
    let read = |name: &str| spec_floats(&json, &bin, attributes[name].as_u64().unwrap() as usize);
    let (t, r, s) = (read("TRANSLATION"), read("ROTATION"), read("SCALE"));
    let model = GltfModel::load(&path).unwrap();
    let scene = model.pose(None, 0.0);
    assert_eq!(scene.objects.len(), t.len(), "one object per instance");
    for (k, object) in scene.objects.iter().enumerate() {
        let expected = Mat4::from_translation(Vec3::new(t[k][0], t[k][1], t[k][2]))
            * spec_rotation(&r[k])
            * Mat4::from_scale(Vec3::new(s[k][0], s[k][1], s[k][2]));
        assert!(
            object.transform.abs_diff_eq(expected, 1e-5),
            "instance {k}: {:?} where the specification gives {expected:?}",
            object.transform
        );
    }
    // Under a node of its own placement: the node's transform, then the instance's.
    let mut placed = json.clone();
    placed["nodes"][0]["translation"] = json!([2.0, -1.0, 0.5]);
    placed["nodes"][0]["rotation"] = json!([
        0.0,
        std::f32::consts::FRAC_1_SQRT_2,
        0.0,
        std::f32::consts::FRAC_1_SQRT_2
    ]);
    placed["nodes"][0]["scale"] = json!([1.0, 2.0, 1.0]);
    let node = spec_local(&placed["nodes"][0]);
    let model = GltfModel::from_bytes(&glb(&placed, &bin), None, "placed.glb").unwrap();
    // At rest and posed; and the rest bounds (framing's) are the placed instances' bounds.
    let posed = model.pose(None, 0.0);
    let (lo, hi) = posed.world_bounds().unwrap();
    assert!(
        (model.bounds.0 - lo).length() < 1e-3 && (model.bounds.1 - hi).length() < 1e-3,
        "rest bounds {:?}, the placed instances' {:?}",
        model.bounds,
        (lo, hi)
    );
    for (k, object) in model.scene.objects.iter().chain(&posed.objects).enumerate() {
        let k = k % t.len();
        let instance = Mat4::from_translation(Vec3::new(t[k][0], t[k][1], t[k][2]))
            * spec_rotation(&r[k])
            * Mat4::from_scale(Vec3::new(s[k][0], s[k][1], s[k][2]));
        let expected = node * instance;
        assert!(
            object.transform.abs_diff_eq(expected, 1e-4),
            "placed instance {k}: {:?} where the specification gives {expected:?}",
            object.transform
        );
    }
    let _one = one_device::one_at_a_time();
    let ctx = GpuContext::new(&ContextOptions::validated()).expect("a Vulkan device");
    let renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    assert_eq!(
        renderer.scene_gpu().draw_calls(),
        1,
        "125 instances of one mesh and material"
    );
}

/// KHR_materials_variants: a variant named in the load options draws the material its
/// mappings give each primitive (the primitive's own where none maps it); without one, the
/// primitives' own; a variant the file lacks is refused with the ones it has.
#[test]
fn material_variants_pick_their_mapped_materials() {
    let mut json = quad_file(
        json!({ "name": "red", "pbrMetallicRoughness": { "baseColorFactor": [1.0, 0.0, 0.0, 1.0] } }),
        None,
    );
    json["materials"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "name": "blue", "pbrMetallicRoughness": { "baseColorFactor": [0.0, 0.0, 1.0, 1.0] } }));
    json["extensionsUsed"] = json!(["KHR_materials_variants"]);
    json["extensions"] =
        json!({ "KHR_materials_variants": { "variants": [{ "name": "night" }, { "name": "day" }] } });
    json["meshes"][0]["primitives"][0]["extensions"] =
        json!({ "KHR_materials_variants": { "mappings": [{ "material": 1, "variants": [0] }] } });
    let base_colour = |options: &lightshow::files::LoadOptions| {
        let model = GltfModel::from_bytes_with(json.to_string().as_bytes(), None, "variants.gltf", options)
            .unwrap_or_else(|e| panic!("{e}"));
        let scene = model.pose(None, 0.0);
        scene.materials[scene.objects[0].material].base_colour
    };
    let options = lightshow::files::LoadOptions::default();
    assert_eq!(
        base_colour(&options),
        glam::Vec4::new(1.0, 0.0, 0.0, 1.0),
        "no variant: the primitive's own"
    );
    assert_eq!(
        base_colour(&options.clone().with_variant("night")),
        glam::Vec4::new(0.0, 0.0, 1.0, 1.0),
        "`night` maps the blue material"
    );
    assert_eq!(
        base_colour(&options.clone().with_variant("day")),
        glam::Vec4::new(1.0, 0.0, 0.0, 1.0),
        "`day` maps nothing here: the primitive's own"
    );
    let e = GltfModel::from_bytes_with(
        json.to_string().as_bytes(),
        None,
        "variants.gltf",
        &options.with_variant("dusk"),
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(e.contains("`dusk`") && e.contains("night, day"), "{e}");
}

/// KHR_materials_ior: the index sets the dielectric F0 as `((ior − 1)/(ior + 1))²` (worked
/// here by hand), 1.5 (F0 0.04) when the extension is absent; an index that gives no valid
/// F0 (a negative one) is refused.
#[test]
fn material_ior_sets_the_dielectric_f0() {
    let f0 = |material: Value| {
        let mut json = quad_file(material, None);
        json["extensionsUsed"] = json!(["KHR_materials_ior"]);
        let model = GltfModel::from_bytes(json.to_string().as_bytes(), None, "ior.gltf")?;
        let scene = model.pose(None, 0.0);
        Ok::<f32, lightshow::scene::gltf::GltfError>(scene.materials[scene.objects[0].material].dielectric_f0)
    };
    let with = |ior: f32| json!({ "extensions": { "KHR_materials_ior": { "ior": ior } } });
    // (2.5 − 1)/(2.5 + 1) = 3/7; squared 9/49.
    assert!((f0(with(2.5)).unwrap() - 9.0 / 49.0).abs() < 1e-6);
    assert!(
        f0(with(1.0)).unwrap().abs() < 1e-7,
        "ior 1: no reflection at normal incidence"
    );
    assert!(
        (f0(with(0.0)).unwrap() - 1.0).abs() < 1e-7,
        "ior 0: the extension's F0 of 1"
    );
    assert!(
        (f0(json!({})).unwrap() - 0.04).abs() < 1e-7,
        "absent: 1.5, so 0.04"
    );
    let model = GltfModel::from_bytes(
        {
            let mut json = quad_file(with(-3.0), None);
            json["extensionsUsed"] = json!(["KHR_materials_ior"]);
            json.to_string()
        }
        .as_bytes(),
        None,
        "ior.gltf",
    );
    // (−3 − 1)/(−3 + 1) = 2; F0 4 is no reflectance: the scene refuses it.
    let refused = model
        .map(|m| m.pose(None, 0.0).validate().is_err())
        .unwrap_or(true);
    assert!(refused, "a negative index of refraction accepted");
}

/// KHR_materials_specular: `specularFactor` and `specularColorFactor` become the dielectric
/// lobe's weight and tint (a tint above 1 is allowed), the specification's defaults (1 and
/// white) when the extension or a factor is absent; a factor out of its range or of the
/// wrong shape is refused naming the material and the extension.
#[test]
fn material_specular_sets_the_dielectric_lobe() {
    let specular = |extension: Value| {
        let mut json = quad_file(
            json!({ "extensions": { "KHR_materials_specular": extension } }),
            None,
        );
        json["extensionsUsed"] = json!(["KHR_materials_specular"]);
        let model = GltfModel::from_bytes(json.to_string().as_bytes(), None, "specular.gltf")?;
        let scene = model.pose(None, 0.0);
        Ok::<_, lightshow::scene::gltf::GltfError>(
            scene.materials[scene.objects[0].material].dielectric_specular,
        )
    };
    let s = specular(json!({ "specularFactor": 0.25, "specularColorFactor": [2.0, 0.5, 0.0] })).unwrap();
    assert_eq!((s.weight, s.colour), (0.25, glam::Vec3::new(2.0, 0.5, 0.0)));
    let s = specular(json!({})).unwrap();
    assert_eq!((s.weight, s.colour), (1.0, glam::Vec3::ONE), "the defaults");
    let s = specular(json!({ "specularFactor": 0.0 })).unwrap();
    assert_eq!(
        (s.weight, s.colour),
        (0.0, glam::Vec3::ONE),
        "the colour's default"
    );
    for bad in [
        json!({ "specularFactor": 1.5 }),
        json!({ "specularFactor": -0.1 }),
        json!({ "specularFactor": "half" }),
        json!({ "specularColorFactor": [1.0, 1.0] }),
        json!({ "specularColorFactor": [1.0, -1.0, 1.0] }),
        json!(7),
    ] {
        let e = specular(bad.clone()).map(|_| ()).unwrap_err().to_string();
        assert!(
            e.contains("material 0") && e.contains("KHR_materials_specular"),
            "{bad}: {e}"
        );
    }
    // Without the extension the core material: weight 1, untinted.
    let json = quad_file(json!({}), None);
    let model = GltfModel::from_bytes(json.to_string().as_bytes(), None, "plain.gltf").unwrap();
    let scene = model.pose(None, 0.0);
    assert_eq!(
        scene.materials[scene.objects[0].material].dielectric_specular,
        lightshow::scene::DielectricSpecular::DEFAULT
    );
}

/// A black, smooth dielectric quad whose only light is the default sky's reflection, with
/// `KHR_materials_specular` holding `extension`: what the dielectric lobe's weight and tint
/// change, and nothing else.
fn specular_quad(extension: Value, map: Option<&image::RgbaImage>) -> Value {
    let mut json = quad_file(
        json!({
            "pbrMetallicRoughness": { "baseColorFactor": [0.0, 0.0, 0.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.3 },
            "extensions": { "KHR_materials_specular": extension }
        }),
        map,
    );
    json["extensionsUsed"] = json!(["KHR_materials_specular", "KHR_texture_transform"]);
    json
}

/// `json` with a second UV set, TEXCOORD_1, mirroring the first left to right (u' = 1 − u).
fn with_mirrored_uv1(mut json: Value) -> Value {
    let mut b = Bytes::default();
    b.floats(&[1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
    json["buffers"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "uri": b.uri(), "byteLength": 32 }));
    json["bufferViews"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "buffer": 1, "byteOffset": 0, "byteLength": 32 }));
    json["accessors"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2" }));
    json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = json!(3);
    json
}

/// KHR_materials_specular's maps, read: the weight map linear and the colour map sRGB, each
/// with its texCoord and KHR_texture_transform; a texture the file lacks, or a texture info
/// without an index, is refused naming the material and the property.
#[test]
fn specular_maps_are_read_with_their_encodings_and_transforms() {
    let map = map_4x4(|i, j| [200, 40, 200, 40 + 50 * i as u8 + 5 * j as u8]);
    let json = specular_quad(
        json!({
            "specularTexture": { "index": 0, "texCoord": 1 },
            "specularColorTexture": { "index": 0, "extensions": { "KHR_texture_transform": {
                "offset": [0.5, 0.25], "rotation": 0.5, "scale": [2.0, 3.0], "texCoord": 1 } } }
        }),
        Some(&map),
    );
    let scene = import(&with_mirrored_uv1(json.clone())).pose(None, 0.0);
    let m = &scene.materials[scene.objects[0].material];
    let (weight, colour) = (
        m.dielectric_specular.weight_map.expect("a weight map"),
        m.dielectric_specular.colour_map.expect("a colour map"),
    );
    use lightshow::scene::TextureEncoding;
    assert_eq!(scene.textures[weight].encoding, TextureEncoding::Linear);
    assert_eq!(scene.textures[colour].encoding, TextureEncoding::Srgb);
    let t = m.uv_transforms;
    assert_eq!(t.specular.uv_set, 1, "the weight map's texCoord");
    assert_eq!(
        (
            t.specular_colour.offset,
            t.specular_colour.rotation,
            t.specular_colour.scale,
            t.specular_colour.uv_set
        ),
        (Vec2::new(0.5, 0.25), 0.5, Vec2::new(2.0, 3.0), 1),
        "the colour map's transform, its texCoord overriding"
    );
    for (bad, what) in [
        (json!({ "specularTexture": { "index": 3 } }), "specularTexture"),
        (
            json!({ "specularColorTexture": { "texCoord": 0 } }),
            "specularColorTexture",
        ),
        (
            json!({ "specularTexture": { "index": 0, "texCoord": -1 } }),
            "specularTexture.texCoord",
        ),
    ] {
        let e = GltfModel::from_bytes(
            specular_quad(bad, Some(&map)).to_string().as_bytes(),
            None,
            "bad.gltf",
        )
        .map(|_| ())
        .unwrap_err()
        .to_string();
        assert!(e.contains("material 0") && e.contains(what), "{what}: {e}");
    }
}

/// The specification's `sRGB → linear`, written here.
fn srgb_decoded(code: u8) -> f32 {
    let c = f32::from(code) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// KHR_materials_specular's maps drawn: a uniform weight map (alpha 128, purple RGB that
/// must not be read) draws as the factor 128/255, a uniform colour map (sRGB 188) as the
/// factor its decoded value gives; a transformed map draws as the map baked by the
/// specification's formula; texCoord 1 (mirrored here) draws as the mirrored map on set 0.
#[test]
fn specular_maps_draw_as_their_factors_and_baked_maps() {
    let uniform = |texel: [u8; 4]| map_4x4(|_, _| texel);
    let pairs = [
        (
            json!({ "specularTexture": { "index": 0 } }),
            uniform([180, 20, 200, 128]),
            json!({ "specularFactor": 128.0 / 255.0 }),
        ),
        (
            json!({ "specularColorTexture": { "index": 0 }, "specularColorFactor": [10.0, 10.0, 10.0] }),
            uniform([188, 188, 188, 9]),
            json!({ "specularColorFactor": [10.0 * srgb_decoded(188), 10.0 * srgb_decoded(188), 10.0 * srgb_decoded(188)] }),
        ),
    ];
    for (mapped, map, factor) in pairs {
        let a = render_lit(&specular_quad(mapped.clone(), Some(&map)), false);
        let b = render_lit(&specular_quad(factor, None), false);
        let (compared, off) = differing_inside_texels(&a, &b);
        assert!(
            compared > 1000 && off == 0,
            "{mapped}: {off} of {compared} pixels differ from the factor's"
        );
        let lit = a.pixels().filter(|p| p.0[..3].iter().any(|&c| c > 20)).count();
        assert!(
            lit > compared / 2,
            "{mapped}: the reflection shows in only {lit} pixels"
        );
    }

    let weights = map_4x4(|i, j| [180, 20, 200, 20 + 60 * i as u8 + 8 * j as u8]);
    let colours = map_4x4(|i, j| [40 + 60 * i as u8, 200 - 40 * j as u8, 90, 255]);
    for (slot, map, extra) in [
        ("specularTexture", &weights, json!({})),
        (
            "specularColorTexture",
            &colours,
            json!({ "specularColorFactor": [8.0, 8.0, 8.0] }),
        ),
    ] {
        let with = |texture: Value| {
            let mut e = extra.clone();
            e[slot] = texture;
            e
        };
        let untransformed = assert_transform_draws_as_baked(slot, map, false, |texture, map| {
            specular_quad(with(texture), map)
        });

        // The second UV set, u mirrored: as the mirrored map on the first.
        let on_uv1 = render_lit(
            &with_mirrored_uv1(specular_quad(
                with(json!({ "index": 0, "texCoord": 1 })),
                Some(map),
            )),
            false,
        );
        let mirrored = image::imageops::flip_horizontal(map);
        let on_uv0 = render_lit(
            &specular_quad(with(json!({ "index": 0 })), Some(&mirrored)),
            false,
        );
        let (compared, off) = differing_inside_texels(&on_uv1, &on_uv0);
        assert!(
            compared > 1000 && off == 0,
            "{slot} on texCoord 1: {off} of {compared} pixels differ"
        );
        let (_, moved) = differing_inside_texels(&on_uv1, &untransformed);
        assert!(
            moved > compared / 4,
            "{slot}: texCoord 1 changed only {moved} pixels"
        );
    }
}

/// A quad with no light of its own under `KHR_materials_clearcoat` holding `extension`: a
/// black base with no dielectric reflection (`KHR_materials_specular` weight 0), so that all
/// it sends is the coat's; seen by the default sky.
fn coat_quad(extension: Value, map: Option<&image::RgbaImage>) -> Value {
    let mut json = quad_file(
        json!({
            "pbrMetallicRoughness": { "baseColorFactor": [0.0, 0.0, 0.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5 },
            "extensions": {
                "KHR_materials_clearcoat": extension,
                "KHR_materials_specular": { "specularFactor": 0.0 }
            }
        }),
        map,
    );
    json["extensionsUsed"] = json!([
        "KHR_materials_clearcoat",
        "KHR_materials_specular",
        "KHR_texture_transform"
    ]);
    json
}

/// KHR_materials_clearcoat, read: the factors with the specification's defaults (no coat),
/// the three maps linear with their texCoord, transform and the normal map's scale; a
/// factor out of range or a texture the file lacks is refused naming the material.
#[test]
fn material_clearcoat_is_read_with_its_defaults_and_maps() {
    let map = map_4x4(|i, j| [40 * i as u8, 40 * j as u8, 200, 255]);
    let coat = |extension: Value| {
        let json = coat_quad(extension, Some(&map));
        let scene = GltfModel::from_bytes(json.to_string().as_bytes(), None, "coat.gltf")?.pose(None, 0.0);
        let m = &scene.materials[scene.objects[0].material];
        Ok::<_, lightshow::scene::gltf::GltfError>((m.clearcoat, m.uv_transforms, scene.textures.clone()))
    };
    let (c, _, _) = coat(json!({})).unwrap();
    assert_eq!(c, lightshow::scene::Clearcoat::NONE, "the defaults: no coat");
    let (c, t, textures) = coat(json!({
        "clearcoatFactor": 0.75, "clearcoatRoughnessFactor": 0.25,
        "clearcoatTexture": { "index": 0 },
        "clearcoatRoughnessTexture": { "index": 0, "texCoord": 1 },
        "clearcoatNormalTexture": { "index": 0, "scale": 0.5, "extensions": { "KHR_texture_transform": { "rotation": 0.5 } } }
    }))
    .unwrap();
    assert_eq!((c.factor, c.roughness, c.normal_scale), (0.75, 0.25, 0.5));
    for map in [c.factor_map, c.roughness_map, c.normal_map] {
        let index = map.expect("each map read");
        assert_eq!(
            textures[index].encoding,
            lightshow::scene::TextureEncoding::Linear,
            "every coat map is linear"
        );
    }
    assert_eq!(t.clearcoat_roughness.uv_set, 1);
    assert_eq!(t.clearcoat_normal.rotation, 0.5);
    for (bad, what) in [
        (json!({ "clearcoatFactor": 2.0 }), "clearcoatFactor"),
        (
            json!({ "clearcoatRoughnessFactor": -1.0 }),
            "clearcoatRoughnessFactor",
        ),
        (json!({ "clearcoatTexture": { "index": 9 } }), "clearcoatTexture"),
        (
            json!({ "clearcoatNormalTexture": { "index": 0, "scale": "big" } }),
            "scale",
        ),
    ] {
        let e = coat(bad.clone()).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains("material 0") && e.contains(what), "{bad}: {e}");
    }
}

/// KHR_materials_clearcoat's maps drawn: a uniform factor map (red 128) draws as the factor
/// 128/255 and a uniform roughness map (green 128) as the roughness 128/255, whatever their
/// other channels; a transformed factor map as the map baked by the specification's formula;
/// and a uniform coat normal map tilted 30° about the tangent as the quad turned 30° the
/// same way (all the quad sends is the coat's, lit by the sky; orthographic, so the view is
/// the same): the coat takes that normal.
#[test]
fn clearcoat_maps_draw_as_their_factors_baked_maps_and_turned_geometry() {
    let uniform = |texel: [u8; 4]| map_4x4(|_, _| texel);
    for (mapped, map, factor) in [
        (
            json!({ "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.2, "clearcoatTexture": { "index": 0 } }),
            uniform([128, 250, 7, 30]),
            json!({ "clearcoatFactor": 128.0 / 255.0, "clearcoatRoughnessFactor": 0.2 }),
        ),
        (
            json!({ "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 1.0, "clearcoatRoughnessTexture": { "index": 0 } }),
            uniform([250, 128, 7, 30]),
            json!({ "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 128.0 / 255.0 }),
        ),
    ] {
        let a = render_lit(&coat_quad(mapped.clone(), Some(&map)), false);
        let b = render_lit(&coat_quad(factor, None), false);
        let (compared, off) = differing_inside_texels(&a, &b);
        assert!(
            compared > 1000 && off == 0,
            "{mapped}: {off} of {compared} pixels differ from the factor's"
        );
        let lit = a.pixels().filter(|p| p.0[..3].iter().any(|&c| c > 20)).count();
        assert!(
            lit > compared / 2,
            "{mapped}: the coat shows in only {lit} pixels"
        );
    }

    let factors = map_4x4(|i, j| [30 + 60 * i as u8 + 8 * j as u8, 0, 0, 255]);
    let with = |texture: Value| json!({ "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.2, "clearcoatTexture": texture });
    assert_transform_draws_as_baked("the factor map", &factors, false, |texture, map| {
        coat_quad(with(texture), map)
    });

    // The coat's own normal, tilted 30° towards the tangent (+x here: u grows with x).
    let (s, c) = 30f32.to_radians().sin_cos();
    let code = |x: f32| ((x + 1.0) / 2.0 * 255.0).round() as u8;
    let normals = uniform([code(s), 128, code(c), 255]);
    let coat = json!({ "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.4 });
    let mut mapped = coat.clone();
    mapped["clearcoatNormalTexture"] = json!({ "index": 0 });
    let tilted_map = render_lit(&coat_quad(mapped, Some(&normals)), false);
    let mut turned = coat_quad(coat.clone(), None);
    // The quad turned 30° about +y, which takes its normal +z to (sin 30°, 0, cos 30°).
    turned["nodes"][0]["rotation"] =
        json!([0.0, (15f32).to_radians().sin(), 0.0, (15f32).to_radians().cos()]);
    let tilted_geometry = render_lit(&turned, false);
    let flat = render_lit(&coat_quad(coat.clone(), None), false);
    // The middle of the view, which both quads cover (the turned one is cos 30° as wide).
    let middle = |a: &image::RgbaImage, b: &image::RgbaImage| {
        let (mut compared, mut off) = (0, 0);
        for y in SIDE / 4..3 * SIDE / 4 {
            for x in SIDE / 4..3 * SIDE / 4 {
                compared += 1;
                let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
                if (0..3).any(|k| p[k].abs_diff(q[k]) > 2) {
                    off += 1;
                }
            }
        }
        (compared, off)
    };
    let (compared, off) = middle(&tilted_map, &tilted_geometry);
    assert_eq!(
        off, 0,
        "the coat normal map: {off} of {compared} pixels differ from the turned quad"
    );
    // Without a map of its own the coat takes the geometry's normal, not the base's map.
    let mut base_mapped = coat_quad(coat.clone(), Some(&normals));
    base_mapped["materials"][0]["normalTexture"] = json!({ "index": 0 });
    let (compared, off) = middle(&render_lit(&base_mapped, false), &flat);
    assert_eq!(
        off, 0,
        "the base's normal map moved the coat: {off} of {compared} pixels"
    );
    let (_, changed) = middle(&tilted_map, &flat);
    assert!(
        changed > compared / 4,
        "the coat normal map changed only {changed} of {compared} pixels"
    );
}
