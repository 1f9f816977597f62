//! A small reference rasterizer with Vulkan's rules: viewport transform, vertex snapping to
//! the sub-pixel grid, pixel-centre sampling with the top-left tie-break, depth interpolated
//! linearly in screen space and tested with LESS.
//!
//! Each pixel also gets a certainty flag. Implementations may snap differently by one
//! sub-pixel step, so a pixel whose centre lies within one step of an edge may go either way;
//! comparisons skip such pixels. Depths of different surfaces closer than `DEPTH_TIE`, or
//! than snapping a vertex one step otherwise could move them, are treated the same way. An
//! exact tie (the same triangle drawn again) is certain: Vulkan's invariance rules give the
//! same depth for the same vertices, so LESS keeps the first.

use glam::Vec3;
use image::RgbaImage;

/// Different depths closer than this may be ordered either way (well above f32 interpolation
/// error).
const DEPTH_TIE: f32 = 1e-4;

/// A triangle in normalised device coordinates (x, y in −1..1 with y down, z depth in 0..1)
/// with one colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatTriangle {
    /// Vertices in NDC.
    pub positions: [Vec3; 3],
    /// RGBA8 colour.
    pub colour: [u8; 4],
}

/// A rendered reference image with a per-pixel certainty mask.
#[derive(Debug, Clone)]
pub struct Raster {
    /// The expected image.
    pub image: RgbaImage,
    /// `false` where a conforming implementation may produce either value.
    pub certain: Vec<bool>,
}

/// Rasterizes `triangles` in order over a `clear`-coloured target, with or without a depth
/// test (LESS, cleared to 1.0). `subpixel_bits` is the device's `subPixelPrecisionBits`.
pub fn rasterize(
    width: u32,
    height: u32,
    clear: [u8; 4],
    triangles: &[FlatTriangle],
    depth_test: bool,
    subpixel_bits: u32,
) -> Raster {
    rasterize_with(width, height, clear, triangles, depth_test, subpixel_bits, false)
}

/// [`rasterize`], with coverage certain for triangles whose vertices all lie exactly on the
/// sub-pixel grid after the viewport transform in f32 (half-pixel positions on a target
/// whose sides are powers of two, for one) everywhere but on their edges: every
/// implementation snaps those vertices to the same points, so the edge functions are exact. A pixel centre exactly on an edge stays uncertain: Vulkan leaves the
/// tie-break to the implementation (only one of two triangles sharing the edge may cover
/// it), and the top-left rule drawn here is one choice of many.
pub fn rasterize_on_grid(
    width: u32,
    height: u32,
    clear: [u8; 4],
    triangles: &[FlatTriangle],
    depth_test: bool,
    subpixel_bits: u32,
) -> Raster {
    rasterize_with(width, height, clear, triangles, depth_test, subpixel_bits, true)
}

