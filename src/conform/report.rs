//! A conformance run's results in the forms driver CI uses: deqp-runner's statuses with a
//! baseline of expected failures, flake and skip lists (regular expressions), `results.csv`
//! and `failures.csv`; and a report for people: `report.html` (offline, images beside it),
//! `results.json` and `junit.xml`.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use regex::Regex;

use super::{Case, CaseReport, Verdict};
use crate::gpu::DeviceInfo;

/// A case's status, named as deqp-runner names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// Passed.
    Pass,
    /// Failed, unexplained.
    Fail,
    /// Failed as a known defect or the baseline says it does.
    ExpectedFail,
    /// Passed where a known defect or the baseline expected a failure: the list wants
    /// updating.
    UnexpectedPass,
    /// Not run: a skip pattern matched, or the device lacks a feature the case needs.
    Skip,
    /// Failed, but the case is on the flake list.
    Flake,
}

impl Status {
    /// The name in `results.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pass => "Pass",
            Self::Fail => "Fail",
            Self::ExpectedFail => "ExpectedFail",
            Self::UnexpectedPass => "UnexpectedPass",
            Self::Skip => "Skip",
            Self::Flake => "Flake",
        }
    }

    /// Whether the run fails because of it.
    pub fn is_failure(self) -> bool {
        self == Self::Fail
    }
}

/// Why a baseline, flake or skip file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ExpectationError {
    /// The file cannot be read: missing, not a regular file or too large.
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    /// The file cannot be read.
    #[error("cannot read {}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// A line is malformed.
    #[error("{}:{line}: {problem}", path.display())]
    Line {
        /// The file.
        path: PathBuf,
        /// Its 1-based line number.
        line: usize,
        /// What is wrong and the form expected.
        problem: String,
    },
}

/// What a driver's CI expects: `--baseline` (lines `case,Fail`), `--flakes` and `--skips`
/// (one regular expression a line; `#` starts a comment).
#[derive(Debug, Default)]
pub struct Expectations {
    baseline: HashMap<String, String>,
    flakes: Vec<Regex>,
    skips: Vec<Regex>,
}

/// The statuses a baseline line may give: deqp-runner's result names, and lightshow's own.
pub const BASELINE_STATUSES: [&str; 10] = [
    "Pass",
    "Fail",
    "Crash",
    "Timeout",
    "Skip",
    "Flake",
    "Warn",
    "Missing",
    "ExpectedFail",
    "UnexpectedPass",
];

fn lines(path: &Path) -> Result<Vec<(usize, String)>, ExpectationError> {
    let io = |cause| ExpectationError::Io {
        path: path.to_path_buf(),
        cause,
    };
    let bytes = crate::files::read_regular(path, 64 << 20, "an expectations file's limit")?;
    let text =
        String::from_utf8(bytes).map_err(|e| io(std::io::Error::new(std::io::ErrorKind::InvalidData, e)))?;
    Ok(text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim().to_string()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
        .collect())
}

fn patterns(path: &Path) -> Result<Vec<Regex>, ExpectationError> {
    lines(path)?
        .into_iter()
        .map(|(line, text)| {
            // Anchored, as deqp-runner matches whole names.
            Regex::new(&format!("^(?:{text})$")).map_err(|e| ExpectationError::Line {
                path: path.to_path_buf(),
                line,
                problem: format!("not a regular expression: {e}"),
            })
        })
        .collect()
}

impl Expectations {
    /// Reads whichever files are given.
    pub fn load(
        baseline: Option<&Path>,
        flakes: Option<&Path>,
        skips: Option<&Path>,
    ) -> Result<Self, ExpectationError> {
        let mut out = Self::default();
        if let Some(path) = baseline {
            for (line, text) in lines(path)? {
                let (name, status) = text.split_once(',').ok_or_else(|| ExpectationError::Line {
                    path: path.to_path_buf(),
                    line,
                    problem: format!("`{text}` is not `case,Status` (e.g. `fog_linear,Fail`)"),
                })?;
                let status = status.trim();
                if !BASELINE_STATUSES.contains(&status) {
                    return Err(ExpectationError::Line {
                        path: path.to_path_buf(),
                        line,
                        problem: format!(
                            "`{status}` is not a status; a baseline line is `case,Status` with one of {}",
                            BASELINE_STATUSES.join(", ")
                        ),
                    });
                }
                out.baseline.insert(name.trim().to_string(), status.to_string());
            }
        }
        if let Some(path) = flakes {
            out.flakes = patterns(path)?;
        }
        if let Some(path) = skips {
            out.skips = patterns(path)?;
        }
        Ok(out)
    }

    /// Whether a skip pattern names `case`.
    pub fn skipped(&self, case: &str) -> bool {
        self.skips.iter().any(|r| r.is_match(case))
    }

