//! The chapter's formulas at the ends of their ranges, each pixel also checked against the
//! formula written out here by hand, apart from the twins in `reference/`: linear fog in front
//! of `start` and past `end` (the factor clamped to [0, 1] before it mixes), spot cones up to
//! and past their cut-offs, the spot exponent 0 and 1, attenuation close to the light, a
//! light's range window, and specular exponents 0 and 1.
//!
//! The twin comparison catches a shader that strays from the twin; the hand formulas catch a
//! twin and a shader that stray together (a clamp dropped from both, say).

use glam::{Vec3, Vec4};
use image::RgbaImage;

use super::fog_cases::{self, EYE, FOG_COLOUR, GROUND, SIZE};
use super::lighting_cases::{
    TILE, floor_point, floor_quad, floor_reference, floor_scene, render_tile, side_by_side,
};
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::scene::{
    Attenuation, Fog, FogDistance, FogMode, HeightFog, Light, LightKind, Material, SpotFalloff,
};

/// Why a hand-written pixel may differ by a code: the case's own tolerance (the GPU in f32,
/// this file in f64, each rounding once to 8 bits).
const HAND_TOLERANCE: i32 = 2;

/// The sRGB encoding of IEC 61966-2-1 of one linear value, clamped to [0, 1], as an 8-bit
/// code: written here from the standard, not through `reference::colour`.
fn srgb_code(linear: f64) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let encoded = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0).round() as u8
}

fn codes_of(linear: [f64; 3]) -> [u8; 3] {
    linear.map(srgb_code)
}

/// Pixels of `actual` (at `x0` in it) off `expected` by more than `tolerance` codes.
fn off_by_more(actual: &RgbaImage, x0: u32, x: u32, y: u32, expected: [u8; 3], tolerance: i32) -> bool {
    let got = actual.get_pixel(x0 + x, y).0;
    (0..3).any(|c| (i32::from(got[c]) - i32::from(expected[c])).abs() > tolerance)
}

/// Linear fog from 8 to 14 units in a thin uniform layer, over the fog cases' ground and
/// boxes: nearer than 8 the classic factor would exceed 1 and past 14 fall below 0 without
/// its clamp, and the layer's transmittance multiplies it before the final clamp could hide
/// that. By hand, per fogged pixel at distance d: `f = clamp((end − d)/(end − start), 0, 1) ·
/// exp(−k·d)` and the colour `f·c + (1 − f)·fog`.
pub(super) fn fog_linear_clamped(ctx: &GpuContext) -> Result<CaseOutput> {
    let (start, end, k) = (8.0_f32, 14.0_f32, 0.03_f32);
    let fog = Fog {
        // Falloff 0 and no top: the same density everywhere, so the optical depth is k·d.
        height: Some(HeightFog {
            density: k,
            falloff: 0.0,
            base: 0.0,
            top: None,
        }),
        ..fog_cases::classic(FogMode::Linear { start, end }, FogDistance::Radial)
    };
    let mut out = fog_cases::fog_case(ctx, EYE, fog.clone(), &[0.0], 500)?;
    let scene = fog_cases::fog_scene(EYE, fog);
    let certain = out.certain.clone().unwrap_or_default();
    let (mut in_front, mut past, mut compared, mut off) = (0u32, 0u32, 0u32, 0u32);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            if !certain.get((y * SIZE.0 + x) as usize).copied().unwrap_or(false) {
                continue;
            }
            let Some((p, id)) = fog_cases::cast(&scene, x as f32 + 0.5, y as f32 + 0.5) else {
                continue;
            };
            let (colour, fogged) = if id == 0 {
                (GROUND, true)
            } else {
                let block = &fog_cases::blocks()[id - 1];
                (block.colour, block.fogged)
            };
            if !fogged {
                continue;
            }
            let d = f64::from((p - EYE).length());
            let classic = (f64::from(end) - d) / f64::from(end - start);
            in_front += u32::from(classic > 1.0);
            past += u32::from(classic < 0.0);
            let f = classic.clamp(0.0, 1.0) * (-f64::from(k) * d).exp();
            let (c, g) = (colour.as_dvec3(), FOG_COLOUR.as_dvec3());
            let linear = c * f + g * (1.0 - f);
            compared += 1;
            if off_by_more(&out.actual, 0, x, y, codes_of(linear.to_array()), 1) {
                off += 1;
            }
        }
    }
    out.checks.extend([
        Check::at_least("pixels_in_front_of_start", f64::from(in_front), 300.0),
        Check::at_least("pixels_past_end", f64::from(past), 300.0),
        Check::equals("pixels_off_the_formula_by_hand", f64::from(off), 0.0),
    ]);
    out.notes.push(format!(
        "linear fog {start}..{end} in a uniform layer of density {k}: {compared} fogged pixels by hand, \
         {in_front} of them in front of start, {past} past end"
    ));
    Ok(out)
}