fn rasterize_with(
    width: u32,
    height: u32,
    clear: [u8; 4],
    triangles: &[FlatTriangle],
    depth_test: bool,
    subpixel_bits: u32,
    trust_grid: bool,
) -> Raster {
    let mut image = RgbaImage::from_pixel(width, height, image::Rgba(clear));
    let mut certain = vec![true; (width * height) as usize];
    let mut depth = vec![1.0f32; (width * height) as usize];
    // The depths the stored fragment may have had, had its vertices snapped a step away.
    let mut depth_range = vec![(1.0f32, 1.0f32); (width * height) as usize];
    // Which triangle wrote each stored depth (its position in `triangles`).
    let mut writer: Vec<Option<usize>> = vec![None; (width * height) as usize];
    let grid = Grid {
        width,
        height,
        subpixel_bits,
    };
    let snap = |p: Vec3| grid.snap(p);
    let on_grid = |p: Vec3| grid.exactly_on(p);
    let one = 1i64 << subpixel_bits;

    for (t, tri) in triangles.iter().enumerate() {
        let exact = trust_grid && tri.positions.iter().all(|&p| on_grid(p));
        let mut v = tri.positions.map(snap);
        let mut z = tri.positions.map(|p| p.z);
        let mut area = edge(v[0], v[1], v[2]);
        if area == 0 {
            // No interior, but centres on its line (exactly, on the grid; within a step,
            // off it) are the implementation's to take or leave: lavapipe takes some, as a
            // random case found.
            mark_degenerate(&mut certain, width, height, v, one, exact);
            continue;
        }
        if area < 0 {
            v.swap(1, 2);
            z.swap(1, 2);
            area = -area;
        }
        let edges = [(v[1], v[2]), (v[2], v[0]), (v[0], v[1])];
        let lengths = edges.map(|(a, b)| ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64));
        let min_x = (v.iter().map(|p| p.0).min().unwrap() / one - 1).max(0);
        let max_x = (v.iter().map(|p| p.0).max().unwrap() / one + 1).min(i64::from(width) - 1);
        let min_y = (v.iter().map(|p| p.1).min().unwrap() / one - 1).max(0);
        let max_y = (v.iter().map(|p| p.1).max().unwrap() / one + 1).min(i64::from(height) - 1);
        for py in min_y..=max_y {
            for px in min_x..=max_x {
                let centre = (px * one + one / 2, py * one + one / 2);
                let e = edges.map(|(a, b)| edge(a, b, centre));
                let inside = (0..3).all(|i| e[i] > 0 || (e[i] == 0 && is_top_left(edges[i].0, edges[i].1)));
                // Distance to each edge in sub-pixel steps decides certainty.
                let margin = |i: usize| e[i] as f64 / lengths[i];
                let surely_out = (0..3).any(|i| margin(i) < -1.0);
                let surely_in = (0..3).all(|i| margin(i) > 1.0);
                let index = (py as u32 * width + px as u32) as usize;
                // On the grid only a centre exactly on an edge is open: Vulkan requires just
                // that one of two triangles sharing the edge covers it, not which.
                let tied = (0..3).any(|i| e[i] == 0);
                if (exact && tied) || (!exact && !surely_in && !surely_out) {
                    certain[index] = false;
                }
                if !inside {
                    continue;
                }
                let weights = e.map(|w| w as f64 / area as f64);
                let fragment_depth = (weights[0] * f64::from(z[0])
                    + weights[1] * f64::from(z[1])
                    + weights[2] * f64::from(z[2])) as f32;
                if depth_test {
                    // Different depths are ordered either way when they are within
                    // DEPTH_TIE, or within what snapping a vertex one step otherwise could
                    // move them by (a steep triangle's plane tilts with its vertices; a
                    // random case found the fixed margin too small for one).
                    let gap = (fragment_depth - depth[index]).abs();
                    let range = if exact {
                        (fragment_depth, fragment_depth)
                    } else {
                        snapped_depth_range(v, z, centre, fragment_depth)
                    };
                    let (lo, hi) = depth_range[index];
                    let overlap = range.0 < hi + DEPTH_TIE && lo < range.1 + DEPTH_TIE;
                    // An exact tie is certain only against the same vertices (invariance):
                    // two triangles whose planes meet there may round apart, as a random
                    // case found (coplanar neighbours, 1/3 in both).
                    let same_vertices =
                        writer[index].is_some_and(|w| triangles[w].positions == tri.positions);
                    if (gap > 0.0 && overlap) || (gap == 0.0 && writer[index].is_some() && !same_vertices) {
                        certain[index] = false;
                    }
                    if fragment_depth >= depth[index] {
                        continue;
                    }
                    depth[index] = fragment_depth;
                    depth_range[index] = range;
                    writer[index] = Some(t);
                }
                image.put_pixel(px as u32, py as u32, image::Rgba(tri.colour));
            }
        }
    }
    Raster { image, certain }
}

/// The viewport transform onto a target's sub-pixel grid.
#[derive(Clone, Copy)]
struct Grid {
    width: u32,
    height: u32,
    subpixel_bits: u32,
}

impl Grid {
    /// `p`'s position in sub-pixel steps, rounded to the nearest.
    fn snap(self, p: Vec3) -> (i64, i64) {
        let scale = (1i64 << self.subpixel_bits) as f64;
        let x = (f64::from(p.x) + 1.0) * f64::from(self.width) / 2.0;
        let y = (f64::from(p.y) + 1.0) * f64::from(self.height) / 2.0;
        ((x * scale).round() as i64, (y * scale).round() as i64)
    }

