//! `KHR_materials_clearcoat`, read from the material's extension JSON: the factor and
//! roughness with the specification's defaults (0) and ranges, the factor map (its red),
//! the roughness map (its green) and the coat's normal map with its `scale`, all linear,
//! each with its texCoord and KHR_texture_transform.

use super::GltfError;
use super::extension_textures::{MaterialExtension, factor, texture_info};
use super::material::TextureMaker;
use crate::scene::{Clearcoat, MapTransforms};

/// The extension's name.
pub(super) const EXTENSION: &str = "KHR_materials_clearcoat";

/// `m`'s clear coat (none without the extension), its maps' UV transforms set in
/// `transforms`. A property of the wrong type or out of range, or a texture the file
/// lacks, is refused, naming the material.
pub(super) fn clearcoat(
    document: &gltf::Document,
    m: &gltf::Material<'_>,
    textures: &mut TextureMaker<'_>,
    transforms: &mut MapTransforms,
) -> Result<Clearcoat, GltfError> {
    let Some(extension) = MaterialExtension::of(m, EXTENSION, textures.file)? else {
        return Ok(Clearcoat::NONE);
    };
    let (value, object) = (extension.value, &extension.object);
    let bad = |problem: String| extension.invalid(problem);
    let coat_factor = factor(value, "clearcoatFactor", 0.0, 0.0..=1.0, bad)?;
    let roughness = factor(value, "clearcoatRoughnessFactor", 0.0, 0.0..=1.0, bad)?;
    let normal_scale = match value.get("clearcoatNormalTexture").and_then(|t| t.get("scale")) {
        None => 1.0,
        Some(v) => v.as_f64().filter(|s| s.is_finite()).ok_or_else(|| {
            bad(format!(
                "`clearcoatNormalTexture.scale` must be a finite number, not {v}"
            ))
        })? as f32,
    };
    let mut map = |key: &str| texture_info(document, textures, value, key, false, object);
    let factor_map = map("clearcoatTexture")?;
    let roughness_map = map("clearcoatRoughnessTexture")?;
    let normal_map = map("clearcoatNormalTexture")?;
    for (map, transform) in [
        (factor_map, &mut transforms.clearcoat),
        (roughness_map, &mut transforms.clearcoat_roughness),
        (normal_map, &mut transforms.clearcoat_normal),
    ] {
        if let Some((_, uv)) = map {
            *transform = uv;
        }
    }
    let index = |map: Option<(usize, crate::scene::UvTransform)>| map.map(|(t, _)| t);
    Ok(Clearcoat {
        factor: coat_factor,
        factor_map: index(factor_map),
        roughness,
        roughness_map: index(roughness_map),
        normal_map: index(normal_map),
        normal_scale,
    })
}
