//! glTF materials, textures and samplers: metallic-roughness factors and maps (base colour
//! and emissive sRGB, the rest linear), alpha modes, double sidedness, KHR_texture_transform,
//! KHR_materials_emissive_strength and KHR_materials_unlit; each (image, encoding, sampler)
//! combination becomes one texture with its sampler.

use std::collections::{HashMap, HashSet};

use glam::{Vec2, Vec3, Vec4};
use gltf::texture::{MagFilter, MinFilter, WrappingMode};

use super::GltfError;
use super::resources::Images;
use crate::files::MemoryBudget;
use crate::sampling::{AddressMode, Filter, MipMode, SamplerDesc};
use crate::scene::{AlphaMode, MapTransforms, Material, ShadingModel, Texture, TextureEncoding, UvTransform};

/// Makes the scene's textures from glTF images on demand, once per (source, encoding,
/// sampler): images that name one file share one texture.
pub(super) struct TextureMaker<'a> {
    images: &'a Images,
    pub(super) file: &'a str,
    budget: &'a MemoryBudget,
    pub(super) textures: Vec<Texture>,
    made: HashMap<(usize, bool, Option<usize>), usize>,
    /// Sources already uploaded once (the decode charged the first upload).
    uploaded: HashSet<usize>,
}

impl<'a> TextureMaker<'a> {
    pub(super) fn new(images: &'a Images, file: &'a str, budget: &'a MemoryBudget) -> Self {
        Self {
            images,
            file,
            budget,
            textures: Vec::new(),
            made: HashMap::new(),
            uploaded: HashSet::new(),
        }
    }

    /// The scene texture for `info`'s texture in `encoding`, and its UV transform.
    pub(super) fn texture(
        &mut self,
        texture: gltf::Texture<'_>,
        srgb: bool,
        tex_coord: u32,
        transform: Option<Transform>,
    ) -> Result<(usize, UvTransform), GltfError> {
        let image = texture.source().index();
        let sampler = texture.sampler();
        let (Some(pixels), Some(&source)) = (self.images.pixels.get(image), self.images.source_of.get(image))
        else {
            return Err(GltfError::Image {
                file: self.file.to_string(),
                image,
                problem: "it names an image the file does not hold".into(),
            });
        };
        let key = (source, srgb, sampler.index());
        let index = match self.made.get(&key) {
            Some(&i) => i,
            None => {
                if !self.uploaded.insert(source) {
                    // Another sampler or encoding of a source: another copy on the GPU.
                    let (w, h) = pixels.dimensions();
                    let bytes = u64::from(w) * u64::from(h) * pixels.texel_bytes() as u64 * 4 / 3;
                    self.budget
                        .charge(bytes, || format!("another texture of image {image}"))
                        .map_err(|e| GltfError::Image {
                            file: self.file.to_string(),
                            image,
                            problem: e.to_string(),
                        })?;
                }
                let name = texture
                    .source()
                    .name()
                    .map_or_else(|| format!("image {image}"), str::to_string);
                self.textures.push(Texture {
                    name,
                    pixels: pixels.clone(),
                    encoding: if srgb {
                        TextureEncoding::Srgb
                    } else {
                        TextureEncoding::Linear
                    },
                    sampler: sampler_desc(&sampler),
                });
                let i = self.textures.len() - 1;
                self.made.insert(key, i);
                i
            }
        };
        let uv = match transform {
            Some(t) => UvTransform {
                offset: t.offset,
                rotation: t.rotation,
                scale: t.scale,
                uv_set: t.tex_coord.unwrap_or(tex_coord).min(1) as u8,
            },
            None => UvTransform {
                uv_set: tex_coord.min(1) as u8,
                ..UvTransform::IDENTITY
            },
        };
        Ok((index, uv))
    }
}

/// A texture's KHR_texture_transform: `offset`, `rotation` (radians), `scale`, and the UV
/// set it overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Transform {
    offset: Vec2,
    rotation: f32,
    scale: Vec2,
    tex_coord: Option<u32>,
}

