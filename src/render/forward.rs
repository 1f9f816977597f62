//! Forward shading of a [`Scene`] as a frame graph: one depth-tested, Lambert-lit,
//! optionally textured pass, optional post passes, and the readback copy.

use std::cell::{OnceCell, RefCell};
use std::collections::HashMap;

use glam::Vec4;

use super::post::{PostEffect, PostPipelines};
use super::target::OffscreenTarget;
use super::textures::{MipSource, single_texel, upload_image, upload_texture};
use super::uniforms::{DrawPushConstants, FrameUniforms, GpuLight, f32_bytes, u32_bytes};
use crate::error::{Error, Result};
use crate::gpu::shaders::{self, ShaderBinary};
use crate::gpu::{
    Access, BindingKind, Buffer, BufferMemory, BufferUsage, ClearValue, DepthTest, Descriptor, DescriptorSet,
    Format, GpuContext, GraphicsPipeline, GraphicsPipelineDesc, Image, Sampler, ShaderStage, SyncState,
    VertexAttribute, VertexFormat,
};
use crate::graph::{FrameGraph, FrameReport, GraphCache, Handle, ImageSize, QueueType, TransientImageDesc};
use crate::sampling::SamplerDesc;
use crate::scene::{MAX_LIGHTS, MAX_STAGES, Material, Scene, ShadingModel, TextureMapping, chapter_tangents};

/// Bytes per vertex: position (vec3), normal (vec3), uv (vec2), uv1 (vec2), tangent (vec4).
const VERTEX_STRIDE: u32 = 56;
const VERTEX_ATTRIBUTES: [VertexAttribute; 5] = [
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
    VertexAttribute {
        location: 3,
        format: VertexFormat::Float2,
        offset: 32,
    },
    VertexAttribute {
        location: 4,
        format: VertexFormat::Float4,
        offset: 40,
    },
];

/// Descriptor set 0 of every mesh pipeline: frame uniforms, lights, then the base texture,
/// three stage textures, the gloss map, the emission map and the normal map.
const MESH_BINDINGS: [BindingKind; 9] = [
    BindingKind::UniformBuffer,
    BindingKind::StorageBuffer,
    BindingKind::SampledTexture,
    BindingKind::SampledTexture,
    BindingKind::SampledTexture,
    BindingKind::SampledTexture,
    BindingKind::SampledTexture,
    BindingKind::SampledTexture,
    BindingKind::SampledTexture,
];

/// The shader variant a material needs: its shading model and mapping pick the `#define`s
/// (see `glsl/mesh.frag`); texture stages and maps are data, not variants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct MaterialVariant {
    shading: ShadingModel,
    affine: bool,
}

impl MaterialVariant {
    fn of(material: &Material) -> Self {
        Self {
            shading: material.shading,
            affine: material.mapping == TextureMapping::Affine,
        }
    }

    /// The vertex and fragment shaders, or why this combination has none.
    fn shaders(self) -> std::result::Result<(&'static ShaderBinary, &'static ShaderBinary), &'static str> {
        use ShadingModel as S;
        use shaders as sh;
        Ok(match (self.shading, self.affine) {
            (S::Phong, true) => (&sh::MESH_VERT_AFFINE, &sh::MESH_FRAG_PHONG_AFFINE),
            (_, true) => return Err("affine mapping with a shading model other than Phong"),
            (S::Unlit, false) => (&sh::MESH_VERT_PERSPECTIVE, &sh::MESH_FRAG_UNLIT),
            (S::Flat, false) => (&sh::MESH_VERT_FLAT, &sh::MESH_FRAG_FLAT),
            (S::Gouraud, false) => (&sh::MESH_VERT_GOURAUD, &sh::MESH_FRAG_GOURAUD),
            (S::Phong, false) => (&sh::MESH_VERT_PERSPECTIVE, &sh::MESH_FRAG_PHONG),
            (S::BlinnPhong, false) => (&sh::MESH_VERT_PERSPECTIVE, &sh::MESH_FRAG_BLINN),
        })
    }
}

struct GpuMesh {
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
}

