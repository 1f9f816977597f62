//! Descriptor sets: long-lived ones in a pool of their own ([`DescriptorSet`], e.g. a
//! material's textures), and per-frame ones from a [`DescriptorArena`] that is reset once the
//! frame that used them has finished (the frame graph's cache owns one).

use std::cell::RefCell;
use std::sync::Arc;

use ash::vk;

use super::buffer::Buffer;
use super::context::{DeviceShared, GpuContext};
use super::image::Image;
use super::layout::{BindingKind, Pipeline, SetLayout};
use super::sampler::Sampler;
use crate::error::{Result, vk_error};

/// What one binding of a descriptor set points at.
pub enum Descriptor<'a> {
    /// A uniform buffer (whole).
    Uniform(&'a Buffer),
    /// A storage buffer (whole).
    Storage(&'a Buffer),
    /// A texture (every level) in SHADER_READ_ONLY_OPTIMAL, and its sampler.
    Texture(&'a Image, &'a Sampler),
    /// One mip level of a texture in SHADER_READ_ONLY_OPTIMAL, and its sampler.
    TextureLevel(&'a Image, u32, &'a Sampler),
    /// One mip level of an image in GENERAL layout, for storage access.
    StorageLevel(&'a Image, u32),
}

/// A descriptor set that can be bound: a [`DescriptorSet`] or one from a
/// [`DescriptorArena`].
pub trait BindableSet {
    /// The `VkDescriptorSet`.
    #[doc(hidden)]
    fn raw_set(&self) -> vk::DescriptorSet;
}

/// One descriptor set of a pipeline, in a pool of its own sized exactly for it; it lives as
/// long as the value does.
pub struct DescriptorSet {
    shared: Arc<DeviceShared>,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
}

impl BindableSet for DescriptorSet {
    fn raw_set(&self) -> vk::DescriptorSet {
        self.set
    }
}

/// A descriptor set from a [`DescriptorArena`], valid until the arena is reset.
#[derive(Debug, Clone, Copy)]
pub struct FrameSet {
    set: vk::DescriptorSet,
}

impl BindableSet for FrameSet {
    fn raw_set(&self) -> vk::DescriptorSet {
        self.set
    }
}

fn pool_sizes(layout: &SetLayout, count: u32) -> Vec<vk::DescriptorPoolSize> {
    [
        BindingKind::UniformBuffer,
        BindingKind::StorageBuffer,
        BindingKind::SampledTexture,
        BindingKind::StorageImage,
    ]
    .into_iter()
    .filter_map(|kind| {
        let n = layout.bindings.iter().filter(|&&b| b == kind).count() as u32;
        (n > 0).then_some(vk::DescriptorPoolSize {
            ty: kind.vk(),
            descriptor_count: n * count,
        })
    })
    .collect()
}

impl DescriptorSet {
    /// Allocates and writes set `index` of `pipeline`; `descriptors[i]` fills binding `i`.
    ///
    /// # Panics
    /// If the descriptors do not match the set's bindings: a programming error.
    pub fn new(
        ctx: &GpuContext,
        pipeline: &impl Pipeline,
        index: u32,
        descriptors: &[Descriptor<'_>],
    ) -> Result<Self> {
        let layout = pipeline.layout().set(index);
        let device = &ctx.shared.device;
        let sizes = pool_sizes(layout, 1);
        let pool_info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(1)
            .pool_sizes(&sizes);
        // SAFETY: valid device and create info.
        let pool = unsafe { device.create_descriptor_pool(&pool_info, None) }
            .map_err(vk_error("vkCreateDescriptorPool"))?;
        let mut this = Self {
            shared: ctx.shared.clone(),
            pool,
            set: vk::DescriptorSet::null(),
        };
        let layouts = [layout.raw];
        let alloc = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        this.set = unsafe { device.allocate_descriptor_sets(&alloc) }
            .map_err(vk_error("vkAllocateDescriptorSets"))?[0];
        write_set(&ctx.shared, this.set, layout, descriptors);
        Ok(this)
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: no submission using the set is pending; destroying the pool frees the set.
        unsafe { self.shared.device.destroy_descriptor_pool(self.pool, None) };
    }
}

/// Sets per pool of an arena; a pool holds this many of each binding kind per set too.
const ARENA_POOL_SETS: u32 = 64;
const ARENA_POOL_DESCRIPTORS: u32 = 8 * ARENA_POOL_SETS;

/// Per-frame descriptor sets, allocated from pools that grow as needed and are reset
/// together when the frame that used them has finished.
pub struct DescriptorArena {
    shared: Arc<DeviceShared>,
    pools: RefCell<Vec<vk::DescriptorPool>>,
    /// The pool allocations go to; earlier ones are full.
    current: RefCell<usize>,
}

impl DescriptorArena {
    /// An empty arena; pools are made on first use.
    pub fn new(ctx: &GpuContext) -> Self {
        Self {
            shared: ctx.shared.clone(),
            pools: RefCell::new(Vec::new()),
            current: RefCell::new(0),
        }
    }

    fn new_pool(&self) -> Result<vk::DescriptorPool> {
        let sizes = [
            BindingKind::UniformBuffer,
            BindingKind::StorageBuffer,
            BindingKind::SampledTexture,
            BindingKind::StorageImage,
        ]
        .map(|kind| vk::DescriptorPoolSize {
            ty: kind.vk(),
            descriptor_count: ARENA_POOL_DESCRIPTORS,
        });
        let info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(ARENA_POOL_SETS)
            .pool_sizes(&sizes);
        // SAFETY: valid device and create info.
        unsafe { self.shared.device.create_descriptor_pool(&info, None) }
            .map_err(vk_error("vkCreateDescriptorPool"))
    }

    /// Allocates and writes set `index` of `pipeline`, valid until [`reset`](Self::reset).
    ///
    /// # Panics
    /// If the descriptors do not match the set's bindings: a programming error.
    pub fn allocate(
        &self,
        pipeline: &impl Pipeline,
        index: u32,
        descriptors: &[Descriptor<'_>],
    ) -> Result<FrameSet> {
        let layout = pipeline.layout().set(index);
        let layouts = [layout.raw];
        loop {
            let mut pools = self.pools.borrow_mut();
            let mut current = self.current.borrow_mut();
            if *current == pools.len() {
                pools.push(self.new_pool()?);
            }
            let alloc = vk::DescriptorSetAllocateInfo::default()
                .descriptor_pool(pools[*current])
                .set_layouts(&layouts);
            // SAFETY: the pool belongs to this device; a full pool answers with an error.
            match unsafe { self.shared.device.allocate_descriptor_sets(&alloc) } {
                Ok(sets) => {
                    write_set(&self.shared, sets[0], layout, descriptors);
                    return Ok(FrameSet { set: sets[0] });
                }
                Err(vk::Result::ERROR_OUT_OF_POOL_MEMORY | vk::Result::ERROR_FRAGMENTED_POOL) => {
                    *current += 1
                }
                Err(e) => return Err(vk_error("vkAllocateDescriptorSets")(e)),
            }
        }
    }

    /// Frees every set handed out, keeping the pools. Call only once no submission that uses
    /// them is pending.
    pub fn reset(&mut self) -> Result<()> {
        for &pool in self.pools.get_mut().iter() {
            // SAFETY: the caller guarantees no pending submission uses the pool's sets.
            unsafe {
                self.shared
                    .device
                    .reset_descriptor_pool(pool, vk::DescriptorPoolResetFlags::empty())
            }
            .map_err(vk_error("vkResetDescriptorPool"))?;
        }
        *self.current.get_mut() = 0;
        Ok(())
    }

    /// Pools made so far (each holds up to 64 sets).
    pub fn pools(&self) -> usize {
        self.pools.borrow().len()
    }
}

impl Drop for DescriptorArena {
    fn drop(&mut self) {
        for &pool in self.pools.get_mut().iter() {
            // SAFETY: the arena's owner outlives the submissions using its sets.
            unsafe { self.shared.device.destroy_descriptor_pool(pool, None) };
        }
    }
}

/// Writes `descriptors` into `set` of `layout`.
///
/// # Panics
/// If the descriptors do not match the layout's bindings.
fn write_set(
    shared: &DeviceShared,
    set: vk::DescriptorSet,
    layout: &SetLayout,
    descriptors: &[Descriptor<'_>],
) {
    assert_eq!(
        descriptors.len(),
        layout.bindings.len(),
        "one descriptor per binding of the set"
    );
    let buffer_infos: Vec<Vec<vk::DescriptorBufferInfo>> = descriptors
        .iter()
        .map(|d| match d {
            Descriptor::Uniform(b) | Descriptor::Storage(b) => vec![vk::DescriptorBufferInfo {
                buffer: b.raw,
                offset: 0,
                range: vk::WHOLE_SIZE,
            }],
            _ => vec![],
        })
        .collect();
    let image_infos: Vec<Vec<vk::DescriptorImageInfo>> = descriptors
        .iter()
        .map(|d| {
            let sampled = |sampler: &Sampler, image_view| vk::DescriptorImageInfo {
                sampler: sampler.raw,
                image_view,
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            };
            match d {
                Descriptor::Texture(image, sampler) => vec![sampled(sampler, image.view)],
                Descriptor::TextureLevel(image, level, sampler) => {
                    vec![sampled(sampler, image.level_view(*level))]
                }
                Descriptor::StorageLevel(image, level) => vec![vk::DescriptorImageInfo {
                    sampler: vk::Sampler::null(),
                    image_view: image.storage_level_view(*level),
                    image_layout: vk::ImageLayout::GENERAL,
                }],
                Descriptor::Uniform(_) | Descriptor::Storage(_) => vec![],
            }
        })
        .collect();
    let writes: Vec<_> = descriptors
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let kind = layout.bindings[i];
            let write = vk::WriteDescriptorSet::default()
                .dst_set(set)
                .dst_binding(i as u32)
                .descriptor_type(kind.vk());
            match (d, kind) {
                (Descriptor::Uniform(_), BindingKind::UniformBuffer)
                | (Descriptor::Storage(_), BindingKind::StorageBuffer) => write.buffer_info(&buffer_infos[i]),
                (Descriptor::Texture(..) | Descriptor::TextureLevel(..), BindingKind::SampledTexture)
                | (Descriptor::StorageLevel(..), BindingKind::StorageImage) => {
                    write.image_info(&image_infos[i])
                }
                _ => panic!("descriptor {i} does not match the set's binding kind {kind:?}"),
            }
        })
        .collect();
    // SAFETY: the writes point at live infos and match the layout's bindings.
    unsafe { shared.device.update_descriptor_sets(&writes, &[]) };
}
