//! `lightshow conform --random N --seed S` and `--case-from FILE`: randomized differential
//! cases against the CPU oracle, with validation on unless `--no-validate`, a progress bar,
//! a summary (`random-summary.json`) and a reproducer file per disagreement.

use std::path::Path;

use anyhow::{Context, Result, bail};
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow_conform::random::{self, Area, RandomRig, RandomRun, Reproducer};

/// What `lightshow conform` passes on for a random run.
pub struct RandomArgs<'a> {
    /// `--random N`.
    pub count: Option<u64>,
    /// `--seed`.
    pub seed: u64,
    /// `--random-areas`.
    pub areas: &'a [Area],
    /// `--case-from FILE`.
    pub case_from: Option<&'a Path>,
    /// `--report`.
    pub report: &'a Path,
}

/// The summary file, `random-summary.json`.
#[derive(serde::Serialize)]
struct SummaryFile<'a> {
    lightshow: &'static str,
    device: &'a str,
    driver: &'a str,
    validation: bool,
    seed: u64,
    cases: u64,
    areas: Vec<&'static str>,
    duration_s: f64,
    per_area: Vec<AreaCount>,
    /// Reproducer files, relative to the report directory.
    reproducers: Vec<String>,
}

#[derive(serde::Serialize)]
struct AreaCount {
    area: &'static str,
    ran: u64,
    disagreed: u64,
}

pub fn random(options: &ContextOptions, no_validate: bool, args: &RandomArgs<'_>) -> Result<()> {
    let ctx = GpuContext::new(&crate::conform::validated(options, no_validate))?;
    std::fs::create_dir_all(args.report)
        .with_context(|| format!("cannot create {}", args.report.display()))?;
    if let Some(path) = args.case_from {
        return rerun(&ctx, path, args.report);
    }
    let count = args.count.expect("--random or --case-from is given");
    if args.areas.is_empty() {
        bail!(
            "--random-areas names no area; the areas are {}",
            Area::ALL.map(Area::name).join(", ")
        );
    }
    let run = RandomRun {
        seed: args.seed,
        count,
        areas: args.areas.to_vec(),
        max_reported: 20,
        max_shrink_steps: 400,
    };
    let bar = indicatif::ProgressBar::new(count);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} ETA {eta} {msg}")
            .expect("a valid template"),
    );
    let summary = random::run(&ctx, &run, args.report, |done, summary| {
        if done % 64 == 0 || done == count {
            bar.set_position(done);
            let disagreed: u64 = summary.disagreed.values().sum();
            bar.set_message(format!("{disagreed} disagreement(s)"));
        }
    })?;
    bar.finish_and_clear();
    let info = ctx.device_info().clone();
    let files: Vec<String> = summary
        .reproducers
        .iter()
        .map(|r| format!("random/{}.toml", random::reproducer_stem(r)))
        .collect();
    let file = SummaryFile {
        lightshow: env!("CARGO_PKG_VERSION"),
        device: &info.name,
        driver: &info.driver,
        validation: ctx.validation_enabled(),
        seed: args.seed,
        cases: count,
        areas: run.areas.iter().map(|a| a.name()).collect(),
        duration_s: summary.duration.as_secs_f64(),
        per_area: run
            .areas
            .iter()
            .map(|&a| AreaCount {
                area: a.name(),
                ran: summary.ran.get(&a).copied().unwrap_or(0),
                disagreed: summary.disagreed.get(&a).copied().unwrap_or(0),
            })
            .collect(),
        reproducers: files.clone(),
    };
    let json = serde_json::to_string_pretty(&file).expect("plain data");
    lightshow::output::write_bytes_atomic(&args.report.join("random-summary.json"), json.as_bytes())?;
    let disagreed: u64 = summary.disagreed.values().sum();
    println!(
        "{count} random cases (seed {}) on {} in {:.1} s: {}",
        args.seed,
        info.name,
        summary.duration.as_secs_f64(),
        file.per_area
            .iter()
            .map(|a| format!("{} {} ({} disagree)", a.ran, a.area, a.disagreed))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if disagreed > 0 {
        for (reproducer, path) in summary.reproducers.iter().zip(&files) {
            println!(
                "disagreement: case {} ({} shrinking steps): {}\n  rerun: lightshow conform --case-from {}",
                reproducer.index,
                reproducer.shrink_steps,
                reproducer.problem,
                args.report.join(path).display()
            );
        }
        bail!(
            "{disagreed} random case(s) disagree with the oracle; {} reproducer(s) in {}",
            files.len(),
            args.report.join("random").display()
        );
    }
    Ok(())
}

/// `--case-from FILE`: the shrunk case of a reproducer, judged again, its images written.
fn rerun(ctx: &GpuContext, path: &Path, report: &Path) -> Result<()> {
    let reproducer = Reproducer::read(path)?;
    let stem = random::reproducer_stem(&reproducer);
    let judged = RandomRig::new(ctx).judge(&reproducer.case);
    if let Some(out) = &judged.output {
        let artifacts = random::write_images(out, &report.join("images").join(format!("case-from-{stem}")))?;
        println!("images: {artifacts}");
    }
    match judged.problem {
        None => {
            println!(
                "{stem} (seed {}) agrees with the oracle on {}",
                reproducer.seed,
                ctx.device_info().name
            );
            Ok(())
        }
        Some(problem) => bail!("{stem} (seed {}) disagrees: {problem}", reproducer.seed),
    }
}
