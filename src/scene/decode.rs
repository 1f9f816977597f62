//! Decoding an image file's bytes into texels for files from strangers: the size is read from
//! the header and charged to the load's budget before a texel is allocated, and a truncated
//! image is refused (unless the load is lenient) rather than filled with grey.

use std::io::Cursor;
use std::sync::Arc;

use super::TexturePixels;
use crate::files::{MemoryBudget, bytes_text};

/// Decodes `bytes` (`format` when the caller knows it, else guessed from the bytes among
/// `allowed`: glTF allows PNG and JPEG, a show also Radiance HDR and OpenEXR) to texels at their precision: 8-bit sources as RGBA8,
/// 16-bit as RGBA16, float as RGBA32F. `name` says which image in warnings (errors are the
/// caller's to place). The decoded size, the RGBA copy and the GPU's copy with its mips are
/// charged to `budget` first.
pub(crate) fn decode_texels(
    bytes: &[u8],
    format: Option<image::ImageFormat>,
    allowed: &[image::ImageFormat],
    name: &str,
    budget: &MemoryBudget,
    lenient: bool,
) -> Result<TexturePixels, String> {
    let format = match format {
        Some(f) => f,
        None => image::guess_format(bytes)
            .ok()
            .filter(|f| allowed.contains(f))
            .ok_or_else(|| {
                let names: Vec<String> = allowed.iter().map(|f| format!("{f:?}")).collect();
                format!(
                    "its bytes are not one of {} (by their signature)",
                    names.join(", ")
                )
            })?,
    };
    if format == image::ImageFormat::Jpeg && !jpeg_is_complete(bytes) {
        let problem = "the JPEG data ends before its end-of-image marker (truncated or corrupt)";
        if !lenient {
            return Err(format!(
                "{problem}; re-export it, or decode what is there with --lenient-images (LoadOptions::lenient_images)"
            ));
        }
        log::warn!("{name}: {problem}; decoding what is there, as lenient loading asks");
    }
    let mut reader = image::ImageReader::with_format(Cursor::new(bytes), format);
    // Allocation is the budget's to bound: the crate's own per-image cap would be a second,
    // silent limit.
    let mut limits = image::Limits::no_limits();
    limits.max_alloc = Some(budget.remaining());
    reader.limits(limits);
    let decoder = reader
        .into_decoder()
        .map_err(|e| format!("its header does not decode: {e}"))?;
    use image::ImageDecoder as _;
    let (width, height) = decoder.dimensions();
    let colour = decoder.color_type();
    if width == 0 || height == 0 {
        return Err(format!("it is {width}x{height}: it holds no texels"));
    }
    let texels = u64::from(width) * u64::from(height);
    let channel_bytes = match colour {
        image::ColorType::Rgb32F | image::ColorType::Rgba32F => 4,
        c if c.bytes_per_pixel() / c.channel_count().max(1) >= 2 => 2,
        _ => 1,
    };
    // A header may claim 2³²-1 on a side: saturate rather than wrap.
    let rgba = texels.saturating_mul(4 * channel_bytes);
    // Decoded as stored, copied to RGBA, then uploaded with a mip chain (a third more).
    let needed = decoder
        .total_bytes()
        .saturating_add(rgba)
        .saturating_add(rgba / 3 * 4);
    budget
        .charge(needed, || {
            format!(
                "decoding it ({width}x{height} {colour:?}, {} as RGBA)",
                bytes_text(rgba)
            )
        })
        .map_err(|e| e.to_string())?;
    let decoded = image::DynamicImage::from_decoder(decoder).map_err(|e| match e {
        image::ImageError::Limits(_) => format!(
            "{width}x{height} {colour:?} needs more memory than the load's budget has left ({})",
            bytes_text(budget.remaining())
        ),
        other => format!("its texels do not decode: {other}"),
    })?;
    Ok(texels_of(decoded))
}

/// A decoded image as texels at its precision.
pub(crate) fn texels_of(decoded: image::DynamicImage) -> TexturePixels {
    use image::ColorType as C;
    match decoded.color() {
        C::Rgb32F | C::Rgba32F => TexturePixels::Rgba32F(Arc::new(decoded.into_rgba32f())),
        C::L16 | C::La16 | C::Rgb16 | C::Rgba16 => TexturePixels::Rgba16(Arc::new(decoded.into_rgba16())),
        _ => TexturePixels::Rgba8(Arc::new(decoded.into_rgba8())),
    }
}

/// The formats a glTF image may be in (core glTF 2.0).
#[cfg(any(feature = "gltf", test))]
pub(crate) const GLTF_FORMATS: &[image::ImageFormat] = &[image::ImageFormat::Png, image::ImageFormat::Jpeg];

/// The formats a show's texture may be in.
pub(crate) const TEXTURE_FORMATS: &[image::ImageFormat] = &[
    image::ImageFormat::Png,
    image::ImageFormat::Jpeg,
    image::ImageFormat::Hdr,
    image::ImageFormat::OpenExr,
];

