//! Random lights: the fixed lighting cases' floor under one to three random lights
//! (ambient, directional, point, or spot with the chapter's exponent or glTF's cone; any
//! attenuation `1/(a + b·d + c·d²)` and range) and a random Phong or Blinn-Phong material,
//! every pixel against the lighting twin, 2 codes as the fixed cases allow.
//!
//! A random light puts cone edges, range cut-offs and highlights anywhere, where a pixel's
//! value may change fast across the pixel; so each pixel is bounded by the twin at its
//! centre and at points a tenth of a pixel away each way (where the GPU's interpolated
//! position may lie), rather than compared with the centre alone.

use glam::Vec3;
use image::RgbaImage;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use crate::CaseOutput;
use crate::Result;
use crate::compare::Tolerance;
use crate::lighting_cases::{BACKGROUND, TILE, floor_mask, floor_point_at, floor_scene, shade};
use lightshow::gpu::GpuContext;
use lightshow::reference::lighting::{SurfaceLight, light_surface};
use lightshow::render::{FramePlan, FrameSlot, OffscreenTarget, SceneRenderer};
use lightshow::scene::{Attenuation, Light, LightKind, Material, Scene, ShadingModel, SpotFalloff};

/// How a spot falls off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "falloff", rename_all = "snake_case")]
pub enum Falloff {
    /// The chapter's exponent.
    Exponent {
        /// `p` in `max(axis · l, 0)^p`.
        p: f32,
    },
    /// glTF's cone, half angles in radians.
    Cone {
        /// Full inside.
        inner: f32,
        /// Zero outside (`inner` plus this).
        widening: f32,
    },
}

/// The kind of a random light.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Kind {
    /// Ambient.
    Ambient,
    /// Directional, shining along `direction`.
    Directional {
        /// Where the light goes.
        direction: [f32; 3],
    },
    /// A point light.
    Point {
        /// Where it is.
        position: [f32; 3],
        /// `[a, b, c]` of `1/(a + b·d + c·d²)`.
        attenuation: [f32; 3],
    },
    /// A spot light.
    Spot {
        /// Where it is.
        position: [f32; 3],
        /// Its axis.
        direction: [f32; 3],
        /// How it falls off away from the axis.
        falloff: Falloff,
        /// `[a, b, c]` of `1/(a + b·d + c·d²)`.
        attenuation: [f32; 3],
    },
}

/// One random light.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RandomLight {
    /// Linear colour.
    pub colour: [f32; 3],
    /// What it is.
    pub kind: Kind,
    /// No light beyond this distance (point and spot).
    pub range: Option<f32>,
}

/// One random lights case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LightsCase {
    /// One to three lights.
    pub lights: Vec<RandomLight>,
    /// The floor's albedo.
    pub albedo: [f32; 3],
    /// Its specular colour.
    pub specular: [f32; 3],
    /// Its specular exponent.
    pub shininess: f32,
    /// Blinn's half vector instead of Phong's reflection vector.
    pub blinn: bool,
}

fn steps(lo: i32, hi: i32, per_unit: f32) -> impl Strategy<Value = f32> {
    (lo..=hi).prop_map(move |k| k as f32 / per_unit)
}

fn colour() -> impl Strategy<Value = [f32; 3]> {
    [steps(0, 16, 16.0), steps(0, 16, 16.0), steps(0, 16, 16.0)]
}

fn attenuation() -> impl Strategy<Value = [f32; 3]> {
    // a ≥ 1/4 keeps the light finite at the lights' least height above the floor.
    [steps(4, 32, 16.0), steps(0, 32, 16.0), steps(0, 32, 16.0)]
}

fn above() -> impl Strategy<Value = [f32; 3]> {
    [steps(-48, 48, 16.0), steps(4, 64, 16.0), steps(-48, 48, 16.0)]
}

fn downward() -> impl Strategy<Value = [f32; 3]> {
    [steps(-16, 16, 16.0), steps(-16, -2, 16.0), steps(-16, 16, 16.0)]
}

fn light() -> impl Strategy<Value = RandomLight> {
    let falloff = prop_oneof![
        steps(0, 128, 1.0).prop_map(|p| Falloff::Exponent { p }),
        (steps(0, 48, 64.0), steps(1, 32, 64.0))
            .prop_map(|(inner, widening)| Falloff::Cone { inner, widening }),
    ];
    let kind = prop_oneof![
        (above(), attenuation()).prop_map(|(position, attenuation)| Kind::Point {
            position,
            attenuation
        }),
        downward().prop_map(|direction| Kind::Directional { direction }),
        (above(), downward(), falloff, attenuation()).prop_map(
            |(position, direction, falloff, attenuation)| {
                Kind::Spot {
                    position,
                    direction,
                    falloff,
                    attenuation,
                }
            }
        ),
        Just(Kind::Ambient),
    ];
    (colour(), kind, proptest::option::of(steps(8, 128, 16.0)))
        .prop_map(|(colour, kind, range)| RandomLight { colour, kind, range })
}

/// Every parameter at random; shrinks toward one black point light.
pub fn strategy() -> impl Strategy<Value = LightsCase> {
    (
        proptest::collection::vec(light(), 1..=3),
        colour(),
        colour(),
        steps(0, 128, 1.0),
        any::<bool>(),
    )
        .prop_map(|(lights, albedo, specular, shininess, blinn)| LightsCase {
            lights,
            albedo,
            specular,
            shininess,
            blinn,
        })
}

fn attenuation_of(a: [f32; 3]) -> Attenuation {
    Attenuation {
        constant: a[0],
        linear: a[1],
        quadratic: a[2],
    }
}

