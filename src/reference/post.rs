//! Post effects, twins of `glsl/include/post.glsl`, on RGBA8 images as the GPU sees them
//! (UNORM in, UNORM out).

use glam::Vec3;
use image::RgbaImage;

use super::colour::{intensity, unorm8, unorm8_to_f32};

/// Rec. 601 luma of each texel's stored values; alpha kept.
pub fn grayscale(image: &RgbaImage) -> RgbaImage {
    map(image, |rgb| Vec3::splat(intensity(rgb)))
}

/// 1 − rgb; alpha kept.
pub fn invert(image: &RgbaImage) -> RgbaImage {
    map(image, |rgb| Vec3::ONE - rgb)
}

fn map(image: &RgbaImage, f: impl Fn(Vec3) -> Vec3) -> RgbaImage {
    let mut out = image.clone();
    for p in out.pixels_mut() {
        let rgb = f(Vec3::new(
            unorm8_to_f32(p[0]),
            unorm8_to_f32(p[1]),
            unorm8_to_f32(p[2]),
        ));
        p.0 = [unorm8(rgb.x), unorm8(rgb.y), unorm8(rgb.z), p[3]];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grayscale_of_primaries_and_white() {
        let image = RgbaImage::from_fn(4, 1, |x, _| {
            image::Rgba(
                [
                    [255, 0, 0, 255],
                    [0, 255, 0, 255],
                    [0, 0, 255, 255],
                    [255, 255, 255, 7],
                ][x as usize],
            )
        });
        let grey: Vec<u8> = grayscale(&image).pixels().map(|p| p[0]).collect();
        assert_eq!(grey, vec![76, 150, 29, 255]);
        assert_eq!(grayscale(&image).get_pixel(3, 0)[3], 7);
    }

    #[test]
    fn invert_twice_is_identity() {
        let image = RgbaImage::from_fn(16, 16, |x, y| {
            image::Rgba([(x * 16) as u8, (y * 16) as u8, 77, 200])
        });
        assert_eq!(invert(&invert(&image)), image);
    }
}
