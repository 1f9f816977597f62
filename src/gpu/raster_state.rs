//! The rasterization state a graphics pipeline takes from the command buffer (Vulkan 1.3
//! dynamic state): culling, front face, depth test and the stencil test. A mirror view flips
//! the front face and tests the stencil with the same pipeline as the main view.

use ash::vk;

/// Which faces are discarded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CullMode {
    /// None.
    #[default]
    None,
    /// Back faces.
    Back,
    /// Front faces.
    Front,
}

/// Which winding is the front face, on screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FrontFace {
    /// Counter-clockwise (lightshow's meshes).
    #[default]
    CounterClockwise,
    /// Clockwise (what a reflection makes of counter-clockwise triangles).
    Clockwise,
}

impl FrontFace {
    /// The other winding.
    pub fn flipped(self) -> Self {
        match self {
            Self::CounterClockwise => Self::Clockwise,
            Self::Clockwise => Self::CounterClockwise,
        }
    }
}

/// A comparison, for depth and stencil tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CompareOp {
    /// Never passes.
    Never,
    /// New < stored.
    Less,
    /// New = stored.
    Equal,
    /// New ≤ stored.
    LessOrEqual,
    /// New > stored.
    Greater,
    /// New ≠ stored.
    NotEqual,
    /// New ≥ stored.
    GreaterOrEqual,
    /// Always passes.
    Always,
}

impl CompareOp {
    pub(crate) fn vk(self) -> vk::CompareOp {
        match self {
            Self::Never => vk::CompareOp::NEVER,
            Self::Less => vk::CompareOp::LESS,
            Self::Equal => vk::CompareOp::EQUAL,
            Self::LessOrEqual => vk::CompareOp::LESS_OR_EQUAL,
            Self::Greater => vk::CompareOp::GREATER,
            Self::NotEqual => vk::CompareOp::NOT_EQUAL,
            Self::GreaterOrEqual => vk::CompareOp::GREATER_OR_EQUAL,
            Self::Always => vk::CompareOp::ALWAYS,
        }
    }
}

/// What the stencil test does to the stored value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StencilOp {
    /// Keep it.
    Keep,
    /// Set it to 0.
    Zero,
    /// Set it to the reference.
    Replace,
    /// Add 1, clamped.
    IncrementClamp,
    /// Subtract 1, clamped.
    DecrementClamp,
}

impl StencilOp {
    fn vk(self) -> vk::StencilOp {
        match self {
            Self::Keep => vk::StencilOp::KEEP,
            Self::Zero => vk::StencilOp::ZERO,
            Self::Replace => vk::StencilOp::REPLACE,
            Self::IncrementClamp => vk::StencilOp::INCREMENT_AND_CLAMP,
            Self::DecrementClamp => vk::StencilOp::DECREMENT_AND_CLAMP,
        }
    }
}

/// The depth test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DepthState {
    /// Whether fragments are tested.
    pub test: bool,
    /// Whether passing fragments write their depth.
    pub write: bool,
    /// The comparison (new against stored).
    pub compare: CompareOp,
}

impl DepthState {
    /// No depth test, no writes.
    pub const OFF: Self = Self {
        test: false,
        write: false,
        compare: CompareOp::Always,
    };
    /// LESS, with writes: the nearest fragment wins.
    pub const LESS_WRITE: Self = Self {
        test: true,
        write: true,
        compare: CompareOp::Less,
    };
}

/// The stencil test, the same for front and back faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct StencilState {
    /// The comparison of `reference & compare_mask` against `stored & compare_mask`.
    pub compare: CompareOp,
    /// The reference value.
    pub reference: u32,
    /// Bits compared.
    pub compare_mask: u32,
    /// Bits written.
    pub write_mask: u32,
    /// On passing both tests.
    pub pass: StencilOp,
    /// On failing the stencil test.
    pub fail: StencilOp,
    /// On passing the stencil test and failing the depth test.
    pub depth_fail: StencilOp,
}

impl StencilState {
    /// Passes only where the stored value equals `reference`; writes nothing.
    pub fn equal(reference: u32) -> Self {
        Self {
            compare: CompareOp::Equal,
            reference,
            compare_mask: 0xff,
            write_mask: 0,
            pass: StencilOp::Keep,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
        }
    }

    /// Always passes and writes `reference` where the depth test passes too.
    pub fn write(reference: u32) -> Self {
        Self {
            compare: CompareOp::Always,
            reference,
            compare_mask: 0xff,
            write_mask: 0xff,
            pass: StencilOp::Replace,
            fail: StencilOp::Keep,
            depth_fail: StencilOp::Keep,
        }
    }

    pub(crate) fn ops(&self) -> (vk::StencilOp, vk::StencilOp, vk::StencilOp, vk::CompareOp) {
        (
            self.fail.vk(),
            self.pass.vk(),
            self.depth_fail.vk(),
            self.compare.vk(),
        )
    }
}

/// Culling, winding, depth and stencil for the draws that follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RasterState {
    /// Faces discarded.
    pub cull: CullMode,
    /// The front winding.
    pub front_face: FrontFace,
    /// The depth test.
    pub depth: DepthState,
    /// The stencil test, or none.
    pub stencil: Option<StencilState>,
}

impl Default for RasterState {
    /// No culling, counter-clockwise fronts, no depth or stencil test: what full-screen
    /// passes draw with, and what every rendering pass starts with.
    fn default() -> Self {
        Self {
            cull: CullMode::None,
            front_face: FrontFace::CounterClockwise,
            depth: DepthState::OFF,
            stencil: None,
        }
    }
}

impl RasterState {
    /// Back faces culled, depth tested LESS and written: opaque geometry.
    pub const OPAQUE: Self = Self {
        cull: CullMode::Back,
        front_face: FrontFace::CounterClockwise,
        depth: DepthState::LESS_WRITE,
        stencil: None,
    };

    pub(crate) fn vk_cull(&self) -> vk::CullModeFlags {
        match self.cull {
            CullMode::None => vk::CullModeFlags::NONE,
            CullMode::Back => vk::CullModeFlags::BACK,
            CullMode::Front => vk::CullModeFlags::FRONT,
        }
    }

    pub(crate) fn vk_front_face(&self) -> vk::FrontFace {
        match self.front_face {
            FrontFace::CounterClockwise => vk::FrontFace::COUNTER_CLOCKWISE,
            FrontFace::Clockwise => vk::FrontFace::CLOCKWISE,
        }
    }
}
