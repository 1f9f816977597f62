//! Graphics pipelines for dynamic rendering.

use std::sync::Arc;

use ash::vk;

use super::context::{DeviceShared, GpuContext};
use super::format::Format;
use super::layout::{BindingKind, Pipeline, PipelineLayout, Specialization, shader_module};
use super::shaders::{ShaderBinary, ShaderStage};
use crate::error::{Error, Result};

/// A vertex attribute's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexFormat {
    /// `vec2` of f32.
    Float2,
    /// `vec3` of f32.
    Float3,
    /// `vec4` of f32.
    Float4,
}

/// One vertex attribute at `location`, `offset` bytes into the vertex.
#[derive(Debug, Clone, Copy)]
pub struct VertexAttribute {
    /// Shader input location.
    pub location: u32,
    /// Type.
    pub format: VertexFormat,
    /// Byte offset in the vertex.
    pub offset: u32,
}

/// Describes a graphics pipeline (triangle lists, one colour attachment). Cull mode, front
/// face, depth test, write and compare, and the whole stencil test are dynamic state (Vulkan
/// 1.3 core), set per draw with [`Recorder::set_raster_state`](super::Recorder::set_raster_state),
/// so views that flip the front face or test the stencil share one pipeline.
#[derive(Debug, Clone, Copy)]
pub struct GraphicsPipelineDesc<'a> {
    /// Debug name.
    pub name: &'a str,
    /// Vertex shader.
    pub vertex: &'static ShaderBinary,
    /// Fragment shader.
    pub fragment: &'static ShaderBinary,
    /// Vertex stride in bytes.
    pub vertex_stride: u32,
    /// Vertex attributes.
    pub attributes: &'a [VertexAttribute],
    /// Descriptor set `s`, binding `i` is `sets[s][i]`.
    pub sets: &'a [&'a [BindingKind]],
    /// Push-constant bytes (vertex and fragment stages).
    pub push_constant_size: u32,
    /// Colour attachment format.
    pub colour_format: Format,
    /// Whether it renders with a [`Format::DepthStencil`] attachment.
    pub depth_stencil: bool,
    /// Specialization constants of both stages: `(constant_id, 32-bit value)` (booleans as 0
    /// or 1). An id a stage does not declare leaves that stage as it is (Vulkan allows it).
    pub constants: &'a [(u32, u32)],
    /// What the fragment shader's colour does to the attachment.
    pub colour_output: ColourOutput,
    /// What the vertices make.
    pub topology: PrimitiveTopology,
}

/// What a pipeline's vertices make.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum PrimitiveTopology {
    /// Triangle lists.
    #[default]
    Triangles,
    /// Line lists.
    Lines,
    /// Point lists.
    Points,
}

/// What a pipeline's fragment colour does to its colour attachment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ColourOutput {
    /// Replaces it.
    #[default]
    Write,
    /// Nothing: colour writes are off (stencil and depth passes).
    Off,
    /// Multiplies it, per channel (`dst · src`): a tint over what is there.
    Multiply,
    /// Blends over it by the fragment's alpha: `src·a + dst·(1 − a)`.
    AlphaBlend,
    /// Blends by any equations of factors and operations.
    Blend(crate::blending::BlendState),
}

/// The dynamic states every graphics pipeline takes from the command buffer.
const DYNAMIC_STATES: [vk::DynamicState; 12] = [
    vk::DynamicState::VIEWPORT,
    vk::DynamicState::SCISSOR,
    vk::DynamicState::CULL_MODE,
    vk::DynamicState::FRONT_FACE,
    vk::DynamicState::DEPTH_TEST_ENABLE,
    vk::DynamicState::DEPTH_WRITE_ENABLE,
    vk::DynamicState::DEPTH_COMPARE_OP,
    vk::DynamicState::STENCIL_TEST_ENABLE,
    vk::DynamicState::STENCIL_OP,
    vk::DynamicState::STENCIL_COMPARE_MASK,
    vk::DynamicState::STENCIL_WRITE_MASK,
    vk::DynamicState::STENCIL_REFERENCE,
];

/// A graphics pipeline with its layout and descriptor-set layout.
pub struct GraphicsPipeline {
    shared: Arc<DeviceShared>,
    pub(crate) pipeline: vk::Pipeline,
    layout: PipelineLayout,
}

impl Pipeline for GraphicsPipeline {
    fn layout(&self) -> &PipelineLayout {
        &self.layout
    }

    fn raw(&self) -> vk::Pipeline {
        self.pipeline
    }
}

impl GraphicsPipeline {
    /// Creates the pipeline.
    pub fn new(ctx: &GpuContext, desc: &GraphicsPipelineDesc<'_>) -> Result<Self> {
        assert_eq!(
            desc.vertex.stage,
            ShaderStage::Vertex,
            "{} is not a vertex shader",
            desc.vertex.source
        );
        assert_eq!(
            desc.fragment.stage,
            ShaderStage::Fragment,
            "{} is not a fragment shader",
            desc.fragment.source
        );
        let shared = ctx.shared.clone();
        let device = &shared.device;
        let layout = PipelineLayout::new(
            ctx,
            desc.sets,
            desc.push_constant_size,
            vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            vk::PipelineBindPoint::GRAPHICS,
        )?;
        let vertex_module = shader_module(&shared, desc.vertex)?;
        let fragment_module = match shader_module(&shared, desc.fragment) {
            Ok(m) => m,
            Err(e) => {
                // SAFETY: unused module of this device.
                unsafe { device.destroy_shader_module(vertex_module, None) };
                return Err(e);
            }
        };
        let result = build_pipeline(ctx, &shared, desc, layout.layout, vertex_module, fragment_module);
        // SAFETY: modules are no longer needed once the pipeline exists (or failed).
        unsafe {
            device.destroy_shader_module(vertex_module, None);
            device.destroy_shader_module(fragment_module, None);
        }
        let pipeline = result?;
        shared.set_name(pipeline, desc.name);
        Ok(Self {
            shared,
            pipeline,
            layout,
        })
    }
}

