//! Known driver defects, read from `known-defects.toml` beside this file (or a file a user
//! gives): which driver and versions, which cases, and the signature the failure has there.
//! A failure is expected only when the signature explains all of it; anything else on the
//! same driver is an ordinary failure.

use serde::Deserialize;

use super::compare::Outlier;
use crate::{CaseError, Result};
use lightshow::gpu::DeviceInfo;

/// The known defects shipped with lightshow.
pub const BUILT_IN: &str = include_str!("known-defects.toml");

/// One driver bug and what its failures look like.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnownDefect {
    /// A short stable name, e.g. `lavapipe-noperspective-corner`.
    pub id: String,
    /// Glob over case names (`texture_noperspective`, `texture_*`).
    pub cases: String,
    /// `driverID` without its prefix, e.g. `MESA_LLVMPIPE`.
    pub driver_id: String,
    /// Driver versions (a semver requirement over the version in `driverInfo`), e.g.
    /// `>=22.3.0, <22.4.0`.
    pub versions: String,
    /// What goes wrong, for people.
    pub what: String,
    /// The case run and what it measured when the defect was recorded.
    pub evidence: String,
    /// Everything a failure explained by this defect may show; a failure showing anything
    /// else is not this defect.
    #[serde(rename = "symptom")]
    pub symptoms: Vec<Symptom>,
}

/// One part of a defect's signature.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Symptom {
    /// Pixels over tolerance, every one inside `region`, at most `max_pixels` of them, none
    /// more than `max_error` codes outside the allowed range.
    Pixels {
        /// x, y, width, height in the case's image.
        region: [u32; 4],
        /// How many pixels may fail.
        max_pixels: usize,
        /// How far (codes) a failing pixel may be off.
        max_error: u8,
    },
    /// A named check of the case failing with a value in `min..=max`.
    Check {
        /// The check's name.
        name: String,
        /// Lowest value seen with the defect.
        min: f64,
        /// Highest value seen with the defect.
        max: f64,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DefectFile {
    #[serde(rename = "defect", default)]
    defects: Vec<KnownDefect>,
}

/// Parses a known-defects file (`source` names it in errors), checking every glob and
/// version requirement.
pub fn parse(source: &str, text: &str) -> Result<Vec<KnownDefect>> {
    let bad = |problem: String| CaseError::InputFile {
        file: source.to_string(),
        problem,
    };
    let file: DefectFile = toml::from_str(text).map_err(|e| bad(e.to_string()))?;
    for d in &file.defects {
        glob::Pattern::new(&d.cases)
            .map_err(|e| bad(format!("defect `{}`: cases `{}`: {e}", d.id, d.cases)))?;
        semver::VersionReq::parse(&d.versions)
            .map_err(|e| bad(format!("defect `{}`: versions `{}`: {e}", d.id, d.versions)))?;
        if d.symptoms.is_empty() {
            return Err(bad(format!(
                "defect `{}` has no [[defect.symptom]]: a defect without a signature would excuse any failure",
                d.id
            )));
        }
    }
    Ok(file.defects)
}

/// The defects shipped with lightshow.
pub fn built_in() -> &'static [KnownDefect] {
    static DEFECTS: std::sync::OnceLock<Vec<KnownDefect>> = std::sync::OnceLock::new();
    DEFECTS.get_or_init(|| {
        parse("crates/lightshow-conform/src/known-defects.toml", BUILT_IN)
            .expect("the built-in defect list parses (unit-tested)")
    })
}

impl KnownDefect {
    /// Whether the defect concerns `case` on `device`'s driver.
    pub fn applies(&self, case: &str, device: &DeviceInfo) -> bool {
        let case_matches = glob::Pattern::new(&self.cases).is_ok_and(|p| p.matches(case));
        let version_matches = match (semver::VersionReq::parse(&self.versions), device.driver_version()) {
            (Ok(req), Some(version)) => req.matches(&version),
            _ => false,
        };
        case_matches && device.driver_id == self.driver_id && version_matches
    }

    /// Whether this defect explains every failed part of `failure`.
    pub fn explains(&self, failure: &Failure<'_>) -> bool {
        let checks_explained = failure.failed_checks.iter().all(|&(name, value)| {
            self.symptoms.iter().any(|s| match s {
                Symptom::Check { name: n, min, max } => n == name && (*min..=*max).contains(&value),
                Symptom::Pixels { .. } => false,
            })
        });
        let pixels_explained = failure.outliers.is_empty()
            || self.symptoms.iter().any(|s| match *s {
                Symptom::Pixels {
                    region: [x, y, w, h],
                    max_pixels,
                    max_error,
                } => {
                    failure.outliers.len() <= max_pixels
                        && failure.outliers.iter().all(|o| {
                            (x..x + w).contains(&o.x) && (y..y + h).contains(&o.y) && o.error <= max_error
                        })
                }
                Symptom::Check { .. } => false,
            });
        checks_explained && pixels_explained
    }
}

