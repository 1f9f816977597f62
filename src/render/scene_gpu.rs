//! A scene's data on the GPU, uploaded once: meshes (and faceted copies for flat shading),
//! textures each with its own sampler, the material buffer and each material's texture set,
//! the pipelines its materials need, and the list of draws.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use super::deform::SceneDeform;
use super::environment::EnvironmentGpu;
use super::ibl::IblNodes;
use super::layouts::{GpuMaterial, f32_bytes};
use super::light_kinds::LightKinds;
use super::mesh_pipelines::{MaterialPipelines, MeshShaders, make_pipelines};
use super::passes::mips::MipSource;
use super::textures::{TextureUploader, single_texel, upload_image};
use crate::error::{Error, Result, StaleUpload};
use crate::gpu::IndexWidth;
use crate::gpu::{Access, ShaderStage, SyncState};
use crate::gpu::{
    Buffer, BufferUsage, Descriptor, DescriptorSet, Format, GpuContext, GraphicsPipeline, Image, Sampler,
    SamplerCache,
};
use crate::graph::{BufferNode, FrameGraph, ImageNode};
use crate::scene::{Mesh, Scene, ShadingModel, Topology, chapter_tangents};

/// How a scene is uploaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UploadOptions {
    /// Every texture's anisotropy is capped at this (1: isotropic). On CPU drivers
    /// anisotropic filtering is expensive: lavapipe's 1080p opaque pass of the showcase takes
    /// about three times longer at 16 than at 1.
    pub max_anisotropy: f32,
    /// Whether each set of material features gets its own pipelines.
    pub material_pipelines: MaterialPipelines,
}

impl Default for UploadOptions {
    /// Anisotropy up to 16×, specialised pipelines.
    fn default() -> Self {
        Self {
            max_anisotropy: 16.0,
            material_pipelines: MaterialPipelines::Specialised,
        }
    }
}

/// A mesh's vertex and index buffers.
pub(crate) struct GpuMesh {
    pub(crate) vertices: Buffer,
    pub(crate) indices: Buffer,
    pub(crate) index_count: u32,
    pub(crate) index_width: IndexWidth,
}

impl GpuMesh {
    /// Uploads `mesh` with its tangents (made by the chapter's solve when it has none).
    fn upload(ctx: &GpuContext, name: &str, mesh: &Mesh) -> Result<Self> {
        let tangents = match (&mesh.tangents, mesh.topology) {
            (Some(t), _) => t.clone(),
            (None, Topology::Triangles) => chapter_tangents(mesh),
            (None, _) => vec![glam::Vec4::X; mesh.vertices.len()],
        };
        let white = vec![glam::Vec4::ONE; mesh.vertices.len()];
        let colours = mesh.colours.as_ref().unwrap_or(&white);
        let vertex_bytes = f32_bytes(mesh.vertices.iter().zip(&tangents).zip(colours).flat_map(
            |((v, t), c)| {
                v.position
                    .to_array()
                    .into_iter()
                    .chain(v.normal.to_array())
                    .chain(v.uv.to_array())
                    .chain(v.uv1.to_array())
                    .chain(t.to_array())
                    .chain(c.to_array())
            },
        ));
        // Vulkan has no empty buffers.
        let vertex_bytes = if vertex_bytes.is_empty() {
            vec![0; 4]
        } else {
            vertex_bytes
        };
        // The narrowest indices the device takes: a glTF file's u8 indices stay 8-bit where
        // VK_EXT_index_type_uint8 is enabled, and are widened (to 16 bits) elsewhere.
        let index_width = IndexWidth::for_vertices(mesh.vertices.len(), ctx.capabilities().index_type_uint8);
        let index_bytes = if mesh.indices.is_empty() {
            vec![0; 4]
        } else {
            index_width.pack(&mesh.indices)
        };
        Ok(Self {
            vertices: Buffer::with_data(
                ctx,
                &format!("{name} vertices"),
                &vertex_bytes,
                BufferUsage::VERTEX,
            )?,
            indices: Buffer::with_data(ctx, &format!("{name} indices"), &index_bytes, BufferUsage::INDEX)?,
            index_count: mesh.indices.len() as u32,
            index_width,
        })
    }
}

/// Which mesh buffers a draw uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MeshRef {
    /// `meshes[i]`.
    Plain(usize),
    /// The faceted copy of `meshes[i]` (flat shading).
    Faceted(usize),
}

