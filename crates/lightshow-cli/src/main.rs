//! The `lightshow` command-line tool.

mod conform;
mod inputs;
mod isolate;
mod outputs;
mod peer_flags;
mod random;
mod sequence;
mod signals;
mod source;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use lightshow::gpu::{ContextOptions, GpuContext, Validation, list_devices};
use lightshow::graph::{DeviceFormats, GraphCache};
use lightshow::output::write_png_atomic;
use lightshow::render::{FramePlan, OffscreenTarget, PostEffect, SceneRenderer};
use lightshow::scene::{Fog, Scene, Tonemap};
use lightshow::showcase::default_scene;
use lightshow_show::ShowView;
use source::{Pose, Source};

#[derive(Parser)]
#[command(
    name = "lightshow",
    version,
    about = "An explicit-Vulkan renderer of classic lighting and texturing techniques"
)]
struct Cli {
    /// Vulkan device: an index from `lightshow info` or part of its name (overrides
    /// LIGHTSHOW_DEVICE).
    #[arg(long, global = true)]
    device: Option<String>,
    /// Load the Khronos validation layer with synchronization validation (default in debug
    /// builds when installed).
    #[arg(long, global = true, conflicts_with = "no_validate")]
    validate: bool,
    /// Never load the validation layer.
    #[arg(long, global = true)]
    no_validate: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// A glTF 2.0 file (`.gltf` or `.glb`) or a show file (`.toml`, see docs/show-file.md)
    /// to render instead of the built-in showcase.
    model: Option<PathBuf>,
    /// Render the inputs listed in FILE (one model or show a line, relative to the list),
    /// each with all its images; a farm task's index (`--shard`, or the scheduler's
    /// variables) picks its lines: line i goes to shard i mod N. Put `{model}` in `-o`.
    #[arg(long, value_name = "FILE", conflicts_with = "model")]
    inputs: Option<PathBuf>,
    /// Which of the model's animations poses it at `--time` (an index; the first by default,
    /// when it has any).
    #[arg(long, visible_alias = "animation-index")]
    animation: Option<usize>,
    /// Look at the scene from YAW,PITCH degrees (yaw about +Y from the front, +Z; pitch
    /// above), framed on its bounds, or YAW,PITCH,DIST at DIST bounding radii from their
    /// centre (the Khronos render-fidelity convention), instead of from the file's camera.
    /// A model without a camera is framed from 0,0.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    orbit: Option<Vec<f32>>,
    /// Look through a camera by name or index: the model's cameras (in node order), then
    /// the show file's.
    #[arg(long, conflicts_with_all = ["orbit", "turntable", "look_at", "views"])]
    camera: Option<String>,
    /// Keep alpha: the background is transparent (PNG: straight alpha; EXR: premultiplied,
    /// as OpenEXR defines it).
    #[arg(long)]
    transparent: bool,
    /// Output PNG path (written atomically).
    #[arg(short, long)]
    output: PathBuf,
    /// Width in pixels (default: the show's, or 1280).
    #[arg(long)]
    width: Option<u32>,
    /// Height in pixels (default: the show's, or 720).
    #[arg(long)]
    height: Option<u32>,
    /// Print where the time went (device creation, upload, draws, readback, encode).
    #[arg(long)]
    timings: bool,
    /// Maximum anisotropic filtering (1 for none); clamped to what the device offers.
    /// Default: the show's, else 16, or 1 on a driver whose anisotropic filtering is known to
    /// be worse than trilinear (lavapipe; `lightshow info` says which).
    #[arg(long)]
    anisotropy: Option<f32>,
    /// Add the grayscale post pass (the chapter's intensity, 0.299 R + 0.587 G + 0.114 B).
    #[arg(long)]
    grayscale: bool,
    /// The frame's time in seconds: where a model's animation is, or the showcase's drifting
    /// fog blob (default: the show's, or 0).
    #[arg(long, allow_hyphen_values = true, visible_alias = "animation-time")]
    time: Option<f32>,
    /// Render without the showcase's fog.
    #[arg(long)]
    no_fog: bool,
    /// The display transform after the linear HDR shading: `neutral` (Khronos PBR Neutral,
    /// the default for glTF models), `aces`, or `none` (clamp). Default: the scene's own.
    #[arg(long, value_enum)]
    tonemap: Option<TonemapArg>,
    /// Render the frames A to B (both included) at `--fps`, each at `--time` + frame/fps;
    /// name the outputs with `{frame:04}` in `-o`.
    #[arg(long)]
    frames: Option<String>,
    /// How many frames of a sequence render ahead of the one being read back and encoded
    /// (each holds its own transients, descriptor sets and target).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=8))]
    frames_in_flight: u32,
    /// Frames per second for `--frames`.
    #[arg(long, default_value_t = 24.0)]
    fps: f32,
    /// Render N views of a model around its up axis (from the `--orbit` yaw and pitch, or 0°
    /// and 15°); name the outputs with `{view}` in `-o`.
    #[arg(long)]
    turntable: Option<usize>,
    /// Output format, which must agree with `-o`'s extension (the extension decides:
    /// `.png`, `.jpg`/`.jpeg`, or `.exr` for linear HDR before tone mapping); for `-o -`,
    /// what goes to stdout (PNG by default).
    #[arg(long, value_enum)]
    format: Option<outputs::ImageFormat>,
    /// Render only every N-th image from the I-th (0-based), `I/N`, for a farm; without it
    /// a Kubernetes Indexed Job's or a Slurm array's variables choose the shard.
    #[arg(long)]
    shard: Option<String>,
    /// The number of shards when a Kubernetes Indexed Job gives only the index (its
    /// `spec.completions`; or set LIGHTSHOW_SHARD_COUNT).
    #[arg(long)]
    shard_count: Option<usize>,
    /// Leave images that exist already (a rerun of a killed job finishes the rest).
    #[arg(long)]
    skip_existing: bool,
    /// EXR channels: `half` (16-bit floats, the renderer's own HDR precision) or `float`
    /// (32-bit).
    #[arg(long, value_enum, default_value = "half")]
    exr_precision: ExrPrecisionArg,
    /// EXR compression, all lossless: `zip` (deflate, 16 scanlines a block), `piz`
    /// (wavelet) or `none`.
    #[arg(long, value_enum, default_value = "zip")]
    exr_compression: ExrCompressionArg,
    /// Exit 0 when this shard of the run has no image to render (an array task with nothing
    /// to do); without it, that is an error, so that a task never silently writes nothing.
    #[arg(long)]
    allow_empty_shard: bool,
    /// Place the camera: EYE,TARGET[,UP] as 6 or 9 numbers (world space), instead of the
    /// file's camera or the framing.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, conflicts_with_all = ["orbit", "turntable"])]
    look_at: Option<Vec<f32>>,
    /// The vertical field of view in degrees (a perspective camera).
    #[arg(long)]
    fov: Option<f32>,
    /// Render every view listed in FILE (lines of YAW,PITCH in degrees, framed, or
    /// YAW,PITCH,DIST in bounding radii) with one device and one upload; name the outputs
    /// with `{view}` in `-o`.
    #[arg(long, conflicts_with_all = ["orbit", "turntable", "look_at"])]
    views: Option<PathBuf>,
    #[command(flatten)]
    load: LoadArgs,
    #[command(flatten)]
    peer: peer_flags::PeerArgs,
}