/// The parts of a case's failure a defect may explain. Validation messages and errors are
/// never a driver's known bug, so a failure with them is never passed here.
#[derive(Debug, Clone, Copy)]
pub struct Failure<'a> {
    /// Pixels over tolerance when the image comparison failed (empty when it passed).
    pub outliers: &'a [Outlier],
    /// Checks that failed, with their values.
    pub failed_checks: &'a [(&'a str, f64)],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defect(symptoms: &str) -> KnownDefect {
        let text = format!(
            r#"
[[defect]]
id = "test"
cases = "texture_*"
driver_id = "MESA_LLVMPIPE"
versions = ">=22.3.0, <22.4.0"
what = "w"
evidence = "e"
{symptoms}
"#
        );
        parse("test", &text).unwrap().remove(0)
    }

    /// The core library's anisotropy quirks are the defects measured here: same driver, same
    /// versions, and a case the defect excuses that measures anisotropic filtering.
    #[test]
    fn the_core_anisotropy_quirks_are_built_in_defects() {
        for quirk in lightshow::render::ANISOTROPY_WORSE_THAN_TRILINEAR {
            let defect = built_in()
                .iter()
                .find(|d| d.id == quirk.defect)
                .unwrap_or_else(|| panic!("quirk `{}` names no built-in defect", quirk.defect));
            assert_eq!(defect.driver_id, quirk.driver_id, "{}", quirk.defect);
            assert_eq!(defect.versions, quirk.versions, "{}", quirk.defect);
            assert!(defect.cases.starts_with("texture_anisotropy"), "{}", quirk.defect);
        }
    }

    #[test]
    fn the_built_in_list_parses_and_names_real_cases() {
        let defects = parse("built-in", BUILT_IN).unwrap();
        assert!(!defects.is_empty());
        for d in &defects {
            let pattern = glob::Pattern::new(&d.cases).unwrap();
            assert!(
                super::super::registry().iter().any(|c| pattern.matches(c.name)),
                "defect `{}` matches no case",
                d.id
            );
        }
    }

    #[test]
    fn a_defect_without_symptoms_is_refused() {
        let text = r#"
[[defect]]
id = "lazy"
cases = "*"
driver_id = "X"
versions = "*"
what = "w"
evidence = "e"
symptom = []
"#;
        let e = parse("f.toml", text).unwrap_err().to_string();
        assert!(
            e.contains("f.toml") && e.contains("lazy") && e.contains("signature"),
            "{e}"
        );
        let e = parse("f.toml", "[[defect]]\nid = 3").unwrap_err().to_string();
        assert!(e.contains("f.toml"), "{e}");
    }

    #[test]
    fn pixels_outside_the_signature_are_not_explained() {
        let d = defect(
            r#"
[[defect.symptom]]
kind = "pixels"
region = [10, 20, 30, 4]
max_pixels = 3
max_error = 25
"#,
        );
        let at = |x, y, error| Outlier { x, y, error };
        let explained = |outliers: &[Outlier]| {
            d.explains(&Failure {
                outliers,
                failed_checks: &[],
            })
        };
        assert!(explained(&[at(10, 20, 25), at(39, 23, 1)]));
        assert!(!explained(&[at(10, 20, 26)]), "too far off");
        assert!(!explained(&[at(40, 20, 5)]), "outside the region");
        assert!(!explained(&[at(10, 20, 1); 4]), "too many");
        assert!(
            !d.explains(&Failure {
                outliers: &[],
                failed_checks: &[("mean", 3.0)]
            }),
            "a failed check the signature does not name"
        );
    }

    #[test]
    fn checks_must_fall_in_the_measured_range() {
        let d = defect(
            r#"
[[defect.symptom]]
kind = "check"
name = "mean"
min = 15.0
max = 30.0
"#,
        );
        let with = |value| {
            d.explains(&Failure {
                outliers: &[],
                failed_checks: &[("mean", value)],
            })
        };
        assert!(with(22.0));
        assert!(!with(40.0));
        assert!(!with(14.0));
        let pixels = [Outlier { x: 0, y: 0, error: 9 }];
        assert!(
            !d.explains(&Failure {
                outliers: &pixels,
                failed_checks: &[]
            }),
            "pixel failures need a pixel symptom"
        );
    }
}
