//! Random blending: a random blend state (any of 11 factors for each of the four weights,
//! any of 5 operations for colour and alpha) over up to 16 cells of a 16×16 UNORM target,
//! each cell a random attachment colour written first and a random fragment colour blended
//! over it, every pixel against [`lightshow::reference::blend`].
//!
//! Cells are whole 4×4-pixel squares, so no pixel centre lies near an edge and coverage is
//! certain. Both colours are 8-bit codes, exact in the attachment and in the fragment's
//! float, so the only rounding is the result's: 1 code.

use glam::Vec3;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use crate::CaseOutput;
use crate::Result;
use crate::compare::Tolerance;
use crate::renderers::FlatRenderer;
use lightshow::blending::{BlendEquation, BlendFactor, BlendOp, BlendState};
use lightshow::gpu::{GpuContext, GraphicsPipeline};
use lightshow::reference::blend::blend;
use lightshow::reference::colour::unorm8;
use lightshow::reference::raster::FlatTriangle;
use lightshow::render::OffscreenTarget;

const SIDE: u32 = 16;
const CELL: u32 = 4;
const CLEAR: [u8; 4] = [16, 16, 32, 255];

#[derive(Serialize, Deserialize)]
#[serde(remote = "BlendFactor", rename_all = "snake_case")]
enum BlendFactorDef {
    Zero,
    One,
    SrcColour,
    OneMinusSrcColour,
    DstColour,
    OneMinusDstColour,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
    SrcAlphaSaturate,
}

#[derive(Serialize, Deserialize)]
#[serde(remote = "BlendOp", rename_all = "snake_case")]
enum BlendOpDef {
    Add,
    Subtract,
    ReverseSubtract,
    Min,
    Max,
}

/// One equation of a case.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equation {
    /// Weights the fragment.
    #[serde(with = "BlendFactorDef")]
    pub src: BlendFactor,
    /// Weights the attachment.
    #[serde(with = "BlendFactorDef")]
    pub dst: BlendFactor,
    /// Combines them.
    #[serde(with = "BlendOpDef")]
    pub op: BlendOp,
}

/// One cell: what the attachment holds, and the fragment blended over it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The attachment's colour before blending.
    pub dst: [u8; 4],
    /// The fragment's colour.
    pub src: [u8; 4],
}

/// One random blend case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BlendCase {
    /// For red, green and blue.
    pub colour: Equation,
    /// For alpha.
    pub alpha: Equation,
    /// Row by row from the top left; the rest of the target keeps the clear colour.
    pub cells: Vec<Cell>,
}

fn equation() -> impl Strategy<Value = Equation> {
    (
        proptest::sample::select(BlendFactor::ALL.to_vec()),
        proptest::sample::select(BlendFactor::ALL.to_vec()),
        proptest::sample::select(BlendOp::ALL.to_vec()),
    )
        .prop_map(|(src, dst, op)| Equation { src, dst, op })
}

/// Every parameter at random; shrinks toward one cell and the first factors.
pub fn strategy() -> impl Strategy<Value = BlendCase> {
    let cell = (any::<[u8; 4]>(), any::<[u8; 4]>()).prop_map(|(dst, src)| Cell { dst, src });
    (
        equation(),
        equation(),
        proptest::collection::vec(cell, 1..=((SIDE / CELL) * (SIDE / CELL)) as usize),
    )
        .prop_map(|(colour, alpha, cells)| BlendCase { colour, alpha, cells })
}

impl BlendCase {
    /// The blend state it describes.
    pub fn state(&self) -> BlendState {
        let eq = |e: Equation| BlendEquation {
            src: e.src,
            dst: e.dst,
            op: e.op,
        };
        BlendState {
            colour: eq(self.colour),
            alpha: eq(self.alpha),
        }
    }

    /// The two triangles covering cell `i`, in `colour`.
    fn cell_triangles(i: usize, colour: [u8; 4]) -> [FlatTriangle; 2] {
        let per_row = (SIDE / CELL) as usize;
        let (x0, y0) = ((i % per_row) as u32 * CELL, (i / per_row) as u32 * CELL);
        let ndc = |x: u32, y: u32| {
            Vec3::new(
                2.0 * x as f32 / SIDE as f32 - 1.0,
                2.0 * y as f32 / SIDE as f32 - 1.0,
                0.5,
            )
        };
        let (a, b, c, d) = (
            ndc(x0, y0),
            ndc(x0 + CELL, y0),
            ndc(x0 + CELL, y0 + CELL),
            ndc(x0, y0 + CELL),
        );
        [
            FlatTriangle {
                positions: [a, b, c],
                colour,
            },
            FlatTriangle {
                positions: [a, c, d],
                colour,
            },
        ]
    }

    /// The twin's image.
    pub fn expected(&self) -> image::RgbaImage {
        let state = self.state();
        let per_row = SIDE / CELL;
        image::RgbaImage::from_fn(SIDE, SIDE, |x, y| {
            let i = ((y / CELL) * per_row + x / CELL) as usize;
            match self.cells.get(i) {
                None => image::Rgba(CLEAR),
                Some(cell) => {
                    let to_unit = |c: [u8; 4]| c.map(|v| f64::from(v) / 255.0);
                    let out = blend(&state, to_unit(cell.src), to_unit(cell.dst));
                    image::Rgba(out.map(|v| unorm8(v as f32)))
                }
            }
        })
    }
}

/// The flat renderer and the last blend pipeline (cases rarely share a state).
pub struct BlendRig {
    renderer: FlatRenderer,
    target: OffscreenTarget,
    pipeline: Option<(BlendState, GraphicsPipeline)>,
}

impl BlendRig {
    /// Creates the renderer and the target.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            renderer: FlatRenderer::new(ctx)?,
            target: OffscreenTarget::new(ctx, SIDE, SIDE)?,
            pipeline: None,
        })
    }

    /// Renders `case` and its twin.
    pub fn run(&mut self, ctx: &GpuContext, case: &BlendCase) -> Result<CaseOutput> {
        let state = case.state();
        if self.pipeline.as_ref().is_none_or(|(s, _)| *s != state) {
            self.pipeline = Some((state, FlatRenderer::blend_pipeline(ctx, state)?));
        }
        let (_, pipeline) = self.pipeline.as_ref().expect("made above");
        let (under, over): (Vec<FlatTriangle>, Vec<FlatTriangle>) = case
            .cells
            .iter()
            .enumerate()
            .map(|(i, cell)| {
                (
                    BlendCase::cell_triangles(i, cell.dst),
                    BlendCase::cell_triangles(i, cell.src),
                )
            })
            .fold((Vec::new(), Vec::new()), |(mut u, mut o), (a, b)| {
                u.extend(a);
                o.extend(b);
                (u, o)
            });
        let actual = self
            .renderer
            .render_blended(ctx, &self.target, CLEAR, &under, &over, pipeline)?;
        Ok(CaseOutput::images(case.expected(), actual, Tolerance::within(1)))
    }
}