/// One draw: an object with its material.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DrawItem {
    pub(crate) object: u32,
    /// Its place in the draw order, and in the draw list the vertex shader finds its object
    /// in (its instance index).
    pub(crate) slot: u32,
    pub(crate) material: u32,
    pub(crate) mesh: MeshRef,
    /// Its shaders, unfogged and for every kind of light.
    pub(crate) shaders: MeshShaders,
    /// Whether its material reflects or refracts the environment (capture views skip it).
    pub(crate) uses_environment: bool,
    /// Whether back faces are drawn too.
    pub(crate) double_sided: bool,
}

impl DrawItem {
    /// The shaders it is drawn with in a frame with fog or without (a material that opts
    /// out is told so by its `fogged` field, not by another pipeline) and with lights of
    /// `frame_lights`' kinds.
    pub(crate) fn shaders_in(&self, frame_fogged: bool, frame_lights: LightKinds) -> MeshShaders {
        self.shaders.with_fog(frame_fogged).with_lights(frame_lights)
    }
}

/// A scene's meshes, textures, materials and pipelines on the GPU.
pub struct SceneGpu {
    pub(crate) meshes: Vec<GpuMesh>,
    /// Faceted copies (see [`Mesh::faceted`]) of the meshes flat materials draw, by mesh.
    pub(crate) faceted: BTreeMap<usize, GpuMesh>,
    pub(crate) textures: Vec<Image>,
    mip_sources: Vec<MipSource>,
    /// Each texture's sampler; kept alive for the material sets.
    _samplers: Vec<Arc<Sampler>>,
    /// 1×1 stand-ins where a material has no texture (white) or normal map (flat), and their
    /// sampler; kept alive for the material sets.
    _stand_ins: (Image, Image, Arc<Sampler>),
    /// The material buffer (std430 [`GpuMaterial`]s).
    pub(crate) materials: Buffer,
    /// Descriptor set 1 of each material.
    pub(crate) material_sets: Vec<DescriptorSet>,
    pub(crate) pipelines: HashMap<MeshShaders, GraphicsPipeline>,
    /// Every object's draw, grouped by pipeline, then material, then mesh.
    pub(crate) draws: Vec<DrawItem>,
    /// The draws' shaders (unfogged, for every kind of light), each once: what a frame's
    /// pipelines are made from.
    draw_shaders: Vec<MeshShaders>,
    /// Each object's place in `draws` (every object has one draw).
    object_draws: Vec<u32>,
    /// The object of each draw, in draw order (u32s): instance `i` of a draw draws object
    /// `draw_objects[i]`, so one instanced draw makes every object of one mesh and material
    /// wherever they lie in the scene.
    pub(crate) draw_objects: Buffer,
    /// Each mesh's bounds centre in its own space.
    pub(crate) mesh_centres: Vec<glam::Vec3>,
    clip_planes: bool,
    /// Whether pipelines are specialised by the frame's kinds of light (as by material
    /// features: not with [`MaterialPipelines::Shared`]).
    specialised_lights: bool,
    /// The environment map (1×1 black stand-ins without one).
    pub(crate) environment: EnvironmentGpu,
    /// Black stand-ins bound where a pass writes the environment (its capture views).
    pub(crate) no_environment: EnvironmentGpu,
    /// Skin vertices and morph deltas.
    pub(crate) deform: SceneDeform,
    /// The materials as uploaded (or last updated): a frame whose materials differ is
    /// refused, so that an edit is never silently ignored.
    uploaded_materials: Vec<crate::scene::Material>,
}

impl SceneGpu {
    /// How many draw calls the scene's objects take, in the draw list's order: the objects
    /// of one mesh and material in consecutive places are one instanced draw (blended
    /// draws, sorted per view, may split further).
    pub fn draw_calls(&self) -> usize {
        let ordered: Vec<&DrawItem> = self.draws.iter().collect();
        super::passes::opaque::instance_runs(&ordered).count()
    }

    /// The shader variants this upload made a pipeline for, one each: what material (and,
    /// when specialised, light-kind) specialisation produced.
    pub fn pipeline_keys(&self) -> impl ExactSizeIterator<Item = &MeshShaders> {
        self.pipelines.keys()
    }

