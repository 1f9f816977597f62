//! Per-frame data of the mesh shaders (descriptor set 0): the frame's views, the objects'
//! transforms, the lights and the fog, in host-visible buffers written before each frame,
//! plus the material buffer of the scene.

use super::deform::FrameDeform;
use super::fog::GpuFog;
use super::layouts::{GpuLight, GpuLights, GpuObject, GpuView};
use super::light_kinds::LightKinds;
use super::scene_gpu::SceneGpu;
use super::view::View;
use crate::error::{Error, FrameCapacity, Result};
use crate::gpu::{Buffer, BufferMemory, BufferUsage, Descriptor, DescriptorSet, GpuContext, SyncState};
use crate::graph::{BufferNode, FrameGraph};
use crate::scene::{MAX_LIGHTS, Scene};

/// The most views one frame may draw (mirror levels and cube faces are views too).
pub const MAX_VIEWS: usize = 64;

/// Room in the mirror vertex buffer: 16 mirrors of up to 16 outline vertices, as triangles.
pub const MAX_MIRROR_VERTICES: usize = 16 * 14 * 3;

/// The per-frame buffers and the descriptor set that binds them.
pub struct FrameData {
    views: Buffer,
    objects: Buffer,
    /// The objects' bytes, kept to be rewritten each frame.
    object_bytes: Vec<u8>,
    lights: Buffer,
    fog: Buffer,
    fogged: bool,
    light_kinds: LightKinds,
    mirror_vertices: Buffer,
    mirror_ranges: Vec<(u32, u32)>,
    deform: FrameDeform,
    view_count: usize,
    /// Each object's bounds centre in the world this frame: blended draws are sorted by it.
    centres: Vec<glam::Vec3>,
    set: DescriptorSet,
    /// Set 0 with black stand-ins for the environment, for passes that write it.
    capture_set: DescriptorSet,
}

/// The per-frame buffers as nodes of one frame graph.
#[derive(Debug, Clone, Copy)]
pub struct FrameNodes {
    /// The view buffer.
    pub views: BufferNode,
    /// The object buffer.
    pub objects: BufferNode,
    /// The light buffer.
    pub lights: BufferNode,
    /// The fog buffer.
    pub fog: BufferNode,
    /// The mirrors' outlines, as triangles.
    pub mirror_vertices: BufferNode,
    /// This frame's joint matrices.
    pub joints: BufferNode,
    /// This frame's morph weights.
    pub weights: BufferNode,
}

impl FrameData {
    /// Buffers for `objects` objects, [`MAX_VIEWS`] views and [`MAX_LIGHTS`] lights, bound
    /// with `scene`'s material buffer.
    pub fn new(ctx: &GpuContext, scene: &SceneGpu, objects: usize) -> Result<Self> {
        let upload =
            |name: &str, size: u64| Buffer::new(ctx, name, size, BufferUsage::STORAGE, BufferMemory::Upload);
        let views = upload("views", MAX_VIEWS as u64 * GpuView::SIZE)?;
        let objects_buffer = upload("objects", objects.max(1) as u64 * GpuObject::SIZE)?;
        let lights = upload("lights", GpuLights::HEADER + MAX_LIGHTS as u64 * GpuLight::SIZE)?;
        let fog = upload("fog", GpuFog::CAPACITY)?;
        let mirror_vertices = Buffer::new(
            ctx,
            "mirror vertices",
            MAX_MIRROR_VERTICES as u64 * 12,
            BufferUsage::VERTEX,
            BufferMemory::Upload,
        )?;
        let pipeline = scene.pipelines.values().next().ok_or(Error::NoMaterials)?;
        let deform = FrameDeform::new(ctx)?;
        let frame_set = |environment: &super::environment::EnvironmentGpu| {
            DescriptorSet::new(
                ctx,
                pipeline,
                0,
                &super::interface::mesh::Set0 {
                    views: Descriptor::Storage(&views),
                    objects: Descriptor::Storage(&objects_buffer),
                    materials: Descriptor::Storage(&scene.materials),
                    lights: Descriptor::Storage(&lights),
                    fog: Descriptor::Storage(&fog),
                    environment: Descriptor::Texture(&environment.cube, &environment.sampler),
                    sphere_map: Descriptor::Texture(&environment.sphere, &environment.sampler),
                    skins: Descriptor::Storage(&scene.deform.skins),
                    morphs: Descriptor::Storage(&scene.deform.morphs),
                    joints: Descriptor::Storage(&deform.joints),
                    weights: Descriptor::Storage(&deform.weights),
                    irradiance_map: Descriptor::Texture(&environment.ibl.irradiance, &environment.sampler),
                    prefiltered_map: Descriptor::Texture(&environment.ibl.prefiltered, &environment.sampler),
                    brdf_table: Descriptor::Texture(
                        &environment.ibl.brdf_table,
                        &environment.ibl.table_sampler,
                    ),
                    draw_objects: Descriptor::Storage(&scene.draw_objects),
                }
                .into_array(),
            )
        };
        let set = frame_set(&scene.environment)?;
        let capture_set = frame_set(&scene.no_environment)?;
        Ok(Self {
            views,
            objects: objects_buffer,
            object_bytes: Vec::new(),
            lights,
            fog,
            fogged: false,
            light_kinds: LightKinds::ALL,
            mirror_vertices,
            mirror_ranges: Vec::new(),
            deform,
            view_count: 0,
            centres: Vec::new(),
            set,
            capture_set,
        })
    }

