//! Image formats and what a device can do with them.

use ash::vk;

use super::context::GpuContext;
use crate::error::{Error, Result};

/// Image formats lightshow renders to and samples from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// 8-bit RGBA, stored values used as-is (no sRGB decode).
    Rgba8Unorm,
    /// 8-bit RGBA with sRGB encoding (decoded to linear when sampled).
    Rgba8Srgb,
    /// 16-bit UNORM RGBA.
    Rgba16Unorm,
    /// 16-bit float RGBA.
    Rgba16Float,
    /// 32-bit float RGBA.
    Rgba32Float,
    /// The device's depth-stencil format (D24S8 or D32S8; see `Capabilities`).
    DepthStencil,
    /// 8-bit BGRA, as swapchains commonly are.
    Bgra8Unorm,
    /// 8-bit BGRA with sRGB encoding, as swapchains commonly are.
    Bgra8Srgb,
}

impl Format {
    /// Every format, in declaration order.
    pub const ALL: [Self; 8] = [
        Self::Rgba8Unorm,
        Self::Rgba8Srgb,
        Self::Rgba16Unorm,
        Self::Rgba16Float,
        Self::Rgba32Float,
        Self::DepthStencil,
        Self::Bgra8Unorm,
        Self::Bgra8Srgb,
    ];

    /// Its place in [`Format::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Whether this is the depth-stencil format.
    pub fn is_depth_stencil(self) -> bool {
        self == Self::DepthStencil
    }

    /// The Vulkan format of a colour format (`None` for the device-chosen depth format).
    pub(crate) fn vk_colour(self) -> Option<vk::Format> {
        match self {
            Self::Rgba8Unorm => Some(vk::Format::R8G8B8A8_UNORM),
            Self::Rgba8Srgb => Some(vk::Format::R8G8B8A8_SRGB),
            Self::Rgba16Unorm => Some(vk::Format::R16G16B16A16_UNORM),
            Self::Rgba16Float => Some(vk::Format::R16G16B16A16_SFLOAT),
            Self::Rgba32Float => Some(vk::Format::R32G32B32A32_SFLOAT),
            Self::DepthStencil => None,
            Self::Bgra8Unorm => Some(vk::Format::B8G8R8A8_UNORM),
            Self::Bgra8Srgb => Some(vk::Format::B8G8R8A8_SRGB),
        }
    }

    /// The lightshow format of a Vulkan colour format, when it is one of them.
    pub fn from_vk(format: vk::Format) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.vk_colour() == Some(format))
    }

    /// The Vulkan format on `ctx`'s device.
    pub(crate) fn vk(self, ctx: &GpuContext) -> Result<vk::Format> {
        Ok(match self.vk_colour() {
            Some(format) => format,
            None => ctx
                .capabilities()
                .depth_stencil_format
                .ok_or_else(|| Error::Unsupported {
                    device: ctx.device_info().name.clone(),
                    what: "a depth-stencil attachment format (D24_UNORM_S8_UINT or D32_SFLOAT_S8_UINT)"
                        .into(),
                })?,
        })
    }

    pub(crate) fn aspect(self) -> vk::ImageAspectFlags {
        if self.is_depth_stencil() {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        } else {
            vk::ImageAspectFlags::COLOR
        }
    }

    /// The format storage access goes through: sRGB images are stored through a UNORM view
    /// of the same texels.
    pub fn storage_format(self) -> Self {
        if self == Self::Rgba8Srgb {
            Self::Rgba8Unorm
        } else {
            self
        }
    }

    /// Bytes per texel (for size estimates; the depth-stencil format counts as 4).
    pub fn texel_bytes(self) -> u64 {
        match self {
            Self::Rgba8Unorm | Self::Rgba8Srgb | Self::DepthStencil | Self::Bgra8Unorm | Self::Bgra8Srgb => 4,
            Self::Rgba16Unorm | Self::Rgba16Float => 8,
            Self::Rgba32Float => 16,
        }
    }
}

/// What a device can do with a format in optimal tiling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FormatFeatures {
    /// Sampled in shaders.
    pub sampled: bool,
    /// Sampled with linear filtering.
    pub linear_filter: bool,
    /// Storage image.
    pub storage: bool,
    /// Colour attachment.
    pub colour_attachment: bool,
    /// Depth-stencil attachment.
    pub depth_stencil_attachment: bool,
    /// Blit source and destination (with linear filtering when `linear_filter`).
    pub blit: bool,
    /// Copy source and destination.
    pub transfer: bool,
}

impl GpuContext {
    /// What the device supports for `format` (all false when the format is unavailable).
    pub fn format_features(&self, format: Format) -> FormatFeatures {
        let Ok(vk_format) = format.vk(self) else {
            return FormatFeatures::default();
        };
        let instance = &self.shared.instance.instance;
        // SAFETY: plain query on the device's physical device.
        let f = unsafe { instance.get_physical_device_format_properties(self.shared.physical, vk_format) }
            .optimal_tiling_features;
        use vk::FormatFeatureFlags as F;
        FormatFeatures {
            sampled: f.contains(F::SAMPLED_IMAGE),
            linear_filter: f.contains(F::SAMPLED_IMAGE_FILTER_LINEAR),
            storage: f.contains(F::STORAGE_IMAGE),
            colour_attachment: f.contains(F::COLOR_ATTACHMENT),
            depth_stencil_attachment: f.contains(F::DEPTH_STENCIL_ATTACHMENT),
            blit: f.contains(F::BLIT_SRC | F::BLIT_DST),
            transfer: f.contains(F::TRANSFER_SRC | F::TRANSFER_DST),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Format;

    #[test]
    fn every_format_is_at_its_index_and_maps_back_from_vulkan() {
        for (i, f) in Format::ALL.into_iter().enumerate() {
            assert_eq!(f.index(), i, "{f:?}");
            if let Some(vk) = f.vk_colour() {
                assert_eq!(Format::from_vk(vk), Some(f));
            }
        }
    }
}