    /// The status of a case that ran.
    pub fn status(&self, report: &CaseReport) -> Status {
        let expected_failure = self.baseline.get(report.name).is_some_and(|s| s != "Pass");
        match &report.verdict {
            Verdict::Pass if expected_failure => Status::UnexpectedPass,
            Verdict::Pass => Status::Pass,
            Verdict::DefectNotSeen(_) => Status::UnexpectedPass,
            Verdict::ExpectedFailure(_) => Status::ExpectedFail,
            Verdict::Unsupported(_) => Status::Skip,
            Verdict::Fail if expected_failure => Status::ExpectedFail,
            Verdict::Fail if self.flakes.iter().any(|r| r.is_match(report.name)) => Status::Flake,
            Verdict::Fail => Status::Fail,
        }
    }
}

/// One case's row in the report: the case, its outcome (none when skipped) and status.
pub struct Row<'a> {
    /// The case.
    pub case: &'a Case,
    /// What happened, when it ran.
    pub report: Option<CaseReport>,
    /// Its status.
    pub status: Status,
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An artifact's path relative to the report directory, for links.
fn relative(dir: &Path, path: &Path) -> String {
    path.strip_prefix(dir).unwrap_or(path).display().to_string()
}

fn metrics(report: &CaseReport) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(c) = &report.comparison {
        out.push(("max channel error".into(), c.max_channel_error.to_string()));
        out.push((
            "failing pixels".into(),
            format!("{} of {}", c.outliers, c.compared),
        ));
    }
    for check in &report.checks {
        out.push((check.name.to_string(), check.to_string()));
    }
    out
}