/// Whether a JPEG's marker structure runs to its end-of-image marker: segments are walked by
/// their lengths, entropy-coded data is scanned to the next marker (`FF` then neither `00` nor
/// a restart marker), so a thumbnail's own end marker inside an APP segment does not count.
pub(crate) fn jpeg_is_complete(bytes: &[u8]) -> bool {
    if !bytes.starts_with(&[0xFF, 0xD8]) {
        return false;
    }
    let mut i = 2;
    loop {
        // Fill bytes before a marker are allowed.
        while bytes.get(i) == Some(&0xFF) && bytes.get(i + 1) == Some(&0xFF) {
            i += 1;
        }
        let (Some(&0xFF), Some(&marker)) = (bytes.get(i), bytes.get(i + 1)) else {
            return false;
        };
        i += 2;
        match marker {
            0xD9 => return true,
            // Standalone markers: restart, TEM.
            0xD0..=0xD7 | 0x01 => continue,
            _ => {}
        }
        let Some(length) = bytes
            .get(i..i + 2)
            .map(|l| usize::from(u16::from_be_bytes([l[0], l[1]])))
        else {
            return false;
        };
        if length < 2 {
            return false;
        }
        i += length;
        if marker == 0xDA {
            // Entropy-coded data up to the next real marker.
            loop {
                match (bytes.get(i), bytes.get(i + 1)) {
                    (Some(&0xFF), Some(&next)) if next != 0x00 && !(0xD0..=0xD7).contains(&next) => break,
                    (Some(_), Some(_)) => i += 1,
                    _ => return false,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jpeg(size: u32) -> Vec<u8> {
        let image =
            image::RgbImage::from_fn(size, size, |x, y| image::Rgb([(x * 7) as u8, (y * 5) as u8, 90]));
        let mut bytes = Vec::new();
        image::DynamicImage::ImageRgb8(image)
            .write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Jpeg)
            .unwrap();
        bytes
    }

    #[test]
    fn a_whole_jpeg_is_complete_and_a_cut_one_is_not() {
        let whole = jpeg(64);
        assert!(jpeg_is_complete(&whole));
        for cut in [whole.len() / 2, whole.len() / 10, whole.len() - 2, 3] {
            assert!(
                !jpeg_is_complete(&whole[..cut]),
                "cut at {cut} of {}",
                whole.len()
            );
        }
    }

    #[test]
    fn truncated_jpegs_are_refused_unless_lenient() {
        let budget = MemoryBudget::new(1 << 30);
        let whole = jpeg(64);
        assert_eq!(
            decode_texels(&whole, None, GLTF_FORMATS, "whole.jpg", &budget, false)
                .unwrap()
                .dimensions(),
            (64, 64)
        );
        for cut in [whole.len() / 2, whole.len() / 10] {
            let e = decode_texels(&whole[..cut], None, GLTF_FORMATS, "cut.jpg", &budget, false).unwrap_err();
            assert!(e.contains("truncated"), "{e}");
        }
        // Lenient: what is there, with a warning.
        assert!(
            decode_texels(
                &whole[..whole.len() / 2],
                None,
                GLTF_FORMATS,
                "cut.jpg",
                &budget,
                true
            )
            .is_ok()
        );
    }

    #[test]
    fn the_budget_is_charged_before_decoding() {
        let whole = jpeg(64);
        let small = MemoryBudget::new(10_000);
        let e = decode_texels(&whole, None, GLTF_FORMATS, "a.jpg", &small, false).unwrap_err();
        assert!(e.contains("decoding it (64x64"), "{e}");
        assert_eq!(small.used(), 0, "a refused image charges nothing");
    }

    #[test]
    fn a_header_claiming_four_billion_squared_is_refused_without_overflow() {
        // A PNG signature and an IHDR of 0xFFFFFFFF × 0xFFFFFFFF, RGBA 16-bit, nothing else.
        let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
        let mut ihdr = b"IHDR".to_vec();
        ihdr.extend_from_slice(&u32::MAX.to_be_bytes());
        ihdr.extend_from_slice(&u32::MAX.to_be_bytes());
        ihdr.extend_from_slice(&[16, 6, 0, 0, 0]);
        png.extend_from_slice(&13u32.to_be_bytes());
        png.extend_from_slice(&ihdr);
        png.extend_from_slice(&crc32fast::hash(&ihdr).to_be_bytes());
        let budget = MemoryBudget::new(1 << 30);
        assert!(decode_texels(&png, None, GLTF_FORMATS, "huge.png", &budget, false).is_err());
        assert_eq!(budget.used(), 0);
    }

    #[test]
    fn gltf_images_are_png_or_jpeg_only() {
        let hdr = {
            let mut bytes = Vec::new();
            image::DynamicImage::ImageRgb32F(image::Rgb32FImage::from_pixel(
                2,
                2,
                image::Rgb([1.0, 2.0, 3.0]),
            ))
            .write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Hdr)
            .unwrap();
            bytes
        };
        let budget = MemoryBudget::new(1 << 30);
        let e = decode_texels(&hdr, None, GLTF_FORMATS, "sky.hdr", &budget, false).unwrap_err();
        assert!(e.contains("Png, Jpeg"), "{e}");
        assert!(decode_texels(&hdr, None, TEXTURE_FORMATS, "sky.hdr", &budget, false).is_ok());
    }

    #[test]
    fn truncated_pngs_are_refused() {
        let image = image::RgbaImage::from_fn(64, 64, |x, y| image::Rgba([x as u8 * 3, y as u8, 7, 255]));
        let mut bytes = Vec::new();
        image::DynamicImage::ImageRgba8(image)
            .write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png)
            .unwrap();
        let budget = MemoryBudget::new(1 << 30);
        for cut in [bytes.len() / 2, bytes.len() - 20] {
            assert!(
                decode_texels(&bytes[..cut], None, GLTF_FORMATS, "cut.png", &budget, false).is_err(),
                "a PNG cut at {cut} of {} decoded",
                bytes.len()
            );
        }
    }
}