impl Transform {
    /// From the gltf crate's accessor (base colour, metallic-roughness, emissive).
    fn of(t: gltf::texture::TextureTransform<'_>) -> Self {
        Self {
            offset: Vec2::from(t.offset()),
            rotation: t.rotation(),
            scale: Vec2::from(t.scale()),
            tex_coord: t.tex_coord(),
        }
    }

    /// From the extension's JSON, for the textures the gltf crate has no accessor for
    /// (normal, occlusion): each property optional with the specification's default
    /// (offset [0, 0], rotation 0, scale [1, 1]); a property of the wrong type is refused.
    pub(super) fn from_json(value: &serde_json::Value, file: &str, object: &str) -> Result<Self, GltfError> {
        let bad = |problem: String| GltfError::Invalid {
            file: file.to_string(),
            object: format!("{object}'s KHR_texture_transform"),
            problem,
        };
        let pair = |key: &str, default: [f32; 2]| -> Result<Vec2, GltfError> {
            match value.get(key) {
                None => Ok(Vec2::from(default)),
                Some(v) => match v
                    .as_array()
                    .map(|a| a.iter().map(serde_json::Value::as_f64).collect::<Vec<_>>())
                {
                    Some(n) if n.len() == 2 && n.iter().all(|x| x.is_some_and(f64::is_finite)) => {
                        Ok(Vec2::new(n[0].unwrap_or(0.0) as f32, n[1].unwrap_or(0.0) as f32))
                    }
                    _ => Err(bad(format!("`{key}` must be two finite numbers, not {v}"))),
                },
            }
        };
        let rotation = match value.get("rotation") {
            None => 0.0,
            Some(v) => v
                .as_f64()
                .filter(|r| r.is_finite())
                .ok_or_else(|| bad(format!("`rotation` must be a finite number, not {v}")))?
                as f32,
        };
        let tex_coord = match value.get("texCoord") {
            None => None,
            Some(v) => Some(
                v.as_u64()
                    .and_then(|t| u32::try_from(t).ok())
                    .ok_or_else(|| bad(format!("`texCoord` must be a UV set index, not {v}")))?,
            ),
        };
        Ok(Self {
            offset: pair("offset", [0.0, 0.0])?,
            rotation,
            scale: pair("scale", [1.0, 1.0])?,
            tex_coord,
        })
    }
}

/// A glTF sampler as a sampler description (defaults: repeat, trilinear).
pub(super) fn sampler_desc(sampler: &gltf::texture::Sampler<'_>) -> SamplerDesc {
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => AddressMode::Repeat,
        WrappingMode::MirroredRepeat => AddressMode::MirroredRepeat,
        WrappingMode::ClampToEdge => AddressMode::ClampToEdge,
    };
    let mag = match sampler.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mip) = match sampler.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, MipMode::None),
        Some(MinFilter::Linear) => (Filter::Linear, MipMode::None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, MipMode::Nearest),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, MipMode::Nearest),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, MipMode::Linear),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, MipMode::Linear),
    };
    // NEAREST both ways asks for no filtering at all: anisotropic filtering (lavapipe's blends
    // texels even under NEAREST, as tests/gltf_spec.rs found) would smear pixel art.
    let anisotropy = if mag == Filter::Nearest && min == Filter::Nearest {
        1.0
    } else {
        crate::scene::DEFAULT_SAMPLER.max_anisotropy
    };
    SamplerDesc {
        mag_filter: mag,
        min_filter: min,
        mip_mode: mip,
        max_anisotropy: anisotropy,
        address: [
            wrap(sampler.wrap_s()),
            wrap(sampler.wrap_t()),
            AddressMode::Repeat,
        ],
        ..crate::scene::DEFAULT_SAMPLER
    }
}

/// sRGB to linear, for factors glTF gives in linear already: identity. (Kept as a name for
/// the reader: every factor in glTF is linear; only textures are encoded.)
fn linear(v: [f32; 3]) -> Vec3 {
    Vec3::from(v)
}

