//! A case's outcome as JSON, for a case run in a child process (`lightshow conform
//! --isolate`, as deqp-runner runs its caselists): the child writes it, the parent reads it
//! back into a [`CaseReport`]. Everything the report forms show travels; the outlier list
//! (already judged against the known defects in the child) does not.

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::compare::{Artifacts, Comparison, Tolerance};
use super::{Case, CaseReport, Check, Verdict};

#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", content = "detail", rename_all = "snake_case")]
enum WireVerdict {
    Pass,
    Fail,
    ExpectedFailure(String),
    DefectNotSeen(String),
    Unsupported(String),
    Crash(String),
    Timeout(f64),
}

#[derive(Serialize, Deserialize)]
struct WireComparison {
    compared: usize,
    uncertain: usize,
    outliers: usize,
    max_channel_error: u8,
    tolerance_max_channel_error: u8,
    tolerance_max_outliers: usize,
}

/// A check; an unbounded side (±∞, which JSON cannot hold) is `None`, as is a value that
/// is not a number.
#[derive(Serialize, Deserialize)]
struct WireCheck {
    name: String,
    value: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WireReport {
    case: String,
    device: String,
    driver: String,
    verdict: WireVerdict,
    problems: Vec<String>,
    comparison: Option<WireComparison>,
    checks: Vec<WireCheck>,
    artifacts: Option<[PathBuf; 3]>,
    validation_messages: Vec<String>,
    notes: Vec<String>,
    duration_s: f64,
}

/// `report` as the JSON a child process writes.
pub fn to_json(report: &CaseReport) -> String {
    let verdict = match &report.verdict {
        Verdict::Pass => WireVerdict::Pass,
        Verdict::Fail => WireVerdict::Fail,
        Verdict::ExpectedFailure(id) => WireVerdict::ExpectedFailure(id.clone()),
        Verdict::DefectNotSeen(id) => WireVerdict::DefectNotSeen(id.clone()),
        Verdict::Unsupported(what) => WireVerdict::Unsupported(what.clone()),
        Verdict::Crash(how) => WireVerdict::Crash(how.clone()),
        Verdict::Timeout(after) => WireVerdict::Timeout(after.as_secs_f64()),
    };
    let wire = WireReport {
        case: report.name.to_string(),
        device: report.device.clone(),
        driver: report.driver.clone(),
        verdict,
        problems: report.problems.clone(),
        comparison: report.comparison.map(|c| WireComparison {
            compared: c.compared,
            uncertain: c.uncertain,
            outliers: c.outliers,
            max_channel_error: c.max_channel_error,
            tolerance_max_channel_error: c.tolerance.max_channel_error,
            tolerance_max_outliers: c.tolerance.max_outliers,
        }),
        checks: report
            .checks
            .iter()
            .map(|c| WireCheck {
                name: c.name.to_string(),
                value: (!c.value.is_nan()).then_some(c.value),
                min: c.min.is_finite().then_some(c.min),
                max: c.max.is_finite().then_some(c.max),
            })
            .collect(),
        artifacts: report
            .artifacts
            .as_ref()
            .map(|a| [a.expected.clone(), a.actual.clone(), a.difference.clone()]),
        validation_messages: report.validation_messages.clone(),
        notes: report.notes.clone(),
        duration_s: report.duration.as_secs_f64(),
    };
    serde_json::to_string_pretty(&wire).expect("plain data serialises")
}

/// Check names as `&'static str`, each distinct name kept once for the process (a run has a
/// few hundred).
fn interned(name: String) -> &'static str {
    static NAMES: Mutex<Option<HashSet<&'static str>>> = Mutex::new(None);
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    let names = names.get_or_insert_with(HashSet::new);
    if let Some(&known) = names.get(name.as_str()) {
        return known;
    }
    let leaked: &'static str = Box::leak(name.into_boxed_str());
    names.insert(leaked);
    leaked
}

