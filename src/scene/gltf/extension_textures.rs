//! Texture infos inside a material extension's JSON (the gltf crate is built without those
//! extensions' accessors): `{ index, texCoord, extensions: { KHR_texture_transform } }`, each
//! checked against the file and made a scene texture in the encoding the extension gives it.

use serde_json::Value;

use super::GltfError;
use super::material::{TextureMaker, Transform};
use crate::scene::UvTransform;

/// A material's extension: its JSON object, and how errors name it ("material 2's
/// KHR_materials_clearcoat").
pub(super) struct MaterialExtension<'a> {
    /// The extension's JSON.
    pub(super) value: &'a Value,
    /// What errors call it.
    pub(super) object: String,
    file: String,
}

impl<'a> MaterialExtension<'a> {
    /// `m`'s extension `name` in `file`, or `None` when it has none; anything but a JSON
    /// object is refused.
    pub(super) fn of(m: &'a gltf::Material<'_>, name: &str, file: &str) -> Result<Option<Self>, GltfError> {
        let Some(value) = m.extension_value(name) else {
            return Ok(None);
        };
        let extension = Self {
            value,
            object: format!(
                "material {}'s {name}",
                m.index().map_or("default".into(), |i| i.to_string())
            ),
            file: file.to_string(),
        };
        if !value.is_object() {
            return Err(extension.invalid(format!("it must be an object, not {value}")));
        }
        Ok(Some(extension))
    }

    /// The error for `problem` with it.
    pub(super) fn invalid(&self, problem: String) -> GltfError {
        GltfError::Invalid {
            file: self.file.clone(),
            object: self.object.clone(),
            problem,
        }
    }
}

/// The texture info `key` of `extension` (the JSON of `object`, e.g. "material 2's
/// KHR_materials_clearcoat"): its scene texture (sRGB when `srgb`) and UV transform, or
/// `None` when the extension has no such key. An info without a valid `index` or
/// `texCoord`, or naming a texture the file lacks, is refused, naming `object` and `key`.
pub(super) fn texture_info(
    document: &gltf::Document,
    textures: &mut TextureMaker<'_>,
    extension: &Value,
    key: &str,
    srgb: bool,
    object: &str,
) -> Result<Option<(usize, UvTransform)>, GltfError> {
    let Some(info) = extension.get(key) else {
        return Ok(None);
    };
    let file = textures.file;
    let bad = |problem: String| GltfError::Invalid {
        file: file.to_string(),
        object: object.to_string(),
        problem,
    };
    let index = info.get("index").and_then(Value::as_u64).ok_or_else(|| {
        bad(format!(
            "`{key}` must be a texture info with an `index`, not {info}"
        ))
    })?;
    let count = document.textures().len();
    let texture = usize::try_from(index)
        .ok()
        .and_then(|i| document.textures().nth(i))
        .ok_or_else(|| bad(format!("`{key}` names texture {index}, but the file has {count}")))?;
    let tex_coord = match info.get("texCoord") {
        None => 0,
        Some(v) => v
            .as_u64()
            .and_then(|t| u32::try_from(t).ok())
            .ok_or_else(|| bad(format!("`{key}.texCoord` must be a UV set index, not {v}")))?,
    };
    let transform = info
        .get("extensions")
        .and_then(|e| e.get("KHR_texture_transform"))
        .map(|t| Transform::from_json(t, file, &format!("{object}'s {key}")))
        .transpose()?;
    textures.texture(texture, srgb, tex_coord, transform).map(Some)
}

/// The number `key` of `extension`, `default` when absent; refused unless it lies in
/// `range`.
pub(super) fn factor(
    extension: &Value,
    key: &str,
    default: f32,
    range: std::ops::RangeInclusive<f64>,
    bad: impl Fn(String) -> GltfError,
) -> Result<f32, GltfError> {
    match extension.get(key) {
        None => Ok(default),
        Some(v) => v
            .as_f64()
            .filter(|f| range.contains(f))
            .map(|f| f as f32)
            .ok_or_else(|| {
                bad(format!(
                    "`{key}` must be a number in [{}, {}], not {v}",
                    range.start(),
                    range.end()
                ))
            }),
    }
}
