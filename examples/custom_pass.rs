//! An engine's first hour with lightshow: create a context (validation on), build a frame of
//! its own from lightshow's pass functions with a pass of its own in the middle, see what the
//! graph decided (order, barriers, culling, per-pass GPU time), and write a PNG.
//!
//! The frame: the opaque pass draws the built-in scene into an HDR image, a grayscale post
//! pass follows, then **our pass** copies the HDR image into a host buffer of ours (an engine
//! would meter exposure from it), then the output transform and the readback.
//!
//! `cargo run --example custom_pass -- out.png`

use lightshow::gpu::{Access, ContextOptions, GpuContext, Readback, SyncState, Validation};
use lightshow::graph::{DeviceFormats, FrameGraph, GraphCache, ImageSize, QueueType};
use lightshow::output::write_png_atomic;
use lightshow::render::passes::opaque::{OpaqueTargets, SceneInputs, TargetLoad, add_opaque_pass};
use lightshow::render::passes::output::add_output_pass;
use lightshow::render::passes::post::{HDR_FORMAT, PostEffect, add_post_pass};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer, View};
use lightshow::showcase::default_scene;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "custom_pass.png".into());
    let ctx = GpuContext::new(&ContextOptions {
        validation: Validation::IfAvailable,
        ..ContextOptions::default()
    })?;
    println!(
        "device: {} ({})",
        ctx.device_info().name,
        ctx.device_info().driver
    );

    let scene = default_scene();
    let (width, height) = (640, 360);
    let mut renderer = SceneRenderer::new(&ctx, &scene)?;
    // The frame slot: our target, and the per-frame buffers the renderer writes.
    let mut slot = renderer.new_slot(&ctx, OffscreenTarget::new(&ctx, width, height)?)?;
    // Our buffer: the HDR image's texels, for the host to read after the frame.
    let ours = Readback::of_format(&ctx, width, height, HDR_FORMAT)?;

    // One ordinary frame first: it captures the showcase's environment cube, which the
    // hand-built frames below sample but do not capture again.
    renderer.render(&ctx, &scene, &FramePlan::camera(), &mut slot)?;
    let mut cache = GraphCache::default().with_timing(true);
    for frame in 0..2 {
        // The renderer writes this frame's views, transforms and lights.
        let view = View::of_camera(&scene.camera, width, height);
        renderer.prepare(&ctx, &scene, &FramePlan::views(vec![view]), &mut slot)?;
        let target = slot.target();

        let mut graph = FrameGraph::new(width, height);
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
        // The grayscale post pass rewrites the colour in place.
        let mut grey = targets.colour;
        let post = renderer.post_pipelines(&ctx)?;
        add_post_pass(&mut graph, post, PostEffect::Grayscale, &mut grey);

        // Our own pass: declare what it reads and writes, and record its commands. The graph
        // puts the barriers around it and never culls it (it writes an imported buffer).
        let mut our_buffer = graph.import_buffer(
            "our copy",
            ours.buffer(),
            SyncState::UNDEFINED,
            Some(Access::HostRead.state()),
        );
        let buffer = ours.buffer();
        graph
            .pass("our HDR copy", QueueType::Transfer)
            .read(grey, Access::TransferSrc)
            .write(&mut our_buffer, Access::TransferDst)
            .record(move |pass| {
                pass.copy_image_to_buffer(grey, buffer);
                Ok(())
            });

        let mut output = target.import_colour(&mut graph);
        add_output_pass(
            &mut graph,
            renderer.output_pipeline(),
            scene.tonemap,
            grey,
            &mut output,
        );
        target.add_readback_pass(&mut graph, output);

        if frame == 0 {
            // Look at the frame before running it: the graph compiles without recording.
            let compiled = graph.compile(&DeviceFormats::query(&ctx))?;
            println!(
                "{} passes, {} barriers, {} culled",
                compiled.passes.len(),
                compiled.barrier_count(),
                compiled.culled.len()
            );
        }
        // Run it through one cache: the second frame reuses the compiled graph and memory.
        let report = graph.execute(&ctx, &mut cache)?;
        println!(
            "frame {frame}: recompiled {}, {:?} on the CPU",
            report.recompiled, report.cpu
        );
        for pass in &report.passes {
            println!("  {:<16} {:?} on the GPU", pass.name, pass.gpu);
        }
        let texels = ours.rgba_f32();
        let mean = texels.iter().map(|t| t[0]).sum::<f32>() / texels.len() as f32;
        println!("  our pass saw a mean linear intensity of {mean:.3}");
        if frame == 1 {
            write_png_atomic(path.as_ref(), &target.rgba8())?;
        }
    }
    let canary = ctx.canary();
    drop((renderer, ours, slot, ctx));
    println!("wrote {path}; validation messages: {}", canary.count());
    Ok(())
}
