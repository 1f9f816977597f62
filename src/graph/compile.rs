//! Compiling a graph: validate, cull, order, then derive barriers, load/store ops, lifetimes
//! and usage. Pure CPU work: no device calls, so it is unit-tested without a GPU.

use std::collections::BTreeSet;

use rustc_hash::{FxHashMap, FxHashSet};

use super::barriers::SubresourceTracker;
use super::error::GraphError;
use super::{AccessDecl, FrameGraph, Handle, ImageSize, ResourceKind};
use crate::gpu::{
    Access, BufferUsage, ClearValue, Format, FormatFeatures, GpuContext, ImageUsage, LoadOp, StoreOp,
    Subresources, SyncState,
};

/// Every (version, reading pass) pair, sorted by version: one allocation instead of a list
/// per version.
#[derive(Default)]
pub(crate) struct Readers(Vec<(Handle, usize)>);

impl Readers {
    /// The passes that read `version`, in pass order.
    fn of(&self, version: Handle) -> impl Iterator<Item = usize> + '_ {
        let start = self.0.partition_point(|&(h, _)| h < version);
        self.0[start..]
            .iter()
            .take_while(move |&&(h, _)| h == version)
            .map(|&(_, p)| p)
    }
}

/// The format support compile checks accesses against.
#[derive(Debug, Clone, Default)]
pub struct DeviceFormats {
    /// Indexed by the format's place in [`Format::ALL`] (a lookup per access: no hashing).
    features: [FormatFeatures; Format::ALL.len()],
}

impl DeviceFormats {
    /// What `ctx`'s device supports, for every [`Format`].
    pub fn query(ctx: &GpuContext) -> Self {
        Self::from_table(Format::ALL.into_iter().map(|f| (f, ctx.format_features(f))))
    }

    /// A given table (formats not listed support nothing).
    pub fn from_table(table: impl IntoIterator<Item = (Format, FormatFeatures)>) -> Self {
        let mut features = [FormatFeatures::default(); Format::ALL.len()];
        for (format, f) in table {
            features[format.index()] = f;
        }
        Self { features }
    }

    pub(crate) fn get(&self, format: Format) -> FormatFeatures {
        self.features[format.index()]
    }
}

/// A barrier the graph records, on one resource.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlannedBarrier {
    /// Index of the resource.
    pub resource: usize,
    /// State before.
    pub src: SyncState,
    /// State after.
    pub dst: SyncState,
    /// Subresources for images; `None` for buffers.
    pub range: Option<Subresources>,
}

/// One attachment of a rendering pass, with the ops the graph inferred.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttachmentPlan {
    /// Index of the resource.
    pub resource: usize,
    /// Mip level rendered to.
    pub level: u32,
    /// Array layer (cube face) rendered to.
    pub layer: u32,
    /// Load op (of the depth aspect for a depth-stencil attachment).
    pub load: LoadOp,
    /// Store op (likewise).
    pub store: StoreOp,
    /// Load op of the stencil aspect (depth-stencil attachments).
    pub stencil_load: LoadOp,
    /// Store op of the stencil aspect.
    pub stencil_store: StoreOp,
    /// Depth-stencil (true) or colour.
    pub depth: bool,
    /// Depth-stencil tested but not written.
    pub read_only: bool,
}

/// A pass that survived culling, in execution order.
#[derive(Debug, Clone, PartialEq)]
pub struct PassPlan {
    /// Index of the pass in declaration order.
    pub pass: usize,
    /// Barriers recorded before it (one `vkCmdPipelineBarrier2`).
    pub barriers: Vec<PlannedBarrier>,
    /// Its attachments (colour first, then depth); empty for passes that do not render.
    pub attachments: Vec<AttachmentPlan>,
}

