//! Mip chains built on the CPU by a 2×2 box filter.

use image::RgbaImage;

/// The next mip level: each texel the rounded mean of a 2×2 block (edge texels repeat when a
/// side is odd). A 1-texel side stays 1.
pub fn downsample_box(level: &RgbaImage) -> RgbaImage {
    let (w, h) = level.dimensions();
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    RgbaImage::from_fn(nw, nh, |x, y| {
        let xs = [(2 * x).min(w - 1), (2 * x + 1).min(w - 1)];
        let ys = [(2 * y).min(h - 1), (2 * y + 1).min(h - 1)];
        let mut sum = [0u32; 4];
        for &sy in &ys {
            for &sx in &xs {
                for (s, c) in sum.iter_mut().zip(level.get_pixel(sx, sy).0) {
                    *s += u32::from(c);
                }
            }
        }
        image::Rgba(sum.map(|s| ((s + 2) / 4) as u8))
    })
}

/// The full chain down to 1×1, starting with `base`.
pub fn mip_chain(base: &RgbaImage) -> Vec<RgbaImage> {
    let mut chain = vec![base.clone()];
    while chain.last().is_some_and(|l| l.width() > 1 || l.height() > 1) {
        let next = downsample_box(chain.last().unwrap());
        chain.push(next);
    }
    chain
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_length_and_sizes() {
        let base = RgbaImage::new(8, 2);
        let sizes: Vec<_> = mip_chain(&base).iter().map(|l| l.dimensions()).collect();
        assert_eq!(sizes, vec![(8, 2), (4, 1), (2, 1), (1, 1)]);
    }

    #[test]
    fn box_filter_averages_a_checker_to_grey() {
        let base = RgbaImage::from_fn(4, 4, |x, y| {
            if (x + y) % 2 == 0 {
                image::Rgba([255, 255, 255, 255])
            } else {
                image::Rgba([0, 0, 0, 255])
            }
        });
        let level1 = downsample_box(&base);
        assert!(level1.pixels().all(|p| p.0 == [128, 128, 128, 255]));
    }
}
