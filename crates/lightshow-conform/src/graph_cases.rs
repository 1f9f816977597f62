//! Cases that exercise the frame graph itself: a multi-pass frame, a mip chain of graph
//! passes, and aliased transients.

use image::RgbaImage;

use super::compare::Tolerance;
use super::{CaseOutput, Check};
use crate::{CaseError, Result};
use lightshow::gpu::Format;
use lightshow::gpu::{
    Access, Buffer, BufferMemory, BufferUsage, GpuContext, Readback, Subresources, SyncState,
};
use lightshow::graph::{FrameGraph, GraphCache, QueueType};
use lightshow::reference::mip::{
    VolumeLevel, downsample_box, downsample_box_srgb, downsample_f64, downsample_volume,
};
use lightshow::reference::tonemap::display;
use lightshow::render::{
    FramePlan, MipMethod, MipPreference, OffscreenTarget, PostEffect, SceneRenderer, TextureUploader,
    blit_mips_unsupported, compute_mips_unsupported, texture_format,
};
use lightshow::scene::{Texture, TextureEncoding};
use lightshow::showcase::default_scene;

const SIZE: (u32, u32) = (160, 120);

pub(super) fn post_grayscale(ctx: &GpuContext) -> Result<CaseOutput> {
    // The scene's linear HDR image (read back before the output transform), then the same
    // frame with the grayscale pass: the twin is the grayscale of the HDR image, through the
    // display transform.
    let scene = default_scene();
    let target = OffscreenTarget::with_hdr_readback(ctx, SIZE.0, SIZE.1)?;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let mut slot = renderer.new_slot(ctx, target)?;
    renderer.render(ctx, &scene, &FramePlan::camera(), &mut slot)?;
    let hdr = slot.target().hdr_pixels().expect("made with an HDR readback");
    let plan = FramePlan::camera().with_post(&[PostEffect::Grayscale]);
    let (actual, report) = renderer.render(ctx, &scene, &plan, &mut slot)?;
    // The scene's passes (the camera's opaque pass, then its mirrors'), then the post pass
    // rewriting their image, then the output transform.
    let passes: Vec<_> = report.passes.iter().map(|p| p.name.as_str()).collect();
    let scene_passes = passes
        .iter()
        .take_while(|p| p.starts_with("opaque") || p.starts_with("mirror"))
        .count();
    if passes.first() != Some(&"opaque view 0")
        || passes[scene_passes..] != ["post Grayscale", "readback hdr", "output", "readback"]
    {
        return Err(CaseError::CheckFailed(format!("unexpected passes {passes:?}")));
    }
    let expected = RgbaImage::from_fn(SIZE.0, SIZE.1, |x, y| {
        let linear = glam::Vec4::from_array(hdr[(y * SIZE.0 + x) as usize]);
        image::Rgba(display(scene.tonemap, PostEffect::Grayscale.reference(linear)))
    });
    let mut out = CaseOutput::images(expected, actual, Tolerance::within(1));
    out.notes
        .push(format!("{} barriers in the frame", report.barriers));
    Ok(out)
}

/// A texture with detail at every scale: a smooth gradient plus a hashed pattern.
fn test_texture(width: u32, height: u32, encoding: TextureEncoding) -> Texture {
    let image = image::RgbaImage::from_fn(width, height, |x, y| {
        let hash = (x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663)) % 97;
        image::Rgba([
            (x * 255 / width) as u8,
            (y * 255 / height) as u8,
            (hash * 2) as u8,
            255 - (hash as u8),
        ])
    });
    Texture::rgba8(&format!("mip test {width}x{height}"), image, encoding)
}

/// Every level side by side in one image (level 0 on the left).
fn mosaic(levels: &[image::RgbaImage]) -> image::RgbaImage {
    let width = levels.iter().map(|l| l.width()).sum();
    let height = levels[0].height();
    let mut out = image::RgbaImage::new(width, height);
    let mut x = 0;
    for level in levels {
        image::imageops::replace(&mut out, level, i64::from(x), 0);
        x += level.width();
    }
    out
}

