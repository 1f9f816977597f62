//! GPU tests on the real Vulkan device (lavapipe in CI), with validation and synchronization
//! validation required. Each conformance case in the library's registry is its own named
//! test; any validation message, at any point up to and including teardown, fails it. A
//! missing device or validation layer fails every test, loudly.

use std::path::PathBuf;

use libtest_mimic::{Arguments, Failed, Trial};
use lightshow::gpu::{ColourLoad, ContextOptions, GpuContext, ImageState};
use lightshow::render::{FramePlan, OffscreenTarget};
use lightshow_conform::{CaseReport, RunOptions, Verdict, registry, run_case, run_case_with};

fn artifacts_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("target"));
    target.join("conform-artifacts")
}

fn main() {
    let _ = env_logger::builder().is_test(true).try_init();
    let mut args = Arguments::from_args();
    // One case at a time unless `--test-threads` says otherwise: Debian 12's validation layer
    // races when one thread creates or destroys a device while another calls into a
    // different one (see tests/one_device/mod.rs), and every case makes its own device.
    if args.test_threads.is_none() {
        args.test_threads = Some(1);
    }
    // LIGHTSHOW_ARTIFACTS=all keeps the images of passing cases too, to look at them.
    let options = RunOptions {
        always_write_artifacts: std::env::var("LIGHTSHOW_ARTIFACTS").is_ok_and(|v| v == "all"),
        ..RunOptions::new(artifacts_dir())
    };
    let mut trials: Vec<Trial> = registry()
        .iter()
        .map(|case| {
            let options = options.clone();
            Trial::test(format!("conform::{}", case.name), move || {
                let report = run_case(case, &options);
                verdict_of(&report)
            })
        })
        .collect();
    trials.push(Trial::test(
        "validation_canary_fires_on_a_missing_layout_transition",
        canary_fires,
    ));
    trials.push(Trial::test("context_teardown_is_clean", teardown_is_clean));
    trials.push(Trial::test(
        "texture_verifier_rejects_the_wrong_sampler",
        verifier_rejects_wrong_sampler,
    ));
    trials.push(Trial::test(
        "texture_over_the_device_limit_is_an_error",
        texture_over_limit,
    ));
    trials.push(Trial::test(
        "default_mip_chains_follow_the_device_type",
        default_mip_preference,
    ));
    trials.push(Trial::test(
        "known_defect_with_a_wrong_signature_fails",
        wrong_signature_fails,
    ));
    libtest_mimic::run(&args, trials).exit();
}

/// A case's verdict as a test result: expected failures (and known defects no longer seen)
/// pass with a warning; an unsupported feature fails here, since the suite's own device
/// (lavapipe) has every feature the cases use.
fn verdict_of(report: &CaseReport) -> Result<(), Failed> {
    let name = report.name;
    if let Some(c) = report.comparison {
        log::info!("{name}: {c}");
    }
    for check in &report.checks {
        log::info!("{name}: {check}");
    }
    for note in &report.notes {
        log::info!("{name}: {note}");
    }
    match &report.verdict {
        Verdict::Pass => Ok(()),
        Verdict::ExpectedFailure(defect) => {
            log::warn!(
                "{name}: expected failure on `{}` (known defect `{defect}`):\n{}",
                report.device,
                report.problems.join("\n")
            );
            Ok(())
        }
        Verdict::DefectNotSeen(defect) => {
            log::warn!(
                "{name}: passed on `{}`, where the known defect `{defect}` was expected: the driver may be \
                 fixed; update crates/lightshow-conform/src/known-defects.toml",
                report.device
            );
            Ok(())
        }
        Verdict::Unsupported(_) | Verdict::Fail | Verdict::Crash(_) | Verdict::Timeout(_) => {
            Err(Failed::from(format!(
                "{name} on `{}` ({:?}):\n{}",
                report.device,
                report.verdict,
                report.problems.join("\n")
            )))
        }
    }
}

