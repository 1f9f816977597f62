//! The library's error type.

use std::path::PathBuf;

/// Everything that can go wrong in lightshow, each with a message a user can act on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The Vulkan loader library could not be loaded.
    #[error(
        "cannot load the Vulkan loader (libvulkan.so.1): {0}\n\
         install a loader and a driver, e.g.: sudo apt-get install libvulkan1 mesa-vulkan-drivers"
    )]
    LoaderMissing(String),

    /// The loader found no Vulkan device at all.
    #[error(
        "no Vulkan device found: the loader has no driver; install one, e.g. Mesa's CPU driver \
         lavapipe: sudo apt-get install mesa-vulkan-drivers"
    )]
    NoDevice,

    /// No device fits the user's selector, or none meets lightshow's requirements.
    #[error("no usable Vulkan device matches `{selector}`; devices: {available}")]
    DeviceNotFound {
        /// The selector (index or name substring) that matched nothing.
        selector: String,
        /// Every device seen, with why it was not usable where that applies.
        available: String,
    },

    /// An engine's device handed to [`crate::gpu::GpuContext::from_raw`] lacks what lightshow
    /// needs.
    #[error(
        "the adopted Vulkan device cannot be used: {}; enable these when creating the instance and device \
         (features in VkPhysicalDeviceVulkan13Features, API version in VkApplicationInfo)",
        missing.join(", ")
    )]
    AdoptedDeviceUnsuitable {
        /// Each missing feature, extension or version, named as Vulkan names it.
        missing: Vec<String>,
    },

    /// Validation was requested but the Khronos layer is not installed.
    #[error(
        "validation was requested but VK_LAYER_KHRONOS_validation is not installed; \
         install it with: sudo apt-get install vulkan-validationlayers"
    )]
    ValidationLayerMissing,

    /// A Vulkan call returned an error code.
    #[error("{call} failed: {result}")]
    Vulkan {
        /// The Vulkan entry point.
        call: &'static str,
        /// What it returned.
        result: VulkanResult,
    },

    /// The GPU memory allocator could not serve a request.
    #[error("GPU memory allocation for `{what}` failed: {source}")]
    Allocation {
        /// The resource being allocated.
        what: String,
        /// The allocator's reason.
        source: gpu_allocator::AllocationError,
    },

    /// An image size is zero or over the device's limit.
    #[error("invalid image size {width}x{height}: {reason}")]
    InvalidSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Why it is not allowed.
        reason: String,
    },

    /// The device lacks something a caller asked for explicitly.
    #[error("device `{device}` does not support {what}")]
    Unsupported {
        /// Device name.
        device: String,
        /// The missing feature, format or limit.
        what: String,
    },

    /// A scene refers to something it does not contain, or holds unusable data.
    #[error("invalid scene: {0}")]
    Scene(#[from] crate::scene::SceneError),

    /// A glTF file cannot be imported.
    #[cfg(feature = "gltf")]
    #[error(transparent)]
    Gltf(#[from] crate::scene::gltf::GltfError),

    /// The scene handed to a frame differs from what the renderer uploaded in a way the frame
    /// cannot take as it stands; the variant says which update applies it.
    #[error(transparent)]
    StaleUpload(#[from] StaleUpload),

    /// A frame needs more of something than its buffers hold.
    #[error("{what}: {needed} {capacity}, more than the {limit} a frame holds")]
    OverFrameCapacity {
        /// What asked for it: "frame plan", "frame" or "scene".
        what: &'static str,
        /// What ran out.
        capacity: FrameCapacity,
        /// How many the frame needs.
        needed: usize,
        /// How many it holds.
        limit: usize,
    },

    /// A view's viewport is empty or reaches past the target.
    #[error(
        "frame plan: view {view}'s viewport {width}x{height} at ({x}, {y}) is empty or leaves the \
         {target_width}x{target_height} target"
    )]
    ViewportOutsideTarget {
        /// The view's index in the plan.
        view: usize,
        /// The viewport's width.
        width: u32,
        /// Its height.
        height: u32,
        /// Its left edge.
        x: u32,
        /// Its top edge.
        y: u32,
        /// The target's width.
        target_width: u32,
        /// The target's height.
        target_height: u32,
    },

    /// A frame's graph was built before its pipelines were made.
    #[error(
        "frame: no mesh pipeline for {pipeline}: prepare the frame (SceneRenderer::prepare) before building \
         its graph"
    )]
    FrameNotPrepared {
        /// The shader variant that has no pipeline.
        pipeline: String,
    },

    /// A scene without materials: no pipeline can be made, so nothing can be drawn.
    #[error("scene: it has no materials, so nothing can be drawn; give it one")]
    NoMaterials,

    /// A submitted frame was finished through another graph cache than it was submitted
    /// through.
    #[error("PendingFrame::wait: finish a frame with the GraphCache it was submitted through")]
    WrongGraphCache,

    /// A shader's words handed to lightshow are not SPIR-V.
    #[error("shader `{name}`: {problem}; pass the words a GLSL compiler (shaderc, glslc) wrote")]
    InvalidShader {
        /// The pipeline's name.
        name: String,
        /// What is wrong.
        problem: &'static str,
    },

    /// A frame feature was placed where what it works on does not exist yet.
    #[error(
        "frame feature `{feature}` needs {needs}: add it with FramePlan::with_feature, which runs \
         after the scene's views and post effects"
    )]
    FeatureOrder {
        /// The feature's name.
        feature: String,
        /// What it needs.
        needs: &'static str,
    },

    /// A frame slot was handed to a renderer that did not make it.
    #[error(
        "frame slot: it was made by another SceneRenderer, whose buffers it binds; draw with the renderer \
         that made it, or make a slot of this one with SceneRenderer::new_slot"
    )]
    ForeignFrameSlot,

    /// An engine's image handed to `OffscreenTarget::adopt` cannot be drawn into.
    #[error(
        "an adopted target is {format} with usage {usage}; lightshow's output pass writes an RGBA8 UNORM \
         colour attachment: create the image with that format and COLOR_ATTACHMENT usage, or blit from a \
         target of lightshow's own"
    )]
    AdoptedTargetUnsuitable {
        /// Its format.
        format: String,
        /// Its usage flags.
        usage: String,
    },

    /// A texture file's contents could not be decoded.
    #[error("{}: {problem}", path.display())]
    TextureDecode {
        /// The file.
        path: PathBuf,
        /// What is wrong with it, and what would fix it.
        problem: String,
    },

    /// The window handed to the viewer has no handle Vulkan can present to.
    #[error("the window: {problem}: it has no usable window or display handle")]
    WindowHandle {
        /// What the windowing library said.
        problem: String,
    },

    /// A frame graph does not compile.
    #[error("frame graph: {0}")]
    Graph(#[from] crate::graph::GraphError),

    /// A file named by an input cannot be read: confined, not regular, too large, over the
    /// load's memory budget, or missing.
    #[error(transparent)]
    File(#[from] crate::files::FileError),

    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },

    /// An image could not be encoded and written.
    #[error("{}: cannot write it as {format}: {message}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// The format.
        format: String,
        /// The encoder's reason.
        message: String,
    },

    /// An image could not be decoded.
    #[error("{}: {source}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// The codec's reason.
        source: image::ImageError,
    },
}

