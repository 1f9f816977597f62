//! KHR_materials_clearcoat: coated spheres against the twin under direct lights and in a
//! uniform environment, and one fact of the specification that needs no twin: a coat of
//! factor 0 is no coat at all.

use glam::Vec3;

use super::pbr_cases::{Tile, lit_and_ambient_tiles, pairs_note, pbr, sun_and_rim, tiles_output};
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::GpuContext;
use lightshow::reference::pbr::brdf_table;
use lightshow::render::passes::ibl::{BRDF_TABLE_SAMPLES, BRDF_TABLE_SIZE};
use lightshow::scene::{Clearcoat, Material};

/// `base` under a coat of `factor` and `roughness`.
fn coated(base: Material, factor: f32, roughness: f32) -> Material {
    Material {
        clearcoat: Clearcoat {
            factor,
            roughness,
            ..Clearcoat::NONE
        },
        ..base
    }
}

/// The number of rendered HDR pixels that differ between two sets of tiles.
fn differing(a: &[Tile], b: &[Tile]) -> usize {
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| a.actual.iter().zip(&b.actual))
        .filter(|(a, b)| a != b)
        .count()
}

pub(super) fn clearcoat(ctx: &GpuContext) -> Result<CaseOutput> {
    let table = brdf_table(BRDF_TABLE_SIZE, BRDF_TABLE_SAMPLES);
    let lights = sun_and_rim();
    // ClearCoatTest's red: a rough dielectric, then under a smooth coat.
    let red = pbr(Vec3::new(0.5, 0.02, 0.01), 0.0, 0.44);
    let materials = [
        ("red, coat factor 0", coated(red.clone(), 0.0, 0.5)),
        ("red, glossy coat", coated(red.clone(), 1.0, 0.25)),
        (
            "blue, emitting, under half a rough coat",
            coated(
                Material {
                    emission: Vec3::new(0.3, 0.1, 0.0),
                    ..pbr(Vec3::new(0.02, 0.05, 0.4), 0.0, 0.6)
                },
                0.5,
                0.5,
            ),
        ),
        (
            "gold, coat of roughness 0.2",
            coated(pbr(Vec3::new(1.0, 0.78, 0.34), 1.0, 0.5), 1.0, 0.2),
        ),
    ];
    let mut pairs = Vec::new();
    for (_, m) in &materials {
        pairs.push(lit_and_ambient_tiles(ctx, m, &table, &lights)?);
    }
    // No twin needed: factor 0 turns the coat off, so the sphere draws as the uncoated one.
    let uncoated = lit_and_ambient_tiles(ctx, &red, &table, &lights)?;
    let off = differing(&pairs[0], &uncoated);
    let tiles: Vec<Tile> = pairs.into_iter().flatten().collect();
    Ok(tiles_output(
        &tiles,
        vec![Check::equals(
            "hdr_pixels_of_coat_factor_0_differing_from_no_coat",
            off as f64,
            0.0,
        )],
        vec![pairs_note(&materials.map(|(name, _)| name))],
    ))
}
