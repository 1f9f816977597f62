//! Frame-graph paths that the scene cases do not reach: a pass drawing over an attachment an
//! earlier pass left (the graph must LOAD it), and storage images written and read by
//! compute passes in one layout (GENERAL), where only the graph's same-layout barriers keep
//! synchronization validation quiet.

use glam::Vec3;
use image::RgbaImage;

use super::compare::Tolerance;
use super::renderers::FlatRenderer;
use super::{CaseOutput, Check};
use crate::Result;
use lightshow::gpu::shaders;
use lightshow::gpu::{BindingKind, ComputePipeline, Format, FrameSet, GpuContext, LoadOp, ShaderStage};
use lightshow::graph::{Bind, FrameGraph, GraphCache, ImageSize, Node, QueueType, TransientImageDesc};
use lightshow::reference::raster::{FlatTriangle, rasterize};
use lightshow::render::OffscreenTarget;
use lightshow::render::interface::storage_pattern as pattern;

const SIZE: (u32, u32) = (64, 48);

fn tri(a: [f32; 2], b: [f32; 2], c: [f32; 2], colour: [u8; 4]) -> FlatTriangle {
    FlatTriangle {
        positions: [a, b, c].map(|p| Vec3::new(p[0], p[1], 0.5)),
        colour,
    }
}

pub(super) fn load_keeps_contents(ctx: &GpuContext) -> Result<CaseOutput> {
    // Pass 1 clears and draws two triangles; pass 2 draws one more over part of them. The
    // first pass's pixels survive only if the graph loads the attachment in pass 2.
    let first = [
        tri([-0.9, -0.9], [0.6, -0.7], [-0.5, 0.8], [220, 60, 40, 255]),
        tri([0.2, 0.1], [0.95, 0.2], [0.5, 0.95], [40, 200, 90, 255]),
    ];
    let second = [tri([-0.2, -0.5], [0.8, -0.9], [0.3, 0.6], [60, 90, 230, 255])];
    let clear = [16, 16, 32, 255];
    let target = OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?;
    let (actual, loads) =
        FlatRenderer::new(ctx)?.render_in_passes(ctx, &target, clear, &[&first, &second])?;
    let all: Vec<FlatTriangle> = first.iter().chain(&second).copied().collect();
    let reference = rasterize(
        SIZE.0,
        SIZE.1,
        clear,
        &all,
        false,
        ctx.capabilities().sub_pixel_precision_bits,
    );
    let loaded = loads.get(1).is_some_and(|&l| l == LoadOp::Load);
    let mut out = CaseOutput::images(reference.image, actual, Tolerance::EXACT);
    out.certain = Some(reference.certain);
    out.checks.push(Check::equals(
        "second_pass_loads_the_attachment",
        f64::from(u8::from(loaded)),
        1.0,
    ));
    let loads: Vec<String> = loads.iter().map(ToString::to_string).collect();
    out.notes
        .push(format!("colour load ops per pass: {}", loads.join("; ")));
    Ok(out)
}

/// What the three storage passes leave: the fill pattern, plus `ADD` (UNORM-clamped on
/// store), copied with red and blue swapped. Twin of `glsl/storage_pattern.comp`.
pub fn expected_pattern(width: u32, height: u32) -> RgbaImage {
    RgbaImage::from_fn(width, height, |x, y| {
        let fill = [x * 8, y * 8, (x ^ y) * 4, 255].map(|v| v as f32 / 255.0);
        let sum: [u8; 4] = std::array::from_fn(|c| lightshow::reference::colour::unorm8(fill[c] + ADD[c]));
        image::Rgba([sum[2], sum[1], sum[0], sum[3]])
    })
}

/// What the accumulate pass adds.
const ADD: [f32; 4] = [16.0 / 255.0, 32.0 / 255.0, 48.0 / 255.0, 0.0];

