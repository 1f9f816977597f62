//! Executing a compiled graph: physical transients (aliased), one command buffer with the
//! planned barriers, dynamic rendering around attachment passes, debug labels and timestamps.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::alias::{self, AliasPlan, AliasRequest, plan_aliasing};
use super::compile::{CompiledGraph, DeviceFormats, PlannedBarrier, clear_bits};
use super::{BufferNode, FrameGraph, ImageNode, ImageSize, Node, RecordFn, ResourceKind};
use crate::error::Result;
use crate::gpu::{
    Access, Attachment, Buffer, BufferBarrier, BufferMemory, Descriptor, DescriptorArena, FrameSet,
    GpuContext, Image, ImageBarrier, ImageDesc, MemoryBlock, Pipeline, Recorder, Subresources,
    TimestampQueries,
};

/// What a pass's record closure works with.
pub struct PassContext<'a, 'r> {
    rec: &'a mut Recorder<'r>,
    name: &'a str,
    /// The pass's declared accesses: (image or buffer index, access, levels and layers).
    accesses: &'a [(usize, Access, Option<Subresources>)],
    images: &'a [Option<&'a Image>],
    buffers: &'a [Option<&'a Buffer>],
    descriptors: &'a DescriptorArena,
}

impl<'a, 'r> PassContext<'a, 'r> {
    /// The command recorder (rendering has begun when the pass has attachments).
    pub fn recorder(&mut self) -> &mut Recorder<'r> {
        self.rec
    }

    /// The physical image behind `node` (any version).
    pub fn image(&self, node: ImageNode) -> &'a Image {
        self.images[node.0.resource].expect("an ImageNode always names an image of its graph")
    }

    /// The physical buffer behind `node`.
    pub fn buffer(&self, node: BufferNode) -> &'a Buffer {
        self.buffers[node.0.resource].expect("a BufferNode always names a buffer of its graph")
    }

    /// Whether this pass declared `node` with `access` on mip `level` (every level when the
    /// declaration names no range).
    fn declared(&self, node: impl Node, access: Access, level: u32) -> bool {
        self.accesses.iter().any(|&(resource, a, range)| {
            resource == node.handle().resource
                && a == access
                && range.is_none_or(|r| (r.base_level..r.base_level + r.level_count).contains(&level))
        })
    }

    pub(super) fn require(&self, node: impl Node, access: Access, level: u32, command: &str) {
        assert!(
            self.declared(node, access, level),
            "pass `{}`: {command} needs node {:?} declared {access:?} at level {level} \
             (the graph synchronises only what a pass declares)",
            self.name,
            node.handle(),
        );
    }

    /// Copies tightly packed texels from `buffer` (at `offset`) into mip `level` of `image`
    /// (every layer), which this pass wrote as `Access::TransferDst`.
    ///
    /// # Panics
    /// When the pass did not declare `image` `TransferDst` at that level.
    pub fn copy_buffer_to_image(&mut self, buffer: &Buffer, offset: u64, image: ImageNode, level: u32) {
        self.require(image, Access::TransferDst, level, "copy_buffer_to_image");
        let target = self.image(image);
        // SAFETY: declared TransferDst at this level, so the graph put it in
        // TRANSFER_DST_OPTIMAL before this pass.
        unsafe { self.rec.copy_buffer_to_image(buffer, offset, target, level) };
    }

    /// Copies mip `level` of `image` (every layer), which this pass read as
    /// `Access::TransferSrc`, into `buffer`, tightly packed.
    ///
    /// # Panics
    /// When the pass did not declare `image` `TransferSrc` at that level.
    pub fn copy_level_to_buffer(&mut self, image: ImageNode, level: u32, buffer: &Buffer) {
        self.require(image, Access::TransferSrc, level, "copy_level_to_buffer");
        let source = self.image(image);
        // SAFETY: declared TransferSrc at this level: the graph put it in TRANSFER_SRC_OPTIMAL.
        unsafe { self.rec.copy_level_to_buffer(source, level, buffer) };
    }

    /// [`copy_level_to_buffer`](Self::copy_level_to_buffer) of mip 0.
    pub fn copy_image_to_buffer(&mut self, image: ImageNode, buffer: &Buffer) {
        self.copy_level_to_buffer(image, 0, buffer);
    }

    /// Blits all of `src` (read as `TransferSrc`) into all of `dst` (written as
    /// `TransferDst`), scaled linearly and converted between their formats.
    ///
    /// # Panics
    /// When the pass did not declare them so.
    pub fn blit_image(&mut self, src: ImageNode, dst: ImageNode) {
        self.require(src, Access::TransferSrc, 0, "blit_image");
        self.require(dst, Access::TransferDst, 0, "blit_image");
        let (from, to) = (self.image(src), self.image(dst));
        // SAFETY: declared, so the graph put them in TRANSFER_SRC and TRANSFER_DST_OPTIMAL.
        unsafe { self.rec.blit_image(from, to) };
    }

    /// Blits mip `level - 1` of `image` (read as `TransferSrc` at that level) into `level`
    /// (written as `TransferDst`), halving it linearly. The format must support linear blits.
    ///
    /// # Panics
    /// When the pass did not declare the two levels so.
    pub fn blit_mip(&mut self, image: ImageNode, level: u32) {
        self.require(image, Access::TransferSrc, level - 1, "blit_mip");
        self.require(image, Access::TransferDst, level, "blit_mip");
        let target = self.image(image);
        // SAFETY: both levels declared, so the graph put them in the blit's layouts; the
        // callers check linear-blit support when they choose blits.
        unsafe { self.rec.blit_mip(target, level) };
    }

    /// A descriptor set `index` of `pipeline` for this frame, from the graph cache's arena:
    /// valid until the cache executes its next frame. Passes make their sets through
    /// [`bound_set`](Self::bound_set), from what they declared.
    pub(super) fn descriptor_set(
        &self,
        pipeline: &impl Pipeline,
        index: u32,
        descriptors: &[Descriptor<'_>],
    ) -> Result<FrameSet> {
        self.descriptors.allocate(pipeline, index, descriptors)
    }
}

