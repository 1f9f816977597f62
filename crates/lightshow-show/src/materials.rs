//! Material overrides and new materials, and the textures they name: loaded once each,
//! with the sampler a texture table asks for, and height maps turned into normal maps.

use std::collections::HashMap;
use std::ops::Range;

use glam::{Vec3, Vec4};

use super::ShowError;
use super::build::Source;
use super::schema::*;
use lightshow::reference::normal_map::{NormalMapParams, build_normal_map};
use lightshow::sampling::{AddressMode, Filter, MipMode};
use lightshow::scene::{
    AlphaMode, CombineOp, DEFAULT_SAMPLER, EnvironmentLookup, Material, ShadingModel, Texture,
    TextureEncoding, TextureMapping, TextureRole, TextureStage, load_texture_within,
};

pub(super) fn apply_material(
    src: &Source<'_>,
    textures: &mut TextureLoader<'_>,
    spec: &MaterialSpec,
    m: &mut Material,
) -> Result<(), ShowError> {
    let span = spec.name.span();
    let rgb = |c: Colour| Vec4::from(c.0).truncate();
    if let Some(s) = spec.shading {
        m.shading = match s {
            ShadingSpec::Unlit => ShadingModel::Unlit,
            ShadingSpec::Flat => ShadingModel::Flat,
            ShadingSpec::Gouraud => ShadingModel::Gouraud,
            ShadingSpec::Phong => ShadingModel::Phong,
            ShadingSpec::BlinnPhong => ShadingModel::BlinnPhong,
            ShadingSpec::Pbr => ShadingModel::Pbr,
        };
    }
    if let Some(c) = spec.base_colour {
        m.base_colour = Vec4::from(c.0);
    }
    if let Some(t) = &spec.texture {
        m.base_texture = Some(textures.load(t, TextureRole::Colour, span.clone())?);
    }
    if let Some(mapping) = spec.mapping {
        m.mapping = match mapping {
            MappingSpec::Perspective => TextureMapping::Perspective,
            MappingSpec::Affine => TextureMapping::Affine,
        };
    }
    if let Some(c) = spec.specular {
        m.specular = rgb(c);
    }
    if let Some(s) = spec.shininess {
        m.shininess = s;
    }
    if let Some(stages) = &spec.stages {
        m.stages.clear();
        for stage in stages {
            let texture = textures.load(&stage.texture, TextureRole::Colour, span.clone())?;
            m.stages.push(TextureStage {
                texture,
                uv_set: stage.uv_set,
                op: combine(stage.op),
            });
        }
    }
    if let Some(t) = &spec.light_map {
        let texture = textures.load(t, TextureRole::Data, span.clone())?;
        m.stages.push(TextureStage {
            texture,
            uv_set: 1,
            op: CombineOp::Modulate,
        });
    }
    if m.stages.len() > lightshow::scene::MAX_STAGES {
        return Err(src.at(
            span,
            format!(
                "material `{}` has {} texture stages (with its light map); at most {}",
                m.name,
                m.stages.len(),
                lightshow::scene::MAX_STAGES
            ),
        ));
    }
    if let Some(t) = &spec.gloss_map {
        m.gloss_map = Some(textures.load(t, TextureRole::Data, span.clone())?);
    }
    if let Some(c) = spec.emission {
        m.emission = rgb(c);
    }
    if let Some(t) = &spec.emission_map {
        m.emission_map = Some(textures.load(t, TextureRole::Colour, span.clone())?);
        if spec.emission.is_none() && m.emission == Vec3::ZERO {
            m.emission = Vec3::ONE;
        }
    }
    match (&spec.normal_map, &spec.height_map) {
        (Some(_), Some(_)) => {
            return Err(src.at(span, "give `normal_map` or `height_map`, not both"));
        }
        (Some(t), None) => m.normal_map = Some(textures.load(t, TextureRole::Data, span.clone())?),
        (None, Some(h)) => m.normal_map = Some(textures.load_height(&h.texture, h.strength, span.clone())?),
        (None, None) => {}
    }
    if let Some(r) = spec.reflectivity {
        m.reflectivity = r;
    }
    if let Some(ior) = spec.ior {
        m.ior = Some(ior);
    }
    if let Some(l) = spec.environment_lookup {
        m.environment_lookup = match l {
            LookupSpec::Cube => EnvironmentLookup::Cube,
            LookupSpec::Sphere => EnvironmentLookup::Sphere,
        };
    }
    if let Some(b) = spec.environment_blur {
        m.environment_blur = b;
    }
    if let Some(v) = spec.metallic {
        m.metallic = v;
    }
    if let Some(v) = spec.roughness {
        m.roughness = v;
    }
    if let Some(v) = spec.fogged {
        m.fogged = v;
    }
    if let Some(v) = spec.double_sided {
        m.double_sided = v;
    }
    match (spec.alpha, spec.alpha_cutoff) {
        (Some(AlphaSpec::Mask), cutoff) => m.alpha = AlphaMode::Mask(cutoff.unwrap_or(0.5)),
        (_, Some(_)) => return Err(src.at(span, "`alpha_cutoff` goes with alpha = \"mask\"")),
        (Some(AlphaSpec::Opaque), None) => m.alpha = AlphaMode::Opaque,
        (Some(AlphaSpec::Blend), None) => m.alpha = AlphaMode::Blend,
        (None, None) => {}
    }
    Ok(())
}

fn combine(op: CombineSpec) -> CombineOp {
    match op {
        CombineSpec::Modulate => CombineOp::Modulate,
        CombineSpec::Decal => CombineOp::Decal,
        CombineSpec::Add => CombineOp::Add,
        CombineSpec::Replace => CombineOp::Replace,
    }
}

