//! Conformance cases: each renders something on the device, builds the expected image from
//! [`lightshow::reference`] (or a stored golden), and compares them with an explicit tolerance,
//! under validation. The same registry backs `cargo test` (one named test per case) and, later,
//! `lightshow conform`.

mod anisotropy_quality;
mod background_cases;
mod bounds_cases;
mod camera_frame;
mod cases;
mod clearcoat_cases;
pub mod compare;
pub mod defects;
mod draw_cases;
mod environment_cases;
mod fog_cases;
mod gltf_cases;
mod graph_cases;
mod lighting_cases;
mod material_cases;
mod mirror_cases;
mod pass_cases;
mod pbr_cases;
mod pipeline_cases;
pub mod random;
pub mod renderers;
pub mod report;
pub mod run_info;
mod shading_cases;
pub mod shape_cases;
mod specular_cases;
pub mod status;
pub mod texture_cases;
pub mod texture_verify;
mod view_cases;
pub mod wire;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use image::RgbaImage;

pub use cases::registry;
use compare::{
    Artifacts, Comparison, Outlier, Tolerance, compare_within, difference_within, outliers_within,
    write_artifacts,
};
use defects::{Failure, KnownDefect};

use lightshow::gpu::{ContextOptions, DeviceInfo, GpuContext};

/// Why a case could not produce its images: an error of lightshow's (a device that lacks
/// what the case needs is a `lightshow::Error::Unsupported`, reported as a skip), or a check
/// the case makes beyond its images that failed before it could finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CaseError {
    /// lightshow failed: a device, a resource, a scene.
    #[error(transparent)]
    Lightshow(#[from] lightshow::Error),
    /// A conformance check beyond the image comparison failed.
    #[error("check failed: {0}")]
    CheckFailed(String),
    /// A file conform reads (a known-defects list, a random case's reproducer) is not what
    /// it must be.
    #[error("{file}: {problem}")]
    InputFile {
        /// The file, as its reader names it.
        file: String,
        /// What is wrong with it, and what it should be.
        problem: String,
    },
}

/// A case's result.
pub type Result<T, E = CaseError> = std::result::Result<T, E>;

/// What a case produced: the two images, how they may differ, and any checks beyond the
/// image comparison.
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
    /// Measured values with the range the case allows them; each must hold.
    pub checks: Vec<Check>,
    /// Measurements worth reporting (e.g. memory saved), shown with the verdict.
    pub notes: Vec<String>,
}

impl CaseOutput {
    /// An output compared pixel for pixel (every pixel certain) with no checks or notes.
    pub fn images(expected: RgbaImage, actual: RgbaImage, tolerance: Tolerance) -> Self {
        Self {
            expected,
            actual,
            certain: None,
            bounds: None,
            tolerance,
            checks: Vec::new(),
            notes: Vec::new(),
        }
    }
}

/// A measured value and the range a case allows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What is measured, e.g. `facing_quad_mean_difference`.
    pub name: &'static str,
    /// The value measured.
    pub value: f64,
    /// The smallest value allowed.
    pub min: f64,
    /// The largest value allowed.
    pub max: f64,
}

impl Check {
    /// A value that must be at most `max`.
    pub fn at_most(name: &'static str, value: f64, max: f64) -> Self {
        Self {
            name,
            value,
            min: f64::NEG_INFINITY,
            max,
        }
    }

    /// A value that must be at least `min`.
    pub fn at_least(name: &'static str, value: f64, min: f64) -> Self {
        Self {
            name,
            value,
            min,
            max: f64::INFINITY,
        }
    }

    /// A value that must equal `expected` (counts, flags as 0/1).
    pub fn equals(name: &'static str, value: f64, expected: f64) -> Self {
        Self {
            name,
            value,
            min: expected,
            max: expected,
        }
    }

    /// Whether the value is in range.
    pub fn passed(&self) -> bool {
        (self.min..=self.max).contains(&self.value)
    }
}

impl std::fmt::Display for Check {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let range = match (self.min.is_finite(), self.max.is_finite()) {
            (true, true) if self.min == self.max => format!("= {}", self.min),
            (true, true) => format!("in {}..={}", self.min, self.max),
            (false, true) => format!("<= {}", self.max),
            (true, false) => format!(">= {}", self.min),
            (false, false) => "any".into(),
        };
        let v = self.value;
        if v != 0.0 && v.abs() < 1e-3 {
            write!(f, "{} = {v:.3e} (allowed {range})", self.name)
        } else {
            write!(f, "{} = {v:.4} (allowed {range})", self.name)
        }
    }
}

/// What a case measured on the reference driver (lavapipe, Mesa 22.3.x), stated beside its
/// tolerance: on that driver a larger error fails the case, so the statement stays true and a
/// change that moves pixels there is seen even within the tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Measured {
    /// The largest per-channel error among compared pixels (codes outside the bounds when
    /// the case has bounds).
    pub max_error: u8,
    /// Compared pixels over the tolerance.
    pub outliers: usize,
}

impl Measured {
    /// No error at all.
    pub const EXACT: Self = Self {
        max_error: 0,
        outliers: 0,
    };

