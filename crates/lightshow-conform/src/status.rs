//! Statuses as deqp-runner (anholt/deqp-runner) names and combines them: what a case did
//! ([`TestStatus`]), what the run makes of it against a baseline ([`Status`],
//! deqp-runner's `RunnerStatus`), and which statuses fail the run.
//!
//! The rules follow deqp-runner's `RunnerStatus::with_baseline`: a failure the baseline
//! lists is expected, a pass (or skip) where the baseline lists a failure, crash or timeout
//! is an `UnexpectedImprovement(..)` and fails the run, so a stale baseline cannot pass
//! silently. lightshow's known driver defects act as a baseline entry of `Fail` written by
//! lightshow: seen with their signature, `ExpectedFail`; not seen,
//! `UnexpectedImprovement(Pass)`.

use std::fmt;
use std::str::FromStr;

/// What one case did, before any baseline: deqp-runner's `TestStatus`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TestStatus {
    /// Within tolerance, every check held, no validation message.
    Pass,
    /// Anything else that it ran to the end with.
    Fail,
    /// Passed with a warning (deqp's quality warnings); lightshow's cases never report it,
    /// but baselines may name it.
    Warn,
    /// Not run: the device lacks what it needs.
    Skip,
    /// The process running it died.
    Crash,
    /// It ran past its time limit.
    Timeout,
}

impl TestStatus {
    /// Every status, in deqp-runner's order.
    pub const ALL: [Self; 6] = [
        Self::Pass,
        Self::Fail,
        Self::Warn,
        Self::Skip,
        Self::Crash,
        Self::Timeout,
    ];

    /// The name deqp-runner writes.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pass => "Pass",
            Self::Fail => "Fail",
            Self::Warn => "Warn",
            Self::Skip => "Skip",
            Self::Crash => "Crash",
            Self::Timeout => "Timeout",
        }
    }
}

impl fmt::Display for TestStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A name that is not a status.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a status; deqp-runner's are {names}", names = Status::NAMES.join(", "))]
pub struct UnknownStatus(pub String);

impl FromStr for TestStatus {
    type Err = UnknownStatus;

    fn from_str(s: &str) -> Result<Self, UnknownStatus> {
        Self::ALL
            .into_iter()
            .find(|t| t.as_str() == s)
            .ok_or_else(|| UnknownStatus(s.to_string()))
    }
}

/// A case's status in the run: deqp-runner's `RunnerStatus`, spelt as it spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// Passed.
    Pass,
    /// Failed, and no baseline line or known defect expects it.
    Fail,
    /// Not run (a skip pattern), or run without what it needs.
    Skip,
    /// The process running it died.
    Crash,
    /// Failed once and passed when run again (or the other way round).
    Flake,
    /// Failed, and a flake pattern names it.
    KnownFlake,
    /// Passed with a warning.
    Warn,
    /// Never reported (the run ended first).
    Missing,
    /// Failed as the baseline or a known defect of this driver says it does.
    ExpectedFail,
    /// Did better than the baseline or a known defect says: the list wants updating.
    UnexpectedImprovement(TestStatus),
    /// Ran past its time limit.
    Timeout,
}

impl Status {
    /// Every name a baseline line may give (`UnexpectedImprovement(X)` for each X too).
    pub const NAMES: [&'static str; 15] = [
        "Pass",
        "Fail",
        "Skip",
        "Crash",
        "Flake",
        "KnownFlake",
        "Warn",
        "Missing",
        "ExpectedFail",
        "UnexpectedImprovement(Pass)",
        "UnexpectedImprovement(Fail)",
        "UnexpectedImprovement(Warn)",
        "UnexpectedImprovement(Skip)",
        "UnexpectedImprovement(Crash)",
        "Timeout",
    ];