impl GpuMesh {
    /// Uploads `mesh` with its tangents (made by the chapter's solve when it has none).
    fn upload(ctx: &GpuContext, name: &str, mesh: &crate::scene::Mesh) -> Result<Self> {
        let tangents = mesh.tangents.clone().unwrap_or_else(|| chapter_tangents(mesh));
        let vertex_bytes = f32_bytes(mesh.vertices.iter().zip(&tangents).flat_map(|(v, t)| {
            v.position
                .to_array()
                .into_iter()
                .chain(v.normal.to_array())
                .chain(v.uv.to_array())
                .chain(v.uv1.to_array())
                .chain(t.to_array())
        }));
        Ok(Self {
            vertices: Buffer::with_data(
                ctx,
                &format!("{name} vertices"),
                &vertex_bytes,
                BufferUsage::VERTEX,
            )?,
            indices: Buffer::with_data(
                ctx,
                &format!("{name} indices"),
                &u32_bytes(&mesh.indices),
                BufferUsage::INDEX,
            )?,
            index_count: mesh.indices.len() as u32,
        })
    }
}

/// GPU copies of a scene's meshes and textures, the pipelines its materials need, and the
/// frame graph cache its frames run through.
pub struct SceneRenderer {
    meshes: Vec<GpuMesh>,
    /// Faceted copies (see [`crate::scene::Mesh::faceted`]) of the meshes flat materials draw.
    faceted: HashMap<usize, GpuMesh>,
    pipelines: HashMap<MaterialVariant, GraphicsPipeline>,
    material_sets: Vec<DescriptorSet>,
    frame_uniforms: Buffer,
    lights: Buffer,
    textures: Vec<Image>,
    // The stand-in for absent textures, kept alive for the descriptor sets.
    _white: Image,
    _flat_normal: Image,
    /// Created on first use of a post effect.
    post: OnceCell<PostPipelines>,
    cache: GraphCache,
    mip_sources: Vec<MipSource>,
    // Kept alive for the descriptor sets that refer to it.
    _sampler: Sampler,
}

impl SceneRenderer {
    /// Uploads `scene`'s meshes and textures (mip chains made on the GPU where the format
    /// allows) and creates the pipelines its materials need, with textures filtered
    /// trilinearly at up to 16× anisotropy. Fails with [`Error::InvalidScene`] on dangling
    /// indices.
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self> {
        Self::with_anisotropy(ctx, scene, 16.0)
    }