/// Known defects are matched by signature: faults injected into a known-defect case's output
/// (pixels outside the defect's region, too many pixels, a check outside its measured range)
/// fail it, even on the driver with the defect.
fn wrong_signature_fails() -> Result<(), Failed> {
    let find = |name: &str| registry().iter().find(|c| c.name == name).expect("registered");
    let options = RunOptions::new(artifacts_dir().join("injected"));
    let noperspective = find("texture_noperspective");
    let clean = run_case(noperspective, &options);
    let on_defect_driver = matches!(clean.verdict, Verdict::ExpectedFailure(_));
    log::info!("texture_noperspective as rendered: {:?}", clean.verdict);
    // 100 pixels in the middle of the left tile (lightshow's own affine mapping), 40 codes off.
    let off_region = run_case_with(noperspective, &options, |out| {
        for i in 0..100 {
            let p = out.actual.get_pixel_mut(30 + i % 10, 30 + i / 10);
            p.0[0] = p.0[0].wrapping_add(40);
        }
    });
    // The run the issue reported: thousands of pixels up to 190 codes off in the right tile.
    let everywhere = run_case_with(noperspective, &options, |out| {
        for p in out.actual.pixels_mut().skip(96).step_by(2) {
            p.0[1] = p.0[1].wrapping_add(190);
        }
    });
    let anisotropy = find("texture_anisotropy_round_footprint");
    let far_off = run_case_with(anisotropy, &options, |out| {
        for check in &mut out.checks {
            check.value = 60.0;
        }
    });
    let verdicts = [
        ("pixels outside the region", &off_region),
        ("thousands of pixels", &everywhere),
        ("a check outside its measured range", &far_off),
    ];
    for (what, report) in verdicts {
        if report.verdict != Verdict::Fail {
            return Err(format!(
                "{what}: {:?}, expected Fail: {:#?}",
                report.verdict, report.problems
            )
            .into());
        }
        if on_defect_driver && !report.problems.iter().any(|p| p.contains("does not explain")) {
            return Err(format!("{what}: the failure does not say the defect fails to explain it").into());
        }
    }
    Ok(())
}

