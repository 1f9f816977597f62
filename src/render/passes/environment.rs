//! Environment passes: an equirectangular image resampled into a cube (compute), a cube's
//! mip chain (per level, all six faces at once: a compute downsample, or blits where the
//! cube's side is not a power of two), and a classic sphere map made from a cube
//! (a full-screen pass). The capture of a cube from a point is six opaque passes, one per
//! face (see [`crate::render::FramePlan`]).

use glam::Vec3;

use super::post::HDR_FORMAT;
use crate::error::Result;
use crate::gpu::shaders;
use crate::gpu::{
    Access, BindingKind, ColourOutput, ComputePipeline, Descriptor, GpuContext, GraphicsPipeline,
    GraphicsPipelineDesc, Sampler, ShaderStage, Subresources,
};
use crate::graph::{FrameGraph, ImageNode, QueueType};
use crate::scene::{SphereMap, UpAxis};

/// The pipelines that make environment maps.
pub struct EnvironmentPipelines {
    equirect: ComputePipeline,
    sphere: GraphicsPipeline,
    cube_downsample: ComputePipeline,
}

impl EnvironmentPipelines {
    /// Creates them.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            equirect: ComputePipeline::new(
                ctx,
                "equirect to cube",
                &shaders::EQUIRECT_TO_CUBE_COMP,
                &[&[BindingKind::SampledTexture, BindingKind::StorageImage]],
                EQUIRECT_PUSH_SIZE,
            )?,
            cube_downsample: ComputePipeline::new(
                ctx,
                "cube downsample",
                &shaders::CUBE_DOWNSAMPLE_COMP,
                &[&[BindingKind::SampledTexture, BindingKind::StorageImage]],
                4,
            )?,
            sphere: GraphicsPipeline::new(
                ctx,
                &GraphicsPipelineDesc {
                    name: "sphere map",
                    vertex: &shaders::FULLSCREEN_VERT,
                    fragment: &shaders::SPHERE_MAP_FRAG,
                    vertex_stride: 0,
                    attributes: &[],
                    sets: &[&[BindingKind::SampledTexture]],
                    push_constant_size: 36,
                    colour_format: HDR_FORMAT,
                    depth_stencil: false,
                    constants: &[],
                    colour_output: ColourOutput::Write,
                    topology: crate::gpu::PrimitiveTopology::Triangles,
                },
            )?,
        })
    }
}

/// `equirect_to_cube.comp`'s push constants: `mat3 world_to_environment` (std430: three
/// columns, each padded to 16 bytes) at 0, then `uint side` at 48.
const EQUIRECT_PUSH_SIZE: u32 = 52;

fn equirect_push(world_to_environment: glam::Mat3, side: u32) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(EQUIRECT_PUSH_SIZE as usize);
    for column in world_to_environment.to_cols_array_2d() {
        bytes.extend(column.iter().chain(&[0.0]).flat_map(|v| v.to_ne_bytes()));
    }
    bytes.extend(side.to_ne_bytes());
    debug_assert_eq!(bytes.len(), EQUIRECT_PUSH_SIZE as usize);
    bytes
}

/// Adds the pass resampling the equirectangular `source` (sampled through `sampler`) into
/// level 0 of every face of `cube` (`side` texels square), the image's +Y standing for the
/// world's `up`.
pub fn add_equirect_pass<'a>(
    graph: &mut FrameGraph<'a>,
    pipelines: &'a EnvironmentPipelines,
    source: ImageNode,
    sampler: &'a Sampler,
    cube: &mut ImageNode,
    side: u32,
    up: UpAxis,
) {
    let target = *cube;
    let push = equirect_push(up.to_environment(), side);
    graph
        .pass("equirect to cube", QueueType::Compute)
        .read(source, Access::SampledRead(ShaderStage::Compute))
        .write_range(
            cube,
            Access::StorageWrite(ShaderStage::Compute),
            Subresources {
                base_level: 0,
                level_count: 1,
                base_layer: 0,
                layer_count: 6,
            },
        )
        .record(move |pass| {
            let set = pass.descriptor_set(
                &pipelines.equirect,
                0,
                &[
                    Descriptor::Texture(pass.image(source), sampler),
                    Descriptor::StorageLevel(pass.image(target), 0),
                ],
            )?;
            let rec = pass.recorder();
            rec.bind_pipeline(&pipelines.equirect);
            rec.bind_descriptor_set(&pipelines.equirect, 0, &set);
            rec.push_constants(&pipelines.equirect, &push);
            rec.dispatch(side.div_ceil(8), side.div_ceil(8), 6);
            Ok(())
        });
}

