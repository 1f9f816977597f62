//! `lightshow conform`: every conformance case on the chosen device with validation on, in
//! parallel jobs, with a progress bar; the report (HTML, JSON, JUnit, deqp-runner CSVs) in
//! the report directory.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result, bail};
use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow_conform::report::{Expectations, Row, Status};
use lightshow_conform::run_info::RunInfo;
use lightshow_conform::{Case, RunOptions, registry, run_case};

#[derive(clap::Args)]
pub struct ConformArgs {
    /// Run only the cases whose name or a tag matches one of these globs (`fog_*`, `pbr`,
    /// `*mirror*`; several separated by commas).
    #[arg(long, value_delimiter = ',')]
    filter: Vec<String>,
    /// Where the report goes (created; images under `images/`).
    #[arg(long, default_value = "conform-report")]
    report: PathBuf,
    /// Cases run at once (each on its own device context).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// List the cases (name and tags) and exit.
    #[arg(long)]
    list: bool,
    /// Expected results, lines of `case,Status` (deqp-runner's `*-fails.txt`; a
    /// `results.csv` serves too).
    #[arg(long)]
    baseline: Option<PathBuf>,
    /// Cases that may fail intermittently: unanchored regular expressions, one a line (may
    /// be given more than once).
    #[arg(long)]
    flakes: Vec<PathBuf>,
    /// Cases not to run: unanchored regular expressions, one a line (may be given more than
    /// once).
    #[arg(long)]
    skips: Vec<PathBuf>,
    /// Exit 0 when the only failures are unexpected improvements (a case passing that the
    /// baseline or a known defect expects to fail); deqp-runner always fails the run.
    #[arg(long)]
    allow_unexpected_improvement: bool,
    /// Run each case in a child process, as deqp-runner does: a driver crash ends that case
    /// as `Crash` and the run goes on; a case past `--timeout` is killed (`Timeout`).
    #[arg(long)]
    isolate: bool,
    /// Seconds a case may run before it is killed and recorded as `Timeout` (with
    /// `--isolate`; deqp-runner's default).
    #[arg(long, default_value_t = 60.0, value_parser = positive_seconds)]
    timeout: f64,
    /// Run only cases whose name one of these unanchored regular expressions matches
    /// (deqp-runner's `-t`; may be given more than once).
    #[arg(long = "include-tests", short = 't')]
    include_tests: Vec<String>,
    /// Run every N-th case of the registry (deqp-runner's `--fraction`), for splitting a run
    /// across machines.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    fraction: u32,
    /// Which of the `--fraction` parts, from 1 (deqp-runner's `--fraction-start`).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    fraction_start: u32,
    /// Run N randomized differential cases instead of the registry: parameters drawn at
    /// random (from `--seed`) in the areas the CPU oracle covers, each checked against it.
    /// A disagreement is shrunk and written as a reproducer under the report's `random/`.
    #[arg(
        long,
        value_name = "N",
        conflicts_with_all = ["case_from", "list", "isolate", "filter", "include_tests", "baseline", "flakes", "skips", "jobs"]
    )]
    random: Option<u64>,
    /// The seed of `--random`: case i of a seed is the same on every machine.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The areas `--random` draws from, taking turns (sampler, raster, fog, blend, lights, combiners,
    /// maps).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "sampler,raster,fog,blend,lights,combiners,maps"
    )]
    random_areas: Vec<lightshow_conform::random::Area>,
    /// Rerun one random case from the reproducer file `--random` wrote.
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with_all = ["list", "isolate", "filter", "include_tests", "baseline", "flakes", "skips", "jobs"]
    )]
    case_from: Option<PathBuf>,
    /// (Internal: the child of `--isolate`.) Run this one case and write its result.
    #[arg(long, hide = true, requires = "result_file")]
    run_one: Option<String>,
    /// (Internal: the child of `--isolate`.) Where the case's result goes.
    #[arg(long, hide = true)]
    result_file: Option<PathBuf>,
}

fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 => Ok(s),
        _ => Err(format!("`{text}` is not a positive number of seconds")),
    }
}

