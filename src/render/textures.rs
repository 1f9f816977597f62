//! Texture upload through the frame graph: a copy pass for level 0 (or every level), then one
//! blit pass per mip level, each reading level i−1 and writing level i of the same image.

use crate::error::Result;
use crate::gpu::{
    Access, Buffer, BufferUsage, Format, GpuContext, Image, ImageDesc, ImageUsage, ShaderStage, Subresources,
    SyncState,
};
use crate::graph::{FrameGraph, GraphCache, Handle, QueueType};
use crate::reference::mip::mip_chain;
use crate::scene::Texture;

/// Mip levels of a full chain: floor(log2(max(w, h))) + 1.
pub fn full_mip_levels(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// How a texture's mip chain was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MipSource {
    /// Linear blits on the GPU, one graph pass per level.
    GpuBlit,
    /// A 2×2 box filter on the CPU ([`crate::reference::mip`]), uploaded whole: the fallback
    /// where the format has no linear-filtered blit.
    CpuBoxFilter,
}

/// Adds one blit pass per level 1..`levels` to `graph`: pass i reads level i−1 as a transfer
/// source and writes level i. Returns the version with every level written.
pub fn add_mip_chain_passes(graph: &mut FrameGraph<'_>, image: Handle, levels: u32) -> Handle {
    add_mip_chain_from(graph, image, 1, levels)
}

/// Blit passes for levels `first..levels`, each from the level above it.
fn add_mip_chain_from(graph: &mut FrameGraph<'_>, image: Handle, first: u32, levels: u32) -> Handle {
    let mut current = image;
    for level in first..levels {
        let pass = graph.add_pass(&format!("mip {level}"), QueueType::Transfer);
        graph.read_range(pass, current, Access::TransferSrc, Subresources::level(level - 1));
        current = graph.write_range(pass, current, Access::TransferDst, Subresources::level(level));
        graph.set_record(pass, move |pass| {
            let image = pass.image(image);
            pass.recorder().blit_mip(image, level);
            Ok(())
        });
    }
    current
}

/// Uploads `texture` as a mipmapped RGBA8 image, left ready for fragment-shader sampling:
/// level 0 copied, the rest blitted by graph passes where the format allows linear blits,
/// else the whole chain built on the CPU by the box filter.
pub fn upload_texture(ctx: &GpuContext, texture: &Texture) -> Result<(Image, MipSource)> {
    let (width, height) = texture.image.dimensions();
    let levels = full_mip_levels(width, height);
    if !ctx.capabilities().rgba8_linear_blit {
        return Ok((
            upload_levels(ctx, &texture.name, &mip_chain(&texture.image), levels)?,
            MipSource::CpuBoxFilter,
        ));
    }
    Ok((
        upload_levels(ctx, &texture.name, std::slice::from_ref(&texture.image), levels)?,
        MipSource::GpuBlit,
    ))
}

/// Uploads the given mip levels (level 0 first, each half the last) of a `levels`-level RGBA8
/// image; levels not given are blitted from the last one given. The image ends ready for
/// fragment-shader sampling.
pub fn upload_levels(ctx: &GpuContext, name: &str, given: &[image::RgbaImage], levels: u32) -> Result<Image> {
    let (width, height) = given[0].dimensions();
    let image = Image::new(
        ctx,
        &ImageDesc {
            name,
            width,
            height,
            format: Format::Rgba8Unorm,
            usage: ImageUsage::SAMPLED | ImageUsage::TRANSFER_DST | ImageUsage::TRANSFER_SRC,
            mip_levels: levels,
            layers: 1,
        },
    )?;
    let mut offsets = Vec::new();
    let mut bytes = Vec::new();
    for level in given {
        offsets.push(bytes.len() as u64);
        bytes.extend_from_slice(level.as_raw());
    }
    let staging = Buffer::with_data(ctx, &format!("{name} staging"), &bytes, BufferUsage::TRANSFER_SRC)?;

    let mut graph = FrameGraph::new(width, height);
    let sampled = Access::SampledRead(ShaderStage::Fragment).state();
    let target = graph.import_image(name, &image, SyncState::UNDEFINED, Some(sampled));
    let staged = graph.import_buffer("staging", &staging, SyncState::UNDEFINED, None);
    let upload = graph.add_pass(&format!("upload {name}"), QueueType::Transfer);
    graph.read(upload, staged, Access::TransferSrc);
    let copied = given.len() as u32;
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
    if copied < levels {
        add_mip_chain_from(&mut graph, written, copied, levels);
    }
    // A one-off graph: no aliasing to plan, no timestamps to read.
    graph.execute(ctx, &mut GraphCache::new(false).with_timing(false))?;
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_chain_lengths() {
        assert_eq!(full_mip_levels(1, 1), 1);
        assert_eq!(full_mip_levels(256, 256), 9);
        assert_eq!(full_mip_levels(300, 7), 9);
        assert_eq!(full_mip_levels(4096, 1), 13);
    }
}
