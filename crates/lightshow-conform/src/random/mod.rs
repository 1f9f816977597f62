//! Randomized differential cases (`lightshow conform --random N --seed S`): parameters drawn
//! at random in areas the CPU oracle covers, each rendered on the device and checked against
//! the oracle with the tolerance rules of that area's fixed cases.
//!
//! Case `i` of seed `S` is drawn from a generator seeded by `(S, i)` alone, so any one case
//! can be remade without the others. A case that disagrees is shrunk with proptest's value
//! trees (each parameter moved toward its simplest value while the disagreement stays) and
//! written as a [`Reproducer`], which `--case-from FILE` reruns.

pub mod blend;
pub mod combiners;
pub mod fog;
pub mod lights;
pub mod maps;
pub mod raster;
pub mod sampler;

use std::path::Path;
use std::time::{Duration, Instant};

use proptest::strategy::{BoxedStrategy, Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use serde::{Deserialize, Serialize};

use crate::compare::{compare_within, difference_within, outliers_within, write_artifacts};
use crate::{CaseError, CaseOutput, Result};
use lightshow::gpu::GpuContext;

/// What part of the oracle a random case exercises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Area {
    /// Texture lookups: filters, mip modes, address modes, LOD bias and clamps, border
    /// colours, formats and sizes, on random quads and coordinates.
    Sampler,
    /// Coverage (the top-left rule) and the depth test on random triangles.
    Raster,
    /// Classic fog modes and ground layers on random parameters.
    Fog,
    /// Blend equations: every factor and operation, on random colours.
    Blend,
    /// The four light types, attenuation, spot fall-off and range, Phong and Blinn-Phong,
    /// on random parameters.
    Lights,
    /// Texture combiners: a base colour and texture and up to three stages of random ops,
    /// UV sets and texels, opaque or alpha-tested.
    Combiners,
    /// Light, gloss and emission maps on a lit floor under random lights.
    Maps,
}

impl Area {
    /// Every area, in the order cases cycle through them.
    pub const ALL: [Area; 7] = [
        Area::Sampler,
        Area::Raster,
        Area::Fog,
        Area::Blend,
        Area::Lights,
        Area::Combiners,
        Area::Maps,
    ];

    /// Its name on the command line and in reproducers.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sampler => "sampler",
            Self::Raster => "raster",
            Self::Fog => "fog",
            Self::Blend => "blend",
            Self::Lights => "lights",
            Self::Combiners => "combiners",
            Self::Maps => "maps",
        }
    }

    fn strategy(self) -> BoxedStrategy<RandomCase> {
        match self {
            Self::Sampler => sampler::strategy().prop_map(RandomCase::Sampler).boxed(),
            Self::Raster => raster::strategy().prop_map(RandomCase::Raster).boxed(),
            Self::Fog => fog::strategy().prop_map(RandomCase::Fog).boxed(),
            Self::Blend => blend::strategy().prop_map(RandomCase::Blend).boxed(),
            Self::Lights => lights::strategy().prop_map(RandomCase::Lights).boxed(),
            Self::Combiners => combiners::strategy().prop_map(RandomCase::Combiners).boxed(),
            Self::Maps => maps::strategy().prop_map(RandomCase::Maps).boxed(),
        }
    }
}

impl std::str::FromStr for Area {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL.into_iter().find(|a| a.name() == s).ok_or_else(|| {
            format!(
                "`{s}` is not a random-case area; the areas are {}",
                Self::ALL.map(Area::name).join(", ")
            )
        })
    }
}

/// One random case: every parameter of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "area", rename_all = "snake_case")]
pub enum RandomCase {
    /// A texture lookup.
    Sampler(sampler::SamplerCase),
    /// Triangles.
    Raster(raster::RasterCase),
    /// Fog.
    Fog(fog::FogCase),
    /// Blending.
    Blend(blend::BlendCase),
    /// Lights.
    Lights(lights::LightsCase),
    /// Combiners.
    Combiners(combiners::CombinersCase),
    /// Light, gloss and emission maps.
    Maps(maps::MapsCase),
}

impl RandomCase {
    /// Its area.
    pub fn area(&self) -> Area {
        match self {
            Self::Sampler(_) => Area::Sampler,
            Self::Raster(_) => Area::Raster,
            Self::Fog(_) => Area::Fog,
            Self::Blend(_) => Area::Blend,
            Self::Lights(_) => Area::Lights,
            Self::Combiners(_) => Area::Combiners,
            Self::Maps(_) => Area::Maps,
        }
    }
}

