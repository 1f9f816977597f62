//! Texture upload through the frame graph: a copy pass for the levels the CPU provides, then
//! one pass per remaining mip level, each reading level i−1 and writing level i of the same
//! image. A level is blitted (linear filter) where the format supports it and the level above
//! has even sides, so the blit's 2×2 average is exact; otherwise a compute pass takes the
//! coverage-weighted mean, which handles odd sizes. Both average sRGB in linear space.

use std::cell::RefCell;

use crate::error::{Error, Result};
use crate::gpu::shaders;
use crate::gpu::{
    Access, BindingKind, Buffer, BufferUsage, ComputePipeline, Descriptor, DescriptorSet, Format, GpuContext,
    Image, ImageDesc, ImageDimension, ImageUsage, Sampler, ShaderStage, Subresources, SyncState,
};
use crate::graph::{FrameGraph, GraphCache, Handle, QueueType};
use crate::reference::colour::srgb_to_linear;
use crate::reference::mip::{
    VolumeLevel, downsample_box, downsample_box_srgb, downsample_f64, downsample_volume,
};
use crate::sampling::{AddressMode, SamplerDesc};
use crate::scene::{Texture, TextureEncoding, TexturePixels};

/// Mip levels of a full chain: floor(log2(max(w, h))) + 1.
pub fn full_mip_levels(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// How one mip level is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MipMethod {
    /// A linear-filtered `vkCmdBlitImage2` from the level above (even sides only).
    Blit,
    /// The downsample compute shader (coverage-weighted mean; any size).
    Compute,
    /// The CPU box filter ([`crate::reference::mip`]), uploaded with the image: the fallback
    /// where the format supports neither linear blits nor storage.
    Cpu,
}

/// Why the device cannot make mip levels of `format` with linear blits, or `None` when it
/// can.
pub fn blit_mips_unsupported(ctx: &GpuContext, format: Format) -> Option<String> {
    let features = ctx.format_features(format);
    (!(features.blit && features.linear_filter)).then(|| format!("linear-filtered blits of {format:?}"))
}

/// Why the device cannot make mip levels of `format` (of a 3D texture with `volume`) with the
/// downsample compute pass, or `None` when it can.
pub fn compute_mips_unsupported(ctx: &GpuContext, format: Format, volume: bool) -> Option<String> {
    if downsample_shader(format, volume).is_none() {
        let shape = if volume { "3D" } else { "2D" };
        return Some(format!("a downsample shader storing {shape} {format:?}"));
    }
    let storage = format.storage_format();
    if !ctx.format_features(format).sampled || !ctx.format_features(storage).storage {
        return Some(format!("sampled {format:?} and storage {storage:?} images"));
    }
    // The shader's `rgba16` layout qualifier is one of SPIR-V's extended storage formats.
    if storage == Format::Rgba16Unorm && !ctx.capabilities().storage_image_extended_formats {
        return Some("shaderStorageImageExtendedFormats (for rgba16 storage images)".into());
    }
    None
}

/// The downsample shader variant that stores `format` (through its storage view), if any.
fn downsample_shader(format: Format, volume: bool) -> Option<&'static shaders::ShaderBinary> {
    match (format.storage_format(), volume) {
        (Format::Rgba8Unorm, false) => Some(&shaders::DOWNSAMPLE_COMP_FLAT),
        (Format::Rgba16Unorm, false) => Some(&shaders::DOWNSAMPLE_COMP_FLAT_RGBA16),
        (Format::Rgba32Float, false) => Some(&shaders::DOWNSAMPLE_COMP_FLAT_RGBA32F),
        (Format::Rgba8Unorm, true) => Some(&shaders::DOWNSAMPLE_COMP_VOLUME),
        _ => None,
    }
}