/// Proves the canary works: copying from an image still in COLOR_ATTACHMENT_OPTIMAL (the
/// transition to TRANSFER_SRC_OPTIMAL left out on purpose) must raise a validation error.
fn canary_fires() -> Result<(), Failed> {
    let ctx = GpuContext::new(&ContextOptions::validated())?;
    let canary = ctx.canary();
    eprintln!("validation_canary_fires: the validation errors logged next are provoked on purpose");
    let target = OffscreenTarget::new(&ctx, 16, 16)?;
    ctx.submit_and_wait("missing transition", |rec| {
        // SAFETY: the transition starts from Undefined, and rendering begins in the layout
        // it moves to. The copy below breaks its precondition on purpose, so that the
        // validation layer has something to say; lavapipe copies whatever the layout.
        unsafe {
            rec.transition(
                &target.colour,
                ImageState::Undefined,
                ImageState::ColourAttachment,
            );
            rec.begin_rendering(&target.colour, ColourLoad::Clear([1.0, 0.0, 0.0, 1.0]), None);
        }
        rec.end_rendering();
        // Deliberately no ColourAttachment -> TransferSrc transition here.
        unsafe {
            target
                .readback
                .as_ref()
                .expect("an owned target")
                .record(rec, &target.colour)
        };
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
    let scene = lightshow::showcase::default_scene();
    let target = OffscreenTarget::new(&ctx, 32, 32)?;
    let mut renderer = lightshow::render::SceneRenderer::new(&ctx, &scene)?;
    let mut slot = renderer.new_slot(&ctx, target)?;
    let (image, _) = renderer.render(&ctx, &scene, &FramePlan::camera(), &mut slot)?;
    if image.pixels().all(|p| p == image.get_pixel(0, 0)) {
        return Err("the scene rendered as a single colour".into());
    }
    // The slot outlives its renderer: nothing of either may leak or be destroyed twice.
    drop(renderer);
    drop(slot);
    drop(ctx);
    match canary.count() {
        0 => Ok(()),
        n => Err(format!("{n} validation message(s) by teardown: {:#?}", canary.messages()).into()),
    }
}

/// The lookup verifier is not a rubber stamp: trilinear output checked against the bounds
/// for nearest filtering (and for a +1 LOD bias) must fail on many pixels.
fn verifier_rejects_wrong_sampler() -> Result<(), Failed> {
    use lightshow::gpu::Format;
    use lightshow::gpu::SamplerCache;
    use lightshow::reference::colour::unorm8_to_f32;
    use lightshow::reference::texture::TextureLevel;
    use lightshow::render::upload_levels;
    use lightshow::sampling::SamplerDesc;
    use lightshow_conform::compare::{Tolerance, compare_within};
    use lightshow_conform::renderers::{TexturedDraw, TexturedQuadRenderer, UvMapping};
    use lightshow_conform::texture_cases::{CLEAR, TILE, test_chain, tilted_plane};
    use lightshow_conform::texture_verify::{LookupOutput, LookupPrecision, QuadScene, textured_quad_bounds};

    let ctx = GpuContext::new(&ContextOptions::validated())?;
    let canary = ctx.canary();
    let chain = test_chain();
    let (texture, _) = upload_levels(&ctx, "verifier test", Format::Rgba8Unorm, &chain)?;
    let levels: Vec<TextureLevel> = chain.iter().map(TextureLevel::from_rgba8).collect();
    let target = OffscreenTarget::new(&ctx, TILE.0, TILE.1)?;
    let samplers = SamplerCache::default();
    let quad = tilted_plane();
    let renderer = TexturedQuadRenderer::new(&ctx)?;
    let sampler = samplers.get(&ctx, &SamplerDesc::TRILINEAR)?;
    let draw = TexturedDraw {
        quad: &quad,
        texture: &texture,
        sampler: &sampler,
        mapping: UvMapping::Perspective,
        clear: CLEAR.map(unorm8_to_f32),
    };
    let actual = renderer.render(&ctx, &target, &draw)?;
    let caps = ctx.capabilities();
    let precision = LookupPrecision {
        sub_texel_bits: caps.sub_texel_precision_bits,
        mipmap_bits: caps.mipmap_precision_bits,
    };
    let tolerance = Tolerance {
        max_channel_error: 2,
        max_outliers: 0,
    };
    let mut outcomes = Vec::new();
    for (what, desc) in [
        ("own", SamplerDesc::TRILINEAR),
        ("nearest", SamplerDesc::NEAREST),
        (
            "biased",
            SamplerDesc {
                lod_bias: 1.0,
                ..SamplerDesc::TRILINEAR
            },
        ),
    ] {
        let scene = QuadScene {
            quad: &quad,
            width: TILE.0,
            height: TILE.1,
            clear: CLEAR,
            perspective: true,
            output: LookupOutput::Stored,
        };
        let b = textured_quad_bounds(&scene, &levels, &desc, precision);
        let c = compare_within(&b.lo, &b.hi, &actual, Some(&b.certain), tolerance);
        outcomes.push((what, c.outliers, c.compared));
    }
    log::info!("verifier outliers (case, outliers, compared): {outcomes:?}");
    drop((renderer, sampler, samplers, target, texture));
    drop(ctx);
    if canary.count() > 0 {
        return Err(format!("validation: {:#?}", canary.messages()).into());
    }
    match outcomes.as_slice() {
        [("own", 0, _), ("nearest", n, _), ("biased", b, _)] if *n > 100 && *b > 100 => Ok(()),
        _ => Err(format!("expected (own: 0, nearest: >100, biased: >100) outliers, got {outcomes:?}").into()),
    }
}

/// A texture wider than `maxImageDimension2D` is refused with its name and the limit, before
/// any Vulkan object is made for it.
fn texture_over_limit() -> Result<(), Failed> {
    use lightshow::render::upload_texture;
    use lightshow::scene::{Texture, TextureEncoding};

    let ctx = GpuContext::new(&ContextOptions::validated())?;
    let canary = ctx.canary();
    let limit = ctx.capabilities().max_image_dimension_2d;
    let texture = Texture::rgba8(
        "too wide.png",
        image::RgbaImage::new(limit + 1, 1),
        TextureEncoding::Srgb,
    );
    let message = match upload_texture(&ctx, &texture) {
        Ok(_) => return Err("an over-limit texture was accepted".into()),
        Err(e) => e.to_string(),
    };
    drop(ctx);
    if canary.count() > 0 {
        return Err(format!("validation: {:#?}", canary.messages()).into());
    }
    if message.contains("too wide.png") && message.contains("maxImageDimension2D") {
        Ok(())
    } else {
        Err(format!("unclear message: {message}").into())
    }
}

/// The default uploader makes a power-of-two chain by blits on a GPU and by the compute pass
/// on a CPU device (where each blit format costs a shader compile per process).
fn default_mip_preference() -> Result<(), Failed> {
    use lightshow::render::{MipMethod, MipPreference, upload_texture};
    use lightshow::scene::{Texture, TextureEncoding};

    let ctx = GpuContext::new(&ContextOptions::validated())?;
    let canary = ctx.canary();
    let texture = Texture::rgba8("64x64", image::RgbaImage::new(64, 64), TextureEncoding::Srgb);
    let (_, methods) = upload_texture(&ctx, &texture)?;
    let (preference, wanted) = if ctx.device_info().is_cpu() {
        (MipPreference::Compute, MipMethod::Compute)
    } else {
        (MipPreference::Blits, MipMethod::Blit)
    };
    let result = if MipPreference::for_device(&ctx) != preference {
        Err(format!(
            "{} prefers {:?}",
            ctx.device_info().name,
            MipPreference::for_device(&ctx)
        ))
    } else if methods.len() != 6 || methods.iter().any(|&m| m != wanted) {
        Err(format!("levels made by {methods:?}, not all by {wanted:?}"))
    } else {
        Ok(())
    };
    drop(ctx);
    if canary.count() > 0 {
        return Err(format!("validation: {:#?}", canary.messages()).into());
    }
    result.map_err(Failed::from)
}