/// How the scene given to a frame differs from what the renderer uploaded, and what applies
/// the change (the error's text says it).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StaleUpload {
    /// A material changed since upload or its last update.
    #[error(
        "material {index} `{name}`: it changed since it was uploaded; apply the change with \
         SceneRenderer::update_materials before the frame, or make a new renderer"
    )]
    MaterialEdited {
        /// The material's index in the scene.
        index: usize,
        /// Its name.
        name: String,
    },
    /// A material's change needs textures, pipelines or draws other than the uploaded ones.
    #[error(
        "material {index} `{name}`: the change needs other textures, pipelines or draws (its maps, stages, \
         shading model, alpha mode, sidedness or environment use changed), which are fixed at upload; make a \
         new renderer"
    )]
    MaterialNeedsUpload {
        /// The material's index in the scene.
        index: usize,
        /// Its name.
        name: String,
    },
    /// Meshes, textures or materials were added or removed: assets are fixed at upload.
    #[error(
        "scene: its meshes, textures or materials changed in number since upload (instances can change \
         between frames, assets cannot); make a new renderer"
    )]
    AssetCount,
    /// Objects were added or removed.
    #[error(
        "scene: it has {objects} objects, {uploaded} when last uploaded; apply the change with \
         SceneRenderer::update_instances"
    )]
    ObjectCount {
        /// Objects in the scene now.
        objects: usize,
        /// Objects uploaded.
        uploaded: usize,
    },
    /// An object draws another mesh or material than uploaded.
    #[error(
        "scene: object {object} now draws mesh {mesh} with material {material} (uploaded: mesh \
         {uploaded_mesh}, material {uploaded_material}); apply the change with SceneRenderer::update_instances"
    )]
    ObjectChanged {
        /// The object's index.
        object: usize,
        /// The mesh it draws now.
        mesh: usize,
        /// The material it draws now.
        material: usize,
        /// The mesh it was uploaded with.
        uploaded_mesh: usize,
        /// The material it was uploaded with.
        uploaded_material: usize,
    },
}

