use std::sync::Arc;

/// The sampler a texture gets unless it names one: trilinear, repeating, anisotropic up to 16
/// where the device can (renderers may cap the anisotropy).
pub const DEFAULT_SAMPLER: crate::sampling::SamplerDesc =
    crate::sampling::SamplerDesc::TRILINEAR.with_anisotropy(16.0);

/// How a texture's stored values relate to light.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureEncoding {
    /// sRGB-encoded colour (photographs, painted colour maps): decoded to linear light by the
    /// sampler.
    Srgb,
    /// Values used as stored: data maps (normals, heights, gloss, light maps) and colours
    /// given in linear light.
    Linear,
}

/// What a texture is for; it decides the encoding when loading from a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureRole {
    /// Colour (base colour, light map, emission): sRGB.
    Colour,
    /// Data (normals, heights, gloss): linear.
    Data,
}

impl TextureRole {
    /// The encoding a file in this role is read with.
    pub fn encoding(self) -> TextureEncoding {
        match self {
            Self::Colour => TextureEncoding::Srgb,
            Self::Data => TextureEncoding::Linear,
        }
    }
}

/// Texels at the precision of their source, shared: cloning a scene (posing a model, a
/// sequence's frames) copies no texels.
#[derive(Debug, Clone, PartialEq)]
pub enum TexturePixels {
    /// 8 bits per channel.
    Rgba8(Arc<image::RgbaImage>),
    /// 16 bits per channel (UNORM).
    Rgba16(Arc<image::ImageBuffer<image::Rgba<u16>, Vec<u16>>>),
    /// 32-bit float per channel (HDR).
    Rgba32F(Arc<image::Rgba32FImage>),
}

impl TexturePixels {
    /// Width and height.
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            Self::Rgba8(i) => i.dimensions(),
            Self::Rgba16(i) => i.dimensions(),
            Self::Rgba32F(i) => i.dimensions(),
        }
    }

    /// Bytes per texel (4 channels of 1, 2 or 4 bytes).
    pub fn texel_bytes(&self) -> usize {
        match self {
            Self::Rgba8(_) => 4,
            Self::Rgba16(_) => 8,
            Self::Rgba32F(_) => 16,
        }
    }

    /// The texels rounded to 8 bits (for previews and 8-bit paths).
    pub fn to_rgba8(&self) -> image::RgbaImage {
        match self {
            Self::Rgba8(i) => (**i).clone(),
            Self::Rgba16(i) => image::DynamicImage::ImageRgba16((**i).clone()).to_rgba8(),
            Self::Rgba32F(i) => image::DynamicImage::ImageRgba32F((**i).clone()).to_rgba8(),
        }
    }
}

/// An image in memory, the source of one texture.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// Name (shown in debug tools and error messages).
    pub name: String,
    /// Texels.
    pub pixels: TexturePixels,
    /// How the texels are encoded (float sources are always linear).
    pub encoding: TextureEncoding,
    /// How it is sampled: each texture has its own sampler, as in glTF.
    pub sampler: crate::sampling::SamplerDesc,
}

impl Texture {
    /// An 8-bit texture.
    pub fn rgba8(name: &str, image: image::RgbaImage, encoding: TextureEncoding) -> Self {
        Self {
            name: name.to_string(),
            pixels: TexturePixels::Rgba8(Arc::new(image)),
            encoding,
            sampler: DEFAULT_SAMPLER,
        }
    }

    /// The same texture sampled through `sampler`.
    pub fn with_sampler(self, sampler: crate::sampling::SamplerDesc) -> Self {
        Self { sampler, ..self }
    }
}

/// A `size`×`size` checkerboard of `squares`×`squares` cells in two sRGB colours.
pub fn checker_texture(name: &str, size: u32, squares: u32, a: [u8; 4], b: [u8; 4]) -> Texture {
    let cell = (size / squares.max(1)).max(1);
    let image = image::RgbaImage::from_fn(size, size, |x, y| {
        image::Rgba(if ((x / cell) + (y / cell)) % 2 == 0 { a } else { b })
    });
    Texture::rgba8(name, image, TextureEncoding::Srgb)
}

/// Loads a PNG, JPEG or Radiance HDR file as a texture in `role`'s encoding, keeping its
/// precision: 8-bit sources as RGBA8, 16-bit as RGBA16, float (HDR) as RGBA32F (always
/// linear). The file must be regular; it is decoded within the default memory budget and
/// refused when truncated.
pub fn load_texture(path: &std::path::Path, role: TextureRole) -> crate::Result<Texture> {
    let options = crate::files::LoadOptions::default();
    let budget = crate::files::MemoryBudget::new(options.max_memory);
    load_texture_within(path, role, &budget, options.lenient_images)
}

