//! Image-based lighting's images for metallic-roughness materials: the irradiance cube, the
//! prefiltered specular cube (one roughness per mip) and the split sum's BRDF table. They are
//! made from the environment cube by compute passes ([`super::passes::ibl`]) whenever the
//! cube changes (a static environment's are kept on disk by `ibl_cache`); a scene without an environment, or without PBR materials, binds 1×1 black
//! stand-ins (no image-based light).

use super::passes::ibl::{
    BRDF_TABLE_SIZE, IRRADIANCE_SIDE, IblPipelines, PREFILTERED_MIPS, PREFILTERED_SIDE, add_brdf_table_pass,
    add_ibl_cube_passes,
};
use super::passes::post::HDR_FORMAT;
use super::textures::upload_image;
use crate::error::Result;
use crate::gpu::{
    Access, GpuContext, Image, ImageDesc, ImageDimension, ImageUsage, Sampler, ShaderStage, SyncState,
};
use crate::graph::{FrameGraph, ImageNode};
use crate::sampling::{AddressMode, SamplerDesc};

/// The image-based lighting images as nodes of one frame graph.
#[derive(Debug, Clone, Copy)]
pub struct IblNodes {
    /// The irradiance cube.
    pub irradiance: ImageNode,
    /// The prefiltered radiance cube.
    pub prefiltered: ImageNode,
    /// The split-sum BRDF table.
    pub brdf_table: ImageNode,
}

/// The IBL images and, when they are made on the GPU, the pipelines making them.
pub struct IblImages {
    pub(crate) irradiance: Image,
    pub(crate) prefiltered: Image,
    pub(crate) brdf_table: Image,
    /// Bilinear and clamped: how the BRDF table is read.
    pub(crate) table_sampler: Sampler,
    pipelines: Option<IblPipelines>,
}

fn cube_desc(name: &str, side: u32, mip_levels: u32, usage: ImageUsage) -> ImageDesc<'_> {
    ImageDesc {
        name,
        width: side,
        height: side,
        format: HDR_FORMAT,
        usage,
        mip_levels,
        layers: 6,
        dimension: ImageDimension::Cube,
        depth: 1,
    }
}

fn table_desc(name: &str, side: u32, usage: ImageUsage) -> ImageDesc<'_> {
    ImageDesc {
        layers: 1,
        dimension: ImageDimension::D2,
        ..cube_desc(name, side, 1, usage)
    }
}

impl IblImages {
    /// Black stand-ins: no image-based light.
    pub fn stand_ins(ctx: &GpuContext) -> Result<Self> {
        let black: Vec<u8> = [0u16, 0, 0, 0x3c00]
            .repeat(6)
            .into_iter()
            .flat_map(u16::to_ne_bytes)
            .collect();
        let irradiance = upload_image(
            ctx,
            &cube_desc("no irradiance", 1, 1, ImageUsage::SAMPLED),
            &black,
        )?;
        let prefiltered = upload_image(
            ctx,
            &cube_desc("no prefiltered", 1, 1, ImageUsage::SAMPLED),
            &black,
        )?;
        let brdf_table = upload_image(
            ctx,
            &table_desc("no brdf table", 1, ImageUsage::SAMPLED),
            &black[..8],
        )?;
        Ok(Self {
            irradiance,
            prefiltered,
            brdf_table,
            table_sampler: Self::table_sampler(ctx)?,
            pipelines: None,
        })
    }

    /// Images to be made on the GPU by [`Self::add_passes`].
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        // Transfers: the disk cache (ibl_cache) reads them back and fills them.
        let usage =
            ImageUsage::SAMPLED | ImageUsage::STORAGE | ImageUsage::TRANSFER_SRC | ImageUsage::TRANSFER_DST;
        let irradiance = Image::new(ctx, &cube_desc("irradiance", IRRADIANCE_SIDE, 1, usage))?;
        let prefiltered = Image::new(
            ctx,
            &cube_desc("prefiltered", PREFILTERED_SIDE, PREFILTERED_MIPS, usage),
        )?;
        let brdf_table = Image::new(ctx, &table_desc("brdf table", BRDF_TABLE_SIZE, usage))?;
        Ok(Self {
            irradiance,
            prefiltered,
            brdf_table,
            table_sampler: Self::table_sampler(ctx)?,
            pipelines: Some(IblPipelines::new(ctx)?),
        })
    }

    /// Whether its images are made on the GPU (not stand-ins).
    pub(crate) fn is_made_on_gpu(&self) -> bool {
        self.pipelines.is_some()
    }

    fn table_sampler(ctx: &GpuContext) -> Result<Sampler> {
        Sampler::new(ctx, &SamplerDesc::BILINEAR.with_address(AddressMode::ClampToEdge))
    }

    /// Imports the three images into `graph` in state `initial` (what they hold: nothing yet,
    /// or what the last frame or upload made), to be left sampled. Stand-ins are always
    /// sampled: they were uploaded once.
    pub(crate) fn import<'a>(&'a self, graph: &mut FrameGraph<'a>, initial: SyncState) -> IblNodes {
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let initial = if self.is_made_on_gpu() { initial } else { sampled };
        IblNodes {
            irradiance: graph.import_image("irradiance", &self.irradiance, initial, Some(sampled)),
            prefiltered: graph.import_image("prefiltered", &self.prefiltered, initial, Some(sampled)),
            brdf_table: graph.import_image("brdf table", &self.brdf_table, initial, Some(sampled)),
        }
    }

    /// Adds the passes remaking the images (`nodes`, which become the versions they write)
    /// from `environment` (sampled through `sampler`; `first` when the images hold nothing
    /// yet, so the BRDF table is made too).
    pub(crate) fn add_passes<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        environment: ImageNode,
        sampler: &'a Sampler,
        first: bool,
        nodes: &mut IblNodes,
    ) {
        let Some(pipelines) = self.pipelines.as_ref() else {
            return;
        };
        if first {
            add_brdf_table_pass(graph, pipelines, &mut nodes.brdf_table);
        }
        add_ibl_cube_passes(
            graph,
            pipelines,
            environment,
            sampler,
            &mut nodes.irradiance,
            &mut nodes.prefiltered,
        );
    }
}