/// What a frame's fixed-size buffers hold a limited number of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FrameCapacity {
    /// Views (cameras, mirror reflections, environment captures).
    Views,
    /// Joint matrices of the frame's skins.
    JointMatrices,
    /// Morph weights of the frame's morphed objects.
    MorphWeights,
    /// Vertices of the mirrors' outlines (16 mirrors of 16 vertices).
    MirrorVertices,
}

impl std::fmt::Display for FrameCapacity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Views => "views",
            Self::JointMatrices => "joint matrices",
            Self::MorphWeights => "morph weights",
            Self::MirrorVertices => "mirror outline vertices",
        })
    }
}

/// A `VkResult` error code, as lightshow reports it: its value and name, without exposing
/// ash's types in lightshow's errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VulkanResult(i32);

impl VulkanResult {
    /// The `VkResult` value (negative for errors).
    pub fn code(self) -> i32 {
        self.0
    }

    /// `VK_ERROR_OUT_OF_HOST_MEMORY` or `VK_ERROR_OUT_OF_DEVICE_MEMORY`.
    pub fn is_out_of_memory(self) -> bool {
        self.0 == ash::vk::Result::ERROR_OUT_OF_HOST_MEMORY.as_raw()
            || self.0 == ash::vk::Result::ERROR_OUT_OF_DEVICE_MEMORY.as_raw()
    }

    /// `VK_ERROR_DEVICE_LOST`: the driver crashed or reset the device.
    pub fn is_device_lost(self) -> bool {
        self.0 == ash::vk::Result::ERROR_DEVICE_LOST.as_raw()
    }
}

impl From<ash::vk::Result> for VulkanResult {
    fn from(result: ash::vk::Result) -> Self {
        Self(result.as_raw())
    }
}

impl std::fmt::Display for VulkanResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // ash names the known codes (`ERROR_DEVICE_LOST`) and prints others as numbers.
        write!(f, "{:?}", ash::vk::Result::from_raw(self.0))
    }
}

/// `Result` with lightshow's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Maps a failed Vulkan call to [`Error::Vulkan`], naming the entry point.
pub(crate) fn vk_error(call: &'static str) -> impl Fn(ash::vk::Result) -> Error {
    move |result| Error::Vulkan {
        call,
        result: result.into(),
    }
}
