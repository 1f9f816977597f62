//! lightshow's mutation check. Each mutation in the list changes one formula, in a shader
//! or in a CPU twin, in a copy of the repository (`target/mutate/tree`, so the working tree
//! is never touched); the test suite runs against it, and the mutation is *caught* when a
//! test fails, *survived* when every test passes. A mutation that cannot change any output
//! says why (`equivalent`) and is expected to survive. A mutation that does not build is
//! reported as invalid: the list is wrong, not the tests.
//!
//! ```sh
//! cargo run --release -p mutate                  # every mutation (about 30 minutes on 2 cores)
//! cargo run --release -p mutate -- --filter fog  # those whose name or area contains "fog"
//! ```

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail, ensure};
use clap::Parser;
use serde::Deserialize;

#[derive(Parser)]
#[command(
    about = "Applies single-point mutations to lightshow's shaders and twins and reports which the tests catch"
)]
struct Args {
    /// The mutation list.
    #[arg(long, default_value = "crates/mutate/mutations.toml")]
    list: PathBuf,
    /// Only mutations whose name or area contains this.
    #[arg(long)]
    filter: Option<String>,
    /// Where the mutated copy of the repository and its build live.
    #[arg(long, default_value = "target/mutate")]
    work: PathBuf,
    /// Give up on one test run after this many seconds (and count the mutation as caught:
    /// it made the suite hang).
    #[arg(long, default_value_t = 900)]
    timeout: u64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MutationFile {
    /// `cargo` arguments every mutation runs unless it names its own.
    default_tests: Vec<String>,
    #[serde(rename = "mutation")]
    mutations: Vec<Mutation>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Mutation {
    /// What the mutation does, in a few words.
    name: String,
    /// The technique it breaks (lighting, sampling, mips, combiners, ...).
    area: String,
    /// The file, relative to the repository root.
    file: PathBuf,
    /// Text that occurs exactly once in the file.
    find: String,
    /// What replaces it.
    replace: String,
    /// `cargo` arguments, when not the default ones.
    tests: Option<Vec<String>>,
    /// Why the mutation cannot change any output, when it cannot.
    equivalent: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
enum Outcome {
    Caught(Vec<String>),
    Survived,
    Invalid(String),
}

fn main() -> Result<()> {
    let args = Args::parse();
    let root = repository_root()?;
    let list_path = root.join(&args.list);
    let text =
        std::fs::read_to_string(&list_path).with_context(|| format!("reading {}", list_path.display()))?;
    let file: MutationFile =
        toml::from_str(&text).with_context(|| format!("parsing {}", list_path.display()))?;
    let chosen: Vec<&Mutation> = file
        .mutations
        .iter()
        .filter(|m| {
            args.filter
                .as_deref()
                .is_none_or(|f| m.name.contains(f) || m.area.contains(f))
        })
        .collect();
    ensure!(!chosen.is_empty(), "no mutation matches the filter");
    let work = root.join(&args.work);
    let tree = work.join("tree");
    let target = work.join("target");
    sync_tree(&root, &tree)?;
    // Every mutation must apply to the pristine tree before any time is spent.
    for m in &chosen {
        let original = std::fs::read_to_string(tree.join(&m.file))
            .with_context(|| format!("{}: {}", m.name, m.file.display()))?;
        let count = original.matches(&m.find).count();
        ensure!(
            count == 1,
            "mutation `{}`: `{}` occurs {count} times in {}, not once",
            m.name,
            m.find,
            m.file.display()
        );
    }
    let timeout = Duration::from_secs(args.timeout);
    eprintln!("baseline: the unmutated suite must pass");
    let started = Instant::now();
    let baseline = run_tests(&tree, &target, &file.default_tests, timeout)?;
    if baseline != Outcome::Survived {
        bail!("the unmutated suite does not pass: {baseline:?}");
    }
    eprintln!("baseline passed in {:.0} s", started.elapsed().as_secs_f64());

    let mut rows = Vec::new();
    for (i, m) in chosen.iter().enumerate() {
        let path = tree.join(&m.file);
        let original = std::fs::read_to_string(&path)?;
        std::fs::write(&path, original.replacen(&m.find, &m.replace, 1))?;
        let started = Instant::now();
        let outcome = run_tests(
            &tree,
            &target,
            m.tests.as_ref().unwrap_or(&file.default_tests),
            timeout,
        );
        std::fs::write(&path, &original)?;
        let outcome = outcome?;
        let took = started.elapsed();
        eprintln!(
            "[{:>2}/{}] {:<9} {}: {} ({:.0} s){}",
            i + 1,
            chosen.len(),
            label(&outcome, m),
            m.area,
            m.name,
            took.as_secs_f64(),
            match &outcome {
                Outcome::Caught(by) => format!("\n          by {}", by.join(", ")),
                Outcome::Invalid(why) => format!("\n          {why}"),
                Outcome::Survived => String::new(),
            }
        );
        rows.push((*m, outcome, took));
    }
    let report = report(&rows);
    std::fs::write(work.join("report.md"), &report)?;
    println!("{report}");
    let bad = rows
        .iter()
        .filter(|(m, o, _)| {
            matches!(o, Outcome::Invalid(_)) || (*o == Outcome::Survived && m.equivalent.is_none())
        })
        .count();
    if bad > 0 {
        bail!("{bad} mutation(s) survived without a reason, or did not build");
    }
    Ok(())
}

fn label(outcome: &Outcome, m: &Mutation) -> &'static str {
    match (outcome, &m.equivalent) {
        (Outcome::Caught(_), _) => "caught",
        (Outcome::Survived, Some(_)) => "equivalent",
        (Outcome::Survived, None) => "SURVIVED",
        (Outcome::Invalid(_), _) => "INVALID",
    }
}

fn report(rows: &[(&Mutation, Outcome, Duration)]) -> String {
    let caught = rows.iter().filter(|r| matches!(r.1, Outcome::Caught(_))).count();
    let equivalent = rows
        .iter()
        .filter(|r| r.1 == Outcome::Survived && r.0.equivalent.is_some())
        .count();
    let total: f64 = rows.iter().map(|r| r.2.as_secs_f64()).sum();
    let mut out = format!(
        "# Mutation check\n\ncaught {caught} of {} ({equivalent} equivalent, expected to survive), {:.0} min of test runs\n\n\
         | outcome | area | mutation | file | caught by / reason |\n|---|---|---|---|---|\n",
        rows.len(),
        total / 60.0
    );
    for (m, outcome, _) in rows {
        let detail = match outcome {
            Outcome::Caught(by) => by.join(", "),
            Outcome::Survived => m.equivalent.clone().unwrap_or_else(|| "nothing failed".into()),
            Outcome::Invalid(why) => why.clone(),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | `{}` | {} |",
            label(outcome, m),
            m.area,
            m.name,
            m.file.display(),
            detail.replace('|', "\\|")
        );
    }
    out
}

fn repository_root() -> Result<PathBuf> {
    let output = Command::new("git")
        .args(["rev-parse", "--show-toplevel"])
        .output()?;
    ensure!(
        output.status.success(),
        "run mutate inside the lightshow repository"
    );
    Ok(PathBuf::from(String::from_utf8(output.stdout)?.trim()))
}

/// Copies every tracked (and untracked, not ignored) file into `tree`, writing only files whose
/// contents differ, so the copy's incremental build stays warm between runs, and removes the
/// copy's files the repository no longer has (a moved `src/bin/` would still be a target).
fn sync_tree(root: &Path, tree: &Path) -> Result<()> {
    let output = Command::new("git")
        .current_dir(root)
        .args(["ls-files", "-z", "--cached", "--others", "--exclude-standard"])
        .output()?;
    ensure!(output.status.success(), "git ls-files failed");
    let files: BTreeSet<&str> = std::str::from_utf8(&output.stdout)?
        .split('\0')
        .filter(|f| !f.is_empty())
        .collect();
    for &file in &files {
        let (from, to) = (root.join(file), tree.join(file));
        let Ok(contents) = std::fs::read(&from) else {
            continue; // deleted in the working tree but still tracked
        };
        if std::fs::read(&to).ok().as_deref() != Some(&contents[..]) {
            std::fs::create_dir_all(to.parent().expect("a file has a parent"))?;
            std::fs::write(&to, contents)?;
        }
    }
    remove_stale(tree, Path::new(""), &files)
}

/// Removes the files under `tree/dir` that are not in `keep` (paths relative to `tree`), and
/// the folders that leaves empty.
fn remove_stale(tree: &Path, dir: &Path, keep: &BTreeSet<&str>) -> Result<()> {
    for entry in std::fs::read_dir(tree.join(dir))? {
        let entry = entry?;
        let relative = dir.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            remove_stale(tree, &relative, keep)?;
            // A folder left empty (its files moved away) goes too; one with files fails here.
            let _ = std::fs::remove_dir(tree.join(&relative));
        } else if relative.to_str().is_none_or(|r| !keep.contains(r)) {
            std::fs::remove_file(tree.join(&relative))?;
        }
    }
    Ok(())
}

/// Runs `cargo <args>` in `tree`; the outcome lists the tests that failed.
fn run_tests(tree: &Path, target: &Path, args: &[String], timeout: Duration) -> Result<Outcome> {
    let log = target.join("last-run.log");
    std::fs::create_dir_all(target)?;
    let log_file = std::fs::File::create(&log)?;
    let mut child = Command::new("cargo")
        .current_dir(tree)
        .args(args)
        .env("CARGO_TARGET_DIR", target)
        .stdout(log_file.try_clone()?)
        .stderr(log_file)
        .stdin(Stdio::null())
        .spawn()
        .context("running cargo")?;
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if started.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    let failed = failed_tests(&text);
    Ok(match status {
        None => Outcome::Caught(vec![format!("the suite hung past {} s", timeout.as_secs())]),
        Some(s) if s.success() => Outcome::Survived,
        Some(_) if !failed.is_empty() => Outcome::Caught(failed),
        Some(_) => {
            let reason = text
                .lines()
                .find(|l| l.starts_with("error") || l.contains("GLSL compilation failed"))
                .unwrap_or("cargo failed without a failing test")
                .to_string();
            Outcome::Invalid(reason)
        }
    })
}

/// The tests a cargo test log says failed: from each `test NAME ... FAILED` line and from
/// the `failures:` list at the end (parallel tests' output can interleave with the first).
fn failed_tests(log: &str) -> Vec<String> {
    let mut failed: Vec<String> = log
        .lines()
        .filter_map(|l| l.strip_prefix("test ")?.strip_suffix(" ... FAILED"))
        .map(|t| t.trim().to_string())
        .collect();
    let mut in_list = false;
    for line in log.lines() {
        if line == "failures:" {
            in_list = true;
        } else if in_list {
            match line.strip_prefix("    ") {
                Some(name) if !name.trim().is_empty() && !name.contains(' ') => {
                    failed.push(name.trim().to_string())
                }
                _ => in_list = false,
            }
        }
    }
    // A test binary killed by a signal (a mutation that makes it crash) failed as a whole.
    for line in log.lines() {
        if let Some(rest) = line.split("process didn't exit successfully: `").nth(1)
            && let Some((binary, status)) = rest.split_once('`')
            && status.contains("signal:")
        {
            let name = binary.rsplit('/').next().unwrap_or(binary);
            let name = name.rsplit_once('-').map_or(name, |(stem, _hash)| stem);
            let signal = status
                .trim()
                .trim_start_matches('(')
                .split(',')
                .next()
                .unwrap_or("");
            failed.push(format!("{name} (crashed, {signal})"));
        }
    }
    failed.sort();
    failed.dedup();
    failed
}

#[cfg(test)]
mod tests {
    use super::failed_tests;

    #[test]
    fn failed_tests_survive_interleaved_output() {
        let log = "test a::one ... ok\ntest a::two validation_canary_fires: noise ... FAILED-ish\n\
                   \nfailures:\n\n---- a::two ----\ndetail\n\nfailures:\n    a::two\n    a::three\n\n\
                   test result: FAILED. 1 passed; 2 failed\ntest b::four ... FAILED\n";
        assert_eq!(failed_tests(log), ["a::three", "a::two", "b::four"]);
    }

    #[test]
    fn a_crashed_test_binary_counts_as_failed() {
        let log = "test adopt_names_a_missing_feature ... ok
error: test failed, to rerun pass `--test adopt`
                   Caused by:
  process didn't exit successfully: `/t/debug/deps/adopt-f11c0685bb445b8b`                    (signal: 11, SIGSEGV: invalid memory reference)
";
        assert_eq!(failed_tests(log), ["adopt (crashed, signal: 11)"]);
    }
}
