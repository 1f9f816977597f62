//! The glTF importer without a GPU: real files pose as their animations say, and broken or
//! hostile files are refused with an error naming the file and the object — never a panic,
//! never an allocation sized by an untrusted count.

mod common;

use std::path::Path;

use common::{SAMPLE_FILES, data};
use glam::{Quat, Vec3};
use lightshow::scene::gltf::{GltfError, GltfModel};

fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// One triangle: three f32 positions then three u16 indices, as a data URI.
fn triangle_buffer() -> (String, usize) {
    let mut bytes = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in v {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2] {
        bytes.extend_from_slice(&i.to_le_bytes());
    }
    bytes.extend_from_slice(&[0, 0]);
    (
        format!("data:application/octet-stream;base64,{}", base64(&bytes)),
        bytes.len(),
    )
}

/// A valid one-triangle file, with `edit` applied to its JSON before serialising.
fn triangle(edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let (uri, length) = triangle_buffer();
    let mut json = serde_json::json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
        "buffers": [{ "uri": uri, "byteLength": length }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 36 },
            { "buffer": 0, "byteOffset": 36, "byteLength": 6 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR" }
        ]
    });
    edit(&mut json);
    serde_json::to_vec(&json).unwrap()
}

fn import(bytes: &[u8]) -> Result<GltfModel, GltfError> {
    GltfModel::from_bytes(bytes, None, "test.gltf")
}

/// `bytes` must be refused with a message holding every one of `needles`.
fn refused(bytes: &[u8], needles: &[&str]) {
    match import(bytes) {
        Ok(_) => panic!("imported a file that should be refused (wanted {needles:?})"),
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with("test.gltf"),
                "error does not name the file: {message}"
            );
            for needle in needles {
                assert!(
                    message.contains(needle),
                    "error {message:?} does not mention {needle:?}"
                );
            }
        }
    }
}

#[test]
fn the_valid_triangle_imports() {
    let model = import(&triangle(|_| {})).expect("valid file");
    assert_eq!(model.scene.meshes.len(), 1);
    assert_eq!(model.scene.meshes[0].indices, vec![0, 1, 2]);
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let e = GltfModel::load(Path::new("/nonexistent/model.glb")).unwrap_err();
    assert!(matches!(e, GltfError::File { .. }), "{e:?}");
    assert!(e.to_string().contains("/nonexistent/model.glb"), "{e}");
}

#[test]
fn invalid_json_is_a_parse_error() {
    refused(b"{ \"asset\": { \"version\": ", &["not a valid glTF file"]);
    refused(b"\x00\x01\x02 garbage", &["not a valid glTF file"]);
}

#[test]
fn a_truncated_glb_is_a_parse_error() {
    let glb = std::fs::read(data("Box/glTF-Binary/Box.glb")).unwrap();
    for cut in [4, 12, 20, glb.len() / 2, glb.len() - 1] {
        let e = GltfModel::from_bytes(&glb[..cut], None, "test.gltf");
        assert!(e.is_err(), "accepted Box.glb cut at {cut} of {} bytes", glb.len());
    }
}

