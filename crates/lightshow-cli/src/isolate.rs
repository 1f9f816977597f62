//! `lightshow conform --isolate`: each case in a child process of this binary, as deqp-runner
//! runs its caselists, so that a driver crash ends one case as `Crash` and the run goes on,
//! and a case past `--timeout` is killed and ends as `Timeout`. The child (`conform --run-one
//! CASE --result-file FILE`) runs the case as an in-process run would and writes its report
//! as JSON (`lightshow_conform::wire`); its output goes to `logs/CASE.log` in the report.

use std::ffi::OsString;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use lightshow_conform::{Case, CaseReport, RunOptions, Verdict, run_case, wire};

/// How children are started.
pub struct Isolation {
    /// This binary.
    pub exe: PathBuf,
    /// The global flags the child needs (`--device`, `--no-validate`).
    pub global_args: Vec<OsString>,
    /// The report directory (the child writes its images under it).
    pub report_dir: PathBuf,
    /// How long a case may run.
    pub timeout: Duration,
}

/// A test-only fault for `--run-one`: `LIGHTSHOW_TEST_FAULT=abort:CASE` aborts the child
/// running CASE, `hang:CASE` makes it sleep forever, so that the tests can show `Crash` and
/// `Timeout` without a broken driver at hand.
const TEST_FAULT: &str = "LIGHTSHOW_TEST_FAULT";

fn blank_report(case: &Case, verdict: Verdict, problem: String, duration: Duration) -> CaseReport {
    CaseReport::of(case.name, verdict, vec![problem], duration)
}

/// The last lines of a child's log, for the problem text.
fn log_tail(path: &Path) -> String {
    let text = std::fs::read(path)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(6)..].join("\n")
}

fn how_it_ended(status: ExitStatus) -> String {
    match (status.code(), status.signal()) {
        (_, Some(signal)) => {
            let name = match signal {
                libc::SIGABRT => "SIGABRT",
                libc::SIGSEGV => "SIGSEGV",
                libc::SIGBUS => "SIGBUS",
                libc::SIGILL => "SIGILL",
                libc::SIGFPE => "SIGFPE",
                libc::SIGKILL => "SIGKILL",
                _ => "a signal",
            };
            format!("killed by {name} ({signal})")
        }
        (Some(code), None) => format!("exited with status {code}"),
        (None, None) => "ended without a status".into(),
    }
}

/// Runs `case` in a child process and reads its report back; a child that dies or writes
/// nothing is a `Crash`, one past the timeout is killed and is a `Timeout`.
pub fn run_isolated(case: &'static Case, isolation: &Isolation) -> CaseReport {
    let started = Instant::now();
    let logs = isolation.report_dir.join("logs");
    let (result_path, log_path) = (
        logs.join(format!("{}.json", case.name)),
        logs.join(format!("{}.log", case.name)),
    );
    let log_name = format!("logs/{}.log", case.name);
    let spawned = std::fs::create_dir_all(&logs)
        .and_then(|()| {
            let _ = std::fs::remove_file(&result_path);
            std::fs::File::create(&log_path)
        })
        .and_then(|log| {
            Command::new(&isolation.exe)
                .args(&isolation.global_args)
                .arg("conform")
                .arg("--run-one")
                .arg(case.name)
                .arg("--result-file")
                .arg(&result_path)
                .arg("--report")
                .arg(&isolation.report_dir)
                .stdin(Stdio::null())
                .stdout(log.try_clone()?)
                .stderr(log)
                .spawn()
        });
    let mut child = match spawned {
        Ok(child) => child,
        Err(e) => {
            return blank_report(
                case,
                Verdict::Crash(format!("could not start: {e}")),
                format!("could not start a child process for the case: {e}"),
                started.elapsed(),
            );
        }
    };
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Ok(status),
            Ok(None) if started.elapsed() > isolation.timeout => {
                let _ = child.kill();
                let _ = child.wait();
                break Err(());
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => {
                let _ = child.kill();
                let _ = child.wait();
                return blank_report(
                    case,
                    Verdict::Crash(format!("lost: {e}")),
                    format!("lost the case's child process: {e}"),
                    started.elapsed(),
                );
            }
        }
    };
    let elapsed = started.elapsed();
    let Ok(status) = status else {
        return blank_report(
            case,
            Verdict::Timeout(isolation.timeout),
            format!(
                "ran past the {:.1} s timeout (--timeout) and was killed; its output is in {log_name}",
                isolation.timeout.as_secs_f64()
            ),
            elapsed,
        );
    };
    let result = std::fs::read_to_string(&result_path);
    match (status.success(), result) {
        (true, Ok(text)) => match wire::from_json(case, &text) {
            Ok(report) => report,
            Err(e) => blank_report(
                case,
                Verdict::Crash(format!("unreadable result: {e}")),
                format!("its child process wrote an unreadable result ({e}); its output is in {log_name}"),
                elapsed,
            ),
        },
        (_, _) => {
            let how = how_it_ended(status);
            blank_report(
                case,
                Verdict::Crash(how.clone()),
                format!(
                    "its child process {how} before writing a result; the end of {log_name}:\n{}",
                    log_tail(&log_path)
                ),
                elapsed,
            )
        }
    }
}

/// The child's side: runs `case` and writes its report to `result_file`.
pub fn run_one(case: &'static Case, options: &RunOptions, result_file: &Path) -> Result<()> {
    if let Ok(fault) = std::env::var(TEST_FAULT) {
        match fault.split_once(':') {
            Some(("abort", name)) if name == case.name => std::process::abort(),
            Some(("hang", name)) if name == case.name => loop {
                std::thread::sleep(Duration::from_secs(3600));
            },
            _ => {}
        }
    }
    let report = run_case(case, options);
    lightshow::output::write_bytes_atomic(result_file, wire::to_json(&report).as_bytes())
        .with_context(|| format!("writing the case's result to {}", result_file.display()))
}