    /// Validates `scene` and uploads it: meshes, textures with mip chains made on the GPU
    /// (each with its own sampler, its anisotropy capped at `options.max_anisotropy`),
    /// materials, and the pipelines they need (specialised or shared, as `options` say).
    pub fn new(ctx: &GpuContext, scene: &Scene, options: &UploadOptions) -> Result<Self> {
        let max_anisotropy = options.max_anisotropy;
        scene.validate()?;
        let meshes = scene
            .meshes
            .iter()
            .enumerate()
            .map(|(i, mesh)| GpuMesh::upload(ctx, &format!("mesh {i}"), mesh))
            .collect::<Result<Vec<_>>>()?;
        let mut faceted = BTreeMap::new();
        for object in &scene.objects {
            if scene.materials[object.material].shading == ShadingModel::Flat
                && !faceted.contains_key(&object.mesh)
            {
                let mesh = scene.meshes[object.mesh].faceted();
                let name = format!("mesh {} faceted", object.mesh);
                faceted.insert(object.mesh, GpuMesh::upload(ctx, &name, &mesh)?);
            }
        }
        let uploader = TextureUploader::default();
        let (textures, mip_sources): (Vec<Image>, Vec<MipSource>) = scene
            .textures
            .iter()
            .map(|t| uploader.texture(ctx, t))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        let cache = SamplerCache::default();
        let samplers = scene
            .textures
            .iter()
            .map(|t| {
                let cap = t.sampler.max_anisotropy.min(max_anisotropy);
                cache.get(ctx, &t.sampler.with_anisotropy(cap))
            })
            .collect::<Result<Vec<_>>>()?;
        let environment = EnvironmentGpu::new(ctx, scene, &textures)?;
        let no_environment = EnvironmentGpu::none(ctx)?;
        let white = upload_image(ctx, &single_texel("white", Format::Rgba8Unorm), &[255; 4])?;
        let flat_normal = upload_image(
            ctx,
            &single_texel("flat normal", Format::Rgba8Unorm),
            &[128, 128, 255, 255],
        )?;
        let stand_in_sampler = cache.get(ctx, &crate::sampling::SamplerDesc::NEAREST)?;

        let clip_planes = ctx.capabilities().shader_clip_distance;
        let mut pipelines = HashMap::new();
        // Set layouts are the same in every mesh pipeline (one made for the first material at
        // least), so any of them allocates the sets below.
        let shaders_of = |material: &crate::scene::Material, mesh: &Mesh| {
            let shaders = MeshShaders::of(material, mesh, clip_planes);
            match options.material_pipelines {
                MaterialPipelines::Specialised => shaders,
                MaterialPipelines::Shared => shaders.generic(),
            }
        };
        let object_shaders =
            |o: &crate::scene::Object| shaders_of(&scene.materials[o.material], &scene.meshes[o.mesh]);
        let mut wanted: Vec<MeshShaders> = scene.objects.iter().map(object_shaders).collect();
        if let Some(first) = scene.materials.first() {
            // One pipeline at least: every set below is allocated through one.
            wanted.push(shaders_of(first, &Mesh::default()));
        }
        // Fogged or not and with the kinds of light as the scene's frames will be (a frame
        // that differs makes its own, in prepare_pipelines).
        let fogged = !scene.fog.is_none();
        let specialised_lights = options.material_pipelines == MaterialPipelines::Specialised;
        let lights = light_kinds_of(specialised_lights, &scene.lights);
        make_pipelines(
            ctx,
            &mut pipelines,
            wanted.into_iter().map(|s| s.with_fog(fogged).with_lights(lights)),
        )?;
        let material_bytes: Vec<u8> = scene.materials.iter().flat_map(GpuMaterial::bytes).collect();
        let material_bytes = if material_bytes.is_empty() {
            vec![0; GpuMaterial::SIZE as usize]
        } else {
            material_bytes
        };
        let materials = Buffer::with_data(ctx, "materials", &material_bytes, BufferUsage::STORAGE)?;
        let material_sets = scene
            .materials
            .iter()
            .map(|material| {
                let texture = |index: Option<usize>| match index {
                    Some(t) => Descriptor::Texture(&textures[t], &samplers[t]),
                    None => Descriptor::Texture(&white, &stand_in_sampler),
                };
                let stage = |i: usize| texture(material.stages.get(i).map(|s| s.texture));
                let normal = |index: Option<usize>| match index {
                    Some(t) => Descriptor::Texture(&textures[t], &samplers[t]),
                    None => Descriptor::Texture(&flat_normal, &stand_in_sampler),
                };
                let descriptors = super::interface::mesh::Set1 {
                    base_texture: texture(material.base_texture),
                    stage0: stage(0),
                    stage1: stage(1),
                    stage2: stage(2),
                    gloss_map: texture(material.gloss_map),
                    emission_map: texture(material.emission_map),
                    normal_map: normal(material.normal_map),
                    metallic_roughness_map: texture(material.metallic_roughness_map),
                    occlusion_map: texture(material.occlusion_map),
                    specular_map: texture(material.dielectric_specular.weight_map),
                    specular_colour_map: texture(material.dielectric_specular.colour_map),
                    clearcoat_map: texture(material.clearcoat.factor_map),
                    clearcoat_roughness_map: texture(material.clearcoat.roughness_map),
                    clearcoat_normal_map: normal(material.clearcoat.normal_map),
                }
                .into_array();
                // Every mesh pipeline has the same set layouts, so any of them allocates it.
                let any = pipelines
                    .values()
                    .next()
                    .expect("one pipeline at least, made above");
                DescriptorSet::new(ctx, any, 1, &descriptors)
            })
            .collect::<Result<Vec<_>>>()?;
        let DrawList {
            draws,
            object_draws,
            draw_shaders,
        } = draw_list(scene, object_shaders);
        let draw_object_bytes = draw_objects_bytes(&draws);
        let draw_objects = Buffer::with_data(ctx, "draw objects", &draw_object_bytes, BufferUsage::STORAGE)?;
        Ok(Self {
            meshes,
            faceted,
            textures,
            mip_sources,
            _samplers: samplers,
            _stand_ins: (white, flat_normal, stand_in_sampler),
            materials,
            material_sets,
            pipelines,
            draws,
            draw_shaders,
            object_draws,
            draw_objects,
            mesh_centres: scene
                .meshes
                .iter()
                .map(|m| {
                    let (min, max) = m.vertices.iter().fold(
                        (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN)),
                        |(lo, hi), v| (lo.min(v.position), hi.max(v.position)),
                    );
                    (min + max) * 0.5
                })
                .collect(),
            clip_planes,
            specialised_lights,
            environment,
            no_environment,
            deform: SceneDeform::new(ctx, scene)?,
            uploaded_materials: scene.materials.clone(),
        })
    }

    /// The kinds of light a frame with `lights` compiles in its pipelines: theirs, or every
    /// kind when pipelines are shared.
    pub fn light_kinds(&self, lights: &[crate::scene::Light]) -> LightKinds {
        light_kinds_of(self.specialised_lights, lights)
    }

    /// Makes the pipelines a frame with fog (`fogged`) or without and with lights of the
    /// kinds `lights` needs that do not exist yet, and their [cheaper](MeshShaders::cheaper)
    /// versions when some view is `cheap`.
    pub fn prepare_pipelines(
        &mut self,
        ctx: &GpuContext,
        fogged: bool,
        lights: LightKinds,
        cheap: bool,
    ) -> Result<()> {
        let wanted = self.draw_shaders.iter().flat_map(|unfogged| {
            let shaders = unfogged.with_fog(fogged).with_lights(lights);
            [Some(shaders), cheap.then(|| shaders.cheaper())]
                .into_iter()
                .flatten()
        });
        make_pipelines(ctx, &mut self.pipelines, wanted)
    }

    /// The pipeline for `shaders`, made by [`prepare_pipelines`](Self::prepare_pipelines).
    pub(crate) fn pipeline(&self, shaders: MeshShaders) -> Result<&GraphicsPipeline> {
        self.pipelines
            .get(&shaders)
            .ok_or_else(|| Error::FrameNotPrepared {
                pipeline: format!("{shaders:?}"),
            })
    }

    /// Which of the scene's meshes object `object` draws with its deformation data (`None`
    /// when it draws a faceted copy, which has none).
    pub(crate) fn deformed_mesh(&self, object: usize) -> Option<usize> {
        let draw = self.draws.get(*self.object_draws.get(object)? as usize)?;
        match draw.mesh {
            MeshRef::Plain(m) => Some(m),
            MeshRef::Faceted(_) => None,
        }
    }

    /// How wide each mesh's indices are stored, in the scene's mesh order.
    pub fn index_widths(&self) -> Vec<IndexWidth> {
        self.meshes.iter().map(|m| m.index_width).collect()
    }

    /// The environment map.
    pub fn environment(&self) -> &EnvironmentGpu {
        &self.environment
    }

    /// How each texture's mip chain was made.
    pub fn mip_sources(&self) -> &[MipSource] {
        &self.mip_sources
    }

    /// The mesh pipelines made (one per distinct [`MeshShaders`] of the scene's materials).
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// Whether views may have clip planes (the device writes clip distances).
    pub fn clip_planes(&self) -> bool {
        self.clip_planes
    }

    /// How many objects the scene has (one draw each).
    pub(crate) fn object_count(&self) -> usize {
        self.draws.len()
    }

    /// Checks `scene` is the one uploaded: the same meshes, each object with its mesh and
    /// material, and the materials as uploaded or last updated (possibly moved, relit or
    /// posed).
    pub(crate) fn check_scene(&self, scene: &Scene) -> Result<()> {
        scene.validate()?;
        self.check_shape(scene)?;
        self.check_materials_applied(scene)
    }

    /// Every material of `scene` is the uploaded (or last updated) one.
    fn check_materials_applied(&self, scene: &Scene) -> Result<()> {
        if let Some(i) =
            (0..scene.materials.len()).find(|&i| scene.materials[i] != self.uploaded_materials[i])
        {
            return Err(StaleUpload::MaterialEdited {
                index: i,
                name: scene.materials[i].name.clone(),
            }
            .into());
        }
        Ok(())
    }

    /// The counts of meshes, materials and objects, and each object's mesh and material.
    fn check_shape(&self, scene: &Scene) -> Result<()> {
        if scene.meshes.len() != self.meshes.len()
            || scene.textures.len() != self.textures.len()
            || scene.materials.len() != self.uploaded_materials.len()
        {
            return Err(StaleUpload::AssetCount.into());
        }
        if scene.objects.len() != self.draws.len() {
            return Err(StaleUpload::ObjectCount {
                objects: scene.objects.len(),
                uploaded: self.draws.len(),
            }
            .into());
        }
        for (i, object) in scene.objects.iter().enumerate() {
            let draw = &self.draws[self.object_draws[i] as usize];
            let mesh = match draw.mesh {
                MeshRef::Plain(m) | MeshRef::Faceted(m) => m,
            };
            if draw.material as usize != object.material || mesh != object.mesh {
                return Err(StaleUpload::ObjectChanged {
                    object: i,
                    mesh: object.mesh,
                    material: object.material,
                    uploaded_mesh: mesh,
                    uploaded_material: draw.material as usize,
                }
                .into());
            }
        }
        Ok(())
    }

    /// Writes `scene`'s materials where they differ from the uploaded ones, and returns how
    /// many did. Only values the material buffer holds may change (colours, specular and
    /// shininess, emission, metalness and roughness, reflectivity, blur, an index of
    /// refraction, the alpha cut-off, occlusion strength, normal scale, UV transforms): a
    /// change that would need other textures, pipelines or draws is refused, naming the
    /// material. Waits for the device to go idle first, since every frame in flight reads the
    /// buffer.
    pub(crate) fn update_materials(&mut self, ctx: &GpuContext, scene: &Scene) -> Result<usize> {
        scene.validate()?;
        self.check_shape(scene)?;
        let changed: Vec<usize> = (0..scene.materials.len())
            .filter(|&i| scene.materials[i] != self.uploaded_materials[i])
            .collect();
        for &i in &changed {
            let (new, old) = (&scene.materials[i], &self.uploaded_materials[i]);
            let same_draws = self.draws.iter().filter(|d| d.material as usize == i).all(|d| {
                self.shaders_for(new, &scene.meshes[scene.objects[d.object as usize].mesh]) == d.shaders
            });
            if !same_draws || MaterialBindings::of(new) != MaterialBindings::of(old) {
                return Err(StaleUpload::MaterialNeedsUpload {
                    index: i,
                    name: new.name.clone(),
                }
                .into());
            }
        }
        if changed.is_empty() {
            return Ok(0);
        }
        let bytes: Vec<u8> = scene.materials.iter().flat_map(GpuMaterial::bytes).collect();
        ctx.wait_idle()?;
        self.materials.write(0, &bytes);
        self.uploaded_materials.clone_from(&scene.materials);
        Ok(changed.len())
    }

    /// Replaces the objects drawn with `scene`'s: instances added, removed or given other
    /// meshes and materials, over the uploaded meshes, textures and materials (which must
    /// be as uploaded, or as last updated). Makes faceted copies for meshes that newly get a
    /// flat material; pipelines new shaders need are made by the next frame's
    /// `prepare_pipelines`. Waits for the device to go idle first, since every frame in
    /// flight reads the draw list.
    pub(crate) fn update_instances(&mut self, ctx: &GpuContext, scene: &Scene) -> Result<()> {
        scene.validate()?;
        if scene.meshes.len() != self.meshes.len()
            || scene.textures.len() != self.textures.len()
            || scene.materials.len() != self.uploaded_materials.len()
        {
            return Err(StaleUpload::AssetCount.into());
        }
        self.check_materials_applied(scene)?;
        ctx.wait_idle()?;
        for object in &scene.objects {
            if scene.materials[object.material].shading == ShadingModel::Flat
                && !self.faceted.contains_key(&object.mesh)
            {
                let mesh = scene.meshes[object.mesh].faceted();
                let name = format!("mesh {} faceted", object.mesh);
                self.faceted
                    .insert(object.mesh, GpuMesh::upload(ctx, &name, &mesh)?);
            }
        }
        let list = draw_list(scene, |o| {
            self.shaders_for(&scene.materials[o.material], &scene.meshes[o.mesh])
        });
        self.draw_objects = Buffer::with_data(
            ctx,
            "draw objects",
            &draw_objects_bytes(&list.draws),
            BufferUsage::STORAGE,
        )?;
        self.draws = list.draws;
        self.object_draws = list.object_draws;
        self.draw_shaders = list.draw_shaders;
        Ok(())
    }

    /// The shaders a draw of `mesh` with `material` gets, as at upload.
    fn shaders_for(&self, material: &crate::scene::Material, mesh: &Mesh) -> MeshShaders {
        let shaders = MeshShaders::of(material, mesh, self.clip_planes);
        if self.specialised_lights {
            shaders
        } else {
            shaders.generic()
        }
    }

    pub(crate) fn mesh(&self, mesh: MeshRef) -> &GpuMesh {
        match mesh {
            MeshRef::Plain(i) => &self.meshes[i],
            MeshRef::Faceted(i) => &self.faceted[&i],
        }
    }

    /// Imports the scene's buffers and textures into `graph`, as the passes drawing it read
    /// them.
    pub fn import<'a>(&'a self, graph: &mut FrameGraph<'a>) -> SceneNodes {
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let buffers = self
            .meshes
            .iter()
            .enumerate()
            .map(|(i, m)| (format!("mesh {i}"), m))
            .chain(self.faceted.iter().map(|(i, m)| (format!("mesh {i} faceted"), m)))
            .map(|(name, m)| {
                (
                    graph.import_buffer(
                        &format!("{name} vertices"),
                        &m.vertices,
                        SyncState::UNDEFINED,
                        None,
                    ),
                    graph.import_buffer(&format!("{name} indices"), &m.indices, SyncState::UNDEFINED, None),
                )
            })
            .collect();
        SceneNodes {
            environment: self.environment.import_cube(graph, self.environment.cube_state()),
            sphere_map: self.environment.import_sphere(graph),
            ibl: self.environment.import_ibl(graph),
            skins: graph.import_buffer("skins", &self.deform.skins, SyncState::UNDEFINED, None),
            morphs: graph.import_buffer("morphs", &self.deform.morphs, SyncState::UNDEFINED, None),
            meshes: buffers,
            textures: self
                .textures
                .iter()
                .enumerate()
                .map(|(i, image)| graph.import_image(&format!("texture {i}"), image, sampled, Some(sampled)))
                .collect(),
            materials: graph.import_buffer("materials", &self.materials, SyncState::UNDEFINED, None),
            draw_objects: graph.import_buffer("draw objects", &self.draw_objects, SyncState::UNDEFINED, None),
        }
    }
}

