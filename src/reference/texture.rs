//! Texture sampling on the CPU, the way the Vulkan spec (chapter "Texel Filtering" and
//! "Level-of-Detail Operation") defines it, with the chapter's nearest and bilinear formulas:
//! texel fetch under every address mode, nearest, bilinear and trilinear filtering, and mip
//! level selection from the texture-coordinate derivatives.

use image::RgbaImage;

use super::colour::unorm8_to_f32;
use crate::sampling::{AddressMode, Filter, MipMode, SamplerDesc};

/// RGBA in 0..1.
pub type Rgba = [f32; 4];

/// One mip level as float texels.
#[derive(Debug, Clone, PartialEq)]
pub struct TextureLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    texels: Vec<Rgba>,
}

impl TextureLevel {
    /// The level's texels from UNORM RGBA8.
    pub fn from_rgba8(image: &RgbaImage) -> Self {
        let texels = image.pixels().map(|p| p.0.map(unorm8_to_f32)).collect();
        Self {
            width: image.width(),
            height: image.height(),
            texels,
        }
    }

    /// A level of float texels, row-major.
    pub fn from_texels(width: u32, height: u32, texels: Vec<Rgba>) -> Self {
        assert_eq!(texels.len(), (width * height) as usize, "texel count");
        Self {
            width,
            height,
            texels,
        }
    }

    fn at(&self, i: u32, j: u32) -> Rgba {
        self.texels[(j * self.width + i) as usize]
    }
}

/// Where integer texel coordinate `i` lands in a level `size` texels wide, or `None` for
/// the border (Vulkan spec, "Wrapping Operation").
pub fn wrap(i: i64, size: u32, mode: AddressMode) -> Option<u32> {
    let size = i64::from(size);
    let wrapped = match mode {
        AddressMode::Repeat => i.rem_euclid(size),
        AddressMode::MirroredRepeat => {
            let t = i.rem_euclid(2 * size);
            if t >= size { 2 * size - 1 - t } else { t }
        }
        AddressMode::ClampToEdge => i.clamp(0, size - 1),
        AddressMode::ClampToBorder => {
            if !(0..size).contains(&i) {
                return None;
            }
            i
        }
    };
    Some(wrapped as u32)
}

/// The texel at integer coordinates (i, j) after wrapping, or the border colour.
pub fn texel(level: &TextureLevel, i: i64, j: i64, desc: &SamplerDesc) -> Rgba {
    match (
        wrap(i, level.width, desc.address[0]),
        wrap(j, level.height, desc.address[1]),
    ) {
        (Some(i), Some(j)) => level.at(i, j),
        _ => desc.border.rgba(),
    }
}

/// Nearest: the texel whose square contains (u, v): (⌊u·w⌋, ⌊v·h⌋).
pub fn sample_nearest(level: &TextureLevel, u: f32, v: f32, desc: &SamplerDesc) -> Rgba {
    let i = (f64::from(u) * f64::from(level.width)).floor() as i64;
    let j = (f64::from(v) * f64::from(level.height)).floor() as i64;
    texel(level, i, j, desc)
}

/// Bilinear: with texel centres at half-integers, (s, t) the fractional position between
/// the four surrounding texels T, `c1 = T(i,j) + s(T(i+1,j) − T(i,j))`,
/// `c2 = T(i,j+1) + s(T(i+1,j+1) − T(i,j+1))`, `c = c1 + t(c2 − c1)`.
pub fn sample_bilinear(level: &TextureLevel, u: f32, v: f32, desc: &SamplerDesc) -> Rgba {
    let x = f64::from(u) * f64::from(level.width) - 0.5;
    let y = f64::from(v) * f64::from(level.height) - 0.5;
    let (i, j) = (x.floor() as i64, y.floor() as i64);
    let (s, t) = ((x - x.floor()) as f32, (y - y.floor()) as f32);
    let (t00, t10) = (texel(level, i, j, desc), texel(level, i + 1, j, desc));
    let (t01, t11) = (texel(level, i, j + 1, desc), texel(level, i + 1, j + 1, desc));
    std::array::from_fn(|c| {
        let c1 = t00[c] + s * (t10[c] - t00[c]);
        let c2 = t01[c] + s * (t11[c] - t01[c]);
        c1 + t * (c2 - c1)
    })
}