/// Writes `results.csv`, `failures.csv`, `results.json`, `junit.xml` and `report.html` into
/// `dir` (the case images are already under it).
pub fn write(dir: &Path, device: &DeviceInfo, rows: &[Row<'_>]) -> std::io::Result<()> {
    let mut results = String::new();
    let mut failures = String::new();
    for row in rows {
        writeln!(results, "{},{}", row.case.name, row.status.as_str()).unwrap();
        if !matches!(row.status, Status::Pass | Status::Skip | Status::ExpectedFail) {
            writeln!(failures, "{},{}", row.case.name, row.status.as_str()).unwrap();
        }
    }
    let write = |name: &str, text: String| {
        crate::output::write_bytes_atomic(&dir.join(name), text.as_bytes()).map_err(std::io::Error::other)
    };
    write("results.csv", results)?;
    write("failures.csv", failures)?;
    write("results.json", json(dir, device, rows))?;
    write("junit.xml", junit(device, rows))?;
    write("report.html", html(dir, device, rows))?;
    Ok(())
}

fn json(dir: &Path, device: &DeviceInfo, rows: &[Row<'_>]) -> String {
    let cases: Vec<serde_json::Value> = rows
        .iter()
        .map(|row| {
            let mut case = serde_json::json!({
                "name": row.case.name,
                "tags": row.case.tags(),
                "status": row.status.as_str(),
                "summary": row.case.summary,
                "tolerance": row.case.tolerance_reason,
            });
            if let Some(r) = &row.report {
                case["duration_s"] = r.duration.as_secs_f64().into();
                case["problems"] = r.problems.clone().into();
                case["notes"] = r.notes.clone().into();
                case["validation_messages"] = r.validation_messages.clone().into();
                if let Some(c) = &r.comparison {
                    case["comparison"] = serde_json::json!({
                        "max_channel_error": c.max_channel_error,
                        "failing_pixels": c.outliers,
                        "compared_pixels": c.compared,
                    });
                }
                case["checks"] = r
                    .checks
                    .iter()
                    .map(|c| serde_json::json!({ "name": c.name, "value": c.value, "passed": c.passed(), "text": c.to_string() }))
                    .collect::<Vec<_>>()
                    .into();
                if let Some(a) = &r.artifacts {
                    case["images"] = serde_json::json!({
                        "expected": relative(dir, &a.expected),
                        "actual": relative(dir, &a.actual),
                        "difference": relative(dir, &a.difference),
                    });
                }
            }
            case
        })
        .collect();
    let mut counts: HashMap<&str, usize> = HashMap::new();
    for row in rows {
        *counts.entry(row.status.as_str()).or_default() += 1;
    }
    let value = serde_json::json!({
        "device": {
            "name": device.name,
            "driver": device.driver,
            "driver_id": device.driver_id,
            "driver_name": device.driver_name,
            "driver_info": device.driver_info,
            "api_version": format!(
                "{}.{}.{}",
                ash::vk::api_version_major(device.api_version),
                ash::vk::api_version_minor(device.api_version),
                ash::vk::api_version_patch(device.api_version)
            ),
        },
        "counts": counts,
        "cases": cases,
    });
    serde_json::to_string_pretty(&value).unwrap()
}

fn junit(device: &DeviceInfo, rows: &[Row<'_>]) -> String {
    use quick_junit::{NonSuccessKind, Report, TestCase, TestCaseStatus, TestSuite};
    let mut suite = TestSuite::new(format!("lightshow conform on {}", device.name));
    for row in rows {
        let mut status = match row.status {
            Status::Pass | Status::ExpectedFail | Status::UnexpectedPass => TestCaseStatus::success(),
            Status::Skip => TestCaseStatus::skipped(),
            Status::Fail | Status::Flake => TestCaseStatus::non_success(NonSuccessKind::Failure),
        };
        if let Some(r) = &row.report
            && !r.problems.is_empty()
        {
            status.set_description(r.problems.join("\n"));
            status.set_message(format!(
                "{}: {}",
                row.status.as_str(),
                r.problems[0].lines().next().unwrap_or("")
            ));
        }
        let mut case = TestCase::new(row.case.name, status);
        case.set_classname(row.case.tags()[0]);
        if let Some(r) = &row.report {
            case.set_time(r.duration);
        }
        suite.add_test_case(case);
    }
    let mut report = Report::new("lightshow conform");
    report.add_test_suite(suite);
    report.to_string().unwrap_or_default()
}

fn html(dir: &Path, device: &DeviceInfo, rows: &[Row<'_>]) -> String {
    let mut counts: Vec<(Status, usize)> = Vec::new();
    for status in [
        Status::Pass,
        Status::Fail,
        Status::ExpectedFail,
        Status::UnexpectedPass,
        Status::Flake,
        Status::Skip,
    ] {
        counts.push((status, rows.iter().filter(|r| r.status == status).count()));
    }
    let mut h = String::new();
    h.push_str(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>lightshow conform</title><style>\n\
         body{font:14px system-ui,sans-serif;margin:2em;max-width:1200px}\n\
         table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}\n\
         .Pass{background:#dfd}.Fail{background:#fcc}.ExpectedFail{background:#ffd}.UnexpectedPass{background:#def}\n\
         .Flake{background:#fdb}.Skip{background:#eee}\n\
         .case{border-top:2px solid #888;margin-top:1.5em;padding-top:.5em}\n\
         .images{display:flex;gap:12px}.images figure{margin:0}\n\
         .images img{width:256px;image-rendering:pixelated;border:1px solid #888}\n\
         pre{white-space:pre-wrap;background:#f6f6f6;padding:4px}\n\
         </style></head><body>\n",
    );
    writeln!(h, "<h1>lightshow conform</h1>").unwrap();
    writeln!(
        h,
        "<p>Device <b>{}</b>, driver {} ({}), {}.</p>",
        escape(&device.name),
        escape(&device.driver),
        escape(&device.driver_id),
        escape(&device.driver_info)
    )
    .unwrap();
    h.push_str("<table><tr>");
    for (status, n) in &counts {
        write!(h, "<th class=\"{0}\">{0}</th><td>{n}</td>", status.as_str()).unwrap();
    }
    writeln!(h, "<th>total</th><td>{}</td></tr></table>", rows.len()).unwrap();
    h.push_str("<h2>Cases</h2><table><tr><th>case</th><th>tags</th><th>status</th><th>max error</th><th>failing pixels</th><th>time</th></tr>\n");
    for row in rows {
        let (error, failing, time) =
            row.report
                .as_ref()
                .map_or((String::new(), String::new(), String::new()), |r| {
                    (
                        r.comparison
                            .map_or(String::new(), |c| c.max_channel_error.to_string()),
                        r.comparison
                            .map_or(String::new(), |c| format!("{} / {}", c.outliers, c.compared)),
                        format!("{:.2} s", r.duration.as_secs_f64()),
                    )
                });
        writeln!(
            h,
            "<tr><td><a href=\"#{0}\">{0}</a></td><td>{1}</td><td class=\"{2}\">{2}</td><td>{error}</td><td>{failing}</td><td>{time}</td></tr>",
            row.case.name,
            row.case.tags().join(", "),
            row.status.as_str()
        )
        .unwrap();
    }
    h.push_str("</table>\n");
    for row in rows {
        writeln!(
            h,
            "<div class=\"case\" id=\"{0}\"><h3>{0} <span class=\"{1}\">{1}</span></h3><p>{2}</p><p><b>Tolerance:</b> {3}</p>",
            row.case.name,
            row.status.as_str(),
            escape(row.case.summary),
            escape(row.case.tolerance_reason)
        )
        .unwrap();
        let Some(r) = &row.report else {
            h.push_str("<p>Skipped by the skip list.</p></div>\n");
            continue;
        };
        if let Some(a) = &r.artifacts {
            h.push_str("<div class=\"images\">");
            for (label, path) in [
                ("expected", &a.expected),
                ("actual", &a.actual),
                ("error mask", &a.difference),
            ] {
                write!(
                    h,
                    "<figure><img src=\"{}\" alt=\"{label}\"><figcaption>{label}</figcaption></figure>",
                    escape(&relative(dir, path))
                )
                .unwrap();
            }
            h.push_str("</div>");
        }
        h.push_str("<table>");
        for (name, value) in metrics(r) {
            write!(
                h,
                "<tr><th>{}</th><td>{}</td></tr>",
                escape(&name),
                escape(&value)
            )
            .unwrap();
        }
        h.push_str("</table>");
        for note in &r.notes {
            write!(h, "<p>{}</p>", escape(note)).unwrap();
        }
        if !r.problems.is_empty() {
            write!(h, "<pre>{}</pre>", escape(&r.problems.join("\n"))).unwrap();
        }
        h.push_str("</div>\n");
    }
    h.push_str("</body></html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every (verdict, expectation) pair against the status it must give: a baseline `Fail`
    /// that fails is expected and one that passes is an unexpected pass; a baseline `Pass`
    /// is no expected failure; a flake that fails is a flake; a known defect seen is expected
    /// and one not seen an unexpected pass; a missing feature is a skip.
    #[test]
    fn statuses_follow_the_baseline_flakes_and_known_defects() {
        use crate::conform::{CaseReport, Verdict};
        let dir = std::env::temp_dir().join(format!("lightshow-status-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (baseline, flakes) = (dir.join("fails.txt"), dir.join("flakes.txt"));
        std::fs::write(&baseline, "failing,Fail\npassing,Pass\ncrashing,Crash\n").unwrap();
        std::fs::write(&flakes, "flaky\n").unwrap();
        let e = Expectations::load(Some(&baseline), Some(&flakes), None).unwrap();
        let report = |name: &'static str, verdict: Verdict| CaseReport {
            name,
            device: String::new(),
            driver: String::new(),
            verdict,
            problems: Vec::new(),
            comparison: None,
            outliers: Vec::new(),
            checks: Vec::new(),
            artifacts: None,
            validation_messages: Vec::new(),
            notes: Vec::new(),
            duration: std::time::Duration::ZERO,
        };
        let defect = || "lavapipe-defect".to_string();
        let table = [
            ("plain", Verdict::Pass, Status::Pass),
            ("plain", Verdict::Fail, Status::Fail),
            ("failing", Verdict::Fail, Status::ExpectedFail),
            ("failing", Verdict::Pass, Status::UnexpectedPass),
            ("crashing", Verdict::Fail, Status::ExpectedFail),
            ("passing", Verdict::Pass, Status::Pass),
            ("passing", Verdict::Fail, Status::Fail),
            ("flaky", Verdict::Fail, Status::Flake),
            ("flaky", Verdict::Pass, Status::Pass),
            ("plain", Verdict::ExpectedFailure(defect()), Status::ExpectedFail),
            ("plain", Verdict::DefectNotSeen(defect()), Status::UnexpectedPass),
            (
                "plain",
                Verdict::Unsupported("samplerAnisotropy".into()),
                Status::Skip,
            ),
        ];
        for (name, verdict, want) in table {
            let got = e.status(&report(name, verdict.clone()));
            assert_eq!(got, want, "{name} {verdict:?}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn baseline_lines_must_name_a_status() {
        let dir = std::env::temp_dir().join(format!("lightshow-baseline-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("fails.txt");
        std::fs::write(&path, "# lavapipe\nfog_linear,Fail\nbroken line\n").unwrap();
        let e = Expectations::load(Some(&path), None, None).unwrap_err();
        assert!(e.to_string().contains("fails.txt:3"), "{e}");
        // An unknown status is refused, not counted as an expected failure.
        std::fs::write(&path, "clear_colour,Fail\ncase,Banana\n").unwrap();
        let e = Expectations::load(Some(&path), None, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("fails.txt:2") && e.contains("`Banana` is not a status"),
            "{e}"
        );
        std::fs::write(&path, "clear_colour,ExpectedFail\nfog_linear,Crash\n").unwrap();
        assert!(Expectations::load(Some(&path), None, None).is_ok());
        std::fs::write(&path, "(unclosed\n").unwrap();
        assert!(Expectations::load(None, None, Some(&path)).is_err());
        std::fs::write(&path, "fog_.*\n").unwrap();
        let skips = Expectations::load(None, None, Some(&path)).unwrap();
        assert!(skips.skipped("fog_linear") && !skips.skipped("pbr_fog_x"));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
