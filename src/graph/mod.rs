//! The frame graph: passes declare what they read and write, and the graph decides the rest:
//! which passes run (culling), in what order, the barriers and image layouts between them,
//! attachment load and store ops, and the memory of transient resources (aliased where their
//! lifetimes don't overlap). It knows resources and passes, not scenes.
//!
//! Nodes are typed ([`ImageNode`], [`BufferNode`]) and versioned, as in the Frostbite
//! FrameGraph: a pass's [`PassBuilder::write`] moves the node to a new version of the
//! resource, and later readers name that version, which is how the graph learns the data
//! flow. A pass is declared and recorded in one chain ([`FrameGraph::pass`] …
//! [`PassBuilder::record`]), so none exists without its commands. Accesses may name a [`Subresources`] range, so a mip-chain pass can
//! read level i−1 and write level i of one image.
//!
//! # Adding a pass to a frame
//!
//! ```
//! use lightshow::gpu::{Access, ClearValue, ContextOptions, Format, GpuContext, Readback, ShaderStage, SyncState};
//! use lightshow::graph::{FrameGraph, GraphCache, ImageSize, QueueType, TransientImageDesc};
//!
//! # fn main() -> lightshow::Result<()> {
//! let ctx = GpuContext::new(&ContextOptions::default())?;
//! let readback = Readback::new(&ctx, 64, 64)?;
//! let mut cache = GraphCache::default();
//!
//! let mut graph = FrameGraph::new(64, 64);
//! let mut colour = graph.create_image("colour", TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm));
//! let mut target = graph.import_buffer("readback", readback.buffer(), SyncState::UNDEFINED, Some(Access::HostRead.state()));
//!
//! // A pass that clears `colour`: the graph begins rendering with a CLEAR load op.
//! graph
//!     .pass("clear", QueueType::Graphics)
//!     .clear(&mut colour, Access::ColourAttachment, ClearValue::Colour([0.2, 0.4, 0.6, 1.0]))
//!     .record(|_| Ok(()));
//!
//! // A pass that copies it into the readback buffer: the graph puts the layout transition
//! // and the barrier to the host in between.
//! graph
//!     .pass("copy out", QueueType::Transfer)
//!     .read(colour, Access::TransferSrc)
//!     .write(&mut target, Access::TransferDst)
//!     .record(move |pass| {
//!         let buffer = pass.buffer(target);
//!         pass.copy_image_to_buffer(colour, buffer);
//!         Ok(())
//!     });
//!
//! let report = graph.execute(&ctx, &mut cache)?;
//! assert_eq!(readback.rgba8().get_pixel(0, 0).0, [51, 102, 153, 255]);
//! assert_eq!(report.passes.len(), 2);
//! # Ok(())
//! # }
//! ```

mod alias;
mod barriers;
mod bind;
mod compile;
mod dot;
mod error;
mod execute;
mod set_read;
mod validate;

use std::fmt;

pub use alias::{AliasPlan, plan_aliasing};
pub use bind::{Bind, BoundSet};
pub use compile::{CompiledGraph, DeviceFormats, PassPlan, PlannedBarrier};
pub use error::GraphError;
pub use execute::{FrameReport, GraphCache, PassContext, PassTiming, PendingFrame};
pub use set_read::SetRead;

use crate::error::Result;
use crate::gpu::{Access, Buffer, ClearValue, Format, Image, Subresources, SyncState};

/// A version of a resource: what a pass reads, or what a write produced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Handle {
    pub(crate) resource: usize,
    pub(crate) version: u32,
}

impl Handle {
    /// Index of the resource in the graph.
    pub fn resource(self) -> usize {
        self.resource
    }

    /// Version (0: the contents before any pass; each write adds one).
    pub fn version(self) -> u32 {
        self.version
    }
}

/// A version of an image in a graph. Only image accesses and [`PassContext::image`] take it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ImageNode(Handle);

/// A version of a buffer in a graph. Only [`PassContext::buffer`] and buffer accesses take it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BufferNode(Handle);

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::ImageNode {}
    impl Sealed for super::BufferNode {}
}

