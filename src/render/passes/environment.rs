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
    Access, ColourOutput, ComputePipeline, GpuContext, GraphicsPipeline, GraphicsPipelineDesc, Sampler,
    ShaderStage, Subresources,
};
use crate::graph::{Bind, FrameGraph, ImageNode, QueueType};
use crate::render::interface;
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
                &[&interface::equirect_to_cube::Set0::<()>::KINDS],
                interface::equirect_to_cube::PUSH_CONSTANT_SIZE,
            )?,
            cube_downsample: ComputePipeline::new(
                ctx,
                "cube downsample",
                &shaders::CUBE_DOWNSAMPLE_COMP,
                &[&interface::cube_downsample::Set0::<()>::KINDS],
                interface::cube_downsample::PUSH_CONSTANT_SIZE,
            )?,
            sphere: GraphicsPipeline::new(
                ctx,
                &GraphicsPipelineDesc {
                    name: "sphere map",
                    vertex: &shaders::FULLSCREEN_VERT,
                    fragment: &shaders::SPHERE_MAP_FRAG,
                    vertex_stride: 0,
                    attributes: &[],
                    sets: &[&interface::sphere_map::Set0::<()>::KINDS],
                    push_constant_size: interface::sphere_map::PUSH_CONSTANT_SIZE,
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

/// `equirect_to_cube.comp`'s push constants.
fn equirect_push(world_to_environment: glam::Mat3, side: u32) -> Vec<u8> {
    // A mat3's columns are padded to 16 bytes in std430.
    let column = |c: glam::Vec3| c.extend(0.0).to_array();
    let block = interface::equirect_to_cube::Resample {
        world_to_environment: [
            column(world_to_environment.x_axis),
            column(world_to_environment.y_axis),
            column(world_to_environment.z_axis),
        ],
        side,
    };
    bytemuck::bytes_of(&block).to_vec()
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
    let push = equirect_push(up.to_environment(), side);
    let faces = Subresources {
        base_level: 0,
        level_count: 1,
        base_layer: 0,
        layer_count: 6,
    };
    let (pass, set) = graph.pass("equirect to cube", QueueType::Compute).bind(
        interface::equirect_to_cube::Set0 {
            equirect: Bind::sampled(source, ShaderStage::Compute, sampler),
            cube: Bind::storage_range(cube, faces, ShaderStage::Compute),
        }
        .into_array(),
    );
    pass.record(move |pass| {
        let set = pass.bound_set(&pipelines.equirect, 0, &set)?;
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
                let source = *cube;
                let (pass, set) = graph.pass(&name, QueueType::Compute).bind(
                    interface::cube_downsample::Set0 {
                        source: Bind::sampled_level(source, faces(level - 1), ShaderStage::Compute, sampler),
                        destination: Bind::storage_range(cube, faces(level), ShaderStage::Compute),
                    }
                    .into_array(),
                );
                pass.record(move |pass| {
                    let pipeline = &pipelines.cube_downsample;
                    let set = pass.bound_set(pipeline, 0, &set)?;
                    let rec = pass.recorder();
                    rec.bind_pipeline(pipeline);
                    rec.bind_descriptor_set(pipeline, 0, &set);
                    let push = interface::cube_downsample::Size {
                        side: destination_side,
                    };
                    rec.push_constants(pipeline, bytemuck::bytes_of(&push));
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
    let block = interface::sphere_map::SphereMap {
        highlight_direction: direction.extend(exponent).to_array(),
        highlight_colour: colour.extend(on).to_array(),
        side: map.size as f32,
    };
    bytemuck::bytes_of(&block).to_vec()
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
    let (pass, set) = graph.pass("sphere map", QueueType::Graphics).bind(
        interface::sphere_map::Set0 {
            environment: Bind::sampled(cube, ShaderStage::Fragment, sampler),
        }
        .into_array(),
    );
    pass.write(target, Access::ColourAttachment).record(move |pass| {
        let set = pass.bound_set(&pipelines.sphere, 0, &set)?;
        let rec = pass.recorder();
        rec.bind_pipeline(&pipelines.sphere);
        rec.bind_descriptor_set(&pipelines.sphere, 0, &set);
        rec.push_constants(&pipelines.sphere, &push);
        rec.draw_range(3, 0);
        Ok(())
    });
}
