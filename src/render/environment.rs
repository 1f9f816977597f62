//! A scene's environment on the GPU: an RGBA16F cube (with a mip chain when some material
//! blurs its reflections) and, when asked for, a classic sphere map made from it. Six images
//! are uploaded as they are, an equirectangular image is resampled on the GPU, and a captured
//! environment is rendered by the frame (six views into the cube's faces) on its first frame
//! or every frame. A scene without one binds 1×1 black stand-ins. With metallic-roughness
//! materials the cube also feeds image-based lighting ([`IblImages`]), remade with it.

use std::cell::Cell;

use super::ibl::{IblImages, IblNodes};
use super::ibl_cache::IblCacheFile;
use super::passes::environment::{
    CubeMips, EnvironmentPipelines, add_cube_mip_passes, add_equirect_pass, add_sphere_map_pass,
};
use super::passes::mips::MipPreference;
use super::passes::post::HDR_FORMAT;
use super::textures::upload_image;
use crate::error::Result;
use crate::gpu::GraphicsPipeline;
use crate::gpu::{
    Access, Buffer, BufferUsage, GpuContext, Image, ImageDesc, ImageDimension, ImageUsage, Sampler,
    ShaderStage, Subresources, SyncState,
};
use crate::graph::{FrameGraph, GraphCache, ImageNode, QueueType};
use crate::reference::colour::srgb_to_linear;
use crate::sampling::{AddressMode, SamplerDesc};
use crate::scene::{
    Environment, EnvironmentSource, Scene, ShadingModel, SphereMap, Texture, TextureEncoding, TexturePixels,
};

/// The environment's images and how they are kept up to date.
pub struct EnvironmentGpu {
    pub(crate) cube: Image,
    pub(crate) sphere: Image,
    pub(crate) sampler: Sampler,
    /// Bilinear, repeating in longitude and clamped in latitude: how the equirect is read.
    equirect_sampler: Option<Sampler>,
    /// What the scene asked for (`None`: the stand-ins).
    environment: Option<Environment>,
    /// Whether the cube holds its contents (false for a capture not yet run).
    ready: Cell<bool>,
    /// Whether the IBL images came from the disk cache.
    cached_ibl: Cell<bool>,
    /// Whether its mips are made by the compute downsample (else by blits).
    compute_mips: bool,
    pipelines: Option<EnvironmentPipelines>,
    /// Image-based lighting made from the cube (stand-ins without PBR materials).
    pub(crate) ibl: IblImages,
    /// The pipeline drawing the cube as the background, when the scene asks for it.
    background: Option<GraphicsPipeline>,
}

/// Every face of one mip level.
fn faces_of_level(level: u32) -> Subresources {
    Subresources {
        base_level: level,
        level_count: 1,
        base_layer: 0,
        layer_count: 6,
    }
}

/// Whether some material is lit by the metallic-roughness model (and so by the IBL images).
fn uses_pbr(scene: &Scene) -> bool {
    scene.materials.iter().any(|m| m.shading == ShadingModel::Pbr)
}

/// The cube's mip levels: a full chain when some material blurs its lookups or the IBL
/// passes filter it, else one.
fn cube_levels(scene: &Scene, side: u32) -> u32 {
    if uses_pbr(scene) || scene.materials.iter().any(|m| m.environment_blur > 0.0) {
        32 - side.leading_zeros()
    } else {
        1
    }
}

/// A texture's texels as linear RGBA (sRGB decoded).
fn linear_texels(texture: &Texture) -> Vec<[f32; 4]> {
    match &texture.pixels {
        TexturePixels::Rgba8(image) => image
            .pixels()
            .map(|p| {
                let c = p.0.map(|v| f32::from(v) / 255.0);
                match texture.encoding {
                    TextureEncoding::Srgb => [
                        srgb_to_linear(c[0]),
                        srgb_to_linear(c[1]),
                        srgb_to_linear(c[2]),
                        c[3],
                    ],
                    TextureEncoding::Linear => c,
                }
            })
            .collect(),
        TexturePixels::Rgba16(image) => image
            .pixels()
            .map(|p| p.0.map(|v| f32::from(v) / 65535.0))
            .collect(),
        TexturePixels::Rgba32F(image) => image.pixels().map(|p| p.0).collect(),
    }
}

