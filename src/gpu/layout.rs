//! Pipeline layouts (descriptor sets plus push constants), shared by graphics and compute
//! pipelines. The descriptor sets that fill them are in `descriptors`.

use std::sync::Arc;

use ash::vk;

use super::context::{DeviceShared, GpuContext};
use super::shaders::ShaderBinary;
use crate::error::{Result, vk_error};

/// What a descriptor binding holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BindingKind {
    /// A uniform buffer, seen by every stage of the pipeline.
    UniformBuffer,
    /// A combined image sampler, seen by fragment and compute shaders.
    SampledTexture,
    /// A storage image (one mip level, GENERAL layout), seen by compute shaders.
    StorageImage,
    /// A read-only storage buffer (e.g. the lights).
    StorageBuffer,
}

impl BindingKind {
    pub(crate) fn vk(self) -> vk::DescriptorType {
        match self {
            Self::UniformBuffer => vk::DescriptorType::UNIFORM_BUFFER,
            Self::SampledTexture => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            Self::StorageImage => vk::DescriptorType::STORAGE_IMAGE,
            Self::StorageBuffer => vk::DescriptorType::STORAGE_BUFFER,
        }
    }
}

/// One descriptor set layout: its bindings, in order.
pub(crate) struct SetLayout {
    pub(crate) raw: vk::DescriptorSetLayout,
    pub(crate) bindings: Vec<BindingKind>,
}

/// Descriptor sets 0, 1, … and a push-constant range, for the stages of one pipeline.
pub struct PipelineLayout {
    shared: Arc<DeviceShared>,
    pub(crate) layout: vk::PipelineLayout,
    pub(crate) sets: Vec<SetLayout>,
    pub(crate) stages: vk::ShaderStageFlags,
    pub(crate) bind_point: vk::PipelineBindPoint,
    /// Bytes of push constants the layout declares.
    pub(crate) push_constant_size: u32,
}

impl PipelineLayout {
    /// `sets[i]` lists the bindings of descriptor set i.
    pub(crate) fn new(
        ctx: &GpuContext,
        sets: &[&[BindingKind]],
        push_constant_size: u32,
        stages: vk::ShaderStageFlags,
        bind_point: vk::PipelineBindPoint,
    ) -> Result<Self> {
        let device = &ctx.shared.device;
        let mut this = Self {
            shared: ctx.shared.clone(),
            layout: vk::PipelineLayout::null(),
            sets: Vec::new(),
            stages,
            bind_point,
            push_constant_size,
        };
        for bindings in sets {
            let layout_bindings: Vec<_> = bindings
                .iter()
                .enumerate()
                .map(|(i, kind)| {
                    vk::DescriptorSetLayoutBinding::default()
                        .binding(i as u32)
                        .descriptor_type(kind.vk())
                        .descriptor_count(1)
                        .stage_flags(stages)
                })
                .collect();
            let set_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&layout_bindings);
            // SAFETY: valid device and create info.
            let raw = unsafe { device.create_descriptor_set_layout(&set_info, None) }
                .map_err(vk_error("vkCreateDescriptorSetLayout"))?;
            // Stored at once, so `Drop` destroys it if a later step fails.
            this.sets.push(SetLayout {
                raw,
                bindings: bindings.to_vec(),
            });
        }
        let ranges = [vk::PushConstantRange {
            stage_flags: stages,
            offset: 0,
            size: push_constant_size,
        }];
        let set_layouts: Vec<_> = this.sets.iter().map(|s| s.raw).collect();
        let mut info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts);
        if push_constant_size > 0 {
            info = info.push_constant_ranges(&ranges);
        }
        // SAFETY: valid device and create info.
        this.layout = unsafe { device.create_pipeline_layout(&info, None) }
            .map_err(vk_error("vkCreatePipelineLayout"))?;
        Ok(this)
    }
}

impl PipelineLayout {
    /// The bindings of set `index`.
    ///
    /// # Panics
    /// If the layout has no such set: a programming error.
    pub(crate) fn set(&self, index: u32) -> &SetLayout {
        self.sets.get(index as usize).unwrap_or_else(|| {
            panic!(
                "the pipeline layout has {} set(s), not {}",
                self.sets.len(),
                index + 1
            )
        })
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        // SAFETY: no submission using the layout is pending.
        unsafe {
            if self.layout != vk::PipelineLayout::null() {
                self.shared.device.destroy_pipeline_layout(self.layout, None);
            }
            for set in &self.sets {
                self.shared.device.destroy_descriptor_set_layout(set.raw, None);
            }
        }
    }
}

/// Anything with a [`PipelineLayout`]: graphics and compute pipelines.
pub trait Pipeline {
    /// The layout.
    fn layout(&self) -> &PipelineLayout;
    /// The `VkPipeline`.
    #[doc(hidden)]
    fn raw(&self) -> vk::Pipeline;
}

/// Specialization constants, `(constant_id, 32-bit value)`, laid out as Vulkan reads them:
/// the map entries and the bytes they point into, kept together so the info borrowing them
/// cannot outlive either.
pub(crate) struct Specialization {
    entries: Vec<vk::SpecializationMapEntry>,
    data: Vec<u8>,
}

impl Specialization {
    /// The layout of `constants`, each value 4 bytes at its index's offset.
    pub(crate) fn new(constants: &[(u32, u32)]) -> Self {
        let entries = (0u32..)
            .zip(constants)
            .map(|(i, &(constant_id, _))| vk::SpecializationMapEntry {
                constant_id,
                offset: 4 * i,
                size: 4,
            })
            .collect();
        let data = constants
            .iter()
            .flat_map(|&(_, value)| value.to_ne_bytes())
            .collect();
        Self { entries, data }
    }

    /// The info pointing at them, or `None` when there are none (the stage is then left
    /// without specialization).
    pub(crate) fn info(&self) -> Option<vk::SpecializationInfo<'_>> {
        (!self.entries.is_empty()).then(|| {
            vk::SpecializationInfo::default()
                .map_entries(&self.entries)
                .data(&self.data)
        })
    }
}

pub(crate) fn shader_module(shared: &DeviceShared, binary: &ShaderBinary) -> Result<vk::ShaderModule> {
    let info = vk::ShaderModuleCreateInfo::default().code(binary.spirv);
    // SAFETY: the words are SPIR-V produced by shaderc at build time.
    unsafe { shared.device.create_shader_module(&info, None) }.map_err(vk_error("vkCreateShaderModule"))
}
