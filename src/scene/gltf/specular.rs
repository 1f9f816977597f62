//! `KHR_materials_specular`, read from the material's extension JSON (the gltf crate is
//! built without its accessor): `specularFactor` and `specularColorFactor` with the
//! specification's defaults and ranges, and `specularTexture` (its alpha, linear) and
//! `specularColorTexture` (its RGB, sRGB), each with its `texCoord` and
//! `KHR_texture_transform`.

use glam::Vec3;
use serde_json::Value;

use super::GltfError;
use super::extension_textures::{MaterialExtension, factor, texture_info};
use super::material::TextureMaker;
use crate::scene::{DielectricSpecular, MapTransforms};

/// The extension's name.
pub(super) const EXTENSION: &str = "KHR_materials_specular";

/// `m`'s dielectric specular: the extension's factors and maps (their UV transforms set in
/// `transforms`), or the default without it. A property of the wrong type or out of range,
/// or a texture the file lacks, is refused, naming the material.
pub(super) fn dielectric_specular(
    document: &gltf::Document,
    m: &gltf::Material<'_>,
    textures: &mut TextureMaker<'_>,
    transforms: &mut MapTransforms,
) -> Result<DielectricSpecular, GltfError> {
    let Some(extension) = MaterialExtension::of(m, EXTENSION, textures.file)? else {
        return Ok(DielectricSpecular::DEFAULT);
    };
    let (value, object) = (extension.value, &extension.object);
    let bad = |problem: String| extension.invalid(problem);
    let weight = factor(value, "specularFactor", 1.0, 0.0..=1.0, bad)?;
    let colour = match value.get("specularColorFactor") {
        None => Vec3::ONE,
        Some(v) => {
            let channels: Option<Vec<f64>> = v
                .as_array()
                .filter(|a| a.len() == 3)
                .and_then(|a| a.iter().map(Value::as_f64).collect());
            match channels {
                Some(c) if c.iter().all(|x| x.is_finite() && *x >= 0.0) => {
                    Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32)
                }
                _ => {
                    return Err(bad(format!(
                        "`specularColorFactor` must be three finite numbers ≥ 0, not {v}"
                    )));
                }
            }
        }
    };
    let mut map = |key: &str, srgb: bool| texture_info(document, textures, value, key, srgb, object);
    let weight_map = map("specularTexture", false)?;
    let colour_map = map("specularColorTexture", true)?;
    if let Some((_, uv)) = weight_map {
        transforms.specular = uv;
    }
    if let Some((_, uv)) = colour_map {
        transforms.specular_colour = uv;
    }
    Ok(DielectricSpecular {
        weight,
        colour,
        weight_map: weight_map.map(|(t, _)| t),
        colour_map: colour_map.map(|(t, _)| t),
    })
}