/// One glTF material.
pub(super) fn material(
    document: &gltf::Document,
    m: &gltf::Material<'_>,
    textures: &mut TextureMaker<'_>,
) -> Result<Material, GltfError> {
    let pbr = m.pbr_metallic_roughness();
    let mut transforms = MapTransforms::default();
    let base_texture = match pbr.base_color_texture() {
        Some(info) => {
            let (t, uv) = textures.texture(
                info.texture(),
                true,
                info.tex_coord(),
                info.texture_transform().map(Transform::of),
            )?;
            transforms.base = uv;
            Some(t)
        }
        None => None,
    };
    let metallic_roughness_map = match pbr.metallic_roughness_texture() {
        Some(info) => {
            let (t, uv) = textures.texture(
                info.texture(),
                false,
                info.tex_coord(),
                info.texture_transform().map(Transform::of),
            )?;
            transforms.metallic_roughness = uv;
            Some(t)
        }
        None => None,
    };
    let (normal_map, normal_scale) = match m.normal_texture() {
        Some(n) => {
            let transform = n
                .extension_value("KHR_texture_transform")
                .map(|v| {
                    Transform::from_json(
                        v,
                        textures.file,
                        &format!(
                            "material {}'s normalTexture",
                            m.index().map_or("default".into(), |i| i.to_string())
                        ),
                    )
                })
                .transpose()?;
            let (t, uv) = textures.texture(n.texture(), false, n.tex_coord(), transform)?;
            transforms.normal = uv;
            (Some(t), n.scale())
        }
        None => (None, 1.0),
    };
    let (occlusion_map, occlusion_strength) = match m.occlusion_texture() {
        Some(o) => {
            let transform = o
                .extension_value("KHR_texture_transform")
                .map(|v| {
                    Transform::from_json(
                        v,
                        textures.file,
                        &format!(
                            "material {}'s occlusionTexture",
                            m.index().map_or("default".into(), |i| i.to_string())
                        ),
                    )
                })
                .transpose()?;
            let (t, uv) = textures.texture(o.texture(), false, o.tex_coord(), transform)?;
            transforms.occlusion = uv;
            (Some(t), o.strength())
        }
        None => (None, 1.0),
    };
    let emission_map = match m.emissive_texture() {
        Some(info) => {
            let (t, uv) = textures.texture(
                info.texture(),
                true,
                info.tex_coord(),
                info.texture_transform().map(Transform::of),
            )?;
            transforms.emission = uv;
            Some(t)
        }
        None => None,
    };
    let alpha = match m.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => AlphaMode::Mask(m.alpha_cutoff().unwrap_or(0.5)),
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    let emission = linear(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0);
    let dielectric_specular = super::specular::dielectric_specular(document, m, textures, &mut transforms)?;
    let clearcoat = super::clearcoat::clearcoat(document, m, textures, &mut transforms)?;
    Ok(Material {
        name: m.name().unwrap_or_default().to_string(),
        base_colour: Vec4::from(pbr.base_color_factor()),
        base_texture,
        shading: if m.unlit() {
            ShadingModel::Unlit
        } else {
            ShadingModel::Pbr
        },
        specular: Vec3::ZERO,
        emission,
        emission_map,
        normal_map,
        normal_scale,
        metallic: pbr.metallic_factor(),
        roughness: pbr.roughness_factor(),
        // KHR_materials_ior: Fresnel's F0 from the index (1.5, so 0.04, when absent).
        dielectric_f0: m
            .ior()
            .map_or(crate::scene::DIELECTRIC_F0, crate::scene::dielectric_f0_of),
        dielectric_specular,
        clearcoat,
        metallic_roughness_map,
        occlusion_map,
        occlusion_strength,
        alpha,
        double_sided: m.double_sided(),
        uv_transforms: transforms,
        ..Material::coloured(Vec4::ONE)
    })
}

/// The material glTF gives primitives without one: white, metallic 1, roughness 1 (the
/// specification's defaults).
pub(super) fn default_material() -> Material {
    Material {
        name: "glTF default".into(),
        shading: ShadingModel::Pbr,
        metallic: 1.0,
        roughness: 1.0,
        ..Material::coloured(Vec4::ONE)
    }
}