    /// The name in `results.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pass => "Pass",
            Self::Fail => "Fail",
            Self::Skip => "Skip",
            Self::Crash => "Crash",
            Self::Flake => "Flake",
            Self::KnownFlake => "KnownFlake",
            Self::Warn => "Warn",
            Self::Missing => "Missing",
            Self::ExpectedFail => "ExpectedFail",
            Self::UnexpectedImprovement(TestStatus::Pass) => "UnexpectedImprovement(Pass)",
            Self::UnexpectedImprovement(TestStatus::Fail) => "UnexpectedImprovement(Fail)",
            Self::UnexpectedImprovement(TestStatus::Warn) => "UnexpectedImprovement(Warn)",
            Self::UnexpectedImprovement(TestStatus::Skip) => "UnexpectedImprovement(Skip)",
            Self::UnexpectedImprovement(TestStatus::Crash) => "UnexpectedImprovement(Crash)",
            Self::UnexpectedImprovement(TestStatus::Timeout) => "UnexpectedImprovement(Timeout)",
            Self::Timeout => "Timeout",
        }
    }

    /// The status of an observation with no baseline.
    pub fn observed(status: TestStatus) -> Self {
        match status {
            TestStatus::Pass => Self::Pass,
            TestStatus::Fail => Self::Fail,
            TestStatus::Warn => Self::Warn,
            TestStatus::Skip => Self::Skip,
            TestStatus::Crash => Self::Crash,
            TestStatus::Timeout => Self::Timeout,
        }
    }

    /// deqp-runner's `with_baseline`: what `observed` becomes when the baseline lists the
    /// case as `baseline` (anything not matched keeps its status).
    pub fn with_baseline(observed: TestStatus, baseline: Option<Status>) -> Self {
        use Status as R;
        use TestStatus as T;
        let Some(baseline) = baseline else {
            return Self::observed(observed);
        };
        match (observed, baseline) {
            (T::Fail, R::Fail | R::ExpectedFail) => R::ExpectedFail,
            (T::Fail, R::Crash | R::Timeout) => R::UnexpectedImprovement(T::Fail),
            (T::Pass, R::Fail | R::Crash | R::Missing | R::Timeout) => R::UnexpectedImprovement(T::Pass),
            (T::Crash, R::Crash | R::ExpectedFail) => R::ExpectedFail,
            (T::Warn, R::Fail | R::Crash) => R::UnexpectedImprovement(T::Warn),
            (T::Warn, R::Warn) => R::ExpectedFail,
            (T::Skip, R::Fail | R::Crash | R::Missing | R::Timeout) => R::UnexpectedImprovement(T::Skip),
            (T::Timeout, R::Timeout) => R::ExpectedFail,
            (observed, _) => Self::observed(observed),
        }
    }

    /// Whether the run may still pass with it (deqp-runner's `is_success`).
    pub fn is_success(self) -> bool {
        matches!(
            self,
            Self::Pass | Self::Skip | Self::Warn | Self::Flake | Self::KnownFlake | Self::ExpectedFail
        )
    }

    /// Whether it fails the run: every status but a success, and an unexpected improvement
    /// only when `allow_improvements` is false.
    pub fn fails_run(self, allow_improvements: bool) -> bool {
        let forgiven = allow_improvements && matches!(self, Self::UnexpectedImprovement(_));
        !(self.is_success() || forgiven)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Status {
    type Err = UnknownStatus;

    fn from_str(s: &str) -> Result<Self, UnknownStatus> {
        if let Some(inner) = s
            .strip_prefix("UnexpectedImprovement(")
            .and_then(|r| r.strip_suffix(')'))
        {
            return inner
                .parse::<TestStatus>()
                .map(Self::UnexpectedImprovement)
                .map_err(|_| UnknownStatus(s.to_string()));
        }
        let plain = [
            Self::Pass,
            Self::Fail,
            Self::Skip,
            Self::Crash,
            Self::Flake,
            Self::KnownFlake,
            Self::Warn,
            Self::Missing,
            Self::ExpectedFail,
            Self::Timeout,
        ];
        plain
            .into_iter()
            .find(|r| r.as_str() == s)
            .ok_or_else(|| UnknownStatus(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every name parses back to its status, and nothing near one does.
    #[test]
    fn names_round_trip_and_others_are_refused() {
        for name in Status::NAMES {
            assert_eq!(name.parse::<Status>().unwrap().as_str(), name);
        }
        assert_eq!(
            "UnexpectedImprovement(Timeout)".parse::<Status>(),
            Ok(Status::UnexpectedImprovement(TestStatus::Timeout))
        );
        for bad in [
            "UnexpectedPass",
            "pass",
            "Fail ",
            " Fail",
            "Banana",
            "UnexpectedImprovement(Banana)",
            "UnexpectedImprovement(Pass",
            "",
        ] {
            assert!(bad.parse::<Status>().is_err(), "{bad:?}");
        }
    }
}
