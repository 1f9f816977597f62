//! Staging uploads and readback of colour images.

use super::commands::{ImageState, Recorder};
use super::context::GpuContext;
use super::memory::{Buffer, BufferMemory, BufferUsage, Format, Image, ImageDesc, ImageUsage};
use crate::error::Result;

/// Uploads an RGBA8 texture with a full or partial mip chain (`levels[0]` is `width`×`height`,
/// each next level half the size, rounded down, at least 1) and leaves it in
/// [`ImageState::FragmentSampled`].
///
/// # Panics
/// If a level's byte length does not match its size.
pub fn upload_texture_rgba8(
    ctx: &GpuContext,
    name: &str,
    width: u32,
    height: u32,
    levels: &[Vec<u8>],
) -> Result<Image> {
    let image = Image::new(
        ctx,
        &ImageDesc {
            name,
            width,
            height,
            format: Format::Rgba8Unorm,
            usage: ImageUsage::SAMPLED | ImageUsage::TRANSFER_DST,
            mip_levels: levels.len() as u32,
        },
    )?;
    let mut offsets = Vec::with_capacity(levels.len());
    let mut staging_bytes = Vec::new();
    for (level, bytes) in levels.iter().enumerate() {
        let (w, h) = ((width >> level).max(1), (height >> level).max(1));
        assert_eq!(
            bytes.len(),
            (w * h * 4) as usize,
            "mip level {level} of `{name}` has the wrong size"
        );
        offsets.push(staging_bytes.len() as u64);
        staging_bytes.extend_from_slice(bytes);
    }
    let staging = Buffer::with_data(
        ctx,
        &format!("{name} staging"),
        &staging_bytes,
        BufferUsage::TRANSFER_SRC,
    )?;
    ctx.submit_and_wait(&format!("upload {name}"), |rec| {
        rec.transition(&image, ImageState::Undefined, ImageState::TransferDst);
        for (level, &offset) in offsets.iter().enumerate() {
            rec.copy_buffer_to_image(&staging, offset, &image, level as u32);
        }
        rec.transition(&image, ImageState::TransferDst, ImageState::FragmentSampled);
        Ok(())
    })?;
    Ok(image)
}

/// A host-visible buffer that receives an RGBA8 image.
pub struct Readback {
    buffer: Buffer,
    width: u32,
    height: u32,
}

impl Readback {
    /// A readback buffer for a `width`×`height` RGBA8 image.
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Result<Self> {
        let size = u64::from(width) * u64::from(height) * 4;
        let buffer = Buffer::new(
            ctx,
            "readback",
            size,
            BufferUsage::TRANSFER_DST,
            BufferMemory::Readback,
        )?;
        Ok(Self {
            buffer,
            width,
            height,
        })
    }

    /// Records the copy of `image` (which must be in [`ImageState::TransferSrc`]) and the
    /// barrier that makes it visible to the host.
    pub fn record(&self, rec: &mut Recorder<'_>, image: &Image) {
        assert_eq!(
            (image.width(), image.height()),
            (self.width, self.height),
            "readback size mismatch"
        );
        rec.copy_image_to_buffer(image, &self.buffer);
        rec.buffer_to_host(&self.buffer);
    }

    /// The texels, row-major and tightly packed, after the submission finished.
    pub fn rgba8(&self) -> image::RgbaImage {
        image::RgbaImage::from_raw(self.width, self.height, self.buffer.read().to_vec())
            .expect("readback buffer holds exactly width*height*4 bytes")
    }
}