/// What a material decided at upload besides its bytes: the textures its descriptor set
/// binds, the faceted mesh flat shading draws, whether it reads the environment, and its
/// sidedness.
#[derive(PartialEq)]
struct MaterialBindings {
    textures: [Option<usize>; 14],
    flat: bool,
    uses_environment: bool,
    double_sided: bool,
}

impl MaterialBindings {
    fn of(m: &crate::scene::Material) -> Self {
        let stage = |i: usize| m.stages.get(i).map(|s| s.texture);
        Self {
            textures: [
                m.base_texture,
                stage(0),
                stage(1),
                stage(2),
                m.gloss_map,
                m.emission_map,
                m.normal_map,
                m.metallic_roughness_map,
                m.occlusion_map,
                m.dielectric_specular.weight_map,
                m.dielectric_specular.colour_map,
                m.clearcoat.factor_map,
                m.clearcoat.roughness_map,
                m.clearcoat.normal_map,
            ],
            flat: m.shading == ShadingModel::Flat,
            uses_environment: m.reflectivity > 0.0 || m.ior.is_some(),
            double_sided: m.double_sided,
        }
    }
}

/// A scene's resources as nodes of one frame graph.
pub struct SceneNodes {
    /// The environment cube (a capture writes it before the passes that read it).
    pub environment: ImageNode,
    /// The sphere map.
    pub sphere_map: ImageNode,
    /// The image-based lighting images (a capture remakes them).
    pub ibl: IblNodes,
    /// Every skinned mesh's joint indices and weights.
    pub skins: BufferNode,
    /// Every morphed mesh's targets.
    pub morphs: BufferNode,
    /// Vertex and index buffers of every mesh (then the faceted copies).
    pub meshes: Vec<(BufferNode, BufferNode)>,
    /// Every texture.
    pub textures: Vec<ImageNode>,
    /// The material buffer.
    pub materials: BufferNode,
    /// The object of each draw, in draw order.
    pub draw_objects: BufferNode,
}

