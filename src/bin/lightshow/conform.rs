//! `lightshow conform`: every conformance case on the chosen device with validation on, in
//! parallel jobs, with a progress bar; the report (HTML, JSON, JUnit, deqp-runner CSVs) in
//! the report directory.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result, bail};
use lightshow::conform::report::{Expectations, Row, Status};
use lightshow::conform::run_info::RunInfo;
use lightshow::conform::{Case, RunOptions, registry, run_case};
use lightshow::gpu::{ContextOptions, GpuContext, Validation};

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
}

pub fn conform(options: &ContextOptions, no_validate: bool, args: &ConformArgs) -> Result<()> {
    let started = (std::time::SystemTime::now(), std::time::Instant::now());
    let patterns = args
        .filter
        .iter()
        .map(|f| glob::Pattern::new(f).with_context(|| format!("--filter {f} is not a glob")))
        .collect::<Result<Vec<_>>>()?;
    let cases: Vec<&'static Case> = registry()
        .iter()
        .filter(|c| patterns.is_empty() || patterns.iter().any(|p| c.matches(p)))
        .collect();
    if cases.is_empty() {
        bail!(
            "--filter {} matches no case (`lightshow conform --list` names them)",
            args.filter.join(",")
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
    // Validation is what makes a verdict count: required, in release builds too, unless
    // --no-validate turns it off (and then every report says so).
    let mut context = options.clone();
    context.validation = if no_validate {
        log::warn!("--no-validate: verdicts will not count validation messages; the report says so");
        Validation::Off
    } else {
        Validation::Required
    };
    if args.jobs > 1 && context.validation == Validation::Required {
        log::warn!(
            "--jobs {} with validation: the Khronos validation layer (Debian 12's 1.3.239 among others) can crash when one job creates or destroys its device while another draws (KhronosGroup/Vulkan-ValidationLayers#4391); use --jobs 1 if a run dies with SIGSEGV",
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
                        let mut report = run_case(case, &run_options);
                        let mut status = expectations.status(&report);
                        if !status.is_success() {
                            // deqp-runner's flake detection: run it again; another ending
                            // makes it a flake (the second run's images are the ones kept).
                            bar.set_message(format!("{} (again)", case.name));
                            let again = run_case(case, &run_options);
                            let second = expectations.status(&again);
                            status = lightshow::conform::report::after_rerun(status, second);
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
    lightshow::conform::report::write(&report_dir, &device, &run, &rows)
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
                lightshow::conform::report::status_message(row)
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