    /// Writes this frame's views, and the objects' transforms and deformations, the lights
    /// and the fog of `scene` at `time` seconds (`gpu` is the scene on the GPU).
    pub fn write(&mut self, scene: &Scene, gpu: &SceneGpu, views: &[View], time: f32) -> Result<()> {
        if views.len() > MAX_VIEWS {
            return Err(Error::OverFrameCapacity {
                what: "frame",
                capacity: FrameCapacity::Views,
                needed: views.len(),
                limit: MAX_VIEWS,
            });
        }
        let view_bytes: Vec<u8> = views.iter().flat_map(|v| v.gpu().to_bytes()).collect();
        self.views.write(0, &view_bytes);
        self.view_count = views.len();
        let deforms = self.deform.write(scene, &gpu.deform, |o| gpu.deformed_mesh(o))?;
        // One vector kept across frames: collecting 10,000 objects' bytes one by one into a
        // new one cost a P4 frame ~5 ms of reallocation and page faults.
        let mut object_bytes = std::mem::take(&mut self.object_bytes);
        object_bytes.clear();
        object_bytes.reserve(scene.objects.len() * GpuObject::SIZE as usize);
        for (o, deform) in scene.objects.iter().zip(deforms) {
            object_bytes = GpuObject {
                model: o.transform,
                deform,
            }
            .append_to(object_bytes);
        }
        self.objects.write(0, &object_bytes);
        self.object_bytes = object_bytes;
        self.centres = scene
            .objects
            .iter()
            .map(|o| o.transform.transform_point3(gpu.mesh_centres[o.mesh]))
            .collect();
        self.lights.write(0, &GpuLights::bytes(&scene.lights));
        self.fog.write(0, &GpuFog::bytes(&scene.fog, time));
        self.fogged = !scene.fog.is_none();
        self.light_kinds = gpu.light_kinds(&scene.lights);
        let triangles = super::passes::mirror::mirror_triangles(&scene.mirrors);
        if triangles.len() / 3 > MAX_MIRROR_VERTICES {
            return Err(Error::OverFrameCapacity {
                what: "scene",
                capacity: FrameCapacity::MirrorVertices,
                needed: triangles.len() / 3,
                limit: MAX_MIRROR_VERTICES,
            });
        }
        self.mirror_vertices.write(0, &super::f32_bytes(triangles));
        self.mirror_ranges = super::passes::mirror::mirror_ranges(&scene.mirrors);
        Ok(())
    }

    /// The mirror vertex buffer.
    pub(crate) fn mirror_vertices(&self) -> &Buffer {
        &self.mirror_vertices
    }

    /// Where mirror `index`'s triangles lie in the mirror vertex buffer: (first, count).
    pub(crate) fn mirror_range(&self, index: usize) -> (u32, u32) {
        self.mirror_ranges[index]
    }

    /// Object `index`'s bounds centre in the world this frame.
    pub(crate) fn centre(&self, index: u32) -> glam::Vec3 {
        self.centres[index as usize]
    }

    /// Whether the current frame has fog.
    pub fn fogged(&self) -> bool {
        self.fogged
    }

    /// The kinds of light the current frame's pipelines handle.
    pub fn light_kinds(&self) -> LightKinds {
        self.light_kinds
    }

    /// Views written for the current frame.
    pub fn view_count(&self) -> usize {
        self.view_count
    }

    /// Descriptor set 0 of the mesh pipelines.
    pub(crate) fn set(&self) -> &DescriptorSet {
        &self.set
    }

    /// Descriptor set 0 with the environment's stand-ins, for passes that write the
    /// environment.
    pub(crate) fn capture_set(&self) -> &DescriptorSet {
        &self.capture_set
    }

    /// Imports the buffers into `graph` (written by the host before the frame).
    pub fn import<'a>(&'a self, graph: &mut FrameGraph<'a>) -> FrameNodes {
        FrameNodes {
            views: graph.import_buffer("views", &self.views, SyncState::UNDEFINED, None),
            objects: graph.import_buffer("objects", &self.objects, SyncState::UNDEFINED, None),
            lights: graph.import_buffer("lights", &self.lights, SyncState::UNDEFINED, None),
            fog: graph.import_buffer("fog", &self.fog, SyncState::UNDEFINED, None),
            mirror_vertices: graph.import_buffer(
                "mirror vertices",
                &self.mirror_vertices,
                SyncState::UNDEFINED,
                None,
            ),
            joints: graph.import_buffer("joint matrices", &self.deform.joints, SyncState::UNDEFINED, None),
            weights: graph.import_buffer("morph weights", &self.deform.weights, SyncState::UNDEFINED, None),
        }
    }
}
