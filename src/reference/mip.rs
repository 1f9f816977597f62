//! Mip chains built on the CPU by a 2×2 box filter.

use image::RgbaImage;

use super::colour::{linear_to_srgb, srgb_to_linear, unorm8, unorm8_to_f32};

/// Each destination texel's source texels along one axis with their coverage: the
/// destination texel `d` of `dst` covers source interval [d·src/dst, (d+1)·src/dst).
fn coverage(src: u32, dst: u32, d: u32) -> Vec<(u32, f64)> {
    let scale = f64::from(src) / f64::from(dst);
    let (lo, hi) = (f64::from(d) * scale, f64::from(d + 1) * scale);
    // `hi` can land a rounding error past the edge: never read beyond the last texel.
    (lo.floor() as u32..(hi.ceil() as u32).min(src))
        .map(|i| (i, hi.min(f64::from(i + 1)) - lo.max(f64::from(i))))
        .filter(|&(_, w)| w > 0.0)
        .collect()
}

fn downsample_with(level: &RgbaImage, decode: impl Fn(u8) -> f64, encode: impl Fn(f64) -> u8) -> RgbaImage {
    let (w, h) = level.dimensions();
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let area = f64::from(w) / f64::from(nw) * f64::from(h) / f64::from(nh);
    RgbaImage::from_fn(nw, nh, |x, y| {
        let mut sum = [0.0f64; 4];
        for (sy, wy) in coverage(h, nh, y) {
            for (sx, wx) in coverage(w, nw, x) {
                let texel = level.get_pixel(sx, sy).0;
                for c in 0..4 {
                    // Alpha is linear in every encoding.
                    let v = if c == 3 {
                        f64::from(texel[c]) / 255.0
                    } else {
                        decode(texel[c])
                    };
                    sum[c] += wx * wy * v;
                }
            }
        }
        image::Rgba(std::array::from_fn(|c| {
            let mean = sum[c] / area;
            if c == 3 { unorm8(mean as f32) } else { encode(mean) }
        }))
    })
}

/// The next mip level of UNORM data: each texel the mean of the source area it covers, with
/// partial texels weighted by coverage (a 2×2 average for even sizes; a 3×3 level becomes
/// the mean of all 9). A 1-texel side stays 1.
pub fn downsample_box(level: &RgbaImage) -> RgbaImage {
    downsample_with(level, |v| f64::from(v) / 255.0, |v| unorm8(v as f32))
}

/// [`downsample_box`] for sRGB-encoded colour: averaged in linear space.
pub fn downsample_box_srgb(level: &RgbaImage) -> RgbaImage {
    downsample_with(
        level,
        |v| f64::from(srgb_to_linear(unorm8_to_f32(v))),
        |v| unorm8(linear_to_srgb(v as f32)),
    )
}

/// [`downsample_box`] on RGBA values of any precision (`width * height * 4` of them, x
/// fastest), for 16-bit and float textures; `size` is (width, height, depth = 1).
pub fn downsample_f64(values: &[f64], size: (u32, u32, u32)) -> Vec<f64> {
    let (w, h, _) = size;
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let area = f64::from(w) / f64::from(nw) * f64::from(h) / f64::from(nh);
    let mut out = Vec::with_capacity((nw * nh * 4) as usize);
    for y in 0..nh {
        for x in 0..nw {
            let mut sum = [0.0f64; 4];
            for (sy, wy) in coverage(h, nh, y) {
                for (sx, wx) in coverage(w, nw, x) {
                    let at = ((sy * w + sx) * 4) as usize;
                    for (sum, v) in sum.iter_mut().zip(&values[at..at + 4]) {
                        *sum += wx * wy * v;
                    }
                }
            }
            out.extend(sum.map(|s| s / area));
        }
    }
    out
}

/// One level of a 3D RGBA8 texture: texels x fastest, then y, then z.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VolumeLevel {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Depth.
    pub depth: u32,
    /// RGBA8 bytes, `width * height * depth * 4` of them.
    pub texels: Vec<u8>,
}

/// The next mip level of a 3D UNORM texture: each texel the coverage-weighted mean of the
/// source volume it covers (as [`downsample_box`] in three dimensions).
pub fn downsample_volume(level: &VolumeLevel) -> VolumeLevel {
    let (w, h, d) = (level.width, level.height, level.depth);
    let (nw, nh, nd) = ((w / 2).max(1), (h / 2).max(1), (d / 2).max(1));
    let volume = f64::from(w) / f64::from(nw) * f64::from(h) / f64::from(nh) * f64::from(d) / f64::from(nd);
    let mut texels = Vec::with_capacity((nw * nh * nd * 4) as usize);
    for z in 0..nd {
        for y in 0..nh {
            for x in 0..nw {
                let mut sum = [0.0f64; 4];
                for (sz, wz) in coverage(d, nd, z) {
                    for (sy, wy) in coverage(h, nh, y) {
                        for (sx, wx) in coverage(w, nw, x) {
                            let at = (((sz * h + sy) * w + sx) * 4) as usize;
                            for (sum, &texel) in sum.iter_mut().zip(&level.texels[at..at + 4]) {
                                *sum += wx * wy * wz * f64::from(texel) / 255.0;
                            }
                        }
                    }
                }
                texels.extend(sum.map(|s| unorm8((s / volume) as f32)));
            }
        }
    }
    VolumeLevel {
        width: nw,
        height: nh,
        depth: nd,
        texels,
    }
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
    fn odd_sizes_average_every_covered_texel() {
        // 3x3 -> 1x1: the mean of all nine.
        let base = RgbaImage::from_fn(3, 3, |x, y| image::Rgba([(x * 3 + y) as u8 * 20, 0, 0, 255]));
        let mean = (0..9).map(|v| v * 20).sum::<u32>() as f32 / 9.0;
        assert_eq!(downsample_box(&base).get_pixel(0, 0)[0], mean.round() as u8);
        // 5 -> 2: the middle texel counts half for each side.
        let row = RgbaImage::from_fn(5, 1, |x, _| {
            image::Rgba([[0, 0, 100, 200, 200][x as usize], 0, 0, 255])
        });
        let half = downsample_box(&row);
        assert_eq!((half.get_pixel(0, 0)[0], half.get_pixel(1, 0)[0]), (20, 180));
    }

    #[test]
    fn volume_downsample_averages_all_covered_texels() {
        // 3x1x3 -> 1x1x1: the mean of all nine.
        let texels: Vec<u8> = (0..9u8).flat_map(|v| [v * 20, 0, 0, 255]).collect();
        let level = VolumeLevel {
            width: 3,
            height: 1,
            depth: 3,
            texels,
        };
        let next = downsample_volume(&level);
        assert_eq!((next.width, next.height, next.depth), (1, 1, 1));
        assert_eq!(next.texels[0], 80);
    }

    #[test]
    fn srgb_levels_average_in_linear_space() {
        let base = RgbaImage::from_fn(2, 1, |x, _| {
            if x == 0 {
                image::Rgba([0, 0, 0, 255])
            } else {
                image::Rgba([255, 255, 255, 255])
            }
        });
        // Linear mean 0.5 encodes to about 188, not 128.
        assert_eq!(downsample_box_srgb(&base).get_pixel(0, 0)[0], 188);
        assert_eq!(downsample_box(&base).get_pixel(0, 0)[0], 128);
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
