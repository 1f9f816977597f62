//! Buffers and images, with memory from gpu-allocator. Each destroys itself in `Drop`.

use std::ops::BitOr;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};

use super::context::{DeviceShared, GpuContext};
use crate::error::{Error, Result, vk_error};

/// Where a buffer's memory lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BufferMemory {
    /// Device-local; filled through a staging upload.
    Device,
    /// Host-visible, written by the CPU each use (staging, uniforms).
    Upload,
    /// Host-visible and cached, read back by the CPU.
    Readback,
}

/// What a buffer is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferUsage(pub(crate) vk::BufferUsageFlags);

impl BufferUsage {
    /// Vertex input.
    pub const VERTEX: Self = Self(vk::BufferUsageFlags::VERTEX_BUFFER);
    /// Index input.
    pub const INDEX: Self = Self(vk::BufferUsageFlags::INDEX_BUFFER);
    /// Uniform buffer.
    pub const UNIFORM: Self = Self(vk::BufferUsageFlags::UNIFORM_BUFFER);
    /// Copy source.
    pub const TRANSFER_SRC: Self = Self(vk::BufferUsageFlags::TRANSFER_SRC);
    /// Copy destination.
    pub const TRANSFER_DST: Self = Self(vk::BufferUsageFlags::TRANSFER_DST);
}

impl BitOr for BufferUsage {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

fn allocate(
    shared: &DeviceShared,
    name: &str,
    requirements: vk::MemoryRequirements,
    location: MemoryLocation,
    linear: bool,
) -> Result<Allocation> {
    let mut allocator = shared.allocator.lock().expect("allocator lock poisoned");
    allocator
        .allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })
        .map_err(|source| Error::Allocation {
            what: name.to_string(),
            source,
        })
}

fn free(shared: &DeviceShared, allocation: Option<Allocation>) {
    if let Some(allocation) = allocation {
        let mut allocator = shared.allocator.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(e) = allocator.free(allocation) {
            log::error!("freeing GPU memory failed: {e}");
        }
    }
}

/// A `VkBuffer` with its memory.
pub struct Buffer {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Buffer,
    allocation: Option<Allocation>,
    size: u64,
}

impl Buffer {
    /// Creates a buffer of `size` bytes.
    pub fn new(
        ctx: &GpuContext,
        name: &str,
        size: u64,
        usage: BufferUsage,
        memory: BufferMemory,
    ) -> Result<Self> {
        let shared = ctx.shared.clone();
        let info = vk::BufferCreateInfo::default()
            .size(size.max(1))
            .usage(usage.0)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid device and create info.
        let raw = unsafe { shared.device.create_buffer(&info, None) }.map_err(vk_error("vkCreateBuffer"))?;
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { shared.device.get_buffer_memory_requirements(raw) };
        let location = match memory {
            BufferMemory::Device => MemoryLocation::GpuOnly,
            BufferMemory::Upload => MemoryLocation::CpuToGpu,
            BufferMemory::Readback => MemoryLocation::GpuToCpu,
        };
        let mut buffer = Self {
            shared,
            raw,
            allocation: None,
            size,
        };
        let allocation = allocate(&buffer.shared, name, requirements, location, true)?;
        // SAFETY: memory from this device's allocator, suitably sized and aligned, unbound.
        unsafe {
            buffer
                .shared
                .device
                .bind_buffer_memory(raw, allocation.memory(), allocation.offset())
        }
        .map_err(vk_error("vkBindBufferMemory"))?;
        buffer.allocation = Some(allocation);
        buffer.shared.set_name(raw, name);
        Ok(buffer)
    }

    /// Creates a host-visible buffer holding `bytes`.
    pub fn with_data(ctx: &GpuContext, name: &str, bytes: &[u8], usage: BufferUsage) -> Result<Self> {
        let mut buffer = Self::new(ctx, name, bytes.len() as u64, usage, BufferMemory::Upload)?;
        buffer.write(0, bytes);
        Ok(buffer)
    }

    /// Size in bytes.
    pub fn size(&self) -> u64 {
        self.size
    }

    /// Copies `bytes` into a host-visible buffer at `offset`.
    ///
    /// # Panics
    /// If the buffer is device-local or the range is out of bounds: both are programming errors.
    pub fn write(&mut self, offset: usize, bytes: &[u8]) {
        let mapped = self
            .allocation
            .as_mut()
            .and_then(Allocation::mapped_slice_mut)
            .expect("Buffer::write on memory the CPU cannot map");
        mapped[offset..offset + bytes.len()].copy_from_slice(bytes);
    }

    /// The contents of a host-visible buffer.
    ///
    /// # Panics
    /// If the buffer is device-local.
    pub fn read(&self) -> &[u8] {
        let mapped = self
            .allocation
            .as_ref()
            .and_then(Allocation::mapped_slice)
            .expect("Buffer::read on memory the CPU cannot map");
        &mapped[..self.size as usize]
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: submissions are waited on before their resources can be dropped.
        unsafe { self.shared.device.destroy_buffer(self.raw, None) };
        free(&self.shared, self.allocation.take());
    }
}

