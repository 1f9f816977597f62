//! Mip chains as frame-graph passes: one pass per level, each reading level i−1 and writing
//! level i of the same image. Preferring blits ([`MipPreference::Blits`]), a level is
//! blitted (linear filter) where the format supports it and the level above has even sides,
//! so the blit's 2×2 average is exact; otherwise the downsample compute pass takes the
//! coverage-weighted mean, which handles odd sizes. Preferring compute, the compute pass
//! makes every level it can. Both average sRGB in linear space.

use std::cell::RefCell;
use std::rc::Rc;

use crate::error::{Error, Result};
use crate::gpu::shaders;
use crate::gpu::{
    Access, ComputePipeline, Format, GpuContext, ImageDimension, Sampler, ShaderStage, Subresources,
};
use crate::graph::{Bind, FrameGraph, ImageNode, QueueType};
use crate::render::interface;
use crate::sampling::{AddressMode, SamplerDesc};

/// How one mip level is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MipMethod {
    /// A linear-filtered `vkCmdBlitImage2` from the level above (even sides only).
    Blit,
    /// The downsample compute shader (coverage-weighted mean; any size).
    Compute,
    /// The CPU box filter ([`crate::reference::mip`]), uploaded with the image: the fallback
    /// where the format supports neither linear blits nor storage.
    Cpu,
}

/// Which GPU path makes a level that both could make.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MipPreference {
    /// Linear blits wherever the level above has even sides (fixed-function hardware on a
    /// GPU), the compute pass for the rest.
    Blits,
    /// The compute pass for every level of a format it supports; blits only for the others.
    Compute,
}

impl MipPreference {
    /// Blits on GPUs; compute on CPU implementations (lavapipe, SwiftShader). There a blit
    /// runs a driver-internal shader compiled for each format in every process, which the
    /// driver's shader cache does not keep (45-77 ms per format measured on lavapipe 22.3,
    /// a third of the showcase's upload), while the compute pipeline is lightshow's own and
    /// comes from that cache after the first run.
    pub fn for_device(ctx: &GpuContext) -> Self {
        if ctx.device_info().is_cpu() {
            Self::Compute
        } else {
            Self::Blits
        }
    }
}

/// Why the device cannot make mip levels of `format` with linear blits, or `None` when it
/// can.
pub fn blit_mips_unsupported(ctx: &GpuContext, format: Format) -> Option<String> {
    let features = ctx.format_features(format);
    (!(features.blit && features.linear_filter)).then(|| format!("linear-filtered blits of {format:?}"))
}

/// Why the device cannot make mip levels of `format` (of a 3D texture with `volume`) with the
/// downsample compute pass, or `None` when it can.
pub fn compute_mips_unsupported(ctx: &GpuContext, format: Format, volume: bool) -> Option<String> {
    if downsample_shader(format, volume).is_none() {
        let shape = if volume { "3D" } else { "2D" };
        return Some(format!("a downsample shader storing {shape} {format:?}"));
    }
    let storage = format.storage_format();
    if !ctx.format_features(format).sampled || !ctx.format_features(storage).storage {
        return Some(format!("sampled {format:?} and storage {storage:?} images"));
    }
    // The shader's `rgba16` layout qualifier is one of SPIR-V's extended storage formats.
    if storage == Format::Rgba16Unorm && !ctx.capabilities().storage_image_extended_formats {
        return Some("shaderStorageImageExtendedFormats (for rgba16 storage images)".into());
    }
    None
}

/// The downsample shader variant that stores `format` (through its storage view), if any.
fn downsample_shader(format: Format, volume: bool) -> Option<&'static shaders::ShaderBinary> {
    match (format.storage_format(), volume) {
        (Format::Rgba8Unorm, false) => Some(&shaders::DOWNSAMPLE_COMP_FLAT),
        (Format::Rgba16Unorm, false) => Some(&shaders::DOWNSAMPLE_COMP_FLAT_RGBA16),
        (Format::Rgba32Float, false) => Some(&shaders::DOWNSAMPLE_COMP_FLAT_RGBA32F),
        (Format::Rgba8Unorm, true) => Some(&shaders::DOWNSAMPLE_COMP_VOLUME),
        _ => None,
    }
}

