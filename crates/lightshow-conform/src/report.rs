//! A conformance run's results in the forms driver CI uses: deqp-runner's statuses with a
//! baseline of expected failures, flake and skip lists (regular expressions), `results.csv`
//! and `failures.csv`; and a report for people: `report.html` (offline, images beside it),
//! `results.json` and `junit.xml`.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use regex::Regex;

use super::run_info::RunInfo;
use super::{Case, CaseReport, Verdict};
use lightshow::gpu::DeviceInfo;

pub use super::status::{Status, TestStatus, UnknownStatus};

/// Why a baseline, flake or skip file cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExpectationError {
    /// The file cannot be read: missing, not a regular file or too large.
    #[error(transparent)]
    File(#[from] lightshow::files::FileError),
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

/// What a driver's CI expects, read as deqp-runner reads it: `--baseline` (lines
/// `case,Status[,…]`), `--flakes` and `--skips` (one unanchored regular expression a line,
/// `#` starting a comment line, a line ending in `.txt` naming a further list beside it).
#[derive(Debug, Default)]
pub struct Expectations {
    baseline: HashMap<String, Status>,
    flakes: Vec<Regex>,
    skips: Vec<Regex>,
}

fn text_of(path: &Path) -> Result<String, ExpectationError> {
    let bytes = lightshow::files::read_regular(path, 64 << 20, "an expectations file's limit")?;
    String::from_utf8(bytes).map_err(|e| ExpectationError::Io {
        path: path.to_path_buf(),
        cause: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
    })
}

/// How deep `.txt` lines may include further lists (a cycle stops here).
const MAX_LIST_DEPTH: usize = 8;

/// A list's lines with their file and 1-based number, sub-lists inlined where they are named.
fn list_lines(path: &Path, depth: usize) -> Result<Vec<(PathBuf, usize, String)>, ExpectationError> {
    let mut out = Vec::new();
    for (i, line) in text_of(path)?.lines().enumerate() {
        if line.ends_with(".txt") {
            if depth >= MAX_LIST_DEPTH {
                return Err(ExpectationError::Line {
                    path: path.to_path_buf(),
                    line: i + 1,
                    problem: format!(
                        "`{line}` includes lists more than {MAX_LIST_DEPTH} deep (a list that includes itself?)"
                    ),
                });
            }
            let folder = path.parent().unwrap_or(Path::new("."));
            out.extend(list_lines(&folder.join(line), depth + 1)?);
        } else {
            out.push((path.to_path_buf(), i + 1, line.to_string()));
        }
    }
    Ok(out)
}

/// deqp-runner's `parse_regex_set`: empty and `#` lines dropped, each other line an
/// unanchored expression; a line whose last field is a status is a baseline given by
/// mistake.
fn patterns(paths: &[PathBuf]) -> Result<Vec<Regex>, ExpectationError> {
    let mut out = Vec::new();
    for path in paths {
        for (file, line, text) in list_lines(path, 0)? {
            if text.is_empty() || text.starts_with('#') {
                continue;
            }
            let bad = |problem: String| ExpectationError::Line {
                path: file.clone(),
                line,
                problem,
            };
            if let Some((_, last)) = text.rsplit_once(',')
                && last.parse::<Status>().is_ok()
            {
                return Err(bad(format!(
                    "`{text}` ends in a status: a flakes or skips line is a regular expression (a baseline goes to --baseline)"
                )));
            }
            out.push(Regex::new(&text).map_err(|e| bad(format!("not a regular expression: {e}")))?);
        }
    }
    Ok(out)
}

/// deqp-runner's `RunnerResults::from_csv`: empty and `#` lines skipped; every other line
/// `name,Status` and anything after a further comma (the duration) ignored; nothing trimmed;
/// an unknown status or a name given twice refused.
fn baseline(path: &Path) -> Result<HashMap<String, Status>, ExpectationError> {
    let mut out = HashMap::new();
    for (i, line) in text_of(path)?.lines().enumerate() {
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |problem: String| ExpectationError::Line {
            path: path.to_path_buf(),
            line: i + 1,
            problem,
        };
        let mut fields = line.splitn(3, ',');
        let (name, status) = match (fields.next(), fields.next()) {
            (Some(name), Some(status)) if !name.is_empty() && !status.is_empty() => (name, status),
            _ => {
                return Err(bad(format!(
                    "`{line}` is not `case,Status[,duration]` (e.g. `fog_linear,Fail`)"
                )));
            }
        };
        let status = status
            .parse::<Status>()
            .map_err(|e| bad(format!("{e}; a baseline line is `case,Status`")))?;
        if out.insert(name.to_string(), status).is_some() {
            return Err(bad(format!("`{name}` is listed twice")));
        }
    }
    Ok(out)
}

impl Expectations {
    /// Reads whichever files are given (deqp-runner takes one baseline and any number of
    /// flake and skip lists).
    pub fn load(
        baseline_file: Option<&Path>,
        flakes: &[PathBuf],
        skips: &[PathBuf],
    ) -> Result<Self, ExpectationError> {
        Ok(Self {
            baseline: baseline_file.map(baseline).transpose()?.unwrap_or_default(),
            flakes: patterns(flakes)?,
            skips: patterns(skips)?,
        })
    }

    /// Whether a skip pattern names `case`.
    pub fn skipped(&self, case: &str) -> bool {
        self.skips.iter().any(|r| r.is_match(case))
    }

    /// What the baseline says of `case`.
    pub fn baseline_of(&self, case: &str) -> Option<Status> {
        self.baseline.get(case).copied()
    }

    /// The status of a case that ran: its outcome against the baseline by deqp-runner's
    /// rules, a known defect of the driver counting as a baseline `Fail`, then the flake
    /// list for whatever is not a success.
    pub fn status(&self, report: &CaseReport) -> Status {
        let baseline = self.baseline_of(report.name);
        let status = match &report.verdict {
            Verdict::Pass => Status::with_baseline(TestStatus::Pass, baseline),
            Verdict::Fail => Status::with_baseline(TestStatus::Fail, baseline),
            Verdict::Unsupported(_) => Status::with_baseline(TestStatus::Skip, baseline),
            Verdict::ExpectedFailure(_) => Status::with_baseline(TestStatus::Fail, Some(Status::Fail)),
            Verdict::DefectNotSeen(_) => Status::with_baseline(TestStatus::Pass, Some(Status::Fail)),
            Verdict::Crash(_) => Status::with_baseline(TestStatus::Crash, baseline),
            Verdict::Timeout(_) => Status::with_baseline(TestStatus::Timeout, baseline),
        };
        if !status.is_success() && self.flakes.iter().any(|r| r.is_match(report.name)) {
            Status::KnownFlake
        } else {
            status
        }
    }
}

/// deqp-runner's flake detection: a case that did not succeed is run again, and a second
/// run that ends otherwise makes it a `Flake`.
pub fn after_rerun(first: Status, second: Status) -> Status {
    if first != second { Status::Flake } else { first }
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
/// A case's problems with the report directory's own path taken out: a report carries no
/// absolute path of the machine it ran on, and its images are named relative to it.
fn portable_problems(dir: &Path, report: &CaseReport) -> Vec<String> {
    report.problems.iter().map(|p| portable(dir, p)).collect()
}

/// `text` with the report directory's path taken out of the paths in it.
fn portable(dir: &Path, text: &str) -> String {
    text.replace(&format!("{}/", dir.display()), "")
}

fn relative(dir: &Path, path: &Path) -> String {
    path.strip_prefix(dir).unwrap_or(path).display().to_string()
}

fn metrics(report: &CaseReport) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(c) = report.comparison.as_ref().filter(|c| c.compared > 0) {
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

/// `results.csv` and `failures.csv` as deqp-runner writes them: no header, sorted by name,
/// `name,status,duration` (seconds, as `f32` prints them; 0 for a case not run) and
/// `name,status` for the statuses that are not a success.
pub fn deqp_csvs(rows: &[Row<'_>]) -> (String, String) {
    let mut sorted: Vec<&Row<'_>> = rows.iter().collect();
    sorted.sort_by_key(|r| r.case.name);
    let mut results = String::new();
    let mut failures = String::new();
    for row in sorted {
        let seconds = row.report.as_ref().map_or(0.0, |r| r.duration.as_secs_f32());
        writeln!(results, "{},{},{seconds}", row.case.name, row.status).unwrap();
        if !row.status.is_success() {
            writeln!(failures, "{},{}", row.case.name, row.status).unwrap();
        }
    }
    (results, failures)
}

/// Writes `results.csv`, `failures.csv`, `results.json`, `junit.xml` and `report.html` into
/// `dir` (the case images are already under it).
pub fn write(dir: &Path, device: &DeviceInfo, run: &RunInfo, rows: &[Row<'_>]) -> std::io::Result<()> {
    let (results, failures) = deqp_csvs(rows);
    let write = |name: &str, text: String| {
        lightshow::output::write_bytes_atomic(&dir.join(name), text.as_bytes()).map_err(std::io::Error::other)
    };
    write("results.csv", results)?;
    write("failures.csv", failures)?;
    write("results.json", json(dir, device, run, rows))?;
    write("junit.xml", junit(dir, device, run, rows))?;
    write("report.html", html(dir, device, run, rows))?;
    Ok(())
}

fn json(dir: &Path, device: &DeviceInfo, run: &RunInfo, rows: &[Row<'_>]) -> String {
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
                case["problems"] = portable_problems(dir, r).into();
                case["status_message"] = portable(dir, &status_message(row)).into();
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
            "api_version": device.vulkan_version(),
        },
        "run": {
            "lightshow_version": run.lightshow_version,
            "commit": run.commit,
            "validation": run.validation,
            "filters": run.filters,
            "expectations": run.expectations.iter().map(|(role, file)| serde_json::json!({ "role": role, "file": file })).collect::<Vec<_>>(),
            "started": run.started,
            "duration_s": run.duration.as_secs_f64(),
        },
        "counts": counts,
        "cases": cases,
    });
    serde_json::to_string_pretty(&value).unwrap()
}

/// Why a row has its status, in a line: the known defect or baseline line that expected
/// it, the flake list, or the first problem.
pub fn status_message(row: &Row<'_>) -> String {
    let report = row.report.as_ref();
    let first_problem = report
        .and_then(|r| r.problems.first())
        .and_then(|p| p.lines().next())
        .unwrap_or("");
    let defect = report.and_then(|r| match &r.verdict {
        Verdict::ExpectedFailure(id) | Verdict::DefectNotSeen(id) => Some(id.as_str()),
        _ => None,
    });
    match (row.status, defect) {
        (Status::ExpectedFail, Some(id)) => {
            format!("ExpectedFail: known defect `{id}`, whose signature matched: {first_problem}")
        }
        (Status::UnexpectedImprovement(_), Some(id)) => format!(
            "{}: known defect `{id}` of this driver was not seen; update crates/lightshow-conform/src/known-defects.toml if the driver is fixed",
            row.status
        ),
        (Status::ExpectedFail, None) => format!("ExpectedFail: the baseline lists it: {first_problem}"),
        (Status::UnexpectedImprovement(_), None) => {
            format!(
                "{}: the baseline lists it as failing; update the baseline",
                row.status
            )
        }
        (Status::KnownFlake, _) => format!("KnownFlake: a flakes pattern names it: {first_problem}"),
        (Status::Flake, _) => format!("Flake: it ended otherwise when run again: {first_problem}"),
        (Status::Skip, _) if report.is_none() => "Skip: a skips pattern names it".to_string(),
        (status, _) if first_problem.is_empty() => status.to_string(),
        (status, _) => format!("{status}: {first_problem}"),
    }
}

/// A status as a CSS class name (no parentheses).
fn css_class(status: Status) -> &'static str {
    match status {
        Status::UnexpectedImprovement(_) => "UnexpectedImprovement",
        other => other.as_str(),
    }
}

fn junit(dir: &Path, device: &DeviceInfo, run: &RunInfo, rows: &[Row<'_>]) -> String {
    use quick_junit::{NonSuccessKind, Property, Report, TestCase, TestCaseStatus, TestSuite};
    let mut suite = TestSuite::new(format!("lightshow conform on {}", device.name));
    for (name, value) in run.rows(device) {
        suite.add_property(Property::new(name, value));
    }
    if let Ok(started) = chrono::DateTime::parse_from_rfc3339(&run.started) {
        suite.set_timestamp(started);
    }
    suite.set_time(run.duration);
    for row in rows {
        // ExpectedFail is a skip naming what expected it, as CI dashboards show known
        // failures; an unexpected improvement fails, as it fails the run.
        let mut status = match row.status {
            Status::Pass | Status::Warn | Status::Flake | Status::KnownFlake => TestCaseStatus::success(),
            Status::Skip | Status::ExpectedFail => TestCaseStatus::skipped(),
            Status::Crash | Status::Timeout | Status::Missing => {
                TestCaseStatus::non_success(NonSuccessKind::Error)
            }
            Status::Fail | Status::UnexpectedImprovement(_) => {
                TestCaseStatus::non_success(NonSuccessKind::Failure)
            }
        };
        if let Some(r) = &row.report
            && !r.problems.is_empty()
        {
            status.set_description(portable_problems(dir, r).join("\n"));
        }
        status.set_message(portable(dir, &status_message(row)));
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

fn html(dir: &Path, device: &DeviceInfo, run: &RunInfo, rows: &[Row<'_>]) -> String {
    // Each status the run has, in the order a reader looks for them.
    let mut counts: Vec<(Status, usize)> = Vec::new();
    let mut order: Vec<Status> = rows.iter().map(|r| r.status).collect();
    order.sort_by_key(|s| (s.is_success(), *s == Status::Pass, s.as_str()));
    order.dedup();
    for status in order {
        counts.push((status, rows.iter().filter(|r| r.status == status).count()));
    }
    let mut h = String::new();
    h.push_str(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>lightshow conform</title><style>\n\
         body{font:14px system-ui,sans-serif;margin:2em;max-width:1200px}\n\
         table{border-collapse:collapse}.run th{text-align:right}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}\n\
         .Pass{background:#dfd}.Fail{background:#fcc}.ExpectedFail{background:#ffd}.UnexpectedImprovement{background:#def}.Crash,.Timeout,.Missing{background:#f99}.KnownFlake{background:#fdb}\n\
         .Flake{background:#fdb}.Skip{background:#eee}\n\
         .case{border-top:2px solid #888;margin-top:1.5em;padding-top:.5em}\n\
         .images{display:flex;gap:12px}.images figure{margin:0}\n\
         .images img{width:256px;image-rendering:pixelated;border:1px solid #888}\n\
         pre{white-space:pre-wrap;background:#f6f6f6;padding:4px}\n\
         </style></head><body>\n",
    );
    writeln!(h, "<h1>lightshow conform</h1>").unwrap();
    h.push_str("<table class=\"run\">");
    for (name, value) in run.rows(device) {
        write!(h, "<tr><th>{}</th><td>{}</td></tr>", escape(name), escape(&value)).unwrap();
    }
    h.push_str("</table><h2>Summary</h2>\n");
    h.push_str("<table><tr>");
    for (status, n) in &counts {
        write!(
            h,
            "<th class=\"{}\">{status}</th><td>{n}</td>",
            css_class(*status)
        )
        .unwrap();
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
                            .filter(|c| c.compared > 0)
                            .map_or(String::new(), |c| c.max_channel_error.to_string()),
                        match r.comparison {
                            Some(c) if c.compared > 0 => format!("{} / {}", c.outliers, c.compared),
                            // No pixel was compared: say what was checked instead.
                            _ => format!("checks only ({})", r.checks.len()),
                        },
                        format!("{:.2} s", r.duration.as_secs_f64()),
                    )
                });
        writeln!(
            h,
            "<tr><td><a href=\"#{0}\">{0}</a></td><td>{1}</td><td class=\"{2}\">{3}</td><td>{error}</td><td>{failing}</td><td>{time}</td></tr>",
            row.case.name,
            row.case.tags().join(", "),
            css_class(row.status),
            row.status
        )
        .unwrap();
    }
    h.push_str("</table>\n");
    for row in rows {
        writeln!(
            h,
            "<div class=\"case\" id=\"{0}\"><h3>{0} <span class=\"{1}\">{2}</span></h3><p>{3}</p><p><b>Tolerance:</b> {4}</p><p><b>Status:</b> {5}</p>",
            row.case.name,
            css_class(row.status),
            row.status,
            escape(row.case.summary),
            escape(row.case.tolerance_reason),
            escape(&portable(dir, &status_message(row)))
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
                let src = escape(&relative(dir, path));
                write!(
                    h,
                    "<figure><a href=\"{src}\" title=\"full size\"><img src=\"{src}\" alt=\"{label}\"></a>\
                     <figcaption>{label} (<a href=\"{src}\">full size</a>)</figcaption></figure>",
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
        if r.comparison.is_none_or(|c| c.compared == 0) {
            write!(
                h,
                "<p>No image is compared: the case checks {}.</p>",
                escape(
                    &r.checks
                        .iter()
                        .map(|c| c.name.replace('_', " "))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            )
            .unwrap();
        }
        if !r.problems.is_empty() {
            write!(h, "<pre>{}</pre>", escape(&portable_problems(dir, r).join("\n"))).unwrap();
        }
        h.push_str("</div>\n");
    }
    h.push_str("</body></html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CaseReport, Verdict};

    /// deqp-runner's `with_baseline`, written out as its table (anholt/deqp-runner,
    /// `src/runner_results.rs`): for each baseline entry, what an observed Pass, Fail, Skip,
    /// Crash, Timeout and Warn become.
    const DEQP_RUNNER_TABLE: [(&str, [&str; 6]); 16] = [
        ("", ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"]),
        ("Pass", ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"]),
        (
            "Fail",
            [
                "UnexpectedImprovement(Pass)",
                "ExpectedFail",
                "UnexpectedImprovement(Skip)",
                "Crash",
                "Timeout",
                "UnexpectedImprovement(Warn)",
            ],
        ),
        (
            "Crash",
            [
                "UnexpectedImprovement(Pass)",
                "UnexpectedImprovement(Fail)",
                "UnexpectedImprovement(Skip)",
                "ExpectedFail",
                "Timeout",
                "UnexpectedImprovement(Warn)",
            ],
        ),
        (
            "Timeout",
            [
                "UnexpectedImprovement(Pass)",
                "UnexpectedImprovement(Fail)",
                "UnexpectedImprovement(Skip)",
                "Crash",
                "ExpectedFail",
                "Warn",
            ],
        ),
        ("Skip", ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"]),
        ("Flake", ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"]),
        ("KnownFlake", ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"]),
        (
            "Warn",
            ["Pass", "Fail", "Skip", "Crash", "Timeout", "ExpectedFail"],
        ),
        (
            "Missing",
            [
                "UnexpectedImprovement(Pass)",
                "Fail",
                "UnexpectedImprovement(Skip)",
                "Crash",
                "Timeout",
                "Warn",
            ],
        ),
        (
            "ExpectedFail",
            ["Pass", "ExpectedFail", "Skip", "ExpectedFail", "Timeout", "Warn"],
        ),
        (
            "UnexpectedImprovement(Pass)",
            ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"],
        ),
        (
            "UnexpectedImprovement(Fail)",
            ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"],
        ),
        (
            "UnexpectedImprovement(Skip)",
            ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"],
        ),
        (
            "UnexpectedImprovement(Warn)",
            ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"],
        ),
        (
            "UnexpectedImprovement(Crash)",
            ["Pass", "Fail", "Skip", "Crash", "Timeout", "Warn"],
        ),
    ];
    const OBSERVED: [TestStatus; 6] = [
        TestStatus::Pass,
        TestStatus::Fail,
        TestStatus::Skip,
        TestStatus::Crash,
        TestStatus::Timeout,
        TestStatus::Warn,
    ];
    /// deqp-runner's `is_success`, written out.
    const SUCCESSES: [&str; 6] = ["Pass", "Skip", "Warn", "Flake", "KnownFlake", "ExpectedFail"];

    #[test]
    fn every_observed_status_against_every_baseline_entry() {
        for (baseline, results) in DEQP_RUNNER_TABLE {
            let baseline = (!baseline.is_empty()).then(|| baseline.parse::<Status>().unwrap());
            for (observed, want) in OBSERVED.iter().zip(results) {
                let got = Status::with_baseline(*observed, baseline);
                assert_eq!(got.as_str(), want, "observed {observed}, baseline {baseline:?}");
                assert_eq!(got.is_success(), SUCCESSES.contains(&want), "{want}");
            }
        }
        // Only the improvements are forgiven by --allow-unexpected-improvement.
        let improvement = Status::UnexpectedImprovement(TestStatus::Pass);
        assert!(improvement.fails_run(false) && !improvement.fails_run(true));
        for failure in [Status::Fail, Status::Crash, Status::Timeout, Status::Missing] {
            assert!(failure.fails_run(true), "{failure}");
        }
        assert_eq!(after_rerun(Status::Fail, Status::Pass), Status::Flake);
        assert_eq!(after_rerun(Status::Fail, Status::Fail), Status::Fail);
    }

    fn report(name: &'static str, verdict: Verdict) -> CaseReport {
        CaseReport::of(
            name,
            verdict,
            vec!["what went wrong".into()],
            std::time::Duration::from_millis(1250),
        )
    }

    fn scratch(label: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lightshow-{label}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A case's verdict through the baseline, the flakes list and lightshow's known defects:
    /// a known defect seen with its signature is a baseline `Fail` that failed, one not seen
    /// a stale baseline, and one seen with another signature (a plain `Fail` verdict) fails.
    #[test]
    fn verdicts_through_baseline_flakes_and_known_defects() {
        let dir = scratch("status");
        let (baseline, flakes) = (dir.join("fails.txt"), dir.join("flakes.txt"));
        std::fs::write(
            &baseline,
            "failing,Fail\npassing,Pass\ncrashing,Crash\nflaky_failing,Fail\nunsupported,Fail\n",
        )
        .unwrap();
        std::fs::write(&flakes, "flaky\n").unwrap();
        let e = Expectations::load(Some(&baseline), &[flakes], &[]).unwrap();
        let defect = || "lavapipe-defect".to_string();
        let unsupported = || Verdict::Unsupported("samplerAnisotropy".into());
        let table = [
            ("plain", Verdict::Pass, "Pass"),
            ("plain", Verdict::Fail, "Fail"),
            ("plain", unsupported(), "Skip"),
            ("failing", Verdict::Fail, "ExpectedFail"),
            ("failing", Verdict::Pass, "UnexpectedImprovement(Pass)"),
            ("unsupported", unsupported(), "UnexpectedImprovement(Skip)"),
            ("crashing", Verdict::Fail, "UnexpectedImprovement(Fail)"),
            ("crashing", Verdict::Pass, "UnexpectedImprovement(Pass)"),
            ("passing", Verdict::Pass, "Pass"),
            ("passing", Verdict::Fail, "Fail"),
            // Unanchored, as deqp-runner's RegexSet: `flaky` names `not_flaky_at_all` too.
            ("flaky", Verdict::Fail, "KnownFlake"),
            ("not_flaky_at_all", Verdict::Fail, "KnownFlake"),
            ("flaky", Verdict::Pass, "Pass"),
            // A success is never turned into a flake; a stale baseline on a flaky case is.
            ("flaky_failing", Verdict::Fail, "ExpectedFail"),
            ("flaky_failing", Verdict::Pass, "KnownFlake"),
            ("plain", Verdict::ExpectedFailure(defect()), "ExpectedFail"),
            (
                "plain",
                Verdict::DefectNotSeen(defect()),
                "UnexpectedImprovement(Pass)",
            ),
            (
                "passing",
                Verdict::DefectNotSeen(defect()),
                "UnexpectedImprovement(Pass)",
            ),
        ];
        for (name, verdict, want) in table {
            let got = e.status(&report(name, verdict.clone()));
            assert_eq!(got.as_str(), want, "{name} {verdict:?}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn baselines_are_read_as_deqp_runner_reads_them() {
        let dir = scratch("baseline");
        let path = dir.join("fails.txt");
        let load = |text: &str| {
            std::fs::write(&path, text).unwrap();
            Expectations::load(Some(&path), &[], &[]).map_err(|e| e.to_string())
        };
        // Comments, blank lines, a third column (the duration of a results.csv) and
        // UnexpectedImprovement(..) are accepted.
        let e =
            load("# lavapipe\n\nfog_linear,Fail\nclear_colour,Crash,0.25\nx,UnexpectedImprovement(Pass)\n")
                .unwrap();
        assert_eq!(e.baseline_of("clear_colour"), Some(Status::Crash));
        assert_eq!(e.baseline_of("fog_linear"), Some(Status::Fail));
        assert_eq!(e.baseline_of("fog_exp"), None);
        for (text, line, says) in [
            ("fog_linear,Fail\nbroken line\n", 2, "is not `case,Status"),
            ("clear_colour,Fail\ncase,Banana\n", 2, "`Banana` is not a status"),
            // Nothing is trimmed, as in deqp-runner.
            ("clear_colour,Fail \n", 1, "`Fail ` is not a status"),
            (
                "clear_colour,UnexpectedPass\n",
                1,
                "`UnexpectedPass` is not a status",
            ),
            ("a,Fail\nb,Pass\na,Crash\n", 3, "`a` is listed twice"),
            ("  \n", 1, "is not `case,Status"),
            (",Fail\n", 1, "is not `case,Status"),
        ] {
            let e = load(text).unwrap_err();
            assert!(
                e.contains(&format!("fails.txt:{line}:")) && e.contains(says),
                "{text:?}: {e}"
            );
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn skip_and_flake_lists_are_unanchored_expressions_with_includes() {
        let dir = scratch("lists");
        let (skips, more) = (dir.join("skips.txt"), dir.join("more-skips.txt"));
        std::fs::write(&skips, "# lavapipe\nfog_.*\n\nmore-skips.txt\n").unwrap();
        std::fs::write(&more, "^pbr_white$\n").unwrap();
        let e = Expectations::load(None, &[], std::slice::from_ref(&skips)).unwrap();
        assert!(e.skipped("fog_linear") && e.skipped("pbr_fog_x") && e.skipped("pbr_white"));
        assert!(!e.skipped("pbr_white_furnace") && !e.skipped("clear_colour"));
        for (text, says) in [
            ("(unclosed\n", "not a regular expression"),
            ("fog_linear,Fail\n", "ends in a status"),
            ("skips.txt\n", "more than 8 deep"),
        ] {
            std::fs::write(&skips, text).unwrap();
            let e = Expectations::load(None, &[], std::slice::from_ref(&skips))
                .unwrap_err()
                .to_string();
            assert!(e.contains("skips.txt:1:") && e.contains(says), "{text:?}: {e}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// deqp-runner's reader, written out apart from lightshow's: each non-comment line must
    /// match `^([^,]+),([^,]+)`, the status one of its names; results.csv's third column is
    /// the duration in seconds.
    fn parse_like_deqp_runner(text: &str) -> Vec<(String, String, Option<f32>)> {
        let line_re = Regex::new(r"^([^,]+),([^,]+)(?:,(.*))?$").unwrap();
        text.lines()
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(|l| {
                let cap = line_re
                    .captures(l)
                    .unwrap_or_else(|| panic!("deqp-runner refuses {l:?}"));
                let status = cap[2].to_string();
                assert!(
                    status.parse::<Status>().is_ok(),
                    "deqp-runner refuses the status {status:?}"
                );
                let duration = cap.get(3).map(|d| d.as_str().parse::<f32>().unwrap());
                (cap[1].to_string(), status, duration)
            })
            .collect()
    }

    #[test]
    fn csvs_have_deqp_runners_columns_and_order() {
        let cases = crate::registry();
        let (a, b, c) = (&cases[2], &cases[0], &cases[1]);
        let rows = vec![
            Row {
                case: a,
                report: Some(report(a.name, Verdict::Fail)),
                status: Status::ExpectedFail,
            },
            Row {
                case: b,
                report: Some(report(b.name, Verdict::Pass)),
                status: Status::UnexpectedImprovement(TestStatus::Pass),
            },
            Row {
                case: c,
                report: None,
                status: Status::Skip,
            },
        ];
        let (results, failures) = deqp_csvs(&rows);
        let parsed = parse_like_deqp_runner(&results);
        let mut names = [a.name, b.name, c.name];
        names.sort();
        assert_eq!(parsed.iter().map(|r| r.0.as_str()).collect::<Vec<_>>(), names);
        for (name, status, duration) in &parsed {
            let (want_status, want_duration) = if name == a.name {
                ("ExpectedFail", 1.25)
            } else if name == b.name {
                ("UnexpectedImprovement(Pass)", 1.25)
            } else {
                ("Skip", 0.0)
            };
            assert_eq!(
                (status.as_str(), *duration),
                (want_status, Some(want_duration)),
                "{name}"
            );
        }
        // failures.csv: the statuses that are not a success, two columns.
        let failed = parse_like_deqp_runner(&failures);
        assert_eq!(
            failed,
            vec![(
                b.name.to_string(),
                "UnexpectedImprovement(Pass)".to_string(),
                None
            )]
        );
        // Our own baseline reader takes results.csv back as a baseline.
        let dir = scratch("csv");
        std::fs::write(dir.join("results.csv"), &results).unwrap();
        let e = Expectations::load(Some(&dir.join("results.csv")), &[], &[]).unwrap();
        assert_eq!(e.baseline_of(a.name), Some(Status::ExpectedFail));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn status_messages_name_what_expected_a_failure() {
        let case = &crate::registry()[0];
        let row = |verdict: Verdict, status: Status| Row {
            case,
            report: Some(report(case.name, verdict)),
            status,
        };
        let seen = status_message(&row(
            Verdict::ExpectedFailure("lp-x".into()),
            Status::ExpectedFail,
        ));
        assert!(
            seen.contains("known defect `lp-x`") && seen.contains("what went wrong"),
            "{seen}"
        );
        let gone = status_message(&row(
            Verdict::DefectNotSeen("lp-x".into()),
            Status::UnexpectedImprovement(TestStatus::Pass),
        ));
        assert!(gone.contains("`lp-x`") && gone.contains("not seen"), "{gone}");
        let listed = status_message(&row(Verdict::Fail, Status::ExpectedFail));
        assert!(listed.contains("baseline lists it"), "{listed}");
        assert_eq!(
            css_class(Status::UnexpectedImprovement(TestStatus::Skip)),
            "UnexpectedImprovement"
        );
    }
}
