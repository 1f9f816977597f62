//! Random triangles: one to five flat triangles on a small target of random size, with or
//! without a LESS depth test, drawn in order and compared pixel for pixel with the
//! reference rasterizer (exactly, as the fixed raster cases are). Vertices are often put on
//! pixel centres and edges, and triangles often share an edge with the one before (reversed,
//! as a mesh has it). Triangles exactly on the sub-pixel grid are compared on every pixel
//! but those whose centre lies exactly on an edge (Vulkan leaves that tie-break to the
//! implementation); the others everywhere but within a sub-pixel step of an edge. Of the
//! centres exactly on an edge two consecutive triangles share, each must end up in one of
//! their colours (no gap), as Vulkan does require.

use glam::Vec3;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use crate::Result;
use crate::compare::Tolerance;
use crate::renderers::FlatRenderer;
use crate::{CaseOutput, Check};
use lightshow::gpu::GpuContext;
use lightshow::reference::raster::{FlatTriangle, rasterize_on_grid, shared_edge_ties};
use lightshow::render::OffscreenTarget;

const CLEAR: [u8; 4] = [16, 16, 32, 255];

/// One vertex: a position in pixels (on the target, y down) and a depth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vertex {
    /// x in pixels from the left edge.
    pub x: f32,
    /// y in pixels from the top edge.
    pub y: f32,
    /// Depth, 0..1.
    pub z: f32,
}

/// One triangle of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Triangle {
    /// Its vertices; with `shares_edge`, the first two are replaced by the previous
    /// triangle's second and first.
    pub vertices: [Vertex; 3],
    /// Shares its first edge with the triangle before, reversed.
    pub shares_edge: bool,
    /// Its colour (opaque).
    pub colour: [u8; 3],
}

/// One random raster case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RasterCase {
    /// Target width in pixels.
    pub width: u32,
    /// Target height in pixels.
    pub height: u32,
    /// LESS depth test against a buffer cleared to 1.
    pub depth_test: bool,
    /// Drawn in order.
    pub triangles: Vec<Triangle>,
}

/// A coordinate on a `size`-pixel axis, reaching a little past both edges: on the grid, a
/// multiple of half a pixel (centres and edges); otherwise half the time that, else anywhere.
fn coordinate(size: u32, grid: bool) -> BoxedStrategy<f32> {
    let halves = (-(size as i32) / 2..=(size as i32) * 5 / 2).prop_map(|k| k as f32 / 2.0);
    if grid {
        return halves.boxed();
    }
    let reach = size as f32 * 0.2;
    prop_oneof![halves, (-reach..size as f32 + reach)].boxed()
}

fn vertex(width: u32, height: u32, grid: bool) -> impl Strategy<Value = Vertex> {
    (
        coordinate(width, grid),
        coordinate(height, grid),
        prop_oneof![Just(0.5f32), 0.0f32..1.0],
    )
        .prop_map(|(x, y, z)| Vertex { x, y, z })
}

/// Every parameter at random; shrinks toward one triangle on a small target.
pub fn strategy() -> impl Strategy<Value = RasterCase> {
    // Half the cases on the grid: sides that are powers of two and vertices on half pixels,
    // exact in NDC and after the viewport transform, so their triangles are compared on
    // every pixel but their exact ties, and edges they share meet pixel centres.
    let power = || (2u32..=5).prop_map(|k| 1 << k);
    let sizes = prop_oneof![
        (4u32..=32, 4u32..=32, Just(false)),
        (power(), power(), Just(true)),
    ];
    (sizes, any::<bool>()).prop_flat_map(|((width, height, grid), depth_test)| {
        let triangle = (
            [
                vertex(width, height, grid),
                vertex(width, height, grid),
                vertex(width, height, grid),
            ],
            any::<bool>(),
            any::<[u8; 3]>(),
        )
            .prop_map(|(vertices, shares_edge, colour)| Triangle {
                vertices,
                shares_edge,
                colour,
            });
        proptest::collection::vec(triangle, 1..=5).prop_map(move |triangles| RasterCase {
            width,
            height,
            depth_test,
            triangles,
        })
    })
}

impl RasterCase {
    /// The triangles in NDC, edges shared as the case says.
    pub fn flat_triangles(&self) -> Vec<FlatTriangle> {
        let ndc = |v: Vertex| {
            Vec3::new(
                2.0 * v.x / self.width as f32 - 1.0,
                2.0 * v.y / self.height as f32 - 1.0,
                v.z,
            )
        };
        let mut out: Vec<FlatTriangle> = Vec::with_capacity(self.triangles.len());
        for t in &self.triangles {
            let mut positions = t.vertices.map(ndc);
            if let (true, Some(before)) = (t.shares_edge, out.last()) {
                positions[0] = before.positions[1];
                positions[1] = before.positions[0];
            }
            out.push(FlatTriangle {
                positions,
                colour: [t.colour[0], t.colour[1], t.colour[2], 255],
            });
        }
        out
    }
}

/// The pipelines raster cases share.
pub struct RasterRig {
    renderer: FlatRenderer,
}

impl RasterRig {
    /// Creates both pipelines.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            renderer: FlatRenderer::new(ctx)?,
        })
    }

    /// Renders `case` and rasterizes it on the CPU.
    pub fn run(&self, ctx: &GpuContext, case: &RasterCase) -> Result<CaseOutput> {
        let triangles = case.flat_triangles();
        let target = OffscreenTarget::new(ctx, case.width, case.height)?;
        let actual = self
            .renderer
            .render(ctx, &target, CLEAR, &triangles, case.depth_test)?;
        let bits = ctx.capabilities().sub_pixel_precision_bits;
        let reference = rasterize_on_grid(case.width, case.height, CLEAR, &triangles, case.depth_test, bits);
        // What Vulkan does require of those ties: no gap on an edge two triangles share.
        let ties = if case.depth_test {
            Vec::new()
        } else {
            shared_edge_ties(case.width, case.height, &triangles, bits)
        };
        let gaps = ties
            .iter()
            .filter(|t| ![t.first, t.second].contains(&actual.get_pixel(t.x, t.y).0))
            .count();
        let mut out = CaseOutput::images(reference.image, actual, Tolerance::EXACT);
        out.certain = Some(reference.certain);
        out.checks.push(Check::equals(
            "shared_edge_pixels_neither_triangle_covers",
            gaps as f64,
            0.0,
        ));
        out.notes
            .push(format!("{} pixel centres on a shared edge", ties.len()));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{Area, RandomCase, generate};

    #[test]
    fn the_generator_puts_pixel_centres_on_shared_edges() {
        // Without a device: the twin's own view of 2,000 drawn cases (8 sub-pixel bits, as
        // lavapipe has).
        let (mut cases, mut centres) = (0, 0);
        for i in 0..2000 {
            let RandomCase::Raster(case) = generate(1, i, Area::Raster) else {
                unreachable!("a raster case")
            };
            if case.depth_test {
                continue;
            }
            let ties = shared_edge_ties(case.width, case.height, &case.flat_triangles(), 8);
            cases += usize::from(!ties.is_empty());
            centres += ties.len();
        }
        assert!(
            cases >= 8,
            "{cases} cases with {centres} centres on a shared edge"
        );
    }
}
