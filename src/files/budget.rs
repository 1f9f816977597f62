//! One memory budget per load, charged before allocating.

use std::sync::atomic::{AtomicU64, Ordering};

use super::FileError;

/// A quarter of the machine's memory (`MemTotal` in `/proc/meminfo`), or 4 GiB where that
/// cannot be read: what one load may take unless the caller says otherwise.
pub fn default_memory_budget() -> u64 {
    const FALLBACK: u64 = 4 << 30;
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|info| {
            let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
            let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kib.saturating_mul(1024) / 4)
        })
        .filter(|&b| b > 0)
        .unwrap_or(FALLBACK)
}

/// The bytes one load may still take. Shared by the threads that decode a file's images.
#[derive(Debug)]
pub struct MemoryBudget {
    allowed: u64,
    used: AtomicU64,
}

impl MemoryBudget {
    /// A budget of `allowed` bytes, none used.
    pub fn new(allowed: u64) -> Self {
        Self {
            allowed,
            used: AtomicU64::new(0),
        }
    }

    /// The budget.
    pub fn allowed(&self) -> u64 {
        self.allowed
    }

    /// What has been charged.
    pub fn used(&self) -> u64 {
        self.used.load(Ordering::Relaxed)
    }

    /// What is left.
    pub fn remaining(&self) -> u64 {
        self.allowed.saturating_sub(self.used())
    }

    /// Takes `bytes` for `what` (named lazily, for the error), or refuses when they do not fit.
    pub fn charge(&self, bytes: u64, what: impl FnOnce() -> String) -> Result<(), FileError> {
        let mut used = self.used.load(Ordering::Relaxed);
        loop {
            let total = used.saturating_add(bytes);
            if total > self.allowed {
                return Err(FileError::OverBudget {
                    what: what(),
                    needed: bytes,
                    used,
                    allowed: self.allowed,
                });
            }
            match self
                .used
                .compare_exchange_weak(used, total, Ordering::Relaxed, Ordering::Relaxed)
            {
                Ok(_) => return Ok(()),
                Err(now) => used = now,
            }
        }
    }

    /// [`MemoryBudget::charge`] for `count` items of `each` bytes.
    pub fn charge_items(
        &self,
        count: usize,
        each: usize,
        what: impl FnOnce() -> String,
    ) -> Result<(), FileError> {
        self.charge((count as u64).saturating_mul(each as u64), what)
    }
}