impl LightsCase {
    /// The scene's lights.
    pub fn lights(&self) -> Vec<Light> {
        self.lights
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let kind = match l.kind {
                    Kind::Ambient => LightKind::Ambient,
                    Kind::Directional { direction } => LightKind::Directional {
                        direction: Vec3::from(direction),
                    },
                    Kind::Point {
                        position,
                        attenuation,
                    } => LightKind::Point {
                        position: Vec3::from(position),
                        attenuation: attenuation_of(attenuation),
                    },
                    Kind::Spot {
                        position,
                        direction,
                        falloff,
                        attenuation,
                    } => LightKind::Spot {
                        position: Vec3::from(position),
                        direction: Vec3::from(direction),
                        falloff: match falloff {
                            Falloff::Exponent { p } => SpotFalloff::Exponent(p),
                            Falloff::Cone { inner, widening } => SpotFalloff::Cone {
                                inner,
                                outer: inner + widening,
                            },
                        },
                        attenuation: attenuation_of(attenuation),
                    },
                };
                let positioned = matches!(l.kind, Kind::Point { .. } | Kind::Spot { .. });
                Light {
                    name: format!("random {i}"),
                    colour: Vec3::from(l.colour),
                    kind,
                    range: l.range.filter(|_| positioned),
                }
            })
            .collect()
    }

    /// The floor's material.
    pub fn material(&self) -> Material {
        Material {
            shading: if self.blinn {
                ShadingModel::BlinnPhong
            } else {
                ShadingModel::Phong
            },
            specular: Vec3::from(self.specular),
            shininess: self.shininess,
            ..Material::coloured(Vec3::from(self.albedo).extend(1.0))
        }
    }

    /// The twin's bounds (see [`lit_floor_bounds`]) of the floor shaded as its material says.
    pub fn bounds(&self, scene: &Scene) -> (RgbaImage, RgbaImage, RgbaImage, Vec<bool>) {
        let material = &scene.materials[0];
        lit_floor_bounds(scene, self.blinn, |lit| shade(material, lit))
    }
}

/// The twin's bounds of `scene`'s floor, lit by its lights (Blinn's half vector when `blinn`)
/// and shaded by `shade_lit`: per pixel, the lowest and highest value at the floor points of
/// the pixel's centre and of points a tenth of a pixel from it; the nominal image (the
/// centres); and the mask of the pixels checked.
pub fn lit_floor_bounds(
    scene: &Scene,
    blinn: bool,
    shade_lit: impl Fn(SurfaceLight) -> [u8; 4],
) -> (RgbaImage, RgbaImage, RgbaImage, Vec<bool>) {
    let material = &scene.materials[0];
    let shade_at = |p: Vec3| {
        shade_lit(light_surface(
            &scene.lights,
            p,
            Vec3::Y,
            scene.camera.eye,
            material.shininess,
            blinn,
        ))
    };
    let background = image::Rgba(BACKGROUND);
    let mut nominal = RgbaImage::from_pixel(TILE.0, TILE.1, background);
    let (mut lo, mut hi) = (nominal.clone(), nominal.clone());
    let certain = floor_mask(|x, y| {
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let centre = shade_at(floor_point_at(cx, cy));
        let (mut min, mut max) = (centre, centre);
        for (dx, dy) in [(-0.1, 0.0), (0.1, 0.0), (0.0, -0.1), (0.0, 0.1)] {
            let c = shade_at(floor_point_at(cx + dx, cy + dy));
            for k in 0..4 {
                min[k] = min[k].min(c[k]);
                max[k] = max[k].max(c[k]);
            }
        }
        nominal.put_pixel(x, y, image::Rgba(centre));
        lo.put_pixel(x, y, image::Rgba(min));
        hi.put_pixel(x, y, image::Rgba(max));
        true
    });
    (nominal, lo, hi, certain)
}

/// One floor renderer per shading model (with its frame slot and the scene as last
/// applied), its material updated between cases.
pub struct LightsRig {
    renderers: Vec<(bool, SceneRenderer, Scene, FrameSlot)>,
}

impl LightsRig {
    /// No renderers yet: they are made on first use.
    pub fn new(_ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            renderers: Vec::new(),
        })
    }

    /// Renders `case` and bounds it.
    pub fn run(&mut self, ctx: &GpuContext, case: &LightsCase) -> Result<CaseOutput> {
        let lights = case.lights();
        for light in &lights {
            light.validate().map_err(lightshow::Error::from)?;
        }
        let scene = floor_scene(lights, case.material());
        let index = match self.renderers.iter().position(|r| r.0 == case.blinn) {
            Some(i) => i,
            None => {
                let renderer = SceneRenderer::new(ctx, &scene)?;
                let slot = renderer.new_slot(ctx, OffscreenTarget::new(ctx, TILE.0, TILE.1)?)?;
                self.renderers.push((case.blinn, renderer, scene.clone(), slot));
                self.renderers.len() - 1
            }
        };
        let (_, renderer, applied, slot) = &mut self.renderers[index];
        if applied.materials != scene.materials {
            renderer.update_materials(ctx, &scene)?;
            applied.materials.clone_from(&scene.materials);
        }
        let (actual, _) = renderer.render(ctx, &scene, &FramePlan::camera(), slot)?;
        let (nominal, lo, hi, certain) = case.bounds(&scene);
        let mut out = CaseOutput::images(nominal, actual, Tolerance::within(2));
        out.bounds = Some((lo, hi));
        out.certain = Some(certain);
        Ok(out)
    }
}