/// Why a child's result cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WireError {
    /// Not the JSON [`to_json`] writes.
    #[error("not a case result: {0}")]
    Json(#[from] serde_json::Error),
    /// The result of another case.
    #[error("the result is for case `{found}`, not `{expected}`")]
    OtherCase {
        /// The case run.
        expected: &'static str,
        /// The case the file names.
        found: String,
    },
}

/// The report a child process wrote for `case`.
pub fn from_json(case: &Case, text: &str) -> Result<CaseReport, WireError> {
    let wire: WireReport = serde_json::from_str(text)?;
    if wire.case != case.name {
        return Err(WireError::OtherCase {
            expected: case.name,
            found: wire.case,
        });
    }
    let verdict = match wire.verdict {
        WireVerdict::Pass => Verdict::Pass,
        WireVerdict::Fail => Verdict::Fail,
        WireVerdict::ExpectedFailure(id) => Verdict::ExpectedFailure(id),
        WireVerdict::DefectNotSeen(id) => Verdict::DefectNotSeen(id),
        WireVerdict::Unsupported(what) => Verdict::Unsupported(what),
        WireVerdict::Crash(how) => Verdict::Crash(how),
        WireVerdict::Timeout(s) => Verdict::Timeout(Duration::from_secs_f64(s.max(0.0))),
    };
    Ok(CaseReport {
        name: case.name,
        device: wire.device,
        driver: wire.driver,
        verdict,
        problems: wire.problems,
        comparison: wire.comparison.map(|c| Comparison {
            compared: c.compared,
            uncertain: c.uncertain,
            outliers: c.outliers,
            max_channel_error: c.max_channel_error,
            tolerance: Tolerance {
                max_channel_error: c.tolerance_max_channel_error,
                max_outliers: c.tolerance_max_outliers,
            },
        }),
        outliers: Vec::new(),
        checks: wire
            .checks
            .into_iter()
            .map(|c| Check {
                name: interned(c.name),
                value: c.value.unwrap_or(f64::NAN),
                min: c.min.unwrap_or(f64::NEG_INFINITY),
                max: c.max.unwrap_or(f64::INFINITY),
            })
            .collect(),
        artifacts: wire.artifacts.map(|[expected, actual, difference]| Artifacts {
            expected,
            actual,
            difference,
        }),
        validation_messages: wire.validation_messages,
        notes: wire.notes,
        duration: Duration::from_secs_f64(wire.duration_s.max(0.0)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_report_survives_the_trip() {
        let case = &crate::registry()[0];
        let report = CaseReport {
            name: case.name,
            device: "llvmpipe".into(),
            driver: "Mesa".into(),
            verdict: Verdict::ExpectedFailure("lavapipe-x".into()),
            problems: vec!["image mismatch".into()],
            comparison: Some(Comparison {
                compared: 100,
                uncertain: 3,
                outliers: 2,
                max_channel_error: 9,
                tolerance: Tolerance::within(1),
            }),
            outliers: Vec::new(),
            checks: vec![
                Check::at_least("pixels_fog_changes", 5.0, 1.0),
                Check::at_most("max_error", 0.5, 1.0),
                Check::equals("passes", 2.0, 2.0),
            ],
            artifacts: Some(Artifacts {
                expected: "images/x/expected.png".into(),
                actual: "images/x/actual.png".into(),
                difference: "images/x/difference.png".into(),
            }),
            validation_messages: vec!["VUID-x".into()],
            notes: vec!["a note".into()],
            duration: Duration::from_millis(1500),
        };
        let back = from_json(case, &to_json(&report)).unwrap();
        assert_eq!(back.verdict, report.verdict);
        assert_eq!(back.problems, report.problems);
        assert_eq!(back.comparison, report.comparison);
        assert_eq!(back.checks, report.checks);
        assert_eq!(back.artifacts, report.artifacts);
        assert_eq!(back.validation_messages, report.validation_messages);
        assert_eq!(back.notes, report.notes);
        assert_eq!(back.duration, report.duration);
        let other = &crate::registry()[1];
        assert!(matches!(
            from_json(other, &to_json(&report)),
            Err(WireError::OtherCase { .. })
        ));
        assert!(from_json(case, "{}").is_err());
    }
}