    /// At most `max_error` codes, no outliers.
    pub const fn codes(max_error: u8) -> Self {
        Self {
            max_error,
            outliers: 0,
        }
    }
}

/// One conformance case.
pub struct Case {
    /// Unique name, used as the test name and the artifact folder.
    pub name: &'static str,
    /// What it checks, in a sentence.
    pub summary: &'static str,
    /// Why its tolerance is what it is.
    pub tolerance_reason: &'static str,
    /// What it measured on the reference driver.
    pub measured: Measured,
    /// Renders and builds the expected image.
    pub run: fn(&GpuContext) -> Result<CaseOutput>,
}

impl Case {
    /// Its tags for `--filter`: the technique (the name's first word: `fog`, `mirror`,
    /// `pbr`, `texture`, …) and the optional device features it needs.
    pub fn tags(&self) -> Vec<&'static str> {
        let technique = self.name.split('_').next().unwrap_or(self.name);
        let mut tags = vec![technique];
        if self.name.contains("aniso") {
            tags.push("samplerAnisotropy");
        }
        if self.name.contains("mirror") || self.name.contains("clip") {
            tags.push("shaderClipDistance");
        }
        tags
    }

    /// Whether `pattern` (a glob: `fog_*`, `*mirror*`) matches its name or one of its tags.
    pub fn matches(&self, pattern: &glob::Pattern) -> bool {
        pattern.matches(self.name) || self.tags().iter().any(|t| pattern.matches(t))
    }
}

/// The driver [`Measured`] figures come from: `driverID` and versions.
pub const REFERENCE_DRIVER: (&str, &str) = ("MESA_LLVMPIPE", ">=22.3.0, <22.4.0");

/// Whether `device` runs the driver the measured figures come from.
pub fn is_reference_driver(device: &DeviceInfo) -> bool {
    device.driver_id == REFERENCE_DRIVER.0
        && device
            .driver_version()
            .zip(semver::VersionReq::parse(REFERENCE_DRIVER.1).ok())
            .is_some_and(|(v, req)| req.matches(&v))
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
    /// The known driver defects to match failures against.
    pub known_defects: Vec<KnownDefect>,
}

impl RunOptions {
    /// Validation required, the built-in defect list, artifacts under `artifacts_dir` on
    /// failure only.
    pub fn new(artifacts_dir: PathBuf) -> Self {
        Self {
            context: ContextOptions::validated(),
            artifacts_dir,
            always_write_artifacts: false,
            known_defects: defects::built_in().to_vec(),
        }
    }
}

/// How a case ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Within tolerance, every check held, no validation message.
    Pass,
    /// Anything else that no known defect explains.
    Fail,
    /// Failed exactly as a known defect of this driver does (the defect's id).
    ExpectedFailure(String),
    /// Passed where a known defect of this driver was expected (the defect's id): the
    /// driver may have been fixed, and the defect list wants updating.
    DefectNotSeen(String),
    /// The device lacks an optional feature the case needs (named).
    Unsupported(String),
    /// The process running it died (a case run in a child process): how it ended.
    Crash(String),
    /// It ran past its time limit (a case run in a child process).
    Timeout(Duration),
}

/// A case's outcome.
#[derive(Debug, Clone)]
pub struct CaseReport {
    /// The case's name.
    pub name: &'static str,
    /// The device it ran on (empty if none could be created).
    pub device: String,
    /// The device's driver.
    pub driver: String,
    /// How it ended.
    pub verdict: Verdict,
    /// Every reason it did not pass (also for expected failures); empty when it passed.
    pub problems: Vec<String>,
    /// The image comparison, when the case got that far.
    pub comparison: Option<Comparison>,
    /// The pixels over tolerance.
    pub outliers: Vec<Outlier>,
    /// The case's checks.
    pub checks: Vec<Check>,
    /// Images written (on failure, or always when asked).
    pub artifacts: Option<Artifacts>,
    /// Validation warnings and errors, including those at teardown.
    pub validation_messages: Vec<String>,
    /// The case's own measurements.
    pub notes: Vec<String>,
    /// Wall time, context creation and teardown included.
    pub duration: Duration,
}

impl CaseReport {
    /// A report of case `name` that has nothing in it yet but `verdict`, the `problems` that
    /// explain it, and how long it took.
    pub fn of(name: &'static str, verdict: Verdict, problems: Vec<String>, duration: Duration) -> Self {
        Self {
            name,
            device: String::new(),
            driver: String::new(),
            verdict,
            problems,
            comparison: None,
            outliers: Vec::new(),
            checks: Vec::new(),
            artifacts: None,
            validation_messages: Vec::new(),
            notes: Vec::new(),
            duration,
        }
    }

    /// Whether the verdict is a failure no known defect explains.
    pub fn failed(&self) -> bool {
        matches!(
            self.verdict,
            Verdict::Fail | Verdict::Crash(_) | Verdict::Timeout(_)
        )
    }
}

/// Runs one case on a fresh context, so teardown (object-tracking) messages are attributed to
/// it too.
pub fn run_case(case: &Case, options: &RunOptions) -> CaseReport {
    run_case_with(case, options, |_| {})
}