/// An [`ImageNode`] or a [`BufferNode`]: what passes read and write.
pub trait Node: Copy + sealed::Sealed {
    /// The resource and version.
    fn handle(self) -> Handle;
    #[doc(hidden)]
    fn at_version(self, version: u32) -> Self;
}

impl Node for ImageNode {
    fn handle(self) -> Handle {
        self.0
    }
    fn at_version(self, version: u32) -> Self {
        Self(Handle { version, ..self.0 })
    }
}

impl Node for BufferNode {
    fn handle(self) -> Handle {
        self.0
    }
    fn at_version(self, version: u32) -> Self {
        Self(Handle { version, ..self.0 })
    }
}

/// A pass in the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PassId(pub(crate) usize);

impl PassId {
    /// Index of the pass in declaration order.
    pub fn index(self) -> usize {
        self.0
    }
}

/// Which kind of queue a pass needs. lightshow submits everything to the graphics queue
/// (which also does compute and transfer); the type constrains which accesses a pass may
/// declare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum QueueType {
    /// Draws (attachments allowed), plus anything compute and transfer may do.
    Graphics,
    /// Dispatches and transfers; no attachments, vertex or index input.
    Compute,
    /// Copies and blits only.
    Transfer,
}

/// The size of a transient image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ImageSize {
    /// Exactly this many texels.
    Absolute(u32, u32),
    /// The graph's output size.
    Output,
    /// The output size scaled (e.g. 0.5 for half resolution), rounded down, at least 1.
    Relative(f32),
}

/// Describes a transient image. Usage flags are inferred from the declared accesses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransientImageDesc {
    /// Size.
    pub size: ImageSize,
    /// Format.
    pub format: Format,
    /// Mip levels.
    pub mip_levels: u32,
    /// Array layers.
    pub layers: u32,
    /// Whether the image is a cube map (6 layers, square): sampled as one, rendered into a
    /// face at a time.
    pub cube: bool,
    /// Samples per texel (only 1 is supported so far).
    pub samples: u32,
}

impl TransientImageDesc {
    /// One level, one layer, one sample.
    pub fn new(size: ImageSize, format: Format) -> Self {
        Self {
            size,
            format,
            mip_levels: 1,
            layers: 1,
            cube: false,
            samples: 1,
        }
    }

    /// The same as an array of `layers` layers.
    pub fn with_layers(self, layers: u32) -> Self {
        Self { layers, ..self }
    }

    /// The same as a cube map: 6 layers, +X, −X, +Y, −Y, +Z, −Z (the size must be square).
    pub fn cube(self) -> Self {
        Self {
            layers: 6,
            cube: true,
            ..self
        }
    }

    /// The same with `levels` mip levels.
    pub fn with_mips(self, levels: u32) -> Self {
        Self {
            mip_levels: levels,
            ..self
        }
    }
}

/// Describes a transient buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TransientBufferDesc {
    /// Bytes.
    pub size: u64,
}

pub(crate) enum ResourceKind<'a> {
    TransientImage(TransientImageDesc),
    TransientBuffer(TransientBufferDesc),
    ImportedImage {
        image: &'a Image,
        initial: SyncState,
        final_state: Option<SyncState>,
    },
    ImportedBuffer {
        buffer: &'a Buffer,
        initial: SyncState,
        final_state: Option<SyncState>,
    },
}

impl ResourceKind<'_> {
    pub(crate) fn is_image(&self) -> bool {
        matches!(self, Self::TransientImage(_) | Self::ImportedImage { .. })
    }

    pub(crate) fn is_imported(&self) -> bool {
        matches!(self, Self::ImportedImage { .. } | Self::ImportedBuffer { .. })
    }
}

pub(crate) struct ResourceNode<'a> {
    pub(crate) name: String,
    pub(crate) kind: ResourceKind<'a>,
    /// The newest version (number of writes declared so far).
    pub(crate) latest: u32,
}

