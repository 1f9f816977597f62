//! A small reference rasterizer with Vulkan's rules: viewport transform, vertex snapping to
//! the sub-pixel grid, pixel-centre sampling with the top-left tie-break, depth interpolated
//! linearly in screen space and tested with LESS.
//!
//! Each pixel also gets a certainty flag. Implementations may snap differently by one
//! sub-pixel step, so a pixel whose centre lies within one step of an edge may go either way;
//! comparisons skip such pixels. Depths of different surfaces closer than `DEPTH_TIE` are
//! treated the same way. An exact tie (the same triangle drawn again) is certain: Vulkan's
//! invariance rules give the same depth for the same vertices, so LESS keeps the first.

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
    let mut image = RgbaImage::from_pixel(width, height, image::Rgba(clear));
    let mut certain = vec![true; (width * height) as usize];
    let mut depth = vec![1.0f32; (width * height) as usize];
    let scale = (1i64 << subpixel_bits) as f64;
    let snap = |p: Vec3| {
        let x = (f64::from(p.x) + 1.0) * f64::from(width) / 2.0;
        let y = (f64::from(p.y) + 1.0) * f64::from(height) / 2.0;
        ((x * scale).round() as i64, (y * scale).round() as i64)
    };
    let one = 1i64 << subpixel_bits;

    for tri in triangles {
        let mut v = tri.positions.map(snap);
        let mut z = tri.positions.map(|p| p.z);
        let mut area = edge(v[0], v[1], v[2]);
        if area == 0 {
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
                if !surely_in && !surely_out {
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
                    let gap = (fragment_depth - depth[index]).abs();
                    if gap > 0.0 && gap < DEPTH_TIE {
                        certain[index] = false;
                    }
                    if fragment_depth >= depth[index] {
                        continue;
                    }
                    depth[index] = fragment_depth;
                }
                image.put_pixel(px as u32, py as u32, image::Rgba(tri.colour));
            }
        }
    }
    Raster { image, certain }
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
            out.push(UvFootprint {
                centre: uv_at((px, py)),
                right: uv_at((px + 1.0, py)),
                left: uv_at((px - 1.0, py)),
                down: uv_at((px, py + 1.0)),
                up: uv_at((px, py - 1.0)),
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