/// [`run_case`], with `alter` applied to the case's output before it is judged: for tests
/// that show a wrong result is caught (an injected fault), never for real runs.
pub fn run_case_with(case: &Case, options: &RunOptions, alter: impl FnOnce(&mut CaseOutput)) -> CaseReport {
    let started = Instant::now();
    let mut report = CaseReport::of(case.name, Verdict::Fail, Vec::new(), Duration::ZERO);
    // No disk caches: every run exercises the driver's compiles and the image-based
    // lighting passes, never what an earlier run left.
    let context = ContextOptions {
        pipeline_cache_dir: None,
        ..options.context.clone()
    };
    let ctx = match GpuContext::new(&context) {
        Ok(ctx) => ctx,
        Err(e) => {
            report.problems.push(format!("no Vulkan context: {e}"));
            report.duration = started.elapsed();
            return report;
        }
    };
    let info = ctx.device_info().clone();
    report.device = info.name.clone();
    report.driver = info.driver.clone();
    let canary = ctx.canary();
    if !ctx.validation_enabled() {
        log::debug!("case {} runs without validation", case.name);
    }
    let output = (case.run)(&ctx);
    drop(ctx);
    report.validation_messages = canary.messages();
    // Problems no driver defect can explain.
    let mut hard = Vec::new();
    if canary.count() > 0 {
        hard.push(format!(
            "{} validation message(s):\n  {}",
            canary.count(),
            report.validation_messages.join("\n  ")
        ));
    }
    let mut unsupported = None;
    let mut failed_checks: Vec<(&str, f64)> = Vec::new();
    match output {
        Err(CaseError::Lightshow(lightshow::Error::Unsupported { device, what })) => {
            unsupported = Some(format!("{what} (on `{device}`)"));
        }
        Err(e) => hard.push(format!("case error: {e}")),
        Ok(mut out) => {
            alter(&mut out);
            report.notes = out.notes.clone();
            let certain = out.certain.as_deref();
            let (lo, hi) = out
                .bounds
                .as_ref()
                .map_or((&out.expected, &out.expected), |(l, h)| (l, h));
            let comparison = compare_within(lo, hi, &out.actual, certain, out.tolerance);
            if !comparison.passed() {
                report.outliers = outliers_within(lo, hi, &out.actual, certain, out.tolerance);
            }
            for check in out.checks.iter().filter(|c| !c.passed()) {
                failed_checks.push((check.name, check.value));
                report.problems.push(format!("check failed: {check}"));
            }
            if !comparison.passed() || options.always_write_artifacts {
                let dir = options.artifacts_dir.join(case.name);
                let difference = difference_within(lo, hi, &out.actual, certain, out.tolerance);
                match write_artifacts(&dir, &out.expected, &out.actual, &difference) {
                    Ok(artifacts) => {
                        if !comparison.passed() {
                            report.problems.push(format!(
                                "image mismatch: {comparison}; {}; see {artifacts}",
                                compare::describe_outliers(&report.outliers)
                            ));
                        }
                        report.artifacts = Some(artifacts);
                    }
                    Err(e) if comparison.passed() => {
                        log::warn!("writing artifacts of {} failed: {e}", case.name)
                    }
                    Err(e) => report.problems.push(format!(
                        "image mismatch: {comparison}; writing artifacts failed: {e}"
                    )),
                }
            }
            report.checks = out.checks;
            report.comparison = Some(comparison);
        }
    }
    let defect = options.known_defects.iter().find(|d| d.applies(case.name, &info));
    let soft_failure = !report.problems.is_empty();
    report.verdict = if !hard.is_empty() {
        Verdict::Fail
    } else if let Some(what) = unsupported {
        report.problems.push(format!("unsupported: {what}"));
        Verdict::Unsupported(what)
    } else if soft_failure {
        let failure = Failure {
            outliers: &report.outliers,
            failed_checks: &failed_checks,
        };
        match defect {
            Some(d) if d.explains(&failure) => Verdict::ExpectedFailure(d.id.clone()),
            Some(d) => {
                report.problems.push(format!(
                    "the known defect `{}` of this driver does not explain this failure: its signature is {:?}",
                    d.id, d.symptoms
                ));
                Verdict::Fail
            }
            None => Verdict::Fail,
        }
    } else if let Some(d) = defect {
        Verdict::DefectNotSeen(d.id.clone())
    } else {
        Verdict::Pass
    };
    // On the reference driver the documented measurement is a bound too.
    if let (Some(c), Verdict::Pass | Verdict::DefectNotSeen(_)) = (&report.comparison, &report.verdict) {
        if is_reference_driver(&info)
            && (c.max_channel_error > case.measured.max_error || c.outliers > case.measured.outliers)
        {
            report.problems.push(format!(
                "on the reference driver the case measured max error {} and {} outliers, more than the {} and {} \
                 it documents: a change moved pixels; find out why, or re-measure and update `measured`",
                c.max_channel_error, c.outliers, case.measured.max_error, case.measured.outliers
            ));
            report.verdict = Verdict::Fail;
        }
    }
    report.problems.extend(hard);
    report.duration = started.elapsed();
    report
}