/// One floor tile for [`light_bounds`]: its light and material, and the linear colour the
/// chapter's formula gives at a floor point (grey albedo 0.9, normal +Y), written by hand.
struct BoundTile {
    label: &'static str,
    light: Light,
    material: Material,
    hand: fn(Vec3) -> f64,
    /// Floor points where the formula steps, left unchecked.
    uncertain: fn(Vec3) -> bool,
}

const ALBEDO: f64 = 0.9;
/// Above the floor's centre, where the camera looks.
const ABOVE: Vec3 = Vec3::new(0.0, 2.0, -0.5);

fn spot(falloff: SpotFalloff) -> Light {
    Light {
        name: "spot".into(),
        colour: Vec3::ONE,
        kind: LightKind::Spot {
            position: ABOVE,
            direction: Vec3::NEG_Y,
            falloff,
            attenuation: Attenuation::NONE,
        },
        range: None,
    }
}

/// The cosine between the downward axis from `ABOVE` and the way to `p`, which is also N·L.
fn cos_below(p: Vec3) -> f64 {
    let to = (p - ABOVE).as_dvec3();
    -to.y / to.length()
}

fn cone_hand(p: Vec3) -> f64 {
    let (cos_inner, cos_outer) = (0.35f64.cos(), 0.6f64.cos());
    let c = cos_below(p);
    let t = ((c - cos_outer) / (cos_inner - cos_outer)).clamp(0.0, 1.0);
    ALBEDO * c * t * t
}

fn exponent_0_hand(p: Vec3) -> f64 {
    // max(axis·l, 0)^0 is 1 in front of the spot: the whole floor.
    ALBEDO * cos_below(p)
}

fn exponent_1_hand(p: Vec3) -> f64 {
    let c = cos_below(p);
    ALBEDO * c * c
}

const LOW: Vec3 = Vec3::new(0.3, 0.25, -0.5);

fn near_light_hand(p: Vec3) -> f64 {
    // 1/(1 + 2d + d²), lit from 0.25 above the floor: 1/1.5625 straight below.
    let to = (LOW - p).as_dvec3();
    let d = to.length();
    ALBEDO * (to.y / d) / (1.0 + 2.0 * d + d * d)
}

const RANGE: f32 = 2.5;
const RANGED: Vec3 = Vec3::new(-0.5, 1.0, -0.5);

fn range_hand(p: Vec3) -> f64 {
    let to = (RANGED - p).as_dvec3();
    let d = to.length();
    let window = (1.0 - (d / f64::from(RANGE)).powi(4)).clamp(0.0, 1.0).powi(2);
    ALBEDO * (to.y / d) * window
}

/// Towards a sun behind the camera, placed so that R·V is 0 across the floor's middle
/// (z = 0): negative beyond it, positive in front.
fn sun_direction() -> glam::DVec3 {
    glam::DVec3::new(0.2, 0.6, 0.5).normalize()
}

const SPECULAR: f64 = 0.3;

/// Phong's `max(R·V, 0)^m` for the sun at a floor point, by hand.
fn r_dot_v(p: Vec3) -> f64 {
    let l = sun_direction();
    let r = glam::DVec3::new(-l.x, l.y, -l.z); // l reflected about +Y, pointing away
    let v = (super::lighting_cases::camera().eye.as_dvec3() - p.as_dvec3()).normalize();
    r.dot(v)
}

fn shininess_0_hand(p: Vec3) -> f64 {
    let s = r_dot_v(p);
    // 0^0 is no highlight: 0 where R·V ≤ 0 whatever m.
    ALBEDO * sun_direction().y + if s > 0.0 { SPECULAR } else { 0.0 }
}

fn shininess_1_hand(p: Vec3) -> f64 {
    ALBEDO * sun_direction().y + SPECULAR * r_dot_v(p).max(0.0)
}

fn shininess_0_uncertain(p: Vec3) -> bool {
    // The highlight's edge is a step: pixels straddling it may go either way.
    r_dot_v(p).abs() < 0.02
}

fn grey_with(specular: f64, shininess: f32) -> Material {
    Material {
        specular: Vec3::splat(specular as f32),
        shininess,
        ..Material::coloured(Vec4::new(ALBEDO as f32, ALBEDO as f32, ALBEDO as f32, 1.0))
    }
}

