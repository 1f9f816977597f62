//! Many images in one run: frame ranges (`--frames A..B --fps F`), turntables
//! (`--turntable N`), output names from templates (`{model}`, `{view}`, `{frame:04}`), PNG or
//! EXR, farm shards (`--shard I/N`, or a Kubernetes Indexed Job's or a Slurm array's
//! variables) and `--skip-existing`. One device and one upload serve every image; frames are
//! rendered with several in flight (`--frames-in-flight`), and PNG/EXR encoding runs on a
//! worker thread while the next frames render.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use anyhow::{Context, Result, bail};
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::output::{write_exr_atomic_with, write_jpeg_atomic, write_png_atomic};
use lightshow::render::{
    FinishedFrame, FramePlan, FramesInFlight, OffscreenTarget, PostEffect, SceneRenderer,
};
use lightshow::scene::Scene;

use super::outputs::ImageFormat;
use super::source::{Pose, Source};

/// Which share of the images this process renders: every `count`-th, from `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const ALL: Self = Self { index: 0, count: 1 };

    /// `I/N`, with I < N.
    pub fn parse(text: &str) -> Result<Self> {
        let (i, n) = text
            .split_once('/')
            .with_context(|| format!("--shard {text}: expected I/N, e.g. 0/4"))?;
        let (index, count): (usize, usize) = (
            i.trim()
                .parse()
                .with_context(|| format!("--shard {text}: {i} is not a number"))?,
            n.trim()
                .parse()
                .with_context(|| format!("--shard {text}: {n} is not a number"))?,
        );
        if count == 0 || index >= count {
            bail!("--shard {text}: I must be below N, and N at least 1");
        }
        Ok(Self { index, count })
    }

    /// The shard the scheduler gave this process: a Kubernetes Indexed Job's
    /// `JOB_COMPLETION_INDEX` (the count from `--shard-count` or `LIGHTSHOW_SHARD_COUNT`), or
    /// a Slurm array's `SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN` of
    /// `SLURM_ARRAY_TASK_COUNT`; all images when neither is set.
    pub fn from_environment(var: impl Fn(&str) -> Option<String>, count: Option<usize>) -> Result<Self> {
        let number = |name: &str| -> Result<Option<usize>> {
            var(name)
                .map(|v| {
                    v.trim()
                        .parse()
                        .with_context(|| format!("{name}={v} is not a number"))
                })
                .transpose()
        };
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = match count {
                Some(c) => c,
                None => number("LIGHTSHOW_SHARD_COUNT")?.context(
                    "JOB_COMPLETION_INDEX is set but not the job's completions: pass --shard-count N \
                     or set LIGHTSHOW_SHARD_COUNT (the Job's spec.completions)",
                )?,
            };
            return Self::parse(&format!("{index}/{count}"));
        }
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let count = number("SLURM_ARRAY_TASK_COUNT")?
                .context("SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT")?;
            if id < min {
                bail!("SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}");
            }
            return Self::parse(&format!("{}/{count}", id - min));
        }
        Ok(Self::ALL)
    }
}

/// The most frames one `--frames` range may hold (11.5 hours at 24 fps).
pub const MAX_FRAMES: u64 = 1_000_000;
/// The most views a `--views` file may list.
pub const MAX_VIEWS: usize = 100_000;
/// The largest `--views` file read (100,000 lines of three numbers fit in 4 MiB).
const MAX_VIEWS_BYTES: u64 = 4 << 20;

/// A `--views` file: one view a line, `YAW,PITCH` in degrees (framed, as `--orbit`) or
/// `YAW,PITCH,DIST` (DIST bounding radii from the centre); blank lines and `#` comments are
/// skipped.
pub fn parse_views(path: &Path) -> Result<Vec<Pose>> {
    let bytes = lightshow::files::read_regular(path, MAX_VIEWS_BYTES, "a --views file's limit")
        .with_context(|| format!("--views {}", path.display()))?;
    let text =
        String::from_utf8(bytes).with_context(|| format!("--views {}: not UTF-8 text", path.display()))?;
    let mut views = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let pose = line
            .split(',')
            .map(|v| v.trim().parse::<f32>())
            .collect::<Result<Vec<f32>, _>>()
            .ok()
            .and_then(|n| super::orbit_pose(&n).ok())
            .with_context(|| {
                format!(
                    "{}:{}: `{line}` is not YAW,PITCH or YAW,PITCH,DIST (degrees, bounding radii > 0)",
                    path.display(),
                    i + 1
                )
            })?;
        if views.len() == MAX_VIEWS {
            bail!(
                "{}:{}: more than {MAX_VIEWS} views; split the list across runs or shards",
                path.display(),
                i + 1
            );
        }
        views.push(pose);
    }
    if views.is_empty() {
        bail!("{} names no view (lines of YAW,PITCH)", path.display());
    }
    Ok(views)
}

