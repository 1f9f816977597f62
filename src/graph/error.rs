//! Why a frame graph does not compile.

/// A frame graph that cannot run, naming the passes and resources involved.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum GraphError {
    /// A pass reads a version of a resource that no pass writes.
    #[error("pass `{pass}` reads `{resource}` (version {version}), which no pass writes")]
    ReadBeforeWrite {
        /// The reading pass.
        pass: String,
        /// The resource.
        resource: String,
        /// The version read.
        version: u32,
    },
    /// Two passes write the same version (one of them wrote from an old handle).
    #[error(
        "pass `{pass}` writes `{resource}` from version {from}, but version {from} was already overwritten by `{other}`"
    )]
    StaleWrite {
        /// The writing pass.
        pass: String,
        /// The pass that wrote the newer version first.
        other: String,
        /// The resource.
        resource: String,
        /// The version written from.
        from: u32,
    },
    /// The passes depend on each other in a circle.
    #[error("the passes form a cycle: {}", passes.join(" -> "))]
    Cycle {
        /// The passes on the cycle, in order.
        passes: Vec<String>,
    },
    /// One pass uses the same subresources in two incompatible ways.
    #[error("pass `{pass}` accesses `{resource}` as {first} and as {second} at once")]
    ConflictingAccess {
        /// The pass.
        pass: String,
        /// The resource.
        resource: String,
        /// One access.
        first: String,
        /// The other.
        second: String,
    },
    /// A resource's description cannot be made.
    #[error("resource `{resource}` cannot be created: {reason}")]
    InvalidResource {
        /// The resource.
        resource: String,
        /// Why not.
        reason: String,
    },
    /// The resource's kind, desc or format does not allow the access.
    #[error("pass `{pass}` cannot access `{resource}` as {access}: {reason}")]
    UnsupportedAccess {
        /// The pass.
        pass: String,
        /// The resource.
        resource: String,
        /// The access.
        access: String,
        /// Why not.
        reason: String,
    },
}