/// Which GPU methods a mip-chain case says made its levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Claim {
    /// Every level by a blit.
    Blits,
    /// Some by the compute downsample, the rest by blits; none by the CPU.
    ComputeAndBlits,
    /// Every level by the compute downsample, blits not wanted.
    Compute,
}

impl Claim {
    /// Fails as unsupported when the device cannot do what the case claims, so a claim is
    /// never checked against levels the CPU had to make.
    fn require(self, ctx: &GpuContext, format: Format, volume: bool) -> Result<()> {
        let missing = match self {
            Self::Blits => blit_mips_unsupported(ctx, format),
            Self::ComputeAndBlits => {
                blit_mips_unsupported(ctx, format).or_else(|| compute_mips_unsupported(ctx, format, volume))
            }
            Self::Compute => compute_mips_unsupported(ctx, format, volume),
        };
        match missing {
            Some(what) => Err(lightshow::Error::Unsupported {
                device: ctx.device_info().name.clone(),
                what,
            }
            .into()),
            None => Ok(()),
        }
    }

    /// Checks that the levels were made as claimed: none on the CPU, and every one a blit
    /// (claimed blits) or at least one by the compute pass.
    fn checks(self, methods: &[MipMethod]) -> Vec<Check> {
        let count = |m| methods.iter().filter(|&&x| x == m).count() as f64;
        let mut checks = vec![Check::equals(
            "levels_made_on_the_cpu",
            count(MipMethod::Cpu),
            0.0,
        )];
        match self {
            Self::Blits => checks.push(Check::equals(
                "levels_made_by_blits",
                count(MipMethod::Blit),
                methods.len() as f64,
            )),
            Self::ComputeAndBlits => checks.push(Check::at_least(
                "levels_made_by_compute",
                count(MipMethod::Compute),
                1.0,
            )),
            Self::Compute => checks.push(Check::equals(
                "levels_made_by_compute",
                count(MipMethod::Compute),
                methods.len() as f64,
            )),
        }
        checks
    }

    /// An uploader whose plan makes the claimed chain: blits preferred, except for a claim
    /// of compute only.
    fn uploader(self) -> TextureUploader {
        TextureUploader::preferring(match self {
            Self::Blits | Self::ComputeAndBlits => MipPreference::Blits,
            Self::Compute => MipPreference::Compute,
        })
    }
}

pub(super) fn mip_chain_blit(ctx: &GpuContext) -> Result<CaseOutput> {
    check_mip_chain(ctx, &test_texture(64, 64, TextureEncoding::Linear), Claim::Blits)
}

pub(super) fn mip_chain_compute(ctx: &GpuContext) -> Result<CaseOutput> {
    check_mip_chain(ctx, &test_texture(64, 32, TextureEncoding::Srgb), Claim::Compute)
}

pub(super) fn mip_chain_npot(ctx: &GpuContext) -> Result<CaseOutput> {
    check_mip_chain(
        ctx,
        &test_texture(37, 23, TextureEncoding::Linear),
        Claim::ComputeAndBlits,
    )
}

pub(super) fn mip_chain_srgb_npot(ctx: &GpuContext) -> Result<CaseOutput> {
    check_mip_chain(
        ctx,
        &test_texture(29, 19, TextureEncoding::Srgb),
        Claim::ComputeAndBlits,
    )
}