/// How each level of a chain is made: element i is level i + 1. `size` is level 0's width,
/// height and depth; `volume` says it is a 3D texture.
pub fn plan_mips(
    ctx: &GpuContext,
    format: Format,
    size: (u32, u32, u32),
    volume: bool,
    levels: u32,
    preference: MipPreference,
) -> Vec<MipMethod> {
    let can_compute = compute_mips_unsupported(ctx, format, volume).is_none();
    let can_blit = blit_mips_unsupported(ctx, format).is_none()
        && !(preference == MipPreference::Compute && can_compute);
    (1..levels)
        .map(|level| {
            let side = |s: u32| (s >> (level - 1)).max(1);
            let even = [size.0, size.1, size.2]
                .iter()
                .all(|&s| side(s) % 2 == 0 || side(s) == 1);
            match (can_blit && even, can_compute) {
                (true, _) => MipMethod::Blit,
                (false, true) => MipMethod::Compute,
                // A blit of an odd side is not a box filter: the CPU makes the rest exactly.
                (false, false) => MipMethod::Cpu,
            }
        })
        .collect()
}

/// The downsample compute pipelines, each made when a level first needs it, and the sampler
/// they read through.
pub struct MipGenerator {
    pipelines: RefCell<Vec<(DownsampleKey, Rc<ComputePipeline>)>>,
    sampler: Sampler,
}

impl MipGenerator {
    /// Creates the sampler; pipelines come on first use.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            pipelines: RefCell::new(Vec::new()),
            sampler: Sampler::new(ctx, &SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge))?,
        })
    }

    /// The pipeline storing `format` (3D with `volume`), specialised for `halves` (each
    /// side exactly twice the destination's) and for encoding sRGB when `format` is sRGB.
    fn pipeline(
        &self,
        ctx: &GpuContext,
        format: Format,
        volume: bool,
        halves: bool,
    ) -> Result<std::rc::Rc<ComputePipeline>> {
        let shader = downsample_shader(format, volume).ok_or_else(|| Error::Unsupported {
            device: ctx.device_info().name.clone(),
            what: format!("a downsample pass for {format:?}"),
        })?;
        let key = DownsampleKey {
            shader,
            halves,
            encode_srgb: format == Format::Rgba8Srgb,
        };
        if let Some((_, p)) = self.pipelines.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(p.clone());
        }
        let name = format!(
            "downsample {}{}{}",
            shader.variant,
            if halves { " halves" } else { "" },
            if key.encode_srgb { " sRGB" } else { "" }
        );
        let constants = [(0, u32::from(halves)), (1, u32::from(key.encode_srgb))];
        let pipeline = Rc::new(ComputePipeline::specialised(
            ctx,
            &name,
            shader,
            &[&interface::downsample::Set0::<()>::KINDS],
            interface::downsample::PUSH_CONSTANT_SIZE,
            &constants,
        )?);
        self.pipelines.borrow_mut().push((key, pipeline.clone()));
        Ok(pipeline)
    }
}

/// Which downsample pipeline a level needs: the shader variant and its specialization
/// constants (`glsl/downsample.comp`'s `HALVES` and `ENCODE_SRGB`).
#[derive(Clone, Copy)]
struct DownsampleKey {
    shader: &'static shaders::ShaderBinary,
    halves: bool,
    encode_srgb: bool,
}

impl PartialEq for DownsampleKey {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.shader, other.shader)
            && self.halves == other.halves
            && self.encode_srgb == other.encode_srgb
    }
}

/// What compute mip passes need while recording.
#[derive(Clone, Copy)]
pub struct ComputeMips<'a> {
    /// The device.
    pub ctx: &'a GpuContext,
    /// The pipelines.
    pub generator: &'a MipGenerator,
}

