//! Readback of colour images into host memory.

use super::buffer::{Buffer, BufferMemory, BufferUsage};
use super::commands::Recorder;
use super::context::GpuContext;
use super::image::Image;
use crate::error::Result;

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

    /// The buffer (for frame graphs that import it).
    pub fn buffer(&self) -> &Buffer {
        &self.buffer
    }

    /// Records the copy of `image` (which must be in TRANSFER_SRC_OPTIMAL) and the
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