/// How each level of a chain is made: element i is level i + 1. `size` is level 0's width,
/// height and depth; `volume` says it is a 3D texture.
pub fn plan_mips(
    ctx: &GpuContext,
    format: Format,
    size: (u32, u32, u32),
    volume: bool,
    levels: u32,
) -> Vec<MipMethod> {
    let can_blit = blit_mips_unsupported(ctx, format).is_none();
    let can_compute = compute_mips_unsupported(ctx, format, volume).is_none();
    (1..levels)
        .map(|level| {
            let side = |s: u32| (s >> (level - 1)).max(1);
            let even = [size.0, size.1, size.2]
                .iter()
                .all(|&s| side(s) % 2 == 0 || side(s) == 1);
            match (can_blit && even, can_compute) {
                (true, _) => MipMethod::Blit,
                (false, true) => MipMethod::Compute,
                // A blit of an odd side is not a box filter: the CPU makes the rest exactly.
                (false, false) => MipMethod::Cpu,
            }
        })
        .collect()
}

/// The downsample compute pipelines, each made when a level first needs it, and the sampler
/// they read through.
pub struct MipGenerator {
    pipelines: RefCell<Vec<(&'static shaders::ShaderBinary, std::rc::Rc<ComputePipeline>)>>,
    sampler: Sampler,
}

impl MipGenerator {
    /// Creates the sampler; pipelines come on first use.
    pub fn new(ctx: &GpuContext) -> Result<Self> {
        Ok(Self {
            pipelines: RefCell::new(Vec::new()),
            sampler: Sampler::new(ctx, &SamplerDesc::NEAREST.with_address(AddressMode::ClampToEdge))?,
        })
    }

    /// The pipeline storing `format` (3D with `volume`).
    fn pipeline(
        &self,
        ctx: &GpuContext,
        format: Format,
        volume: bool,
    ) -> Result<std::rc::Rc<ComputePipeline>> {
        let shader = downsample_shader(format, volume).ok_or_else(|| Error::Unsupported {
            device: ctx.device_info().name.clone(),
            what: format!("a downsample pass for {format:?}"),
        })?;
        if let Some((_, p)) = self
            .pipelines
            .borrow()
            .iter()
            .find(|(s, _)| std::ptr::eq(*s, shader))
        {
            return Ok(p.clone());
        }
        let bindings = [BindingKind::SampledTexture, BindingKind::StorageImage];
        let name = format!("downsample {}", shader.variant);
        let pipeline = std::rc::Rc::new(ComputePipeline::new(ctx, &name, shader, &bindings, 36)?);
        self.pipelines.borrow_mut().push((shader, pipeline.clone()));
        Ok(pipeline)
    }
}

/// What compute mip passes need while recording.
#[derive(Clone, Copy)]
pub struct ComputeMips<'a> {
    /// The device.
    pub ctx: &'a GpuContext,
    /// The pipeline.
    pub generator: &'a MipGenerator,
    /// Where descriptor sets made while recording are kept until the graph has executed.
    pub keep: &'a RefCell<Vec<DescriptorSet>>,
}

/// Adds one blit pass per level 1..`levels`: pass i reads level i−1 as a transfer source and
/// writes level i. Returns the version with every level written.
pub fn add_mip_chain_passes(graph: &mut FrameGraph<'_>, image: Handle, levels: u32) -> Handle {
    let methods = vec![MipMethod::Blit; levels.saturating_sub(1) as usize];
    add_mip_passes(graph, image, (0, 0, 0), 1, &methods, None)
}

