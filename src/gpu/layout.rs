//! Pipeline layouts (descriptor set 0 plus push constants), shared by graphics and compute
//! pipelines, and the descriptor sets that fill them.

use std::sync::Arc;

use ash::vk;

use super::buffer::Buffer;
use super::context::{DeviceShared, GpuContext};
use super::image::Image;
use super::sampler::Sampler;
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
    fn vk(self) -> vk::DescriptorType {
        match self {
            Self::UniformBuffer => vk::DescriptorType::UNIFORM_BUFFER,
            Self::SampledTexture => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            Self::StorageImage => vk::DescriptorType::STORAGE_IMAGE,
            Self::StorageBuffer => vk::DescriptorType::STORAGE_BUFFER,
        }
    }
}

/// Descriptor set 0 and a push-constant range, for the stages of one pipeline.
pub struct PipelineLayout {
    shared: Arc<DeviceShared>,
    pub(crate) layout: vk::PipelineLayout,
    pub(crate) set_layout: vk::DescriptorSetLayout,
    pub(crate) stages: vk::ShaderStageFlags,
    pub(crate) bind_point: vk::PipelineBindPoint,
    bindings: Vec<BindingKind>,
}

impl PipelineLayout {
    pub(crate) fn new(
        ctx: &GpuContext,
        bindings: &[BindingKind],
        push_constant_size: u32,
        stages: vk::ShaderStageFlags,
        bind_point: vk::PipelineBindPoint,
    ) -> Result<Self> {
        let device = &ctx.shared.device;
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
        let set_layout = unsafe { device.create_descriptor_set_layout(&set_info, None) }
            .map_err(vk_error("vkCreateDescriptorSetLayout"))?;
        let mut this = Self {
            shared: ctx.shared.clone(),
            layout: vk::PipelineLayout::null(),
            set_layout,
            stages,
            bind_point,
            bindings: bindings.to_vec(),
        };
        let ranges = [vk::PushConstantRange {
            stage_flags: stages,
            offset: 0,
            size: push_constant_size,
        }];
        let set_layouts = [set_layout];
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

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        // SAFETY: no submission using the layout is pending.
        unsafe {
            self.shared.device.destroy_pipeline_layout(self.layout, None);
            self.shared
                .device
                .destroy_descriptor_set_layout(self.set_layout, None);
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

pub(crate) fn shader_module(shared: &DeviceShared, binary: &ShaderBinary) -> Result<vk::ShaderModule> {
    let info = vk::ShaderModuleCreateInfo::default().code(binary.spirv);
    // SAFETY: the words are SPIR-V produced by shaderc at build time.
    unsafe { shared.device.create_shader_module(&info, None) }.map_err(vk_error("vkCreateShaderModule"))
}

/// What one binding of a [`DescriptorSet`] points at.
pub enum Descriptor<'a> {
    /// A uniform buffer (whole).
    Uniform(&'a Buffer),
    /// A storage buffer (whole).
    Storage(&'a Buffer),
    /// A texture (every level) in SHADER_READ_ONLY_OPTIMAL, and its sampler.
    Texture(&'a Image, &'a Sampler),
    /// One mip level of a texture in SHADER_READ_ONLY_OPTIMAL, and its sampler.
    TextureLevel(&'a Image, u32, &'a Sampler),
    /// One mip level of an image in GENERAL layout, for storage access.
    StorageLevel(&'a Image, u32),
}

/// Descriptor set 0 of a pipeline, in a pool of its own sized exactly for it.
pub struct DescriptorSet {
    shared: Arc<DeviceShared>,
    pool: vk::DescriptorPool,
    pub(crate) set: vk::DescriptorSet,
}

impl DescriptorSet {
    /// Allocates and writes a set for `pipeline`; `descriptors[i]` fills binding `i`.
    ///
    /// # Panics
    /// If the descriptors do not match the pipeline's bindings: a programming error.
    pub fn new(ctx: &GpuContext, pipeline: &impl Pipeline, descriptors: &[Descriptor<'_>]) -> Result<Self> {
        let layout = pipeline.layout();
        assert_eq!(
            descriptors.len(),
            layout.bindings.len(),
            "one descriptor per pipeline binding"
        );
        let device = &ctx.shared.device;
        let sizes: Vec<_> = layout
            .bindings
            .iter()
            .map(|&kind| vk::DescriptorPoolSize {
                ty: kind.vk(),
                descriptor_count: 1,
            })
            .collect();
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid device and create info.
        let pool = unsafe { device.create_descriptor_pool(&pool_info, None) }
            .map_err(vk_error("vkCreateDescriptorPool"))?;
        let mut this = Self {
            shared: ctx.shared.clone(),
            pool,
            set: vk::DescriptorSet::null(),
        };
        let layouts = [layout.set_layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        this.set = unsafe { device.allocate_descriptor_sets(&alloc) }
            .map_err(vk_error("vkAllocateDescriptorSets"))?[0];

        let buffer_infos: Vec<Vec<vk::DescriptorBufferInfo>> = descriptors
            .iter()
            .map(|d| match d {
                Descriptor::Uniform(b) | Descriptor::Storage(b) => vec![vk::DescriptorBufferInfo {
                    buffer: b.raw,
                    offset: 0,
                    range: vk::WHOLE_SIZE,
                }],
                _ => vec![],
            })
            .collect();
        let image_infos: Vec<Vec<vk::DescriptorImageInfo>> = descriptors
            .iter()
            .map(|d| {
                let sampled = |sampler: &Sampler, image_view| vk::DescriptorImageInfo {
                    sampler: sampler.raw,
                    image_view,
                    image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                };
                match d {
                    Descriptor::Texture(image, sampler) => vec![sampled(sampler, image.view)],
                    Descriptor::TextureLevel(image, level, sampler) => {
                        vec![sampled(sampler, image.level_view(*level))]
                    }
                    Descriptor::StorageLevel(image, level) => vec![vk::DescriptorImageInfo {
                        sampler: vk::Sampler::null(),
                        image_view: image.storage_level_view(*level),
                        image_layout: vk::ImageLayout::GENERAL,
                    }],
                    Descriptor::Uniform(_) | Descriptor::Storage(_) => vec![],
                }
            })
            .collect();
        let writes: Vec<_> = descriptors
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let kind = layout.bindings[i];
                let write = vk::WriteDescriptorSet::default()
                    .dst_set(this.set)
                    .dst_binding(i as u32)
                    .descriptor_type(kind.vk());
                match (d, kind) {
                    (Descriptor::Uniform(_), BindingKind::UniformBuffer)
                    | (Descriptor::Storage(_), BindingKind::StorageBuffer) => {
                        write.buffer_info(&buffer_infos[i])
                    }
                    (Descriptor::Texture(..) | Descriptor::TextureLevel(..), BindingKind::SampledTexture)
                    | (Descriptor::StorageLevel(..), BindingKind::StorageImage) => {
                        write.image_info(&image_infos[i])
                    }
                    _ => panic!("descriptor {i} does not match the pipeline's binding kind {kind:?}"),
                }
            })
            .collect();
        // SAFETY: the writes point at live infos and match the layout's bindings.
        unsafe { device.update_descriptor_sets(&writes, &[]) };
        Ok(this)
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: no submission using the set is pending; destroying the pool frees the set.
        unsafe { self.shared.device.destroy_descriptor_pool(self.pool, None) };
    }
}
