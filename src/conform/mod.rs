//! Conformance cases: each renders something on the device, builds the expected image from
//! [`crate::reference`] (or a stored golden), and compares them with an explicit tolerance,
//! under validation. The same registry backs `cargo test` (one named test per case) and, later,
//! `lightshow conform`.

mod cases;
pub mod compare;
mod graph_cases;
mod lighting_cases;
mod material_cases;
pub mod shape_cases;
pub mod texture_cases;
pub mod texture_verify;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use image::RgbaImage;

pub use cases::registry;
use compare::{Artifacts, Comparison, Tolerance, compare_within, difference_within, write_artifacts};

use crate::error::Result;
use crate::gpu::{ContextOptions, GpuContext};

/// What a case produced: the two images and how they may differ.
pub struct CaseOutput {
    /// The reference image.
    pub expected: RgbaImage,
    /// What the device rendered.
    pub actual: RgbaImage,
    /// Pixels a conforming device may render either way are `false`.
    pub certain: Option<Vec<bool>>,
    /// Per-pixel bounds (lowest, highest) of every result a conforming device may produce;
    /// when given, `actual` is compared against them and `expected` is only shown.
    pub bounds: Option<(RgbaImage, RgbaImage)>,
    /// The tolerance, justified by [`Case::tolerance_reason`].
    pub tolerance: Tolerance,
    /// Measurements worth reporting (e.g. memory saved), shown with the verdict.
    pub notes: Vec<String>,
}

/// One conformance case.
pub struct Case {
    /// Unique name, used as the test name and the artifact folder.
    pub name: &'static str,
    /// What it checks, in a sentence.
    pub summary: &'static str,
    /// Why its tolerance is what it is.
    pub tolerance_reason: &'static str,
    /// Renders and builds the expected image.
    pub run: fn(&GpuContext) -> Result<CaseOutput>,
    /// Driver bugs this case is known to hit: a failure there is reported as expected.
    pub known_defects: &'static [KnownDefect],
}

/// A driver bug, matched by device name and driver description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KnownDefect {
    /// Substring of the device name, e.g. `llvmpipe`.
    pub device: &'static str,
    /// Substring of the driver description, e.g. `Mesa 22.3.6`.
    pub driver: &'static str,
    /// What goes wrong.
    pub what: &'static str,
}

/// How to run cases.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Device and validation choice (validation should be required for a verdict to count).
    pub context: ContextOptions,
    /// Where expected/actual/difference PNGs go on failure (one folder per case).
    pub artifacts_dir: PathBuf,
    /// Write the PNGs for passing cases too (to look at what was compared).
    pub always_write_artifacts: bool,
}

/// A case's outcome.
#[derive(Debug, Clone)]
pub struct CaseReport {
    /// The case's name.
    pub name: &'static str,
    /// The device it ran on (empty if none could be created).
    pub device: String,
    /// `None` when passed; otherwise every reason it failed.
    pub failure: Option<String>,
    /// The image comparison, when the case got that far.
    pub comparison: Option<Comparison>,
    /// Images written for a failed comparison.
    pub artifacts: Option<Artifacts>,
    /// Validation warnings and errors, including those at teardown.
    pub validation_messages: Vec<String>,
    /// The case's own measurements.
    pub notes: Vec<String>,
    /// Set when the case failed in a way a known driver defect explains; `failure` is then
    /// `None` and this holds the defect and the failure.
    pub expected_failure: Option<String>,
    /// Wall time, context creation and teardown included.
    pub duration: Duration,
}

impl CaseReport {
    /// Whether the case passed.
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// Runs one case on a fresh context, so teardown (object-tracking) messages are attributed to
/// it too.
pub fn run_case(case: &Case, options: &RunOptions) -> CaseReport {
    let started = Instant::now();
    let mut report = CaseReport {
        name: case.name,
        device: String::new(),
        failure: None,
        comparison: None,
        artifacts: None,
        validation_messages: Vec::new(),
        notes: Vec::new(),
        expected_failure: None,
        duration: Duration::ZERO,
    };
    let mut failures = Vec::new();
    let mut driver = String::new();
    match GpuContext::new(&options.context) {
        Err(e) => failures.push(format!("no Vulkan context: {e}")),
        Ok(ctx) => {
            report.device = ctx.device_info().name.clone();
            driver = ctx.device_info().driver.clone();
            let canary = ctx.canary();
            if !ctx.validation_enabled() {
                log::warn!("case {} runs without validation", case.name);
            }
            let output = (case.run)(&ctx);
            drop(ctx);
            report.validation_messages = canary.messages();
            if canary.count() > 0 {
                failures.push(format!(
                    "{} validation message(s):\n  {}",
                    canary.count(),
                    report.validation_messages.join("\n  ")
                ));
            }
            match output {
                Err(e) => failures.push(format!("case error: {e}")),
                Ok(out) => {
                    report.notes = out.notes.clone();
                    let certain = out.certain.as_deref();
                    let (lo, hi) = out
                        .bounds
                        .as_ref()
                        .map_or((&out.expected, &out.expected), |(l, h)| (l, h));
                    let comparison = compare_within(lo, hi, &out.actual, certain, out.tolerance);
                    if !comparison.passed() || options.always_write_artifacts {
                        let dir = options.artifacts_dir.join(case.name);
                        let difference = difference_within(lo, hi, &out.actual, certain, out.tolerance);
                        let written = write_artifacts(&dir, &out.expected, &out.actual, &difference);
                        match (comparison.passed(), written) {
                            (true, Ok(artifacts)) => report.artifacts = Some(artifacts),
                            (true, Err(e)) => log::warn!("writing artifacts of {} failed: {e}", case.name),
                            (false, Ok(artifacts)) => {
                                failures.push(format!("image mismatch: {comparison}; see {artifacts}"));
                                report.artifacts = Some(artifacts);
                            }
                            (false, Err(e)) => failures.push(format!(
                                "image mismatch: {comparison}; writing artifacts failed: {e}"
                            )),
                        }
                    }
                    report.comparison = Some(comparison);
                }
            }
        }
    }
    if !failures.is_empty() {
        report.failure = Some(failures.join("\n"));
    }
    // A failure a known defect of this driver explains is expected, unless validation
    // complained (that is never the driver's known bug).
    if report.failure.is_some() && report.validation_messages.is_empty() {
        if let Some(defect) = case
            .known_defects
            .iter()
            .find(|d| report.device.contains(d.device) && driver.contains(d.driver))
        {
            report.expected_failure = Some(format!(
                "known defect of {} ({}): {}\n{}",
                defect.device,
                driver,
                defect.what,
                report.failure.take().unwrap_or_default()
            ));
        }
    }
    report.duration = started.elapsed();
    report
}