/// How the input and the files it names are read (docs/security.md).
#[derive(clap::Args)]
struct LoadArgs {
    /// Let the input's references also read files under DIR (repeatable; the variable takes
    /// a `:`-separated list). By default a glTF or show file reads only under its own folder.
    #[arg(
        long = "allow-path",
        value_name = "DIR",
        env = "LIGHTSHOW_ALLOW_PATH",
        value_delimiter = ':'
    )]
    allow_path: Vec<PathBuf>,
    /// The memory one load may take for file bytes, decoded texels, vertices and nodes, as
    /// bytes or with a K, M, G or T suffix (powers of 1024). Default: a quarter of the machine's.
    #[arg(long, value_name = "BYTES", value_parser = parse_bytes)]
    max_memory: Option<u64>,
    /// Decode truncated or corrupt images as far as they go, with a warning, instead of
    /// refusing the file.
    #[arg(long)]
    lenient_images: bool,
    /// Which of a glTF file's scenes to show, by index or name (default: the file's
    /// default scene).
    #[arg(long, value_name = "N|NAME")]
    scene: Option<String>,
    /// Show a glTF file's KHR_materials_variants variant by name (default: the primitives'
    /// own materials).
    #[arg(long, value_name = "NAME")]
    variant: Option<String>,
}

impl LoadArgs {
    fn options(&self) -> lightshow::files::LoadOptions {
        let mut options = lightshow::files::LoadOptions::default().with_lenient_images(self.lenient_images);
        for dir in self.allow_path.iter().filter(|d| !d.as_os_str().is_empty()) {
            options = options.allow_path(dir);
        }
        if let Some(bytes) = self.max_memory {
            options = options.with_max_memory(bytes);
        }
        if let Some(scene) = &self.scene {
            options = options.with_scene(lightshow::files::SceneChoice::parse(scene));
        }
        if let Some(variant) = &self.variant {
            options = options.with_variant(variant);
        }
        options
    }
}