/// deqp-runner's selection: `--fraction` first, over the whole list (so the parts of a run
/// split across machines stay the same whatever the filters), then `--include-tests` and
/// `--filter`. deqp-runner shuffles its caselist first with a fixed seed; lightshow keeps the
/// registry's order, whose neighbours are alike, so each part gets a mix.
fn select(args: &ConformArgs) -> Result<Vec<&'static Case>> {
    let patterns = args
        .filter
        .iter()
        .map(|f| glob::Pattern::new(f).with_context(|| format!("--filter {f} is not a glob")))
        .collect::<Result<Vec<_>>>()?;
    let include = args
        .include_tests
        .iter()
        .map(|t| {
            regex::Regex::new(t).with_context(|| format!("--include-tests {t} is not a regular expression"))
        })
        .collect::<Result<Vec<_>>>()?;
    if args.fraction_start > args.fraction {
        bail!(
            "--fraction-start {} is past --fraction {}: the parts are 1 to {}",
            args.fraction_start,
            args.fraction,
            args.fraction
        );
    }
    Ok(registry()
        .iter()
        .skip(args.fraction_start as usize - 1)
        .step_by(args.fraction as usize)
        .filter(|c| include.is_empty() || include.iter().any(|r| r.is_match(c.name)))
        .filter(|c| patterns.is_empty() || patterns.iter().any(|p| c.matches(p)))
        .collect())
}

/// `options` with validation required: it is what makes a verdict count, in release builds
/// too, unless `--no-validate` turns it off (and then every report says so).
pub fn validated(options: &ContextOptions, no_validate: bool) -> ContextOptions {
    let mut context = options.clone();
    context.validation = if no_validate {
        log::warn!("--no-validate: verdicts will not count validation messages; the report says so");
        Validation::Off
    } else {
        Validation::Required
    };
    context
}