/// `A..B`: the frames A to B, both included; `N` alone: frame N.
pub fn parse_frames(text: &str) -> Result<(i64, i64)> {
    let number = |t: &str| {
        t.trim()
            .parse::<i64>()
            .with_context(|| format!("--frames {text}: {t} is not a frame number (A..B, or N for one frame)"))
    };
    let (a, b) = match text.split_once("..") {
        Some((a, b)) => (number(a)?, number(b)?),
        None => {
            let n = number(text)?;
            (n, n)
        }
    };
    if b < a {
        bail!("--frames {text}: the last frame comes before the first");
    }
    if b.abs_diff(a) >= MAX_FRAMES {
        bail!("--frames {text}: more than {MAX_FRAMES} frames; split the range across runs or shards");
    }
    Ok((a, b))
}

/// One image to make.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub view: usize,
    pub frame: i64,
    pub time: f32,
    /// Where it looks from.
    pub pose: Pose,
    pub output: PathBuf,
}

/// What the sequence options ask for.
pub struct Plan<'a> {
    pub source: &'a Source,
    /// The views, in order (`{view}` is the index).
    pub poses: &'a [Pose],
    pub frames: Option<(i64, i64)>,
    pub fps: f32,
    pub time: f32,
    pub output: &'a str,
    pub format: ImageFormat,
    pub exr: lightshow::output::ExrOptions,
    pub shard: Shard,
    pub skip_existing: bool,
    /// A shard with no image exits 0 instead of failing.
    pub allow_empty_shard: bool,
    pub width: u32,
    pub height: u32,
    /// `None`: the device's default.
    pub anisotropy: Option<f32>,
    pub transparent: bool,
    /// Frames rendered ahead of the one being read back (at least 1).
    pub frames_in_flight: usize,
    pub post: &'a [PostEffect],
}

/// Every image of the plan, in order (views, then frames within a view), with this shard's
/// share marked by `Some`.
pub fn jobs(plan: &Plan<'_>) -> Result<Vec<Job>> {
    let model = plan.source.name.as_str();
    let views = plan.poses;
    let frames: Vec<(i64, f32)> = match plan.frames {
        Some((a, b)) => (a..=b).map(|f| (f, plan.time + f as f32 / plan.fps)).collect(),
        None => vec![(0, plan.time)],
    };
    super::outputs::check_template(plan.output)?;
    let mut out = Vec::new();
    for (view, &pose) in views.iter().enumerate() {
        for &(frame, time) in &frames {
            out.push(Job {
                view,
                frame,
                time,
                pose,
                output: PathBuf::from(super::outputs::expand(plan.output, model, view, frame)?),
            });
        }
    }
    let outputs: Vec<PathBuf> = out.iter().map(|j| j.output.clone()).collect();
    super::outputs::refuse_collisions(
        &outputs,
        |i| format!("view {}, frame {}", out[i].view, out[i].frame),
        plan.output,
    )?;
    Ok(out)
}

