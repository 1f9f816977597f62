//! Random texture lookups: a random texture (size from 1×1 to 20×20, NPOT and 1×N among
//! them, UNORM or sRGB, full mip chain) on a random quad under a random perspective, with
//! random texture coordinates and a random sampler, verified against the per-pixel lookup
//! bounds of [`crate::texture_verify`], the verifier the fixed sampler cases use.

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use image::RgbaImage;
use proptest::prelude::*;
use serde::{Deserialize, Serialize};

use crate::CaseOutput;
use crate::Result;
use crate::renderers::{TexturedDraw, TexturedQuadRenderer, UvMapping};
use crate::texture_cases::LOOKUP_TOLERANCE_CODES;
use crate::texture_verify::{LookupOutput, LookupPrecision, QuadScene, textured_quad_bounds};
use lightshow::gpu::{Format, GpuContext, Sampler};
use lightshow::reference::colour::{srgb_to_linear, unorm8_to_f32};
use lightshow::reference::mip::mip_chain;
use lightshow::reference::raster::TexturedQuad;
use lightshow::reference::texture::TextureLevel;
use lightshow::render::{OffscreenTarget, upload_levels};
use lightshow::sampling::{AddressMode, BorderColour, Filter, MipMode, SamplerDesc};

/// The target every lookup case renders into.
pub const SIZE: (u32, u32) = (32, 24);
const CLEAR: [u8; 4] = [20, 24, 40, 255];

#[derive(Serialize, Deserialize)]
#[serde(remote = "Filter", rename_all = "snake_case")]
enum FilterDef {
    Nearest,
    Linear,
}

#[derive(Serialize, Deserialize)]
#[serde(remote = "MipMode", rename_all = "snake_case")]
enum MipModeDef {
    None,
    Nearest,
    Linear,
}

#[derive(Serialize, Deserialize)]
#[serde(remote = "AddressMode", rename_all = "snake_case")]
enum AddressModeDef {
    Repeat,
    MirroredRepeat,
    ClampToEdge,
    ClampToBorder,
}

#[derive(Serialize, Deserialize)]
#[serde(remote = "BorderColour", rename_all = "snake_case")]
enum BorderColourDef {
    TransparentBlack,
    OpaqueBlack,
    OpaqueWhite,
}

/// The texture's storage format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TexelFormat {
    /// `R8G8B8A8_UNORM`.
    Unorm,
    /// `R8G8B8A8_SRGB`: colour decoded to linear before filtering, alpha not.
    Srgb,
}

/// One random lookup case: every parameter, so that a reproducer file holds all of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SamplerCase {
    /// Texture width in texels.
    pub width: u32,
    /// Texture height in texels.
    pub height: u32,
    /// Seeds the texel colours (hashed per texel).
    pub texels: u64,
    /// Storage format.
    pub format: TexelFormat,
    /// Magnification filter.
    #[serde(with = "FilterDef")]
    pub mag_filter: Filter,
    /// Minification filter.
    #[serde(with = "FilterDef")]
    pub min_filter: Filter,
    /// Mip mode.
    #[serde(with = "MipModeDef")]
    pub mip_mode: MipMode,
    /// Addressing of u.
    #[serde(with = "AddressModeDef")]
    pub address_u: AddressMode,
    /// Addressing of v.
    #[serde(with = "AddressModeDef")]
    pub address_v: AddressMode,
    /// Border colour.
    #[serde(with = "BorderColourDef")]
    pub border: BorderColour,
    /// Added to λ.
    pub lod_bias: f32,
    /// Lowest λ.
    pub min_lod: f32,
    /// How far above `min_lod` the highest λ is; `None`: no upper clamp.
    pub lod_range: Option<f32>,
    /// Perspective-correct (or affine, through uv·w) interpolation.
    pub perspective: bool,
    /// The quad's centre in front of a 60° camera at the origin looking down −z (x, y, and
    /// the distance beyond the least that keeps it in front).
    pub centre: [f32; 3],
    /// Half the quad's side.
    pub half_size: f32,
    /// The quad's rotation: yaw, pitch and roll in degrees.
    pub angles: [f32; 3],
    /// Texture coordinates at the quad's first corner.
    pub uv_origin: [f32; 2],
    /// Texture coordinates added along the quad's two sides.
    pub uv_axes: [[f32; 2]; 2],
}