/// GPU time of one pass.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTiming {
    /// The pass's name.
    pub name: String,
    /// From the timestamp before its barriers to the one after its commands; `None` unless
    /// the cache keeps timestamps ([`GraphCache::with_timing`]) and the queue has them.
    pub gpu: Option<Duration>,
}

/// What one execution did.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// The passes that ran, in order, with their GPU times.
    pub passes: Vec<PassTiming>,
    /// The passes culled.
    pub culled: Vec<String>,
    /// Whether the graph was compiled (and transients created) for this execution, rather
    /// than taken from the cache.
    pub recompiled: bool,
    /// Barriers recorded.
    pub barriers: usize,
    /// Transient image memory without aliasing, in bytes.
    pub transient_bytes_requested: u64,
    /// Transient image memory allocated, in bytes.
    pub transient_bytes_allocated: u64,
    /// CPU time to compile (when recompiled), record, submit and wait (from the start of
    /// [`FrameGraph::submit`] to the end of [`PendingFrame::wait`]).
    pub cpu: Duration,
}

/// Keeps a compiled graph and its physical transient resources from one frame to the next,
/// for as long as the graph's shape (passes, accesses, resource descs, output size) is the
/// same.
pub struct GraphCache {
    aliasing: bool,
    timing: bool,
    key: Option<u64>,
    compiled: Option<CompiledGraph>,
    alias_plan: AliasPlan,
    transient_images: Vec<Option<Image>>,
    transient_buffers: Vec<Option<Buffer>>,
    blocks: Vec<Arc<MemoryBlock>>,
    timestamps: Option<TimestampQueries>,
    /// The per-frame descriptor sets passes ask for; reset at the start of each frame (the
    /// previous one has finished by then: execution waits).
    descriptors: Option<DescriptorArena>,
    compiles: usize,
    /// Tells caches apart, so a pending frame is finished with the cache it ran through.
    id: u64,
    /// The fence of the last frame submitted through this cache: waited for before its
    /// transients and descriptor sets are reused or destroyed.
    in_flight: Option<crate::gpu::FenceGuard>,
}