    /// [`new`](Self::new) with another maximum anisotropy (1: isotropic). On CPU drivers
    /// anisotropic filtering is expensive: lavapipe's 1080p forward pass of the showcase takes
    /// about three times longer at 16 than at 1.
    pub fn with_anisotropy(ctx: &GpuContext, scene: &Scene, max_anisotropy: f32) -> Result<Self> {
        validate(scene)?;
        let meshes = scene
            .meshes
            .iter()
            .enumerate()
            .map(|(i, mesh)| GpuMesh::upload(ctx, &format!("mesh {i}"), mesh))
            .collect::<Result<Vec<_>>>()?;
        let mut faceted = HashMap::new();
        for object in &scene.objects {
            if scene.materials[object.material].shading == ShadingModel::Flat
                && !faceted.contains_key(&object.mesh)
            {
                let mesh = scene.meshes[object.mesh].faceted();
                let name = format!("mesh {} faceted", object.mesh);
                faceted.insert(object.mesh, GpuMesh::upload(ctx, &name, &mesh)?);
            }
        }
        let (textures, mip_sources): (Vec<Image>, Vec<MipSource>) = scene
            .textures
            .iter()
            .map(|t| upload_texture(ctx, t))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        // Trilinear, anisotropic where the device supports it (gated inside `Sampler::new`).
        let sampler = Sampler::new(ctx, &SamplerDesc::TRILINEAR.with_anisotropy(max_anisotropy))?;
        let lights = Buffer::new(
            ctx,
            "lights",
            MAX_LIGHTS as u64 * GpuLight::SIZE,
            BufferUsage::STORAGE,
            BufferMemory::Upload,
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
                let shaders = variant.shaders().map_err(|why| {
                    Error::InvalidScene(format!("no shader for {why} (material {variant:?})"))
                })?;
                slot.insert(GraphicsPipeline::new(
                    ctx,
                    &GraphicsPipelineDesc {
                        name: &format!("mesh {variant:?}"),
                        vertex: shaders.0,
                        fragment: shaders.1,
                        vertex_stride: VERTEX_STRIDE,
                        attributes: &VERTEX_ATTRIBUTES,
                        bindings: &MESH_BINDINGS,
                        push_constant_size: DrawPushConstants::SIZE,
                        colour_format: Format::Rgba8Unorm,
                        depth: Some(DepthTest { write: true }),
                        cull_back_faces: true,
                    },
                )?);
            }
        }
        // 1x1 stand-ins where a material has no texture or map: white multiplies by one, and
        // emission is scaled by its colour (zero unless set).
        let white = upload_image(ctx, &single_texel("white", Format::Rgba8Unorm), &[255; 4])?;
        let flat_normal = upload_image(
            ctx,
            &single_texel("flat normal", Format::Rgba8Unorm),
            &[128, 128, 255, 255],
        )?;
        let material_sets = scene
            .materials
            .iter()
            .map(|material| {
                let texture = |index: Option<usize>| {
                    Descriptor::Texture(index.map_or(&white, |t| &textures[t]), &sampler)
                };
                let stage = |i: usize| texture(material.stages.get(i).map(|s| s.texture));
                let descriptors = [
                    Descriptor::Uniform(&frame_uniforms),
                    Descriptor::Storage(&lights),
                    texture(material.base_texture),
                    stage(0),
                    stage(1),
                    stage(2),
                    texture(material.gloss_map),
                    texture(material.emission_map),
                    Descriptor::Texture(
                        material.normal_map.map_or(&flat_normal, |t| &textures[t]),
                        &sampler,
                    ),
                ];
                DescriptorSet::new(ctx, &pipelines[&MaterialVariant::of(material)], &descriptors)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            meshes,
            faceted,
            pipelines,
            material_sets,
            frame_uniforms,
            lights,
            textures,
            _white: white,
            _flat_normal: flat_normal,
            post: OnceCell::new(),
            cache: GraphCache::default(),
            mip_sources,
            _sampler: sampler,
        })
    }

    /// How each texture's mip chain was made (GPU blits, or the CPU fallback).
    pub fn mip_sources(&self) -> &[MipSource] {
        &self.mip_sources
    }

    /// Draws `scene` (the one this renderer was built from, possibly with a moved camera,
    /// light or transforms) into `target` and reads the colour back.
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        let mut cache = std::mem::take(&mut self.cache);
        let result = self.render_with(ctx, scene, target, &[], &mut cache);
        self.cache = cache;
        result
    }

    /// Like [`render`](Self::render), then applies `post` effects in order, each a pass
    /// sampling the previous one's output, through `cache`.
    pub fn render_with(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
        target: &OffscreenTarget,
        post: &[PostEffect],
        cache: &mut GraphCache,
    ) -> Result<(image::RgbaImage, FrameReport)> {
        self.check_scene(scene)?;
        self.write_uniforms(scene, target);
        let keep = RefCell::new(Vec::new());
        let graph = self.build_frame(ctx, scene, target, post, &keep)?;
        let report = graph.execute(ctx, cache)?;
        drop(keep);
        Ok((target.readback.rgba8(), report))
    }

    fn check_scene(&self, scene: &Scene) -> Result<()> {
        validate(scene)?;
        if scene.meshes.len() != self.meshes.len() || scene.materials.len() != self.material_sets.len() {
            return Err(Error::InvalidScene(
                "the scene's meshes or materials changed since upload".into(),
            ));
        }
        Ok(())
    }

    fn write_uniforms(&mut self, scene: &Scene, target: &OffscreenTarget) {
        let aspect = target.width() as f32 / target.height() as f32;
        let uniforms = FrameUniforms {
            view_proj: scene.camera.view_projection(aspect),
            eye: scene.camera.eye,
            light_count: scene.lights.len() as u32,
        };
        self.frame_uniforms.write(0, &uniforms.to_bytes());
        let bytes: Vec<u8> = scene.lights.iter().flat_map(GpuLight::bytes).collect();
        self.lights.write(0, &bytes);
    }

    /// The frame graph of one frame: the forward pass (into `target`, or into a transient when
    /// post effects follow), the post passes, and the readback copy. Descriptor sets the post
    /// passes create go into `keep`.
    pub fn build_frame<'a>(
        &'a self,
        ctx: &'a GpuContext,
        scene: &'a Scene,
        target: &'a OffscreenTarget,
        post: &[PostEffect],
        keep: &'a RefCell<Vec<DescriptorSet>>,
    ) -> Result<FrameGraph<'a>> {
        if !post.is_empty() && self.post.get().is_none() {
            let _ = self.post.set(PostPipelines::new(ctx)?);
        }
        let mut graph = FrameGraph::new(target.width(), target.height());
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let output = target.import_colour(&mut graph);
        let depth = graph.create_image(
            "depth",
            TransientImageDesc::new(ImageSize::Output, Format::DepthStencil),
        );
        let uniforms =
            graph.import_buffer("frame uniforms", &self.frame_uniforms, SyncState::UNDEFINED, None);
        let lights = graph.import_buffer("lights", &self.lights, SyncState::UNDEFINED, None);
        let textures: Vec<Handle> = self
            .textures
            .iter()
            .zip(&scene.textures)
            .map(|(image, t)| graph.import_image(&t.name, image, sampled, Some(sampled)))
            .collect();
        let mut faceted: Vec<_> = self.faceted.iter().collect();
        faceted.sort_by_key(|(i, _)| **i);
        let meshes: Vec<(Handle, Handle)> = self
            .meshes
            .iter()
            .enumerate()
            .map(|(i, m)| (format!("mesh {i}"), m))
            .chain(faceted.into_iter().map(|(i, m)| (format!("mesh {i} faceted"), m)))
            .map(|(name, m)| {
                let v = graph.import_buffer(
                    &format!("{name} vertices"),
                    &m.vertices,
                    SyncState::UNDEFINED,
                    None,
                );
                let ix =
                    graph.import_buffer(&format!("{name} indices"), &m.indices, SyncState::UNDEFINED, None);
                (v, ix)
            })
            .collect();

        let scene_colour = if post.is_empty() {
            output
        } else {
            graph.create_image(
                "scene colour",
                TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm),
            )
        };
        let forward = graph.add_pass("forward", QueueType::Graphics);
        let mut colour = graph.clear(
            forward,
            scene_colour,
            Access::ColourAttachment,
            ClearValue::Colour(scene.background),
        );
        graph.clear(
            forward,
            depth,
            Access::DepthStencilWrite,
            ClearValue::DepthStencil(1.0, 0),
        );
        graph.read(forward, uniforms, Access::UniformBuffer(ShaderStage::Vertex));
        graph.read(forward, lights, Access::StorageRead(ShaderStage::Vertex));
        graph.read(forward, lights, Access::StorageRead(ShaderStage::Fragment));
        for &texture in &textures {
            graph.read(forward, texture, Access::SampledRead(ShaderStage::Fragment));
        }
        for &(v, ix) in &meshes {
            graph.read(forward, v, Access::VertexBuffer);
            graph.read(forward, ix, Access::IndexBuffer);
        }
        graph.set_record(forward, move |pass| {
            let rec = pass.recorder();
            for object in &scene.objects {
                let material = &scene.materials[object.material];
                let pipeline = &self.pipelines[&MaterialVariant::of(material)];
                let mesh = match material.shading {
                    ShadingModel::Flat => &self.faceted[&object.mesh],
                    _ => &self.meshes[object.mesh],
                };
                rec.bind_pipeline(pipeline);
                rec.bind_descriptor_set(pipeline, &self.material_sets[object.material]);
                let draw = DrawPushConstants::new(object.transform, material);
                rec.push_constants(pipeline, &draw.to_bytes());
                rec.bind_vertex_buffer(&mesh.vertices);
                rec.bind_index_buffer(&mesh.indices);
                rec.draw_indexed(mesh.index_count, 0);
            }
            Ok(())
        });

        for (i, &effect) in post.iter().enumerate() {
            let destination = if i + 1 == post.len() {
                output
            } else {
                graph.create_image(
                    &format!("post {i} colour"),
                    TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm),
                )
            };
            let pipelines = self.post.get().expect("created above");
            colour = pipelines.add_pass(ctx, &mut graph, effect, colour, destination, keep);
        }

        target.add_readback_pass(&mut graph, colour);
        Ok(graph)
    }
}