/// Image formats lightshow renders to and samples from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// 8-bit RGBA, stored values used as-is (no sRGB decode).
    Rgba8Unorm,
    /// The device's depth-stencil format (D24S8 or D32S8; see `Capabilities`).
    DepthStencil,
}

/// What an image is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageUsage(pub(crate) vk::ImageUsageFlags);

impl ImageUsage {
    /// Sampled in shaders.
    pub const SAMPLED: Self = Self(vk::ImageUsageFlags::SAMPLED);
    /// Colour attachment.
    pub const COLOUR_ATTACHMENT: Self = Self(vk::ImageUsageFlags::COLOR_ATTACHMENT);
    /// Depth-stencil attachment.
    pub const DEPTH_STENCIL_ATTACHMENT: Self = Self(vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT);
    /// Copy or blit source.
    pub const TRANSFER_SRC: Self = Self(vk::ImageUsageFlags::TRANSFER_SRC);
    /// Copy or blit destination.
    pub const TRANSFER_DST: Self = Self(vk::ImageUsageFlags::TRANSFER_DST);
}

impl BitOr for ImageUsage {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

/// Describes a 2D image.
#[derive(Debug, Clone, Copy)]
pub struct ImageDesc<'a> {
    /// Debug name.
    pub name: &'a str,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Format.
    pub format: Format,
    /// Usage.
    pub usage: ImageUsage,
    /// Mip levels (1 for none).
    pub mip_levels: u32,
}

/// A 2D `VkImage` with its memory and a view of all its levels.
pub struct Image {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Image,
    pub(crate) view: vk::ImageView,
    allocation: Option<Allocation>,
    pub(crate) aspect: vk::ImageAspectFlags,
    width: u32,
    height: u32,
    mip_levels: u32,
}

impl Image {
    /// Creates an image. Sizes are checked against the device limit.
    pub fn new(ctx: &GpuContext, desc: &ImageDesc<'_>) -> Result<Self> {
        ctx.check_image_size(desc.width, desc.height)?;
        let shared = ctx.shared.clone();
        let (format, aspect) = match desc.format {
            Format::Rgba8Unorm => (vk::Format::R8G8B8A8_UNORM, vk::ImageAspectFlags::COLOR),
            Format::DepthStencil => {
                let format = ctx
                    .capabilities()
                    .depth_stencil_format
                    .ok_or_else(|| Error::Unsupported {
                        device: ctx.device_info().name.clone(),
                        what: "a depth-stencil attachment format (D24_UNORM_S8_UINT or D32_SFLOAT_S8_UINT)"
                            .into(),
                    })?;
                (
                    format,
                    vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL,
                )
            }
        };
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: desc.width,
                height: desc.height,
                depth: 1,
            })
            .mip_levels(desc.mip_levels.max(1))
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage.0)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw = unsafe { shared.device.create_image(&info, None) }.map_err(vk_error("vkCreateImage"))?;
        let mut image = Self {
            shared,
            raw,
            view: vk::ImageView::null(),
            allocation: None,
            aspect,
            width: desc.width,
            height: desc.height,
            mip_levels: desc.mip_levels.max(1),
        };
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { image.shared.device.get_image_memory_requirements(raw) };
        let allocation = allocate(
            &image.shared,
            desc.name,
            requirements,
            MemoryLocation::GpuOnly,
            false,
        )?;
        // SAFETY: fresh, suitably sized memory from this device.
        unsafe {
            image
                .shared
                .device
                .bind_image_memory(raw, allocation.memory(), allocation.offset())
        }
        .map_err(vk_error("vkBindImageMemory"))?;
        image.allocation = Some(allocation);
        // Attachment views cover every aspect (depth and stencil together).
        let view_aspect = aspect;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: view_aspect,
                base_mip_level: 0,
                level_count: image.mip_levels,
                base_array_layer: 0,
                layer_count: 1,
            });
        // SAFETY: the image is bound to memory; the range is inside it.
        image.view = unsafe { image.shared.device.create_image_view(&view_info, None) }
            .map_err(vk_error("vkCreateImageView"))?;
        image.shared.set_name(raw, desc.name);
        Ok(image)
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of mip levels.
    pub fn mip_levels(&self) -> u32 {
        self.mip_levels
    }

    pub(crate) fn full_range(&self) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.aspect,
            base_mip_level: 0,
            level_count: self.mip_levels,
            base_array_layer: 0,
            layer_count: 1,
        }
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: submissions are waited on before their resources can be dropped.
        unsafe {
            if self.view != vk::ImageView::null() {
                self.shared.device.destroy_image_view(self.view, None);
            }
            self.shared.device.destroy_image(self.raw, None);
        }
        free(&self.shared, self.allocation.take());
    }
}
