//! Samplers, made from [`SamplerDesc`] with optional features gated, and cached by
//! description.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use ash::vk;

use super::context::{DeviceShared, GpuContext};
use crate::error::{Result, vk_error};
use crate::sampling::{AddressMode, BorderColour, Filter, MipMode, SamplerDesc};

/// A `VkSampler`.
pub struct Sampler {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Sampler,
    desc: SamplerDesc,
    anisotropy: f32,
}

impl Sampler {
    /// Creates a sampler. Anisotropy above 1 is clamped to 1 (with a warning) on devices
    /// without `samplerAnisotropy`, and to `maxSamplerAnisotropy` elsewhere.
    pub fn new(ctx: &GpuContext, desc: &SamplerDesc) -> Result<Self> {
        let caps = ctx.capabilities();
        let anisotropy = caps.clamp_anisotropy(desc.max_anisotropy);
        if anisotropy < desc.max_anisotropy && desc.max_anisotropy > 1.0 {
            log::warn!(
                "`{}` (samplerAnisotropy: {}, max {}): anisotropy {} clamped to {anisotropy}",
                ctx.device_info().name,
                caps.sampler_anisotropy,
                caps.max_sampler_anisotropy,
                desc.max_anisotropy
            );
        }
        let filter = |f| match f {
            Filter::Nearest => vk::Filter::NEAREST,
            Filter::Linear => vk::Filter::LINEAR,
        };
        let address = |a| match a {
            AddressMode::Repeat => vk::SamplerAddressMode::REPEAT,
            AddressMode::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
            AddressMode::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
            AddressMode::ClampToBorder => vk::SamplerAddressMode::CLAMP_TO_BORDER,
        };
        // "No mips" is NEAREST with maxLod 0.25, so level 0 is always chosen (Vulkan spec,
        // the note on emulating OpenGL's non-mipmapped minification). A minLod above 0.25
        // comes down to it: λ stays above 0 (minification) either way, and maxLod may not
        // be below minLod (VUID-VkSamplerCreateInfo-maxLod-01973), found by a random case.
        let (mipmap_mode, min_lod, max_lod) = match desc.mip_mode {
            MipMode::None => (
                vk::SamplerMipmapMode::NEAREST,
                desc.min_lod.min(0.25),
                desc.max_lod.min(0.25),
            ),
            MipMode::Nearest => (vk::SamplerMipmapMode::NEAREST, desc.min_lod, desc.max_lod),
            MipMode::Linear => (vk::SamplerMipmapMode::LINEAR, desc.min_lod, desc.max_lod),
        };
        // As the twin clamps (`reference::texture::clamp_lod`): the upper clamp never below
        // the lower.
        let max_lod = max_lod.max(min_lod);
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(filter(desc.mag_filter))
            .min_filter(filter(desc.min_filter))
            .mipmap_mode(mipmap_mode)
            .address_mode_u(address(desc.address[0]))
            .address_mode_v(address(desc.address[1]))
            .address_mode_w(address(desc.address[2]))
            .border_color(match desc.border {
                BorderColour::TransparentBlack => vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
                BorderColour::OpaqueBlack => vk::BorderColor::FLOAT_OPAQUE_BLACK,
                BorderColour::OpaqueWhite => vk::BorderColor::FLOAT_OPAQUE_WHITE,
            })
            .anisotropy_enable(anisotropy > 1.0)
            .max_anisotropy(anisotropy)
            .mip_lod_bias(desc.lod_bias)
            .min_lod(min_lod)
            .max_lod(if max_lod == f32::MAX {
                vk::LOD_CLAMP_NONE
            } else {
                max_lod
            });
        // SAFETY: valid device; anisotropy only when the feature was enabled.
        let raw =
            unsafe { ctx.shared.device.create_sampler(&info, None) }.map_err(vk_error("vkCreateSampler"))?;
        Ok(Self {
            shared: ctx.shared.clone(),
            raw,
            desc: *desc,
            anisotropy,
        })
    }

    /// The anisotropy in effect, after gating and clamping (1: isotropic).
    pub fn anisotropy(&self) -> f32 {
        self.anisotropy
    }

    /// The description it was made from.
    pub fn desc(&self) -> &SamplerDesc {
        &self.desc
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: no submission using the sampler is pending.
        unsafe { self.shared.device.destroy_sampler(self.raw, None) };
    }
}

type SamplerKey = (
    Filter,
    Filter,
    MipMode,
    u32,
    [AddressMode; 3],
    BorderColour,
    u32,
    u32,
    u32,
);

fn key(desc: &SamplerDesc) -> SamplerKey {
    (
        desc.mag_filter,
        desc.min_filter,
        desc.mip_mode,
        desc.max_anisotropy.to_bits(),
        desc.address,
        desc.border,
        desc.lod_bias.to_bits(),
        desc.min_lod.to_bits(),
        desc.max_lod.to_bits(),
    )
}

/// Samplers by description: asking twice for the same one gives the same `VkSampler`.
#[derive(Default)]
pub struct SamplerCache {
    samplers: Mutex<HashMap<SamplerKey, Arc<Sampler>>>,
}

impl SamplerCache {
    /// The sampler for `desc`, created on first request.
    pub fn get(&self, ctx: &GpuContext, desc: &SamplerDesc) -> Result<Arc<Sampler>> {
        let mut samplers = self.samplers.lock().expect("sampler cache lock poisoned");
        if let Some(sampler) = samplers.get(&key(desc)) {
            return Ok(sampler.clone());
        }
        let sampler = Arc::new(Sampler::new(ctx, desc)?);
        samplers.insert(key(desc), sampler.clone());
        Ok(sampler)
    }

    /// Number of distinct samplers made.
    pub fn len(&self) -> usize {
        self.samplers.lock().map(|s| s.len()).unwrap_or(0)
    }

    /// Whether none was made yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
