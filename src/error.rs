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

    /// A file or value given to lightshow cannot be used as it is.
    #[error("{what}: {message}")]
    InvalidInput {
        /// The file or parameter.
        what: String,
        /// What is wrong with it, and what would fix it.
        message: String,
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