/// A graph's compiled form. It refers to passes and resources by index, so it can be cached
/// and reused by any graph of the same shape.
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledGraph {
    /// The passes to run, in order.
    pub passes: Vec<PassPlan>,
    /// Passes culled because nothing used what they produce (declaration indices).
    pub culled: Vec<usize>,
    /// Barriers after the last pass, moving imported resources to their final states.
    pub final_barriers: Vec<PlannedBarrier>,
    /// For each resource, the first and last position in `passes` that uses it.
    pub lifetimes: Vec<Option<(usize, usize)>>,
    /// Image usage inferred from the accesses, per resource.
    pub image_usage: Vec<ImageUsage>,
    /// Buffer usage inferred from the accesses, per resource.
    pub buffer_usage: Vec<BufferUsage>,
    /// Size of each transient image, resolved against the output size.
    pub extents: Vec<Option<(u32, u32)>>,
    /// For each resource, the stages and writes of its last uses in the frame (what a later
    /// occupant of its memory must wait for).
    pub last_use: Vec<SyncState>,
}

impl CompiledGraph {
    /// Number of barriers in the whole frame.
    pub fn barrier_count(&self) -> usize {
        self.passes.iter().map(|p| p.barriers.len()).sum::<usize>() + self.final_barriers.len()
    }
}

use super::validate::shape;