    /// Whether `p` lies exactly on the grid, however an implementation writes the viewport
    /// transform in f32 (so rounding, truncating or any other snap lands on the same point):
    /// a position a hundredth of a step below a grid point is truncated to the one before on
    /// lavapipe, as a random case found.
    fn exactly_on(self, p: Vec3) -> bool {
        let scale = (1i64 << self.subpixel_bits) as f32;
        let exact = |ndc: f32, size: u32| {
            let half = size as f32 / 2.0;
            let forms = [(ndc + 1.0) * half, ndc.mul_add(half, half), ndc * half + half];
            let steps = forms[0] * scale;
            forms.iter().all(|&f| f == forms[0]) && steps.fract() == 0.0
        };
        exact(p.x, self.width) && exact(p.y, self.height)
    }
}

/// A triangle's vertices in sub-pixel steps, clockwise on screen.
type Snapped = [(i64, i64); 3];

/// A pixel whose centre lies exactly on an edge two triangles share, drawn one after the
/// other: Vulkan requires that exactly one of them covers it, so after both it holds one of
/// their colours, never what was beneath.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SharedEdgeTie {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// The first triangle's colour.
    pub first: [u8; 4],
    /// The second's.
    pub second: [u8; 4],
}

/// The pixels of [`SharedEdgeTie`] in `triangles` drawn in order without a depth test: on an
/// edge both triangles of a consecutive pair have (the same snapped endpoints, both exactly
/// on the grid) and lie on either side of, strictly inside both triangles' other edges, and
/// within a sub-pixel step of no later triangle, so nothing else decides them.
pub fn shared_edge_ties(
    width: u32,
    height: u32,
    triangles: &[FlatTriangle],
    subpixel_bits: u32,
) -> Vec<SharedEdgeTie> {
    let grid = Grid {
        width,
        height,
        subpixel_bits,
    };
    let one = 1i64 << subpixel_bits;
    // Each triangle's clockwise snapped vertices (None when degenerate: it draws nothing),
    // and whether they are exact.
    let snapped: Vec<Option<(Snapped, bool)>> = triangles
        .iter()
        .map(|t| {
            let mut v = t.positions.map(|p| grid.snap(p));
            let area = edge(v[0], v[1], v[2]);
            if area == 0 {
                return None;
            }
            if area < 0 {
                v.swap(1, 2);
            }
            Some((v, t.positions.iter().all(|&p| grid.exactly_on(p))))
        })
        .collect();
    let edges_of = |v: [(i64, i64); 3]| [(v[1], v[2]), (v[2], v[0]), (v[0], v[1])];
    let functions = |v: [(i64, i64); 3], p: (i64, i64)| edges_of(v).map(|(a, b)| edge(a, b, p));
    let mut out = Vec::new();
    // Within a sub-pixel step of the triangle (snapped either way, it may cover the centre).
    let may_touch = |v: [(i64, i64); 3], p: (i64, i64)| {
        edges_of(v).iter().all(|&(a, b)| {
            let length = ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64);
            edge(a, b, p) as f64 / length >= -1.0
        })
    };
    for k in 1..triangles.len() {
        let (Some((a, true)), Some((b, true))) = (snapped[k - 1], snapped[k]) else {
            continue;
        };
        let shared = edges_of(b).iter().position(|&(p, q)| {
            edges_of(a)
                .iter()
                .any(|&(r, s)| (r, s) == (p, q) || (r, s) == (q, p))
        });
        let Some(i) = shared else { continue };
        // On either side of it: the rule is for neighbours, not for overlapping triangles
        // (on the same side, both follow the same tie-break and may both leave the centre).
        let (p, q) = edges_of(b)[i];
        let apart = |v: [(i64, i64); 3]| v.iter().map(|&w| edge(p, q, w)).find(|&e| e != 0).unwrap_or(0);
        if apart(a).signum() * apart(b).signum() >= 0 {
            continue;
        }
        for y in 0..height {
            for x in 0..width {
                let centre = (i64::from(x) * one + one / 2, i64::from(y) * one + one / 2);
                let eb = functions(b, centre);
                let ea = functions(a, centre);
                // On the shared edge, strictly inside the other two edges of each.
                let on_b = eb[i] == 0 && (0..3).filter(|&j| j != i).all(|j| eb[j] > 0);
                let on_a = ea.iter().filter(|&&e| e == 0).count() == 1 && ea.iter().all(|&e| e >= 0);
                // Earlier triangles only change what is beneath; later ones may draw over it.
                let drawn_over = snapped[k + 1..]
                    .iter()
                    .flatten()
                    .any(|&(v, _)| may_touch(v, centre));
                if on_a && on_b && !drawn_over {
                    out.push(SharedEdgeTie {
                        x,
                        y,
                        first: triangles[k - 1].colour,
                        second: triangles[k].colour,
                    });
                }
            }
        }
    }
    out
}

