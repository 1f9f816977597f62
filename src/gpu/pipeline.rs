//! Graphics pipelines for dynamic rendering, their descriptor sets, and samplers.

use std::sync::Arc;

use ash::vk;

use super::context::{DeviceShared, GpuContext};
use super::memory::{Buffer, Format, Image};
use super::sampler::Sampler;
use super::shaders::{ShaderBinary, ShaderStage};
use crate::error::{Error, Result, vk_error};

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

/// What a descriptor binding holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BindingKind {
    /// A uniform buffer, seen by vertex and fragment shaders.
    UniformBuffer,
    /// A combined image sampler, seen by fragment shaders.
    SampledTexture,
}

/// Depth testing for a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DepthTest {
    /// Whether passing fragments write depth.
    pub write: bool,
}

/// Describes a graphics pipeline (triangle lists, one colour attachment).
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
    /// Descriptor set 0, binding `i` is `bindings[i]`.
    pub bindings: &'a [BindingKind],
    /// Push-constant bytes (vertex and fragment stages).
    pub push_constant_size: u32,
    /// Colour attachment format.
    pub colour_format: Format,
    /// Depth testing (LESS) against a [`Format::DepthStencil`] attachment, or none.
    pub depth: Option<DepthTest>,
    /// Cull back faces (counter-clockwise front faces).
    pub cull_back_faces: bool,
}

/// A graphics pipeline with its layout and descriptor-set layout.
pub struct GraphicsPipeline {
    shared: Arc<DeviceShared>,
    pub(crate) pipeline: vk::Pipeline,
    pub(crate) layout: vk::PipelineLayout,
    pub(crate) set_layout: vk::DescriptorSetLayout,
    bindings: Vec<BindingKind>,
}

fn shader_module(shared: &DeviceShared, binary: &ShaderBinary) -> Result<vk::ShaderModule> {
    let info = vk::ShaderModuleCreateInfo::default().code(binary.spirv);
    // SAFETY: the words are SPIR-V produced by shaderc at build time.
    unsafe { shared.device.create_shader_module(&info, None) }.map_err(vk_error("vkCreateShaderModule"))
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
        let layout_bindings: Vec<_> = desc
            .bindings
            .iter()
            .enumerate()
            .map(|(i, kind)| {
                let (ty, stages) = descriptor_type(*kind);
                vk::DescriptorSetLayoutBinding::default()
                    .binding(i as u32)
                    .descriptor_type(ty)
                    .descriptor_count(1)
                    .stage_flags(stages)
            })
            .collect();
        let set_info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&layout_bindings);
        // SAFETY: valid device and create info.
        let set_layout = unsafe { device.create_descriptor_set_layout(&set_info, None) }
            .map_err(vk_error("vkCreateDescriptorSetLayout"))?;
        let mut pipeline = Self {
            shared: shared.clone(),
            pipeline: vk::Pipeline::null(),
            layout: vk::PipelineLayout::null(),
            set_layout,
            bindings: desc.bindings.to_vec(),
        };
        let ranges = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            offset: 0,
            size: desc.push_constant_size,
        }];
        let set_layouts = [set_layout];
        let mut layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts);
        if desc.push_constant_size > 0 {
            layout_info = layout_info.push_constant_ranges(&ranges);
        }
        // SAFETY: valid device and create info.
        pipeline.layout = unsafe { device.create_pipeline_layout(&layout_info, None) }
            .map_err(vk_error("vkCreatePipelineLayout"))?;

        let vertex_module = shader_module(&shared, desc.vertex)?;
        let fragment_module = match shader_module(&shared, desc.fragment) {
            Ok(m) => m,
            Err(e) => {
                // SAFETY: unused module of this device.
                unsafe { device.destroy_shader_module(vertex_module, None) };
                return Err(e);
            }
        };
        let result = build_pipeline(
            ctx,
            &shared,
            desc,
            pipeline.layout,
            vertex_module,
            fragment_module,
        );
        // SAFETY: modules are no longer needed once the pipeline exists (or failed).
        unsafe {
            device.destroy_shader_module(vertex_module, None);
            device.destroy_shader_module(fragment_module, None);
        }
        pipeline.pipeline = result?;
        shared.set_name(pipeline.pipeline, desc.name);
        Ok(pipeline)
    }
}