/// Where a mesh's draws sort: the plain meshes, then the faceted copies, each by index.
fn mesh_order(mesh: MeshRef) -> (u8, usize) {
    match mesh {
        MeshRef::Plain(i) => (0, i),
        MeshRef::Faceted(i) => (1, i),
    }
}

/// `lights`' kinds when pipelines are specialised by them, else every kind.
fn light_kinds_of(specialised: bool, lights: &[crate::scene::Light]) -> LightKinds {
    if specialised {
        LightKinds::of(lights)
    } else {
        LightKinds::ALL
    }
}

/// A scene's draws in drawing order, where each object's draw lies, and the shaders they use.
struct DrawList {
    draws: Vec<DrawItem>,
    object_draws: Vec<u32>,
    draw_shaders: Vec<MeshShaders>,
}

/// One draw per object of `scene`, with the shaders `shaders` gives it.
fn draw_list(scene: &Scene, shaders: impl Fn(&crate::scene::Object) -> MeshShaders) -> DrawList {
    let mut draws: Vec<DrawItem> = scene
        .objects
        .iter()
        .enumerate()
        .map(|(i, object)| {
            let material = &scene.materials[object.material];
            DrawItem {
                object: i as u32,
                slot: 0,
                material: object.material as u32,
                mesh: if material.shading == ShadingModel::Flat {
                    MeshRef::Faceted(object.mesh)
                } else {
                    MeshRef::Plain(object.mesh)
                },
                shaders: shaders(object),
                uses_environment: material.reflectivity > 0.0 || material.ior.is_some(),
                double_sided: material.double_sided,
            }
        })
        .collect();
    // Opaque surfaces first, blended ones after (sorted back to front per view when
    // drawn); then by pipeline, material and mesh, so that binds are few and the objects
    // of one mesh and material are one instanced draw; otherwise the scene's order
    // (stable). Opaque surfaces at exactly equal depth therefore resolve in this order.
    draws.sort_by_key(|d| (d.shaders.blend, d.shaders, d.material, mesh_order(d.mesh)));
    let mut object_draws = vec![0; draws.len()];
    for (slot, draw) in draws.iter_mut().enumerate() {
        draw.slot = slot as u32;
        object_draws[draw.object as usize] = slot as u32;
    }
    let mut draw_shaders: Vec<MeshShaders> = draws.iter().map(|d| d.shaders).collect();
    draw_shaders.sort();
    draw_shaders.dedup();
    DrawList {
        draws,
        object_draws,
        draw_shaders,
    }
}

/// The draw-objects buffer's bytes: each draw's object, in drawing order (Vulkan has no
/// empty buffers: one 0 when there are none).
fn draw_objects_bytes(draws: &[DrawItem]) -> Vec<u8> {
    if draws.is_empty() {
        return vec![0; 4];
    }
    draws.iter().flat_map(|d| d.object.to_le_bytes()).collect()
}
