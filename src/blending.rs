//! How a fragment's colour is blended into its attachment, as plain data: what a pipeline's
//! colour-blend state is made from and what the CPU reference
//! ([`crate::reference::blend`]) computes, so both read the same description.

/// A blend factor (Vulkan's, less the constant and dual-source ones).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BlendFactor {
    /// 0.
    Zero,
    /// 1.
    One,
    /// The fragment's colour (its alpha for the alpha equation).
    SrcColour,
    /// 1 − the fragment's colour.
    OneMinusSrcColour,
    /// The attachment's colour.
    DstColour,
    /// 1 − the attachment's colour.
    OneMinusDstColour,
    /// The fragment's alpha.
    SrcAlpha,
    /// 1 − the fragment's alpha.
    OneMinusSrcAlpha,
    /// The attachment's alpha.
    DstAlpha,
    /// 1 − the attachment's alpha.
    OneMinusDstAlpha,
    /// min(fragment alpha, 1 − attachment alpha) for colour, 1 for alpha.
    SrcAlphaSaturate,
}

impl BlendFactor {
    /// Every factor.
    pub const ALL: [Self; 11] = [
        Self::Zero,
        Self::One,
        Self::SrcColour,
        Self::OneMinusSrcColour,
        Self::DstColour,
        Self::OneMinusDstColour,
        Self::SrcAlpha,
        Self::OneMinusSrcAlpha,
        Self::DstAlpha,
        Self::OneMinusDstAlpha,
        Self::SrcAlphaSaturate,
    ];
}

/// How the two weighted terms combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BlendOp {
    /// src·S + dst·D.
    Add,
    /// src·S − dst·D.
    Subtract,
    /// dst·D − src·S.
    ReverseSubtract,
    /// min(src, dst): the factors are not used.
    Min,
    /// max(src, dst): the factors are not used.
    Max,
}

impl BlendOp {
    /// Every operation.
    pub const ALL: [Self; 5] = [
        Self::Add,
        Self::Subtract,
        Self::ReverseSubtract,
        Self::Min,
        Self::Max,
    ];
}

/// One blend equation: `op(src·src_factor, dst·dst_factor)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BlendEquation {
    /// Weights the fragment's value.
    pub src: BlendFactor,
    /// Weights the attachment's value.
    pub dst: BlendFactor,
    /// Combines the two.
    pub op: BlendOp,
}

/// The colour (RGB) and alpha equations of a blended colour attachment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BlendState {
    /// For red, green and blue.
    pub colour: BlendEquation,
    /// For alpha.
    pub alpha: BlendEquation,
}