impl Drop for GraphCache {
    fn drop(&mut self) {
        if let Some(fence) = self.in_flight.take()
            && let Err(e) = fence.wait()
        {
            log::error!("waiting for a frame before dropping its graph cache failed: {e}");
        }
    }
}

impl Default for GraphCache {
    fn default() -> Self {
        Self::new(true)
    }
}

impl GraphCache {
    /// A cache; `aliasing` lets transients with disjoint lifetimes share memory.
    pub fn new(aliasing: bool) -> Self {
        Self {
            aliasing,
            timing: false,
            key: None,
            compiled: None,
            alias_plan: AliasPlan::default(),
            transient_images: Vec::new(),
            transient_buffers: Vec::new(),
            blocks: Vec::new(),
            timestamps: None,
            descriptors: None,
            compiles: 0,
            id: {
                static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
                NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
            },
            in_flight: None,
        }
    }

    /// The same cache with per-pass GPU timestamps on or off. Off by default: on lavapipe each
    /// timestamp drains the rasterizer's threads, 2-5% of the showcase's 1080p frame.
    pub fn with_timing(mut self, timing: bool) -> Self {
        self.timing = timing;
        self
    }

    /// Waits for the frame last submitted through this cache, if it is still running (a
    /// caller about to rewrite what that frame reads; recording through the cache waits too).
    pub fn wait_in_flight(&mut self) -> Result<()> {
        if let Some(fence) = self.in_flight.take() {
            fence.wait()?;
        }
        Ok(())
    }

    /// How many times a graph was compiled through this cache.
    pub fn compiles(&self) -> usize {
        self.compiles
    }

    /// The compiled form of the last graph executed.
    pub fn compiled(&self) -> Option<&CompiledGraph> {
        self.compiled.as_ref()
    }

    /// The aliasing plan of the last compile.
    pub fn alias_plan(&self) -> &AliasPlan {
        &self.alias_plan
    }

    fn realize(
        &mut self,
        ctx: &GpuContext,
        graph: &FrameGraph<'_>,
        compiled: &mut CompiledGraph,
    ) -> Result<()> {
        self.transient_images.clear();
        self.transient_buffers.clear();
        self.blocks.clear();
        let count = graph.resources.len();
        self.transient_images.resize_with(count, || None);
        self.transient_buffers.resize_with(count, || None);

        let mut descs = Vec::new();
        for (r, resource) in graph.resources.iter().enumerate() {
            if compiled.lifetimes[r].is_none() {
                continue;
            }
            match &resource.kind {
                ResourceKind::TransientImage(d) => {
                    let (width, height) = compiled.extents[r].expect("transient images have extents");
                    descs.push((r, d.format, width, height, d.mip_levels, d.layers, d.cube));
                }
                ResourceKind::TransientBuffer(d) => {
                    let usage = compiled.buffer_usage[r];
                    self.transient_buffers[r] = Some(Buffer::new(
                        ctx,
                        &resource.name,
                        d.size,
                        usage,
                        BufferMemory::Device,
                    )?);
                }
                _ => {}
            }
        }
        let image_desc =
            |&(r, format, width, height, mip_levels, layers, cube): &(usize, _, u32, u32, u32, u32, bool)| {
                ImageDesc {
                    name: &graph.resources[r].name,
                    width,
                    height,
                    format,
                    usage: compiled.image_usage[r],
                    mip_levels,
                    layers,
                    dimension: if cube {
                        crate::gpu::ImageDimension::Cube
                    } else {
                        crate::gpu::ImageDimension::D2
                    },
                    depth: 1,
                }
            };
        let mut requests = Vec::new();
        let mut type_bits = u32::MAX;
        for d in &descs {
            let requirements = Image::requirements_for(ctx, &image_desc(d))?;
            type_bits &= requirements.memory_type_bits;
            requests.push((
                AliasRequest {
                    resource: d.0,
                    lifetime: compiled.lifetimes[d.0].expect("only live transients get memory"),
                    size: requirements.size,
                    alignment: requirements.alignment,
                },
                requirements,
            ));
        }
        // Aliasing needs one memory type that suits every image; otherwise each gets its own.
        let aliasing = self.aliasing && type_bits != 0;
        let plain: Vec<AliasRequest> = requests.iter().map(|(r, _)| *r).collect();
        let plan = plan_aliasing(&plain, aliasing);
        for (block, &size) in plan.block_sizes.iter().enumerate() {
            let fits: Vec<_> = plan
                .placements
                .iter()
                .filter(|p| p.1 == block)
                .map(|p| {
                    requests
                        .iter()
                        .find(|(r, _)| r.resource == p.0)
                        .expect("planned from requests")
                        .1
                })
                .collect();
            self.blocks.push(MemoryBlock::new(
                ctx,
                &format!("graph transients {block}"),
                size,
                &fits,
            )?);
        }
        for d in &descs {
            let &(_, block, offset) = plan
                .placements
                .iter()
                .find(|p| p.0 == d.0)
                .expect("every request is placed");
            self.transient_images[d.0] = Some(Image::new_in_block(
                ctx,
                &image_desc(d),
                &self.blocks[block],
                offset,
            )?);
        }
        let last_use = compiled.last_use.clone();
        alias::apply(compiled, &plan, &last_use);
        self.alias_plan = plan;
        self.timestamps = if self.timing {
            TimestampQueries::new(ctx, 2 * compiled.passes.len() as u32)?
        } else {
            None
        };
        Ok(())
    }
}

