//! What the glTF test files share: where the sample models are, and the list of them.

use std::path::{Path, PathBuf};

/// A sample model's path under `tests/data/gltf/`.
pub fn data(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gltf")
        .join(relative)
}

/// Every sample file, in every form it ships in.
pub const SAMPLE_FILES: [&str; 27] = [
    "AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb",
    "Box With Spaces/glTF/Box With Spaces.gltf",
    "AnimatedCube/glTF/AnimatedCube.gltf",
    "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
    "AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf",
    "Box/glTF-Binary/Box.glb",
    "Box/glTF-Embedded/Box.gltf",
    "BoxAnimated/glTF-Binary/BoxAnimated.glb",
    "BoxTextured/glTF-Binary/BoxTextured.glb",
    "ClearCoatTest/glTF-Binary/ClearCoatTest.glb",
    "EmissiveStrengthTest/glTF-Binary/EmissiveStrengthTest.glb",
    "InterpolationTest/glTF-Binary/InterpolationTest.glb",
    "MeshPrimitiveModes/glTF-Embedded/MeshPrimitiveModes.gltf",
    "NormalTangentTest/glTF-Binary/NormalTangentTest.glb",
    "OrientationTest/glTF-Binary/OrientationTest.glb",
    "RiggedSimple/glTF-Binary/RiggedSimple.glb",
    "SimpleMorph/glTF-Embedded/SimpleMorph.gltf",
    "SimpleSkin/glTF-Embedded/SimpleSkin.gltf",
    "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
    "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
    "SpecularTest/glTF-Binary/SpecularTest.glb",
    "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb",
    "TextureEncodingTest/glTF-Binary/TextureEncodingTest.glb",
    "TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb",
    "TextureSettingsTest/glTF-Embedded/TextureSettingsTest.gltf",
    "TextureTransformTest/glTF/TextureTransformTest.gltf",
    "VertexColorTest/glTF-Binary/VertexColorTest.glb",
];