impl FrameGraph<'_> {
    pub(crate) fn range_of(&self, decl: &AccessDecl) -> Subresources {
        decl.range.unwrap_or_else(|| {
            let (levels, layers) = shape(&self.resources[decl.handle.resource].kind);
            Subresources::all(levels, layers)
        })
    }

    /// Whether a write discards every earlier content of its resource: a clear of every
    /// aspect, over every level and layer. A clear of one layer keeps the others, and a
    /// depth-only clear keeps the stencil.
    pub(crate) fn discards(&self, decl: &AccessDecl) -> bool {
        let (levels, layers) = shape(&self.resources[decl.handle.resource].kind);
        decl.clear.is_some_and(ClearValue::discards_all)
            && self.range_of(decl) == Subresources::all(levels, layers)
    }

    /// Validates, culls, orders and plans the graph against `formats`.
    pub fn compile(&self, formats: &DeviceFormats) -> Result<CompiledGraph, GraphError> {
        let writers = self.validate(formats)?;
        // Sized up front: every access is a read or a write, and makes an edge or two.
        let accesses: usize = self.passes.iter().map(|p| p.accesses.len()).sum();
        let mut readers = Readers(Vec::with_capacity(accesses));
        for (p, pass) in self.passes.iter().enumerate() {
            for decl in pass.accesses.iter().filter(|d| d.writes.is_none()) {
                readers.0.push((decl.handle, p));
            }
        }

        // By handle, each handle's readers in pass order (a stable sort).
        readers.0.sort_by_key(|&(h, _)| h);

        // Data edges (the consumer needs the producer's output) decide culling; ordering
        // edges (write-after-write, write-after-read) only constrain the order.
        let mut data_edges: Vec<(usize, usize)> = Vec::with_capacity(accesses);
        let mut order_edges: Vec<(usize, usize)> = Vec::with_capacity(accesses);
        for (p, pass) in self.passes.iter().enumerate() {
            for decl in &pass.accesses {
                let producer = writers.get(&decl.handle).map(|&(w, _)| w);
                match decl.writes {
                    None => {
                        if let Some(w) = producer {
                            data_edges.push((w, p));
                        }
                    }
                    Some(_) => {
                        if let Some(w) = producer {
                            if !self.discards(decl) {
                                data_edges.push((w, p));
                            }
                            order_edges.push((w, p));
                        }
                        for r in readers.of(decl.handle) {
                            order_edges.push((r, p));
                        }
                    }
                }
            }
        }
        data_edges.retain(|&(a, b)| a != b);
        order_edges.retain(|&(a, b)| a != b);
        // Sorted and unique, as the sets they replace were (the order's ties depend on it).
        data_edges.sort_unstable();
        data_edges.dedup();

        let live = self.live_passes(&data_edges);
        let mut edges = data_edges;
        edges.extend(order_edges);
        edges.sort_unstable();
        edges.dedup();
        let order = self.order(&live, edges)?;
        let culled = (0..self.passes.len()).filter(|p| !live[*p]).collect();

        let lifetimes = self.lifetimes(&order);
        let (image_usage, buffer_usage) = self.usage(&live);
        let extents = self.extents();
        let (passes, final_barriers, last_use) = self.plan_passes(&order, &live, &writers, &readers);
        Ok(CompiledGraph {
            passes,
            culled,
            final_barriers,
            lifetimes,
            image_usage,
            buffer_usage,
            extents,
            last_use,
        })
    }

    /// Passes reachable backwards over data edges from the roots: side-effect passes and
    /// passes that write imported resources.
    fn live_passes(&self, data_edges: &[(usize, usize)]) -> Vec<bool> {
        let producers = Adjacency::new(self.passes.len(), data_edges.iter().map(|&(from, to)| (to, from)));
        let mut live = vec![false; self.passes.len()];
        let mut stack: Vec<usize> = (0..self.passes.len())
            .filter(|&p| {
                let pass = &self.passes[p];
                pass.side_effect
                    || pass
                        .accesses
                        .iter()
                        .any(|d| d.writes.is_some() && self.resources[d.handle.resource].kind.is_imported())
            })
            .collect();
        while let Some(p) = stack.pop() {
            if std::mem::replace(&mut live[p], true) {
                continue;
            }
            stack.extend(producers.of(p).iter().copied().filter(|&f| !live[f]));
        }
        live
    }

    /// A topological order of the live passes (Kahn's algorithm); ties go to declaration
    /// order.
    fn order(&self, live: &[bool], edges: Vec<(usize, usize)>) -> Result<Vec<usize>, GraphError> {
        let n = self.passes.len();
        let live_edges = || edges.iter().copied().filter(|&(a, b)| live[a] && live[b]);
        let successors = Adjacency::new(n, live_edges());
        let predecessors = Adjacency::new(n, live_edges().map(|(a, b)| (b, a)));
        let mut indegree = vec![0usize; n];
        for (_, b) in live_edges() {
            indegree[b] += 1;
        }
        let mut ready: BTreeSet<usize> = (0..n).filter(|&p| live[p] && indegree[p] == 0).collect();
        let mut order = Vec::new();
        while let Some(p) = ready.pop_first() {
            order.push(p);
            for &b in successors.of(p) {
                indegree[b] -= 1;
                if indegree[b] == 0 {
                    ready.insert(b);
                }
            }
        }
        if order.len() == live.iter().filter(|&&l| l).count() {
            return Ok(order);
        }
        // Walk predecessors among the unplaced passes until one repeats: that is a cycle.
        let start = (0..n)
            .find(|&p| live[p] && indegree[p] > 0)
            .expect("some pass was not placed");
        let mut path = vec![start];
        loop {
            let current = *path.last().unwrap();
            let previous = *predecessors
                .of(current)
                .iter()
                .find(|&&a| indegree[a] > 0)
                .expect("an unplaced pass has an unplaced predecessor");
            if let Some(start) = path.iter().position(|&p| p == previous) {
                let mut cycle: Vec<String> = path[start..]
                    .iter()
                    .rev()
                    .map(|&p| self.passes[p].name.clone())
                    .collect();
                cycle.push(cycle[0].clone());
                return Err(GraphError::Cycle { passes: cycle });
            }
            path.push(previous);
        }
    }

    fn lifetimes(&self, order: &[usize]) -> Vec<Option<(usize, usize)>> {
        let mut lifetimes = vec![None; self.resources.len()];
        for (position, &p) in order.iter().enumerate() {
            for decl in &self.passes[p].accesses {
                let span: &mut Option<(usize, usize)> = &mut lifetimes[decl.handle.resource];
                *span = Some(span.map_or((position, position), |(first, _)| (first, position)));
            }
        }
        lifetimes
    }

    /// The passes marked live, in declaration order.
    fn live<'s>(&'s self, live: &'s [bool]) -> impl Iterator<Item = &'s super::PassNode<'s>> + 's {
        self.passes
            .iter()
            .zip(live)
            .filter(|(_, l)| **l)
            .map(|(pass, _)| pass)
    }

    fn usage(&self, live: &[bool]) -> (Vec<ImageUsage>, Vec<BufferUsage>) {
        let mut images = vec![ImageUsage::empty(); self.resources.len()];
        let mut buffers = vec![BufferUsage::empty(); self.resources.len()];
        for pass in self.live(live) {
            for decl in &pass.accesses {
                let r = decl.handle.resource;
                images[r] |= match decl.access {
                    Access::SampledRead(_) => ImageUsage::SAMPLED,
                    Access::StorageRead(_) | Access::StorageWrite(_) => ImageUsage::STORAGE,
                    Access::ColourAttachment => ImageUsage::COLOUR_ATTACHMENT,
                    Access::DepthStencilRead | Access::DepthStencilWrite => {
                        ImageUsage::DEPTH_STENCIL_ATTACHMENT
                    }
                    Access::TransferSrc => ImageUsage::TRANSFER_SRC,
                    Access::TransferDst => ImageUsage::TRANSFER_DST,
                    _ => ImageUsage::empty(),
                };
                buffers[r] |= match decl.access {
                    Access::StorageRead(_) | Access::StorageWrite(_) => BufferUsage::STORAGE,
                    Access::TransferSrc => BufferUsage::TRANSFER_SRC,
                    Access::TransferDst => BufferUsage::TRANSFER_DST,
                    Access::VertexBuffer => BufferUsage::VERTEX,
                    Access::IndexBuffer => BufferUsage::INDEX,
                    Access::UniformBuffer(_) => BufferUsage::UNIFORM,
                    Access::IndirectBuffer => BufferUsage::INDIRECT,
                    _ => BufferUsage::empty(),
                };
            }
        }
        (images, buffers)
    }

    pub(crate) fn extents(&self) -> Vec<Option<(u32, u32)>> {
        let (w, h) = self.output;
        self.resources
            .iter()
            .map(|r| match &r.kind {
                ResourceKind::TransientImage(desc) => Some(match desc.size {
                    ImageSize::Absolute(w, h) => (w, h),
                    ImageSize::Output => (w, h),
                    ImageSize::Relative(scale) => (
                        ((w as f32 * scale) as u32).max(1),
                        ((h as f32 * scale) as u32).max(1),
                    ),
                }),
                _ => None,
            })
            .collect()
    }

    fn initial_state(&self, resource: usize) -> SyncState {
        match &self.resources[resource].kind {
            ResourceKind::ImportedImage { initial, .. } | ResourceKind::ImportedBuffer { initial, .. } => {
                *initial
            }
            _ => SyncState::UNDEFINED,
        }
    }

    fn plan_passes(
        &self,
        order: &[usize],
        live: &[bool],
        writers: &FxHashMap<Handle, (usize, usize)>,
        readers: &Readers,
    ) -> (Vec<PassPlan>, Vec<PlannedBarrier>, Vec<SyncState>) {
        let mut trackers: Vec<SubresourceTracker> = self
            .resources
            .iter()
            .enumerate()
            .map(|(r, resource)| {
                let (levels, layers) = shape(&resource.kind);
                let initial = self.initial_state(r);
                let initial = if resource.kind.is_image() {
                    initial
                } else {
                    initial.without_layout()
                };
                SubresourceTracker::new(levels, layers, initial)
            })
            .collect();
        // Versions that a live pass modifies (writes without discarding) need their contents.
        let mut modified: FxHashSet<Handle> =
            FxHashSet::with_capacity_and_hasher(self.resources.len(), Default::default());
        for pass in self.live(live) {
            modified.extend(
                pass.accesses
                    .iter()
                    .filter(|d| d.writes.is_some() && !self.discards(d))
                    .map(|d| d.handle),
            );
        }
        let needed_later = |version: Handle| {
            self.resources[version.resource].kind.is_imported()
                || readers.of(version).any(|r| live[r])
                || modified.contains(&version)
        };
        let mut plans = Vec::with_capacity(order.len());
        for &p in order {
            let pass = &self.passes[p];
            // Sized up front: growing these per pass was a fifth of compile time.
            let mut barriers = Vec::with_capacity(pass.accesses.len());
            let mut attachments =
                Vec::with_capacity(pass.accesses.iter().filter(|d| d.access.is_attachment()).count());
            for decl in &pass.accesses {
                let r = decl.handle.resource;
                let is_image = self.resources[r].kind.is_image();
                let range = self.range_of(decl);
                let state = if is_image {
                    decl.access.state()
                } else {
                    decl.access.state().without_layout()
                };
                trackers[r].access_each(range, state, decl.writes.is_some(), |sub, src, dst| {
                    barriers.push(PlannedBarrier {
                        resource: r,
                        src,
                        dst,
                        range: is_image.then_some(sub),
                    });
                });
                if decl.access.is_attachment() {
                    let previous_defined = writers.get(&decl.handle).is_some_and(|&(w, _)| live[w])
                        || (decl.handle.version == 0
                            && self.resources[r].kind.is_imported()
                            && !self.initial_state(r).is_undefined());
                    // Each aspect: cleared, or loaded when earlier contents exist.
                    let aspect_load = |cleared: bool| match decl.clear {
                        Some(value) if cleared => LoadOp::Clear(value),
                        _ if previous_defined => LoadOp::Load,
                        _ => LoadOp::DontCare,
                    };
                    let colour = decl.access == Access::ColourAttachment;
                    let load = aspect_load(colour || decl.clear.is_some_and(ClearValue::clears_depth));
                    let stencil_load = aspect_load(decl.clear.is_some_and(ClearValue::clears_stencil));
                    let result = Handle {
                        resource: r,
                        version: decl.writes.unwrap_or(decl.handle.version),
                    };
                    let store = if needed_later(result) {
                        StoreOp::Store
                    } else {
                        StoreOp::DontCare
                    };
                    attachments.push(AttachmentPlan {
                        resource: r,
                        level: range.base_level,
                        layer: range.base_layer,
                        load,
                        store,
                        stencil_load,
                        stencil_store: store,
                        depth: !colour,
                        read_only: decl.access == Access::DepthStencilRead,
                    });
                }
            }
            attachments.sort_by_key(|a| a.depth);
            plans.push(PassPlan {
                pass: p,
                barriers,
                attachments,
            });
        }
        let last_use = trackers.iter().map(SubresourceTracker::pending).collect();
        let mut final_barriers = Vec::new();
        for (r, resource) in self.resources.iter().enumerate() {
            let final_state = match &resource.kind {
                ResourceKind::ImportedImage {
                    final_state: Some(s), ..
                }
                | ResourceKind::ImportedBuffer {
                    final_state: Some(s), ..
                } => *s,
                _ => continue,
            };
            let (levels, layers) = shape(&resource.kind);
            let is_image = resource.kind.is_image();
            let final_state = if is_image {
                final_state
            } else {
                final_state.without_layout()
            };
            trackers[r].access_each(
                Subresources::all(levels, layers),
                final_state,
                final_state.writes(),
                |sub, src, dst| {
                    final_barriers.push(PlannedBarrier {
                        resource: r,
                        src,
                        dst,
                        range: is_image.then_some(sub),
                    });
                },
            );
        }
        (plans, final_barriers, last_use)
    }
}

