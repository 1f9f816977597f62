//! How draws are submitted: the objects of one mesh and material, wherever they lie in the
//! scene, become one instanced draw (the instance index is a place in the draw list, which
//! names the object), and every object must still land in its place with its material.

use glam::{Mat4, Vec3, Vec4};
use image::RgbaImage;

use super::CaseOutput;
use super::compare::Tolerance;
use crate::Result;
use crate::camera_frame::camera_frame;
use lightshow::gpu::GpuContext;
use lightshow::reference::tonemap::display;
use lightshow::render::{OffscreenTarget, SceneRenderer};
use lightshow::scene::{AlphaMode, Camera, Material, Mesh, Object, Scene, ShadingModel, Tonemap};

/// The target's side in pixels.
const SIDE: u32 = 192;
/// Cells per row and column; each is `SIDE / GRID` = 16 pixels.
const GRID: u32 = 12;
/// A quad's side in pixels: its edges lie on pixel boundaries (cell centre ± 5), half a pixel
/// from every pixel centre, so no pixel is in doubt.
const QUAD_PIXELS: u32 = 10;
/// The materials' linear colours (unlit); the last one is blended at half alpha.
const COLOURS: [Vec4; 4] = [
    Vec4::new(0.8, 0.3, 0.1, 1.0),
    Vec4::new(0.1, 0.7, 0.2, 1.0),
    Vec4::new(0.2, 0.3, 0.9, 1.0),
    Vec4::new(0.9, 0.9, 0.2, 0.5),
];
/// The blended material: drawn after the opaque ones, back to front.
const BLENDED: usize = 3;
/// The blended objects, in row 1 at columns 0, 5, 7 and 9: seen from above the grid's
/// centre, back to front is 12, 21, 19, 17 (|x| = 0.92, 0.58, 0.25, 0.08), so their places
/// in the draw list (in scene order) do not run in drawing order, and a run may only join
/// places that follow each other.
const BLENDED_OBJECTS: [u32; 4] = [12, 17, 19, 21];
const BACKGROUND: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// Object `i`'s material and mesh: a long run of one kind first (but for blended objects in
/// its middle, which are drawn later), then materials and meshes interleaved in scene order,
/// and out-of-order objects. Materials 1 and 2 use the first mesh only, so where the draw
/// list goes from one to the other only the material changes.
fn kind(i: u32) -> (usize, usize) {
    match i {
        _ if BLENDED_OBJECTS.contains(&i) => (BLENDED, 0),
        0..40 => (0, 0),
        40..80 => (if i % 7 < 4 { 1 } else { 2 }, 0),
        80..110 => (0, 1),
        _ => ((i % 3) as usize, usize::from(i % 6 == 0)),
    }
}

/// The cell object `i` sits in: scene order differs from grid order past object 110 (the
/// last cells run backwards), so consecutive objects are not always neighbours.
fn cell(i: u32) -> u32 {
    if i < 110 { i } else { GRID * GRID - 1 - (i - 110) }
}

fn grid_scene() -> Scene {
    let pixel = 2.0 / SIDE as f32;
    let quad = QUAD_PIXELS as f32 * pixel;
    let step = 2.0 / GRID as f32;
    let material = |colour: Vec4| Material {
        shading: ShadingModel::Unlit,
        fogged: false,
        alpha: if colour.w < 1.0 {
            AlphaMode::Blend
        } else {
            AlphaMode::Opaque
        },
        ..Material::coloured(colour)
    };
    // Looking down -Y with -Z up: image x is world x, image rows run with world +Z.
    let camera = Camera {
        eye: Vec3::new(0.0, 5.0, 0.0),
        target: Vec3::ZERO,
        up: Vec3::NEG_Z,
        fov_y: 1.0,
        near: 0.1,
        far: 10.0,
        orthographic: Some(1.0),
    };
    Scene {
        // Two meshes of the same square: a run must break where the mesh changes.
        meshes: vec![Mesh::plane(quad, 1.0), Mesh::plane(quad, 1.0)],
        materials: COLOURS.iter().map(|&c| material(c)).collect(),
        objects: (0..GRID * GRID)
            .map(|i| {
                let (material, mesh) = kind(i);
                let c = cell(i);
                let centre = |k: u32| -1.0 + step * (k as f32 + 0.5);
                Object {
                    mesh,
                    material,
                    transform: Mat4::from_translation(Vec3::new(centre(c % GRID), 0.0, centre(c / GRID))),
                }
            })
            .collect(),
        background: BACKGROUND,
        ..Scene::with_camera(camera)
    }
}

/// The twin: each cell's square of `QUAD_PIXELS` centred in it, in its object's material.
fn expected_grid() -> RgbaImage {
    let cell_pixels = SIDE / GRID;
    let margin = (cell_pixels - QUAD_PIXELS) / 2;
    let object_in = |c: u32| {
        (0..GRID * GRID)
            .find(|&i| cell(i) == c)
            .expect("every cell has its object")
    };
    RgbaImage::from_fn(SIDE, SIDE, |x, y| {
        let (cx, cy) = (x / cell_pixels, y / cell_pixels);
        let (ix, iy) = (x % cell_pixels, y % cell_pixels);
        let inside =
            (margin..margin + QUAD_PIXELS).contains(&ix) && (margin..margin + QUAD_PIXELS).contains(&iy);
        let background = Vec4::from_array(BACKGROUND);
        let colour = if inside {
            // Blended over the background: source alpha, one minus source alpha.
            let c = COLOURS[kind(object_in(cy * GRID + cx)).0];
            (c * c.w + background * (1.0 - c.w)).truncate().extend(1.0)
        } else {
            background
        };
        image::Rgba(display(Tonemap::None, colour))
    })
}

pub(super) fn instanced_runs(ctx: &GpuContext) -> Result<CaseOutput> {
    let scene = grid_scene();
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let target = OffscreenTarget::new(ctx, SIDE, SIDE)?;
    let (actual, _) = camera_frame(ctx, &mut renderer, &scene, target)?;
    Ok(CaseOutput::images(expected_grid(), actual, Tolerance::within(1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_cell_has_one_object_and_the_runs_vary() {
        let mut cells: Vec<u32> = (0..GRID * GRID).map(cell).collect();
        cells.sort_unstable();
        assert_eq!(cells, (0..GRID * GRID).collect::<Vec<_>>());
        let breaks = (1..GRID * GRID).filter(|&i| kind(i) != kind(i - 1)).count();
        assert!(breaks > 20, "{breaks} changes of mesh or material");
    }

    #[test]
    fn the_twin_draws_the_three_colours_and_the_background() {
        let image = expected_grid();
        let mut colours: Vec<[u8; 4]> = image.pixels().map(|p| p.0).collect();
        colours.sort_unstable();
        colours.dedup();
        assert_eq!(colours.len(), COLOURS.len() + 1);
        let lit = image
            .pixels()
            .filter(|p| p.0 != display(Tonemap::None, Vec4::from_array(BACKGROUND)))
            .count();
        assert_eq!(lit as u32, GRID * GRID * QUAD_PIXELS * QUAD_PIXELS);
    }
}