/// Adds a pass per level from `first`, made as `methods[level - 1]` says (`Cpu` levels are
/// skipped: they were uploaded). `size` is level 0's width, height and depth; compute passes
/// need `compute`.
///
/// # Panics
/// If a compute level is planned without `compute`.
pub fn add_mip_passes<'a>(
    graph: &mut FrameGraph<'a>,
    image: Handle,
    size: (u32, u32, u32),
    first: u32,
    methods: &[MipMethod],
    compute: Option<ComputeMips<'a>>,
) -> Handle {
    let mut current = image;
    for level in first..=methods.len() as u32 {
        match methods[level as usize - 1] {
            MipMethod::Cpu => {}
            MipMethod::Blit => {
                let pass = graph.add_pass(&format!("mip {level} (blit)"), QueueType::Transfer);
                graph.read_range(pass, current, Access::TransferSrc, Subresources::level(level - 1));
                current = graph.write_range(pass, current, Access::TransferDst, Subresources::level(level));
                graph.set_record(pass, move |pass| {
                    let image = pass.image(image);
                    pass.recorder().blit_mip(image, level);
                    Ok(())
                });
            }
            MipMethod::Compute => {
                let ComputeMips { ctx, generator, keep } = compute.expect("compute mips need a generator");
                let pass = graph.add_pass(&format!("mip {level} (compute)"), QueueType::Compute);
                let side = |s: u32, l: u32| (s >> l).max(1);
                let source = [
                    side(size.0, level - 1),
                    side(size.1, level - 1),
                    side(size.2, level - 1),
                ];
                let dest = [side(size.0, level), side(size.1, level), side(size.2, level)];
                graph.read_range(
                    pass,
                    current,
                    Access::SampledRead(ShaderStage::Compute),
                    Subresources::level(level - 1),
                );
                current = graph.write_range(
                    pass,
                    current,
                    Access::StorageWrite(ShaderStage::Compute),
                    Subresources::level(level),
                );
                graph.set_record(pass, move |pass| {
                    let img = pass.image(image);
                    let volume = img.dimension() == ImageDimension::D3;
                    let group = if volume { 4 } else { 8 };
                    let pipeline = generator.pipeline(ctx, img.format(), volume)?;
                    let pipeline = &*pipeline;
                    let set = DescriptorSet::new(
                        ctx,
                        pipeline,
                        &[
                            Descriptor::TextureLevel(img, level - 1, &generator.sampler),
                            Descriptor::StorageLevel(img, level),
                        ],
                    )?;
                    let encode = u32::from(img.format() == Format::Rgba8Srgb);
                    let push: Vec<u8> = [
                        source[0], source[1], source[2], 0, dest[0], dest[1], dest[2], 0, encode,
                    ]
                    .iter()
                    .flat_map(|v| v.to_ne_bytes())
                    .collect();
                    let rec = pass.recorder();
                    rec.bind_pipeline(pipeline);
                    rec.bind_descriptor_set(pipeline, &set);
                    rec.push_constants(pipeline, &push);
                    let depth_groups = if group == 4 { dest[2].div_ceil(4) } else { 1 };
                    rec.dispatch(dest[0].div_ceil(group), dest[1].div_ceil(group), depth_groups);
                    keep.borrow_mut().push(set);
                    Ok(())
                });
            }
        }
    }
    current
}

/// How a texture's chain was made, level by level (element i is level i + 1).
pub type MipSource = Vec<MipMethod>;