fn descriptor_type(kind: BindingKind) -> (vk::DescriptorType, vk::ShaderStageFlags) {
    match kind {
        BindingKind::UniformBuffer => (
            vk::DescriptorType::UNIFORM_BUFFER,
            vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
        ),
        BindingKind::SampledTexture => (
            vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            vk::ShaderStageFlags::FRAGMENT,
        ),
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
    let stages = [
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::VERTEX)
            .module(vertex_module)
            .name(c"main"),
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::FRAGMENT)
            .module(fragment_module)
            .name(c"main"),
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
    let input_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default()
        .viewport_count(1)
        .scissor_count(1);
    let raster = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(if desc.cull_back_faces {
            vk::CullModeFlags::BACK
        } else {
            vk::CullModeFlags::NONE
        })
        .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
        .line_width(1.0);
    let multisample =
        vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(desc.depth.is_some())
        .depth_write_enable(desc.depth.is_some_and(|d| d.write))
        .depth_compare_op(vk::CompareOp::LESS);
    let blend_attachments =
        [vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA)];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    assert!(
        !desc.colour_format.is_depth_stencil(),
        "a depth format is not a colour attachment format"
    );
    let colour_formats = [desc.colour_format.vk(ctx)?];
    let depth_format = match desc.depth {
        Some(_) => Format::DepthStencil.vk(ctx)?,
        None => vk::Format::UNDEFINED,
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
            .create_graphics_pipelines(vk::PipelineCache::null(), &[info], None)
    }
    .map(|pipelines| pipelines[0])
    .map_err(|(_, result)| Error::Vulkan {
        call: "vkCreateGraphicsPipelines",
        result,
    })
}

impl Drop for GraphicsPipeline {
    fn drop(&mut self) {
        // SAFETY: no submission using the pipeline is pending.
        unsafe {
            let device = &self.shared.device;
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

/// What one binding of a [`DescriptorSet`] points at.
pub enum Descriptor<'a> {
    /// A uniform buffer (whole).
    Uniform(&'a Buffer),
    /// A texture in [`ImageState::FragmentSampled`](super::ImageState::FragmentSampled) and
    /// its sampler.
    Texture(&'a Image, &'a Sampler),
}

/// Descriptor set 0 of a pipeline, in a pool of its own sized exactly for it.
pub struct DescriptorSet {
    shared: Arc<DeviceShared>,
    pool: vk::DescriptorPool,
    pub(crate) set: vk::DescriptorSet,
}

impl DescriptorSet {
    /// Allocates and writes a set for `pipeline`; `descriptors[i]` fills binding `i`.
    pub fn new(
        ctx: &GpuContext,
        pipeline: &GraphicsPipeline,
        descriptors: &[Descriptor<'_>],
    ) -> Result<Self> {
        assert_eq!(
            descriptors.len(),
            pipeline.bindings.len(),
            "one descriptor per pipeline binding"
        );
        let device = &ctx.shared.device;
        let sizes: Vec<_> = pipeline
            .bindings
            .iter()
            .map(|&kind| vk::DescriptorPoolSize {
                ty: descriptor_type(kind).0,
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
        let layouts = [pipeline.set_layout];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        this.set = unsafe { device.allocate_descriptor_sets(&alloc) }
            .map_err(vk_error("vkAllocateDescriptorSets"))?[0];

        let buffer_infos: Vec<_> = descriptors
            .iter()
            .map(|d| match d {
                Descriptor::Uniform(b) => vec![vk::DescriptorBufferInfo {
                    buffer: b.raw,
                    offset: 0,
                    range: vk::WHOLE_SIZE,
                }],
                Descriptor::Texture(..) => vec![],
            })
            .collect();
        let image_infos: Vec<_> = descriptors
            .iter()
            .map(|d| match d {
                Descriptor::Texture(image, sampler) => vec![vk::DescriptorImageInfo {
                    sampler: sampler.raw,
                    image_view: image.view,
                    image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                }],
                Descriptor::Uniform(_) => vec![],
            })
            .collect();
        let writes: Vec<_> = descriptors
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let write = vk::WriteDescriptorSet::default()
                    .dst_set(this.set)
                    .dst_binding(i as u32);
                match (d, pipeline.bindings[i]) {
                    (Descriptor::Uniform(_), BindingKind::UniformBuffer) => write
                        .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                        .buffer_info(&buffer_infos[i]),
                    (Descriptor::Texture(..), BindingKind::SampledTexture) => write
                        .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                        .image_info(&image_infos[i]),
                    _ => panic!("descriptor {i} does not match the pipeline's binding kind"),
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