fn build_pipeline(
    ctx: &GpuContext,
    shared: &DeviceShared,
    desc: &GraphicsPipelineDesc<'_>,
    layout: vk::PipelineLayout,
    vertex_module: vk::ShaderModule,
    fragment_module: vk::ShaderModule,
) -> Result<vk::Pipeline> {
    let constants = Specialization::new(desc.constants);
    let specialization = constants.info();
    let stage = |stage, module| {
        let info = vk::PipelineShaderStageCreateInfo::default()
            .stage(stage)
            .module(module)
            .name(c"main");
        match &specialization {
            Some(specialization) => info.specialization_info(specialization),
            None => info,
        }
    };
    let stages = [
        stage(vk::ShaderStageFlags::VERTEX, vertex_module),
        stage(vk::ShaderStageFlags::FRAGMENT, fragment_module),
    ];
    let vertex_bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride: desc.vertex_stride,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let attributes: Vec<_> = desc
        .attributes
        .iter()
        .map(|a| vk::VertexInputAttributeDescription {
            location: a.location,
            binding: 0,
            format: match a.format {
                VertexFormat::Float2 => vk::Format::R32G32_SFLOAT,
                VertexFormat::Float3 => vk::Format::R32G32B32_SFLOAT,
                VertexFormat::Float4 => vk::Format::R32G32B32A32_SFLOAT,
            },
            offset: a.offset,
        })
        .collect();
    // A shader that makes its own vertices (full-screen passes) takes no vertex input.
    let used_bindings = if attributes.is_empty() {
        &vertex_bindings[..0]
    } else {
        &vertex_bindings[..]
    };
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(used_bindings)
        .vertex_attribute_descriptions(&attributes);
    let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(match desc.topology {
        PrimitiveTopology::Triangles => vk::PrimitiveTopology::TRIANGLE_LIST,
        PrimitiveTopology::Lines => vk::PrimitiveTopology::LINE_LIST,
        PrimitiveTopology::Points => vk::PrimitiveTopology::POINT_LIST,
    });
    let viewport = vk::PipelineViewportStateCreateInfo::default()
        .viewport_count(1)
        .scissor_count(1);
    // Cull mode, front face, depth and stencil state are dynamic; these are placeholders.
    let raster = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .line_width(1.0);
    let multisample =
        vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default();
    let attachment = vk::PipelineColorBlendAttachmentState::default();
    let blend_attachments = [match desc.colour_output {
        ColourOutput::Write => attachment.color_write_mask(vk::ColorComponentFlags::RGBA),
        ColourOutput::Off => attachment.color_write_mask(vk::ColorComponentFlags::empty()),
        ColourOutput::Multiply => attachment
            .color_write_mask(
                vk::ColorComponentFlags::R | vk::ColorComponentFlags::G | vk::ColorComponentFlags::B,
            )
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::ZERO)
            .dst_color_blend_factor(vk::BlendFactor::SRC_COLOR)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ZERO)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE)
            .alpha_blend_op(vk::BlendOp::ADD),
        ColourOutput::AlphaBlend => attachment
            .color_write_mask(vk::ColorComponentFlags::RGBA)
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
            .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ONE)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .alpha_blend_op(vk::BlendOp::ADD),
        ColourOutput::Blend(state) => super::blend::attachment(&state),
    }];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&DYNAMIC_STATES);
    assert!(
        !desc.colour_format.is_depth_stencil(),
        "a depth format is not a colour attachment format"
    );
    let colour_formats = [desc.colour_format.vk(ctx)?];
    let depth_format = if desc.depth_stencil {
        Format::DepthStencil.vk(ctx)?
    } else {
        vk::Format::UNDEFINED
    };
    let mut rendering = vk::PipelineRenderingCreateInfo::default()
        .color_attachment_formats(&colour_formats)
        .depth_attachment_format(depth_format)
        .stencil_attachment_format(depth_format);
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .rasterization_state(&raster)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth_stencil)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(layout)
        .push_next(&mut rendering);
    // SAFETY: every pointer in `info` refers to locals alive for the call.
    unsafe {
        shared
            .device
            .create_graphics_pipelines(ctx.pipeline_cache.handle, &[info], None)
    }
    .map(|pipelines| pipelines[0])
    .map_err(|(_, result)| Error::Vulkan {
        call: "vkCreateGraphicsPipelines",
        result: result.into(),
    })
}

impl Drop for GraphicsPipeline {
    fn drop(&mut self) {
        // SAFETY: no submission using the pipeline is pending.
        unsafe {
            let device = &self.shared.device;
            device.destroy_pipeline(self.pipeline, None);
        }
    }
}