/// Uploads `texture` (the GPU makes its chain as `claim` says), reads every level back
/// through graph passes, and checks each level against the CPU box filter of the level the
/// device made above it.
fn check_mip_chain(ctx: &GpuContext, texture: &Texture, claim: Claim) -> Result<CaseOutput> {
    claim.require(ctx, texture_format(texture), false)?;
    let (image, methods) = claim.uploader().texture(ctx, texture)?;
    let sizes: Vec<(u32, u32)> = (0..image.mip_levels())
        .map(|l| ((image.width() >> l).max(1), (image.height() >> l).max(1)))
        .collect();
    let readbacks: Vec<Readback> = sizes
        .iter()
        .map(|&(w, h)| Readback::new(ctx, w, h))
        .collect::<lightshow::Result<_>>()?;
    read_levels(ctx, &image, &readbacks)?;
    let actual: Vec<_> = readbacks.iter().map(Readback::rgba8).collect();
    // Each level against the box filter of the level the device made before it: one
    // rounding step each, rather than rounding differences accumulated down the chain.
    let downsample = match texture.encoding {
        TextureEncoding::Srgb => downsample_box_srgb,
        TextureEncoding::Linear => downsample_box,
    };
    let mut stepwise = vec![texture.pixels.to_rgba8()];
    stepwise.extend(actual.windows(2).map(|pair| downsample(&pair[0])));
    let note = format!(
        "{}x{} {:?}: levels 1.. made by {methods:?}",
        sizes[0].0, sizes[0].1, texture.encoding
    );
    let mut out = chain_output(&stepwise, &actual, note);
    out.checks = claim.checks(&methods);
    Ok(out)
}

/// The output of a mip-chain case: every level side by side, each within one step of its
/// stepwise CPU filter (one rounding of the device's filter arithmetic).
fn chain_output(stepwise: &[RgbaImage], actual: &[RgbaImage], note: String) -> CaseOutput {
    CaseOutput {
        expected: mosaic(stepwise),
        actual: mosaic(actual),
        certain: None,
        bounds: None,
        tolerance: Tolerance::within(1),
        checks: Vec::new(),
        notes: vec![note],
    }
}

pub(super) fn mip_chain_3d(ctx: &GpuContext) -> Result<CaseOutput> {
    // 12x8x6: sides go odd at different levels, so blits and the 3D compute pass both run.
    check_volume_chain(ctx, (12, 8, 6))
}

pub(super) fn mip_chain_3d_partial(ctx: &GpuContext) -> Result<CaseOutput> {
    // 7x5x3 -> 3x2x1 -> 1x1x1: scales of 7/3, 5/2 and 3 in the first step, so destination
    // texels cover source texels partly, in every direction.
    check_volume_chain(ctx, (7, 5, 3))
}

/// A hashed volume of `(w, h, d)` texels uploaded with a GPU chain, each level read back and
/// checked against the CPU 3D box filter of the level the device made above it.
fn check_volume_chain(ctx: &GpuContext, (w, h, d): (u32, u32, u32)) -> Result<CaseOutput> {
    Claim::ComputeAndBlits.require(ctx, Format::Rgba8Unorm, true)?;
    let texels: Vec<u8> = (0..w * h * d)
        .flat_map(|i| {
            let (x, y, z) = (i % w, (i / w) % h, i / (w * h));
            let hash = (x.wrapping_mul(73) ^ y.wrapping_mul(151) ^ z.wrapping_mul(283)) % 97;
            [(x * 21) as u8, (y * 31) as u8, (z * 42) as u8, 150 + hash as u8]
        })
        .collect();
    let level0 = VolumeLevel {
        width: w,
        height: h,
        depth: d,
        texels,
    };
    let uploader = Claim::ComputeAndBlits.uploader();
    let (image, methods) = uploader.volume(ctx, "mip test volume", &level0)?;
    let sizes: Vec<(u32, u32, u32)> = (0..image.mip_levels())
        .map(|l| ((w >> l).max(1), (h >> l).max(1), (d >> l).max(1)))
        .collect();
    // Each level's slices stacked vertically: the copy writes them one after another.
    let readbacks: Vec<Readback> = sizes
        .iter()
        .map(|&(lw, lh, ld)| Readback::new(ctx, lw, lh * ld))
        .collect::<lightshow::Result<_>>()?;
    read_levels(ctx, &image, &readbacks)?;
    let actual: Vec<RgbaImage> = readbacks.iter().map(Readback::rgba8).collect();
    let as_volume = |img: &RgbaImage, (lw, lh, ld): (u32, u32, u32)| VolumeLevel {
        width: lw,
        height: lh,
        depth: ld,
        texels: img.as_raw().clone(),
    };
    let mut stepwise = vec![RgbaImage::from_raw(w, h * d, level0.texels.clone()).expect("whole level")];
    for (i, pair) in actual.windows(2).enumerate() {
        let next = downsample_volume(&as_volume(&pair[0], sizes[i]));
        stepwise.push(
            RgbaImage::from_raw(next.width, next.height * next.depth, next.texels).expect("whole level"),
        );
    }
    let note = format!("{w}x{h}x{d}: levels 1.. made by {methods:?}");
    let mut out = chain_output(&stepwise, &actual, note);
    out.checks = Claim::ComputeAndBlits.checks(&methods);
    Ok(out)
}

