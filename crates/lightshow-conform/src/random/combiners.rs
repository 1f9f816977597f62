//! Random texture combiners: the fixed `combiners` case's unlit floor with a random base colour,
//! an optional base texture and up to three stages, each with a random op, UV set and texel,
//! opaque or alpha-tested at a random cut-off, every pixel against the twin
//! (`reference::combine`) as the fixed case compares it (1 code). The textures are single
//! colours, so the result is the formulas alone, whatever the filtering.

use glam::Vec4;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use crate::CaseOutput;
use crate::Result;
use crate::camera_frame::KeptTarget;
use crate::compare::Tolerance;
use crate::lighting_cases::{BACKGROUND, TILE, floor_image, floor_scene};
use lightshow::gpu::GpuContext;
use lightshow::reference::colour::unorm8_to_f32;
use lightshow::reference::combine::combine;
use lightshow::reference::tonemap::display;
use lightshow::render::SceneRenderer;
use lightshow::scene::{
    AlphaMode, CombineOp, Material, ShadingModel, Texture, TextureEncoding, TextureStage, Tonemap,
};

/// How close the combined alpha may come to the cut-off before the test's outcome is left
/// open: the device's arithmetic may round either way there.
const CUTOFF_MARGIN: f32 = 1e-3;

/// The op of a stage, as reproducers spell it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Op {
    /// `c · t`.
    Modulate,
    /// `c.rgb · (1 − t.a) + t.rgb · t.a`, alpha kept.
    Decal,
    /// `c.rgb + t.rgb`, alpha kept.
    Add,
    /// `t`.
    Replace,
}

impl Op {
    fn combine_op(self) -> CombineOp {
        match self {
            Self::Modulate => CombineOp::Modulate,
            Self::Decal => CombineOp::Decal,
            Self::Add => CombineOp::Add,
            Self::Replace => CombineOp::Replace,
        }
    }
}

/// One stage after the base texture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stage {
    /// How it combines.
    pub op: Op,
    /// Its texture's single texel (linear RGBA8).
    pub texel: [u8; 4],
    /// The UV set it reads (1: the floor's second set).
    pub uv_set: u8,
}

/// One random combiner case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CombinersCase {
    /// The material's base colour (linear RGBA).
    pub base_colour: [f32; 4],
    /// The base texture's single texel, if it has one.
    pub base_texel: Option<[u8; 4]>,
    /// Zero to three stages.
    pub stages: Vec<Stage>,
    /// Alpha-tested at this cut-off; `None`: opaque.
    pub cutoff: Option<f32>,
}

fn texel() -> impl Strategy<Value = [u8; 4]> {
    // Steps of 17 reach 0 and 255 and fifteen values between.
    [(0..=15u8), (0..=15u8), (0..=15u8), (0..=15u8)].prop_map(|c| c.map(|k| k * 17))
}

/// Every parameter at random; shrinks toward a white opaque floor without textures.
pub fn strategy() -> impl Strategy<Value = CombinersCase> {
    let op = prop_oneof![
        Just(Op::Modulate),
        Just(Op::Decal),
        Just(Op::Add),
        Just(Op::Replace)
    ];
    let stage = (op, texel(), 0..=1u8).prop_map(|(op, texel, uv_set)| Stage { op, texel, uv_set });
    (
        [(0..=16u8), (0..=16u8), (0..=16u8), (0..=16u8)].prop_map(|c| c.map(|k| 1.0 - f32::from(k) / 16.0)),
        proptest::option::of(texel()),
        proptest::collection::vec(stage, 0..=3),
        proptest::option::of((0..16u8).prop_map(|k| (f32::from(k) + 0.5) / 16.0)),
    )
        .prop_map(|(base_colour, base_texel, stages, cutoff)| CombinersCase {
            base_colour,
            base_texel,
            stages,
            cutoff,
        })
}