/// Marks uncertain the pixels whose centre lies on the zero-area triangle `v` (its longest
/// side, a segment or a point): exactly, for `exact` vertices; within a sub-pixel step,
/// otherwise.
fn mark_degenerate(certain: &mut [bool], width: u32, height: u32, v: Snapped, one: i64, exact: bool) {
    let sides = [(v[0], v[1]), (v[1], v[2]), (v[2], v[0])];
    let length = |(a, b): ((i64, i64), (i64, i64))| ((b.0 - a.0) as f64).hypot((b.1 - a.1) as f64);
    let (a, b) = sides
        .into_iter()
        .max_by(|&p, &q| length(p).total_cmp(&length(q)))
        .expect("three sides");
    for py in 0..i64::from(height) {
        for px in 0..i64::from(width) {
            let c = (px * one + one / 2, py * one + one / 2);
            // Distance from the centre to the segment a–b, in sub-pixel steps.
            let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
            let (cx, cy) = ((c.0 - a.0) as f64, (c.1 - a.1) as f64);
            let t = if dx == 0.0 && dy == 0.0 {
                0.0
            } else {
                ((cx * dx + cy * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0)
            };
            let on = if exact {
                // Integer arithmetic: exactly on the segment.
                edge(a, b, c) == 0
                    && (a.0.min(b.0)..=a.0.max(b.0)).contains(&c.0)
                    && (a.1.min(b.1)..=a.1.max(b.1)).contains(&c.1)
            } else {
                (cx - t * dx).hypot(cy - t * dy) <= 1.0
            };
            if on {
                certain[(py as u32 * width + px as u32) as usize] = false;
            }
        }
    }
}

/// The lowest and highest depth at `centre` over the triangle `v` (snapped, clockwise) with
/// depths `z`, and with each vertex moved one sub-pixel step along each axis: how far an
/// implementation that snaps differently may put the fragment's depth.
fn snapped_depth_range(v: [(i64, i64); 3], z: [f32; 3], centre: (i64, i64), nominal: f32) -> (f32, f32) {
    let mut range = (nominal, nominal);
    for j in 0..3 {
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let mut w = v;
            w[j] = (v[j].0 + dx, v[j].1 + dy);
            let area = edge(w[0], w[1], w[2]);
            if area == 0 {
                continue;
            }
            let e = [(w[1], w[2]), (w[2], w[0]), (w[0], w[1])].map(|(a, b)| edge(a, b, centre));
            let d = (0..3)
                .map(|i| e[i] as f64 / area as f64 * f64::from(z[i]))
                .sum::<f64>() as f32;
            range = (range.0.min(d), range.1.max(d));
        }
    }
    range
}

/// Twice the signed area of (a, b, p); positive when p is on the interior side of a→b for
/// a triangle that is clockwise on screen (y down).
fn edge(a: (i64, i64), b: (i64, i64), p: (i64, i64)) -> i64 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

/// Top edge (horizontal, interior below) or left edge (going up, for clockwise winding).
fn is_top_left(a: (i64, i64), b: (i64, i64)) -> bool {
    (a.1 == b.1 && b.0 > a.0) || b.1 < a.1
}

#[cfg(test)]
mod tests {
    use super::*;