fn half_bytes(texels: &[[f32; 4]]) -> Vec<u8> {
    texels
        .iter()
        .flat_map(|t| t.map(|c| half::f16::from_f32(c).to_bits()))
        .flat_map(u16::to_ne_bytes)
        .collect()
}

impl EnvironmentGpu {
    /// Makes `scene`'s environment; `textures` are the scene's uploaded textures.
    pub fn new(ctx: &GpuContext, scene: &Scene, textures: &[Image]) -> Result<Self> {
        let sampler = Sampler::new(
            ctx,
            &SamplerDesc::TRILINEAR.with_address(AddressMode::ClampToEdge),
        )?;
        let Some(environment) = scene.environment.clone() else {
            return Self::stand_ins(ctx, sampler);
        };
        let side = match &environment.source {
            EnvironmentSource::Faces(faces) => scene.textures[faces[0]].pixels.dimensions().0,
            _ => environment.size,
        };
        let levels = cube_levels(scene, side);
        // On devices where textures' mips are computed by default (CPU devices, whose first
        // blits are costly), so are the cube's, when every level halves exactly.
        let compute_mips = MipPreference::for_device(ctx) == MipPreference::Compute
            && side.is_power_of_two()
            && ctx.format_features(HDR_FORMAT).storage;
        let mut usage = ImageUsage::SAMPLED | ImageUsage::TRANSFER_DST | ImageUsage::TRANSFER_SRC;
        if compute_mips {
            usage |= ImageUsage::STORAGE;
        }
        match environment.source {
            EnvironmentSource::Equirect(_) => usage |= ImageUsage::STORAGE,
            EnvironmentSource::Captured { .. } => usage |= ImageUsage::COLOUR_ATTACHMENT,
            EnvironmentSource::Faces(_) => {}
        }
        let cube_desc = ImageDesc {
            name: "environment",
            width: side,
            height: side,
            format: HDR_FORMAT,
            usage,
            mip_levels: levels,
            layers: 6,
            dimension: ImageDimension::Cube,
            depth: 1,
        };
        let cube = Image::new(ctx, &cube_desc)?;
        // Six images: level 0 uploaded through a staging buffer, the rest made below.
        let staging = match &environment.source {
            EnvironmentSource::Faces(faces) => {
                let texels: Vec<[f32; 4]> = faces
                    .iter()
                    .flat_map(|&f| linear_texels(&scene.textures[f]))
                    .collect();
                Some(Buffer::with_data(
                    ctx,
                    "environment faces",
                    &half_bytes(&texels),
                    BufferUsage::TRANSFER_SRC,
                )?)
            }
            _ => None,
        };
        let sphere_size = environment.sphere_map.map_or(1, |s| s.size);
        let sphere = Image::new(
            ctx,
            &ImageDesc {
                name: "sphere map",
                width: sphere_size,
                height: sphere_size,
                format: HDR_FORMAT,
                usage: ImageUsage::SAMPLED | ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC,
                mip_levels: 1,
                layers: 1,
                dimension: ImageDimension::D2,
                depth: 1,
            },
        )?;
        let pipelines = Some(EnvironmentPipelines::new(ctx)?);
        let equirect_sampler = match environment.source {
            EnvironmentSource::Equirect(_) => Some(Sampler::new(
                ctx,
                &SamplerDesc {
                    address: [
                        AddressMode::Repeat,
                        AddressMode::ClampToEdge,
                        AddressMode::ClampToEdge,
                    ],
                    ..SamplerDesc::BILINEAR
                },
            )?),
            _ => None,
        };
        let gpu = Self {
            cube,
            sphere,
            sampler,
            equirect_sampler,
            environment: Some(environment.clone()),
            ready: Cell::new(false),
            cached_ibl: Cell::new(false),
            compute_mips,
            pipelines,
            background: if environment.background {
                Some(super::passes::background::background_pipeline(ctx)?)
            } else {
                None
            },
            ibl: if uses_pbr(scene) {
                IblImages::new(ctx)?
            } else {
                IblImages::stand_ins(ctx)?
            },
        };
        if !matches!(environment.source, EnvironmentSource::Captured { .. }) {
            // Made once: resample (equirect), mips, sphere map.
            let mut graph = FrameGraph::new(side, side);
            let source = match environment.source {
                EnvironmentSource::Equirect(t) => {
                    let sampled = Access::SampledRead(ShaderStage::Fragment).state();
                    Some(graph.import_image("equirect", &textures[t], sampled, Some(sampled)))
                }
                _ => None,
            };
            let mut cube = gpu.import_cube(&mut graph, SyncState::UNDEFINED);
            if let Some(source) = source {
                let pipelines = gpu.pipelines.as_ref().expect("made above");
                let sampler = gpu
                    .equirect_sampler
                    .as_ref()
                    .expect("made for an equirect source");
                add_equirect_pass(
                    &mut graph,
                    pipelines,
                    source,
                    sampler,
                    &mut cube,
                    side,
                    environment.up,
                );
            }
            if let Some(staging) = &staging {
                let staged = graph.import_buffer("environment faces", staging, SyncState::UNDEFINED, None);
                let target = cube;
                graph
                    .pass("environment faces", QueueType::Transfer)
                    .read(staged, Access::TransferSrc)
                    .write_range(&mut cube, Access::TransferDst, faces_of_level(0))
                    .record(move |pass| {
                        let buffer = pass.buffer(staged);
                        pass.copy_buffer_to_image(buffer, 0, target, 0);
                        Ok(())
                    });
            }
            let mut sphere = graph.import_image(
                "sphere map",
                &gpu.sphere,
                SyncState::UNDEFINED,
                Some(Access::SampledRead(ShaderStage::Fragment).state()),
            );
            // With a disk cache, the image-based lighting waits for the cube: its key hashes
            // the cube's texels.
            let cached = gpu.ibl.is_made_on_gpu() && ctx.pipeline_cache_path().is_some();
            let mut ibl = (!cached).then(|| gpu.import_ibl(&mut graph));
            gpu.add_maintenance_passes(&mut graph, &mut cube, &mut sphere, ibl.as_mut());
            graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
            if cached {
                gpu.cached_ibl.set(gpu.cached_image_based_lighting(ctx)?);
            }
            gpu.ready.set(true);
        }
        Ok(gpu)
    }