/// The scale factor ρ: the longer of the two screen-axis footprints in texels,
/// `max(|(∂u/∂x·w, ∂v/∂x·h)|, |(∂u/∂y·w, ∂v/∂y·h)|)`.
pub fn scale_factor(du_dx: f32, dv_dx: f32, du_dy: f32, dv_dy: f32, width: u32, height: u32) -> f32 {
    let (w, h) = (width as f32, height as f32);
    (du_dx * w).hypot(dv_dx * h).max((du_dy * w).hypot(dv_dy * h))
}

/// The bounds Vulkan allows an implementation's ρ to lie in, given the derivatives:
/// `max(m_u, m_v) ≤ ρ ≤ m_u + m_v` with `m_u = max(|∂u/∂x|, |∂u/∂y|)·w` and likewise `m_v`,
/// widened to include the exact [`scale_factor`].
pub fn scale_factor_bounds(
    du_dx: f32,
    dv_dx: f32,
    du_dy: f32,
    dv_dy: f32,
    width: u32,
    height: u32,
) -> (f32, f32) {
    let m_u = du_dx.abs().max(du_dy.abs()) * width as f32;
    let m_v = dv_dx.abs().max(dv_dy.abs()) * height as f32;
    let exact = scale_factor(du_dx, dv_dx, du_dy, dv_dy, width, height);
    (m_u.max(m_v).min(exact), (m_u + m_v).max(exact))
}

/// λ from ρ: `log2(ρ) + bias`, clamped to the sampler's LOD range (and to 0.25 without
/// mips, as lightshow's samplers do).
pub fn lod(rho: f32, desc: &SamplerDesc) -> f32 {
    clamp_lod(rho.log2() + desc.lod_bias, desc)
}

/// A λ already biased, clamped as [`lod`] does.
pub fn clamp_lod(lambda: f32, desc: &SamplerDesc) -> f32 {
    let max = if desc.mip_mode == MipMode::None {
        desc.max_lod.min(0.25)
    } else {
        desc.max_lod
    };
    lambda.clamp(desc.min_lod, max.max(desc.min_lod))
}

fn filter_level(level: &TextureLevel, u: f32, v: f32, filter: Filter, desc: &SamplerDesc) -> Rgba {
    match filter {
        Filter::Nearest => sample_nearest(level, u, v, desc),
        Filter::Linear => sample_bilinear(level, u, v, desc),
    }
}

/// The chapter's rule: a new level each time the texel-to-pixel ratio doubles, level =
/// log2(ratio), its integer part picking the level (clamped to the chain). Vulkan's nearest
/// mip selection rounds λ instead (see [`levels_for_lod`]), so it switches half a level
/// earlier; lightshow samples the Vulkan way and keeps this for comparison and teaching.
pub fn chapter_mip_level(texels_per_pixel: f32, level_count: usize) -> usize {
    (texels_per_pixel.max(1.0).log2().floor() as usize).min(level_count - 1)
}

/// The levels a λ reads, with their weights (Vulkan spec, "Mipmapping"): one level for
/// nearest (d = ⌈d′ + ½⌉ − 1) or no mips, two blended by the fraction of d′ for linear.
pub fn levels_for_lod(lambda: f32, level_count: usize, mip_mode: MipMode) -> Vec<(usize, f32)> {
    let q = (level_count - 1) as f32;
    let d = lambda.clamp(0.0, q);
    match mip_mode {
        MipMode::None => vec![(0, 1.0)],
        MipMode::Nearest => vec![(((d + 0.5).ceil() - 1.0).max(0.0) as usize, 1.0)],
        MipMode::Linear => {
            let hi = d.floor();
            let delta = d - hi;
            let lo = (hi + 1.0).min(q);
            if delta == 0.0 || lo == hi {
                vec![(hi as usize, 1.0)]
            } else {
                vec![(hi as usize, 1.0 - delta), (lo as usize, delta)]
            }
        }
    }
}