/// Copies every level of `image` into the matching readback buffer, through graph passes.
fn read_levels(ctx: &GpuContext, image: &lightshow::gpu::Image, readbacks: &[Readback]) -> Result<()> {
    let buffers: Vec<&Buffer> = readbacks.iter().map(Readback::buffer).collect();
    read_levels_into(ctx, image, &buffers)
}

/// [`read_levels`] into plain host-visible buffers, for formats other than RGBA8.
fn read_levels_into(ctx: &GpuContext, image: &lightshow::gpu::Image, buffers: &[&Buffer]) -> Result<()> {
    let mut graph = FrameGraph::new(image.width(), image.height());
    let sampled = Access::SampledRead(lightshow::gpu::ShaderStage::Fragment).state();
    let texture = graph.import_image("texture", image, sampled, Some(sampled));
    for (level, &buffer) in buffers.iter().enumerate() {
        let level = level as u32;
        let mut target = graph.import_buffer(
            "level readback",
            buffer,
            SyncState::UNDEFINED,
            Some(Access::HostRead.state()),
        );
        graph
            .pass(&format!("read level {level}"), QueueType::Transfer)
            .read_range(texture, Access::TransferSrc, Subresources::level(level))
            .write(&mut target, Access::TransferDst)
            .record(move |pass| {
                pass.copy_level_to_buffer(texture, level, buffer);
                Ok(())
            });
    }
    graph.execute(ctx, &mut GraphCache::default())?;
    Ok(())
}

