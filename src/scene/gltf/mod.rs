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
mod clearcoat;
mod extension_textures;
mod material;
mod mesh;
mod meshopt;
mod model;
mod precount;
mod resources;
mod specular;
mod values;

use std::path::Path;

pub use accessor::MAX_ELEMENTS;
pub use animation::{Animation, Channel, Interpolation, Property, Trs};
pub use model::{GltfModel, Node, framing_camera, orbit_camera};
pub use values::MAX_MAGNITUDE;

use super::MAX_JOINTS;
use crate::files::{FileError, LoadOptions, MemoryBudget, ReadScope, read_regular};

/// The extensions lightshow implements (a file may require these).
pub const SUPPORTED_EXTENSIONS: [&str; 11] = [
    "EXT_mesh_gpu_instancing",
    "EXT_meshopt_compression",
    "KHR_lights_punctual",
    "KHR_materials_clearcoat",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_unlit",
    "KHR_materials_variants",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// What to do about a required extension lightshow lacks, where something can be done: the
/// compression extensions that gltfpack, gltf-transform and Blender's exporter write.
fn unsupported_extension_hint(extension: &str) -> &'static str {
    match extension {
        "KHR_draco_mesh_compression" => {
            "; lightshow does not decode Draco meshes: export the file without Draco compression (Blender's \
             glTF exporter with compression off), or write it again with a tool that decodes it, such as \
             gltf-transform (`gltf-transform meshopt in.glb out.glb` makes meshoptimizer compression, which \
             lightshow reads)"
        }
        "KHR_texture_basisu" => {
            "; lightshow does not transcode KTX2 (Basis Universal) textures: export the file with PNG or JPEG \
             textures, or convert them with a tool such as gltf-transform"
        }
        _ => "",
    }
}