#[test]
fn a_bad_data_uri_is_a_resource_error() {
    refused(
        &triangle(|j| j["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@".into()),
        &["buffer"],
    );
}

#[test]
fn a_missing_external_buffer_says_where_it_looked() {
    let bytes = triangle(|j| j["buffers"][0]["uri"] = "missing.bin".into());
    let e = GltfModel::from_bytes(&bytes, Some(Path::new("/tmp")), "test.gltf").unwrap_err();
    assert!(e.to_string().contains("next to the model"), "{e}");
}

#[test]
fn an_accessor_past_its_buffer_view_is_refused() {
    refused(
        &triangle(|j| j["accessors"][0]["count"] = 30.into()),
        &["accessor 0"],
    );
    refused(
        &triangle(|j| j["accessors"][0]["byteOffset"] = 32.into()),
        &["accessor 0"],
    );
}

#[test]
fn a_buffer_view_past_its_buffer_is_refused() {
    refused(
        &triangle(|j| j["bufferViews"][0]["byteLength"] = 4000.into()),
        &[],
    );
}

#[test]
fn indices_out_of_range_are_refused() {
    // The index accessor read as if it held vertex 7 of 3: point the indices at the
    // positions' bytes, whose u16 halves are large.
    refused(
        &triangle(|j| {
            j["accessors"][1]["bufferView"] = 0.into();
            j["accessors"][1]["byteOffset"] = 12.into();
        }),
        &["primitive 0", "index"],
    );
}

#[test]
fn an_index_count_that_is_not_whole_triangles_is_refused() {
    refused(
        &triangle(|j| j["accessors"][1]["count"] = 2.into()),
        &["primitive 0"],
    );
}

#[test]
fn absurd_counts_are_refused_before_allocation() {
    refused(
        &triangle(|j| j["accessors"][0]["count"] = 4_000_000_000u64.into()),
        &["accessor 0", "more than"],
    );
}

#[test]
fn non_finite_transforms_are_refused() {
    // JSON has no NaN; a value past f32's range parses to infinity.
    refused(
        &triangle(|j| j["nodes"][0]["translation"] = serde_json::json!([1e39, 0.0, 0.0])),
        &["nodes[0].translation[0]", "inf", "finite"],
    );
}

#[test]
fn non_finite_and_absurd_values_are_refused_with_their_json_path() {
    use serde_json::json;
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|j| j["nodes"][0]["scale"] = json!([1.0, 1e39, 1.0])),
            "nodes[0].scale[1]",
        ),
        (
            Box::new(|j| j["nodes"][0]["rotation"] = json!([0.0, 0.0, 0.0, 2.0])),
            "nodes[0].rotation",
        ),
        (
            Box::new(|j| j["nodes"][0]["translation"] = json!([1e17, 0.0, 0.0])),
            "nodes[0].translation[0]",
        ),
        (
            Box::new(|j| {
                j["nodes"][0]["matrix"] = json!([1e39, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])
            }),
            "nodes[0].matrix[0]",
        ),
        (
            Box::new(|j| {
                j["cameras"] = json!([{ "type": "orthographic",
                    "orthographic": { "xmag": 1e300, "ymag": 1.0, "znear": 0.1, "zfar": 10.0 } }]);
                j["nodes"][0]["camera"] = json!(0);
            }),
            "cameras[0].orthographic.xmag",
        ),
        (
            Box::new(|j| {
                j["cameras"] = json!([{ "type": "perspective",
                    "perspective": { "yfov": 0.8, "znear": 2.0, "zfar": 1.0 } }]);
            }),
            "cameras[0].perspective.zfar",
        ),
        (
            Box::new(|j| {
                j["extensionsUsed"] = json!(["KHR_texture_transform"]);
                j["images"] = json!([{ "uri": "data:image/png;base64,AA==" }]);
                j["textures"] = json!([{ "source": 0 }]);
                j["materials"] = json!([{ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0,
                    "extensions": { "KHR_texture_transform": { "scale": [1e300, 1.0] } } } } }]);
                j["meshes"][0]["primitives"][0]["material"] = json!(0);
            }),
            "materials[0].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform.scale[0]",
        ),
        (
            Box::new(|j| {
                j["extensionsUsed"] = json!(["KHR_lights_punctual"]);
                j["extensions"] = json!({ "KHR_lights_punctual": { "lights": [
                    { "type": "point", "intensity": 1e39 } ] } });
            }),
            "extensions.KHR_lights_punctual.lights[0].intensity",
        ),
        (
            Box::new(|j| {
                j["extensionsUsed"] = json!(["KHR_lights_punctual"]);
                j["extensions"] = json!({ "KHR_lights_punctual": { "lights": [
                    { "type": "spot", "spot": { "innerConeAngle": 0.9, "outerConeAngle": 0.5 } } ] } });
            }),
            "extensions.KHR_lights_punctual.lights[0].spot.innerConeAngle",
        ),
        (
            Box::new(|j| j["meshes"][0]["weights"] = json!([1e39])),
            "meshes[0].weights",
        ),
    ];
    for (edit, path) in cases {
        refused(&triangle(|j| edit(j)), &[path]);
    }
}

#[test]
fn sparse_offsets_that_overflow_are_refused_not_wrapped() {
    for offset in [u64::MAX - 3, 1 << 62] {
        refused(
            &triangle(|j| {
                j["accessors"][0]["sparse"] = serde_json::json!({
                    "count": 1,
                    "indices": { "bufferView": 1, "byteOffset": offset, "componentType": 5123 },
                    "values": { "bufferView": 0, "byteOffset": 0 }
                })
            }),
            &["accessor 0"],
        );
    }
}

