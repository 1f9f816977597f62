//! Normal maps built on the GPU from height maps, as a frame-graph compute pass (for normal
//! maps made at load time). Twin of [`crate::reference::normal_map`].

use std::cell::RefCell;

use crate::error::Result;
use crate::gpu::shaders;
use crate::gpu::{
    Access, BindingKind, ComputePipeline, Descriptor, DescriptorSet, Format, GpuContext, Image, ImageDesc,
    ImageDimension, ImageUsage, Readback, Sampler, ShaderStage, SyncState,
};
use crate::graph::{FrameGraph, GraphCache, Handle, QueueType};
use crate::reference::normal_map::{HeightEdges, NormalMapParams};
use crate::sampling::{AddressMode, SamplerDesc};

use super::target::add_readback_pass;
use super::textures::upload_image;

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
                &[BindingKind::SampledTexture, BindingKind::StorageImage],
                20,
            )?,
            sampler: Sampler::new(ctx, &SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge))?,
        })
    }

    /// Adds a compute pass reading the height map `heights` (level 0) and writing all of
    /// `normals` (an RGBA8 UNORM image of the same size, storage usage); returns the new
    /// version of `normals`. Descriptor sets made while recording go into `keep`.
    pub fn add_pass<'a>(
        &'a self,
        ctx: &'a GpuContext,
        graph: &mut FrameGraph<'a>,
        heights: Handle,
        normals: Handle,
        params: NormalMapParams,
        keep: &'a RefCell<Vec<DescriptorSet>>,
    ) -> Handle {
        let pass = graph.add_pass("normal map", QueueType::Compute);
        graph.read(pass, heights, Access::SampledRead(ShaderStage::Compute));
        let written = graph.write(pass, normals, Access::StorageWrite(ShaderStage::Compute));
        graph.set_record(pass, move |pass| {
            let (source, target) = (pass.image(heights), pass.image(normals));
            let set = DescriptorSet::new(
                ctx,
                &self.pipeline,
                &[
                    Descriptor::TextureLevel(source, 0, &self.sampler),
                    Descriptor::StorageLevel(target, 0),
                ],
            )?;
            let mut push = Vec::with_capacity(20);
            push.extend((source.width() as i32).to_ne_bytes());
            push.extend((source.height() as i32).to_ne_bytes());
            push.extend(params.strength.to_ne_bytes());
            push.extend(i32::from(params.edges == HeightEdges::Wrap).to_ne_bytes());
            push.extend(i32::from(params.invert_y).to_ne_bytes());
            let rec = pass.recorder();
            rec.bind_pipeline(&self.pipeline);
            rec.bind_descriptor_set(&self.pipeline, &set);
            rec.push_constants(&self.pipeline, &push);
            rec.dispatch(source.width().div_ceil(8), source.height().div_ceil(8), 1);
            keep.borrow_mut().push(set);
            Ok(())
        });
        written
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
        let keep = RefCell::new(Vec::new());
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let mut graph = FrameGraph::new(width, height);
        let heights_handle = graph.import_image("height map", &heights, sampled, None);
        let normals_handle = graph.import_image("normal map", &normals, SyncState::UNDEFINED, None);
        let written = self.add_pass(ctx, &mut graph, heights_handle, normals_handle, params, &keep);
        add_readback_pass(&mut graph, written, &readback);
        graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
        drop(keep);
        Ok(readback.rgba8())
    }
}