/// How an environment cube's mip chain is made.
#[derive(Clone, Copy)]
pub enum CubeMips<'a> {
    /// Linear 2:1 blits of all six faces per level.
    Blits,
    /// The downsample compute pass (sides that are powers of two), reading through `sampler`
    /// (linear, clamped; one level is bound, so trilinear reads as bilinear).
    Compute(&'a EnvironmentPipelines, &'a Sampler),
}

/// Adds a pass per level making `cube`'s mip chain (all six faces at once) from level 0, as
/// `method` says; `side` is level 0's.
pub fn add_cube_mip_passes<'a>(
    graph: &mut FrameGraph<'a>,
    cube: &mut ImageNode,
    side: u32,
    levels: u32,
    method: CubeMips<'a>,
) {
    let faces = |level| Subresources {
        base_level: level,
        level_count: 1,
        base_layer: 0,
        layer_count: 6,
    };
    let image = *cube;
    for level in 1..levels {
        let name = format!("environment mip {level}");
        match method {
            CubeMips::Blits => {
                graph
                    .pass(&name, QueueType::Transfer)
                    .read_range(*cube, Access::TransferSrc, faces(level - 1))
                    .write_range(cube, Access::TransferDst, faces(level))
                    .record(move |pass| {
                        pass.blit_mip(image, level);
                        Ok(())
                    });
            }
            CubeMips::Compute(pipelines, sampler) => {
                let destination_side = (side >> level).max(1);
                graph
                    .pass(&name, QueueType::Compute)
                    .read_range(*cube, Access::SampledRead(ShaderStage::Compute), faces(level - 1))
                    .write_range(cube, Access::StorageWrite(ShaderStage::Compute), faces(level))
                    .record(move |pass| {
                        let img = pass.image(image);
                        let pipeline = &pipelines.cube_downsample;
                        let set = pass.descriptor_set(
                            pipeline,
                            0,
                            &[
                                Descriptor::TextureLevel(img, level - 1, sampler),
                                Descriptor::StorageLevel(img, level),
                            ],
                        )?;
                        let rec = pass.recorder();
                        rec.bind_pipeline(pipeline);
                        rec.bind_descriptor_set(pipeline, 0, &set);
                        rec.push_constants(pipeline, &destination_side.to_ne_bytes());
                        rec.dispatch(destination_side.div_ceil(8), destination_side.div_ceil(8), 6);
                        Ok(())
                    });
            }
        }
    }
}

/// The sphere map pass's push constant.
fn sphere_push(map: &SphereMap) -> Vec<u8> {
    let (direction, colour, exponent, on) = match map.highlight {
        Some((d, c, m)) => (d, c, m, 1.0),
        None => (Vec3::Z, Vec3::ZERO, 1.0, 0.0),
    };
    [
        direction.x,
        direction.y,
        direction.z,
        exponent,
        colour.x,
        colour.y,
        colour.z,
        on,
        map.size as f32,
    ]
    .iter()
    .flat_map(|v| v.to_ne_bytes())
    .collect()
}

/// Adds the pass making the classic sphere map `target` (a `map.size`² HDR image) from
/// `cube` (sampled through `sampler`), with the map's highlight baked in.
pub fn add_sphere_map_pass<'a>(
    graph: &mut FrameGraph<'a>,
    pipelines: &'a EnvironmentPipelines,
    cube: ImageNode,
    sampler: &'a Sampler,
    map: SphereMap,
    target: &mut ImageNode,
) {
    let push = sphere_push(&map);
    graph
        .pass("sphere map", QueueType::Graphics)
        .read(cube, Access::SampledRead(ShaderStage::Fragment))
        .write(target, Access::ColourAttachment)
        .record(move |pass| {
            let set = pass.descriptor_set(
                &pipelines.sphere,
                0,
                &[Descriptor::Texture(pass.image(cube), sampler)],
            )?;
            let rec = pass.recorder();
            rec.bind_pipeline(&pipelines.sphere);
            rec.bind_descriptor_set(&pipelines.sphere, 0, &set);
            rec.push_constants(&pipelines.sphere, &push);
            rec.draw_range(3, 0);
            Ok(())
        });
}