    /// 1×1 black stand-ins: no environment.
    pub fn none(ctx: &GpuContext) -> Result<Self> {
        let sampler = Sampler::new(
            ctx,
            &SamplerDesc::TRILINEAR.with_address(AddressMode::ClampToEdge),
        )?;
        Self::stand_ins(ctx, sampler)
    }

    fn stand_ins(ctx: &GpuContext, sampler: Sampler) -> Result<Self> {
        let black = half_bytes(&[[0.0, 0.0, 0.0, 1.0]; 6]);
        let desc = ImageDesc {
            name: "no environment",
            width: 1,
            height: 1,
            format: HDR_FORMAT,
            usage: ImageUsage::SAMPLED,
            mip_levels: 1,
            layers: 6,
            dimension: ImageDimension::Cube,
            depth: 1,
        };
        let cube = upload_image(ctx, &desc, &black)?;
        let sphere = upload_image(
            ctx,
            &ImageDesc {
                name: "no sphere map",
                layers: 1,
                dimension: ImageDimension::D2,
                ..desc
            },
            &black[..8],
        )?;
        Ok(Self {
            cube,
            sphere,
            sampler,
            equirect_sampler: None,
            environment: None,
            ready: Cell::new(true),
            cached_ibl: Cell::new(false),
            compute_mips: false,
            pipelines: None,
            ibl: IblImages::stand_ins(ctx)?,
            background: None,
        })
    }

    /// The pipeline drawing the cube behind everything, when the environment is the
    /// background.
    pub(crate) fn background_pipeline(&self) -> Option<&GraphicsPipeline> {
        self.background.as_ref()
    }

    /// The cube (RGBA16F, six layers).
    pub fn cube(&self) -> &Image {
        &self.cube
    }

    /// The sphere map (RGBA16F; 1×1 when none was asked for).
    pub fn sphere(&self) -> &Image {
        &self.sphere
    }

    /// Texels per cube face side.
    pub fn side(&self) -> u32 {
        self.cube.width()
    }

    /// Where a captured environment is captured from, when this frame must capture it.
    pub fn capture_point(&self) -> Option<glam::Vec3> {
        match self.environment.as_ref()?.source {
            EnvironmentSource::Captured { centre, every_frame } if every_frame || !self.ready.get() => {
                Some(centre)
            }
            _ => None,
        }
    }

