//! How textures are sampled, as plain data: what a `VkSampler` is made from on the GPU side
//! and what the CPU reference ([`crate::reference::texture`]) filters with, so both read the
//! same description.

/// Texel filter within one mip level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The texel containing the sample point.
    Nearest,
    /// Bilinear blend of the 2×2 texels around it.
    Linear,
}

/// How mip levels are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MipMode {
    /// Level 0 only (the sampler's maxLod is clamped to 0.25, as Vulkan advises).
    None,
    /// The nearest level to λ.
    Nearest,
    /// A blend of the two levels around λ (trilinear with linear filters).
    Linear,
}

/// What a coordinate outside 0..1 reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AddressMode {
    /// Wrap around.
    Repeat,
    /// Wrap around, mirroring every other repeat.
    MirroredRepeat,
    /// The edge texel.
    ClampToEdge,
    /// The border colour.
    ClampToBorder,
}

/// The border colour of [`AddressMode::ClampToBorder`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BorderColour {
    /// (0, 0, 0, 0).
    TransparentBlack,
    /// (0, 0, 0, 1).
    OpaqueBlack,
    /// (1, 1, 1, 1).
    OpaqueWhite,
}

impl BorderColour {
    /// The colour as RGBA floats.
    pub fn rgba(self) -> [f32; 4] {
        match self {
            Self::TransparentBlack => [0.0; 4],
            Self::OpaqueBlack => [0.0, 0.0, 0.0, 1.0],
            Self::OpaqueWhite => [1.0; 4],
        }
    }
}

/// A sampler: filters, mip mode, anisotropy, addressing and LOD controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplerDesc {
    /// Filter when magnifying (λ ≤ 0).
    pub mag_filter: Filter,
    /// Filter when minifying (λ > 0).
    pub min_filter: Filter,
    /// Mip selection.
    pub mip_mode: MipMode,
    /// Maximum anisotropy, 1 for isotropic. Devices without `samplerAnisotropy` clamp it to 1
    /// (reported in the log and by `Sampler::anisotropy`); others clamp it to their limit.
    pub max_anisotropy: f32,
    /// Addressing of u, v and w.
    pub address: [AddressMode; 3],
    /// Border colour for [`AddressMode::ClampToBorder`].
    pub border: BorderColour,
    /// Added to λ before clamping.
    pub lod_bias: f32,
    /// Lowest λ.
    pub min_lod: f32,
    /// Highest λ (`f32::MAX` for no limit).
    pub max_lod: f32,
}

impl SamplerDesc {
    /// Nearest everything, no mips, repeat.
    pub const NEAREST: Self = Self {
        mag_filter: Filter::Nearest,
        min_filter: Filter::Nearest,
        mip_mode: MipMode::None,
        max_anisotropy: 1.0,
        address: [AddressMode::Repeat; 3],
        border: BorderColour::OpaqueBlack,
        lod_bias: 0.0,
        min_lod: 0.0,
        max_lod: f32::MAX,
    };

    /// Bilinear, no mips, repeat.
    pub const BILINEAR: Self = Self {
        mag_filter: Filter::Linear,
        min_filter: Filter::Linear,
        ..Self::NEAREST
    };

    /// Trilinear (bilinear in two levels, blended), repeat.
    pub const TRILINEAR: Self = Self {
        mip_mode: MipMode::Linear,
        ..Self::BILINEAR
    };

    /// The same with one address mode on every axis.
    pub const fn with_address(self, mode: AddressMode) -> Self {
        Self {
            address: [mode; 3],
            ..self
        }
    }

    /// The same with this maximum anisotropy.
    pub const fn with_anisotropy(self, max_anisotropy: f32) -> Self {
        Self {
            max_anisotropy,
            ..self
        }
    }
}
