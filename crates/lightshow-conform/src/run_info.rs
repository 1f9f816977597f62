//! What a conformance run was, for a report that describes itself: the lightshow that ran it
//! (version and commit), the device, driver and Vulkan version, whether validation was on,
//! the filters and expectation files, when it started and how long it took.

use std::time::{Duration, SystemTime};

use lightshow::gpu::DeviceInfo;

/// A conformance run's own description, written at the head of every report form.
#[derive(Debug, Clone)]
pub struct RunInfo {
    /// lightshow's version (`Cargo.toml`).
    pub lightshow_version: String,
    /// The git commit it was built from, or `unknown`.
    pub commit: String,
    /// Whether the Khronos validation layer (with synchronization validation) was on.
    pub validation: bool,
    /// The `--filter` globs (empty: every case).
    pub filters: Vec<String>,
    /// The expectation files by role (`baseline`, `flakes`, `skips`), as file names only:
    /// a report carries no absolute path of the machine it ran on.
    pub expectations: Vec<(String, String)>,
    /// When the run started, RFC 3339 in UTC.
    pub started: String,
    /// How long it took, report writing aside.
    pub duration: Duration,
}

impl RunInfo {
    /// The description of a run that started at `started` and took `duration`.
    pub fn new(
        validation: bool,
        filters: Vec<String>,
        expectations: Vec<(String, String)>,
        started: SystemTime,
        duration: Duration,
    ) -> Self {
        Self {
            lightshow_version: lightshow::VERSION.to_string(),
            commit: lightshow::COMMIT.to_string(),
            validation,
            filters,
            expectations,
            started: chrono::DateTime::<chrono::Utc>::from(started)
                .to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            duration,
        }
    }

    /// The header's rows, label and value, for `device`.
    pub fn rows(&self, device: &DeviceInfo) -> Vec<(&'static str, String)> {
        let mut rows = vec![
            (
                "lightshow",
                format!("{} (commit {})", self.lightshow_version, self.commit),
            ),
            ("device", device.name.clone()),
            ("driver", format!("{} ({})", device.driver, device.driver_id)),
            ("Vulkan", device.vulkan_version()),
            (
                "validation",
                if self.validation {
                    "on: Khronos validation layer with synchronization validation; any message fails a case"
                        .into()
                } else {
                    "OFF (--no-validate): verdicts do not count validation messages".into()
                },
            ),
            (
                "filters",
                if self.filters.is_empty() {
                    "none: every case".into()
                } else {
                    self.filters.join(", ")
                },
            ),
        ];
        for (role, file) in &self.expectations {
            rows.push((
                match role.as_str() {
                    "baseline" => "baseline",
                    "flakes" => "flakes",
                    _ => "skips",
                },
                file.clone(),
            ));
        }
        rows.push(("started", self.started.clone()));
        rows.push(("duration", format!("{:.1} s", self.duration.as_secs_f64())));
        rows
    }
}