/// Samples a mip chain at (u, v) with level of detail `lambda` (already biased and clamped):
/// the magnification filter where λ ≤ 0, the minification filter elsewhere.
pub fn sample(chain: &[TextureLevel], u: f32, v: f32, lambda: f32, desc: &SamplerDesc) -> Rgba {
    let filter = if lambda <= 0.0 {
        desc.mag_filter
    } else {
        desc.min_filter
    };
    let mut out = [0.0; 4];
    for (level, weight) in levels_for_lod(lambda, chain.len(), desc.mip_mode) {
        let c = filter_level(&chain[level], u, v, filter, desc);
        for (o, c) in out.iter_mut().zip(c) {
            *o += weight * c;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::BorderColour;

    fn ramp(width: u32, height: u32) -> TextureLevel {
        TextureLevel::from_rgba8(&RgbaImage::from_fn(width, height, |x, y| {
            image::Rgba([(x * 10) as u8, (y * 10) as u8, 0, 255])
        }))
    }

    #[test]
    fn wrap_modes() {
        let modes = |i| {
            [
                AddressMode::Repeat,
                AddressMode::MirroredRepeat,
                AddressMode::ClampToEdge,
                AddressMode::ClampToBorder,
            ]
            .map(|m| wrap(i, 4, m))
        };
        assert_eq!(modes(-1), [Some(3), Some(0), Some(0), None]);
        assert_eq!(modes(4), [Some(0), Some(3), Some(3), None]);
        assert_eq!(modes(6), [Some(2), Some(1), Some(3), None]);
        assert_eq!(modes(-5), [Some(3), Some(3), Some(0), None]);
    }

    #[test]
    fn bilinear_at_texel_centres_is_the_texel_and_halfway_is_the_mean() {
        let level = ramp(4, 4);
        let desc = SamplerDesc::BILINEAR.with_address(AddressMode::ClampToEdge);
        let centre = sample_bilinear(&level, 1.5 / 4.0, 2.5 / 4.0, &desc);
        assert_eq!(centre, level.at(1, 2));
        let between = sample_bilinear(&level, 2.0 / 4.0, 2.5 / 4.0, &desc);
        assert!((between[0] - (level.at(1, 2)[0] + level.at(2, 2)[0]) / 2.0).abs() < 1e-6);
    }

    #[test]
    fn bilinear_weights_sum_to_one() {
        // A constant texture stays constant wherever it is sampled.
        let level = TextureLevel::from_rgba8(&RgbaImage::from_pixel(5, 3, image::Rgba([200, 100, 50, 255])));
        for k in 0..50 {
            let (u, v) = (k as f32 * 0.037 - 0.3, k as f32 * 0.051 - 0.7);
            let c = sample_bilinear(&level, u, v, &SamplerDesc::BILINEAR);
            assert!(
                (c[0] - 200.0 / 255.0).abs() < 1e-5 && (c[3] - 1.0).abs() < 1e-5,
                "{c:?} at {u},{v}"
            );
        }
    }

    #[test]
    fn border_colour_outside() {
        let level = ramp(4, 4);
        let desc = SamplerDesc {
            border: BorderColour::OpaqueWhite,
            ..SamplerDesc::NEAREST.with_address(AddressMode::ClampToBorder)
        };
        assert_eq!(sample_nearest(&level, 1.2, 0.5, &desc), [1.0; 4]);
        assert_eq!(sample_nearest(&level, 0.3, 0.5, &desc), level.at(1, 2));
    }

    #[test]
    fn chapter_rule_truncates_where_vulkan_rounds() {
        assert_eq!(
            [1.0, 1.9, 2.0, 3.9, 4.0, 1000.0].map(|r| chapter_mip_level(r, 6)),
            [0, 0, 1, 1, 2, 5]
        );
        // At a ratio of 1.5 (λ ≈ 0.58) Vulkan's nearest mode already reads level 1.
        assert_eq!(levels_for_lod(1.5f32.log2(), 6, MipMode::Nearest), vec![(1, 1.0)]);
        assert_eq!(chapter_mip_level(1.5, 6), 0);
    }

    #[test]
    fn lod_doubles_per_level_and_levels_are_chosen_per_spec() {
        let one_to_one = scale_factor(1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0, 64, 64);
        assert!((one_to_one - 1.0).abs() < 1e-6);
        assert!((lod(4.0, &SamplerDesc::TRILINEAR) - 2.0).abs() < 1e-6);
        assert_eq!(
            levels_for_lod(1.25, 7, MipMode::Linear),
            vec![(1, 0.75), (2, 0.25)]
        );
        assert_eq!(levels_for_lod(1.49, 7, MipMode::Nearest), vec![(1, 1.0)]);
        assert_eq!(levels_for_lod(1.51, 7, MipMode::Nearest), vec![(2, 1.0)]);
        assert_eq!(levels_for_lod(9.0, 7, MipMode::Linear), vec![(6, 1.0)]);
        assert_eq!(
            clamp_lod(3.0, &SamplerDesc::BILINEAR),
            0.25,
            "no mips: λ stays at 0.25"
        );
        let (lo, hi) = scale_factor_bounds(0.5, 0.5, 0.0, 0.0, 1, 1);
        assert!(lo <= 0.5f32.hypot(0.5) && 0.5f32.hypot(0.5) <= hi);
    }
}

/// A 3D texture level as float texels, x fastest, then y, then z.
#[derive(Debug, Clone, PartialEq)]
pub struct Volume {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Depth.
    pub depth: u32,
    texels: Vec<Rgba>,
}

impl Volume {
    /// A volume from a function of the integer texel position.
    pub fn from_fn(width: u32, height: u32, depth: u32, f: impl Fn(u32, u32, u32) -> [u8; 4]) -> Self {
        let mut texels = Vec::with_capacity((width * height * depth) as usize);
        for z in 0..depth {
            for y in 0..height {
                for x in 0..width {
                    texels.push(f(x, y, z).map(unorm8_to_f32));
                }
            }
        }
        Self {
            width,
            height,
            depth,
            texels,
        }
    }

    /// The texels as RGBA8 bytes, in upload order.
    pub fn to_rgba8_bytes(&self) -> Vec<u8> {
        self.texels
            .iter()
            .flat_map(|t| t.map(super::colour::unorm8))
            .collect()
    }

    fn texel(&self, i: i64, j: i64, k: i64, desc: &SamplerDesc) -> Rgba {
        match (
            wrap(i, self.width, desc.address[0]),
            wrap(j, self.height, desc.address[1]),
            wrap(k, self.depth, desc.address[2]),
        ) {
            (Some(i), Some(j), Some(k)) => self.texels[((k * self.height + j) * self.width + i) as usize],
            _ => desc.border.rgba(),
        }
    }

    /// Linear filtering in 3D: the 8 texels around (u, v, w), weighted by their distances
    /// (bilinear in two slices, blended by the third fraction).
    pub fn sample_linear(&self, u: f32, v: f32, w: f32, desc: &SamplerDesc) -> Rgba {
        let coord = |c: f32, size: u32| {
            let x = f64::from(c) * f64::from(size) - 0.5;
            (x.floor() as i64, (x - x.floor()) as f32)
        };
        let ((i, a), (j, b), (k, c)) = (coord(u, self.width), coord(v, self.height), coord(w, self.depth));
        let mut out = [0.0; 4];
        for (dk, wk) in [(0, 1.0 - c), (1, c)] {
            for (dj, wj) in [(0, 1.0 - b), (1, b)] {
                for (di, wi) in [(0, 1.0 - a), (1, a)] {
                    let t = self.texel(i + di, j + dj, k + dk, desc);
                    for ch in 0..4 {
                        out[ch] += wi * wj * wk * t[ch];
                    }
                }
            }
        }
        out
    }
}

/// The cube face a direction selects and the face coordinates (s, t) in 0..1, per the
/// Vulkan spec's cube map face selection table (faces +X, −X, +Y, −Y, +Z, −Z are 0..5).
/// Returns `None` where two axes tie for major: implementations may pick either face.
pub fn cube_face(direction: glam::Vec3) -> Option<(usize, f32, f32)> {
    let a = direction.abs();
    let (face, sc, tc, ma) = if a.x > a.y && a.x > a.z {
        if direction.x > 0.0 {
            (0, -direction.z, -direction.y, a.x)
        } else {
            (1, direction.z, -direction.y, a.x)
        }
    } else if a.y > a.x && a.y > a.z {
        if direction.y > 0.0 {
            (2, direction.x, direction.z, a.y)
        } else {
            (3, direction.x, -direction.z, a.y)
        }
    } else if a.z > a.x && a.z > a.y {
        if direction.z > 0.0 {
            (4, direction.x, -direction.y, a.z)
        } else {
            (5, -direction.x, -direction.y, a.z)
        }
    } else {
        return None;
    };
    Some((face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)))
}

/// The array layer a layer coordinate selects: round to nearest even, clamped (Vulkan spec,
/// "Cube Map Face Selection and Transformations" / layer selection).
pub fn array_layer(r: f32, layers: u32) -> u32 {
    (r.round_ties_even().max(0.0) as u32).min(layers - 1)
}

#[cfg(test)]
mod shape_tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn cube_faces_follow_the_spec_table() {
        assert_eq!(cube_face(Vec3::X).map(|f| f.0), Some(0));
        assert_eq!(cube_face(-Vec3::Z).map(|f| f.0), Some(5));
        // +X face: s runs along −z, t along −y.
        let (_, s, t) = cube_face(Vec3::new(1.0, -0.5, -0.5)).unwrap();
        assert!((s - 0.75).abs() < 1e-6 && (t - 0.75).abs() < 1e-6);
        // +Y face: s along +x, t along +z.
        let (face, s, t) = cube_face(Vec3::new(0.5, 1.0, -0.5)).unwrap();
        assert_eq!(face, 2);
        assert!((s - 0.75).abs() < 1e-6 && (t - 0.25).abs() < 1e-6);
        assert_eq!(
            cube_face(Vec3::new(1.0, 1.0, 0.0)),
            None,
            "a tie may go either way"
        );
    }

    #[test]
    fn layers_round_to_nearest_even_and_clamp() {
        assert_eq!(
            [
                array_layer(1.3, 4),
                array_layer(2.5, 4),
                array_layer(3.5, 4),
                array_layer(9.0, 4),
                array_layer(-2.0, 4)
            ],
            [1, 2, 3, 3, 0]
        );
    }

    #[test]
    fn volume_linear_at_centres_and_between() {
        let v = Volume::from_fn(2, 2, 2, |x, y, z| {
            [(x * 200) as u8, (y * 200) as u8, (z * 200) as u8, 255]
        });
        let desc = SamplerDesc::BILINEAR.with_address(AddressMode::ClampToEdge);
        let centre = v.sample_linear(0.25, 0.25, 0.75, &desc);
        assert_eq!(centre, [0.0, 0.0, 200.0 / 255.0, 1.0]);
        let middle = v.sample_linear(0.5, 0.5, 0.5, &desc);
        assert!(middle[..3].iter().all(|&c| (c - 100.0 / 255.0).abs() < 1e-6));
    }
}
