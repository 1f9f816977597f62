//! Random light, gloss and emission maps: the `lights` area's floor (one to three random
//! lights, a random Phong or Blinn-Phong material) with any of a light map (a stage
//! modulating the base colour, on UV set 0 or 1), a gloss map scaling the highlight and an
//! emission colour with or without its map, each map a random texel. Every pixel is bounded
//! by the twin as the `lights` area bounds it (2 codes, the fixed cases' tolerance); the
//! textures are single colours, so the result is the formulas alone, whatever the filtering:
//! `albedo · light map · diffuse + specular · gloss.r · highlight + emission · map`.

use glam::{Vec3, Vec4};
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use super::lights::{self, LightsCase, lit_floor_bounds};
use crate::CaseOutput;
use crate::Result;
use crate::camera_frame::KeptTarget;
use crate::compare::Tolerance;
use crate::lighting_cases::{TILE, floor_scene};
use lightshow::gpu::GpuContext;
use lightshow::reference::colour::unorm8_to_f32;
use lightshow::reference::tonemap::display_from_hdr;
use lightshow::render::SceneRenderer;
use lightshow::scene::{CombineOp, Texture, TextureEncoding, TextureStage, Tonemap};

/// The light map: a stage modulating the base colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LightMap {
    /// Its single texel (linear RGBA8).
    pub texel: [u8; 4],
    /// The UV set it reads (1: the floor's second set, as light maps usually do).
    pub uv_set: u8,
}

/// Emission, with or without its map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Emission {
    /// The material's emission colour (linear).
    pub colour: [f32; 3],
    /// Its map's single texel, if it has one.
    pub texel: Option<[u8; 4]>,
}

/// One random maps case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapsCase {
    /// The lights and the floor's material, as the `lights` area draws them.
    pub lit: LightsCase,
    /// A light map, if any.
    pub light_map: Option<LightMap>,
    /// A gloss map's single texel (its red channel scales the highlight), if any.
    pub gloss_texel: Option<[u8; 4]>,
    /// Emission, if any.
    pub emission: Option<Emission>,
}

fn texel() -> impl Strategy<Value = [u8; 4]> {
    // Steps of 17 reach 0 and 255 and fifteen values between; opaque (the floor is).
    [(0..=15u8), (0..=15u8), (0..=15u8)].prop_map(|c| [c[0] * 17, c[1] * 17, c[2] * 17, 255])
}

/// Every parameter at random; shrinks toward the `lights` area's case without maps.
pub fn strategy() -> impl Strategy<Value = MapsCase> {
    let light_map = (texel(), 0..=1u8).prop_map(|(texel, uv_set)| LightMap { texel, uv_set });
    let emission = (
        [(0..=16u8), (0..=16u8), (0..=16u8)].prop_map(|c| c.map(|k| f32::from(k) / 16.0)),
        proptest::option::of(texel()),
    )
        .prop_map(|(colour, texel)| Emission { colour, texel });
    (
        lights::strategy(),
        proptest::option::of(light_map),
        proptest::option::of(texel()),
        proptest::option::of(emission),
    )
        .prop_map(|(lit, light_map, gloss_texel, emission)| MapsCase {
            lit,
            light_map,
            gloss_texel,
            emission,
        })
}

fn colour(texel: [u8; 4]) -> Vec4 {
    Vec4::from_array(texel.map(unorm8_to_f32))
}

impl MapsCase {
    /// The floor's scene: the lights, the material with its maps, and one single-colour
    /// texture per map (light map, gloss map, emission map, in that order where present).
    pub fn scene(&self) -> lightshow::scene::Scene {
        let solid = |name: &str, c: [u8; 4]| {
            Texture::rgba8(
                name,
                image::RgbaImage::from_pixel(4, 4, image::Rgba(c)),
                TextureEncoding::Linear,
            )
        };
        let mut material = self.lit.material();
        let mut textures = Vec::new();
        if let Some(map) = self.light_map {
            material.stages = vec![TextureStage {
                texture: textures.len(),
                uv_set: map.uv_set,
                op: CombineOp::Modulate,
            }];
            textures.push(solid("light map", map.texel));
        }
        if let Some(texel) = self.gloss_texel {
            material.gloss_map = Some(textures.len());
            textures.push(solid("gloss map", texel));
        }
        if let Some(emission) = self.emission {
            material.emission = Vec3::from(emission.colour);
            if let Some(texel) = emission.texel {
                material.emission_map = Some(textures.len());
                textures.push(solid("emission map", texel));
            }
        }
        let mut scene = floor_scene(self.lit.lights(), material);
        scene.textures = textures;
        scene
    }

    /// The twin of one floor point lit by `lit`: linear colour, opaque.
    pub fn shade_linear(&self, lit: lightshow::reference::lighting::SurfaceLight) -> Vec4 {
        let albedo =
            Vec3::from(self.lit.albedo) * self.light_map.map_or(Vec3::ONE, |m| colour(m.texel).truncate());
        let gloss = self.gloss_texel.map_or(1.0, |t| colour(t).x);
        let emitted = self.emission.map_or(Vec3::ZERO, |e| {
            Vec3::from(e.colour) * e.texel.map_or(Vec3::ONE, |t| colour(t).truncate())
        });
        (albedo * lit.diffuse + Vec3::from(self.lit.specular) * lit.specular * gloss + emitted).extend(1.0)
    }
}

/// The target every maps case renders into, through a slot of that case's renderer (each
/// case uploads its own floor: its textures are its parameters).
pub struct MapsRig {
    target: KeptTarget,
}

impl MapsRig {
    /// The target.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            target: KeptTarget::new(ctx, TILE)?,
        })
    }

    /// Renders `case` and bounds it.
    pub fn run(&mut self, ctx: &GpuContext, case: &MapsCase) -> Result<CaseOutput> {
        let scene = case.scene();
        for light in &scene.lights {
            light.validate().map_err(lightshow::Error::from)?;
        }
        // Isotropic, as the fixed `maps` case: the textures are single colours either way.
        let mut renderer = SceneRenderer::with_anisotropy(ctx, &scene, 1.0)?;
        let (actual, _) = self.target.draw(ctx, &mut renderer, &scene)?;
        let (nominal, lo, hi, certain) = lit_floor_bounds(&scene, case.lit.blinn, |lit| {
            display_from_hdr(Tonemap::None, case.shade_linear(lit))
        });
        let mut out = CaseOutput::images(nominal, actual, Tolerance::within(2));
        out.bounds = Some((lo, hi));
        out.certain = Some(certain);
        Ok(out)
    }
}