#[test]
fn an_orthographic_camera_may_have_znear_zero_and_a_data_uri_no_media_type() {
    // Both valid glTF: `znear` of an orthographic camera is ≥ 0; `data:;base64,` has no type.
    let camera = triangle(|j| {
        j["cameras"] = serde_json::json!([{ "type": "orthographic",
            "orthographic": { "xmag": 1.0, "ymag": 1.0, "znear": 0.0, "zfar": 10.0 } }]);
        j["nodes"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({ "camera": 0, "translation": [0.0, 0.0, 3.0] }));
        j["scenes"][0]["nodes"] = serde_json::json!([0, 1]);
    });
    import(&camera).unwrap_or_else(|e| panic!("{e}"));
    let (uri, _) = triangle_buffer();
    let untyped = uri.replacen("data:application/octet-stream;base64,", "data:;base64,", 1);
    import(&triangle(|j| j["buffers"][0]["uri"] = untyped.clone().into())).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn data_uris_are_read_case_blind_and_may_hold_any_byte() {
    let (uri, _) = triangle_buffer();
    let upper = uri
        .replacen("data:", "DATA:", 1)
        .replacen(";base64,", ";BASE64,", 1);
    assert!(import(&triangle(|j| j["buffers"][0]["uri"] = upper.clone().into())).is_ok());
}

#[test]
fn an_infinite_morph_target_is_refused_naming_its_accessor() {
    // A morph target whose POSITION displacement holds +inf.
    let mut bytes = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        v.iter().for_each(|c| bytes.extend_from_slice(&c.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0] {
        bytes.extend_from_slice(&i.to_le_bytes());
    }
    for v in [[f32::INFINITY, 0.0, 0.0], [0.0; 3], [0.0; 3]] {
        v.iter().for_each(|c| bytes.extend_from_slice(&c.to_le_bytes()));
    }
    let file = triangle(|j| {
        j["buffers"][0] = serde_json::json!({
            "uri": format!("data:application/octet-stream;base64,{}", base64(&bytes)),
            "byteLength": bytes.len() });
        j["bufferViews"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({ "buffer": 0, "byteOffset": 44, "byteLength": 36 }));
        j["accessors"].as_array_mut().unwrap().push(serde_json::json!(
            { "bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3" }));
        j["meshes"][0]["primitives"][0]["targets"] = serde_json::json!([{ "POSITION": 2 }]);
        j["meshes"][0]["weights"] = serde_json::json!([0.5]);
    });
    refused(&file, &["accessor 2", "inf", "finite"]);
}

#[test]
fn a_zero_scale_is_legal_and_hides_the_node() {
    // Animations scale nodes to zero to hide them; the file is valid.
    let model = import(&triangle(|j| {
        j["nodes"][0]["scale"] = serde_json::json!([0.0, 0.0, 0.0])
    }))
    .expect("zero scale");
    model
        .scene
        .validate()
        .expect("a scene with a hidden node is valid");
}

#[test]
fn an_unsupported_required_extension_is_refused_by_name() {
    refused(
        &triangle(|j| {
            j["extensionsUsed"] = serde_json::json!(["KHR_draco_mesh_compression"]);
            j["extensionsRequired"] = serde_json::json!(["KHR_draco_mesh_compression"]);
        }),
        &[
            "KHR_draco_mesh_compression",
            "does not support",
            "without Draco compression",
        ],
    );
    // The compression extensions say what to do; others only what is missing.
    for (extension, hint) in [
        ("KHR_draco_mesh_compression", "gltf-transform meshopt"),
        ("KHR_texture_basisu", "PNG or JPEG"),
        ("KHR_materials_sheen", "does not support"),
    ] {
        refused(
            &triangle(|j| {
                j["extensionsUsed"] = serde_json::json!([extension]);
                j["extensionsRequired"] = serde_json::json!([extension]);
            }),
            &[extension, hint],
        );
    }
}

#[test]
fn an_optional_unsupported_extension_is_ignored() {
    import(&triangle(|j| {
        j["extensionsUsed"] = serde_json::json!(["EXT_unknown_thing"])
    }))
    .expect("optional extension");
}

#[test]
fn a_node_cycle_is_refused() {
    refused(
        &triangle(|j| {
            j["nodes"] = serde_json::json!([{ "mesh": 0, "children": [1] }, { "children": [0] }]);
        }),
        &[],
    );
}

#[test]
fn a_skin_with_too_many_joints_is_refused() {
    refused(
        &triangle(|j| {
            let joints: Vec<usize> = vec![0; 100_000];
            j["skins"] = serde_json::json!([{ "joints": joints }]);
        }),
        &["skin 0", "joints"],
    );
}

#[test]
fn every_sample_file_imports() {
    for file in SAMPLE_FILES {
        let model = GltfModel::load(&data(file)).unwrap_or_else(|e| panic!("{e}"));
        assert!(!model.scene.objects.is_empty(), "{file}: no objects");
        model.scene.validate().unwrap_or_else(|e| panic!("{file}: {e}"));
    }
}

/// AnimatedTriangle turns about +Z by 90° per quarter second (LINEAR keys at 0, 90, 180,
/// 270, 360°): between keys the rotation is the slerp, 45° at 0.125 s.
#[test]
fn the_animated_triangle_turns_as_its_keys_say() {
    let model = GltfModel::load(&data("AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf")).unwrap();
    for (time, degrees) in [
        (0.0f32, 0.0f32),
        (0.125, 45.0),
        (0.25, 90.0),
        (0.5, 180.0),
        (0.875, 315.0),
    ] {
        let scene = model.pose(Some(0), time);
        let turned = scene.objects[0].transform.transform_vector3(Vec3::X);
        let expected = Quat::from_rotation_z(degrees.to_radians()) * Vec3::X;
        assert!(
            (turned - expected).length() < 1e-4,
            "t={time}: X goes to {turned}, expected {expected}"
        );
    }
}

/// SimpleSparseAccessor's sparse values raise part of the plane: the imported positions are
/// not all at the base accessor's height.
#[test]
fn sparse_accessors_replace_their_values() {
    for file in [
        "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
        "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
    ] {
        let model = GltfModel::load(&data(file)).unwrap();
        let ys: Vec<f32> = model.scene.meshes[0]
            .vertices
            .iter()
            .map(|v| v.position.y)
            .collect();
        let raised = ys.iter().filter(|&&y| y > 0.5).count();
        assert!(
            raised > 0 && raised < ys.len(),
            "{file}: {raised} of {} vertices raised",
            ys.len()
        );
    }
}

/// InterpolationTest: STEP holds each key's value until the next key; at every key time
/// every channel's node shows its key value (the middle of a CUBICSPLINE triple).
#[test]
fn interpolation_test_hits_every_key() {
    let model = GltfModel::load(&data("InterpolationTest/glTF-Binary/InterpolationTest.glb")).unwrap();
    for (a, animation) in model.animations.iter().enumerate() {
        for channel in &animation.channels {
            for (k, &time) in channel.times.iter().enumerate() {
                let value = channel.sample(time);
                let key = match channel.interpolation {
                    lightshow::scene::gltf::Interpolation::CubicSpline => {
                        &channel.values[(3 * k + 1) * channel.width..(3 * k + 2) * channel.width]
                    }
                    _ => &channel.values[k * channel.width..(k + 1) * channel.width],
                };
                for (v, e) in value.iter().zip(key) {
                    assert!(
                        (v - e).abs() < 1e-4,
                        "animation {a}, key {k}: {value:?} vs {key:?}"
                    );
                }
                if channel.interpolation == lightshow::scene::gltf::Interpolation::Step
                    && let Some(&next) = channel.times.get(k + 1)
                {
                    let held = channel.sample(time + 0.9 * (next - time));
                    assert_eq!(&held[..], key, "animation {a}: STEP does not hold key {k}");
                }
            }
        }
    }
}

#[test]
fn a_scene_with_nothing_to_draw_says_so() {
    refused(
        &triangle(|j| j["nodes"] = serde_json::json!([{ "name": "empty" }])),
        &["nothing to draw"],
    );
}

/// Inputs the fuzzer (`examples/fuzz_gltf.rs`) found panicking the importer (or the gltf
/// crate under it) are refused with an error now.
#[test]
fn fuzzer_finds_are_refused_without_panicking() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf-fuzz");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if !matches!(path.extension().and_then(|e| e.to_str()), Some("glb" | "gltf")) {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let outcome = GltfModel::from_bytes(&bytes, None, &path.display().to_string());
        assert!(outcome.is_err(), "{} imported", path.display());
        seen += 1;
    }
    assert!(seen >= 10, "only {seen} fuzzer finds in {}", dir.display());
}