/// Loads each distinct texture once; indices are into the posed scene's textures.
pub(super) struct TextureLoader<'a> {
    src: &'a Source<'a>,
    first: usize,
    loaded: Vec<Texture>,
    by_key: HashMap<String, usize>,
}

impl<'a> TextureLoader<'a> {
    /// A loader whose first texture will be the scene's `first`.
    pub(super) fn new(src: &'a Source<'a>, first: usize) -> Self {
        Self {
            src,
            first,
            loaded: Vec::new(),
            by_key: HashMap::new(),
        }
    }

    /// The textures loaded, in index order.
    pub(super) fn into_textures(self) -> Vec<Texture> {
        self.loaded
    }

    /// The index of the texture `spec` names, loaded for `role`; errors are placed at `span`.
    pub(super) fn load(
        &mut self,
        spec: &TextureSpec,
        role: TextureRole,
        span: Range<usize>,
    ) -> Result<usize, ShowError> {
        self.load_as(spec, role, None, span)
    }

    fn load_height(
        &mut self,
        spec: &TextureSpec,
        strength: f32,
        span: Range<usize>,
    ) -> Result<usize, ShowError> {
        if !strength.is_finite() {
            return Err(self.src.at(span, "height_map strength must be finite"));
        }
        self.load_as(spec, TextureRole::Data, Some(strength), span)
    }

    fn load_as(
        &mut self,
        spec: &TextureSpec,
        role: TextureRole,
        height_strength: Option<f32>,
        span: Range<usize>,
    ) -> Result<usize, ShowError> {
        let table = match spec {
            TextureSpec::File(f) => TextureTable {
                file: Some(f.clone()),
                checker: None,
                encoding: None,
                filter: None,
                mipmaps: None,
                wrap: None,
                anisotropy: None,
            },
            TextureSpec::Table(t) => t.clone(),
        };
        // One load per file and effective settings, however the show spells them.
        let source = match &table.file {
            Some(f) => format!("{:?}", self.src.path("texture", f, span.clone())?),
            None => format!("{:?}", table.checker),
        };
        let key = format!(
            "{source} {:?} {:?} {:?} {:?} {:?} {role:?} {height_strength:?}",
            table
                .encoding
                .map_or(role.encoding() == TextureEncoding::Srgb, |e| e
                    == EncodingSpec::Srgb),
            table.filter,
            table.mipmaps,
            table.wrap,
            table.anisotropy.map(f32::to_bits),
        );
        if let Some(&i) = self.by_key.get(&key) {
            return Ok(i);
        }
        let mut texture = match (&table.file, &table.checker) {
            (Some(file), None) => {
                let path = self.src.path("texture", file, span.clone())?;
                load_texture_within(&path, role, &self.src.budget, self.src.options.lenient_images)
                    .map_err(|e| self.src.at(span.clone(), format!("texture {file}: {e}")))?
            }
            (None, Some(c)) => {
                if c.size == 0 || c.size > 8192 || c.squares == 0 || c.squares > c.size {
                    return Err(self.src.at(span, "checker: 1 ≤ squares ≤ size ≤ 8192"));
                }
                let byte = |v: f32| {
                    (lightshow::reference::colour::linear_to_srgb(v.clamp(0.0, 1.0)) * 255.0).round() as u8
                };
                let [a, b] = c.colours.map(|c| {
                    [
                        byte(c.0[0]),
                        byte(c.0[1]),
                        byte(c.0[2]),
                        (c.0[3].clamp(0.0, 1.0) * 255.0).round() as u8,
                    ]
                });
                lightshow::scene::checker_texture("checker", c.size, c.squares, a, b)
            }
            _ => {
                return Err(self
                    .src
                    .at(span, "a texture table has `file` or `checker`, one of the two"));
            }
        };
        if let Some(e) = table.encoding {
            texture.encoding = match e {
                EncodingSpec::Srgb => TextureEncoding::Srgb,
                EncodingSpec::Linear => TextureEncoding::Linear,
            };
        }
        if let Some(strength) = height_strength {
            let params = NormalMapParams {
                strength,
                ..NormalMapParams::default()
            };
            let normals = build_normal_map(&texture.pixels.to_rgba8(), &params);
            texture = Texture::rgba8(
                &format!("{} normals", texture.name),
                normals,
                TextureEncoding::Linear,
            );
        }
        let mut sampler = DEFAULT_SAMPLER;
        if let Some(f) = table.filter {
            let f = match f {
                FilterSpec::Nearest => Filter::Nearest,
                FilterSpec::Linear => Filter::Linear,
            };
            sampler.mag_filter = f;
            sampler.min_filter = f;
        }
        if let Some(m) = table.mipmaps {
            sampler.mip_mode = match m {
                MipSpec::None => MipMode::None,
                MipSpec::Nearest => MipMode::Nearest,
                MipSpec::Linear => MipMode::Linear,
            };
        }
        if let Some(w) = table.wrap {
            sampler.address = [match w {
                WrapSpec::Repeat => AddressMode::Repeat,
                WrapSpec::Mirror => AddressMode::MirroredRepeat,
                WrapSpec::Clamp => AddressMode::ClampToEdge,
            }; 3];
        }
        if let Some(a) = table.anisotropy {
            if a.is_nan() || a < 1.0 {
                return Err(self.src.at(span, "texture anisotropy must be at least 1"));
            }
            sampler.max_anisotropy = a;
        }
        texture.sampler = sampler;
        let index = self.first + self.loaded.len();
        self.loaded.push(texture);
        self.by_key.insert(key, index);
        Ok(index)
    }
}
