/// An RGBA8 image in memory, the source of one texture.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// Name (shown in debug tools and error messages).
    pub name: String,
    /// Texels.
    pub image: image::RgbaImage,
}

/// A `size`×`size` checkerboard of `squares`×`squares` cells in two colours.
pub fn checker_texture(name: &str, size: u32, squares: u32, a: [u8; 4], b: [u8; 4]) -> Texture {
    let cell = (size / squares.max(1)).max(1);
    let image = image::RgbaImage::from_fn(size, size, |x, y| {
        image::Rgba(if ((x / cell) + (y / cell)) % 2 == 0 { a } else { b })
    });
    Texture {
        name: name.to_string(),
        image,
    }
}