/// OrientationTest: every arrow (rotated by a quaternion, or by a matrix) points at the
/// target of its colour. The arrow's axis runs from its node's origin to its vertices' mean;
/// a transposed rotation turns it away by twice its angle (20° or more for every arrow: the
/// nodes turn by 10° to 70°).
#[test]
fn orientation_test_arrows_point_at_their_targets() {
    let model = GltfModel::load(&data("OrientationTest/glTF-Binary/OrientationTest.glb")).unwrap();
    let centre = |node: &str| {
        let n = model.nodes.iter().find(|n| n.name == node).unwrap();
        let object = &model.scene.objects[n.objects[0]];
        let mesh = &model.scene.meshes[object.mesh];
        let points: Vec<Vec3> = mesh
            .vertices
            .iter()
            .map(|v| object.transform.transform_point3(v.position))
            .collect();
        (object.transform.transform_point3(Vec3::ZERO), points)
    };
    for axis in ["X1", "X2", "Y1", "Y2", "Z1", "Z2"] {
        let (origin, arrow) = centre(&format!("Arrow{axis}"));
        let tip = arrow.iter().sum::<Vec3>() / arrow.len() as f32;
        let (_, target) = centre(&format!("Target{axis}"));
        let target_centre = target.iter().sum::<Vec3>() / target.len() as f32;
        let angle = (tip - origin).angle_between(target_centre - origin).to_degrees();
        // The arrows' mean vertex sits 5-7° off their pointing line (measured; the heads are
        // not symmetric): 10° passes those and fails a rotation turned 20° or more.
        assert!(
            angle < 10.0,
            "Arrow{axis} points {angle:.1}° away from Target{axis}"
        );
    }
}