/// Clear values are compared by bits so a graph's shape can be hashed.
pub(crate) fn clear_bits(value: &ClearValue) -> [u32; 5] {
    match value {
        ClearValue::Colour(c) => [0, c[0].to_bits(), c[1].to_bits(), c[2].to_bits(), c[3].to_bits()],
        ClearValue::DepthStencil(d, s) => [1, d.to_bits(), *s, 0, 0],
        ClearValue::Depth(d) => [2, d.to_bits(), 0, 0, 0],
        ClearValue::Stencil(s) => [3, *s, 0, 0, 0],
    }
}

/// Adjacency lists of `n` nodes in three allocations (compressed rows): [`of`](Self::of)
/// `(i)` lists the second members of the edges whose first member is `i`, in edge order.
/// A `Vec` per node was a third of a compile's allocations.
struct Adjacency {
    offsets: Vec<usize>,
    targets: Vec<usize>,
}

impl Adjacency {
    fn new(n: usize, edges: impl Iterator<Item = (usize, usize)> + Clone) -> Self {
        let mut offsets = vec![0; n + 1];
        for (from, _) in edges.clone() {
            offsets[from + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut next = offsets.clone();
        let mut targets = vec![0; offsets[n]];
        for (from, to) in edges {
            targets[next[from]] = to;
            next[from] += 1;
        }
        Self { offsets, targets }
    }

    fn of(&self, node: usize) -> &[usize] {
        &self.targets[self.offsets[node]..self.offsets[node + 1]]
    }
}