/// Renders this shard's images; returns how many were written and skipped.
pub fn run(
    options: &ContextOptions,
    plan: &Plan<'_>,
    mut prepare: impl FnMut(&mut Scene),
) -> Result<(usize, usize)> {
    let all = jobs(plan)?;
    let mine: Vec<&Job> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| i % plan.shard.count == plan.shard.index)
        .map(|(_, j)| j)
        .collect();
    if mine.is_empty() {
        if plan.allow_empty_shard {
            eprintln!(
                "shard {}/{}: the run has {} image(s), none of them this shard's (--allow-empty-shard)",
                plan.shard.index,
                plan.shard.count,
                all.len()
            );
            return Ok((0, 0));
        }
        bail!(
            "shard {}/{} has nothing to render: the run has {} image(s) for {} shards, so this task would \
             write nothing. Give each task its own input with --inputs LIST.txt (one model or show a line; \
             the task's index picks its lines), render more images (--frames, --turntable, --views), or pass \
             --allow-empty-shard if an idle task is intended",
            plan.shard.index,
            plan.shard.count,
            all.len(),
            plan.shard.count
        );
    }
    for job in &mine {
        super::outputs::prepare_folder(&job.output)?;
    }
    let todo: Vec<&Job> = mine
        .iter()
        .copied()
        .filter(|j| !(plan.skip_existing && j.output.exists()))
        .collect();
    let skipped = mine.len() - todo.len();
    if todo.is_empty() {
        eprintln!("nothing to render: {skipped} image(s) of this shard exist already");
        return Ok((0, skipped));
    }
    let ctx = GpuContext::new(options)?;
    ctx.check_image_size(plan.width, plan.height)?;
    let aspect = plan.width as f32 / plan.height as f32;
    // One framing for the whole sequence (every shard's frames, not just this one's): the
    // model as posed at any of its times fits, and the camera stays still.
    let mut times: Vec<f32> = all.iter().map(|j| j.time).collect();
    times.sort_by(f32::total_cmp);
    times.dedup();
    let framing = plan.source.show.posed_bounds(&times);
    let mut scene_for = |job: &Job| -> Scene {
        let mut scene = plan.source.scene(job.pose, job.time, aspect, framing);
        prepare(&mut scene);
        scene
    };
    // The sequence's first image, whichever this process renders first: a captured
    // environment is captured from the scene at that image's time, so that every frame is
    // the same however the run is split or resumed.
    let first = scene_for(&all[0]);
    let anisotropy = super::anisotropy_for(&ctx, plan.anisotropy);
    let mut renderer = SceneRenderer::with_anisotropy(&ctx, &first, anisotropy)?;
    if renderer.scene_gpu().environment().capture_point().is_some() {
        let target = OffscreenTarget::new(&ctx, plan.width, plan.height)?;
        let capture = FramePlan::camera().with_post(plan.post).at_time(all[0].time);
        let mut slot = renderer.new_slot(&ctx, target)?;
        renderer
            .render(&ctx, &first, &capture, &mut slot)
            .context("capturing the environment at the sequence's first image")?;
    }
    let exr = plan.format == ImageFormat::Exr;
    let mut ring = FramesInFlight::new(
        &ctx,
        &renderer,
        plan.frames_in_flight,
        plan.width,
        plan.height,
        exr,
    )?;

    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(todo.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let piped = bar.is_hidden();
    // Encoding and writing on a worker, behind the frames in flight.
    let (send, receive) = mpsc::sync_channel::<(PathBuf, Encoded)>(plan.frames_in_flight.max(1));
    let progress = bar.clone();
    let exr_options = plan.exr;
    let writer = std::thread::spawn(move || -> Result<()> {
        for (path, image) in receive {
            match image {
                Encoded::Png(i) => write_png_atomic(&path, &i),
                Encoded::Jpeg(i) => write_jpeg_atomic(&path, &i, super::JPEG_QUALITY),
                Encoded::Exr(i) => write_exr_atomic_with(&path, &i, exr_options),
            }
            .with_context(|| format!("frame {} failed", path.display()))?;
            if piped {
                println!("wrote {}", path.display());
            }
            progress.inc(1);
        }
        Ok(())
    });
    let (width, height, format) = (plan.width, plan.height, plan.format);
    let hand_on = |frame: FinishedFrame| -> bool {
        let job = todo[frame.tag as usize];
        let encoded = match (frame.hdr, format) {
            (Some(hdr), ImageFormat::Exr) => {
                Encoded::Exr(image::Rgba32FImage::from_fn(width, height, |x, y| {
                    image::Rgba(hdr[(y * width + x) as usize])
                }))
            }
            (_, ImageFormat::Jpeg) => Encoded::Jpeg(frame.image),
            _ => Encoded::Png(frame.image),
        };
        // A closed channel: the writer failed, and its error is reported below.
        send.send((job.output.clone(), encoded)).is_ok()
    };
    let mut writing = true;
    for (k, job) in todo.iter().enumerate() {
        let scene = scene_for(job);
        let plan_frame = FramePlan::camera()
            .with_post(plan.post)
            .at_time(job.time)
            .with_transparency(plan.transparent);
        let earlier = ring
            .submit(&ctx, &mut renderer, &scene, &plan_frame, k as u64)
            .with_context(|| format!("rendering {} failed", job.output.display()))?;
        if let Some(frame) = earlier
            && !hand_on(frame)
        {
            writing = false;
            break;
        }
    }
    let rest = ring.finish().context("finishing the frames in flight")?;
    if writing {
        for frame in rest {
            if !hand_on(frame) {
                break;
            }
        }
    }
    drop(send);
    writer.join().expect("the writer thread does not panic")?;
    bar.finish_and_clear();
    let canary = ctx.canary();
    drop(ring);
    drop(renderer);
    drop(ctx);
    if canary.count() > 0 {
        bail!(
            "validation reported {} message(s) during the sequence",
            canary.count()
        );
    }
    Ok((todo.len(), skipped))
}

enum Encoded {
    Png(image::RgbaImage),
    Jpeg(image::RgbaImage),
    Exr(image::Rgba32FImage),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_come_from_flags_or_the_scheduler() {
        assert_eq!(Shard::parse("1/4").unwrap(), Shard { index: 1, count: 4 });
        assert!(Shard::parse("4/4").is_err() && Shard::parse("x").is_err());
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
        };
        assert_eq!(Shard::from_environment(env(&[]), None).unwrap(), Shard::ALL);
        assert_eq!(
            Shard::from_environment(env(&[("JOB_COMPLETION_INDEX", "2")]), Some(3)).unwrap(),
            Shard { index: 2, count: 3 }
        );
        assert!(Shard::from_environment(env(&[("JOB_COMPLETION_INDEX", "2")]), None).is_err());
        assert_eq!(
            Shard::from_environment(
                env(&[
                    ("SLURM_ARRAY_TASK_ID", "5"),
                    ("SLURM_ARRAY_TASK_MIN", "4"),
                    ("SLURM_ARRAY_TASK_COUNT", "3")
                ]),
                None
            )
            .unwrap(),
            Shard { index: 1, count: 3 }
        );
    }

    #[test]
    fn frames_are_inclusive_ranges() {
        assert_eq!(parse_frames("0..47").unwrap(), (0, 47));
        assert_eq!(parse_frames("5").unwrap(), (5, 5), "N alone is one frame");
        assert!(parse_frames("5..2").is_err() && parse_frames("x").is_err() && parse_frames("1..").is_err());
    }
}