/// The generator of case `index` of `seed`: ChaCha seeded by both, through SplitMix64.
fn runner_for(seed: u64, index: u64) -> TestRunner {
    let mut state = seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03);
    let mut bytes = [0u8; 32];
    for chunk in bytes.chunks_mut(8) {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        chunk.copy_from_slice(&(z ^ (z >> 31)).to_le_bytes());
    }
    let config = Config {
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

/// The area of case `index` in a run over `areas`: they take turns.
pub fn area_of(areas: &[Area], index: u64) -> Area {
    areas[(index % areas.len() as u64) as usize]
}

/// Case `index` of `seed` in `area`: [`tree`]'s drawn value.
pub fn generate(seed: u64, index: u64, area: Area) -> RandomCase {
    tree(seed, index, area).current()
}

/// The value tree of case `index` of `seed` in `area`: its drawn value, and the way to shrink it.
pub fn tree(seed: u64, index: u64, area: Area) -> Box<dyn ValueTree<Value = RandomCase>> {
    let mut runner = runner_for(seed, index);
    // The strategies have no filters, so a tree is always made.
    area.strategy()
        .new_tree(&mut runner)
        .expect("random-case strategies never reject")
}

/// The renderers every case of a run shares (made on first use).
pub struct RandomRig<'a> {
    ctx: &'a GpuContext,
    sampler: Option<sampler::SamplerRig>,
    raster: Option<raster::RasterRig>,
    fog: Option<fog::FogRig>,
    blend: Option<blend::BlendRig>,
    lights: Option<lights::LightsRig>,
    combiners: Option<combiners::CombinersRig>,
    maps: Option<maps::MapsRig>,
}

/// What one case came to.
pub struct Judged {
    /// Why it disagrees; `None`: it agrees.
    pub problem: Option<String>,
    /// Its images, when it made them.
    pub output: Option<CaseOutput>,
}

impl<'a> RandomRig<'a> {
    /// A rig on `ctx`.
    pub fn new(ctx: &'a GpuContext) -> Self {
        Self {
            ctx,
            sampler: None,
            raster: None,
            fog: None,
            blend: None,
            lights: None,
            combiners: None,
            maps: None,
        }
    }

    fn output(&mut self, case: &RandomCase) -> Result<CaseOutput> {
        let ctx = self.ctx;
        match case {
            RandomCase::Sampler(c) => {
                if self.sampler.is_none() {
                    self.sampler = Some(sampler::SamplerRig::new(ctx)?);
                }
                self.sampler.as_ref().expect("made above").run(ctx, c)
            }
            RandomCase::Raster(c) => {
                if self.raster.is_none() {
                    self.raster = Some(raster::RasterRig::new(ctx)?);
                }
                self.raster.as_ref().expect("made above").run(ctx, c)
            }
            RandomCase::Fog(c) => {
                if self.fog.is_none() {
                    self.fog = Some(fog::FogRig::new(ctx)?);
                }
                self.fog.as_mut().expect("made above").run(ctx, c)
            }
            RandomCase::Blend(c) => {
                if self.blend.is_none() {
                    self.blend = Some(blend::BlendRig::new(ctx)?);
                }
                self.blend.as_mut().expect("made above").run(ctx, c)
            }
            RandomCase::Lights(c) => {
                if self.lights.is_none() {
                    self.lights = Some(lights::LightsRig::new(ctx)?);
                }
                self.lights.as_mut().expect("made above").run(ctx, c)
            }
            RandomCase::Combiners(c) => {
                if self.combiners.is_none() {
                    self.combiners = Some(combiners::CombinersRig::new(ctx)?);
                }
                self.combiners.as_mut().expect("made above").run(ctx, c)
            }
            RandomCase::Maps(c) => {
                if self.maps.is_none() {
                    self.maps = Some(maps::MapsRig::new(ctx)?);
                }
                self.maps.as_mut().expect("made above").run(ctx, c)
            }
        }
    }

    /// Renders `case` and compares it with the oracle. Validation messages it causes, a
    /// failed check and an error are disagreements too.
    pub fn judge(&mut self, case: &RandomCase) -> Judged {
        let canary = self.ctx.canary();
        let before = canary.count();
        let result = self.output(case);
        let messages = canary.count() - before;
        let mut problems = Vec::new();
        if messages > 0 {
            let all = canary.messages();
            problems.push(format!(
                "{messages} validation message(s): {}",
                all[all.len().saturating_sub(messages)..].join("; ")
            ));
        }
        let output = match result {
            Err(CaseError::Lightshow(lightshow::Error::Unsupported { what, .. })) => {
                problems.push(format!("unsupported on this device: {what}"));
                None
            }
            Err(e) => {
                problems.push(format!("case error: {e}"));
                None
            }
            Ok(out) => {
                let (lo, hi) = out
                    .bounds
                    .as_ref()
                    .map_or((&out.expected, &out.expected), |(l, h)| (l, h));
                let certain = out.certain.as_deref();
                let comparison = compare_within(lo, hi, &out.actual, certain, out.tolerance);
                if !comparison.passed() {
                    let outliers = outliers_within(lo, hi, &out.actual, certain, out.tolerance);
                    problems.push(format!(
                        "image mismatch: {comparison}; {}",
                        crate::compare::describe_outliers(&outliers)
                    ));
                }
                problems.extend(
                    out.checks
                        .iter()
                        .filter(|c| !c.passed())
                        .map(|c| format!("check failed: {c}")),
                );
                Some(out)
            }
        };
        Judged {
            problem: (!problems.is_empty()).then(|| problems.join("; ")),
            output,
        }
    }
}

