//! Descriptor sets declared with the pass: each binding names the graph node it binds and how
//! the pass accesses it, so one declaration both tells the graph what the pass reads and
//! writes and says what the set holds. A set's descriptors can only come from such a
//! declaration ([`BoundSet`]), so a pass cannot bind an image or buffer the graph does not
//! know it uses: there is no other way to make a set from the graph's arena.
//!
//! ```ignore
//! let (pass, set) = graph.pass("post", QueueType::Compute).bind(
//!     interface::post::Set0 { colour: Bind::storage(&mut colour, ShaderStage::Compute) }.into_array(),
//! );
//! pass.record(move |pass| {
//!     let set = pass.bound_set(pipeline, 0, &set)?;
//!     // bind it, dispatch
//!     Ok(())
//! });
//! ```

use super::{BufferNode, ImageNode, PassBuilder, PassContext};
use crate::error::Result;
use crate::gpu::{Access, Descriptor, FrameSet, Pipeline, Sampler, ShaderStage, Subresources};

/// One binding of a set declared with [`PassBuilder::bind`]: the node, how the pass accesses
/// it, and so the descriptor written for it.
pub enum Bind<'n, 'a> {
    /// Every level of `node`, sampled through `sampler` by `stage` (a combined image sampler).
    Sampled {
        /// The image read.
        node: ImageNode,
        /// The stage sampling it.
        stage: ShaderStage,
        /// Its sampler.
        sampler: &'a Sampler,
    },
    /// Mip `range.base_level` of `node` sampled by `stage`; the read is declared over `range`.
    SampledLevel {
        /// The image read.
        node: ImageNode,
        /// The subresources read (their first level is the one bound).
        range: Subresources,
        /// The stage sampling it.
        stage: ShaderStage,
        /// Its sampler.
        sampler: &'a Sampler,
    },
    /// `node` read as a storage image by `stage` at level 0 (every subresource declared).
    StorageRead {
        /// The image read.
        node: ImageNode,
        /// The stage reading it.
        stage: ShaderStage,
    },
    /// All of the buffer `node`, read as a storage buffer by `stage`.
    StorageBuffer {
        /// The buffer read.
        node: BufferNode,
        /// The stage reading it.
        stage: ShaderStage,
    },
    /// All of the buffer `node`, written (and read) as a storage buffer by `stage`; `node`
    /// becomes the version the pass produces.
    StorageBufferWrite {
        /// The buffer written.
        node: &'n mut BufferNode,
        /// The stage writing it.
        stage: ShaderStage,
    },
    /// `node` written (and read) as a storage image by `stage` at the first level of `range`
    /// (level 0 of every subresource when `None`); `node` becomes the version the pass
    /// produces.
    Storage {
        /// The image written.
        node: &'n mut ImageNode,
        /// The subresources written; `None`: all of them, level 0 bound.
        range: Option<Subresources>,
        /// The stage writing it.
        stage: ShaderStage,
    },
}

impl<'n, 'a> Bind<'n, 'a> {
    /// [`Bind::Sampled`].
    pub fn sampled(node: ImageNode, stage: ShaderStage, sampler: &'a Sampler) -> Self {
        Self::Sampled { node, stage, sampler }
    }

    /// [`Bind::SampledLevel`].
    pub fn sampled_level(
        node: ImageNode,
        range: Subresources,
        stage: ShaderStage,
        sampler: &'a Sampler,
    ) -> Self {
        Self::SampledLevel {
            node,
            range,
            stage,
            sampler,
        }
    }

    /// [`Bind::StorageRead`].
    pub fn storage_read(node: ImageNode, stage: ShaderStage) -> Self {
        Self::StorageRead { node, stage }
    }

    /// [`Bind::StorageBuffer`].
    pub fn storage_buffer(node: BufferNode, stage: ShaderStage) -> Self {
        Self::StorageBuffer { node, stage }
    }

    /// [`Bind::StorageBufferWrite`].
    pub fn storage_buffer_write(node: &'n mut BufferNode, stage: ShaderStage) -> Self {
        Self::StorageBufferWrite { node, stage }
    }

    /// [`Bind::Storage`] of every subresource, level 0 bound.
    pub fn storage(node: &'n mut ImageNode, stage: ShaderStage) -> Self {
        Self::Storage {
            node,
            range: None,
            stage,
        }
    }

