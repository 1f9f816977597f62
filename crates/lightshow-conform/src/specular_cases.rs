//! KHR_materials_specular: the dielectric lobe's weight and tint, against the twin under
//! direct lights and in a uniform environment, and against two facts of the specification
//! that need no twin: weight 0 over a black base reflects nothing at all, and a tint whose
//! product with F0 clamps to 1 makes the dielectric reflect everything, as a white metal does.

use glam::Vec3;

use super::pbr_cases::{Tile, lit_and_ambient_tiles, pairs_note, pbr, sun_and_rim, tiles_output};
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::reference::pbr::brdf_table;
use lightshow::render::passes::ibl::{BRDF_TABLE_SAMPLES, BRDF_TABLE_SIZE};
use lightshow::scene::{DielectricSpecular, Material};

/// A PBR sphere material with the dielectric lobe `weight` and `colour`.
fn specular(base: Vec3, metallic: f32, weight: f32, colour: Vec3) -> Material {
    Material {
        dielectric_specular: DielectricSpecular {
            weight,
            colour,
            ..DielectricSpecular::DEFAULT
        },
        ..pbr(base, metallic, 0.3)
    }
}

/// The largest HDR channel of `tiles`' rendered pixels.
fn brightest(tiles: &[Tile]) -> f32 {
    tiles
        .iter()
        .flat_map(|t| t.actual.iter())
        .map(|c| c.max_element())
        .fold(0.0, f32::max)
}

/// The largest HDR difference between two sets of tiles' rendered pixels, relative to the
/// larger of the two (at least 0.01).
fn largest_relative_difference(a: &[Tile], b: &[Tile]) -> f32 {
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| a.actual.iter().zip(&b.actual))
        .map(|(a, b)| ((*a - *b).abs() / a.max(*b).max(Vec3::splat(0.01))).max_element())
        .fold(0.0, f32::max)
}

pub(super) fn dielectric_specular(ctx: &GpuContext) -> Result<CaseOutput> {
    let table = brdf_table(BRDF_TABLE_SIZE, BRDF_TABLE_SAMPLES);
    let lights = sun_and_rim();
    let blue = Vec3::new(0.2, 0.35, 0.8);
    // Each a (direct lights, uniform environment) pair of tiles against the twin.
    let materials = [
        ("weight 0 over black", specular(Vec3::ZERO, 0.0, 0.0, Vec3::ONE)),
        ("weight 0.5", specular(blue, 0.0, 0.5, Vec3::ONE)),
        ("yellow tint", specular(blue, 0.0, 1.0, Vec3::new(1.0, 0.8, 0.2))),
        (
            "tint 30 over black",
            specular(Vec3::ZERO, 0.0, 1.0, Vec3::splat(30.0)),
        ),
        ("white metal", specular(Vec3::ONE, 1.0, 1.0, Vec3::ONE)),
        // F0 clamped to 1 over a coloured base: the lobe keeps all the light, multiple
        // scattering included, and the diffuse layer none of it.
        ("tint 30 over blue", specular(blue, 0.0, 1.0, Vec3::splat(30.0))),
        (
            "half metal, weight 0.6, cyan tint",
            specular(Vec3::new(0.9, 0.6, 0.2), 0.5, 0.6, Vec3::new(0.5, 1.0, 1.0)),
        ),
    ];
    let mut pairs = Vec::new();
    for (_, m) in &materials {
        pairs.push(lit_and_ambient_tiles(ctx, m, &table, &lights)?);
    }
    // No twin needed: weight 0 leaves only the diffuse layer, black here, so every pixel is
    // exactly 0; and min(0.04 · 30, 1) · 1 = 1 at normal incidence and 1 at grazing makes
    // F = 1 at every angle, with nothing left to the diffuse layer: a white metal.
    let unlit = brightest(&pairs[0]);
    let from_metal = largest_relative_difference(&pairs[3], &pairs[4]);
    let tiles: Vec<Tile> = pairs.into_iter().flatten().collect();
    Ok(tiles_output(
        &tiles,
        vec![
            Check::equals(
                "brightest_hdr_channel_at_weight_0_over_black",
                f64::from(unlit),
                0.0,
            ),
            // Two steps of the RGBA16F target (2^-10 of the value each): the same light
            // reaches both by other roundings.
            Check::at_most(
                "largest_relative_hdr_difference_of_the_clamped_tint_from_a_white_metal",
                f64::from(from_metal),
                2e-3,
            ),
        ],
        vec![pairs_note(&materials.map(|(name, _)| name))],
    ))
}