/// Why a glTF file cannot be imported.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GltfError {
    /// The file, or a file it names, cannot be read: confined, not regular, too large, over
    /// the load's memory budget, or missing.
    #[error("{file}: {source}")]
    File {
        /// The glTF file.
        file: String,
        /// Why.
        source: FileError,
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
        "{file}: requires the extension {extension}, which lightshow does not support (it supports {}){}",
        SUPPORTED_EXTENSIONS.join(", "),
        unsupported_extension_hint(extension)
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
    /// Imports `path` (`.gltf` or `.glb`) with the default [`LoadOptions`]: references read
    /// only under the file's folder, within a quarter of the machine's memory.
    pub fn load(path: &Path) -> Result<Self, GltfError> {
        Self::load_with(path, &LoadOptions::default())
    }

    /// Imports `path` under `options` (folders its references may also read, the memory
    /// budget, lenient images).
    pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Self, GltfError> {
        Self::load_within(path, options, &MemoryBudget::new(options.max_memory))
    }

    /// [`GltfModel::load_with`] charging `budget`, which the caller's load shares (a show's
    /// model and its textures are one load).
    pub(crate) fn load_within(
        path: &Path,
        options: &LoadOptions,
        budget: &MemoryBudget,
    ) -> Result<Self, GltfError> {
        let file = path.display().to_string();
        let bytes = read_regular(
            path,
            budget.remaining(),
            "what is left of the load's memory budget",
        )
        .map_err(|source| GltfError::File {
            file: file.clone(),
            source,
        })?;
        Self::from_bytes_within(
            &bytes,
            Some(crate::files::folder_of(path)),
            &file,
            options,
            budget,
        )
    }

    /// Imports a file's bytes with the default [`LoadOptions`]; `base` is the folder relative
    /// URIs resolve in (none: the file may name no external file), `file` names it in errors.
    pub fn from_bytes(bytes: &[u8], base: Option<&Path>, file: &str) -> Result<Self, GltfError> {
        Self::from_bytes_with(bytes, base, file, &LoadOptions::default())
    }

    /// [`GltfModel::from_bytes`] under `options`.
    pub fn from_bytes_with(
        bytes: &[u8],
        base: Option<&Path>,
        file: &str,
        options: &LoadOptions,
    ) -> Result<Self, GltfError> {
        Self::from_bytes_within(bytes, base, file, options, &MemoryBudget::new(options.max_memory))
    }

    fn from_bytes_within(
        bytes: &[u8],
        base: Option<&Path>,
        file: &str,
        options: &LoadOptions,
        budget: &MemoryBudget,
    ) -> Result<Self, GltfError> {
        let parse = |e: gltf::Error| GltfError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        };
        let file_error = |source: FileError| GltfError::File {
            file: file.to_string(),
            source,
        };
        // The gltf crate subtracts the header's size from the GLB's declared length
        // unchecked: refuse a declared length shorter than the header first.
        if bytes.starts_with(b"glTF") {
            let declared = bytes
                .get(8..12)
                .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
            if declared.is_none_or(|length| length < 12) {
                return Err(GltfError::Parse {
                    file: file.to_string(),
                    message: "the GLB header is truncated or declares a length under its own 12 bytes".into(),
                });
            }
        }
        let ctx = resources::LoadContext {
            file,
            scope: base
                .map(|b| ReadScope::new(b, options))
                .transpose()
                .map_err(file_error)?,
            budget,
            options,
        };
        ctx.budget
            .charge(bytes.len() as u64, || "the file's bytes".into())
            .map_err(file_error)?;
        precount::precount(bytes, file)?;
        let gltf::Gltf { document, blob } =
            gltf::Gltf::from_slice_without_validation(bytes).map_err(parse)?;
        if let Some(blob) = &blob {
            // The crate's copy of the binary chunk.
            ctx.budget
                .charge(blob.len() as u64, || "the GLB's binary chunk".into())
                .map_err(file_error)?;
        }
        // Unsupported required extensions first: the crate's validation would call them
        // invalid, where the truth is that lightshow does not implement them.
        for required in document.extensions_required() {
            if !SUPPORTED_EXTENSIONS.contains(&required) {
                return Err(GltfError::UnsupportedExtension {
                    file: file.to_string(),
                    extension: required.to_string(),
                });
            }
        }
        validate_json(&document).map_err(parse)?;
        for used in document.extensions_used() {
            if !SUPPORTED_EXTENSIONS.contains(&used) {
                log::warn!(
                    "{file}: ignoring the optional extension {used}, which lightshow does not support"
                );
            }
        }
        check_counts(&document, file)?;
        values::check_values(&document, file)?;
        let mut buffers = resources::buffers(&document, blob, &ctx)?;
        meshopt::decode_views(&document, &mut buffers, file)?;
        check_images(&document, &buffers, file)?;
        let images = resources::images(&document, &buffers, &ctx)?;
        model::build(&document, &buffers, &images, &ctx)
    }
}

/// What the image import would otherwise slice unchecked: an image needs a URI or a buffer
/// view, a buffer view needs a MIME type, and the view must lie inside its buffer.
fn check_images(
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    file: &str,
) -> Result<(), GltfError> {
    let root = document.as_json();
    for (i, image) in root.images.iter().enumerate() {
        let problem = match (&image.buffer_view, &image.uri) {
            (Some(view), _) => match root.buffer_views.get(view.value()) {
                None => Some(format!("its bufferView {} does not exist", view.value())),
                Some(_) if image.mime_type.is_none() => {
                    Some("it is stored in a bufferView but has no mimeType (image/png or image/jpeg)".into())
                }
                Some(v) => {
                    let length = buffers.get(v.buffer.value()).map_or(0, |b| b.0.len());
                    let end = v.byte_offset.map_or(0, |o| o.0).checked_add(v.byte_length.0);
                    (end.is_none_or(|end| end > length as u64)).then(|| {
                        format!(
                            "its bufferView {} runs past the end of buffer {} ({length} bytes)",
                            view.value(),
                            v.buffer.value()
                        )
                    })
                }
            },
            (None, None) => Some("it has neither a uri nor a bufferView".into()),
            (None, Some(_)) => None,
        };
        if let Some(problem) = problem {
            return Err(GltfError::Image {
                file: file.to_string(),
                image: i,
                problem,
            });
        }
    }
    Ok(())
}