impl FrameGraph<'_> {
    /// A hash of everything the compiled form depends on.
    fn shape_key(&self) -> u64 {
        let mut h = DefaultHasher::new();
        self.output.hash(&mut h);
        for r in &self.resources {
            r.name.hash(&mut h);
            match &r.kind {
                ResourceKind::TransientImage(d) => {
                    0u8.hash(&mut h);
                    match d.size {
                        ImageSize::Absolute(w, hh) => (0u8, w, hh).hash(&mut h),
                        ImageSize::Output => 1u8.hash(&mut h),
                        ImageSize::Relative(s) => (2u8, s.to_bits()).hash(&mut h),
                    }
                    (d.format, d.mip_levels, d.layers, d.cube, d.samples).hash(&mut h);
                }
                ResourceKind::TransientBuffer(d) => (1u8, d.size).hash(&mut h),
                ResourceKind::ImportedImage {
                    image,
                    initial,
                    final_state,
                } => (
                    2u8,
                    image.format(),
                    image.mip_levels(),
                    image.layers(),
                    initial,
                    final_state,
                )
                    .hash(&mut h),
                ResourceKind::ImportedBuffer {
                    initial, final_state, ..
                } => (3u8, initial, final_state).hash(&mut h),
            }
        }
        for p in &self.passes {
            (&p.name, p.queue, p.side_effect).hash(&mut h);
            for a in &p.accesses {
                (
                    a.handle,
                    a.access,
                    a.range,
                    a.writes,
                    a.clear.as_ref().map(clear_bits),
                )
                    .hash(&mut h);
            }
        }
        h.finish()
    }

    /// Compiles the graph (or takes the compiled form from `cache` when the shape is
    /// unchanged), records every pass into one command buffer, submits it and waits.
    pub fn execute(self, ctx: &GpuContext, cache: &mut GraphCache) -> Result<FrameReport> {
        self.submit(ctx, cache)?.wait(cache)
    }

    /// As [`FrameGraph::execute`], without waiting: the frame runs while the caller goes on.
    /// The resources the graph imports must stay alive and unchanged until
    /// [`PendingFrame::wait`] returns. `cache` guards its own: reusing or dropping it waits
    /// for this frame first, so frames meant to overlap each go through a cache of their
    /// own.
    pub fn submit<'c>(self, ctx: &'c GpuContext, cache: &mut GraphCache) -> Result<PendingFrame<'c>> {
        let started = Instant::now();
        let id = cache.id;
        let (report, submission) =
            ctx.submit("frame graph", |rec| self.record_frame(ctx, cache, rec, true))?;
        cache.in_flight = Some(submission.guard());
        Ok(PendingFrame {
            submission,
            report,
            started,
            cache: id,
        })
    }

    /// Records the frame into a command buffer someone else owns and submits — an engine's
    /// (see [`GpuContext::recorder_for`]) — so that lightshow's passes sit inside the
    /// engine's frame, between its own commands, synchronised by its semaphores and fences.
    /// Nothing here waits. The engine must not record through `cache` again until the GPU
    /// has finished this frame (its fence): keep one cache per frame in flight. No GPU
    /// times are taken in this mode.
    pub fn record(
        self,
        ctx: &GpuContext,
        cache: &mut GraphCache,
        rec: &mut Recorder<'_>,
    ) -> Result<FrameReport> {
        let started = Instant::now();
        let mut report = self.record_frame(ctx, cache, rec, false)?;
        report.cpu = started.elapsed();
        Ok(report)
    }

    /// Compiles (or takes the cached form), then records every pass with its barriers and,
    /// when `timed` and the cache keeps timestamps, their GPU timestamps.
    fn record_frame(
        self,
        ctx: &GpuContext,
        cache: &mut GraphCache,
        rec: &mut Recorder<'_>,
        timed: bool,
    ) -> Result<FrameReport> {
        // A frame still running through this cache uses its transients and descriptor sets.
        if let Some(fence) = cache.in_flight.take() {
            fence.wait()?;
        }
        let key = self.shape_key();
        let recompiled = cache.key != Some(key) || cache.compiled.is_none();
        if recompiled {
            cache.key = None;
            let mut compiled = self.compile(&DeviceFormats::query(ctx))?;
            cache.realize(ctx, &self, &mut compiled)?;
            cache.compiled = Some(compiled);
            cache.key = Some(key);
            cache.compiles += 1;
        }
        let FrameGraph {
            resources, passes, ..
        } = self;
        let compiled = cache.compiled.as_ref().expect("compiled above");
        let images: Vec<Option<&Image>> = resources
            .iter()
            .enumerate()
            .map(|(r, res)| match &res.kind {
                ResourceKind::ImportedImage { image, .. } => Some(*image),
                ResourceKind::TransientImage(_) => cache.transient_images[r].as_ref(),
                _ => None,
            })
            .collect();
        let buffers: Vec<Option<&Buffer>> = resources
            .iter()
            .enumerate()
            .map(|(r, res)| match &res.kind {
                ResourceKind::ImportedBuffer { buffer, .. } => Some(*buffer),
                ResourceKind::TransientBuffer(_) => cache.transient_buffers[r].as_ref(),
                _ => None,
            })
            .collect();
        let names: Vec<String> = passes.iter().map(|p| p.name.clone()).collect();
        // What each pass declared on each image: the safe transfer commands check it.
        let accesses: Vec<Vec<(usize, Access, Option<Subresources>)>> = passes
            .iter()
            .map(|p| {
                p.accesses
                    .iter()
                    .map(|a| (a.handle.resource, a.access, a.range))
                    .collect()
            })
            .collect();
        let mut records: Vec<Option<RecordFn<'_>>> = passes.into_iter().map(|p| Some(p.record)).collect();
        let descriptors = match &mut cache.descriptors {
            Some(arena) => {
                arena.reset()?;
                arena
            }
            slot @ None => slot.insert(DescriptorArena::new(ctx)),
        };
        let descriptors = &*descriptors;
        let timestamps = cache.timestamps.as_ref().filter(|_| timed);

        if let Some(pool) = timestamps {
            rec.reset_timestamps(pool, 0, pool.count());
        }
        for (position, plan) in compiled.passes.iter().enumerate() {
            rec.begin_label(&names[plan.pass]);
            if let Some(pool) = timestamps {
                rec.write_timestamp(pool, 2 * position as u32, false);
            }
            record_barriers(rec, &plan.barriers, &images, &buffers);
            let rendering = !plan.attachments.is_empty();
            if rendering {
                let attachment = |a: &super::compile::AttachmentPlan| Attachment {
                    image: images[a.resource].expect("attachments are images"),
                    level: a.level,
                    layer: a.layer,
                    load: a.load,
                    store: a.store,
                    stencil_load: a.stencil_load,
                    stencil_store: a.stencil_store,
                    read_only: a.read_only,
                };
                let colour: Vec<_> = plan
                    .attachments
                    .iter()
                    .filter(|a| !a.depth)
                    .map(attachment)
                    .collect();
                let depth = plan.attachments.iter().find(|a| a.depth).map(attachment);
                // SAFETY: the plan's barriers, recorded just before, put every attachment in
                // its attachment layout.
                unsafe { rec.begin_rendering_with(&colour, depth) };
            }
            if let Some(record) = records[plan.pass].take() {
                let mut pass = PassContext {
                    rec: &mut *rec,
                    name: &names[plan.pass],
                    accesses: &accesses[plan.pass],
                    images: &images,
                    buffers: &buffers,
                    descriptors,
                };
                if let Err(e) = record(&mut pass) {
                    // Leave the command buffer outside any rendering and label.
                    if rendering {
                        rec.end_rendering();
                    }
                    rec.end_label();
                    return Err(e);
                }
            }
            if rendering {
                rec.end_rendering();
            }
            if let Some(pool) = timestamps {
                rec.write_timestamp(pool, 2 * position as u32 + 1, true);
            }
            rec.end_label();
        }
        record_barriers(rec, &compiled.final_barriers, &images, &buffers);
        Ok(FrameReport {
            passes: compiled
                .passes
                .iter()
                .map(|plan| PassTiming {
                    name: names[plan.pass].clone(),
                    gpu: None,
                })
                .collect(),
            culled: compiled.culled.iter().map(|&p| names[p].clone()).collect(),
            recompiled,
            barriers: compiled.barrier_count(),
            transient_bytes_requested: cache.alias_plan.requested,
            transient_bytes_allocated: cache.alias_plan.allocated(),
            cpu: Duration::ZERO,
        })
    }
}

