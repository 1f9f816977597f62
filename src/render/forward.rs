//! Forward shading of a [`Scene`]: one pass, depth-tested, Lambert-lit, optionally textured.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use glam::Vec4;

use super::target::OffscreenTarget;
use super::uniforms::{DrawPushConstants, FrameUniforms, f32_bytes, u32_bytes};
use crate::error::{Error, Result};
use crate::gpu::shaders::{self, ShaderBinary};
use crate::gpu::{
    BindingKind, Buffer, BufferMemory, BufferUsage, ColourLoad, DepthTest, Descriptor, DescriptorSet, Format,
    GpuContext, GraphicsPipeline, GraphicsPipelineDesc, Image, ImageState, Sampler, SamplerDesc,
    VertexAttribute, VertexFormat, upload_texture_rgba8,
};
use crate::reference::mip::mip_chain;
use crate::scene::{Material, Scene};

/// Bytes per vertex: position (vec3), normal (vec3), uv (vec2).
const VERTEX_STRIDE: u32 = 32;
const VERTEX_ATTRIBUTES: [VertexAttribute; 3] = [
    VertexAttribute {
        location: 0,
        format: VertexFormat::Float3,
        offset: 0,
    },
    VertexAttribute {
        location: 1,
        format: VertexFormat::Float3,
        offset: 12,
    },
    VertexAttribute {
        location: 2,
        format: VertexFormat::Float2,
        offset: 24,
    },
];

/// The shader variant a material needs: its feature set picks the `#define`s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum MaterialVariant {
    Colour,
    Textured,
}

impl MaterialVariant {
    fn of(material: &Material) -> Self {
        if material.base_texture.is_some() {
            Self::Textured
        } else {
            Self::Colour
        }
    }

    fn fragment_shader(self) -> &'static ShaderBinary {
        match self {
            Self::Colour => &shaders::MESH_FRAG_COLOUR,
            Self::Textured => &shaders::MESH_FRAG_TEXTURED,
        }
    }

    fn bindings(self) -> &'static [BindingKind] {
        match self {
            Self::Colour => &[BindingKind::UniformBuffer],
            Self::Textured => &[BindingKind::UniformBuffer, BindingKind::SampledTexture],
        }
    }
}

struct GpuMesh {
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
}

/// Where the time of one frame went.
#[derive(Debug, Clone, Copy, Default)]
pub struct FrameTimings {
    /// Recording, submitting and waiting for the draw submission.
    pub draw: Duration,
    /// Copying the colour target to host memory and waiting for it.
    pub readback: Duration,
}

/// GPU copies of a scene's meshes and textures, and the pipelines its materials need.
pub struct SceneRenderer {
    meshes: Vec<GpuMesh>,
    pipelines: HashMap<MaterialVariant, GraphicsPipeline>,
    material_sets: Vec<DescriptorSet>,
    frame_uniforms: Buffer,
    // Kept alive for the descriptor sets that refer to them.
    _textures: Vec<Image>,
    _sampler: Sampler,
}