pub(super) fn storage_same_layout(ctx: &GpuContext) -> Result<CaseOutput> {
    // fill A (compute write) -> accumulate A (compute read-modify-write) -> copy A to B
    // (compute read of A, write of B) -> readback of B. A stays in GENERAL throughout, so no
    // layout transition hides a missing barrier.
    // `fill` and `accumulate` declare binding 0 (`image`) only; `swizzle_copy` both.
    let two: &[BindingKind] = &pattern::Set0::<()>::KINDS;
    let one = &two[..1];
    let push_size = pattern::PUSH_CONSTANT_SIZE;
    let fill = ComputePipeline::new(
        ctx,
        "fill",
        &shaders::STORAGE_PATTERN_COMP_FILL,
        &[one],
        push_size,
    )?;
    let accumulate = ComputePipeline::new(
        ctx,
        "accumulate",
        &shaders::STORAGE_PATTERN_COMP_ACCUMULATE,
        &[one],
        push_size,
    )?;
    let copy = ComputePipeline::new(
        ctx,
        "swizzle copy",
        &shaders::STORAGE_PATTERN_COMP_SWIZZLE_COPY,
        &[two],
        push_size,
    )?;
    let target = OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?;
    let push = pattern::Pattern {
        size: [SIZE.0 as i32, SIZE.1 as i32],
        _pad0: [0; 2],
        add: ADD,
    };
    let push = bytemuck::bytes_of(&push);
    let mut graph = FrameGraph::new(SIZE.0, SIZE.1);
    let desc = TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm);
    let a = graph.create_image("A", desc);
    let b = graph.create_image("B", desc);
    let (mut a_version, mut b_version) = (a, b);
    let stage = ShaderStage::Compute;
    let fill = &fill;
    // `fill` and `accumulate` bind `image` only.
    let (pass, set) = graph
        .pass("fill A", QueueType::Compute)
        .bind([Bind::storage(&mut a_version, stage)]);
    pass.record(move |pass| {
        let set = pass.bound_set(fill, 0, &set)?;
        record_dispatch(pass.recorder(), fill, &set, push);
        Ok(())
    });
    let accumulate = &accumulate;
    let (pass, set) = graph
        .pass("accumulate A", QueueType::Compute)
        .bind([Bind::storage(&mut a_version, stage)]);
    pass.record(move |pass| {
        let set = pass.bound_set(accumulate, 0, &set)?;
        record_dispatch(pass.recorder(), accumulate, &set, push);
        Ok(())
    });
    let copy = &copy;
    let (pass, set) = graph.pass("copy A to B", QueueType::Compute).bind(
        pattern::Set0 {
            image: Bind::storage_read(a_version, stage),
            destination: Bind::storage(&mut b_version, stage),
        }
        .into_array(),
    );
    pass.record(move |pass| {
        let set = pass.bound_set(copy, 0, &set)?;
        record_dispatch(pass.recorder(), copy, &set, push);
        Ok(())
    });
    target.add_readback_pass(&mut graph, b_version);
    let mut cache = GraphCache::default();
    let report = graph.execute(ctx, &mut cache)?;
    // With the write-after-write barrier before `accumulate` removed, synchronization
    // validation (Debian 12's layer, 1.3.239) reported nothing, so the planned barrier is
    // checked too.
    let accumulate_barriers = cache.compiled().map_or(0, |c| {
        c.passes.iter().find(|p| p.pass == 1).map_or(0, |p| {
            p.barriers
                .iter()
                .filter(|b| b.resource == a.handle().resource())
                .count()
        })
    });
    let mut out = CaseOutput::images(expected_pattern(SIZE.0, SIZE.1), target.rgba8(), Tolerance::EXACT);
    out.checks.push(Check::equals(
        "barriers_on_a_before_accumulate",
        accumulate_barriers as f64,
        1.0,
    ));
    out.notes.push(format!(
        "fill, accumulate and copy in GENERAL, then readback: {} barriers",
        report.barriers
    ));
    Ok(out)
}

fn record_dispatch(
    rec: &mut lightshow::gpu::Recorder<'_>,
    pipeline: &ComputePipeline,
    set: &FrameSet,
    push: &[u8],
) {
    rec.bind_pipeline(pipeline);
    rec.bind_descriptor_set(pipeline, 0, set);
    rec.push_constants(pipeline, push);
    rec.dispatch(SIZE.0.div_ceil(8), SIZE.1.div_ceil(8), 1);
}