/// `512M`, `2G`, `1048576`: bytes, with an optional binary suffix.
fn parse_bytes(text: &str) -> std::result::Result<u64, String> {
    let text = text.trim();
    let (number, shift) = match text.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let shift = match c.to_ascii_uppercase() {
                'K' => 10,
                'M' => 20,
                'G' => 30,
                'T' => 40,
                _ => return Err(format!("`{text}`: the suffix must be K, M, G or T")),
            };
            (&text[..i], shift)
        }
        _ => (text, 0),
    };
    let value: u64 = number
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number of bytes (with an optional K, M, G or T)"))?;
    value
        .checked_mul(1 << shift)
        .filter(|&b| b > 0)
        .ok_or_else(|| format!("`{text}` must be above 0 and below 16 EiB"))
}

/// Whether a camera at `eye` looking at `target` with `up` is a view: the eye apart from the
/// target, and up not along the line of sight.
pub(crate) fn is_view(eye: glam::Vec3, target: glam::Vec3, up: glam::Vec3) -> bool {
    (target - eye).length() >= 1e-6 && up.cross(target - eye).length() >= 1e-6
}

/// Places `camera` at `eye` looking at `target` with `up` (`--look-at`, `--camera-position`).
pub(crate) fn place_camera(
    camera: &mut lightshow::scene::Camera,
    eye: glam::Vec3,
    target: glam::Vec3,
    up: glam::Vec3,
) {
    camera.eye = eye;
    camera.target = target;
    camera.up = up;
    // Keep what is around the target inside the far plane from the new eye.
    camera.far = camera.far.max(4.0 * (eye - target).length());
}

/// The camera flags that replace or adjust whatever camera the scene has.
#[derive(Clone, Copy)]
struct CameraOverride {
    look_at: Option<(glam::Vec3, glam::Vec3, glam::Vec3)>,
    fov_degrees: Option<f32>,
}

impl CameraOverride {
    fn from_args(args: &RenderArgs) -> Result<Self> {
        let look_at = match args.look_at.as_deref() {
            None => None,
            Some(v) if (v.len() == 6 || v.len() == 9) && v.iter().all(|x| x.is_finite()) => {
                let eye = glam::Vec3::new(v[0], v[1], v[2]);
                let target = glam::Vec3::new(v[3], v[4], v[5]);
                let up = if v.len() == 9 {
                    glam::Vec3::new(v[6], v[7], v[8])
                } else {
                    args.peer.up.unwrap_or_default().up()
                };
                if !is_view(eye, target, up) {
                    bail!(
                        "--look-at: the eye must differ from the target, and up must not be along the view"
                    );
                }
                Some((eye, target, up))
            }
            Some(_) => bail!("--look-at takes EYE,TARGET or EYE,TARGET,UP: 6 or 9 finite numbers"),
        };
        if let Some(f) = args.fov
            && !(f.is_finite() && f > 0.0 && f < 180.0)
        {
            bail!("--fov must be between 0 and 180 degrees, got {f}");
        }
        Ok(Self {
            look_at,
            fov_degrees: args.fov,
        })
    }

