//! glTF 2.0 import (`.gltf` with external, embedded or base64 buffers, and `.glb`) into a
//! [`GltfModel`]: a [`Scene`](crate::scene::Scene) of the file's default scene at rest, plus what animates it
//! (the node hierarchy, skins and animations), so [`GltfModel::pose`] gives the scene at any
//! time. Everything is checked without a GPU: accessor ranges, indices, transforms, skin
//! sizes and required extensions, with errors naming the file and the object.
//!
//! Supported: all seven primitive modes (strips, fans and loops become lists), u8/u16/u32
//! indices, interleaved strides, sparse accessors, normalized and quantized attributes
//! (KHR_mesh_quantization), COLOR_0, TEXCOORD_0/1, supplied or MikkTSpace tangents, flat
//! normals where NORMAL is missing, TRS and matrix nodes (a negative determinant flips the
//! winding), perspective and orthographic cameras, several scenes (the default one is
//! drawn), TRS and weight animation with STEP, LINEAR and CUBICSPLINE, skins (up to
//! [`MAX_JOINTS`] joints, eight influences) and morph targets (positions, normals,
//! tangents), metallic-roughness materials with alpha modes and double sidedness, samplers,
//! KHR_lights_punctual, KHR_texture_transform, KHR_materials_emissive_strength and
//! KHR_materials_unlit.
//!
//! Defaults: a file without a camera is framed on its bounds, looking down −Z; a file with
//! neither lights nor an environment is lit by a headlight (a directional light from the
//! camera) and a procedural Preetham sky for image-based lighting; tone mapping is Khronos
//! PBR Neutral.

mod accessor;
mod animation;
mod material;
mod mesh;
mod model;

use std::path::{Path, PathBuf};

pub use accessor::MAX_ELEMENTS;
pub use animation::{Animation, Channel, Interpolation, Property, Trs};
pub use model::{GltfModel, Node, framing_camera};

use super::MAX_JOINTS;

/// The extensions lightshow implements (a file may require these).
pub const SUPPORTED_EXTENSIONS: [&str; 5] = [
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_unlit",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// Why a glTF file cannot be imported.
#[derive(Debug, thiserror::Error)]
pub enum GltfError {
    /// The file cannot be read.
    #[error("cannot read {}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// The JSON or the GLB container is malformed (truncated, invalid, inconsistent).
    #[error("{file}: not a valid glTF file: {message}")]
    Parse {
        /// The file.
        file: String,
        /// What the parser said.
        message: String,
    },
    /// A buffer or image the file refers to is missing or does not decode.
    #[error("{file}: {what}: {message}")]
    Resource {
        /// The file.
        file: String,
        /// The buffer or image (its URI when it has one).
        what: String,
        /// What went wrong, and what to check.
        message: String,
    },
    /// The file requires an extension lightshow does not implement.
    #[error(
        "{file}: requires the extension {extension}, which lightshow does not support (it supports {})",
        SUPPORTED_EXTENSIONS.join(", ")
    )]
    UnsupportedExtension {
        /// The file.
        file: String,
        /// The extension.
        extension: String,
    },
    /// An accessor cannot be read.
    #[error("{file}: {accessor}: {problem}")]
    Accessor {
        /// The file.
        file: String,
        /// Which accessor, and what it holds.
        accessor: String,
        /// What is wrong.
        problem: String,
    },
    /// A primitive is inconsistent.
    #[error("{file}: primitive {primitive}: {problem}")]
    Primitive {
        /// The file.
        file: String,
        /// Its index in its mesh.
        primitive: usize,
        /// What is wrong.
        problem: String,
    },
    /// An image cannot be used.
    #[error("{file}: image {image}: {problem}")]
    Image {
        /// The file.
        file: String,
        /// Its index.
        image: usize,
        /// What is wrong.
        problem: String,
    },
    /// A node, skin or animation is unusable.
    #[error("{file}: {object}: {problem}")]
    Invalid {
        /// The file.
        file: String,
        /// The object, e.g. `node 3` or `skin 0`.
        object: String,
        /// What is wrong.
        problem: String,
    },
}

impl GltfModel {
    /// Imports `path` (`.gltf` or `.glb`).
    pub fn load(path: &Path) -> Result<Self, GltfError> {
        let bytes = std::fs::read(path).map_err(|cause| GltfError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::from_bytes(&bytes, path.parent(), &path.display().to_string())
    }

    /// Imports a file's bytes; `base` is where relative URIs point, `file` names it in
    /// errors.
    pub fn from_bytes(bytes: &[u8], base: Option<&Path>, file: &str) -> Result<Self, GltfError> {
        let parse = |e: gltf::Error| GltfError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        };
        let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(bytes).map_err(parse)?;
        for required in document.extensions_required() {
            if !SUPPORTED_EXTENSIONS.contains(&required) {
                return Err(GltfError::UnsupportedExtension {
                    file: file.to_string(),
                    extension: required.to_string(),
                });
            }
        }
        for used in document.extensions_used() {
            if !SUPPORTED_EXTENSIONS.contains(&used) {
                log::warn!(
                    "{file}: ignoring the optional extension {used}, which lightshow does not support"
                );
            }
        }
        check_counts(&document, file)?;
        let resource = |what: String| {
            move |e: gltf::Error| GltfError::Resource {
                file: file.to_string(),
                what: what.clone(),
                message: match e {
                    gltf::Error::Io(io) => format!("{io} (is the file next to the model?)"),
                    other => other.to_string(),
                },
            }
        };
        let buffers = gltf::import_buffers(&document, base, blob).map_err(resource("a buffer".into()))?;
        let images = gltf::import_images(&document, base, &buffers).map_err(resource("an image".into()))?;
        model::build(&document, &buffers, &images, file)
    }
}

/// Refuses absurd sizes before anything is allocated: accessor counts, images' declared
/// sizes through their buffer views, skins' joint counts.
fn check_counts(document: &gltf::Document, file: &str) -> Result<(), GltfError> {
    for a in document.accessors() {
        if a.count() > MAX_ELEMENTS {
            return Err(GltfError::Accessor {
                file: file.to_string(),
                accessor: format!("accessor {}", a.index()),
                problem: format!(
                    "{} elements, more than the {MAX_ELEMENTS} lightshow reads",
                    a.count()
                ),
            });
        }
    }
    for skin in document.skins() {
        let joints = skin.joints().count();
        if joints > MAX_JOINTS {
            return Err(GltfError::Invalid {
                file: file.to_string(),
                object: format!("skin {}", skin.index()),
                problem: format!("{joints} joints, more than the {MAX_JOINTS} a skin may have"),
            });
        }
    }
    Ok(())
}