/// A disagreement, written so that `lightshow conform --case-from FILE` reruns it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reproducer {
    /// The run's seed.
    pub seed: u64,
    /// The case's index in the run.
    pub index: u64,
    /// Why the shrunk case disagrees, when it was found.
    pub problem: String,
    /// Shrinking steps that kept the disagreement.
    pub shrink_steps: u32,
    /// The smallest case found that still disagrees: what `--case-from` runs.
    pub case: RandomCase,
    /// The case as drawn.
    pub drawn: RandomCase,
}

impl Reproducer {
    /// Reads a reproducer file.
    pub fn read(path: &Path) -> crate::Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| lightshow::Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        toml::from_str(&text).map_err(|e| crate::CaseError::InputFile {
            file: format!("random-case reproducer {}", path.display()),
            problem: format!(
                "{e}; a reproducer is the TOML file `lightshow conform --random` writes under the report's `random/`"
            ),
        })
    }

    /// The TOML text of it.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("reproducers are plain data")
    }
}

/// Shrinks a disagreeing case: proptest's loop, simplifying while the disagreement stays
/// and complicating back when it goes, at most `max_steps` cases. Returns the smallest
/// disagreeing case, its problem and the steps that kept a disagreement.
pub fn shrink(
    mut tree: Box<dyn ValueTree<Value = RandomCase>>,
    problem: String,
    max_steps: u32,
    mut judge: impl FnMut(&RandomCase) -> Option<String>,
) -> (RandomCase, String, u32) {
    let mut smallest = (tree.current(), problem);
    let mut kept = 0;
    let mut tried = 0;
    if !tree.simplify() {
        return (smallest.0, smallest.1, 0);
    }
    while tried < max_steps {
        tried += 1;
        let case = tree.current();
        match judge(&case) {
            Some(problem) => {
                smallest = (case, problem);
                kept += 1;
                if !tree.simplify() {
                    break;
                }
            }
            None => {
                if !tree.complicate() {
                    break;
                }
            }
        }
    }
    (smallest.0, smallest.1, kept)
}

/// A run's settings.
#[derive(Debug, Clone)]
pub struct RandomRun {
    /// The seed every case derives from.
    pub seed: u64,
    /// How many cases.
    pub count: u64,
    /// The areas, taking turns.
    pub areas: Vec<Area>,
    /// Disagreements shrunk and written (later ones are counted only).
    pub max_reported: usize,
    /// Cases tried while shrinking one disagreement.
    pub max_shrink_steps: u32,
}

/// A finished run.
#[derive(Debug, Clone, Default)]
pub struct RandomSummary {
    /// Cases run per area.
    pub ran: std::collections::BTreeMap<Area, u64>,
    /// Disagreements per area.
    pub disagreed: std::collections::BTreeMap<Area, u64>,
    /// The disagreements shrunk and written, in the order found.
    pub reproducers: Vec<Reproducer>,
    /// Wall time of the run.
    pub duration: Duration,
}

/// Runs `run`, writing each shrunk disagreement under `dir` (`random/AREA-INDEX.toml`, and
/// its images under `images/random-AREA-INDEX/`). `progress` is told after each case.
pub fn run(
    ctx: &GpuContext,
    run: &RandomRun,
    dir: &Path,
    mut progress: impl FnMut(u64, &RandomSummary),
) -> lightshow::Result<RandomSummary> {
    let started = Instant::now();
    let mut rig = RandomRig::new(ctx);
    let mut summary = RandomSummary::default();
    for index in 0..run.count {
        let area = area_of(&run.areas, index);
        let tree = tree(run.seed, index, area);
        let drawn = tree.current();
        *summary.ran.entry(area).or_default() += 1;
        if let Some(problem) = rig.judge(&drawn).problem {
            *summary.disagreed.entry(area).or_default() += 1;
            if summary.reproducers.len() < run.max_reported {
                log::warn!(
                    "random case {index} ({}) disagrees: {problem}; shrinking",
                    area.name()
                );
                let (case, problem, shrink_steps) =
                    shrink(tree, problem, run.max_shrink_steps, |c| rig.judge(c).problem);
                let reproducer = Reproducer {
                    seed: run.seed,
                    index,
                    problem,
                    shrink_steps,
                    case,
                    drawn,
                };
                write_reproducer(&mut rig, &reproducer, dir)?;
                summary.reproducers.push(reproducer);
            }
        }
        progress(index + 1, &summary);
    }
    summary.duration = started.elapsed();
    Ok(summary)
}