    const RED: [u8; 4] = [255, 0, 0, 255];
    const BLACK: [u8; 4] = [0, 0, 0, 255];

    fn count(raster: &Raster, colour: [u8; 4]) -> usize {
        raster.image.pixels().filter(|p| p.0 == colour).count()
    }

    #[test]
    fn two_triangles_sharing_an_edge_cover_each_pixel_once() {
        // A full-screen quad split on its diagonal: every pixel exactly once, none twice
        // (checked by drawing with colours that would reveal a gap).
        let quad = |colour| {
            [
                FlatTriangle {
                    positions: [
                        Vec3::new(-1.0, -1.0, 0.5),
                        Vec3::new(1.0, -1.0, 0.5),
                        Vec3::new(1.0, 1.0, 0.5),
                    ],
                    colour,
                },
                FlatTriangle {
                    positions: [
                        Vec3::new(-1.0, -1.0, 0.5),
                        Vec3::new(1.0, 1.0, 0.5),
                        Vec3::new(-1.0, 1.0, 0.5),
                    ],
                    colour,
                },
            ]
        };
        let raster = rasterize(16, 16, BLACK, &quad(RED), false, 8);
        assert_eq!(count(&raster, RED), 256);
    }

    #[test]
    fn a_diagonal_through_pixel_centres_is_a_shared_edge_tie_unless_drawn_over() {
        let (a, b) = ([200, 0, 0, 255], [0, 0, 200, 255]);
        let tri = |p: [(f32, f32); 3], colour| FlatTriangle {
            positions: p.map(|(x, y)| Vec3::new(x, y, 0.5)),
            colour,
        };
        let quad = [
            tri([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0)], a),
            tri([(1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)], b),
        ];
        let ties = shared_edge_ties(8, 8, &quad, 8);
        let on_diagonal: Vec<(u32, u32)> = (0..8).map(|i| (i, i)).collect();
        assert_eq!(ties.iter().map(|t| (t.x, t.y)).collect::<Vec<_>>(), on_diagonal);
        assert!(ties.iter().all(|t| (t.first, t.second) == (a, b)));
        // The twin itself leaves one of the two colours there.
        let raster = rasterize_on_grid(8, 8, BLACK, &quad, false, 8);
        assert!(
            ties.iter()
                .all(|t| [a, b].contains(&raster.image.get_pixel(t.x, t.y).0))
        );
        // A third triangle over the top-left corner draws over (0, 0) and (1, 1).
        let over = tri([(-1.0, -1.0), (0.0, -1.0), (-1.0, 0.0)], RED);
        let ties = shared_edge_ties(8, 8, &[quad[0], quad[1], over], 8);
        assert_eq!(ties.len(), 6);
        // Two triangles on the same side of the edge overlap: no rule for them.
        let overlapping = tri([(1.0, 1.0), (-1.0, -1.0), (0.5, -1.0)], b);
        assert!(shared_edge_ties(8, 8, &[quad[0], overlapping], 8).is_empty());
    }

    #[test]
    fn half_screen_triangle_area_matches() {
        // Right triangle covering the lower-left half of an 8x8 target: 28 pixel centres lie
        // strictly inside; the 8 on the diagonal lie on an edge that goes down-right, which
        // is neither top nor left, so the tie-break leaves them out.
        let tri = FlatTriangle {
            positions: [
                Vec3::new(-1.0, -1.0, 0.5),
                Vec3::new(1.0, 1.0, 0.5),
                Vec3::new(-1.0, 1.0, 0.5),
            ],
            colour: RED,
        };
        let raster = rasterize(8, 8, BLACK, &[tri], false, 8);
        let covered = count(&raster, RED);
        assert_eq!(covered, 28);
        assert_eq!(
            raster.certain.iter().filter(|c| !**c).count(),
            8,
            "diagonal pixels are uncertain"
        );
    }

    #[test]
    fn depth_test_keeps_the_nearer_triangle() {
        let full = |z, colour| FlatTriangle {
            positions: [
                Vec3::new(-1.0, -1.0, z),
                Vec3::new(3.0, -1.0, z),
                Vec3::new(-1.0, 3.0, z),
            ],
            colour,
        };
        let green = [0, 255, 0, 255];
        let raster = rasterize(4, 4, BLACK, &[full(0.3, RED), full(0.7, green)], true, 8);
        assert_eq!(count(&raster, RED), 16);
        let raster = rasterize(4, 4, BLACK, &[full(0.3, RED), full(0.7, green)], false, 8);
        assert_eq!(count(&raster, green), 16);
    }

    #[test]
    fn an_exact_depth_tie_keeps_the_first_and_is_certain() {
        let full = |z, colour| FlatTriangle {
            positions: [
                Vec3::new(-1.0, -1.0, z),
                Vec3::new(3.0, -1.0, z),
                Vec3::new(-1.0, 3.0, 0.9),
            ],
            colour,
        };
        let green = [0, 255, 0, 255];
        let raster = rasterize(4, 4, BLACK, &[full(0.3, RED), full(0.3, green)], true, 8);
        assert_eq!(count(&raster, RED), 16, "LESS keeps the first of a tie");
        assert!(raster.certain.iter().all(|&c| c), "an exact tie is certain");
        let near_tie = rasterize(4, 4, BLACK, &[full(0.3, RED), full(0.30001, green)], true, 8);
        assert!(
            near_tie.certain.iter().all(|&c| !c),
            "a near tie may go either way"
        );
    }
}