impl CombinersCase {
    /// The floor's material and textures: texture 0 the base texture (when there is one),
    /// then one per stage.
    pub fn material(&self) -> (Material, Vec<Texture>) {
        let solid = |name: String, c: [u8; 4]| {
            Texture::rgba8(
                &name,
                image::RgbaImage::from_pixel(4, 4, image::Rgba(c)),
                TextureEncoding::Linear,
            )
        };
        let mut textures: Vec<Texture> = self
            .base_texel
            .map(|c| solid("base".into(), c))
            .into_iter()
            .collect();
        let first_stage = textures.len();
        textures.extend(
            self.stages
                .iter()
                .enumerate()
                .map(|(i, s)| solid(format!("stage {i}"), s.texel)),
        );
        let material = Material {
            name: "random combiners".into(),
            shading: ShadingModel::Unlit,
            base_texture: self.base_texel.map(|_| 0),
            stages: self
                .stages
                .iter()
                .enumerate()
                .map(|(i, s)| TextureStage {
                    texture: first_stage + i,
                    uv_set: s.uv_set,
                    op: s.op.combine_op(),
                })
                .collect(),
            alpha: self.cutoff.map_or(AlphaMode::Opaque, AlphaMode::Mask),
            ..Material::coloured(Vec4::from_array(self.base_colour))
        };
        (material, textures)
    }

    /// The twin: the combined colour, and whether the cut-off decides it beyond doubt.
    pub fn combined(&self) -> (Vec4, bool) {
        let colour = |c: [u8; 4]| Vec4::from_array(c.map(unorm8_to_f32));
        let base = Vec4::from_array(self.base_colour) * self.base_texel.map_or(Vec4::ONE, colour);
        let c = self
            .stages
            .iter()
            .fold(base, |c, s| combine(s.op.combine_op(), c, colour(s.texel)));
        let decided = self
            .cutoff
            .is_none_or(|cutoff| (c.w - cutoff).abs() > CUTOFF_MARGIN);
        (c, decided)
    }
}

/// The target every combiner case renders into, through a slot of that case's renderer.
pub struct CombinersRig {
    target: KeptTarget,
}

impl CombinersRig {
    /// The target; each case uploads its own floor (its textures are its parameters).
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            target: KeptTarget::new(ctx, TILE)?,
        })
    }

    /// Renders `case` and its twin.
    pub fn run(&mut self, ctx: &GpuContext, case: &CombinersCase) -> Result<CaseOutput> {
        let (material, textures) = case.material();
        let mut scene = floor_scene(vec![], material);
        scene.textures = textures;
        // Isotropic, as the fixed case: the textures are single colours either way.
        let mut renderer = SceneRenderer::with_anisotropy(ctx, &scene, 1.0)?;
        let (actual, _) = self.target.draw(ctx, &mut renderer, &scene)?;
        let (combined, decided) = case.combined();
        let expected_colour = match case.cutoff {
            Some(cutoff) if combined.w < cutoff => BACKGROUND,
            _ => display(Tonemap::None, combined.truncate().extend(1.0)),
        };
        let (expected, certain) = floor_image(|_, _, _| decided.then_some(expected_colour));
        let mut out = CaseOutput::images(expected, actual, Tolerance::within(1));
        out.certain = Some(certain);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_twin_folds_the_stages_over_the_base() {
        let case = CombinersCase {
            base_colour: [0.5, 1.0, 1.0, 1.0],
            base_texel: Some([255, 0, 255, 255]),
            stages: vec![
                Stage {
                    op: Op::Add,
                    texel: [0, 51, 0, 0],
                    uv_set: 0,
                },
                Stage {
                    op: Op::Modulate,
                    texel: [255, 255, 255, 102],
                    uv_set: 1,
                },
            ],
            cutoff: Some(0.5),
        };
        let (c, decided) = case.combined();
        assert!(
            (c - Vec4::new(0.5, 0.2, 1.0, 0.4)).abs().max_element() < 1e-6,
            "{c}"
        );
        assert!(decided);
        let (material, textures) = case.material();
        assert_eq!(textures.len(), 3);
        assert_eq!(material.base_texture, Some(0));
        assert_eq!(
            material.stages.iter().map(|s| s.texture).collect::<Vec<_>>(),
            [1, 2]
        );
        assert_eq!(material.stages[1].uv_set, 1);
        // At the cut-off itself the test's outcome is left open.
        let tie = CombinersCase {
            base_colour: [1.0, 1.0, 1.0, 0.5],
            base_texel: None,
            stages: vec![],
            cutoff: Some(0.5),
        };
        assert!(!tie.combined().1);
    }
}