impl SceneRenderer {
    /// Uploads `scene`'s meshes and textures (with CPU-built mip chains) and creates the
    /// pipelines its materials need. Fails with [`Error::InvalidScene`] on dangling indices.
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self> {
        validate(scene)?;
        let meshes = scene
            .meshes
            .iter()
            .enumerate()
            .map(|(i, mesh)| {
                let vertex_bytes = f32_bytes(mesh.vertices.iter().flat_map(|v| {
                    v.position
                        .to_array()
                        .into_iter()
                        .chain(v.normal.to_array())
                        .chain(v.uv.to_array())
                }));
                Ok(GpuMesh {
                    vertices: Buffer::with_data(
                        ctx,
                        &format!("mesh {i} vertices"),
                        &vertex_bytes,
                        BufferUsage::VERTEX,
                    )?,
                    indices: Buffer::with_data(
                        ctx,
                        &format!("mesh {i} indices"),
                        &u32_bytes(&mesh.indices),
                        BufferUsage::INDEX,
                    )?,
                    index_count: mesh.indices.len() as u32,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let textures = scene
            .textures
            .iter()
            .map(|t| {
                let levels: Vec<Vec<u8>> = mip_chain(&t.image).into_iter().map(|l| l.into_raw()).collect();
                upload_texture_rgba8(ctx, &t.name, t.image.width(), t.image.height(), &levels)
            })
            .collect::<Result<Vec<_>>>()?;
        // Trilinear, anisotropic where the device supports it (gated inside `Sampler::new`).
        let sampler = Sampler::new(
            ctx,
            &SamplerDesc {
                linear: true,
                linear_mips: true,
                repeat: true,
                max_anisotropy: Some(16.0),
            },
        )?;
        let frame_uniforms = Buffer::new(
            ctx,
            "frame uniforms",
            FrameUniforms::SIZE,
            BufferUsage::UNIFORM,
            BufferMemory::Upload,
        )?;

        let mut pipelines = HashMap::new();
        for material in &scene.materials {
            let variant = MaterialVariant::of(material);
            if let std::collections::hash_map::Entry::Vacant(slot) = pipelines.entry(variant) {
                let pipeline = GraphicsPipeline::new(
                    ctx,
                    &GraphicsPipelineDesc {
                        name: &format!("mesh {variant:?}"),
                        vertex: &shaders::MESH_VERT,
                        fragment: variant.fragment_shader(),
                        vertex_stride: VERTEX_STRIDE,
                        attributes: &VERTEX_ATTRIBUTES,
                        bindings: variant.bindings(),
                        push_constant_size: DrawPushConstants::SIZE,
                        colour_format: Format::Rgba8Unorm,
                        depth: Some(DepthTest { write: true }),
                        cull_back_faces: true,
                    },
                )?;
                slot.insert(pipeline);
            }
        }
        let material_sets = scene
            .materials
            .iter()
            .map(|material| {
                let variant = MaterialVariant::of(material);
                let mut descriptors = vec![Descriptor::Uniform(&frame_uniforms)];
                if let Some(texture) = material.base_texture {
                    descriptors.push(Descriptor::Texture(&textures[texture], &sampler));
                }
                DescriptorSet::new(ctx, &pipelines[&variant], &descriptors)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            meshes,
            pipelines,
            material_sets,
            frame_uniforms,
            _textures: textures,
            _sampler: sampler,
        })
    }

    /// Draws `scene` (the one this renderer was built from, possibly with a moved camera,
    /// light or transforms) into `target` and reads the colour back.
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
    ) -> Result<(image::RgbaImage, FrameTimings)> {
        validate(scene)?;
        if scene.meshes.len() != self.meshes.len() || scene.materials.len() != self.material_sets.len() {
            return Err(Error::InvalidScene(
                "the scene's meshes or materials changed since upload".into(),
            ));
        }
        let aspect = target.width() as f32 / target.height() as f32;
        let uniforms = FrameUniforms {
            view_proj: scene.camera.view_projection(aspect),
            light_direction: scene.light.direction.normalize().extend(0.0),
            light_colour: scene.light.colour.extend(0.0),
            ambient: scene.ambient.extend(0.0),
        };
        self.frame_uniforms.write(0, &uniforms.to_bytes());

        let started = Instant::now();
        ctx.submit_and_wait("forward frame", |rec| {
            rec.transition(
                &target.colour,
                ImageState::Undefined,
                ImageState::ColourAttachment,
            );
            rec.transition(
                &target.depth,
                ImageState::Undefined,
                ImageState::DepthStencilAttachment,
            );
            rec.begin_label("forward pass");
            rec.begin_rendering(
                &target.colour,
                ColourLoad::Clear(scene.background),
                Some((&target.depth, 1.0)),
            );
            for object in &scene.objects {
                let material = &scene.materials[object.material];
                let pipeline = &self.pipelines[&MaterialVariant::of(material)];
                let mesh = &self.meshes[object.mesh];
                rec.bind_pipeline(pipeline);
                rec.bind_descriptor_set(pipeline, &self.material_sets[object.material]);
                let draw = DrawPushConstants {
                    model: object.transform,
                    base_colour: material.base_colour,
                };
                rec.push_constants(pipeline, &draw.to_bytes());
                rec.bind_vertex_buffer(&mesh.vertices);
                rec.bind_index_buffer(&mesh.indices);
                rec.draw_indexed(mesh.index_count, 0);
            }
            rec.end_rendering();
            rec.end_label();
            rec.transition(
                &target.colour,
                ImageState::ColourAttachment,
                ImageState::TransferSrc,
            );
            Ok(())
        })?;
        let draw = started.elapsed();

        let started = Instant::now();
        ctx.submit_and_wait("readback", |rec| {
            target.readback.record(rec, &target.colour);
            Ok(())
        })?;
        let image = target.readback.rgba8();
        Ok((
            image,
            FrameTimings {
                draw,
                readback: started.elapsed(),
            },
        ))
    }
}

fn validate(scene: &Scene) -> Result<()> {
    for (i, material) in scene.materials.iter().enumerate() {
        if let Some(t) = material.base_texture.filter(|&t| t >= scene.textures.len()) {
            return Err(Error::InvalidScene(format!(
                "material {i} uses texture {t}, but there are {}",
                scene.textures.len()
            )));
        }
        if material.base_colour.cmplt(Vec4::ZERO).any() || !material.base_colour.is_finite() {
            return Err(Error::InvalidScene(format!(
                "material {i} has a negative or non-finite base colour"
            )));
        }
    }
    for (i, object) in scene.objects.iter().enumerate() {
        if object.mesh >= scene.meshes.len() {
            return Err(Error::InvalidScene(format!(
                "object {i} uses mesh {}, but there are {}",
                object.mesh,
                scene.meshes.len()
            )));
        }
        if object.material >= scene.materials.len() {
            return Err(Error::InvalidScene(format!(
                "object {i} uses material {}, but there are {}",
                object.material,
                scene.materials.len()
            )));
        }
    }
    for (i, mesh) in scene.meshes.iter().enumerate() {
        if let Some(&bad) = mesh
            .indices
            .iter()
            .find(|&&index| index as usize >= mesh.vertices.len())
        {
            return Err(Error::InvalidScene(format!(
                "mesh {i} has index {bad} past its {} vertices",
                mesh.vertices.len()
            )));
        }
        if mesh.indices.len() % 3 != 0 {
            return Err(Error::InvalidScene(format!(
                "mesh {i} has {} indices, not a multiple of 3",
                mesh.indices.len()
            )));
        }
    }
    Ok(())
}