/// A quad of two triangles, (0, 1, 2) and (0, 2, 3), with clip-space vertices and texture
/// coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TexturedQuad {
    /// Clip-space positions (w > 0: in front of the eye).
    pub clip: [glam::Vec4; 4],
    /// Texture coordinates.
    pub uv: [glam::Vec2; 4],
}

/// The texture coordinates a triangle interpolates at a pixel and at its four neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvFootprint {
    /// At the pixel centre.
    pub centre: glam::Vec2,
    /// One pixel right (+x).
    pub right: glam::Vec2,
    /// One pixel left.
    pub left: glam::Vec2,
    /// One pixel down (+y).
    pub down: glam::Vec2,
    /// One pixel up.
    pub up: glam::Vec2,
    /// The x differences within the pixel's 2×2 quad (x and y rounded down to even), on
    /// its upper and lower row: coarse derivatives may take either row for every pixel of
    /// the quad.
    pub quad_dx: [glam::Vec2; 2],
    /// The y differences within the pixel's 2×2 quad, in its left and right column.
    pub quad_dy: [glam::Vec2; 2],
}

impl TexturedQuad {
    const TRIANGLES: [[usize; 3]; 2] = [[0, 1, 2], [0, 2, 3]];

    fn screen(&self, width: u32, height: u32) -> [(f64, f64); 4] {
        self.clip.map(|p| {
            let (x, y) = (f64::from(p.x / p.w), f64::from(p.y / p.w));
            (
                (x + 1.0) * f64::from(width) / 2.0,
                (y + 1.0) * f64::from(height) / 2.0,
            )
        })
    }

    /// Whether pixel (x, y)'s centre lies inside the quad at least `margin` pixels from its
    /// outline (so the pixel and its neighbours are surely covered).
    pub fn covers(&self, width: u32, height: u32, x: u32, y: u32, margin: f64) -> bool {
        let s = self.screen(width, height);
        let p = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        // Signed distances to the four outline edges, positive on the same side as the
        // quad's centroid.
        let centroid = s
            .iter()
            .fold((0.0, 0.0), |acc, v| (acc.0 + v.0 / 4.0, acc.1 + v.1 / 4.0));
        (0..4).all(|k| {
            let (a, b) = (s[k], s[(k + 1) % 4]);
            let d = |q: (f64, f64)| {
                ((b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0)) / (b.0 - a.0).hypot(b.1 - a.1)
            };
            d(p) * d(centroid).signum() >= margin
        })
    }

