//! Image comparison with explicit tolerances, and the expected/actual/difference PNGs
//! written when a comparison fails.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use lightshow::error::Result;
use lightshow::output::write_png_atomic;

/// How far an actual image may stray from the expected one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tolerance {
    /// Largest per-channel difference (in 8-bit codes) a pixel may have and still match.
    pub max_channel_error: u8,
    /// How many compared pixels may exceed `max_channel_error`.
    pub max_outliers: usize,
}

impl Tolerance {
    /// Every compared pixel must be identical.
    pub const EXACT: Self = Self {
        max_channel_error: 0,
        max_outliers: 0,
    };

    /// Every compared pixel within `max_channel_error` codes per channel, no outliers.
    pub const fn within(max_channel_error: u8) -> Self {
        Self {
            max_channel_error,
            max_outliers: 0,
        }
    }
}

/// The result of comparing two images.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Comparison {
    /// Pixels compared (those the mask marks certain).
    pub compared: usize,
    /// Pixels left out because a conforming implementation may produce either value.
    pub uncertain: usize,
    /// Compared pixels with some channel over the tolerance.
    pub outliers: usize,
    /// Largest per-channel difference among compared pixels.
    pub max_channel_error: u8,
    /// The tolerance applied.
    pub tolerance: Tolerance,
}

impl Comparison {
    /// Whether the actual image is within tolerance.
    pub fn passed(&self) -> bool {
        self.outliers <= self.tolerance.max_outliers
    }
}

impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} compared pixels over {} codes (allowed {}), max channel error {}, {} uncertain pixels skipped",
            self.outliers,
            self.compared,
            self.tolerance.max_channel_error,
            self.tolerance.max_outliers,
            self.max_channel_error,
            self.uncertain
        )
    }
}

/// Compares `actual` with `expected` where `certain` (if given) is true.
///
/// # Panics
/// If the sizes differ: that is a bug in the caller, not a driver result.
pub fn compare(
    expected: &RgbaImage,
    actual: &RgbaImage,
    certain: Option<&[bool]>,
    tolerance: Tolerance,
) -> Comparison {
    compare_within(expected, expected, actual, certain, tolerance)
}

/// How far `value` lies outside `lo..=hi`.
fn outside(lo: u8, hi: u8, value: u8) -> u8 {
    if value < lo {
        lo - value
    } else {
        value.saturating_sub(hi)
    }
}

/// Compares `actual` against per-pixel, per-channel bounds `lo..=hi` (every result a
/// conforming device may produce) where `certain` (if given) is true.
///
/// # Panics
/// If the sizes differ.
pub fn compare_within(
    lo: &RgbaImage,
    hi: &RgbaImage,
    actual: &RgbaImage,
    certain: Option<&[bool]>,
    tolerance: Tolerance,
) -> Comparison {
    assert_eq!(
        lo.dimensions(),
        actual.dimensions(),
        "compared images differ in size"
    );
    assert_eq!(
        hi.dimensions(),
        actual.dimensions(),
        "compared images differ in size"
    );
    let mut result = Comparison {
        compared: 0,
        uncertain: 0,
        outliers: 0,
        max_channel_error: 0,
        tolerance,
    };
    for (i, ((l, h), a)) in lo.pixels().zip(hi.pixels()).zip(actual.pixels()).enumerate() {
        if certain.is_some_and(|c| !c[i]) {
            result.uncertain += 1;
            continue;
        }
        result.compared += 1;
        let error = (0..4).map(|c| outside(l[c], h[c], a[c])).max().unwrap_or(0);
        result.max_channel_error = result.max_channel_error.max(error);
        if error > tolerance.max_channel_error {
            result.outliers += 1;
        }
    }
    result
}

/// A compared pixel over the tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outlier {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// How many codes the worst channel lies outside the allowed range.
    pub error: u8,
}

/// Every compared pixel of `actual` over `tolerance` against the bounds `lo..=hi`, in row
/// order (what [`compare_within`] counts as outliers).
pub fn outliers_within(
    lo: &RgbaImage,
    hi: &RgbaImage,
    actual: &RgbaImage,
    certain: Option<&[bool]>,
    tolerance: Tolerance,
) -> Vec<Outlier> {
    let width = actual.width();
    lo.pixels()
        .zip(hi.pixels())
        .zip(actual.pixels())
        .enumerate()
        .filter(|(i, _)| certain.is_none_or(|c| c[*i]))
        .filter_map(|(i, ((l, h), a))| {
            let error = (0..4).map(|c| outside(l[c], h[c], a[c])).max().unwrap_or(0);
            (error > tolerance.max_channel_error).then_some(Outlier {
                x: i as u32 % width,
                y: i as u32 / width,
                error,
            })
        })
        .collect()
}

/// Where and how large the outliers are, in a line: their count, bounding box and largest
/// error.
pub fn describe_outliers(outliers: &[Outlier]) -> String {
    let Some(first) = outliers.first() else {
        return "no pixels over tolerance".into();
    };
    let (mut x0, mut x1, mut y0, mut y1, mut worst) = (first.x, first.x, first.y, first.y, 0);
    for o in outliers {
        (x0, x1, y0, y1) = (x0.min(o.x), x1.max(o.x), y0.min(o.y), y1.max(o.y));
        worst = worst.max(o.error);
    }
    format!(
        "{} pixel(s) over tolerance in x {x0}..={x1}, y {y0}..={y1}, up to {worst} codes outside the allowed range",
        outliers.len()
    )
}