fn filter() -> impl Strategy<Value = Filter> {
    prop_oneof![Just(Filter::Nearest), Just(Filter::Linear)]
}

fn address() -> impl Strategy<Value = AddressMode> {
    prop_oneof![
        Just(AddressMode::Repeat),
        Just(AddressMode::MirroredRepeat),
        Just(AddressMode::ClampToEdge),
        Just(AddressMode::ClampToBorder),
    ]
}

/// Steps of 1/16: exact in binary, so a reproducer file rereads the same value.
fn sixteenths(lo: i32, hi: i32) -> impl Strategy<Value = f32> {
    (lo * 16..=hi * 16).prop_map(|k| k as f32 / 16.0)
}

/// Every parameter at random; each shrinks toward the simplest (1×1, nearest, repeat, no
/// bias, a facing quad).
pub fn strategy() -> impl Strategy<Value = SamplerCase> {
    let texture = (
        1u32..=20,
        1u32..=20,
        any::<u64>(),
        prop_oneof![Just(TexelFormat::Unorm), Just(TexelFormat::Srgb)],
    );
    let sampler = (
        filter(),
        filter(),
        prop_oneof![Just(MipMode::None), Just(MipMode::Nearest), Just(MipMode::Linear)],
        address(),
        address(),
        prop_oneof![
            Just(BorderColour::OpaqueBlack),
            Just(BorderColour::TransparentBlack),
            Just(BorderColour::OpaqueWhite)
        ],
        // ±2: the least maxSamplerLodBias the spec lets a device have.
        sixteenths(-2, 2),
        sixteenths(0, 4),
        proptest::option::of(sixteenths(0, 4)),
    );
    let geometry = (
        any::<bool>().prop_map(|b| !b),
        (sixteenths(-1, 1), sixteenths(-1, 1), sixteenths(0, 2)),
        (8..=40i32).prop_map(|k| k as f32 / 16.0),
        (sixteenths(-70, 70), sixteenths(-70, 70), sixteenths(-180, 180)),
        (sixteenths(-2, 2), sixteenths(-2, 2)),
        (
            sixteenths(-6, 6),
            sixteenths(-6, 6),
            sixteenths(-6, 6),
            sixteenths(-6, 6),
        ),
    );
    (texture, sampler, geometry).prop_map(|(t, s, g)| SamplerCase {
        width: t.0,
        height: t.1,
        texels: t.2,
        format: t.3,
        mag_filter: s.0,
        min_filter: s.1,
        mip_mode: s.2,
        address_u: s.3,
        address_v: s.4,
        border: s.5,
        lod_bias: s.6,
        min_lod: s.7,
        lod_range: s.8,
        perspective: g.0,
        centre: [g.1.0, g.1.1, g.1.2],
        half_size: g.2,
        angles: [g.3.0, g.3.1, g.3.2],
        uv_origin: [g.4.0, g.4.1],
        uv_axes: [[g.5.0, g.5.1], [g.5.2, g.5.3]],
    })
}

impl SamplerCase {
    /// The sampler it describes.
    pub fn desc(&self) -> SamplerDesc {
        SamplerDesc {
            mag_filter: self.mag_filter,
            min_filter: self.min_filter,
            mip_mode: self.mip_mode,
            max_anisotropy: 1.0,
            address: [self.address_u, self.address_v, AddressMode::Repeat],
            border: self.border,
            lod_bias: self.lod_bias,
            min_lod: self.min_lod,
            max_lod: self.lod_range.map_or(f32::MAX, |r| self.min_lod + r),
        }
    }

