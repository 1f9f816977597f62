//! Buffers, with memory from gpu-allocator. Each destroys itself in `Drop`.

use std::ops::BitOr;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::Allocation;

use super::context::{DeviceShared, GpuContext};
use super::memory::{allocate, free};
use crate::error::{Result, vk_error};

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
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
    /// Storage buffer.
    pub const STORAGE: Self = Self(vk::BufferUsageFlags::STORAGE_BUFFER);
    /// Indirect arguments.
    pub const INDIRECT: Self = Self(vk::BufferUsageFlags::INDIRECT_BUFFER);

    /// No usage.
    pub const fn empty() -> Self {
        Self(vk::BufferUsageFlags::empty())
    }
}

impl std::ops::BitOrAssign for BufferUsage {
    fn bitor_assign(&mut self, rhs: Self) {
        self.0 |= rhs.0;
    }
}

impl BitOr for BufferUsage {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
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
