//! What the benchmarks share: warm-up and repeated runs with medians and min/max, a table of
//! comparisons (each a ratio against a baseline measured in the same run), written as JSON
//! under `target/bench/`, and whole-process runs with their wall time and peak memory.

#![allow(dead_code)] // each bench uses a part

pub mod graphs;
pub mod replay;

use std::path::Path;
use std::time::{Duration, Instant};

/// Samples of one measurement.
#[derive(Debug, Clone)]
pub struct Stats {
    pub samples: Vec<f64>,
}

impl Stats {
    /// `warmup` unmeasured runs of `f`, then `runs` measured ones (seconds).
    pub fn time(warmup: usize, runs: usize, mut f: impl FnMut()) -> Self {
        for _ in 0..warmup {
            f();
        }
        let samples = (0..runs.max(1))
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect();
        Self { samples }
    }

    /// Samples measured elsewhere.
    pub fn of(samples: Vec<f64>) -> Self {
        Self { samples }
    }

    fn sorted(&self) -> Vec<f64> {
        let mut s = self.samples.clone();
        s.sort_by(f64::total_cmp);
        s
    }

    pub fn median(&self) -> f64 {
        let s = self.sorted();
        s[s.len() / 2]
    }

    pub fn min(&self) -> f64 {
        self.sorted()[0]
    }

    pub fn max(&self) -> f64 {
        *self.sorted().last().unwrap()
    }
}

/// One row: a measurement against its baseline, and the target the ratio should meet.
pub struct Row {
    pub id: String,
    pub what: String,
    pub unit: &'static str,
    pub value: Stats,
    pub baseline: Option<(String, Stats)>,
    pub target: Option<Target>,
    pub note: String,
}

/// What a row should meet.
#[derive(Debug, Clone, Copy)]
pub enum Target {
    /// value / baseline at most this.
    RatioAtMost(f64),
    /// value / baseline at least this.
    RatioAtLeast(f64),
    /// The median value at most this (in the row's unit, seconds for "s").
    AtMost(f64),
}

impl Row {
    pub fn new(id: &str, what: &str, unit: &'static str, value: Stats) -> Self {
        Self {
            id: id.into(),
            what: what.into(),
            unit,
            value,
            baseline: None,
            target: None,
            note: String::new(),
        }
    }

    pub fn against(self, name: &str, baseline: Stats) -> Self {
        Self {
            baseline: Some((name.into(), baseline)),
            ..self
        }
    }

    pub fn target(self, target: Target) -> Self {
        Self {
            target: Some(target),
            ..self
        }
    }

    pub fn note(self, note: impl Into<String>) -> Self {
        Self {
            note: note.into(),
            ..self
        }
    }

    pub fn ratio(&self) -> Option<f64> {
        self.baseline
            .as_ref()
            .map(|(_, b)| self.value.median() / b.median())
    }

    pub fn holds(&self) -> Option<bool> {
        Some(match self.target? {
            Target::RatioAtMost(t) => self.ratio()? <= t,
            Target::RatioAtLeast(t) => self.ratio()? >= t,
            Target::AtMost(t) => self.value.median() <= t,
        })
    }
}

/// The rows of one run, printed as a table and written as JSON.
#[derive(Default)]
pub struct Report {
    pub rows: Vec<Row>,
}

impl Report {
    pub fn add(&mut self, row: Row) {
        self.print_row(&row);
        self.rows.push(row);
    }