pub(super) fn mip_chain_wide(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::scene::TexturePixels;
    // 16-bit UNORM (20x12) and 32-bit float (13x9, values above 1): both go odd, so blits and
    // the compute pass storing each format run, then the compute pass alone; each level checked
    // in its own precision against the CPU box filter of the level above.
    let wide16 = image::ImageBuffer::from_fn(20, 12, |x, y| {
        image::Rgba([
            (x * 3000) as u16,
            (y * 5000) as u16,
            ((x * y) % 7 * 9000) as u16,
            65535,
        ])
    });
    let float = image::Rgba32FImage::from_fn(13, 9, |x, y| {
        image::Rgba([x as f32 * 0.25, y as f32 * 0.1, ((x + y) % 3) as f32, 1.0])
    });
    let mut notes = Vec::new();
    let mut checks = Vec::new();
    let mut previews = (Vec::new(), Vec::new());
    let textures = [
        Texture {
            name: "wide 16".into(),
            pixels: TexturePixels::Rgba16(std::sync::Arc::new(wide16)),
            encoding: TextureEncoding::Linear,
            sampler: lightshow::scene::DEFAULT_SAMPLER,
        },
        Texture {
            name: "float".into(),
            pixels: TexturePixels::Rgba32F(std::sync::Arc::new(float)),
            encoding: TextureEncoding::Linear,
            sampler: lightshow::scene::DEFAULT_SAMPLER,
        },
    ];
    // Each chain twice: blits where they can, then the compute pass alone, whose even levels
    // take its exact-halving path and odd ones the coverage loop.
    let runs = [Claim::ComputeAndBlits, Claim::Compute]
        .into_iter()
        .flat_map(|claim| textures.iter().map(move |texture| (claim, texture)));
    for (claim, texture) in runs {
        claim.require(ctx, texture_format(texture), false)?;
        let (image, methods) = claim.uploader().texture(ctx, texture)?;
        checks.extend(claim.checks(&methods));
        let texel_bytes = image.format().texel_bytes();
        let sizes: Vec<(u32, u32)> = (0..image.mip_levels())
            .map(|l| ((image.width() >> l).max(1), (image.height() >> l).max(1)))
            .collect();
        let buffers: Vec<Buffer> = sizes
            .iter()
            .map(|&(w, h)| {
                Buffer::new(
                    ctx,
                    "level readback",
                    u64::from(w * h) * texel_bytes,
                    BufferUsage::TRANSFER_DST,
                    BufferMemory::Readback,
                )
            })
            .collect::<lightshow::Result<_>>()?;
        read_levels_into(ctx, &image, &buffers.iter().collect::<Vec<_>>())?;
        let values: Vec<Vec<f64>> = buffers
            .iter()
            .map(|b| match &texture.pixels {
                TexturePixels::Rgba16(_) => b
                    .read()
                    .chunks_exact(2)
                    .map(|c| f64::from(u16::from_ne_bytes([c[0], c[1]])) / 65535.0)
                    .collect(),
                _ => b
                    .read()
                    .chunks_exact(4)
                    .map(|c| f64::from(f32::from_ne_bytes([c[0], c[1], c[2], c[3]])))
                    .collect(),
            })
            .collect();
        // 1 LSB for 16-bit (one rounding of the mean; measured 0.5); 2e-6 relative for float
        // (f32 sums of up to 9 weighted texels; measured 8.3e-7 on values up to 3).
        // The error in the format's own unit: LSBs for 16-bit, relative (to at least 1) for float.
        let sixteen = matches!(texture.pixels, TexturePixels::Rgba16(_));
        let (check_name, allowed) = if sixteen {
            ("worst_16_bit_error_lsb", 1.0)
        } else {
            ("worst_float_relative_error", 2e-6)
        };
        let unit = |e: f64, a: f64| {
            if sixteen {
                (e - a).abs() * 65535.0
            } else {
                (e - a).abs() / e.abs().max(1.0)
            }
        };
        let mut worst = 0.0f64;
        for (level, pair) in values.windows(2).enumerate() {
            let (w, h) = sizes[level];
            let expected = downsample_f64(&pair[0], (w, h, 1));
            for (e, a) in expected.iter().zip(&pair[1]) {
                worst = worst.max(unit(*e, *a));
            }
        }
        checks.push(Check::at_most(check_name, worst, allowed));
        notes.push(format!(
            "{} {:?}: levels 1.. made by {methods:?}, worst error {worst:.2e} ({check_name})",
            texture.name,
            image.format()
        ));
        // 8-bit previews of every level, for people to look at.
        let preview = |v: &[f64], (w, h): (u32, u32)| {
            RgbaImage::from_fn(w, h, |x, y| {
                let at = ((y * w + x) * 4) as usize;
                image::Rgba(std::array::from_fn(|c| {
                    lightshow::reference::colour::unorm8(v[at + c] as f32)
                }))
            })
        };
        previews.0.push(mosaic(
            &values
                .iter()
                .zip(&sizes)
                .map(|(v, &s)| preview(v, s))
                .collect::<Vec<_>>(),
        ));
        let mut stepwise = vec![preview(&values[0], sizes[0])];
        for (level, pair) in values.windows(2).enumerate() {
            stepwise.push(preview(
                &downsample_f64(&pair[0], (sizes[level].0, sizes[level].1, 1)),
                sizes[level + 1],
            ));
        }
        previews.1.push(mosaic(&stepwise));
    }
    let stack = |images: &[RgbaImage]| {
        let width = images.iter().map(|i| i.width()).max().unwrap_or(1);
        let mut out = RgbaImage::new(width, images.iter().map(|i| i.height()).sum());
        let mut y = 0;
        for image in images {
            image::imageops::replace(&mut out, image, 0, i64::from(y));
            y += image.height();
        }
        out
    };
    Ok(CaseOutput {
        expected: stack(&previews.1),
        actual: stack(&previews.0),
        certain: None,
        bounds: None,
        // The verdict is the per-value check above; the previews round to 8 bits.
        tolerance: Tolerance::within(1),
        checks,
        notes,
    })
}

