//! Normal maps built from height maps, the chapter's way: intensity as height, central
//! differences `h(x+1) − h(x−1)` (not halved, as the chapter writes them), `n = (−∂h/∂x·S,
//! −∂h/∂y·S, 1)` normalised, packed as `n·½ + ½`. Twin of `glsl/normal_map.comp`.

use glam::Vec3;
use image::RgbaImage;

use super::colour::{intensity, unorm8, unorm8_to_f32};

/// What lies past the height map's edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HeightEdges {
    /// The map tiles: the far edge continues it.
    Wrap,
    /// The edge texel repeats.
    Clamp,
}

/// How to build a normal map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalMapParams {
    /// Bump strength S: how steep a unit of height difference per texel is.
    pub strength: f32,
    /// Edge handling.
    pub edges: HeightEdges,
    /// Flip the green channel (y down instead of up: the DirectX convention).
    pub invert_y: bool,
}

impl Default for NormalMapParams {
    fn default() -> Self {
        Self {
            strength: 1.0,
            edges: HeightEdges::Wrap,
            invert_y: false,
        }
    }
}

/// The heights (intensity, 0..1) of an RGBA8 image.
pub fn heights(image: &RgbaImage) -> Vec<f32> {
    image
        .pixels()
        .map(|p| {
            intensity(Vec3::new(
                unorm8_to_f32(p[0]),
                unorm8_to_f32(p[1]),
                unorm8_to_f32(p[2]),
            ))
        })
        .collect()
}

/// The unit normal at texel (x, y) of a `width`×`height` height field, as the chapter builds
/// it: `u = (1, 0, h(x+1, y) − h(x−1, y))`, `v = (0, 1, h(x, y+1) − h(x, y−1))` (y up the
/// image, so y+1 is the row above; the differences skip the centre texel and are not
/// halved), `n = u × v = (−u_z, −v_z, 1)` with the differences scaled by the strength,
/// normalised. `invert_y` gives the DirectX convention (green down).
pub fn normal_at(h: &[f32], width: u32, height: u32, x: u32, y: u32, params: &NormalMapParams) -> Vec3 {
    let at = |dx: i64, dy: i64| {
        let wrap = |v: i64, n: u32| match params.edges {
            HeightEdges::Wrap => v.rem_euclid(i64::from(n)) as u32,
            HeightEdges::Clamp => v.clamp(0, i64::from(n) - 1) as u32,
        };
        h[(wrap(i64::from(y) + dy, height) * width + wrap(i64::from(x) + dx, width)) as usize]
    };
    let dh_dx = at(1, 0) - at(-1, 0);
    // y runs up the image (green up, as glTF and OpenGL expect): the row above minus below.
    let dh_dy = at(0, -1) - at(0, 1);
    let n = Vec3::new(-dh_dx * params.strength, -dh_dy * params.strength, 1.0).normalize();
    if params.invert_y {
        Vec3::new(n.x, -n.y, n.z)
    } else {
        n
    }
}

/// Builds the normal map of `height_map` (any RGB image; its intensity is the height).
pub fn build_normal_map(height_map: &RgbaImage, params: &NormalMapParams) -> RgbaImage {
    let (w, h) = height_map.dimensions();
    let field = heights(height_map);
    RgbaImage::from_fn(w, h, |x, y| {
        let n = normal_at(&field, w, h, x, y, params) * 0.5 + Vec3::splat(0.5);
        image::Rgba([unorm8(n.x), unorm8(n.y), unorm8(n.z), 255])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_input_gives_straight_up() {
        let flat = RgbaImage::from_pixel(5, 4, image::Rgba([90, 90, 90, 255]));
        let map = build_normal_map(&flat, &NormalMapParams::default());
        assert!(map.pixels().all(|p| p.0 == [128, 128, 255, 255]));
    }

    #[test]
    fn a_ramp_tilts_against_its_slope() {
        // Height rising to the right: normals lean left (−x), no y component.
        let ramp = RgbaImage::from_fn(8, 8, |x, _| {
            let v = (x * 30) as u8;
            image::Rgba([v, v, v, 255])
        });
        let params = NormalMapParams {
            strength: 4.0,
            edges: HeightEdges::Clamp,
            invert_y: false,
        };
        let n = normal_at(&heights(&ramp), 8, 8, 3, 3, &params);
        let expected = Vec3::new(-60.0 / 255.0 * 4.0, 0.0, 1.0).normalize();
        assert!((n - expected).length() < 1e-5, "{n} vs {expected}");
        // Height rising up the image: normals lean down it (−y); inverted, up.
        let up = RgbaImage::from_fn(8, 8, |_, y| {
            let v = ((7 - y) * 30) as u8;
            image::Rgba([v, v, v, 255])
        });
        assert!(normal_at(&heights(&up), 8, 8, 3, 3, &params).y < 0.0);
        let inverted = NormalMapParams {
            invert_y: true,
            ..params
        };
        assert!(normal_at(&heights(&up), 8, 8, 3, 3, &inverted).y > 0.0);
    }

    #[test]
    fn wrap_and_clamp_differ_at_the_edge() {
        let ramp = RgbaImage::from_fn(8, 1, |x, _| {
            let v = (x * 30) as u8;
            image::Rgba([v, v, v, 255])
        });
        let h = heights(&ramp);
        let clamp = NormalMapParams {
            edges: HeightEdges::Clamp,
            ..Default::default()
        };
        let wrap = NormalMapParams {
            edges: HeightEdges::Wrap,
            ..Default::default()
        };
        // At x = 0 clamping sees a half slope; wrapping sees the drop from the far end.
        assert!(normal_at(&h, 8, 1, 0, 0, &clamp).x < 0.0);
        assert!(normal_at(&h, 8, 1, 0, 0, &wrap).x > 0.0);
    }
}