/// Adds one blit pass per level 1..`levels`: pass i reads level i−1 as a transfer source and
/// writes level i. Returns the version with every level written.
pub fn add_mip_chain_passes(graph: &mut FrameGraph<'_>, image: ImageNode, levels: u32) -> ImageNode {
    let methods = vec![MipMethod::Blit; levels.saturating_sub(1) as usize];
    add_mip_passes(graph, image, (0, 0, 0), 1, &methods, None)
}

/// Adds a pass per level from `first`, made as `methods[level - 1]` says (`Cpu` levels are
/// skipped: they were uploaded). `size` is level 0's width, height and depth; compute passes
/// need `compute`.
///
/// # Panics
/// If a compute level is planned without `compute`.
pub fn add_mip_passes<'a>(
    graph: &mut FrameGraph<'a>,
    image: ImageNode,
    size: (u32, u32, u32),
    first: u32,
    methods: &[MipMethod],
    compute: Option<ComputeMips<'a>>,
) -> ImageNode {
    let mut current = image;
    for level in first..=methods.len() as u32 {
        match methods[level as usize - 1] {
            MipMethod::Cpu => {}
            MipMethod::Blit => {
                graph
                    .pass(&format!("mip {level} (blit)"), QueueType::Transfer)
                    .read_range(current, Access::TransferSrc, Subresources::level(level - 1))
                    .write_range(&mut current, Access::TransferDst, Subresources::level(level))
                    .record(move |pass| {
                        pass.blit_mip(image, level);
                        Ok(())
                    });
            }
            MipMethod::Compute => {
                let ComputeMips { ctx, generator } = compute.expect("compute mips need a generator");
                let side = |s: u32, l: u32| (s >> l).max(1);
                let source = [
                    side(size.0, level - 1),
                    side(size.1, level - 1),
                    side(size.2, level - 1),
                ];
                let dest = [side(size.0, level), side(size.1, level), side(size.2, level)];
                let read = current;
                let (pass, set) = graph
                    .pass(&format!("mip {level} (compute)"), QueueType::Compute)
                    .bind(
                        interface::downsample::Set0 {
                            source: Bind::sampled_level(
                                read,
                                Subresources::level(level - 1),
                                ShaderStage::Compute,
                                &generator.sampler,
                            ),
                            destination: Bind::storage_range(
                                &mut current,
                                Subresources::level(level),
                                ShaderStage::Compute,
                            ),
                        }
                        .into_array(),
                    );
                pass.record(move |pass| {
                    let img = pass.image(image);
                    let volume = img.dimension() == ImageDimension::D3;
                    let group = if volume { 4 } else { 8 };
                    // Exact halving in both directions (a side of 1 staying 1 is not).
                    let halves = !volume && source[0] == 2 * dest[0] && source[1] == 2 * dest[1];
                    // The pipeline is chosen by the image's format; every variant has the
                    // same set layout.
                    let pipeline = generator.pipeline(ctx, img.format(), volume, halves)?;
                    let set = pass.bound_set(&*pipeline, 0, &set)?;
                    let size = |s: [u32; 3]| [s[0] as i32, s[1] as i32, s[2] as i32, 0];
                    let push = interface::downsample::Sizes {
                        source_size: size(source),
                        destination_size: size(dest),
                    };
                    let rec = pass.recorder();
                    rec.bind_pipeline(&*pipeline);
                    rec.bind_descriptor_set(&*pipeline, 0, &set);
                    rec.push_constants(&*pipeline, bytemuck::bytes_of(&push));
                    let depth_groups = if group == 4 { dest[2].div_ceil(4) } else { 1 };
                    rec.dispatch(dest[0].div_ceil(group), dest[1].div_ceil(group), depth_groups);
                    Ok(())
                });
            }
        }
    }
    current
}

/// How a texture's chain was made, level by level (element i is level i + 1).
pub type MipSource = Vec<MipMethod>;
