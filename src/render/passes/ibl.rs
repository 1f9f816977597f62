//! Image-based lighting as compute passes: the BRDF table of the split sum, the irradiance
//! cube and the prefiltered specular cube (one roughness per mip), made from an environment
//! cube. Twins in [`crate::reference::pbr`].

use crate::error::Result;
use crate::gpu::shaders;
use crate::gpu::{ComputePipeline, GpuContext, Sampler, ShaderStage, Subresources};
use crate::graph::{Bind, FrameGraph, ImageNode, QueueType};
use crate::render::interface;

/// Texels per side of the BRDF table.
pub const BRDF_TABLE_SIZE: u32 = 64;
/// Samples per BRDF table entry.
pub const BRDF_TABLE_SAMPLES: u32 = 256;
/// Texels per face side of the irradiance cube: irradiance is the cosine-weighted integral
/// over a hemisphere, smooth enough for 16 (32 moved glTF renders by at most 1 code and cost
/// 4x: 75 ms of NormalTangentTest's 0.6 s process on lavapipe).
pub const IRRADIANCE_SIDE: u32 = 16;
/// The irradiance integral's grid over the hemisphere: θ steps, φ steps.
pub const IRRADIANCE_GRID: (u32, u32) = (16, 64);
/// Texels per face side of the prefiltered cube's first mip.
pub const PREFILTERED_SIDE: u32 = 64;
/// Mips of the prefiltered cube (roughness 0, 0.25, 0.5, 0.75, 1).
pub const PREFILTERED_MIPS: u32 = 5;
/// Importance samples per prefiltered texel.
pub const PREFILTER_SAMPLES: u32 = 256;

/// The three IBL compute pipelines.
pub struct IblPipelines {
    brdf: ComputePipeline,
    irradiance: ComputePipeline,
    prefilter: ComputePipeline,
}

impl IblPipelines {
    /// Creates them.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            brdf: ComputePipeline::new(
                ctx,
                "ibl brdf table",
                &shaders::IBL_BRDF_COMP,
                &[&interface::ibl_brdf::Set0::<()>::KINDS],
                interface::ibl_brdf::PUSH_CONSTANT_SIZE,
            )?,
            irradiance: ComputePipeline::new(
                ctx,
                "ibl irradiance",
                &shaders::IBL_IRRADIANCE_COMP,
                &[&interface::ibl_irradiance::Set0::<()>::KINDS],
                interface::ibl_irradiance::PUSH_CONSTANT_SIZE,
            )?,
            prefilter: ComputePipeline::new(
                ctx,
                "ibl prefilter",
                &shaders::IBL_PREFILTER_COMP,
                &[&interface::ibl_prefilter::Set0::<()>::KINDS],
                interface::ibl_prefilter::PUSH_CONSTANT_SIZE,
            )?,
        })
    }
}

/// Adds the pass writing the BRDF table into `table` (a [`BRDF_TABLE_SIZE`]² RGBA16F image).
pub fn add_brdf_table_pass<'a>(
    graph: &mut FrameGraph<'a>,
    pipelines: &'a IblPipelines,
    table: &mut ImageNode,
) {
    let (pass, set) = graph.pass("ibl brdf table", QueueType::Compute).bind(
        interface::ibl_brdf::Set0 {
            table: Bind::storage(table, ShaderStage::Compute),
        }
        .into_array(),
    );
    pass.record(move |pass| {
        let set = pass.bound_set(&pipelines.brdf, 0, &set)?;
        let rec = pass.recorder();
        rec.bind_pipeline(&pipelines.brdf);
        rec.bind_descriptor_set(&pipelines.brdf, 0, &set);
        let push = interface::ibl_brdf::Table {
            size: BRDF_TABLE_SIZE,
            samples: BRDF_TABLE_SAMPLES,
        };
        rec.push_constants(&pipelines.brdf, bytemuck::bytes_of(&push));
        rec.dispatch(BRDF_TABLE_SIZE.div_ceil(8), BRDF_TABLE_SIZE.div_ceil(8), 1);
        Ok(())
    });
}

fn faces(level: u32) -> Subresources {
    Subresources {
        base_level: level,
        level_count: 1,
        base_layer: 0,
        layer_count: 6,
    }
}

/// Adds the passes making the irradiance cube and every mip of the prefiltered cube from
/// `environment` (sampled through `sampler`).
pub fn add_ibl_cube_passes<'a>(
    graph: &mut FrameGraph<'a>,
    pipelines: &'a IblPipelines,
    environment: ImageNode,
    sampler: &'a Sampler,
    irradiance: &mut ImageNode,
    prefiltered: &mut ImageNode,
) {
    let (pass, set) = graph.pass("ibl irradiance", QueueType::Compute).bind(
        interface::ibl_irradiance::Set0 {
            environment: Bind::sampled(environment, ShaderStage::Compute, sampler),
            irradiance: Bind::storage(irradiance, ShaderStage::Compute),
        }
        .into_array(),
    );
    pass.record(move |pass| {
        let set = pass.bound_set(&pipelines.irradiance, 0, &set)?;
        let rec = pass.recorder();
        rec.bind_pipeline(&pipelines.irradiance);
        rec.bind_descriptor_set(&pipelines.irradiance, 0, &set);
        let (theta, phi) = IRRADIANCE_GRID;
        let push = interface::ibl_irradiance::Grid {
            side: IRRADIANCE_SIDE,
            theta_steps: theta,
            phi_steps: phi,
        };
        rec.push_constants(&pipelines.irradiance, bytemuck::bytes_of(&push));
        rec.dispatch(IRRADIANCE_SIDE.div_ceil(8), IRRADIANCE_SIDE.div_ceil(8), 6);
        Ok(())
    });
    for mip in 0..PREFILTERED_MIPS {
        let side = (PREFILTERED_SIDE >> mip).max(1);
        let roughness = mip as f32 / (PREFILTERED_MIPS - 1) as f32;
        let (pass, set) = graph
            .pass(
                &format!("ibl prefilter roughness {roughness}"),
                QueueType::Compute,
            )
            .bind(
                interface::ibl_prefilter::Set0 {
                    environment: Bind::sampled(environment, ShaderStage::Compute, sampler),
                    prefiltered: Bind::storage_range(prefiltered, faces(mip), ShaderStage::Compute),
                }
                .into_array(),
            );
        pass.record(move |pass| {
            let set = pass.bound_set(&pipelines.prefilter, 0, &set)?;
            let rec = pass.recorder();
            rec.bind_pipeline(&pipelines.prefilter);
            rec.bind_descriptor_set(&pipelines.prefilter, 0, &set);
            let push = interface::ibl_prefilter::Level {
                side,
                samples: PREFILTER_SAMPLES,
                roughness,
            };
            rec.push_constants(&pipelines.prefilter, bytemuck::bytes_of(&push));
            rec.dispatch(side.div_ceil(8), side.div_ceil(8), 6);
            Ok(())
        });
    }
}