pub(super) fn aliased_transients(ctx: &GpuContext) -> Result<CaseOutput> {
    use lightshow::graph::{ImageSize, TransientImageDesc};
    use lightshow::render::passes::opaque::{OpaqueTargets, SceneInputs, TargetLoad, add_opaque_pass};
    use lightshow::render::passes::output::add_output_pass;
    use lightshow::render::passes::post::HDR_FORMAT;
    use lightshow::render::{FramePlan, View};

    let scene = default_scene();
    let target = OffscreenTarget::new(ctx, SIZE.0, SIZE.1)?;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    // An ordinary frame first captures the environment, which the graph below samples.
    let mut slot = renderer.new_slot(ctx, target)?;
    renderer.render(ctx, &scene, &FramePlan::camera(), &mut slot)?;
    let view = View::of_camera(&scene.camera, SIZE.0, SIZE.1);
    renderer.prepare(ctx, &scene, &FramePlan::views(vec![view]), &mut slot)?;
    // The scene into t1, copied to t2, t2 copied to t3, t3 through the output transform: t1
    // and t3 never live at once, so with aliasing they share memory.
    let frame = |cache: &mut GraphCache| -> Result<(RgbaImage, lightshow::graph::FrameReport)> {
        let mut graph = FrameGraph::new(SIZE.0, SIZE.1);
        let scene_nodes = renderer.scene_gpu().import(&mut graph);
        let frame_nodes = slot.frame_data().import(&mut graph);
        let inputs = SceneInputs::of(
            renderer.scene_gpu(),
            slot.frame_data(),
            &scene_nodes,
            &frame_nodes,
        );
        let mut targets = OpaqueTargets::transient(&mut graph, ImageSize::Output);
        add_opaque_pass(
            &mut graph,
            inputs,
            0,
            &view,
            &mut targets,
            TargetLoad::Clear(scene.background),
        );
        let mut colour = targets.colour;
        for name in ["t2", "t3"] {
            let mut copy = graph.create_image(name, TransientImageDesc::new(ImageSize::Output, HDR_FORMAT));
            let (source, destination) = (colour, copy);
            graph
                .pass(&format!("copy to {name}"), QueueType::Transfer)
                .read(source, Access::TransferSrc)
                .write(&mut copy, Access::TransferDst)
                .record(move |pass| {
                    pass.blit_image(source, destination);
                    Ok(())
                });
            colour = copy;
        }
        let mut output = slot.target().import_colour(&mut graph);
        add_output_pass(
            &mut graph,
            renderer.output_pipeline(),
            scene.tonemap,
            colour,
            &mut output,
        );
        slot.target().add_readback_pass(&mut graph, output);
        let report = graph.execute(ctx, cache)?;
        Ok((slot.target().rgba8(), report))
    };
    let mut plain_cache = GraphCache::new(false);
    let (expected, plain) = frame(&mut plain_cache)?;
    let mut aliased_cache = GraphCache::new(true);
    let (actual, aliased) = frame(&mut aliased_cache)?;
    let saved = aliased.transient_bytes_requested - aliased.transient_bytes_allocated;
    if saved == 0 || plain.transient_bytes_allocated != plain.transient_bytes_requested {
        return Err(CaseError::CheckFailed(format!(
            "aliasing saved nothing: {} of {} bytes allocated",
            aliased.transient_bytes_allocated, aliased.transient_bytes_requested
        )));
    }
    // A second frame through the same cache reuses the compiled graph and its memory.
    let (again, second) = frame(&mut aliased_cache)?;
    if second.recompiled || aliased_cache.compiles() != 1 || again != actual {
        return Err(CaseError::CheckFailed(
            "the cached graph was recompiled or rendered differently".into(),
        ));
    }
    Ok(CaseOutput {
        expected,
        actual,
        certain: None,
        bounds: None,
        tolerance: Tolerance::EXACT,
        checks: Vec::new(),
        notes: vec![format!(
            "transient memory: {} bytes without aliasing, {} with, {saved} saved",
            aliased.transient_bytes_requested, aliased.transient_bytes_allocated
        )],
    })
}
