//! Images (1D, 2D, 3D, cube, arrays) with their views, memory of their own or a place in a
//! shared block. Each destroys itself in `Drop`.

use std::ops::BitOr;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::Allocation;

use super::context::{DeviceShared, GpuContext};
use super::format::Format;
use super::memory::{MemoryBlock, MemoryRequirements, allocate, free};
use crate::error::{Error, Result, vk_error};

/// What an image is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct ImageUsage(pub(crate) vk::ImageUsageFlags);

impl ImageUsage {
    /// Sampled in shaders.
    pub const SAMPLED: Self = Self(vk::ImageUsageFlags::SAMPLED);
    /// Storage image.
    pub const STORAGE: Self = Self(vk::ImageUsageFlags::STORAGE);
    /// Colour attachment.
    pub const COLOUR_ATTACHMENT: Self = Self(vk::ImageUsageFlags::COLOR_ATTACHMENT);
    /// Depth-stencil attachment.
    pub const DEPTH_STENCIL_ATTACHMENT: Self = Self(vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT);
    /// Copy or blit source.
    pub const TRANSFER_SRC: Self = Self(vk::ImageUsageFlags::TRANSFER_SRC);
    /// Copy or blit destination.
    pub const TRANSFER_DST: Self = Self(vk::ImageUsageFlags::TRANSFER_DST);

    /// No usage.
    pub const fn empty() -> Self {
        Self(vk::ImageUsageFlags::empty())
    }

    /// Whether every usage in `other` is in `self`.
    pub fn contains(self, other: Self) -> bool {
        self.0.contains(other.0)
    }
}

impl BitOr for ImageUsage {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

impl std::ops::BitOrAssign for ImageUsage {
    fn bitor_assign(&mut self, rhs: Self) {
        self.0 |= rhs.0;
    }
}

/// Describes a 2D image (or 2D array).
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
    /// Array layers (1 for a plain image; 6 for a cube map).
    pub layers: u32,
    /// 1D, 2D, 3D or cube.
    pub dimension: ImageDimension,
    /// Depth in texels (3D images; 1 otherwise).
    pub depth: u32,
}

/// The shape of an image's texel grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ImageDimension {
    /// A row of texels (`height` 1), sampled with `sampler1D`/`sampler1DArray`.
    D1,
    /// A 2D grid, sampled with `sampler2D`/`sampler2DArray`.
    D2,
    /// A 3D grid of `depth` slices, sampled with `sampler3D`.
    D3,
    /// Six square faces (layers +X, −X, +Y, −Y, +Z, −Z), sampled with `samplerCube`.
    Cube,
}

enum ImageMemory {
    None,
    /// An image someone else created and owns (an engine's, a swapchain's): lightshow made
    /// only its views, and destroys only those.
    Borrowed,
    Own(Allocation),
    /// Bound into a shared block, kept alive while the image is.
    Shared {
        _block: Arc<MemoryBlock>,
    },
}

/// A 2D `VkImage` with its memory, a view of all its levels and a view per level.
pub struct Image {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::Image,
    pub(crate) view: vk::ImageView,
    level_views: Vec<vk::ImageView>,
    storage_views: Vec<vk::ImageView>,
    /// For layered attachment images: a 2D view of each (level, layer), level-major.
    layer_views: Vec<vk::ImageView>,
    usage: ImageUsage,
    memory: ImageMemory,
    pub(crate) aspect: vk::ImageAspectFlags,
    format: Format,
    width: u32,
    height: u32,
    mip_levels: u32,
    layers: u32,
    dimension: ImageDimension,
    depth: u32,
}

impl Image {
    /// Creates an image with memory of its own. Sizes are checked against the device limit.
    pub fn new(ctx: &GpuContext, desc: &ImageDesc<'_>) -> Result<Self> {
        let mut image = Self::new_unbound(ctx, desc)?;
        let allocation = allocate(
            &image.shared,
            desc.name,
            image.vk_requirements(),
            MemoryLocation::GpuOnly,
            false,
        )?;
        // SAFETY: fresh, suitably sized memory from this device.
        unsafe {
            image
                .shared
                .device
                .bind_image_memory(image.raw, allocation.memory(), allocation.offset())
        }
        .map_err(vk_error("vkBindImageMemory"))?;
        image.memory = ImageMemory::Own(allocation);
        image.create_views()?;
        Ok(image)
    }