    /// [`Bind::Storage`] of `range`, its first level bound.
    pub fn storage_range(node: &'n mut ImageNode, range: Subresources, stage: ShaderStage) -> Self {
        Self::Storage {
            node,
            range: Some(range),
            stage,
        }
    }
}

/// One binding as the pass keeps it until it records.
#[derive(Clone, Copy)]
enum Bound<'a> {
    Texture(ImageNode, Access, &'a Sampler),
    TextureLevel(ImageNode, Access, u32, &'a Sampler),
    StorageLevel(ImageNode, Access, u32),
    Buffer(BufferNode, Access),
}

/// A descriptor set's contents as a pass declared them with [`PassBuilder::bind`]; the record
/// closure writes it into a set of its pipeline with [`PassContext::bound_set`].
pub struct BoundSet<'a> {
    bindings: Vec<Bound<'a>>,
}

impl<'a> PassBuilder<'_, 'a> {
    /// Declares each of `bindings`' accesses, as [`read`](Self::read),
    /// [`read_range`](Self::read_range), [`write`](Self::write) and
    /// [`write_range`](Self::write_range) would, and returns the set they make, in binding
    /// order. Write `bindings` from the shader's generated set, e.g.
    /// `interface::post::Set0 { colour: Bind::storage(&mut colour, stage) }.into_array()`,
    /// so the set has every binding, each in its place.
    pub fn bind<const N: usize>(mut self, bindings: [Bind<'_, 'a>; N]) -> (Self, BoundSet<'a>) {
        let mut bound = Vec::with_capacity(N);
        for binding in bindings {
            match binding {
                Bind::Sampled { node, stage, sampler } => {
                    let access = Access::SampledRead(stage);
                    self = self.read(node, access);
                    bound.push(Bound::Texture(node, access, sampler));
                }
                Bind::SampledLevel {
                    node,
                    range,
                    stage,
                    sampler,
                } => {
                    let access = Access::SampledRead(stage);
                    self = self.read_range(node, access, range);
                    bound.push(Bound::TextureLevel(node, access, range.base_level, sampler));
                }
                Bind::StorageRead { node, stage } => {
                    let access = Access::StorageRead(stage);
                    self = self.read(node, access);
                    bound.push(Bound::StorageLevel(node, access, 0));
                }
                Bind::StorageBuffer { node, stage } => {
                    let access = Access::StorageRead(stage);
                    self = self.read(node, access);
                    bound.push(Bound::Buffer(node, access));
                }
                Bind::StorageBufferWrite { node, stage } => {
                    let access = Access::StorageWrite(stage);
                    self = self.write(node, access);
                    bound.push(Bound::Buffer(*node, access));
                }
                Bind::Storage { node, range, stage } => {
                    let access = Access::StorageWrite(stage);
                    let level = range.map_or(0, |r| r.base_level);
                    self = match range {
                        Some(range) => self.write_range(node, access, range),
                        None => self.write(node, access),
                    };
                    bound.push(Bound::StorageLevel(*node, access, level));
                }
            }
        }
        (self, BoundSet { bindings: bound })
    }
}

impl PassContext<'_, '_> {
    /// Set `index` of `pipeline` holding `set`, which this pass declared with
    /// [`PassBuilder::bind`], from the graph cache's arena (valid until the cache executes its
    /// next frame).
    ///
    /// # Panics
    /// When `set` was declared by another pass (its accesses are not this pass's).
    pub fn bound_set(&self, pipeline: &impl Pipeline, index: u32, set: &BoundSet<'_>) -> Result<FrameSet> {
        let descriptors: Vec<Descriptor<'_>> = set
            .bindings
            .iter()
            .map(|&bound| match bound {
                Bound::Texture(node, access, sampler) => {
                    self.require(node, access, 0, "bound_set");
                    Descriptor::Texture(self.image(node), sampler)
                }
                Bound::TextureLevel(node, access, level, sampler) => {
                    self.require(node, access, level, "bound_set");
                    Descriptor::TextureLevel(self.image(node), level, sampler)
                }
                Bound::StorageLevel(node, access, level) => {
                    self.require(node, access, level, "bound_set");
                    Descriptor::StorageLevel(self.image(node), level)
                }
                Bound::Buffer(node, access) => {
                    self.require(node, access, 0, "bound_set");
                    Descriptor::Storage(self.buffer(node))
                }
            })
            .collect();
        self.descriptor_set(pipeline, index, &descriptors)
    }
}
