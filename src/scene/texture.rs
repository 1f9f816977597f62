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

impl Texture {
    /// The GPU format for the encoding.
    pub fn format(&self) -> crate::gpu::Format {
        match self.encoding {
            TextureEncoding::Srgb => crate::gpu::Format::Rgba8Srgb,
            TextureEncoding::Linear => crate::gpu::Format::Rgba8Unorm,
        }
    }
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