    fn print_row(&self, r: &Row) {
        let scale = |v: f64| match r.unit {
            "s" if v < 1e-3 => format!("{:.1} us", v * 1e6),
            "s" => format!("{:.1} ms", v * 1e3),
            "us" => format!("{:.1} us", v * 1e6),
            "MiB" => format!("{v:.0} MiB"),
            _ => format!("{v:.3} {}", r.unit),
        };
        let spread = |s: &Stats| format!("{} [{} .. {}]", scale(s.median()), scale(s.min()), scale(s.max()));
        let base = r
            .baseline
            .as_ref()
            .map_or("-".to_string(), |(name, s)| format!("{name}: {}", spread(s)));
        let ratio = r.ratio().map_or("-".to_string(), |x| format!("{x:.3}x"));
        let goal = match r.target {
            Some(Target::RatioAtMost(t)) => format!("ratio <= {t}"),
            Some(Target::RatioAtLeast(t)) => format!("ratio >= {t}"),
            Some(Target::AtMost(t)) => format!("<= {}", scale(t)),
            None => String::new(),
        };
        let verdict = match r.holds() {
            Some(true) => format!("holds ({goal})"),
            Some(false) => format!("MISSES ({goal})"),
            None => goal,
        };
        println!(
            "{:<4} {:<58} {:<34} {:<44} {:>8} {}",
            r.id,
            r.what,
            spread(&r.value),
            base,
            ratio,
            verdict
        );
        if !r.note.is_empty() {
            println!("     {}", r.note);
        }
    }

    /// Writes `target/bench/<name>.json`.
    pub fn write_json(&self, name: &str) {
        let rows: Vec<serde_json::Value> = self
            .rows
            .iter()
            .map(|r| {
                let stats = |s: &Stats| {
                    serde_json::json!({"median": s.median(), "min": s.min(), "max": s.max(), "samples": s.samples})
                };
                serde_json::json!({
                    "id": r.id,
                    "what": r.what,
                    "unit": r.unit,
                    "value": stats(&r.value),
                    "baseline": r.baseline.as_ref().map(|(n, s)| serde_json::json!({"name": n, "value": stats(s)})),
                    "ratio": r.ratio(),
                    "target": r.target.map(|t| format!("{t:?}")),
                    "holds": r.holds(),
                    "note": r.note,
                })
            })
            .collect();
        let doc = serde_json::json!({
            "machine": machine(),
            "date": date(),
            "rows": rows,
        });
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
        println!("wrote {}", path.display());
    }
}

/// CPU model and core count.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!(
        "{} x {cpu}",
        std::thread::available_parallelism().map_or(0, |n| n.get())
    )
}

pub fn date() -> String {
    std::process::Command::new("date")
        .arg("-u")
        .arg("+%Y-%m-%dT%H:%M:%SZ")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

/// A finished process: wall time (seconds), peak resident memory (MiB) and success.
pub struct ProcessRun {
    pub wall: f64,
    pub peak_mib: f64,
    pub ok: bool,
}

/// Runs `program` with `args` (and extra environment), waiting with `wait4` for its own peak
/// RSS.
pub fn run_process(program: &Path, args: &[&str], env: &[(&str, &str)]) -> ProcessRun {
    let mut command = std::process::Command::new(program);
    command
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null());
    for (k, v) in env {
        command.env(k, v);
    }
    let start = Instant::now();
    // Reaped by wait4 below (which std's Child::wait cannot do: it drops the rusage).
    #[allow(clippy::zombie_processes)]
    let child = command
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", program.display()));
    let mut status = 0;
    // SAFETY: a zeroed rusage is a valid out-parameter; the pid is our child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    let wall = start.elapsed().as_secs_f64();
    ProcessRun {
        wall,
        // ru_maxrss is in KiB on Linux.
        peak_mib: usage.ru_maxrss as f64 / 1024.0,
        ok: pid > 0 && libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
    }
}

/// Median wall time and peak memory of `runs` runs after one warm-up.
pub fn process_stats(runs: usize, mut f: impl FnMut() -> ProcessRun) -> Option<(Stats, Stats)> {
    let warm = f();
    if !warm.ok {
        return None;
    }
    let mut wall = Vec::new();
    let mut mem = Vec::new();
    for _ in 0..runs {
        let r = f();
        if !r.ok {
            return None;
        }
        wall.push(r.wall);
        mem.push(r.peak_mib);
    }
    Some((Stats::of(wall), Stats::of(mem)))
}

/// A duration in seconds.
pub fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}