/// One declared access.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AccessDecl {
    /// The version read, or the version a write starts from.
    pub(crate) handle: Handle,
    pub(crate) access: Access,
    /// `None`: every subresource.
    pub(crate) range: Option<Subresources>,
    /// For writes: the version produced.
    pub(crate) writes: Option<u32>,
    /// For writes: earlier contents are discarded and cleared to this.
    pub(crate) clear: Option<ClearValue>,
}

/// What a pass's record closure gets: the recorder and the physical resources.
pub type RecordFn<'a> = Box<dyn FnOnce(&mut PassContext<'_, '_>) -> Result<()> + 'a>;

pub(crate) struct PassNode<'a> {
    pub(crate) name: String,
    pub(crate) queue: QueueType,
    pub(crate) accesses: Vec<AccessDecl>,
    pub(crate) side_effect: bool,
    pub(crate) record: RecordFn<'a>,
}

/// A frame's passes and resources, declared for one execution. Build it, then
/// [`execute`](Self::execute) it with a [`GraphCache`] that keeps the compiled result and the
/// transient resources from frame to frame while the graph's shape stays the same.
pub struct FrameGraph<'a> {
    pub(crate) output: (u32, u32),
    pub(crate) resources: Vec<ResourceNode<'a>>,
    pub(crate) passes: Vec<PassNode<'a>>,
}

impl fmt::Debug for FrameGraph<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FrameGraph")
            .field("output", &self.output)
            .field(
                "resources",
                &self.resources.iter().map(|r| &r.name).collect::<Vec<_>>(),
            )
            .field("passes", &self.passes.iter().map(|p| &p.name).collect::<Vec<_>>())
            .finish()
    }
}

impl<'a> FrameGraph<'a> {
    /// An empty graph whose output (for [`ImageSize::Output`] and `Relative`) is
    /// `width`×`height`.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            output: (width, height),
            resources: Vec::new(),
            passes: Vec::new(),
        }
    }

    fn add_resource(&mut self, name: &str, kind: ResourceKind<'a>) -> Handle {
        self.resources.push(ResourceNode {
            name: name.to_string(),
            kind,
            latest: 0,
        });
        Handle {
            resource: self.resources.len() - 1,
            version: 0,
        }
    }

    /// Declares a transient image: it exists from its first to its last use in this frame.
    pub fn create_image(&mut self, name: &str, desc: TransientImageDesc) -> ImageNode {
        ImageNode(self.add_resource(name, ResourceKind::TransientImage(desc)))
    }

    /// Declares a transient buffer.
    pub fn create_buffer(&mut self, name: &str, desc: TransientBufferDesc) -> BufferNode {
        BufferNode(self.add_resource(name, ResourceKind::TransientBuffer(desc)))
    }

    /// Brings in an image that lives outside the graph, in state `initial`; after the frame
    /// it is left in `final_state` (or in its last use's state when `None`). Writing it makes
    /// the writing passes outputs of the frame.
    pub fn import_image(
        &mut self,
        name: &str,
        image: &'a Image,
        initial: SyncState,
        final_state: Option<SyncState>,
    ) -> ImageNode {
        ImageNode(self.add_resource(
            name,
            ResourceKind::ImportedImage {
                image,
                initial,
                final_state,
            },
        ))
    }

    /// Brings in a buffer that lives outside the graph (see [`import_image`](Self::import_image)).
    pub fn import_buffer(
        &mut self,
        name: &str,
        buffer: &'a Buffer,
        initial: SyncState,
        final_state: Option<SyncState>,
    ) -> BufferNode {
        BufferNode(self.add_resource(
            name,
            ResourceKind::ImportedBuffer {
                buffer,
                initial,
                final_state,
            },
        ))
    }

    /// Starts declaring a pass: name what it reads and writes, then
    /// [`record`](PassBuilder::record) it. Passes run in an order the graph derives from
    /// their accesses; among independent passes, declaration order.
    pub fn pass<'g>(&'g mut self, name: &str, queue: QueueType) -> PassBuilder<'g, 'a> {
        PassBuilder {
            graph: self,
            name: name.to_string(),
            queue,
            accesses: Vec::new(),
            side_effect: false,
        }
    }

    /// Name of a resource.
    pub fn resource_name(&self, node: impl Node) -> &str {
        &self.resources[node.handle().resource].name
    }

    /// Name of a pass.
    pub fn pass_name(&self, pass: PassId) -> &str {
        &self.passes[pass.0].name
    }
}

