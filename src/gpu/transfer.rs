//! Readback of colour images into host memory.

use super::buffer::{Buffer, BufferMemory, BufferUsage};
use super::commands::Recorder;
use super::context::GpuContext;
use super::format::Format;
use super::image::Image;
use crate::error::Result;

/// A host-visible buffer that receives an image (RGBA8 by default, or a float format).
pub struct Readback {
    buffer: Buffer,
    width: u32,
    height: u32,
    format: Format,
}

impl Readback {
    /// A readback buffer for a `width`×`height` RGBA8 image.
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> Result<Self> {
        Self::of_format(ctx, width, height, Format::Rgba8Unorm)
    }

    /// A readback buffer for a `width`×`height` image of `format` (a colour format).
    pub fn of_format(ctx: &GpuContext, width: u32, height: u32, format: Format) -> Result<Self> {
        let size = u64::from(width) * u64::from(height) * format.texel_bytes();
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
            format,
        })
    }

    /// The format it receives.
    pub fn format(&self) -> Format {
        self.format
    }

    /// The buffer (for frame graphs that import it).
    pub fn buffer(&self) -> &Buffer {
        &self.buffer
    }

    /// Records the copy of `image` and the barrier that makes it visible to the host.
    ///
    /// # Safety
    /// `image` must be in `TRANSFER_SRC_OPTIMAL` when the copy runs. A frame graph's
    /// readback pass ([`crate::render::passes::readback`]) declares it and copies safely.
    pub unsafe fn record(&self, rec: &mut Recorder<'_>, image: &Image) {
        assert_eq!(
            (image.width(), image.height()),
            (self.width, self.height),
            "readback size mismatch"
        );
        // SAFETY: the caller's precondition; the buffer is this readback's, of the image's size.
        unsafe { rec.copy_image_to_buffer(image, &self.buffer) };
        rec.buffer_to_host(&self.buffer);
    }

    /// The texels of an 8-bit readback, row-major and tightly packed, after the submission
    /// finished.
    ///
    /// # Panics
    /// If the readback is not of an 8-bit format: a programming error.
    pub fn rgba8(&self) -> image::RgbaImage {
        assert_eq!(
            self.format.texel_bytes(),
            4,
            "rgba8() of a {:?} readback",
            self.format
        );
        image::RgbaImage::from_raw(self.width, self.height, self.buffer.read().to_vec())
            .expect("readback buffer holds exactly width*height*4 bytes")
    }

    /// The texels of a float readback (RGBA16F or RGBA32F) as `f32`, row-major.
    ///
    /// # Panics
    /// If the readback is not of a float format.
    pub fn rgba_f32(&self) -> Vec<[f32; 4]> {
        let bytes = self.buffer.read();
        match self.format {
            Format::Rgba16Float => bytes
                .chunks_exact(8)
                .map(|t| std::array::from_fn(|c| half::f16::from_ne_bytes([t[2 * c], t[2 * c + 1]]).to_f32()))
                .collect(),
            Format::Rgba32Float => bytes
                .chunks_exact(16)
                .map(|t| {
                    std::array::from_fn(|c| {
                        f32::from_ne_bytes(t[4 * c..4 * c + 4].try_into().expect("4 bytes"))
                    })
                })
                .collect(),
            other => panic!("rgba_f32() of a {other:?} readback"),
        }
    }
}