/// A difference image: black where equal, the absolute difference scaled ×4 elsewhere,
/// pure red where a pixel is over tolerance, dark blue where the pixel was not compared.
pub fn difference_image(
    expected: &RgbaImage,
    actual: &RgbaImage,
    certain: Option<&[bool]>,
    tolerance: Tolerance,
) -> RgbaImage {
    difference_within(expected, expected, actual, certain, tolerance)
}

/// [`difference_image`] against bounds: the distance outside `lo..=hi`, scaled ×4; red over
/// tolerance (the error mask); dark blue where not compared.
pub fn difference_within(
    lo: &RgbaImage,
    hi: &RgbaImage,
    actual: &RgbaImage,
    certain: Option<&[bool]>,
    tolerance: Tolerance,
) -> RgbaImage {
    let width = actual.width();
    RgbaImage::from_fn(width, actual.height(), |x, y| {
        let i = (y * width + x) as usize;
        if certain.is_some_and(|c| !c[i]) {
            return image::Rgba([0, 0, 96, 255]);
        }
        let (l, h, a) = (
            lo.get_pixel(x, y).0,
            hi.get_pixel(x, y).0,
            actual.get_pixel(x, y).0,
        );
        let d = [0, 1, 2, 3].map(|c| outside(l[c], h[c], a[c]));
        if d.iter().any(|&d| d > tolerance.max_channel_error) {
            image::Rgba([255, 0, 0, 255])
        } else {
            image::Rgba([
                d[0].saturating_mul(4),
                d[1].saturating_mul(4),
                d[2].saturating_mul(4),
                255,
            ])
        }
    })
}

/// Paths of the images written for a failed comparison.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Artifacts {
    /// What the reference expected.
    pub expected: PathBuf,
    /// What the device produced.
    pub actual: PathBuf,
    /// [`difference_image`] of the two.
    pub difference: PathBuf,
}

impl std::fmt::Display for Artifacts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "expected {}, actual {}, difference {}",
            self.expected.display(),
            self.actual.display(),
            self.difference.display()
        )
    }
}

/// Writes `expected.png`, `actual.png` and `difference.png` into `dir` (created if needed).
/// `difference` is the image to store as the difference (see [`difference_image`]).
pub fn write_artifacts(
    dir: &Path,
    expected: &RgbaImage,
    actual: &RgbaImage,
    difference: &RgbaImage,
) -> Result<Artifacts> {
    std::fs::create_dir_all(dir).map_err(|source| lightshow::Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let artifacts = Artifacts {
        expected: dir.join("expected.png"),
        actual: dir.join("actual.png"),
        difference: dir.join("difference.png"),
    };
    write_png_atomic(&artifacts.expected, expected)?;
    write_png_atomic(&artifacts.actual, actual)?;
    write_png_atomic(&artifacts.difference, difference)?;
    Ok(artifacts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(v: u8) -> RgbaImage {
        RgbaImage::from_pixel(4, 4, image::Rgba([v, v, v, 255]))
    }

    #[test]
    fn tolerance_and_outliers() {
        let mut actual = solid(100);
        actual.put_pixel(0, 0, image::Rgba([103, 100, 100, 255]));
        actual.put_pixel(1, 0, image::Rgba([110, 100, 100, 255]));
        let tol = Tolerance {
            max_channel_error: 3,
            max_outliers: 1,
        };
        let c = compare(&solid(100), &actual, None, tol);
        assert_eq!((c.compared, c.outliers, c.max_channel_error), (16, 1, 10));
        assert!(c.passed());
        let c = compare(&solid(100), &actual, None, Tolerance::EXACT);
        assert_eq!(c.outliers, 2);
        assert!(!c.passed());
    }

    #[test]
    fn mask_skips_uncertain_pixels() {
        let mut actual = solid(0);
        actual.put_pixel(3, 3, image::Rgba([255, 255, 255, 255]));
        let mut certain = vec![true; 16];
        certain[15] = false;
        let c = compare(&solid(0), &actual, Some(&certain), Tolerance::EXACT);
        assert_eq!((c.compared, c.uncertain, c.outliers), (15, 1, 0));
        let diff = difference_image(&solid(0), &actual, Some(&certain), Tolerance::EXACT);
        assert_eq!(diff.get_pixel(3, 3).0, [0, 0, 96, 255]);
    }

    #[test]
    fn outliers_are_listed_where_they_are() {
        let mut actual = solid(100);
        actual.put_pixel(2, 1, image::Rgba([90, 100, 100, 255]));
        actual.put_pixel(3, 3, image::Rgba([101, 100, 100, 255]));
        let tol = Tolerance {
            max_channel_error: 1,
            max_outliers: 0,
        };
        let found = outliers_within(&solid(100), &solid(100), &actual, None, tol);
        assert_eq!(
            found,
            vec![Outlier {
                x: 2,
                y: 1,
                error: 10
            }]
        );
        assert_eq!(compare(&solid(100), &actual, None, tol).outliers, found.len());
    }
}