fn validate(scene: &Scene) -> Result<()> {
    if scene.lights.len() > MAX_LIGHTS {
        return Err(Error::InvalidScene(format!(
            "{} lights, more than the {MAX_LIGHTS} a scene may have",
            scene.lights.len()
        )));
    }
    for light in &scene.lights {
        light.validate().map_err(Error::InvalidScene)?;
    }
    for (i, material) in scene.materials.iter().enumerate() {
        let name = if material.name.is_empty() {
            format!("material {i}")
        } else {
            format!("material `{}`", material.name)
        };
        let maps = [
            ("base texture", material.base_texture),
            ("gloss map", material.gloss_map),
            ("emission map", material.emission_map),
            ("normal map", material.normal_map),
        ]
        .into_iter()
        .chain(material.stages.iter().enumerate().map(|(k, st)| {
            (
                ["stage 0", "stage 1", "stage 2", "stage 3+"][k.min(3)],
                Some(st.texture),
            )
        }));
        for (map, index) in maps {
            if let Some(t) = index.filter(|&t| t >= scene.textures.len()) {
                return Err(Error::InvalidScene(format!(
                    "{name}: its {map} is texture {t}, but the scene has {} textures",
                    scene.textures.len()
                )));
            }
        }
        if material.stages.len() > MAX_STAGES {
            return Err(Error::InvalidScene(format!(
                "{name} has {} texture stages; at most {MAX_STAGES}",
                material.stages.len()
            )));
        }
        if material.stages.iter().any(|st| st.uv_set > 1) {
            return Err(Error::InvalidScene(format!(
                "{name}: a stage names a UV set other than 0 or 1"
            )));
        }
        if !material.emission.is_finite() {
            return Err(Error::InvalidScene(format!("{name} has a non-finite emission")));
        }
        if !material.specular.is_finite() || !material.shininess.is_finite() || material.shininess < 0.0 {
            return Err(Error::InvalidScene(format!(
                "{name} has a non-finite specular colour or exponent"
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

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::scene::{Attenuation, Light, LightKind, default_scene};

    #[test]
    fn a_missing_map_names_the_material_and_the_map() {
        let mut scene = default_scene();
        scene.materials[2].name = "blue".into();
        scene.materials[2].gloss_map = Some(99);
        let e = validate(&scene).unwrap_err().to_string();
        assert!(
            e.contains("material `blue`") && e.contains("gloss map") && e.contains("texture 99"),
            "{e}"
        );
        let mut scene = default_scene();
        scene.materials[0].emission_map = Some(98);
        let e = validate(&scene).unwrap_err().to_string();
        assert!(e.contains("material 0") && e.contains("emission map"), "{e}");
    }

    #[test]
    fn bad_lights_are_refused_before_any_gpu_work() {
        let mut scene = default_scene();
        scene.lights.push(Light {
            name: "broken bulb".into(),
            colour: Vec3::ONE,
            kind: LightKind::Point {
                position: Vec3::ZERO,
                attenuation: Attenuation {
                    constant: 0.0,
                    linear: 0.0,
                    quadratic: 0.0,
                },
            },
        });
        let e = validate(&scene).unwrap_err().to_string();
        assert!(e.contains("broken bulb") && e.contains("a = b = c = 0"), "{e}");
    }
}
