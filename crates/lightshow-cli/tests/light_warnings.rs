//! The classic-light warning (attenuation a < 1 lets intensity exceed 1 near the light) is
//! said once per light a show writes, however many frames render, and never for a glTF
//! light, which falls off by 1/d² by specification.

mod bin_support;

use std::path::Path;

use bin_support::{lightshow, scratch, stderr};

const WARNING: &str = "so intensity exceeds 1 near the light";

/// Renders three small frames of `source` to `out` (a template), which must succeed.
fn three_frames(source: &Path, out: &Path) -> std::process::Output {
    let (source, out) = (source.to_str().unwrap(), out.to_str().unwrap());
    let args = [
        "render", source, "-o", out, "--frames", "0..3", "--width", "32", "--height", "24",
    ];
    let output = lightshow(&args, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    output
}

#[test]
fn gltf_lights_never_warn_and_classic_ones_once() {
    let dir = scratch("light-warnings");
    // Box with a KHR_lights_punctual point light above it.
    let boxed = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf/Box/glTF-Embedded/Box.gltf");
    let mut json: serde_json::Value = serde_json::from_slice(&std::fs::read(boxed).unwrap()).unwrap();
    let light_node = json["nodes"].as_array().unwrap().len();
    json["nodes"].as_array_mut().unwrap().push(serde_json::json!({
        "name": "bulb",
        "translation": [0.0, 2.0, 1.0],
        "extensions": { "KHR_lights_punctual": { "light": 0 } }
    }));
    let scene = json["scene"].as_u64().unwrap_or(0) as usize;
    json["scenes"][scene]["nodes"]
        .as_array_mut()
        .unwrap()
        .push(light_node.into());
    json["extensionsUsed"] = serde_json::json!(["KHR_lights_punctual"]);
    json["extensions"] = serde_json::json!({
        "KHR_lights_punctual": { "lights": [{ "type": "point", "intensity": 20.0 }] }
    });
    let model = dir.join("lit-box.gltf");
    std::fs::write(&model, serde_json::to_vec(&json).unwrap()).unwrap();
    let gltf = three_frames(&model, &dir.join("box_{frame}.png"));
    assert!(
        !stderr(&gltf).contains(WARNING),
        "a glTF light warned:\n{}",
        stderr(&gltf)
    );

    // A show's classic point light with a = 0.5: one warning for three frames.
    let show = dir.join("classic.toml");
    std::fs::write(
        &show,
        "[[light]]\nname = \"lamp\"\ntype = \"point\"\nposition = [0, 2, 0]\nattenuation = [0.5, 0, 0.1]\n\n\
         [[light]]\nname = \"bulb\"\ntype = \"point\"\nposition = [1, 2, 0]\nattenuation = [1, 0, 0.1]\n",
    )
    .unwrap();
    let classic = three_frames(&show, &dir.join("classic_{frame}.png"));
    let said = stderr(&classic).matches(WARNING).count();
    assert_eq!(
        said,
        1,
        "the classic light's warning, said {said} times:\n{}",
        stderr(&classic)
    );
    assert!(stderr(&classic).contains("light `lamp`"), "{}", stderr(&classic));
    // a = 1 stays within 1 at the light: no warning for `bulb`.
    assert!(!stderr(&classic).contains("light `bulb`"), "{}", stderr(&classic));
}