/// `--camera` over a model with cameras of its own: the model's come first, then the show's,
/// by index and by name, and an index one past the last is refused. (A blind `cargo mutants`
/// shard found both the offset and the bound unguarded: the sample models have no cameras.)
#[test]
fn show_cameras_come_after_the_models_own() {
    use lightshow_show::{Show, ShowView};
    let dir = std::env::temp_dir().join(format!("lightshow-show-cameras-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = triangle(|j| {
        j["cameras"] = serde_json::json!([
            { "type": "perspective", "name": "model-a", "perspective": { "yfov": 0.8, "znear": 0.1 } },
            { "type": "perspective", "name": "model-b", "perspective": { "yfov": 0.6, "znear": 0.1 } }
        ]);
        j["nodes"] = serde_json::json!([
            { "mesh": 0 },
            { "camera": 0, "translation": [0.0, 0.0, 3.0] },
            { "camera": 1, "translation": [0.0, 0.0, 5.0] }
        ]);
        j["scenes"] = serde_json::json!([{ "nodes": [0, 1, 2] }]);
    });
    std::fs::write(dir.join("tri.gltf"), model).unwrap();
    std::fs::write(
        dir.join("show.toml"),
        "[scene]\nmodel = \"tri.gltf\"\n\
         [[camera]]\nname = \"show-a\"\neye = [0, 0, 4]\ntarget = [0, 0, 0]\n\
         [[camera]]\nname = \"show-b\"\neye = [4, 0, 0]\ntarget = [0, 0, 0]\n",
    )
    .unwrap();
    let show = Show::load(&dir.join("show.toml")).unwrap();
    assert_eq!(show.find_camera("0"), Ok(ShowView::ModelCamera(0)));
    assert_eq!(show.find_camera("model-b"), Ok(ShowView::ModelCamera(1)));
    assert_eq!(show.find_camera("2"), Ok(ShowView::Camera(0)));
    assert_eq!(show.find_camera("3"), Ok(ShowView::Camera(1)));
    assert_eq!(show.find_camera("show-b"), Ok(ShowView::Camera(1)));
    let e = show.find_camera("4").unwrap_err();
    assert!(e.contains("there are 4 camera(s)"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

/// A model without lights gets a headlight; when the camera is moved (`--look-at`,
/// `--camera-position`), the headlight turns with it, from the new eye towards the target.
/// (Found unguarded by the same `cargo mutants` shard.)
#[test]
fn the_headlight_follows_a_moved_camera() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb");
    let model = GltfModel::load(&path).unwrap();
    let show = lightshow_show::Show::of_model(model, None, &path);
    let mut scene = show.pose(0.0);
    let directional = |scene: &lightshow::scene::Scene| -> Vec<glam::Vec3> {
        scene
            .lights
            .iter()
            .filter_map(|l| match l.kind {
                lightshow::scene::LightKind::Directional { direction } => Some(direction),
                _ => None,
            })
            .collect()
    };
    assert_eq!(directional(&scene).len(), 1, "one headlight: {:?}", scene.lights);
    scene.camera.eye = glam::Vec3::new(7.0, 1.0, 0.5);
    scene.camera.target = glam::Vec3::new(0.0, 0.5, 0.0);
    show.aim_headlight(&mut scene);
    let d = directional(&scene)[0].normalize();
    let towards_eye = (scene.camera.eye - scene.camera.target).normalize();
    assert!(
        (d - towards_eye).length() < 1e-5,
        "headlight {d:?}, eye direction {towards_eye:?}"
    );
}
