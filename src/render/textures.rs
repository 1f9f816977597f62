//! Texture upload through the frame graph: a copy pass for the levels the CPU provides, then
//! the mip passes of [`super::passes::mips`] for the rest. A [`TextureUploader`] shares one
//! set of downsample pipelines across textures; the free functions make their own.

use std::borrow::Cow;
use std::cell::OnceCell;

use super::passes::mips::{
    ComputeMips, MipGenerator, MipMethod, MipPreference, MipSource, add_mip_passes, plan_mips,
};
use crate::error::{Error, Result};
use crate::gpu::{
    Access, Buffer, BufferMemory, BufferUsage, Format, GpuContext, Image, ImageDesc, ImageDimension,
    ImageUsage, ShaderStage, Subresources, SyncState,
};
use crate::graph::{FrameGraph, GraphCache, QueueType};
use crate::reference::colour::srgb_to_linear;
use crate::reference::mip::{
    VolumeLevel, downsample_box, downsample_box_srgb, downsample_f64, downsample_volume,
};
use crate::scene::{Texture, TextureEncoding, TexturePixels};

/// Mip levels of a full chain: floor(log2(max(w, h))) + 1.
pub fn full_mip_levels(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Uploads `texture` as a mipmapped image at its source's precision in its role's format
/// (8-bit: sRGB for colour, UNORM for data; 16-bit: UNORM, sRGB decoded to linear; float:
/// 32-bit float), with a full mip chain made on the GPU where the format allows; left ready
/// for fragment-shader sampling.
pub fn upload_texture(ctx: &GpuContext, texture: &Texture) -> Result<(Image, MipSource)> {
    TextureUploader::default().texture(ctx, texture)
}

/// Uploads textures with GPU mip chains, sharing one set of downsample pipelines (made when a
/// level first needs them). The default prefers what suits the device
/// ([`MipPreference::for_device`]).
#[derive(Default)]
pub struct TextureUploader {
    generator: OnceCell<MipGenerator>,
    preference: Option<MipPreference>,
}

impl TextureUploader {
    /// An uploader making levels by `preference` wherever the format allows both paths.
    pub fn preferring(preference: MipPreference) -> Self {
        Self {
            generator: OnceCell::new(),
            preference: Some(preference),
        }
    }

    /// [`upload_texture`], with this uploader's pipelines.
    pub fn texture(&self, ctx: &GpuContext, texture: &Texture) -> Result<(Image, MipSource)> {
        self.texture_inner(ctx, texture)
    }

    /// [`upload_levels`], with this uploader's pipelines.
    pub fn levels(
        &self,
        ctx: &GpuContext,
        name: &str,
        format: Format,
        given: &[image::RgbaImage],
    ) -> Result<(Image, MipSource)> {
        self.levels_inner(ctx, name, format, given)
    }

    /// [`upload_volume`], with this uploader's pipelines.
    pub fn volume(&self, ctx: &GpuContext, name: &str, level0: &VolumeLevel) -> Result<(Image, MipSource)> {
        self.volume_inner(ctx, name, level0)
    }

    fn texture_inner(&self, ctx: &GpuContext, texture: &Texture) -> Result<(Image, MipSource)> {
        let format = texture_format(texture);
        let (width, height) = texture.pixels.dimensions();
        let size = (width, height, 1);
        match &texture.pixels {
            TexturePixels::Rgba8(image) => {
                self.levels_inner(ctx, &texture.name, format, std::slice::from_ref(image))
            }
            TexturePixels::Rgba16(image) => {
                // No 16-bit sRGB format exists: sRGB sources are decoded to linear here.
                let srgb = texture.encoding == TextureEncoding::Srgb;
                let values: Vec<f64> = image
                    .pixels()
                    .flat_map(|p| {
                        let v = p.0.map(|c| f64::from(c) / 65535.0);
                        let decode = |c: f64| {
                            if srgb {
                                f64::from(srgb_to_linear(c as f32))
                            } else {
                                c
                            }
                        };
                        [decode(v[0]), decode(v[1]), decode(v[2]), v[3]]
                    })
                    .collect();
                let encode = |v: &[f64]| -> Vec<u8> {
                    v.iter()
                        .flat_map(|&c| ((c.clamp(0.0, 1.0) * 65535.0).round() as u16).to_ne_bytes())
                        .collect()
                };
                let decode = |b: &[u8]| -> Vec<f64> {
                    b.chunks_exact(2)
                        .map(|c| f64::from(u16::from_ne_bytes([c[0], c[1]])) / 65535.0)
                        .collect()
                };
                let downsample =
                    |bytes: &[u8], s: (u32, u32, u32)| encode(&downsample_f64(&decode(bytes), s));
                self.chain(
                    ctx,
                    &texture.name,
                    format,
                    ImageDimension::D2,
                    size,
                    vec![Cow::Owned(encode(&values))],
                    &downsample,
                )
            }
            TexturePixels::Rgba32F(image) => {
                let bytes: Vec<u8> = image.as_raw().iter().flat_map(|c| c.to_ne_bytes()).collect();
                let downsample = |bytes: &[u8], s: (u32, u32, u32)| -> Vec<u8> {
                    let values: Vec<f64> = bytes
                        .chunks_exact(4)
                        .map(|c| f64::from(f32::from_ne_bytes([c[0], c[1], c[2], c[3]])))
                        .collect();
                    downsample_f64(&values, s)
                        .iter()
                        .flat_map(|&c| (c as f32).to_ne_bytes())
                        .collect()
                };
                self.chain(
                    ctx,
                    &texture.name,
                    format,
                    ImageDimension::D2,
                    size,
                    vec![Cow::Owned(bytes)],
                    &downsample,
                )
            }
        }
    }
}

/// The GPU format for a texture's encoding.
pub fn texture_format(texture: &Texture) -> Format {
    match (&texture.pixels, texture.encoding) {
        (TexturePixels::Rgba8(_), TextureEncoding::Srgb) => Format::Rgba8Srgb,
        (TexturePixels::Rgba8(_), TextureEncoding::Linear) => Format::Rgba8Unorm,
        (TexturePixels::Rgba16(_), _) => Format::Rgba16Unorm,
        (TexturePixels::Rgba32F(_), _) => Format::Rgba32Float,
    }
}

/// Uploads `given` mip levels (level 0 first, each half the last) of a full-chain RGBA8 image
/// in `format`; the remaining levels are made as [`plan_mips`] says. Returns the image, ready
/// for fragment-shader sampling, and how each level was made.
pub fn upload_levels(
    ctx: &GpuContext,
    name: &str,
    format: Format,
    given: &[image::RgbaImage],
) -> Result<(Image, MipSource)> {
    TextureUploader::default().levels(ctx, name, format, given)
}

impl TextureUploader {
    fn levels_inner(
        &self,
        ctx: &GpuContext,
        name: &str,
        format: Format,
        given: &[image::RgbaImage],
    ) -> Result<(Image, MipSource)> {
        let (width, height) = given[0].dimensions();
        let srgb = format == Format::Rgba8Srgb;
        let downsample = move |bytes: &[u8], (w, h, _): (u32, u32, u32)| {
            let level = image::RgbaImage::from_raw(w, h, bytes.to_vec()).expect("levels are whole images");
            if srgb {
                downsample_box_srgb(&level)
            } else {
                downsample_box(&level)
            }
            .into_raw()
        };
        let given: Vec<Cow<'_, [u8]>> = given
            .iter()
            .map(|l| Cow::Borrowed(l.as_raw().as_slice()))
            .collect();
        self.chain(
            ctx,
            name,
            format,
            ImageDimension::D2,
            (width, height, 1),
            given,
            &downsample,
        )
    }
}

/// Makes the next level's bytes from a level's bytes and size (width, height, depth).
type Downsample<'a> = dyn Fn(&[u8], (u32, u32, u32)) -> Vec<u8> + 'a;

/// Uploads a 3D RGBA8 (UNORM) texture with a full mip chain made on the GPU (blits for even
/// sides, the 3D compute downsample otherwise), left ready for fragment-shader sampling.
pub fn upload_volume(ctx: &GpuContext, name: &str, level0: &VolumeLevel) -> Result<(Image, MipSource)> {
    TextureUploader::default().volume(ctx, name, level0)
}

impl TextureUploader {
    fn volume_inner(&self, ctx: &GpuContext, name: &str, level0: &VolumeLevel) -> Result<(Image, MipSource)> {
        let size = (level0.width, level0.height, level0.depth);
        let downsample = |bytes: &[u8], (width, height, depth): (u32, u32, u32)| {
            downsample_volume(&VolumeLevel {
                width,
                height,
                depth,
                texels: bytes.to_vec(),
            })
            .texels
        };
        self.chain(
            ctx,
            name,
            Format::Rgba8Unorm,
            ImageDimension::D3,
            size,
            vec![Cow::Borrowed(level0.texels.as_slice())],
            &downsample,
        )
    }

    /// The shared upload: the given levels copied, the rest made per [`plan_mips`], with the CPU
    /// `downsample` making every level from the first one the GPU cannot make.
    #[allow(clippy::too_many_arguments)]
    fn chain(
        &self,
        ctx: &GpuContext,
        name: &str,
        format: Format,
        dimension: ImageDimension,
        size: (u32, u32, u32),
        mut uploaded: Vec<Cow<'_, [u8]>>,
        downsample: &Downsample<'_>,
    ) -> Result<(Image, MipSource)> {
        let (width, height, depth) = size;
        let (limit, limit_name) = match dimension {
            ImageDimension::D3 => (ctx.capabilities().max_image_dimension_3d, "maxImageDimension3D"),
            _ => (ctx.capabilities().max_image_dimension_2d, "maxImageDimension2D"),
        };
        if width == 0 || height == 0 || depth == 0 || width.max(height).max(depth) > limit {
            let reason = if width == 0 || height == 0 || depth == 0 {
                format!("texture `{name}` is empty")
            } else {
                format!("texture `{name}` is over the device limit {limit_name} = {limit}")
            };
            return Err(Error::InvalidSize {
                width,
                height,
                reason,
            });
        }
        let levels = full_mip_levels(width.max(depth), height);
        let level_size = |l: u32| ((width >> l).max(1), (height >> l).max(1), (depth >> l).max(1));
        let given = uploaded.len();
        let preference = self.preference.unwrap_or_else(|| MipPreference::for_device(ctx));
        let volume = dimension == ImageDimension::D3;
        let mut methods = plan_mips(ctx, format, size, volume, levels, preference);
        for m in methods.iter_mut().take(given - 1) {
            *m = MipMethod::Cpu;
        }
        // If the GPU cannot make some level, the CPU makes the whole chain (one upload of
        // contiguous levels, each made from the CPU's own level above).
        if methods.iter().skip(given - 1).any(|&m| m == MipMethod::Cpu) {
            while uploaded.len() < levels as usize {
                let next = downsample(
                    uploaded.last().expect("level 0 is given"),
                    level_size(uploaded.len() as u32 - 1),
                );
                uploaded.push(Cow::Owned(next));
            }
            methods.iter_mut().for_each(|m| *m = MipMethod::Cpu);
        }
        let compute_needed = methods.contains(&MipMethod::Compute);
        let mut usage = ImageUsage::SAMPLED | ImageUsage::TRANSFER_DST | ImageUsage::TRANSFER_SRC;
        if compute_needed {
            usage |= ImageUsage::STORAGE;
        }
        let desc = ImageDesc {
            name,
            width,
            height,
            format,
            usage,
            mip_levels: levels,
            layers: 1,
            dimension,
            depth,
        };
        let image = Image::new(ctx, &desc)?;
        // The levels go straight into the staging memory: no copy of them is made on the way
        // (a 2048² texture's chain is 21 MiB).
        let mut offsets = Vec::new();
        let mut total = 0;
        for level in &uploaded {
            offsets.push(total as u64);
            total += level.len();
        }
        let mut staging = Buffer::new(
            ctx,
            &format!("{name} staging"),
            total as u64,
            BufferUsage::TRANSFER_SRC,
            BufferMemory::Upload,
        )?;
        for (level, &offset) in uploaded.iter().zip(&offsets) {
            staging.write(offset as usize, level);
        }
        let generator = match self.generator.get() {
            Some(generator) => Some(generator),
            None if compute_needed => {
                let generator = MipGenerator::new(ctx)?;
                Some(self.generator.get_or_init(|| generator))
            }
            None => None,
        };

        let mut graph = FrameGraph::new(width, height);
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let target = graph.import_image(name, &image, SyncState::UNDEFINED, Some(sampled));
        let staged = graph.import_buffer("staging", &staging, SyncState::UNDEFINED, None);
        let copied = uploaded.len() as u32;
        let mut written = target;
        graph
            .pass(&format!("upload {name}"), QueueType::Transfer)
            .read(staged, Access::TransferSrc)
            .write_range(
                &mut written,
                Access::TransferDst,
                Subresources {
                    base_level: 0,
                    level_count: copied,
                    base_layer: 0,
                    layer_count: 1,
                },
            )
            .record(move |pass| {
                let buffer = pass.buffer(staged);
                for (level, &offset) in offsets.iter().enumerate() {
                    pass.copy_buffer_to_image(buffer, offset, target, level as u32);
                }
                Ok(())
            });
        let compute = generator.map(|generator| ComputeMips { ctx, generator });
        add_mip_passes(&mut graph, written, size, copied, &methods, compute);
        // A one-off graph: no aliasing to plan, no timestamps to read.
        graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
        Ok((image, methods))
    }
}

/// Uploads one level of texels (every layer or slice, tightly packed in `desc`'s order) into
/// a new image of `desc` (one mip level), left ready for fragment-shader sampling.
pub fn upload_image(ctx: &GpuContext, desc: &ImageDesc<'_>, texels: &[u8]) -> Result<Image> {
    let expected = u64::from(desc.width)
        * u64::from(desc.height)
        * u64::from(desc.depth.max(1))
        * u64::from(desc.layers.max(1))
        * desc.format.texel_bytes();
    if texels.len() as u64 != expected {
        return Err(Error::InvalidSize {
            width: desc.width,
            height: desc.height,
            reason: format!(
                "`{}` was given {} bytes for {expected} bytes of texels",
                desc.name,
                texels.len()
            ),
        });
    }
    let desc = ImageDesc {
        usage: desc.usage | ImageUsage::SAMPLED | ImageUsage::TRANSFER_DST,
        mip_levels: 1,
        ..*desc
    };
    let image = Image::new(ctx, &desc)?;
    let staging = Buffer::with_data(
        ctx,
        &format!("{} staging", desc.name),
        texels,
        BufferUsage::TRANSFER_SRC,
    )?;
    let mut graph = FrameGraph::new(desc.width, desc.height);
    let sampled = Access::SampledRead(ShaderStage::Fragment).state();
    let target = graph.import_image(desc.name, &image, SyncState::UNDEFINED, Some(sampled));
    let staged = graph.import_buffer("staging", &staging, SyncState::UNDEFINED, None);
    let mut written = target;
    graph
        .pass(&format!("upload {}", desc.name), QueueType::Transfer)
        .read(staged, Access::TransferSrc)
        .write(&mut written, Access::TransferDst)
        .record(move |pass| {
            let buffer = pass.buffer(staged);
            pass.copy_buffer_to_image(buffer, 0, target, 0);
            Ok(())
        });
    graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
    Ok(image)
}

/// The desc of a 1×1 sampled 2D image (stand-ins for absent textures).
pub fn single_texel(name: &str, format: Format) -> ImageDesc<'_> {
    ImageDesc {
        name,
        width: 1,
        height: 1,
        format,
        usage: ImageUsage::SAMPLED,
        mip_levels: 1,
        layers: 1,
        dimension: ImageDimension::D2,
        depth: 1,
    }
}