/// The file name stem of a reproducer: `AREA-INDEX`.
pub fn reproducer_stem(reproducer: &Reproducer) -> String {
    format!("{}-{}", reproducer.case.area().name(), reproducer.index)
}

/// Writes `random/STEM.toml` and the shrunk case's images under `images/random-STEM/`.
fn write_reproducer(rig: &mut RandomRig<'_>, reproducer: &Reproducer, dir: &Path) -> lightshow::Result<()> {
    let stem = reproducer_stem(reproducer);
    let folder = dir.join("random");
    std::fs::create_dir_all(&folder).map_err(|source| lightshow::Error::Io {
        path: folder.clone(),
        source,
    })?;
    lightshow::output::write_bytes_atomic(
        &folder.join(format!("{stem}.toml")),
        reproducer.to_toml().as_bytes(),
    )?;
    if let Some(out) = rig.judge(&reproducer.case).output {
        write_images(&out, &dir.join("images").join(format!("random-{stem}")))?;
    }
    Ok(())
}

/// Writes expected/actual/difference PNGs of `out` into `dir`.
pub fn write_images(out: &CaseOutput, dir: &Path) -> lightshow::Result<crate::compare::Artifacts> {
    let (lo, hi) = out
        .bounds
        .as_ref()
        .map_or((&out.expected, &out.expected), |(l, h)| (l, h));
    let difference = difference_within(lo, hi, &out.actual, out.certain.as_deref(), out.tolerance);
    write_artifacts(dir, &out.expected, &out.actual, &difference)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_depends_on_its_seed_and_index_alone() {
        let a = generate(7, 12, Area::Sampler);
        assert_eq!(a, generate(7, 12, Area::Sampler));
        assert_ne!(a, generate(7, 13, Area::Sampler));
        assert_ne!(a, generate(8, 12, Area::Sampler));
    }

    #[test]
    fn reproducers_reread_what_they_wrote() {
        for (i, area) in Area::ALL.into_iter().enumerate() {
            let case = generate(3, i as u64, area);
            let reproducer = Reproducer {
                seed: 3,
                index: i as u64,
                problem: "example".into(),
                shrink_steps: 0,
                case: case.clone(),
                drawn: case,
            };
            let back: Reproducer = toml::from_str(&reproducer.to_toml()).expect("rereads");
            assert_eq!(back, reproducer, "{}", reproducer.to_toml());
        }
    }

    #[test]
    fn shrinking_finds_the_smallest_case_that_still_disagrees() {
        // A made-up disagreement: textures of 5 texels or more across, minified linearly.
        let fails = |c: &RandomCase| match c {
            RandomCase::Sampler(s) if s.width >= 5 && s.min_filter == lightshow::sampling::Filter::Linear => {
                Some(format!("width {}", s.width))
            }
            _ => None,
        };
        let (index, drawn) = (0..)
            .map(|i| (i, tree(11, i, Area::Sampler)))
            .find(|(_, t)| fails(&t.current()).is_some())
            .expect("some case fails");
        let problem = fails(&drawn.current()).expect("it fails");
        let (case, problem, steps) = shrink(drawn, problem, 1000, fails);
        let RandomCase::Sampler(s) = &case else {
            panic!("shrinking keeps the area")
        };
        assert_eq!((s.width, s.height), (5, 1), "case {index}: {case:?}");
        assert_eq!(s.min_filter, lightshow::sampling::Filter::Linear);
        assert_eq!((s.lod_bias, s.min_lod, s.texels), (0.0, 0.0, 0));
        assert_eq!(problem, "width 5");
        assert!(steps > 0);
    }

    #[test]
    fn areas_take_turns_and_parse_by_name() {
        let areas = Area::ALL.to_vec();
        assert_eq!(area_of(&areas, 8), Area::Raster);
        assert_eq!("fog".parse::<Area>(), Ok(Area::Fog));
        assert!(
            "shadows"
                .parse::<Area>()
                .unwrap_err()
                .contains("sampler, raster, fog, blend, lights, combiners, maps")
        );
    }
}