pub fn conform(options: &ContextOptions, no_validate: bool, args: &ConformArgs) -> Result<()> {
    if args.random.is_some() || args.case_from.is_some() {
        let random = crate::random::RandomArgs {
            count: args.random,
            seed: args.seed,
            areas: &args.random_areas,
            case_from: args.case_from.as_deref(),
            report: &args.report,
        };
        return crate::random::random(options, no_validate, &random);
    }
    let started = (std::time::SystemTime::now(), std::time::Instant::now());
    let cases = select(args)?;
    if cases.is_empty() {
        let mut given = Vec::new();
        if !args.filter.is_empty() {
            given.push(format!("--filter {}", args.filter.join(",")));
        }
        for t in &args.include_tests {
            given.push(format!("--include-tests {t}"));
        }
        if args.fraction > 1 {
            given.push(format!(
                "--fraction {} --fraction-start {}",
                args.fraction, args.fraction_start
            ));
        }
        bail!(
            "{} {} no case (`lightshow conform --list` names them)",
            given.join(" with "),
            if given.len() == 1 { "matches" } else { "match" }
        );
    }
    if args.list {
        for case in &cases {
            println!("{} [{}]", case.name, case.tags().join(", "));
        }
        return Ok(());
    }
    if args.jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    let expectations = Expectations::load(args.baseline.as_deref(), &args.flakes, &args.skips)?;
    let context = validated(options, no_validate);
    // Children are processes of their own: the layer's race between devices of one process
    // cannot happen there.
    if args.jobs > 1 && context.validation == Validation::Required && !args.isolate {
        log::warn!(
            "--jobs {} with validation: the Khronos validation layer (Debian 12's 1.3.239 among others) can crash when one job creates or destroys its device while another draws (KhronosGroup/Vulkan-ValidationLayers#4391); use --jobs 1 or --isolate if a run dies with SIGSEGV",
            args.jobs
        );
    }
    let device = GpuContext::new(&context)?.device_info().clone();
    std::fs::create_dir_all(&args.report)
        .with_context(|| format!("cannot create {}", args.report.display()))?;
    let report_dir = args.report.canonicalize()?;
    let run_options = RunOptions {
        context: context.clone(),
        always_write_artifacts: true,
        ..RunOptions::new(report_dir.join("images"))
    };
    if let (Some(name), Some(result_file)) = (&args.run_one, &args.result_file) {
        let case = registry()
            .iter()
            .find(|c| c.name == name)
            .with_context(|| format!("--run-one {name}: no such case"))?;
        return crate::isolate::run_one(case, &run_options, result_file);
    }
    let isolation = args.isolate.then(|| {
        let mut global_args: Vec<std::ffi::OsString> = Vec::new();
        if let Some(device) = &options.device {
            global_args.extend(["--device".into(), device.into()]);
        }
        if no_validate {
            global_args.push("--no-validate".into());
        }
        crate::isolate::Isolation {
            exe: std::env::current_exe().unwrap_or_else(|_| "lightshow".into()),
            global_args,
            report_dir: report_dir.clone(),
            timeout: std::time::Duration::from_secs_f64(args.timeout),
        }
    });
    let run = |case: &'static Case| match &isolation {
        Some(isolation) => crate::isolate::run_isolated(case, isolation),
        None => {
            // Without --isolate a driver crash ends the whole run: name the case first.
            log::info!("running {}", case.name);
            run_case(case, &run_options)
        }
    };

    let bar = indicatif::ProgressBar::new(cases.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} {msg}")
            .expect("a valid template"),
    );
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<Row<'static>>>> = Mutex::new((0..cases.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.min(cases.len()) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&case) = cases.get(i) else { break };
                    let row = if expectations.skipped(case.name) {
                        Row {
                            case,
                            report: None,
                            status: Status::Skip,
                        }
                    } else {
                        bar.set_message(case.name);
                        let mut report = run(case);
                        let mut status = expectations.status(&report);
                        if !status.is_success() {
                            // deqp-runner's flake detection: run it again; another ending
                            // makes it a flake (the second run's images are the ones kept).
                            bar.set_message(format!("{} (again)", case.name));
                            let again = run(case);
                            let second = expectations.status(&again);
                            status = lightshow_conform::report::after_rerun(status, second);
                            if status == Status::Flake {
                                report = again;
                            }
                        }
                        if !status.is_success() {
                            bar.println(format!("{status} {}: {}", case.name, report.problems.join("; ")));
                        }
                        Row {
                            case,
                            report: Some(report),
                            status,
                        }
                    };
                    rows.lock().unwrap()[i] = Some(row);
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();
    let rows: Vec<Row<'static>> = rows
        .into_inner()
        .unwrap()
        .into_iter()
        .map(|r| r.expect("every case ran"))
        .collect();
    let file_name = |p: &PathBuf| {
        p.file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned())
    };
    let expectations = args
        .baseline
        .iter()
        .map(|p| ("baseline".to_string(), file_name(p)))
        .chain(args.flakes.iter().map(|p| ("flakes".to_string(), file_name(p))))
        .chain(args.skips.iter().map(|p| ("skips".to_string(), file_name(p))))
        .collect();
    let run = RunInfo::new(
        context.validation == Validation::Required,
        args.filter.clone(),
        expectations,
        started.0,
        started.1.elapsed(),
    );
    lightshow_conform::report::write(&report_dir, &device, &run, &rows)
        .with_context(|| format!("writing the report in {}", report_dir.display()))?;

    let mut counts: Vec<(Status, usize)> = Vec::new();
    for row in &rows {
        match counts.iter_mut().find(|(s, _)| *s == row.status) {
            Some((_, n)) => *n += 1,
            None => counts.push((row.status, 1)),
        }
    }
    counts.sort_by_key(|(s, _)| (s.is_success(), s.as_str()));
    println!(
        "{} cases on {}: {}",
        rows.len(),
        device.name,
        counts
            .iter()
            .map(|(s, n)| format!("{n} {s}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for row in &rows {
        match row.status {
            Status::UnexpectedImprovement(_) => println!(
                "unexpected improvement: {}: {}",
                row.case.name,
                lightshow_conform::report::status_message(row)
            ),
            Status::Skip if row.report.is_some() => {
                if let Some(r) = &row.report {
                    println!("unsupported: {}: {}", row.case.name, r.problems.join("; "));
                }
            }
            _ => {}
        }
    }
    println!("report: {}", report_dir.join("report.html").display());
    let failing: Vec<&Row<'_>> = rows
        .iter()
        .filter(|r| r.status.fails_run(args.allow_unexpected_improvement))
        .collect();
    if !failing.is_empty() {
        let improvements = failing
            .iter()
            .filter(|r| matches!(r.status, Status::UnexpectedImprovement(_)))
            .count();
        let hint = if improvements > 0 {
            format!(
                "; {improvements} unexpected improvement(s): update the baseline, or pass --allow-unexpected-improvement"
            )
        } else {
            String::new()
        };
        bail!(
            "{} case(s) did not succeed ({}){hint}",
            failing.len(),
            failing
                .iter()
                .map(|r| format!("{} {}", r.case.name, r.status))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}