/// A frame graph submitted and still running (see [`FrameGraph::submit`]). Dropping it waits
/// for the GPU.
#[must_use = "wait for the frame to read its report; dropping it waits without one"]
pub struct PendingFrame<'c> {
    submission: crate::gpu::Submission<'c>,
    report: FrameReport,
    started: Instant,
    cache: u64,
}

impl PendingFrame<'_> {
    /// Waits for the frame and reports it, with the GPU times from `cache` (the cache it was
    /// submitted through).
    pub fn wait(self, cache: &GraphCache) -> Result<FrameReport> {
        if cache.id != self.cache {
            return Err(crate::Error::WrongGraphCache);
        }
        self.submission.wait()?;
        let mut report = self.report;
        if let Some(pool) = &cache.timestamps {
            let ns = pool.read_ns(2 * report.passes.len() as u32)?;
            for (pass, t) in report.passes.iter_mut().zip(ns.chunks(2)) {
                pass.gpu = Some(Duration::from_nanos((t[1] - t[0]).max(0.0) as u64));
            }
        }
        report.cpu = self.started.elapsed();
        Ok(report)
    }
}

fn record_barriers(
    rec: &mut Recorder<'_>,
    barriers: &[PlannedBarrier],
    images: &[Option<&Image>],
    buffers: &[Option<&Buffer>],
) {
    let image_barriers: Vec<(&Image, ImageBarrier)> = barriers
        .iter()
        .filter_map(|b| {
            let range = b.range?;
            Some((
                images[b.resource]?,
                ImageBarrier {
                    src: b.src,
                    dst: b.dst,
                    range,
                },
            ))
        })
        .collect();
    let buffer_barriers: Vec<(&Buffer, BufferBarrier)> = barriers
        .iter()
        .filter(|b| b.range.is_none())
        .filter_map(|b| {
            Some((
                buffers[b.resource]?,
                BufferBarrier {
                    src: b.src,
                    dst: b.dst,
                },
            ))
        })
        .collect();
    // SAFETY: each barrier's source is the state the compiled plan tracked for that
    // subresource since its import (or its undefined start as a transient).
    unsafe { rec.barriers(&image_barriers, &buffer_barriers) };
}
