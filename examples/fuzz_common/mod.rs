//! What the fuzzers share: a reproducible random source, the seed and duration from the
//! command line, and panics caught, saved and counted instead of printed.

#[allow(dead_code)] // each fuzzer uses a subset
pub mod hazards;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

static LAST_PANIC: std::sync::Mutex<String> = std::sync::Mutex::new(String::new());

/// xorshift64*: reproducible from the seed printed at the start.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// `SECONDS [SEED]` from the command line: 60 s and a seed from the clock by default.
pub fn seconds_and_seed() -> (u64, u64) {
    let seconds = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(60);
    let seed = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_nanos() as u64
                | 1
        });
    (seconds, seed)
}

/// Counts of one fuzzing run, and where its finds go.
pub struct Campaign {
    pub crashes: PathBuf,
    pub execs: u64,
    pub accepted: u64,
    pub refused: u64,
    pub found: u64,
    /// Inputs that reached the file-system layer: they named an external file and got past
    /// parsing to where it is resolved (counted by the fuzzer, which knows its inputs).
    pub reached_files: u64,
    pub slowest: Duration,
    start: Instant,
}

impl Campaign {
    /// Starts counting; finds are saved under `crashes`. Panics are what is being looked
    /// for: the hook keeps where each happened and prints no backtrace.
    pub fn start(crashes: &Path) -> Self {
        std::fs::create_dir_all(crashes).unwrap();
        std::panic::set_hook(Box::new(|info| {
            if let Some(l) = info.location() {
                *LAST_PANIC.lock().unwrap() = format!("{}:{}", l.file(), l.line());
            }
        }));
        Self {
            crashes: crashes.to_path_buf(),
            execs: 0,
            accepted: 0,
            refused: 0,
            found: 0,
            reached_files: 0,
            slowest: Duration::ZERO,
            start: Instant::now(),
        }
    }

    pub fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }

    /// Runs one input (`bytes`, a mutant of `seed`), counting an `Ok`, a typed error, a
    /// panic (saved) or a run over five seconds (saved); returns the outcome when there was
    /// no panic.
    pub fn run<T, E>(
        &mut self,
        seed: &str,
        bytes: &[u8],
        f: impl FnOnce() -> Result<T, E> + std::panic::UnwindSafe,
    ) -> Option<Result<T, E>> {
        let began = Instant::now();
        let outcome = std::panic::catch_unwind(f);
        let took = began.elapsed();
        self.slowest = self.slowest.max(took);
        self.execs += 1;
        let file_name = seed.replace('/', "_");
        let outcome = match outcome {
            Ok(Ok(v)) => {
                self.accepted += 1;
                Some(Ok(v))
            }
            Ok(Err(e)) => {
                self.refused += 1;
                Some(Err(e))
            }
            Err(panic) => {
                self.found += 1;
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                let path = self.crashes.join(format!("crash-{}-{file_name}", self.found));
                std::fs::write(&path, bytes).unwrap();
                let location = LAST_PANIC.lock().unwrap().clone();
                println!(
                    "PANIC at {location} on a mutant of {seed}: {message} (saved {})",
                    path.display()
                );
                None
            }
        };
        if took > Duration::from_secs(5) {
            let path = self.crashes.join(format!("slow-{}-{file_name}", self.execs));
            std::fs::write(&path, bytes).unwrap();
            println!(
                "SLOW: {:.1} s on a mutant of {seed} (saved {})",
                took.as_secs_f64(),
                path.display()
            );
        }
        outcome
    }

    /// Prints the totals (`accepted` says what an accepted input is) and exits non-zero when
    /// anything panicked.
    pub fn finish(self, accepted: &str) {
        let secs = self.start.elapsed().as_secs_f64();
        println!(
            "{} executions in {secs:.0} s ({:.0}/s): {} {accepted}, {} refused with an error, {} panics, {} reached the file-system layer; slowest {:.0} ms",
            self.execs,
            self.execs as f64 / secs,
            self.accepted,
            self.refused,
            self.found,
            self.reached_files,
            self.slowest.as_secs_f64() * 1e3
        );
        if self.found > 0 {
            std::process::exit(1);
        }
    }
}
