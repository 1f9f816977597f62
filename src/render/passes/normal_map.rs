//! Normal maps built on the GPU from height maps, as a frame-graph compute pass (for normal
//! maps made at load time). Twin of [`crate::reference::normal_map`].

use super::readback::add_readback_pass;
use crate::error::Result;
use crate::gpu::shaders;
use crate::gpu::{
    Access, ComputePipeline, Format, GpuContext, Image, ImageDesc, ImageDimension, ImageUsage, Readback,
    Sampler, ShaderStage, SyncState,
};
use crate::graph::{Bind, FrameGraph, GraphCache, ImageNode, QueueType};
use crate::reference::normal_map::{HeightEdges, NormalMapParams};
use crate::render::interface;
use crate::render::upload_image;
use crate::sampling::{AddressMode, SamplerDesc};

/// The normal-map compute pipeline.
pub struct NormalMapBuilder {
    pipeline: ComputePipeline,
    sampler: Sampler,
}

impl NormalMapBuilder {
    /// Creates the pipeline.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            pipeline: ComputePipeline::new(
                ctx,
                "normal map",
                &shaders::NORMAL_MAP_COMP,
                &[&interface::normal_map::Set0::<()>::KINDS],
                interface::normal_map::PUSH_CONSTANT_SIZE,
            )?,
            sampler: Sampler::new(ctx, &SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge))?,
        })
    }

    /// Adds a compute pass reading the height map `heights` (level 0) and writing all of
    /// `normals` (an RGBA8 UNORM image of the same size, storage usage); `normals` becomes the
    /// written version.
    pub fn add_pass<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        heights: ImageNode,
        normals: &mut ImageNode,
        params: NormalMapParams,
    ) {
        let (pass, set) = graph.pass("normal map", QueueType::Compute).bind(
            interface::normal_map::Set0 {
                // The shader fetches level 0.
                height_map: Bind::sampled(heights, ShaderStage::Compute, &self.sampler),
                normal_map: Bind::storage(normals, ShaderStage::Compute),
            }
            .into_array(),
        );
        pass.record(move |pass| {
            let source = pass.image(heights);
            let set = pass.bound_set(&self.pipeline, 0, &set)?;
            let push = interface::normal_map::Params {
                size: [source.width() as i32, source.height() as i32],
                strength: params.strength,
                wrap: i32::from(params.edges == HeightEdges::Wrap),
                invert_y: i32::from(params.invert_y),
            };
            let rec = pass.recorder();
            rec.bind_pipeline(&self.pipeline);
            rec.bind_descriptor_set(&self.pipeline, 0, &set);
            rec.push_constants(&self.pipeline, bytemuck::bytes_of(&push));
            rec.dispatch(source.width().div_ceil(8), source.height().div_ceil(8), 1);
            Ok(())
        });
    }

    /// Builds the normal map of `height_map` on the GPU and reads it back.
    pub fn build(
        &self,
        ctx: &GpuContext,
        height_map: &image::RgbaImage,
        params: NormalMapParams,
    ) -> Result<image::RgbaImage> {
        let (width, height) = height_map.dimensions();
        let desc = |name, usage| ImageDesc {
            name,
            width,
            height,
            format: Format::Rgba8Unorm,
            usage,
            mip_levels: 1,
            layers: 1,
            dimension: ImageDimension::D2,
            depth: 1,
        };
        let heights = upload_image(ctx, &desc("height map", ImageUsage::SAMPLED), height_map.as_raw())?;
        let normals = Image::new(
            ctx,
            &desc("normal map", ImageUsage::STORAGE | ImageUsage::TRANSFER_SRC),
        )?;
        let readback = Readback::new(ctx, width, height)?;
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let mut graph = FrameGraph::new(width, height);
        let heights_node = graph.import_image("height map", &heights, sampled, None);
        let mut normals_node = graph.import_image("normal map", &normals, SyncState::UNDEFINED, None);
        self.add_pass(&mut graph, heights_node, &mut normals_node, params);
        add_readback_pass(&mut graph, normals_node, &readback);
        graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
        Ok(readback.rgba8())
    }
}