/// The gltf crate's own checks (indices in range, required fields), as `Gltf::from_slice`
/// runs them.
fn validate_json(document: &gltf::Document) -> Result<(), gltf::Error> {
    use gltf::json::validation::{Checked, Error, Validate};
    let root = document.as_json();
    // gltf-json 1.4's primitive hook indexes the accessors by POSITION before the bounds
    // check: check every primitive's POSITION index first.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive
                .attributes
                .get(&Checked::Valid(gltf::json::mesh::Semantic::Positions));
            if position.is_some_and(|a| a.value() >= root.accessors.len()) {
                let path = gltf::json::Path::new()
                    .field("meshes")
                    .index(m)
                    .field("primitives")
                    .index(p)
                    .field("attributes")
                    .key("POSITION");
                return Err(gltf::Error::Validation(vec![(path, Error::IndexOutOfBounds)]));
            }
        }
    }
    let mut errors = Vec::new();
    // The crate calls a required extension it does not know unsupported; lightshow has
    // checked those against its own list (SUPPORTED_EXTENSIONS) before this, and implements
    // some the crate does not know (KHR_mesh_quantization, EXT_meshopt_compression).
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        let path = path();
        let required = path.to_string().starts_with("extensionsRequired[");
        if !(matches!(error, Error::Unsupported) && required) {
            errors.push((path, error))
        }
    });
    if errors.is_empty() {
        Ok(())
    } else {
        Err(gltf::Error::Validation(errors))
    }
}

/// The most objects of each kind a file may hold: far above the Khronos samples and
/// production scenes (a city block is some 10⁴ nodes), far below what would exhaust memory or
/// time before the budget is reached.
pub const MAX_COUNTS: [(&str, usize); 13] = [
    ("nodes", 1 << 20),
    ("meshes", 1 << 18),
    ("materials", 1 << 18),
    ("accessors", 1 << 20),
    ("bufferViews", 1 << 20),
    ("buffers", 1 << 12),
    ("images", 1 << 14),
    ("textures", 1 << 16),
    ("samplers", 1 << 12),
    ("skins", 1 << 14),
    ("animations", 1 << 14),
    ("cameras", 1 << 14),
    ("scenes", 1 << 14),
];

/// The most primitives (draws) a file's meshes may hold in all.
pub const MAX_PRIMITIVES: usize = 1 << 18;

/// Refuses absurd sizes before anything is allocated: accessor counts, images' declared
/// sizes through their buffer views, skins' joint counts.
fn check_counts(document: &gltf::Document, file: &str) -> Result<(), GltfError> {
    let root = document.as_json();
    let counts = [
        ("nodes", root.nodes.len()),
        ("meshes", root.meshes.len()),
        ("materials", root.materials.len()),
        ("accessors", root.accessors.len()),
        ("bufferViews", root.buffer_views.len()),
        ("buffers", root.buffers.len()),
        ("images", root.images.len()),
        ("textures", root.textures.len()),
        ("samplers", root.samplers.len()),
        ("skins", root.skins.len()),
        ("animations", root.animations.len()),
        ("cameras", root.cameras.len()),
        ("scenes", root.scenes.len()),
    ];
    for (what, count) in counts {
        let cap = MAX_COUNTS
            .iter()
            .find(|(name, _)| *name == what)
            .map_or(usize::MAX, |(_, cap)| *cap);
        if count > cap {
            return Err(GltfError::Invalid {
                file: file.to_string(),
                object: format!("`{what}`"),
                problem: format!("{count} of them, more than the {cap} lightshow loads"),
            });
        }
    }
    let primitives: usize = root.meshes.iter().map(|m| m.primitives.len()).sum();
    if primitives > MAX_PRIMITIVES {
        return Err(GltfError::Invalid {
            file: file.to_string(),
            object: "`meshes`".into(),
            problem: format!(
                "{primitives} primitives in all, more than the {MAX_PRIMITIVES} lightshow loads"
            ),
        });
    }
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
