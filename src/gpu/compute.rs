//! Compute pipelines.

use std::sync::Arc;

use ash::vk;

use super::context::{DeviceShared, GpuContext};
use super::layout::{BindingKind, Pipeline, PipelineLayout, Specialization, shader_module};
use super::shaders::{ShaderBinary, ShaderStage};
use crate::error::{Error, Result};

/// A compute pipeline with its layout.
pub struct ComputePipeline {
    shared: Arc<DeviceShared>,
    pipeline: vk::Pipeline,
    layout: PipelineLayout,
}

impl ComputePipeline {
    /// Creates a pipeline running `shader` with descriptor sets `sets` (`sets[s][i]` is
    /// binding `i` of set `s`) and `push_constant_size` bytes of push constants.
    ///
    /// # Panics
    /// If `shader` is not a compute shader.
    pub fn new(
        ctx: &GpuContext,
        name: &str,
        shader: &'static ShaderBinary,
        sets: &[&[BindingKind]],
        push_constant_size: u32,
    ) -> Result<Self> {
        Self::specialised(ctx, name, shader, sets, push_constant_size, &[])
    }

    /// [`ComputePipeline::new`] with specialization constants, `(constant_id, 32-bit value)`
    /// (booleans as 0 or 1): code a constant turns off is compiled out, where a uniform
    /// branch would still cost on drivers that run both sides under a mask (lavapipe).
    ///
    /// # Panics
    /// If `shader` is not a compute shader.
    pub fn specialised(
        ctx: &GpuContext,
        name: &str,
        shader: &'static ShaderBinary,
        sets: &[&[BindingKind]],
        push_constant_size: u32,
        constants: &[(u32, u32)],
    ) -> Result<Self> {
        assert_eq!(
            shader.stage,
            ShaderStage::Compute,
            "{} is not a compute shader",
            shader.source
        );
        let layout = PipelineLayout::new(
            ctx,
            sets,
            push_constant_size,
            vk::ShaderStageFlags::COMPUTE,
            vk::PipelineBindPoint::COMPUTE,
        )?;
        let module = shader_module(&ctx.shared, shader)?;
        let constants = Specialization::new(constants);
        let specialization = constants.info();
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module)
            .name(c"main");
        let stage = match &specialization {
            Some(specialization) => stage.specialization_info(specialization),
            None => stage,
        };
        let info = vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(layout.layout);
        // SAFETY: the module and layout are live; the info points at locals.
        let created = unsafe {
            ctx.shared
                .device
                .create_compute_pipelines(ctx.pipeline_cache.handle, &[info], None)
        };
        // SAFETY: the module is not needed once the pipeline exists (or failed).
        unsafe { ctx.shared.device.destroy_shader_module(module, None) };
        let pipeline = created.map(|p| p[0]).map_err(|(_, result)| Error::Vulkan {
            call: "vkCreateComputePipelines",
            result: result.into(),
        })?;
        ctx.shared.set_name(pipeline, name);
        Ok(Self {
            shared: ctx.shared.clone(),
            pipeline,
            layout,
        })
    }
}

impl Pipeline for ComputePipeline {
    fn layout(&self) -> &PipelineLayout {
        &self.layout
    }

    fn raw(&self) -> vk::Pipeline {
        self.pipeline
    }
}

impl Drop for ComputePipeline {
    fn drop(&mut self) {
        // SAFETY: no submission using the pipeline is pending.
        unsafe { self.shared.device.destroy_pipeline(self.pipeline, None) };
    }
}
