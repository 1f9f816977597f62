/// How a texture's stored values relate to light.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureEncoding {
    /// sRGB-encoded colour (photographs, painted colour maps): sampled as linear values.
    Srgb,
    /// Values used as stored: data maps (normals, heights, gloss) and colours authored for
    /// lightshow's display-referred shading, like the built-in scene's.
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

/// An RGBA8 image in memory, the source of one texture.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// Name (shown in debug tools and error messages).
    pub name: String,
    /// Texels.
    pub image: image::RgbaImage,
    /// How the texels are encoded.
    pub encoding: TextureEncoding,
}

/// A `size`×`size` checkerboard of `squares`×`squares` cells in two colours (linear).
pub fn checker_texture(name: &str, size: u32, squares: u32, a: [u8; 4], b: [u8; 4]) -> Texture {
    let cell = (size / squares.max(1)).max(1);
    let image = image::RgbaImage::from_fn(size, size, |x, y| {
        image::Rgba(if ((x / cell) + (y / cell)) % 2 == 0 { a } else { b })
    });
    Texture {
        name: name.to_string(),
        image,
        encoding: TextureEncoding::Linear,
    }
}

/// Loads a PNG, JPEG or Radiance HDR file as a texture in `role`'s encoding. 16-bit sources
/// are rounded to 8 bits; float (HDR) sources are clamped to 0..1 and always linear.
pub fn load_texture(path: &std::path::Path, role: TextureRole) -> crate::Result<Texture> {
    let image_error = |source| crate::Error::Image {
        path: path.to_path_buf(),
        source,
    };
    let reader = image::ImageReader::open(path)
        .map_err(|source| crate::Error::Io {
            path: path.to_path_buf(),
            source,
        })?
        .with_guessed_format()
        .map_err(|source| crate::Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
    let decoded = reader.decode().map_err(image_error)?;
    let float = matches!(
        decoded.color(),
        image::ColorType::Rgb32F | image::ColorType::Rgba32F
    );
    let image = decoded.to_rgba8();
    if image.width() == 0 || image.height() == 0 {
        return Err(crate::Error::InvalidSize {
            width: image.width(),
            height: image.height(),
            reason: format!("{} holds no texels", path.display()),
        });
    }
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let encoding = if float {
        TextureEncoding::Linear
    } else {
        role.encoding()
    };
    Ok(Texture {
        name,
        image,
        encoding,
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
            (loaded.image.clone(), loaded.encoding, loaded.name.as_str()),
            (source.clone(), TextureEncoding::Srgb, "colour.png")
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
                .image
                .dimensions(),
            (8, 4)
        );
        let wide = dir.join("wide.png");
        image::ImageBuffer::<image::Rgba<u16>, _>::from_pixel(2, 2, image::Rgba([65535, 32768, 0, 65535]))
            .save(&wide)
            .unwrap();
        assert_eq!(
            load_texture(&wide, TextureRole::Colour)
                .unwrap()
                .image
                .get_pixel(0, 0)
                .0,
            [255, 128, 0, 255]
        );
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