/// [`load_texture`] under `options`: its memory budget, and whether truncated images decode
/// as far as they go.
pub fn load_texture_with(
    path: &std::path::Path,
    role: TextureRole,
    options: &crate::files::LoadOptions,
) -> crate::Result<Texture> {
    let budget = crate::files::MemoryBudget::new(options.max_memory);
    load_texture_within(path, role, &budget, options.lenient_images)
}

/// [`load_texture`] charging `budget`, with truncated images decoded as far as they go when
/// `lenient`.
pub fn load_texture_within(
    path: &std::path::Path,
    role: TextureRole,
    budget: &crate::files::MemoryBudget,
    lenient: bool,
) -> crate::Result<Texture> {
    let bytes = crate::files::read_regular(
        path,
        budget.remaining(),
        "what is left of the load's memory budget",
    )?;
    budget.charge(bytes.len() as u64, || format!("{}'s bytes", path.display()))?;
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let pixels = super::decode::decode_texels(
        &bytes,
        None,
        super::decode::TEXTURE_FORMATS,
        &name,
        budget,
        lenient,
    )
    .map_err(|problem| crate::Error::TextureDecode {
        path: path.to_path_buf(),
        problem,
    })?;
    let encoding = match pixels {
        TexturePixels::Rgba32F(_) => TextureEncoding::Linear,
        _ => role.encoding(),
    };
    Ok(Texture {
        name,
        pixels,
        encoding,
        sampler: DEFAULT_SAMPLER,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("lightshow-texture-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn loads_png_and_jpeg_in_the_role_encoding() {
        let dir = scratch("ok");
        let source =
            image::RgbaImage::from_fn(8, 4, |x, y| image::Rgba([(x * 30) as u8, (y * 60) as u8, 7, 255]));
        let png = dir.join("colour.png");
        source.save(&png).unwrap();
        let loaded = load_texture(&png, TextureRole::Colour).unwrap();
        assert_eq!(
            (loaded.pixels.clone(), loaded.encoding, loaded.name.as_str()),
            (
                TexturePixels::Rgba8(Arc::new(source.clone())),
                TextureEncoding::Srgb,
                "colour.png"
            )
        );
        assert_eq!(
            load_texture(&png, TextureRole::Data).unwrap().encoding,
            TextureEncoding::Linear
        );
        let jpeg = dir.join("photo.jpg");
        image::DynamicImage::ImageRgba8(source)
            .to_rgb8()
            .save(&jpeg)
            .unwrap();
        assert_eq!(
            load_texture(&jpeg, TextureRole::Colour)
                .unwrap()
                .pixels
                .dimensions(),
            (8, 4)
        );
        let wide = dir.join("wide.png");
        image::ImageBuffer::<image::Rgba<u16>, _>::from_pixel(2, 2, image::Rgba([65535, 32768, 0, 65535]))
            .save(&wide)
            .unwrap();
        match load_texture(&wide, TextureRole::Colour).unwrap().pixels {
            TexturePixels::Rgba16(p) => assert_eq!(p.get_pixel(0, 0).0, [65535, 32768, 0, 65535]),
            other => panic!("a 16-bit PNG loaded as {other:?}"),
        }
        let hdr = dir.join("sky.hdr");
        image::Rgb32FImage::from_pixel(4, 2, image::Rgb([2.5, 0.5, 0.25]))
            .save(&hdr)
            .unwrap();
        let loaded = load_texture(&hdr, TextureRole::Colour).unwrap();
        assert_eq!(
            loaded.encoding,
            TextureEncoding::Linear,
            "float sources are linear"
        );
        match loaded.pixels {
            TexturePixels::Rgba32F(p) => assert_eq!(p.get_pixel(0, 0).0, [2.5, 0.5, 0.25, 1.0]),
            other => panic!("an HDR file loaded as {other:?}"),
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn missing_and_corrupt_files_name_the_file() {
        let dir = scratch("bad");
        let missing = dir.join("nowhere.png");
        let e = load_texture(&missing, TextureRole::Colour)
            .unwrap_err()
            .to_string();
        assert!(e.contains("nowhere.png"), "{e}");
        let corrupt = dir.join("corrupt.png");
        std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nthis is not a png").unwrap();
        let e = load_texture(&corrupt, TextureRole::Colour)
            .unwrap_err()
            .to_string();
        assert!(e.contains("corrupt.png"), "{e}");
        let text = dir.join("notes.png");
        std::fs::write(&text, b"plain text").unwrap();
        let e = load_texture(&text, TextureRole::Colour).unwrap_err().to_string();
        assert!(e.contains("notes.png"), "{e}");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
