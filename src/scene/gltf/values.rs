//! Every number a glTF file gives outside its buffers, checked before anything is built from
//! it: transforms, morph weights, cameras, material factors and texture transforms, and
//! KHR_lights_punctual lights. A non-finite or absurd value is refused with its JSON path
//! (`nodes[3].scale[1]`), where the file says it.

use super::GltfError;

/// Beyond this magnitude a transform, camera or texture-transform value is refused: products
/// of two such values still fit in an `f32` (3.4e38), and no real scene is 10¹⁶ units across.
pub const MAX_MAGNITUDE: f32 = 1e16;

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn fail(&self, path: String, problem: String) -> GltfError {
        GltfError::Invalid {
            file: self.file.to_string(),
            object: path,
            problem,
        }
    }

    /// Each value finite and within [`MAX_MAGNITUDE`].
    fn values(&self, path: &str, values: &[f32]) -> Result<(), GltfError> {
        for (i, &v) in values.iter().enumerate() {
            let at = || {
                if values.len() == 1 {
                    path.to_string()
                } else {
                    format!("{path}[{i}]")
                }
            };
            if !v.is_finite() {
                return Err(self.fail(at(), format!("it is {v}: every value must be finite")));
            }
            if v.abs() > MAX_MAGNITUDE {
                return Err(self.fail(
                    at(),
                    format!("it is {v:e}, beyond the ±{MAX_MAGNITUDE:e} lightshow accepts"),
                ));
            }
        }
        Ok(())
    }

    /// A finite value that `ok` accepts; `rule` says what it must be.
    fn value(&self, path: &str, v: f32, ok: bool, rule: &str) -> Result<(), GltfError> {
        self.values(path, &[v])?;
        if ok {
            Ok(())
        } else {
            Err(self.fail(path.to_string(), format!("it is {v}: it must be {rule}")))
        }
    }
}

/// Checks every number of `document` outside its buffers (accessor data is checked as it is
/// read).
pub(super) fn check_values(document: &gltf::Document, file: &str) -> Result<(), GltfError> {
    let c = Checker { file };
    for node in document.nodes() {
        let at = |field: &str| format!("nodes[{}].{field}", node.index());
        match node.transform() {
            gltf::scene::Transform::Matrix { matrix } => {
                c.values(&at("matrix"), matrix.as_flattened())?;
            }
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } => {
                c.values(&at("translation"), &translation)?;
                c.values(&at("rotation"), &rotation)?;
                c.values(&at("scale"), &scale)?;
                let length = glam::Vec4::from(rotation).length();
                if (length - 1.0).abs() > 0.01 {
                    return Err(c.fail(
                        at("rotation"),
                        format!("its length is {length}: a rotation is a unit quaternion"),
                    ));
                }
            }
        }
        if let Some(weights) = node.weights() {
            c.values(&at("weights"), weights)?;
        }
    }
    for mesh in document.meshes() {
        if let Some(weights) = mesh.weights() {
            c.values(&format!("meshes[{}].weights", mesh.index()), weights)?;
        }
    }
    for camera in document.cameras() {
        let at = |field: &str| format!("cameras[{}].{field}", camera.index());
        match camera.projection() {
            gltf::camera::Projection::Perspective(p) => {
                let yfov = p.yfov();
                c.value(
                    &at("perspective.yfov"),
                    yfov,
                    yfov > 0.0 && yfov < std::f32::consts::PI,
                    "between 0 and π radians",
                )?;
                c.value(&at("perspective.znear"), p.znear(), p.znear() > 0.0, "above 0")?;
                if let Some(far) = p.zfar() {
                    c.value(&at("perspective.zfar"), far, far > p.znear(), "beyond znear")?;
                }
                if let Some(aspect) = p.aspect_ratio() {
                    c.value(&at("perspective.aspectRatio"), aspect, aspect > 0.0, "above 0")?;
                }
            }
            gltf::camera::Projection::Orthographic(o) => {
                c.value(&at("orthographic.xmag"), o.xmag(), o.xmag() != 0.0, "non-zero")?;
                c.value(&at("orthographic.ymag"), o.ymag(), o.ymag() != 0.0, "non-zero")?;
                c.value(
                    &at("orthographic.znear"),
                    o.znear(),
                    o.znear() >= 0.0,
                    "0 or above",
                )?;
                c.value(
                    &at("orthographic.zfar"),
                    o.zfar(),
                    o.zfar() > o.znear(),
                    "beyond znear",
                )?;
            }
        }
    }
    for material in document.materials() {
        let Some(m) = material.index() else { continue };
        let at = |field: &str| format!("materials[{m}].{field}");
        let pbr = material.pbr_metallic_roughness();
        c.values(
            &at("pbrMetallicRoughness.baseColorFactor"),
            &pbr.base_color_factor(),
        )?;
        c.values(
            &at("pbrMetallicRoughness.metallicFactor"),
            &[pbr.metallic_factor()],
        )?;
        c.values(
            &at("pbrMetallicRoughness.roughnessFactor"),
            &[pbr.roughness_factor()],
        )?;
        c.values(&at("emissiveFactor"), &material.emissive_factor())?;
        if let Some(cutoff) = material.alpha_cutoff() {
            c.values(&at("alphaCutoff"), &[cutoff])?;
        }
        if let Some(strength) = material.emissive_strength() {
            c.value(
                &at("extensions.KHR_materials_emissive_strength.emissiveStrength"),
                strength,
                strength >= 0.0,
                "0 or above",
            )?;
        }
        if let Some(normal) = material.normal_texture() {
            c.values(&at("normalTexture.scale"), &[normal.scale()])?;
        }
        if let Some(occlusion) = material.occlusion_texture() {
            c.values(&at("occlusionTexture.strength"), &[occlusion.strength()])?;
        }
        let infos = [
            ("pbrMetallicRoughness.baseColorTexture", pbr.base_color_texture()),
            (
                "pbrMetallicRoughness.metallicRoughnessTexture",
                pbr.metallic_roughness_texture(),
            ),
            ("emissiveTexture", material.emissive_texture()),
        ];
        for (field, info) in infos {
            if let Some(t) = info.and_then(|i| i.texture_transform()) {
                let at = |part: &str| at(&format!("{field}.extensions.KHR_texture_transform.{part}"));
                c.values(&at("offset"), &t.offset())?;
                c.values(&at("rotation"), &[t.rotation()])?;
                c.values(&at("scale"), &t.scale())?;
            }
        }
    }
    if let Some(lights) = document.lights() {
        for light in lights {
            let at =
                |field: &str| format!("extensions.KHR_lights_punctual.lights[{}].{field}", light.index());
            c.values(&at("color"), &light.color())?;
            c.value(
                &at("intensity"),
                light.intensity(),
                light.intensity() >= 0.0,
                "0 or above",
            )?;
            if let Some(range) = light.range() {
                c.value(&at("range"), range, range > 0.0, "above 0")?;
            }
            if let gltf::khr_lights_punctual::Kind::Spot {
                inner_cone_angle,
                outer_cone_angle,
            } = light.kind()
            {
                c.value(
                    &at("spot.outerConeAngle"),
                    outer_cone_angle,
                    outer_cone_angle > 0.0 && outer_cone_angle <= std::f32::consts::FRAC_PI_2,
                    "above 0 and at most π/2",
                )?;
                c.value(
                    &at("spot.innerConeAngle"),
                    inner_cone_angle,
                    (0.0..outer_cone_angle).contains(&inner_cone_angle),
                    "0 or above and below outerConeAngle",
                )?;
            }
        }
    }
    Ok(())
}
