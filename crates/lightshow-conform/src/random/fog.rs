//! Random fog: the fixed fog cases' scene (ground and four boxes, unlit) seen from a random
//! eye through a random classic mode with random parameters, colour and distance measure,
//! with or without a ground layer, every pixel against the twin as the fixed cases compare
//! it (1 code). One renderer serves every case: fog is frame state, so no case rebuilds it.

use glam::Vec3;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use crate::CaseOutput;
use crate::Result;
use crate::compare::Tolerance;
use crate::fog_cases::{SIZE, fog_scene, reference_image};
use lightshow::gpu::GpuContext;
use lightshow::render::{FramePlan, FrameSlot, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Fog, FogDistance, FogMode, HeightFog};

/// The classic mode and its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum ClassicFog {
    /// `(end − z)/(end − start)`.
    Linear {
        /// Where fog begins.
        start: f32,
        /// How far past `start` it is complete.
        span: f32,
    },
    /// `exp(−density·z)`.
    Exp {
        /// Per unit.
        density: f32,
    },
    /// `exp(−(density·z)²)`.
    Exp2 {
        /// Per unit.
        density: f32,
    },
}

/// A ground layer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GroundLayer {
    /// Density at the ground.
    pub density: f32,
    /// Fall-off with height (0: uniform).
    pub falloff: f32,
    /// No fog above this height.
    pub top: Option<f32>,
}

/// One random fog case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FogCase {
    /// The eye (it looks toward the boxes).
    pub eye: [f32; 3],
    /// Distance fog.
    pub classic: ClassicFog,
    /// Distance from the eye (or depth along the view axis).
    pub radial: bool,
    /// Fog colour, linear.
    pub colour: [f32; 3],
    /// An optional ground layer.
    pub ground: Option<GroundLayer>,
}

fn unit_steps(steps: i32, scale: f32) -> impl Strategy<Value = f32> {
    (0..=steps).prop_map(move |k| k as f32 * scale)
}

/// Every parameter at random; shrinks toward linear fog from 0 and no layer.
pub fn strategy() -> impl Strategy<Value = FogCase> {
    let classic = prop_oneof![
        (unit_steps(64, 0.25), unit_steps(64, 0.5).prop_map(|s| s + 0.25))
            .prop_map(|(start, span)| ClassicFog::Linear { start, span }),
        unit_steps(64, 1.0 / 128.0).prop_map(|density| ClassicFog::Exp { density }),
        unit_steps(64, 1.0 / 128.0).prop_map(|density| ClassicFog::Exp2 { density }),
    ];
    let ground = proptest::option::of(
        (
            unit_steps(32, 1.0 / 32.0),
            unit_steps(16, 0.25),
            proptest::option::of(unit_steps(12, 0.25).prop_map(|t| t + 0.25)),
        )
            .prop_map(|(density, falloff, top)| GroundLayer {
                density,
                falloff,
                top,
            }),
    );
    (
        (
            (-16..=16i32).prop_map(|k| k as f32 / 8.0),
            (4..=32i32).prop_map(|k| k as f32 / 8.0),
            (16..=48i32).prop_map(|k| k as f32 / 8.0),
        ),
        classic,
        any::<bool>().prop_map(|b| !b),
        [
            unit_steps(16, 1.0 / 16.0),
            unit_steps(16, 1.0 / 16.0),
            unit_steps(16, 1.0 / 16.0),
        ],
        ground,
    )
        .prop_map(|(eye, classic, radial, colour, ground)| FogCase {
            eye: [eye.0, eye.1, eye.2],
            classic,
            radial,
            colour,
            ground,
        })
}

impl FogCase {
    /// The scene's fog.
    pub fn fog(&self) -> Fog {
        Fog {
            colour: Vec3::from(self.colour),
            mode: match self.classic {
                ClassicFog::Linear { start, span } => FogMode::Linear {
                    start,
                    end: start + span,
                },
                ClassicFog::Exp { density } => FogMode::Exp { density },
                ClassicFog::Exp2 { density } => FogMode::Exp2 { density },
            },
            distance: if self.radial {
                FogDistance::Radial
            } else {
                FogDistance::ViewDepth
            },
            height: self.ground.map(|g| HeightFog {
                density: g.density,
                falloff: g.falloff,
                base: 0.0,
                top: g.top,
            }),
            volumes: Vec::new(),
        }
    }
}

/// One renderer of the fog scene, shared by every fog case.
pub struct FogRig {
    renderer: SceneRenderer,
    slot: FrameSlot,
}

impl FogRig {
    /// Uploads the fog scene once, fogged (so its pipelines have fog compiled in).
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        let scene = fog_scene(
            Vec3::new(0.0, 1.6, 4.0),
            Fog {
                mode: FogMode::Exp { density: 0.1 },
                ..Fog::none()
            },
        );
        let renderer = SceneRenderer::new(ctx, &scene)?;
        let slot = renderer.new_slot(ctx, OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?)?;
        Ok(Self { renderer, slot })
    }

    /// Renders `case` and its twin.
    pub fn run(&mut self, ctx: &GpuContext, case: &FogCase) -> Result<CaseOutput> {
        let fog = case.fog();
        fog.validate().map_err(lightshow::Error::from)?;
        let scene = fog_scene(Vec3::from(case.eye), fog);
        let (actual, _) = self
            .renderer
            .render(ctx, &scene, &FramePlan::camera(), &mut self.slot)?;
        let (expected, certain) = reference_image(&scene, 0.0);
        let mut out = CaseOutput::images(expected, actual, Tolerance::within(1));
        out.certain = Some(certain);
        Ok(out)
    }
}
