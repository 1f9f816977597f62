//! GPU tests on the real Vulkan device (lavapipe in CI), with validation and synchronization
//! validation required. Each conformance case in the library's registry is its own named
//! test; any validation message, at any point up to and including teardown, fails it. A
//! missing device or validation layer fails every test, loudly.

use std::path::PathBuf;

use libtest_mimic::{Arguments, Failed, Trial};
use lightshow::conform::{RunOptions, registry, run_case};
use lightshow::gpu::{ColourLoad, ContextOptions, GpuContext, ImageState};
use lightshow::render::OffscreenTarget;

fn artifacts_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
    target.join("conform-artifacts")
}

fn main() {
    let _ = env_logger::builder().is_test(true).try_init();
    let args = Arguments::from_args();
    // LIGHTSHOW_ARTIFACTS=all keeps the images of passing cases too, to look at them.
    let options = RunOptions {
        context: ContextOptions::validated(),
        artifacts_dir: artifacts_dir(),
        always_write_artifacts: std::env::var("LIGHTSHOW_ARTIFACTS").is_ok_and(|v| v == "all"),
    };
    let mut trials: Vec<Trial> = registry()
        .iter()
        .map(|case| {
            let options = options.clone();
            Trial::test(format!("conform::{}", case.name), move || {
                let report = run_case(case, &options);
                match report.failure {
                    None => {
                        if let Some(c) = report.comparison {
                            log::info!("{}: {c}", case.name);
                        }
                        for note in &report.notes {
                            log::info!("{}: {note}", case.name);
                        }
                        Ok(())
                    }
                    Some(failure) => Err(Failed::from(format!(
                        "{} on `{}`:\n{failure}",
                        case.name, report.device
                    ))),
                }
            })
        })
        .collect();
    trials.push(Trial::test(
        "validation_canary_fires_on_a_missing_layout_transition",
        canary_fires,
    ));
    trials.push(Trial::test("context_teardown_is_clean", teardown_is_clean));
    libtest_mimic::run(&args, trials).exit();
}

/// Proves the canary works: copying from an image still in COLOR_ATTACHMENT_OPTIMAL (the
/// transition to TRANSFER_SRC_OPTIMAL left out on purpose) must raise a validation error.
fn canary_fires() -> Result<(), Failed> {
    let ctx = GpuContext::new(&ContextOptions::validated())?;
    let canary = ctx.canary();
    eprintln!("validation_canary_fires: the validation errors logged next are provoked on purpose");
    let target = OffscreenTarget::new(&ctx, 16, 16)?;
    ctx.submit_and_wait("missing transition", |rec| {
        rec.transition(
            &target.colour,
            ImageState::Undefined,
            ImageState::ColourAttachment,
        );
        rec.begin_rendering(&target.colour, ColourLoad::Clear([1.0, 0.0, 0.0, 1.0]), None);
        rec.end_rendering();
        // Deliberately no ColourAttachment -> TransferSrc transition here.
        target.readback.record(rec, &target.colour);
        Ok(())
    })?;
    drop(target);
    drop(ctx);
    let messages = canary.messages();
    if canary.count() == 0 {
        return Err("the validation canary stayed silent on a copy from the wrong layout".into());
    }
    if !messages.iter().any(|m| m.to_lowercase().contains("layout")) {
        return Err(format!("the canary fired, but not about the layout: {messages:#?}").into());
    }
    Ok(())
}

/// A context used for real work and then dropped reports nothing at teardown (validation's
/// object tracking names any VkObject left alive).
fn teardown_is_clean() -> Result<(), Failed> {
    let ctx = GpuContext::new(&ContextOptions::validated())?;
    if !ctx.validation_enabled() {
        return Err("validation is not enabled".into());
    }
    let canary = ctx.canary();
    let scene = lightshow::scene::default_scene();
    let target = OffscreenTarget::new(&ctx, 32, 32)?;
    let mut renderer = lightshow::render::SceneRenderer::new(&ctx, &scene)?;
    let (image, _) = renderer.render(&ctx, &scene, &target)?;
    if image.pixels().all(|p| p == image.get_pixel(0, 0)) {
        return Err("the scene rendered as a single colour".into());
    }
    drop(renderer);
    drop(target);
    drop(ctx);
    match canary.count() {
        0 => Ok(()),
        n => Err(format!("{n} validation message(s) by teardown: {:#?}", canary.messages()).into()),
    }
}
