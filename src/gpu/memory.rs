//! GPU memory from gpu-allocator: allocation helpers, and blocks that several images share
//! (aliasing).

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};

use super::context::{DeviceShared, GpuContext};
use crate::error::{Error, Result};

pub(crate) fn allocate(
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

pub(crate) fn free(shared: &DeviceShared, allocation: Option<Allocation>) {
    if let Some(allocation) = allocation {
        let mut allocator = shared.allocator.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(e) = allocator.free(allocation) {
            log::error!("freeing GPU memory failed: {e}");
        }
    }
}

/// Memory requirements of an image not yet bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryRequirements {
    /// Bytes.
    pub size: u64,
    /// Required offset alignment.
    pub alignment: u64,
    /// Memory types that can hold it.
    pub memory_type_bits: u32,
}

/// A block of device-local memory several images are bound into (aliasing).
pub struct MemoryBlock {
    shared: Arc<DeviceShared>,
    pub(crate) allocation: Option<Allocation>,
    size: u64,
}

impl MemoryBlock {
    /// Allocates `size` bytes that satisfy every requirement in `fits`.
    pub fn new(ctx: &GpuContext, name: &str, size: u64, fits: &[MemoryRequirements]) -> Result<Arc<Self>> {
        let requirements = vk::MemoryRequirements {
            size,
            alignment: fits.iter().map(|r| r.alignment).max().unwrap_or(1),
            memory_type_bits: fits.iter().fold(u32::MAX, |bits, r| bits & r.memory_type_bits),
        };
        if requirements.memory_type_bits == 0 {
            return Err(Error::Unsupported {
                device: ctx.device_info().name.clone(),
                what: format!("one memory type for all images aliased in `{name}`"),
            });
        }
        let allocation = allocate(&ctx.shared, name, requirements, MemoryLocation::GpuOnly, false)?;
        Ok(Arc::new(Self {
            shared: ctx.shared.clone(),
            allocation: Some(allocation),
            size,
        }))
    }

    /// Size in bytes.
    pub fn size(&self) -> u64 {
        self.size
    }
}

impl Drop for MemoryBlock {
    fn drop(&mut self) {
        free(&self.shared, self.allocation.take());
    }
}