    /// Creates an image bound at `offset` into `block`, which other images may share at
    /// overlapping offsets (their contents are then undefined after each other's use).
    pub fn new_in_block(
        ctx: &GpuContext,
        desc: &ImageDesc<'_>,
        block: &Arc<MemoryBlock>,
        offset: u64,
    ) -> Result<Self> {
        let mut image = Self::new_unbound(ctx, desc)?;
        let requirements = image.requirements();
        assert!(
            offset % requirements.alignment == 0 && offset + requirements.size <= block.size(),
            "image `{}` does not fit its memory block at offset {offset}",
            desc.name
        );
        let allocation = block
            .allocation
            .as_ref()
            .expect("a live block has its allocation");
        // SAFETY: the range lies inside the block and meets the image's alignment.
        unsafe {
            image.shared.device.bind_image_memory(
                image.raw,
                allocation.memory(),
                allocation.offset() + offset,
            )
        }
        .map_err(vk_error("vkBindImageMemory"))?;
        image.memory = ImageMemory::Shared {
            _block: block.clone(),
        };
        image.create_views()?;
        Ok(image)
    }

    /// Wraps an image someone else created, bound and owns — an engine's render target, a
    /// swapchain image — so that the frame graph can import it. lightshow creates views of
    /// it and destroys only those; the image itself is never destroyed here.
    ///
    /// # Safety
    ///
    /// `raw` must be a live image of `ctx`'s device, with memory bound, created with exactly
    /// `desc`'s format, size, levels, layers, dimension and (at least) usage, and it must
    /// outlive the returned value and every frame that uses it.
    pub unsafe fn from_raw(ctx: &GpuContext, raw: vk::Image, desc: &ImageDesc<'_>) -> Result<Self> {
        ctx.check_image_size(desc.width, desc.height)?;
        desc.format.vk(ctx)?;
        // SAFETY: as the caller promises.
        unsafe { Self::from_raw_shared(&ctx.shared, raw, desc) }
    }

    /// [`Image::from_raw`] on the device itself (for swapchain images).
    ///
    /// # Safety
    ///
    /// As [`Image::from_raw`].
    pub(crate) unsafe fn from_raw_shared(
        shared: &Arc<DeviceShared>,
        raw: vk::Image,
        desc: &ImageDesc<'_>,
    ) -> Result<Self> {
        shared.set_name(raw, desc.name);
        let mut image = Self::described(shared, raw, desc, ImageMemory::Borrowed, desc.depth);
        image.create_views()?;
        Ok(image)
    }

    /// Whether the image belongs to someone else ([`Image::from_raw`]).
    pub fn is_borrowed(&self) -> bool {
        matches!(self.memory, ImageMemory::Borrowed)
    }

    /// The memory an image of `desc` needs, without keeping it (for planning aliasing).
    pub fn requirements_for(ctx: &GpuContext, desc: &ImageDesc<'_>) -> Result<MemoryRequirements> {
        Ok(Self::new_unbound(ctx, desc)?.requirements())
    }