fn tiles() -> Vec<BoundTile> {
    let sun = Light {
        name: "sun".into(),
        colour: Vec3::ONE,
        kind: LightKind::Directional {
            direction: sun_direction().as_vec3(),
        },
        range: None,
    };
    vec![
        BoundTile {
            label: "cone 0.35..0.6 rad",
            light: spot(SpotFalloff::Cone {
                inner: 0.35,
                outer: 0.6,
            }),
            material: grey_with(0.0, 1.0),
            hand: cone_hand,
            uncertain: |_| false,
        },
        BoundTile {
            label: "spot exponent 0",
            light: spot(SpotFalloff::Exponent(0.0)),
            material: grey_with(0.0, 1.0),
            hand: exponent_0_hand,
            uncertain: |_| false,
        },
        BoundTile {
            label: "spot exponent 1",
            light: spot(SpotFalloff::Exponent(1.0)),
            material: grey_with(0.0, 1.0),
            hand: exponent_1_hand,
            uncertain: |_| false,
        },
        BoundTile {
            label: "point 0.25 above, 1/(1 + 2d + d²)",
            light: Light {
                name: "bulb".into(),
                colour: Vec3::ONE,
                kind: LightKind::Point {
                    position: LOW,
                    attenuation: Attenuation {
                        constant: 1.0,
                        linear: 2.0,
                        quadratic: 1.0,
                    },
                },
                range: None,
            },
            material: grey_with(0.0, 1.0),
            hand: near_light_hand,
            uncertain: |_| false,
        },
        BoundTile {
            label: "point with range 2.5",
            light: Light {
                name: "ranged".into(),
                colour: Vec3::ONE,
                kind: LightKind::Point {
                    position: RANGED,
                    attenuation: Attenuation::NONE,
                },
                range: Some(RANGE),
            },
            material: grey_with(0.0, 1.0),
            hand: range_hand,
            uncertain: |_| false,
        },
        BoundTile {
            label: "specular exponent 0",
            light: sun.clone(),
            material: grey_with(SPECULAR, 0.0),
            hand: shininess_0_hand,
            uncertain: shininess_0_uncertain,
        },
        BoundTile {
            label: "specular exponent 1",
            light: sun,
            material: grey_with(SPECULAR, 1.0),
            hand: shininess_1_hand,
            uncertain: |_| false,
        },
    ]
}

/// Floor tiles lit at the ends of the lighting formulas' ranges, each against its twin and
/// against its formula by hand; the range tile's floor past the range and the cone tile's
/// past its outer angle must be black.
pub(super) fn light_bounds(ctx: &GpuContext) -> Result<CaseOutput> {
    let tiles = tiles();
    let mut rendered = Vec::new();
    let (mut compared, mut off, mut black) = (0u32, 0u32, 0u32);
    let mut first_off = None;
    for (t, tile) in tiles.iter().enumerate() {
        let scene = floor_scene(vec![tile.light.clone()], tile.material.clone());
        let (expected, certain) = floor_reference(&scene);
        let actual = render_tile(ctx, &scene)?;
        for y in 0..TILE.1 {
            for x in 0..TILE.0 {
                if !certain[(y * TILE.0 + x) as usize] || !floor_quad().covers(TILE.0, TILE.1, x, y, 1.0) {
                    continue;
                }
                let p = floor_point(x, y);
                if (tile.uncertain)(p) {
                    continue;
                }
                let value = (tile.hand)(p);
                compared += 1;
                if value == 0.0 {
                    black += 1;
                }
                if off_by_more(&actual, 0, x, y, codes_of([value; 3]), HAND_TOLERANCE) {
                    off += 1;
                    first_off.get_or_insert((t, x, y, value, actual.get_pixel(x, y).0));
                }
            }
        }
        rendered.push((expected, actual, certain));
    }
    let mut out = side_by_side(&rendered);
    out.checks.extend([
        Check::at_least("floor_pixels_checked_by_hand", f64::from(compared), 20_000.0),
        Check::at_least("floor_pixels_the_formulas_make_black", f64::from(black), 500.0),
        Check::equals("floor_pixels_off_the_hand_formula", f64::from(off), 0.0),
    ]);
    out.notes.push(format!(
        "tiles, left to right: {}",
        tiles.iter().map(|t| t.label).collect::<Vec<_>>().join("; ")
    ));
    if let Some((t, x, y, value, got)) = first_off {
        out.notes.push(format!(
            "first pixel off the hand formula: tile {} ({}) at ({x}, {y}): linear {value:.4} (code {}), rendered {:?}",
            t + 1,
            tiles[t].label,
            srgb_code(value),
            &got[..3]
        ));
    }
    Ok(out)
}
