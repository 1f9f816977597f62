//! Reads of a descriptor set made outside the graph: a set that lives as long as the scene
//! (the mesh shaders' frame set, written once), bound by the passes that draw. Such a pass
//! declares what the set binds as one value per binding, [`SetRead`], built from the shader's
//! generated set struct (`render::interface::mesh::Set0 { .. }.into_array()`): a binding left
//! out does not compile, so the graph knows every resource the set makes the pass read.

use super::{BufferNode, ImageNode, PassBuilder};
use crate::gpu::{Access, ShaderStage};

/// What one binding of a long-lived set makes a pass read.
#[derive(Debug, Clone, Copy)]
pub enum SetRead {
    /// A storage buffer, read by each of `stages`.
    Buffer(BufferNode, &'static [ShaderStage]),
    /// A sampled image (every subresource), read by each of `stages`.
    Sampled(ImageNode, &'static [ShaderStage]),
    /// Bound to a resource the graph does not track, with the reason: a 1×1 stand-in
    /// uploaded once and never written, say.
    Untracked(&'static str),
}

impl PassBuilder<'_, '_> {
    /// The pass reads what `set` binds (see [`SetRead`]).
    pub fn read_set(self, set: impl IntoIterator<Item = SetRead>) -> Self {
        set.into_iter().fold(self, |pass, read| match read {
            SetRead::Buffer(node, stages) => stages
                .iter()
                .fold(pass, |pass, &stage| pass.read(node, Access::StorageRead(stage))),
            SetRead::Sampled(node, stages) => stages
                .iter()
                .fold(pass, |pass, &stage| pass.read(node, Access::SampledRead(stage))),
            SetRead::Untracked(_) => pass,
        })
    }
}
