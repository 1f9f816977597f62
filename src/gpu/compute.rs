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
        let module = shader_module(&ctx.shared, shader)?;
        Self::with_module(ctx, name, module, sets, push_constant_size, constants)
    }

    /// A pipeline running a compute shader of the caller's own, `spirv` (SPIR-V words, as a
    /// compiler such as shaderc or glslc makes them at run time), with descriptor sets `sets`
    /// and `push_constant_size` bytes of push constants. This is how a
    /// [`FrameFeature`](crate::render::FrameFeature) of an application's brings its own shader
    /// (`examples/custom_feature.rs`). Words that do not start with SPIR-V's magic number are
    /// refused with [`Error::InvalidShader`].
    ///
    /// A push-constant size that is not whole words or exceeds the device's
    /// `maxPushConstantsSize` is refused with [`Error::InvalidShader`] too.
    ///
    /// # Safety
    ///
    /// `spirv` must be valid SPIR-V for Vulkan 1.3 (`spirv-val` passes it) with a compute
    /// entry point named `main`, whose descriptor bindings and push constants are those
    /// `sets` and `push_constant_size` declare; it may use only capabilities and extensions
    /// the device has enabled, and a workgroup size within the device's
    /// `maxComputeWorkGroupSize` and `maxComputeWorkGroupInvocations`. Vulkan does not check
    /// these, and breaking one is undefined behaviour on the device.
    pub unsafe fn from_spirv(
        ctx: &GpuContext,
        name: &str,
        spirv: &[u32],
        sets: &[&[BindingKind]],
        push_constant_size: u32,
    ) -> Result<Self> {
        const MAGIC: u32 = 0x0723_0203;
        let refuse = |problem| {
            Err(Error::InvalidShader {
                name: name.to_string(),
                problem,
            })
        };
        if spirv.len() < 5 || spirv[0] != MAGIC {
            return refuse("its words do not start with the SPIR-V magic number 0x07230203");
        }
        if push_constant_size % 4 != 0 || push_constant_size > ctx.capabilities().max_push_constants_size {
            return refuse("its push constants are not whole words within the device's maxPushConstantsSize");
        }
        let info = vk::ShaderModuleCreateInfo::default().code(spirv);
        // SAFETY: valid SPIR-V, as the caller promises.
        let module = unsafe { ctx.shared.device.create_shader_module(&info, None) }.map_err(|result| {
            Error::Vulkan {
                call: "vkCreateShaderModule",
                result: result.into(),
            }
        })?;
        Self::with_module(ctx, name, module, sets, push_constant_size, &[])
    }

    /// Makes the pipeline from `module`, which it destroys whether or not that succeeds.
    fn with_module(
        ctx: &GpuContext,
        name: &str,
        module: vk::ShaderModule,
        sets: &[&[BindingKind]],
        push_constant_size: u32,
        constants: &[(u32, u32)],
    ) -> Result<Self> {
        let layout = PipelineLayout::new(
            ctx,
            sets,
            push_constant_size,
            vk::ShaderStageFlags::COMPUTE,
            vk::PipelineBindPoint::COMPUTE,
        );
        let layout = match layout {
            Ok(layout) => layout,
            Err(e) => {
                // SAFETY: the module is used by nothing yet.
                unsafe { ctx.shared.device.destroy_shader_module(module, None) };
                return Err(e);
            }
        };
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