    /// Records that the frame's capture ran.
    pub(crate) fn mark_captured(&self) {
        self.ready.set(true);
    }

    /// The sphere map the scene asked for.
    pub fn sphere_map(&self) -> Option<SphereMap> {
        self.environment.as_ref()?.sphere_map
    }

    /// Imports the cube into `graph` as it stands (`initial`), to be left sampled.
    pub(crate) fn import_cube<'a>(&'a self, graph: &mut FrameGraph<'a>, initial: SyncState) -> ImageNode {
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        graph.import_image("environment", &self.cube, initial, Some(sampled))
    }

    /// The cube's state at the start of a frame: sampled once it holds something.
    pub(crate) fn cube_state(&self) -> SyncState {
        if self.ready.get() {
            Access::SampledRead(ShaderStage::Fragment).state()
        } else {
            SyncState::UNDEFINED
        }
    }

    /// Imports the sphere map, left sampled.
    pub(crate) fn import_sphere<'a>(&'a self, graph: &mut FrameGraph<'a>) -> ImageNode {
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let initial = if self.ready.get() {
            sampled
        } else {
            SyncState::UNDEFINED
        };
        graph.import_image("sphere map", &self.sphere, initial, Some(sampled))
    }

    /// After level 0 of `cube` changed: its mips, the sphere map (`sphere`) and, given their
    /// nodes, the IBL images from it (without, a static environment's are made or read from
    /// the disk cache once the cube exists); the nodes become the versions written.
    pub(crate) fn add_maintenance_passes<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        cube: &mut ImageNode,
        sphere: &mut ImageNode,
        ibl: Option<&mut IblNodes>,
    ) {
        let method = match (&self.pipelines, self.compute_mips) {
            (Some(pipelines), true) => CubeMips::Compute(pipelines, &self.sampler),
            _ => CubeMips::Blits,
        };
        add_cube_mip_passes(graph, cube, self.cube.width(), self.cube.mip_levels(), method);
        if let (Some(map), Some(pipelines)) = (self.sphere_map(), &self.pipelines) {
            add_sphere_map_pass(graph, pipelines, *cube, &self.sampler, map, sphere);
        }
        if let Some(nodes) = ibl {
            self.ibl
                .add_passes(graph, *cube, &self.sampler, !self.ready.get(), nodes);
        }
    }

    /// Imports the IBL images as they stand at the start of a frame (see [`Self::cube_state`]).
    pub(crate) fn import_ibl<'a>(&'a self, graph: &mut FrameGraph<'a>) -> IblNodes {
        self.ibl.import(graph, self.cube_state())
    }

    /// The image-based lighting of a static environment, from the disk cache when it holds
    /// this cube's, else made and stored. Returns whether it came from the cache.
    fn cached_image_based_lighting(&self, ctx: &GpuContext) -> Result<bool> {
        // The cache is an optimisation: a failure to read the cube back is a warning.
        let file = IblCacheFile::for_cube(ctx, &self.cube, &self.sampler, &self.ibl).unwrap_or_else(|e| {
            log::warn!("image-based lighting not cached: {e}");
            None
        });
        if let Some(file) = &file
            && file.load(ctx, &self.ibl)?
        {
            log::debug!("image-based lighting from {}", file.path.display());
            return Ok(true);
        }
        let mut graph = FrameGraph::new(self.cube.width(), self.cube.width());
        let cube = self.import_cube(&mut graph, Access::SampledRead(ShaderStage::Fragment).state());
        let mut nodes = self.ibl.import(&mut graph, SyncState::UNDEFINED);
        self.ibl
            .add_passes(&mut graph, cube, &self.sampler, true, &mut nodes);
        graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
        if let Some(file) = &file
            && let Err(e) = file.store(ctx, &self.ibl)
        {
            log::warn!("image-based lighting not cached: {e}");
        }
        Ok(false)
    }

    /// Whether the image-based lighting images came from the disk cache (kept beside the
    /// pipeline cache, for static environments) rather than from their compute passes.
    pub fn image_based_lighting_cached(&self) -> bool {
        self.cached_ibl.get()
    }
}