    /// For each triangle within `reach` pixels of pixel (x, y)'s centre, its texture
    /// coordinates there and one pixel away along each axis, extrapolated from that
    /// triangle as a GPU's helper invocations do. `perspective` picks perspective-correct
    /// interpolation (`u/w, v/w, 1/w` linear in screen space) over affine.
    pub fn footprints(
        &self,
        width: u32,
        height: u32,
        x: u32,
        y: u32,
        perspective: bool,
        reach: f64,
    ) -> Vec<UvFootprint> {
        let s = self.screen(width, height);
        let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        let mut out = Vec::new();
        for tri in Self::TRIANGLES {
            let [a, b, c] = tri.map(|i| s[i]);
            let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
            if area.abs() < 1e-12 {
                continue;
            }
            // Distance (in pixels) from the centre to the triangle, negative inside.
            let edge_distance = |e0: (f64, f64), e1: (f64, f64), q: (f64, f64)| {
                let d = ((e1.0 - e0.0) * (q.1 - e0.1) - (e1.1 - e0.1) * (q.0 - e0.0))
                    / (e1.0 - e0.0).hypot(e1.1 - e0.1);
                d * area.signum()
            };
            let inside = [(a, b), (b, c), (c, a)]
                .iter()
                .map(|&(e0, e1)| edge_distance(e0, e1, (px, py)))
                .fold(f64::MAX, f64::min);
            if inside < -reach {
                continue;
            }
            let uv_at = |q: (f64, f64)| self.interpolate(tri, barycentric(&s, tri, q), perspective);
            let (qx, qy) = (f64::from(x & !1) + 0.5, f64::from(y & !1) + 0.5);
            let quad_dx = [qy, qy + 1.0].map(|row| uv_at((qx + 1.0, row)) - uv_at((qx, row)));
            let quad_dy = [qx, qx + 1.0].map(|column| uv_at((column, qy + 1.0)) - uv_at((column, qy)));
            out.push(UvFootprint {
                centre: uv_at((px, py)),
                right: uv_at((px + 1.0, py)),
                left: uv_at((px - 1.0, py)),
                down: uv_at((px, py + 1.0)),
                up: uv_at((px, py - 1.0)),
                quad_dx,
                quad_dy,
            });
        }
        out
    }

    /// The texture coordinates at screen point `q` (pixels, as a pixel centre is at
    /// x + ½), interpolated from the triangle that covers it; `None` outside the quad.
    pub fn uv_at(&self, width: u32, height: u32, q: (f64, f64), perspective: bool) -> Option<glam::Vec2> {
        let s = self.screen(width, height);
        Self::TRIANGLES.into_iter().find_map(|tri| {
            let w = barycentric(&s, tri, q);
            w.iter()
                .all(|&w| w >= 0.0 && w.is_finite())
                .then(|| self.interpolate(tri, w, perspective))
        })
    }

    /// Triangle `tri`'s texture coordinates at barycentric weights `w`: perspective-correct
    /// (`u/w, v/w, 1/w` linear in screen space) or affine.
    fn interpolate(&self, tri: [usize; 3], w: [f64; 3], perspective: bool) -> glam::Vec2 {
        let uv = |k: usize| self.uv[tri[k]].as_dvec2();
        let (u, v) = if perspective {
            let inv_w = tri.map(|i| 1.0 / f64::from(self.clip[i].w));
            let denom: f64 = (0..3).map(|k| w[k] * inv_w[k]).sum();
            let sum = (0..3).fold(glam::DVec2::ZERO, |acc, k| acc + w[k] * inv_w[k] * uv(k));
            ((sum.x / denom), (sum.y / denom))
        } else {
            let sum = (0..3).fold(glam::DVec2::ZERO, |acc, k| acc + w[k] * uv(k));
            (sum.x, sum.y)
        };
        glam::Vec2::new(u as f32, v as f32)
    }
}

/// The barycentric weights of screen point `q` in triangle `tri` of the screen-space corners
/// `s` (non-finite for a degenerate triangle).
fn barycentric(s: &[(f64, f64); 4], tri: [usize; 3], q: (f64, f64)) -> [f64; 3] {
    let [a, b, c] = tri.map(|i| s[i]);
    let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    let wa = ((b.0 - q.0) * (c.1 - q.1) - (b.1 - q.1) * (c.0 - q.0)) / area;
    let wb = ((c.0 - q.0) * (a.1 - q.1) - (c.1 - q.1) * (a.0 - q.0)) / area;
    [wa, wb, 1.0 - wa - wb]
}