/// Uploads `texture` as a mipmapped image at its source's precision in its role's format
/// (8-bit: sRGB for colour, UNORM for data; 16-bit: UNORM, sRGB decoded to linear; float:
/// 32-bit float), with a full mip chain made on the GPU where the format allows; left ready
/// for fragment-shader sampling.
pub fn upload_texture(ctx: &GpuContext, texture: &Texture) -> Result<(Image, MipSource)> {
    let format = texture_format(texture);
    let (width, height) = texture.pixels.dimensions();
    let size = (width, height, 1);
    match &texture.pixels {
        TexturePixels::Rgba8(image) => upload_levels(ctx, &texture.name, format, std::slice::from_ref(image)),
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
            let downsample = |bytes: &[u8], s: (u32, u32, u32)| encode(&downsample_f64(&decode(bytes), s));
            upload_chain(
                ctx,
                &texture.name,
                format,
                ImageDimension::D2,
                size,
                vec![encode(&values)],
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
            upload_chain(
                ctx,
                &texture.name,
                format,
                ImageDimension::D2,
                size,
                vec![bytes],
                &downsample,
            )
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
    let given: Vec<Vec<u8>> = given.iter().map(|l| l.as_raw().clone()).collect();
    upload_chain(
        ctx,
        name,
        format,
        ImageDimension::D2,
        (width, height, 1),
        given,
        &downsample,
    )
}

/// Uploads a 3D RGBA8 (UNORM) texture with a full mip chain made on the GPU (blits for even
/// sides, the 3D compute downsample otherwise), left ready for fragment-shader sampling.
pub fn upload_volume(ctx: &GpuContext, name: &str, level0: &VolumeLevel) -> Result<(Image, MipSource)> {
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
    upload_chain(
        ctx,
        name,
        Format::Rgba8Unorm,
        ImageDimension::D3,
        size,
        vec![level0.texels.clone()],
        &downsample,
    )
}

/// Makes the next level's bytes from a level's bytes and size (width, height, depth).
type Downsample<'a> = dyn Fn(&[u8], (u32, u32, u32)) -> Vec<u8> + 'a;

/// The shared upload: the given levels copied, the rest made per [`plan_mips`], with the CPU
/// `downsample` making every level from the first one the GPU cannot make.
fn upload_chain(
    ctx: &GpuContext,
    name: &str,
    format: Format,
    dimension: ImageDimension,
    size: (u32, u32, u32),
    mut uploaded: Vec<Vec<u8>>,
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
    let mut methods = plan_mips(ctx, format, size, dimension == ImageDimension::D3, levels);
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
            uploaded.push(next);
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
    let mut offsets = Vec::new();
    let mut bytes = Vec::new();
    for level in &uploaded {
        offsets.push(bytes.len() as u64);
        bytes.extend_from_slice(level);
    }
    let staging = Buffer::with_data(ctx, &format!("{name} staging"), &bytes, BufferUsage::TRANSFER_SRC)?;
    let generator = if compute_needed {
        Some(MipGenerator::new(ctx)?)
    } else {
        None
    };
    let keep = RefCell::new(Vec::new());

    let mut graph = FrameGraph::new(width, height);
    let sampled = Access::SampledRead(ShaderStage::Fragment).state();
    let target = graph.import_image(name, &image, SyncState::UNDEFINED, Some(sampled));
    let staged = graph.import_buffer("staging", &staging, SyncState::UNDEFINED, None);
    let upload = graph.add_pass(&format!("upload {name}"), QueueType::Transfer);
    graph.read(upload, staged, Access::TransferSrc);
    let copied = uploaded.len() as u32;
    let written = graph.write_range(
        upload,
        target,
        Access::TransferDst,
        Subresources {
            base_level: 0,
            level_count: copied,
            base_layer: 0,
            layer_count: 1,
        },
    );
    graph.set_record(upload, move |pass| {
        let (buffer, image) = (pass.buffer(staged), pass.image(target));
        for (level, &offset) in offsets.iter().enumerate() {
            pass.recorder()
                .copy_buffer_to_image(buffer, offset, image, level as u32);
        }
        Ok(())
    });
    let compute = generator.as_ref().map(|generator| ComputeMips {
        ctx,
        generator,
        keep: &keep,
    });
    add_mip_passes(&mut graph, written, size, copied, &methods, compute);
    // A one-off graph: no aliasing to plan, no timestamps to read.
    graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
    drop(keep);
    Ok((image, methods))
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
    let upload = graph.add_pass(&format!("upload {}", desc.name), QueueType::Transfer);
    graph.read(upload, staged, Access::TransferSrc);
    graph.write(upload, target, Access::TransferDst);
    graph.set_record(upload, move |pass| {
        let (buffer, image) = (pass.buffer(staged), pass.image(target));
        pass.recorder().copy_buffer_to_image(buffer, 0, image, 0);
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