    fn apply(&self, scene: &mut lightshow::scene::Scene) {
        if let Some((eye, target, up)) = self.look_at {
            place_camera(&mut scene.camera, eye, target, up);
        }
        if let Some(f) = self.fov_degrees {
            scene.camera.fov_y = f.to_radians();
            scene.camera.orthographic = None;
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ExrPrecisionArg {
    Half,
    Float,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ExrCompressionArg {
    Zip,
    Piz,
    None,
}

impl RenderArgs {
    fn exr_options(&self) -> lightshow::output::ExrOptions {
        use lightshow::output::{ExrCompression, ExrOptions, ExrPrecision};
        ExrOptions {
            precision: match self.exr_precision {
                ExrPrecisionArg::Half => ExrPrecision::Half,
                ExrPrecisionArg::Float => ExrPrecision::Float,
            },
            compression: match self.exr_compression {
                ExrCompressionArg::Zip => ExrCompression::Zip,
                ExrCompressionArg::Piz => ExrCompression::Piz,
                ExrCompressionArg::None => ExrCompression::None,
            },
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum TonemapArg {
    None,
    Neutral,
    Aces,
}

#[derive(clap::Args)]
struct NormalmapArgs {
    /// Height map (PNG, JPEG or HDR).
    input: PathBuf,
    /// Output normal map PNG (written atomically).
    #[arg(short, long)]
    output: PathBuf,
    /// Bump strength S.
    #[arg(long, default_value_t = 1.0)]
    strength: f32,
    /// The map tiles: differences wrap around the edges (the default).
    #[arg(long, conflicts_with = "clamp")]
    wrap: bool,
    /// Edge texels repeat past the edges.
    #[arg(long)]
    clamp: bool,
    /// Flip the green channel (DirectX-style y down).
    #[arg(long)]
    invert_y: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run the conformance cases on a device and write a report (HTML, JSON, JUnit, CSV).
    Conform(Box<conform::ConformArgs>),
    /// Render the built-in scene, or a glTF model, to a PNG, offscreen.
    Render(Box<RenderArgs>),
    /// Build a normal map from a height map (its intensity is the height): central
    /// differences h(x+1) - h(x-1), n = (-dh/dx*S, -dh/dy*S, 1) normalised, packed as n/2 + 1/2.
    Normalmap(NormalmapArgs),
    /// Print the built-in scene's frame graph (passes, resource versions, barriers, culled
    /// passes) as Graphviz dot: `lightshow graph --dot | dot -Tpng -o graph.png`.
    Graph {
        /// Graphviz dot output (the only format so far).
        #[arg(long)]
        dot: bool,
        /// Add post effects after the opaque pass (grayscale, invert): compute passes that
        /// rewrite the HDR image in place.
        #[arg(long, value_delimiter = ',')]
        post: Vec<PostArg>,
    },
    /// List the Vulkan devices with their drivers, API versions, and the optional features
    /// and limits lightshow uses.
    Info,
}

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    signals::remove_temporaries_on_exit();
    if let Err(error) = run(cli) {
        eprintln!("error: {}", error_text(&error));
        std::process::exit(1);
    }
}

/// The error and its causes, each said once: a cause whose text its parent already quotes
/// (a typed error that prints its source) is left out.
fn error_text(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain() {
        let line = cause.to_string();
        if text.contains(&line) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&line);
    }
    text
}

fn run(cli: Cli) -> Result<()> {
    let mut options = ContextOptions::default();
    if cli.device.is_some() {
        options.device = cli.device.clone();
    }
    if cli.validate {
        options.validation = Validation::Required;
    } else if cli.no_validate {
        options.validation = Validation::Off;
    }
    match cli.command {
        Command::Render(args) => render(&options, &args),
        Command::Normalmap(args) => normalmap(&args),
        Command::Info => info(),
        Command::Conform(args) => conform::conform(&options, cli.no_validate, &args),
        Command::Graph { dot, post } => graph(&options, dot, &post),
    }
}

/// The render settings once the source's own (a show's `[output]`) and the flags are
/// combined: flags win.
struct Settings {
    width: u32,
    height: u32,
    time: f32,
    /// `None`: the device's default (see `lightshow::render::default_anisotropy`).
    anisotropy: Option<f32>,
    tonemap: Option<Tonemap>,
    transparent: bool,
    poses: Vec<Pose>,
    /// What the F3D-style flags set.
    peer: peer_flags::PeerSettings,
}

impl Settings {
    fn resolve(args: &RenderArgs, source: &Source) -> Result<Self> {
        let show = &source.show.output;
        let resolution = args.peer.size()?;
        let width = resolution
            .map(|r| r.0)
            .or(args.width)
            .or(show.width)
            .unwrap_or(1280);
        let height = resolution
            .map(|r| r.1)
            .or(args.height)
            .or(show.height)
            .unwrap_or(720);
        if width == 0 || height == 0 {
            bail!("invalid size {width}x{height}: width and height must be at least 1");
        }
        let time = args.time.or(show.time).unwrap_or(0.0);
        if !time.is_finite() {
            bail!("--time must be a finite number of seconds, got {time}");
        }
        let anisotropy = args.anisotropy.or(show.anisotropy);
        if let Some(a) = anisotropy
            && (a.is_nan() || a < 1.0)
        {
            bail!("--anisotropy must be at least 1, got {a}");
        }
        Ok(Self {
            width,
            height,
            time,
            anisotropy,
            tonemap: args.tonemap.map(tonemap_of).or(show.tonemap),
            transparent: args.transparent || show.transparent.unwrap_or(false),
            poses: poses(args, source)?,
            peer: args.peer.resolve(&args.load.options())?,
        })
    }

    /// Applies the flags that adjust every scene: fog off, tone mapping, camera overrides,
    /// a transparent background.
    fn prepare(&self, args: &RenderArgs, camera: &CameraOverride, source: &Source, scene: &mut Scene) {
        camera.apply(scene);
        self.peer.apply(scene);
        if camera.look_at.is_some() || self.peer.places_camera() {
            source.show.aim_headlight(scene);
        }
        if args.no_fog {
            scene.fog = Fog::none();
        }
        if let Some(t) = self.tonemap {
            scene.tonemap = t;
        }
        if self.transparent {
            scene.background = [0.0; 4];
            if let Some(environment) = &mut scene.environment {
                environment.background = false;
            }
        }
    }
}

/// `--orbit YAW,PITCH` (framed) or `YAW,PITCH,DIST` (bounding radii).
fn orbit_pose(values: &[f32]) -> Result<Pose> {
    if !values.iter().all(|v| v.is_finite()) {
        bail!("--orbit takes finite numbers: YAW,PITCH or YAW,PITCH,DIST");
    }
    match *values {
        [yaw, pitch] => Ok(Pose::Framed { yaw, pitch }),
        [yaw, pitch, distance] if distance > 0.0 => Ok(Pose::View(ShowView::Orbit { yaw, pitch, distance })),
        _ => bail!("--orbit takes YAW,PITCH in degrees, or YAW,PITCH,DIST with DIST > 0 bounding radii"),
    }
}

/// The images' viewpoints, from the flags or else the source.
fn poses(args: &RenderArgs, source: &Source) -> Result<Vec<Pose>> {
    let orbit = args.orbit.as_deref().map(orbit_pose).transpose()?;
    if let Some(file) = &args.views {
        return sequence::parse_views(file);
    }
    if let Some(n) = args.turntable {
        if n == 0 {
            bail!("--turntable needs at least 1 view");
        }
        let turn = |k: usize| 360.0 * k as f32 / n as f32;
        return Ok((0..n)
            .map(|k| match orbit {
                Some(Pose::View(ShowView::Orbit { yaw, pitch, distance })) => Pose::View(ShowView::Orbit {
                    yaw: yaw + turn(k),
                    pitch,
                    distance,
                }),
                Some(Pose::Framed { yaw, pitch }) => Pose::Framed {
                    yaw: yaw + turn(k),
                    pitch,
                },
                _ => Pose::Framed {
                    yaw: turn(k),
                    pitch: 15.0,
                },
            })
            .collect());
    }
    if let Some(pose) = orbit {
        return Ok(vec![pose]);
    }
    if let Some(name) = &args.camera {
        let view = source
            .show
            .find_camera(name)
            .map_err(|e| anyhow::anyhow!("--camera {name}: {e}"))?;
        return Ok(vec![Pose::View(view)]);
    }
    Ok(source.default_poses())
}

/// Whether the options ask for more than one plain PNG.
fn is_sequence(args: &RenderArgs, settings: &Settings) -> bool {
    settings.poses.len() > 1 || args_ask_for_sequence(args)
}

/// Whether the arguments alone make a render a sequence (the source's poses may too).
fn args_ask_for_sequence(args: &RenderArgs) -> bool {
    let output = args.output.to_string_lossy();
    args.frames.is_some()
        || args.format == Some(outputs::ImageFormat::Exr)
        || output.to_ascii_lowercase().ends_with(".exr")
        || args.shard.is_some()
        || args.shard_count.is_some()
        || args.skip_existing
        || output.contains('{')
        || std::env::var_os("JOB_COMPLETION_INDEX").is_some()
        || std::env::var_os("SLURM_ARRAY_TASK_ID").is_some()
}

/// The shard this process renders: `--shard`, else the scheduler's variables, else all.
fn shard_of(args: &RenderArgs) -> Result<sequence::Shard> {
    match &args.shard {
        Some(text) => sequence::Shard::parse(text),
        None => sequence::Shard::from_environment(|k| std::env::var(k).ok(), args.shard_count),
    }
}

/// `--inputs LIST`: this shard's lines, each rendered whole.
fn render_inputs(options: &ContextOptions, args: &RenderArgs, list: &Path) -> Result<()> {
    let inputs = inputs::read_list(list)?;
    let shard = shard_of(args)?;
    let output = args.output.to_string_lossy();
    outputs::check_template(&output)?;
    if inputs.len() > 1 && !output.contains("{model}") {
        bail!(
            "-o {output}: --inputs names {} inputs, whose images would take one name: put {{model}} in it",
            inputs.len()
        );
    }
    let mine = inputs::picked(&inputs, shard);
    if mine.is_empty() {
        if args.allow_empty_shard {
            eprintln!(
                "shard {}/{}: none of the {} input(s) is this shard's (--allow-empty-shard)",
                shard.index,
                shard.count,
                inputs.len()
            );
            return Ok(());
        }
        bail!(
            "shard {}/{} has no input: --inputs {} names {} input(s) for {} shards; list one input per task \
             (or more), or pass --allow-empty-shard if an idle task is intended",
            shard.index,
            shard.count,
            list.display(),
            inputs.len(),
            shard.count
        );
    }
    for path in mine {
        let mut source = Source::load(Some(path), args.animation, &args.load.options())
            .with_context(|| format!("--inputs {}: {}", list.display(), path.display()))?;
        source.show.up = args.peer.up.unwrap_or_default();
        let settings = Settings::resolve(args, &source)?;
        render_sequence(options, args, &source, &settings, sequence::Shard::ALL)?;
    }
    Ok(())
}

fn render_sequence(
    options: &ContextOptions,
    args: &RenderArgs,
    source: &Source,
    settings: &Settings,
    shard: sequence::Shard,
) -> Result<()> {
    if args.timings {
        bail!("--timings measures single images; leave it out of sequences");
    }
    if !(args.fps.is_finite() && args.fps > 0.0) {
        bail!("--fps must be positive, got {}", args.fps);
    }
    let output = args.output.to_string_lossy().into_owned();
    if output == "-" {
        bail!("-o - writes one PNG to stdout; sequences and EXR need file names");
    }
    let format = outputs::format_of(&output, args.format)?;
    if format == outputs::ImageFormat::Jpeg && settings.transparent {
        bail!("-o {output}: JPEG has no alpha, so --transparent cannot be kept; write .png or .exr");
    }
    let post: &[PostEffect] = if args.grayscale {
        &[PostEffect::Grayscale]
    } else {
        &[]
    };
    let plan = sequence::Plan {
        source,
        poses: &settings.poses,
        frames: args.frames.as_deref().map(sequence::parse_frames).transpose()?,
        fps: args.fps,
        time: settings.time,
        output: &output,
        format,
        exr: args.exr_options(),
        shard,
        skip_existing: args.skip_existing,
        allow_empty_shard: args.allow_empty_shard,
        width: settings.width,
        height: settings.height,
        anisotropy: settings.anisotropy,
        transparent: settings.transparent,
        frames_in_flight: args.frames_in_flight as usize,
        post,
    };
    let camera = CameraOverride::from_args(args)?;
    let (written, skipped) = sequence::run(options, &plan, |scene| {
        settings.prepare(args, &camera, source, scene)
    })?;
    eprintln!(
        "shard {}/{}: wrote {written} image(s){}",
        shard.index,
        shard.count,
        if skipped > 0 {
            format!(", {skipped} existed already")
        } else {
            String::new()
        }
    );
    Ok(())
}

/// The anisotropy asked for, or the device's default.
pub(crate) fn anisotropy_for(ctx: &GpuContext, asked: Option<f32>) -> f32 {
    asked.unwrap_or_else(|| {
        let (default, defect) = lightshow::render::default_anisotropy(ctx.device_info());
        if let Some(id) = defect {
            log::info!("anisotropy 1 by default on this driver (known defect {id})");
        }
        default
    })
}

fn tonemap_of(t: TonemapArg) -> Tonemap {
    match t {
        TonemapArg::None => Tonemap::None,
        TonemapArg::Neutral => Tonemap::KhronosNeutral,
        TonemapArg::Aces => Tonemap::Aces,
    }
}

fn render(options: &ContextOptions, args: &RenderArgs) -> Result<()> {
    if let Some(list) = &args.inputs {
        return render_inputs(options, args, list);
    }
    let process_start = Instant::now();
    let mut phases: Vec<(&str, Duration)> = Vec::new();
    let mut phase = |name, started: Instant| phases.push((name, started.elapsed()));
    let camera = CameraOverride::from_args(args)?;
    let started = Instant::now();
    // A single image: the device is made on another thread while the scene loads (a core is
    // idle for part of a model's image decoding, and device creation is serial work): on
    // lavapipe NormalTangentTest's whole process went from 0.50-0.55 to 0.44-0.54 s.
    let (source, device) = std::thread::scope(|s| {
        let device = (!args_ask_for_sequence(args)).then(|| s.spawn(|| GpuContext::new(options)));
        let source = Source::load(args.model.as_deref(), args.animation, &args.load.options());
        let device = device.map(|d| d.join().expect("device creation does not panic"));
        (source, device)
    });
    let mut source = source?;
    source.show.up = args.peer.up.unwrap_or_default();
    let settings = Settings::resolve(args, &source)?;
    phase("scene load (device made meanwhile)", started);
    if is_sequence(args, &settings) {
        // Several poses make a sequence, which makes its devices itself.
        drop(device);
        return render_sequence(options, args, &source, &settings, shard_of(args)?);
    }
    let Settings {
        width, height, time, ..
    } = settings;
    let output = args.output.as_path();
    let to_stdout = output == Path::new("-");
    let format = outputs::format_of(&output.to_string_lossy(), args.format)?;
    if format == outputs::ImageFormat::Jpeg && settings.transparent {
        bail!(
            "-o {}: JPEG has no alpha, so --transparent cannot be kept; write .png or .exr",
            output.display()
        );
    }
    if !to_stdout {
        outputs::prepare_folder(output)?;
    }

    let started = Instant::now();
    let ctx = match device {
        Some(device) => device?,
        None => GpuContext::new(options)?,
    };
    phase("device creation (after the load)", started);
    ctx.check_image_size(width, height)?;

    // Framed as posed at this time, not at rest.
    let framing = source.show.posed_bounds(&[time]);
    let mut scene = source.scene(settings.poses[0], time, width as f32 / height as f32, framing);
    settings.prepare(args, &camera, &source, &mut scene);
    let started = Instant::now();
    let target = OffscreenTarget::new(&ctx, width, height)?;
    let anisotropy = anisotropy_for(&ctx, settings.anisotropy);
    let mut renderer = SceneRenderer::with_anisotropy(&ctx, &scene, anisotropy)?;
    phase("upload + pipelines", started);

    let post: &[PostEffect] = if args.grayscale {
        &[PostEffect::Grayscale]
    } else {
        &[]
    };
    let plan = FramePlan::camera()
        .with_post(post)
        .at_time(time)
        .with_transparency(settings.transparent);
    // Untimed: GPU timestamps cost (on lavapipe each drains the rasterizer), so the frames
    // whose wall time is printed have none; one more frame, timed, gives the per-pass lines.
    let mut slot = renderer.new_slot(&ctx, target)?;
    let (image, first) = renderer.render(&ctx, &scene, &plan, &mut slot)?;
    phases.push(("first frame (CPU wall)", first.cpu));
    let mut gpu_lines = Vec::new();
    if args.timings {
        let (_, steady) = renderer.render(&ctx, &scene, &plan, &mut slot)?;
        phases.push(("steady frame (CPU wall)", steady.cpu));
        slot = slot.with_cache(GraphCache::default().with_timing(true));
        let (_, report) = renderer.render(&ctx, &scene, &plan, &mut slot)?;
        for pass in &report.passes {
            if let Some(gpu) = pass.gpu {
                gpu_lines.push(format!(
                    "timed frame, pass {:<14} {:>9.1} ms",
                    pass.name,
                    gpu.as_secs_f64() * 1e3
                ));
            }
        }
    }

    let started = Instant::now();
    if to_stdout {
        // `-o -`: the image on stdout, for pipes (nothing else is printed there).
        let mut bytes = Vec::new();
        let mut cursor = std::io::Cursor::new(&mut bytes);
        match format {
            outputs::ImageFormat::Jpeg => {
                image::codecs::jpeg::JpegEncoder::new_with_quality(&mut cursor, JPEG_QUALITY)
                    .encode_image(&image::DynamicImage::ImageRgba8(image.clone()).into_rgb8())?
            }
            _ => image.write_to(&mut cursor, image::ImageFormat::Png)?,
        }
        std::io::Write::write_all(&mut std::io::stdout().lock(), &bytes)
            .context("writing the image to stdout")?;
    } else if format == outputs::ImageFormat::Jpeg {
        lightshow::output::write_jpeg_atomic(output, &image, JPEG_QUALITY)?;
    } else {
        write_png_atomic(output, &image)?;
    }
    phases.push(("encode + write", started.elapsed()));
    let canary = ctx.canary();
    let validated = ctx.validation_enabled();
    let device = ctx.device_info().name.clone();
    drop(renderer);
    drop(slot);
    drop(ctx);
    if canary.count() > 0 {
        bail!(
            "rendered {}, but validation reported {} message(s)",
            output.display(),
            canary.count()
        );
    }
    if args.timings {
        eprintln!(
            "{width}x{height} on {device} (validation {}):",
            if validated { "on" } else { "off" }
        );
        for (name, duration) in &phases {
            eprintln!("  {name:<24} {:>9.1} ms", duration.as_secs_f64() * 1e3);
        }
        eprintln!(
            "  {:<24} {:>9.1} ms (in main; process start not included)",
            "total",
            process_start.elapsed().as_secs_f64() * 1e3
        );
        for line in gpu_lines {
            eprintln!("  GPU: {line}");
        }
    }
    if !to_stdout {
        println!("wrote {}", output.display());
    }
    Ok(())
}

/// The JPEG quality lightshow writes: visually lossless for renders at 8 bits.
pub(crate) const JPEG_QUALITY: u8 = 92;

/// Fails before any GPU work when the output cannot possibly be written.
pub(crate) fn check_output_dir(output: &Path) -> Result<()> {
    let dir = lightshow::files::folder_of(output);
    let meta = std::fs::metadata(dir).with_context(|| {
        format!(
            "cannot write {}: no directory {}",
            output.display(),
            dir.display()
        )
    })?;
    if !meta.is_dir() {
        bail!(
            "cannot write {}: {} is not a directory",
            output.display(),
            dir.display()
        );
    }
    if meta.permissions().readonly() {
        bail!(
            "cannot write {}: directory {} is read-only",
            output.display(),
            dir.display()
        );
    }
    if output.is_dir() {
        bail!("cannot write {}: it is a directory", output.display());
    }
    Ok(())
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum PostArg {
    Grayscale,
    Invert,
}

fn graph(options: &ContextOptions, dot: bool, post: &[PostArg]) -> Result<()> {
    if !dot {
        bail!("say which format: --dot");
    }
    let ctx = GpuContext::new(options)?;
    let scene = default_scene();
    let target = OffscreenTarget::new(&ctx, 1280, 720)?;
    let renderer = SceneRenderer::new(&ctx, &scene)?;
    let effects: Vec<PostEffect> = post
        .iter()
        .map(|p| match p {
            PostArg::Grayscale => PostEffect::Grayscale,
            PostArg::Invert => PostEffect::Invert,
        })
        .collect();
    let plan = FramePlan::camera().with_post(&effects);
    let slot = renderer.new_slot(&ctx, target)?;
    let frame = renderer.build_frame(&ctx, &scene, &plan, &slot)?;
    let compiled = frame.compile(&DeviceFormats::query(&ctx))?;
    print!("{}", frame.to_dot(&compiled));
    Ok(())
}

fn normalmap(args: &NormalmapArgs) -> Result<()> {
    use lightshow::reference::normal_map::{HeightEdges, NormalMapParams, build_normal_map};
    use lightshow::scene::{TextureRole, load_texture};
    if !args.strength.is_finite() {
        bail!("--strength must be a finite number, got {}", args.strength);
    }
    check_output_dir(&args.output)?;
    let height_map = load_texture(&args.input, TextureRole::Data)?.pixels.to_rgba8();
    let edges = if args.clamp {
        HeightEdges::Clamp
    } else {
        HeightEdges::Wrap
    };
    let params = NormalMapParams {
        strength: args.strength,
        edges,
        invert_y: args.invert_y,
    };
    write_png_atomic(&args.output, &build_normal_map(&height_map, &params))?;
    println!("wrote {}", args.output.display());
    Ok(())
}

fn info() -> Result<()> {
    let devices = list_devices()?;
    if devices.is_empty() {
        bail!("{}", lightshow::Error::NoDevice);
    }
    for d in devices {
        let c = &d.capabilities;
        println!("device {}: {} ({})", d.index, d.name, d.device_type_name());
        println!("  driver:                 {}", d.driver);
        println!("  Vulkan:                 {}", d.api_version_string());
        let yes_no = |b: bool| if b { "yes" } else { "no" };
        println!("  dynamicRendering:       {}", yes_no(c.dynamic_rendering));
        println!("  synchronization2:       {}", yes_no(c.synchronization2));
        println!(
            "  samplerAnisotropy:      {} (max {})",
            yes_no(c.sampler_anisotropy),
            c.max_sampler_anisotropy
        );
        println!(
            "  shaderClipDistance:     {} (max {})",
            yes_no(c.shader_clip_distance),
            c.max_clip_distances
        );
        println!("  fillModeNonSolid:       {}", yes_no(c.fill_mode_non_solid));
        println!("  indexTypeUint8:         {}", yes_no(c.index_type_uint8));
        let (aniso, defect) = lightshow::render::default_anisotropy(&d);
        println!(
            "  default anisotropy:     {aniso}{}",
            defect.map_or(String::new(), |id| format!(
                " (anisotropic filtering is worse than trilinear here: {id})"
            ))
        );
        println!(
            "  depth-stencil format:   {}",
            c.depth_stencil_format
                .map_or("none".to_string(), |f| format!("{f:?}"))
        );
        println!("  RGBA8 linear blit:      {}", yes_no(c.rgba8_linear_blit));
        println!("  maxImageDimension2D:    {}", c.max_image_dimension_2d);
        println!(
            "  memory:                 largest device heap {}, maxMemoryAllocationSize {}",
            lightshow::files::bytes_text(c.largest_device_heap),
            lightshow::files::bytes_text(c.max_memory_allocation_size)
        );
        println!("  maxPushConstantsSize:   {}", c.max_push_constants_size);
        println!("  storage buffers/stage:  {}", c.max_per_stage_storage_buffers);
        println!("  subPixelPrecisionBits:  {}", c.sub_pixel_precision_bits);
        println!("  subTexelPrecisionBits:  {}", c.sub_texel_precision_bits);
        println!("  mipmapPrecisionBits:    {}", c.mipmap_precision_bits);
        println!(
            "  timestamps:             {}",
            if c.timestamp_valid_bits > 0 {
                format!("{} bits, {} ns/tick", c.timestamp_valid_bits, c.timestamp_period)
            } else {
                "no".into()
            }
        );
        if let Some(why) = d.unusable_reason() {
            println!("  usable by lightshow:    no ({why})");
        }
    }
    Ok(())
}