/// Checks six cube faces (+X, −X, +Y, −Y, +Z, −Z) are square and the same size; returns the
/// side.
pub fn check_cube_faces(name: &str, faces: &[image::RgbaImage]) -> Result<u32> {
    let invalid = |width, height, reason| {
        Err(Error::InvalidSize {
            width,
            height,
            reason,
        })
    };
    let Some(first) = faces.first() else {
        return invalid(0, 0, format!("cube map `{name}` has no faces"));
    };
    let (w, h) = first.dimensions();
    if faces.len() != 6 {
        return invalid(
            w,
            h,
            format!("cube map `{name}` has {} faces, not 6", faces.len()),
        );
    }
    if w != h || w == 0 {
        return invalid(
            w,
            h,
            format!("cube map `{name}`: face 0 (+X) is {w}x{h}, not square"),
        );
    }
    for (i, face) in faces.iter().enumerate().skip(1) {
        if face.dimensions() != (w, h) {
            let (fw, fh) = face.dimensions();
            return invalid(
                fw,
                fh,
                format!("cube map `{name}`: face {i} is {fw}x{fh}, but face 0 (+X) is {w}x{h}"),
            );
        }
    }
    Ok(w)
}

/// Uploads six faces (+X, −X, +Y, −Y, +Z, −Z) as a cube map (one level) in `format`.
pub fn upload_cube(
    ctx: &GpuContext,
    name: &str,
    format: Format,
    faces: &[image::RgbaImage],
) -> Result<Image> {
    let side = check_cube_faces(name, faces)?;
    let texels: Vec<u8> = faces.iter().flat_map(|f| f.as_raw().iter().copied()).collect();
    let desc = ImageDesc {
        name,
        width: side,
        height: side,
        format,
        usage: ImageUsage::SAMPLED,
        mip_levels: 1,
        layers: 6,
        dimension: ImageDimension::Cube,
        depth: 1,
    };
    upload_image(ctx, &desc, &texels)
}

#[cfg(test)]
mod tests {
    #[test]
    fn cube_faces_must_match() {
        let square = image::RgbaImage::new(8, 8);
        let mut faces = vec![square.clone(); 6];
        assert_eq!(check_cube_faces("sky", &faces).unwrap(), 8);
        faces[3] = image::RgbaImage::new(8, 4);
        let e = check_cube_faces("sky", &faces).unwrap_err().to_string();
        assert!(
            e.contains("`sky`") && e.contains("face 3 is 8x4") && e.contains("8x8"),
            "{e}"
        );
        let e = check_cube_faces("sky", &faces[..5]).unwrap_err().to_string();
        assert!(e.contains("5 faces"), "{e}");
        let e = check_cube_faces("sky", &vec![image::RgbaImage::new(8, 4); 6])
            .unwrap_err()
            .to_string();
        assert!(e.contains("not square"), "{e}");
    }

    use super::*;

    #[test]
    fn full_chain_lengths() {
        assert_eq!(full_mip_levels(1, 1), 1);
        assert_eq!(full_mip_levels(256, 256), 9);
        assert_eq!(full_mip_levels(300, 7), 9);
        assert_eq!(full_mip_levels(4096, 1), 13);
    }
}
