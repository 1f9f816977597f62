//! Mip-chain generation for a 4096² RGBA8 texture: on the GPU as frame-graph passes, against a
//! CPU chain built with the image crate, measured in the same process (run with
//! `cargo bench --bench mips`). On lavapipe the "GPU" is the CPU too.

use std::time::{Duration, Instant};

use lightshow::gpu::{ContextOptions, Format, GpuContext, Validation};
use lightshow::reference::mip::mip_chain;
use lightshow::render::{full_mip_levels, upload_levels, upload_texture};
use lightshow::scene::{Texture, TextureEncoding};

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    median(
        (0..runs)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(f());
                t.elapsed()
            })
            .collect(),
    )
}

fn main() {
    // `cargo bench` passes --bench; under `cargo test` this runs once, small, as a smoke test.
    let full = std::env::args().any(|a| a == "--bench");
    let (size, runs) = if full { (4096, 5) } else { (256, 1) };
    bench(size, runs);
}

fn bench(size: u32, runs: usize) {
    let ctx = match GpuContext::new(&ContextOptions {
        validation: Validation::Off,
        ..ContextOptions::default()
    }) {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("no Vulkan device for the mip benchmark: {e}");
            std::process::exit(1);
        }
    };
    let image = image::RgbaImage::from_fn(size, size, |x, y| {
        image::Rgba([(x % 251) as u8, (y % 241) as u8, ((x ^ y) % 239) as u8, 255])
    });
    let texture = Texture::rgba8("bench texture", image.clone(), TextureEncoding::Linear);
    let levels = full_mip_levels(size, size);

    // Baseline: the image crate, each level resized from the one above (triangle filter).
    let image_crate = time(runs, || {
        let mut chain = vec![image.clone()];
        for level in 1..levels {
            let (w, h) = ((size >> level).max(1), (size >> level).max(1));
            let next =
                image::imageops::resize(chain.last().unwrap(), w, h, image::imageops::FilterType::Triangle);
            chain.push(next);
        }
        chain
    });
    let reference = time(runs, || mip_chain(&image));
    // The GPU path: upload level 0 and generate the rest with graph passes.
    let gpu = time(runs, || upload_texture(&ctx, &texture).expect("upload"));
    // The same upload with every level given, to separate transfer from generation.
    let chain = mip_chain(&image);
    let upload_only = time(runs, || {
        upload_levels(&ctx, "bench texture", Format::Rgba8Unorm, &chain).expect("upload")
    });
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "{size}x{size} RGBA8 mip chain ({levels} levels) on `{}`, median of {runs}:",
        ctx.device_info().name
    );
    println!(
        "  CPU, image crate resize (baseline): {:>8.1} ms",
        ms(image_crate)
    );
    println!(
        "  CPU, lightshow box filter:          {:>8.1} ms ({:.2}x)",
        ms(reference),
        reference.as_secs_f64() / image_crate.as_secs_f64()
    );
    println!(
        "  GPU graph passes, incl. upload:     {:>8.1} ms ({:.2}x)",
        ms(gpu),
        gpu.as_secs_f64() / image_crate.as_secs_f64()
    );
    println!(
        "  upload of a CPU-made chain:         {:>8.1} ms",
        ms(upload_only)
    );
    println!(
        "  GPU generation alone (difference):  {:>8.1} ms ({:.2}x)",
        ms(gpu.saturating_sub(upload_only)),
        gpu.saturating_sub(upload_only).as_secs_f64() / image_crate.as_secs_f64()
    );
}