/// A pass being declared. Each access names a resource version; a write moves the caller's
/// node to the version it produces. Nothing is added to the graph until
/// [`record`](Self::record), so no pass exists without its commands.
#[must_use = "a pass is added to the graph only by `record`"]
pub struct PassBuilder<'g, 'a> {
    graph: &'g mut FrameGraph<'a>,
    name: String,
    queue: QueueType,
    accesses: Vec<AccessDecl>,
    side_effect: bool,
}

impl<'a> PassBuilder<'_, 'a> {
    fn declare(mut self, handle: Handle, access: Access, range: Option<Subresources>) -> Self {
        self.accesses.push(AccessDecl {
            handle,
            access,
            range,
            writes: None,
            clear: None,
        });
        self
    }

    fn declare_write<N: Node>(
        mut self,
        node: &mut N,
        access: Access,
        range: Option<Subresources>,
        clear: Option<ClearValue>,
    ) -> Self {
        let handle = node.handle();
        let resource = &mut self.graph.resources[handle.resource];
        resource.latest += 1;
        let produced = resource.latest;
        self.accesses.push(AccessDecl {
            handle,
            access,
            range,
            writes: Some(produced),
            clear,
        });
        *node = node.at_version(produced);
        self
    }

    /// The pass reads every subresource of `node`.
    pub fn read(self, node: impl Node, access: Access) -> Self {
        self.declare(node.handle(), access, None)
    }

    /// The pass reads each of `nodes`.
    pub fn read_all<N: Node>(self, nodes: impl IntoIterator<Item = N>, access: Access) -> Self {
        nodes.into_iter().fold(self, |pass, node| pass.read(node, access))
    }

    /// The pass reads `range` of `node`.
    pub fn read_range(self, node: ImageNode, access: Access, range: Subresources) -> Self {
        self.declare(node.0, access, Some(range))
    }

    /// The pass writes `node`, keeping what it does not overwrite; `node` becomes the version
    /// it produces.
    pub fn write<N: Node>(self, node: &mut N, access: Access) -> Self {
        self.declare_write(node, access, None, None)
    }

    /// The pass writes `range` of `node` (an attachment: one level of one layer); the other
    /// subresources keep their contents.
    pub fn write_range(self, node: &mut ImageNode, access: Access, range: Subresources) -> Self {
        self.declare_write(node, access, Some(range), None)
    }

    /// The pass clears `node` to `value` and writes it (for attachments: a CLEAR load op). A
    /// value that clears every aspect discards the earlier contents; [`ClearValue::Depth`]
    /// keeps the stencil, and [`ClearValue::Stencil`] the depth.
    pub fn clear(self, node: &mut ImageNode, access: Access, value: ClearValue) -> Self {
        self.declare_write(node, access, None, Some(value))
    }

    /// [`clear`](Self::clear) of one subresource (one layer of a cube, say).
    pub fn clear_range(
        self,
        node: &mut ImageNode,
        access: Access,
        range: Subresources,
        value: ClearValue,
    ) -> Self {
        self.declare_write(node, access, Some(range), Some(value))
    }

    /// The pass has effects outside the graph, so it is never culled.
    pub fn side_effect(mut self) -> Self {
        self.side_effect = true;
        self
    }

    /// Adds the pass with the closure that records its commands: attachments are bound
    /// (rendering has begun) and barriers recorded when it runs.
    pub fn record(self, record: impl FnOnce(&mut PassContext<'_, '_>) -> Result<()> + 'a) -> PassId {
        self.graph.passes.push(PassNode {
            name: self.name,
            queue: self.queue,
            accesses: self.accesses,
            side_effect: self.side_effect,
            record: Box::new(record),
        });
        PassId(self.graph.passes.len() - 1)
    }
}

#[cfg(test)]
mod tests;