    /// Level 0: each texel's colour and alpha hashed from its position and the seed.
    pub fn base(&self) -> RgbaImage {
        RgbaImage::from_fn(self.width, self.height, |x, y| {
            let mut h = self.texels ^ (u64::from(x) << 32 | u64::from(y)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            h ^= h >> 31;
            h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
            h ^= h >> 29;
            image::Rgba(h.to_le_bytes()[..4].try_into().expect("four bytes"))
        })
    }

    /// The quad in clip space with its texture coordinates.
    pub fn quad(&self) -> TexturedQuad {
        let [yaw, pitch, roll] = self.angles.map(f32::to_radians);
        let rotation = Quat::from_euler(glam::EulerRot::YXZ, yaw, pitch, roll);
        // |R·(±s, ±s, 0)| ≤ s·√2 < 1.5·s: every corner stays at least 0.2 in front.
        let distance = 0.2 + 1.5 * self.half_size + self.centre[2];
        let centre = Vec3::new(self.centre[0], self.centre[1], -distance);
        let projection = glam::camera::rh::proj::vulkan::perspective(
            60f32.to_radians(),
            SIZE.0 as f32 / SIZE.1 as f32,
            0.1,
            100.0,
        );
        let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let s = self.half_size;
        let model = Mat4::from_rotation_translation(rotation, centre);
        let [o, a, b] = [self.uv_origin, self.uv_axes[0], self.uv_axes[1]].map(Vec2::from);
        TexturedQuad {
            clip: corners.map(|(x, y)| {
                projection * model * Vec4::new((2.0 * x - 1.0) * s, (2.0 * y - 1.0) * s, 0.0, 1.0)
            }),
            uv: corners.map(|(x, y)| o + a * x + b * y),
        }
    }
}

/// The pipelines lookup cases share.
pub struct SamplerRig {
    renderer: TexturedQuadRenderer,
    target: OffscreenTarget,
}

impl SamplerRig {
    /// Creates the pipelines and the target.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            renderer: TexturedQuadRenderer::new(ctx)?,
            target: OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?,
        })
    }

    /// Renders `case` and builds its bounds.
    pub fn run(&self, ctx: &GpuContext, case: &SamplerCase) -> Result<CaseOutput> {
        let chain = mip_chain(&case.base());
        let (format, decode): (Format, fn(u8) -> f32) = match case.format {
            TexelFormat::Unorm => (Format::Rgba8Unorm, unorm8_to_f32),
            TexelFormat::Srgb => (Format::Rgba8Srgb, |c| srgb_to_linear(unorm8_to_f32(c))),
        };
        let (texture, _) = upload_levels(ctx, "random lookup", format, &chain)?;
        let levels: Vec<TextureLevel> = chain
            .iter()
            .map(|l| {
                let texels = l
                    .pixels()
                    .map(|p| [decode(p[0]), decode(p[1]), decode(p[2]), unorm8_to_f32(p[3])])
                    .collect();
                TextureLevel::from_texels(l.width(), l.height(), texels)
            })
            .collect();
        let desc = case.desc();
        let sampler = Sampler::new(ctx, &desc)?;
        let quad = case.quad();
        let mapping = if case.perspective {
            UvMapping::Perspective
        } else {
            UvMapping::Affine
        };
        let actual = self.renderer.render(
            ctx,
            &self.target,
            &TexturedDraw {
                quad: &quad,
                texture: &texture,
                sampler: &sampler,
                mapping,
                clear: CLEAR.map(unorm8_to_f32),
            },
        )?;
        let caps = ctx.capabilities();
        let bounds = textured_quad_bounds(
            &QuadScene {
                quad: &quad,
                width: SIZE.0,
                height: SIZE.1,
                clear: CLEAR,
                perspective: case.perspective,
                output: LookupOutput::Stored,
            },
            &levels,
            &desc,
            LookupPrecision {
                sub_texel_bits: caps.sub_texel_precision_bits,
                mipmap_bits: caps.mipmap_precision_bits,
            },
        );
        let mut out = CaseOutput::images(
            bounds.nominal,
            actual,
            crate::compare::Tolerance::within(LOOKUP_TOLERANCE_CODES),
        );
        out.certain = Some(bounds.certain);
        out.bounds = Some((bounds.lo, bounds.hi));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::{Area, RandomCase, generate};

    #[test]
    fn most_drawn_quads_put_verifiable_pixels_on_screen() {
        // Pixels the verifier checks inside the quad (1.5 px from its outline), over 400
        // drawn cases: a generator of slivers and specks would check little but the clear
        // colour. Measured: 140 of 768 on average, 34 cases of 400 with none.
        let (mut inside, mut none) = (0u32, 0u32);
        for i in 0..400 {
            let RandomCase::Sampler(case) = generate(1, i, Area::Sampler) else {
                unreachable!("a sampler case")
            };
            let quad = case.quad();
            let count = (0..SIZE.0 * SIZE.1)
                .filter(|&p| quad.covers(SIZE.0, SIZE.1, p % SIZE.0, p / SIZE.0, 1.5))
                .count() as u32;
            inside += count;
            none += u32::from(count == 0);
        }
        assert!(inside / 400 >= 100, "{} pixels a case on average", inside / 400);
        assert!(none <= 60, "{none} of 400 cases check no textured pixel");
    }
}