    fn new_unbound(ctx: &GpuContext, desc: &ImageDesc<'_>) -> Result<Self> {
        ctx.check_image_size(desc.width, desc.height)?;
        let format = desc.format.vk(ctx)?;
        let invalid = |reason: String| Error::InvalidSize {
            width: desc.width,
            height: desc.height,
            reason,
        };
        let (image_type, depth, cube) = match desc.dimension {
            ImageDimension::D1 if desc.height != 1 => {
                return Err(invalid(format!("1D image `{}` must be 1 texel high", desc.name)));
            }
            ImageDimension::D1 => (vk::ImageType::TYPE_1D, 1, false),
            ImageDimension::D2 => (vk::ImageType::TYPE_2D, 1, false),
            ImageDimension::D3 => {
                let limit = ctx.capabilities().max_image_dimension_3d;
                if desc.depth == 0 || desc.width.max(desc.height).max(desc.depth) > limit {
                    return Err(invalid(format!(
                        "3D image `{}` has depth {} (limit maxImageDimension3D = {limit} on every side)",
                        desc.name, desc.depth
                    )));
                }
                (vk::ImageType::TYPE_3D, desc.depth, false)
            }
            ImageDimension::Cube if desc.width != desc.height || desc.layers != 6 => {
                return Err(invalid(format!("cube map `{}` needs 6 square faces", desc.name)));
            }
            ImageDimension::Cube => (vk::ImageType::TYPE_2D, 1, true),
        };
        let mut flags = if Self::srgb_storage(desc.format, desc.usage) {
            // Storage through a UNORM view of the same texels.
            vk::ImageCreateFlags::MUTABLE_FORMAT | vk::ImageCreateFlags::EXTENDED_USAGE
        } else {
            vk::ImageCreateFlags::empty()
        };
        if cube {
            flags |= vk::ImageCreateFlags::CUBE_COMPATIBLE;
        }
        let info = vk::ImageCreateInfo::default()
            .image_type(image_type)
            .format(format)
            .extent(vk::Extent3D {
                width: desc.width,
                height: desc.height,
                depth,
            })
            .mip_levels(desc.mip_levels.max(1))
            .array_layers(desc.layers.max(1))
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage.0)
            .flags(flags)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw =
            unsafe { ctx.shared.device.create_image(&info, None) }.map_err(vk_error("vkCreateImage"))?;
        ctx.shared.set_name(raw, desc.name);
        Ok(Self::described(&ctx.shared, raw, desc, ImageMemory::None, depth))
    }

    /// The wrapper of `raw`, described by `desc`, with no views yet.
    fn described(
        shared: &Arc<DeviceShared>,
        raw: vk::Image,
        desc: &ImageDesc<'_>,
        memory: ImageMemory,
        depth: u32,
    ) -> Self {
        Self {
            shared: shared.clone(),
            raw,
            view: vk::ImageView::null(),
            level_views: Vec::new(),
            storage_views: Vec::new(),
            layer_views: Vec::new(),
            usage: desc.usage,
            memory,
            aspect: desc.format.aspect(),
            format: desc.format,
            width: desc.width,
            height: desc.height,
            mip_levels: desc.mip_levels.max(1),
            layers: desc.layers.max(1),
            dimension: desc.dimension,
            depth: depth.max(1),
        }
    }

    fn vk_requirements(&self) -> vk::MemoryRequirements {
        // SAFETY: `raw` is a live image of this device.
        unsafe { self.shared.device.get_image_memory_requirements(self.raw) }
    }

    /// The image's memory requirements.
    pub fn requirements(&self) -> MemoryRequirements {
        let r = self.vk_requirements();
        MemoryRequirements {
            size: r.size,
            alignment: r.alignment,
            memory_type_bits: r.memory_type_bits,
        }
    }

    fn srgb_storage(format: Format, usage: ImageUsage) -> bool {
        format == Format::Rgba8Srgb && usage.contains(ImageUsage::STORAGE)
    }

    /// A view of levels `base_mip_level..+level_count` of every layer, or of one `layer` (a
    /// 2D view, for rendering into it).
    fn make_view(
        &self,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        base_mip_level: u32,
        level_count: u32,
        layer: Option<u32>,
    ) -> Result<vk::ImageView> {
        let view_type = match (self.dimension, self.layers > 1 && layer.is_none()) {
            (ImageDimension::D1, false) => vk::ImageViewType::TYPE_1D,
            (ImageDimension::D1, true) => vk::ImageViewType::TYPE_1D_ARRAY,
            (ImageDimension::D2 | ImageDimension::Cube, false) => vk::ImageViewType::TYPE_2D,
            (ImageDimension::D2, true) => vk::ImageViewType::TYPE_2D_ARRAY,
            (ImageDimension::D3, _) => vk::ImageViewType::TYPE_3D,
            (ImageDimension::Cube, true) => vk::ImageViewType::CUBE,
        };
        let (base_array_layer, layer_count) = layer.map_or((0, self.layers), |l| (l, 1));
        let mut usage_info = vk::ImageViewUsageCreateInfo::default().usage(usage);
        let info = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(view_type)
            .format(format)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: self.aspect,
                base_mip_level,
                level_count,
                base_array_layer,
                layer_count,
            })
            .push_next(&mut usage_info);
        // SAFETY: the image is bound to memory; the range is inside it; the usage is a subset
        // of the image's.
        unsafe { self.shared.device.create_image_view(&info, None) }.map_err(vk_error("vkCreateImageView"))
    }

    /// Creates the views; each is stored as soon as it exists, so `Drop` cleans up after a
    /// failure part-way.
    fn create_views(&mut self) -> Result<()> {
        // An image only copied to and from (a transfer-only transient) has no views: Vulkan
        // allows a view only of an image some view usage names.
        let view_usages = vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::STORAGE
            | vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
            | vk::ImageUsageFlags::INPUT_ATTACHMENT;
        if !self.usage.0.intersects(view_usages) {
            return Ok(());
        }
        let format = self.format_vk();
        let srgb_storage = Self::srgb_storage(self.format, self.usage);
        // An sRGB view must not claim the storage usage its format lacks.
        let usage = if srgb_storage {
            self.usage.0 & !vk::ImageUsageFlags::STORAGE
        } else {
            self.usage.0
        };
        self.view = self.make_view(format, usage, 0, self.mip_levels, None)?;
        if self.mip_levels > 1 {
            for level in 0..self.mip_levels {
                let view = self.make_view(format, usage, level, 1, None)?;
                self.level_views.push(view);
            }
        }
        if srgb_storage {
            for level in 0..self.mip_levels {
                let view = self.make_view(
                    vk::Format::R8G8B8A8_UNORM,
                    vk::ImageUsageFlags::STORAGE,
                    level,
                    1,
                    None,
                )?;
                self.storage_views.push(view);
            }
        }
        let attachment =
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT;
        if self.layers > 1 && self.usage.0.intersects(attachment) {
            for level in 0..self.mip_levels {
                for layer in 0..self.layers {
                    let view = self.make_view(format, usage, level, 1, Some(layer))?;
                    self.layer_views.push(view);
                }
            }
        }
        Ok(())
    }

    fn format_vk(&self) -> vk::Format {
        self.format.vk_colour().unwrap_or_else(|| {
            self.shared
                .info
                .capabilities
                .depth_stencil_format
                .expect("checked at creation")
        })
    }

    /// The view to render into `layer` of mip `level`.
    pub(crate) fn attachment_view(&self, level: u32, layer: u32) -> vk::ImageView {
        if self.layers > 1 {
            self.layer_views[(level * self.layers + layer) as usize]
        } else {
            self.level_view(level)
        }
    }

    /// The view of one mip level (every layer).
    pub(crate) fn level_view(&self, level: u32) -> vk::ImageView {
        if self.mip_levels == 1 {
            self.view
        } else {
            self.level_views[level as usize]
        }
    }

    /// The view of one mip level for storage: the level view, or for sRGB images (which
    /// cannot be storage images) a UNORM view of the same texels, which shaders encode to
    /// sRGB themselves.
    pub(crate) fn storage_level_view(&self, level: u32) -> vk::ImageView {
        match self.storage_views.get(level as usize) {
            Some(&view) => view,
            None => self.level_view(level),
        }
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

    /// Number of array layers.
    pub fn layers(&self) -> u32 {
        self.layers
    }

    /// The usage it was created with.
    pub fn usage(&self) -> ImageUsage {
        self.usage
    }

    /// Its format.
    pub fn format(&self) -> Format {
        self.format
    }

    /// 1D, 2D, 3D or cube.
    pub fn dimension(&self) -> ImageDimension {
        self.dimension
    }

    /// Depth in texels (1 unless 3D).
    pub fn depth(&self) -> u32 {
        self.depth
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: submissions are waited on before their resources can be dropped.
        unsafe {
            for &view in self
                .level_views
                .iter()
                .chain(&self.storage_views)
                .chain(&self.layer_views)
                .chain([&self.view])
            {
                if view != vk::ImageView::null() {
                    self.shared.device.destroy_image_view(view, None);
                }
            }
            if !matches!(self.memory, ImageMemory::Borrowed) {
                self.shared.device.destroy_image(self.raw, None);
            }
        }
        if let ImageMemory::Own(allocation) = std::mem::replace(&mut self.memory, ImageMemory::None) {
            free(&self.shared, Some(allocation));
        }
    }
}
