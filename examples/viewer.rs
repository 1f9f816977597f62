//! A window that orbits the showcase — or a glTF model or show file given on the command
//! line — presenting through a swapchain driven by lightshow's frame graph, two frames in
//! flight. Drag with the left button to turn the view; Escape closes it.
//!
//! ```text
//! cargo run --release --features window --example viewer [SCENE] [--frames N] [--resize-at K] [--validate]
//! ```
//!
//! `--frames N` presents N frames and exits (CI runs 30 under Xvfb); `--resize-at K` asks the
//! window for another size after K frames, so that the swapchain is recreated once;
//! `--validate` loads the validation layer with synchronization validation, and any message
//! makes the exit status non-zero.

use std::path::PathBuf;
use std::time::Instant;

use lightshow::gpu::swapchain::{Presented, required_extensions};
use lightshow::gpu::{ContextOptions, GpuContext, Validation};
use lightshow::render::{FramePlan, SceneRenderer, WindowRenderer};
use lightshow::scene::Scene;
use lightshow_show::Show;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::raw_window_handle::HasDisplayHandle;
use winit::window::{Window, WindowId};

/// The viewer's options.
pub struct Args {
    /// A glTF model or show file (none: the showcase).
    pub scene: Option<PathBuf>,
    /// Present this many frames, then exit.
    pub frames: Option<u64>,
    /// Ask for a smaller window after this many frames.
    pub resize_at: Option<u64>,
    /// Validation (with synchronization validation) required.
    pub validate: bool,
}

#[allow(dead_code)] // not used by tests/present.rs
fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        scene: None,
        frames: None,
        resize_at: None,
        validate: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut number = |flag: &str| {
            it.next()
                .and_then(|v| v.parse().ok())
                .ok_or(format!("{flag} takes a number"))
        };
        match a.as_str() {
            "--frames" => args.frames = Some(number("--frames")?),
            "--resize-at" => args.resize_at = Some(number("--resize-at")?),
            "--validate" => args.validate = true,
            flag if flag.starts_with("--") => return Err(format!("unknown flag {flag}")),
            path => args.scene = Some(PathBuf::from(path)),
        }
    }
    Ok(args)
}

/// What is on screen: the show, and the GPU objects that draw it (dropped before the
/// window, in field order).
struct Running {
    windowed: WindowRenderer,
    renderer: SceneRenderer,
    ctx: GpuContext,
    window: Window,
}

struct App {
    args: Args,
    show: Show,
    running: Option<Running>,
    frames: u64,
    started: Instant,
    yaw: f32,
    drag: Option<(f64, f64)>,
    cursor: (f64, f64),
    error: Option<String>,
}

impl App {
    fn scene(&self) -> Scene {
        // Fixed steps when counting frames (reproducible), the clock otherwise.
        let t = match self.args.frames {
            Some(_) => self.frames as f32 / 30.0,
            None => self.started.elapsed().as_secs_f32(),
        };
        let mut scene = self.show.pose(t);
        let turn = glam::Quat::from_rotation_y((self.yaw + 12.0 * t).to_radians());
        let camera = &mut scene.camera;
        camera.eye = camera.target + turn * (camera.eye - camera.target);
        self.show.aim_headlight(&mut scene);
        scene
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<(), String> {
        let attributes = Window::default_attributes()
            .with_title("lightshow viewer")
            .with_inner_size(PhysicalSize::new(960, 540));
        let window = event_loop.create_window(attributes).map_err(|e| e.to_string())?;
        let display = event_loop.display_handle().map_err(|e| e.to_string())?;
        let options = ContextOptions {
            validation: if self.args.validate {
                Validation::Required
            } else {
                ContextOptions::default().validation
            },
            instance_extensions: required_extensions(&display).map_err(|e| e.to_string())?,
            ..ContextOptions::default()
        };
        let ctx = GpuContext::new(&options).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        // SAFETY: `Running` drops the window renderer before the window.
        let windowed = unsafe { WindowRenderer::new(&ctx, &window, size.width, size.height, 2) }
            .map_err(|e| e.to_string())?;
        let renderer = SceneRenderer::new(&ctx, &self.scene()).map_err(|e| e.to_string())?;
        self.running = Some(Running {
            windowed,
            renderer,
            ctx,
            window,
        });
        Ok(())
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), String> {
        let scene = self.scene();
        let Some(r) = &mut self.running else { return Ok(()) };
        let plan = FramePlan::camera();
        match r
            .windowed
            .draw(&r.ctx, &mut r.renderer, &scene, &plan)
            .map_err(|e| e.to_string())?
        {
            Presented::Frame => self.frames += 1,
            Presented::Skipped => {}
        }
        if self.args.resize_at == Some(self.frames) {
            let size = r.window.inner_size();
            let smaller = PhysicalSize::new(size.width * 3 / 4, size.height * 3 / 4);
            if let Some(now) = r.window.request_inner_size(smaller) {
                r.windowed.resize(now.width, now.height);
            }
        }
        if self.args.frames.is_some_and(|n| self.frames >= n) {
            event_loop.exit();
        } else {
            r.window.request_redraw();
        }
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none()
            && let Err(e) = self.start(event_loop)
        {
            self.error = Some(e);
            event_loop.exit();
        }
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::KeyboardInput { event, .. } if event.logical_key == Key::Named(NamedKey::Escape) => {
                event_loop.exit()
            }
            WindowEvent::Resized(size) => {
                if let Some(r) = &mut self.running {
                    r.windowed.resize(size.width, size.height);
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => self.drag = (state == ElementState::Pressed).then_some(self.cursor),
            WindowEvent::CursorMoved { position, .. } => {
                if let Some((x, _)) = self.drag {
                    self.yaw -= (position.x - x) as f32 * 0.3;
                    self.drag = Some((position.x, position.y));
                }
                self.cursor = (position.x, position.y);
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.error = Some(e);
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }
}

#[allow(dead_code)] // tests/present.rs runs `run` itself
fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    if let Err(e) = run(args) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

/// What a run did.
pub struct Outcome {
    /// Frames presented.
    pub frames: u64,
    /// Swapchain recreations.
    pub recreations: usize,
    /// The swapchain's last size.
    pub extent: (u32, u32),
    /// Validation messages.
    pub messages: usize,
}

/// Opens the window and presents until closed (or `args.frames`); an error for any failure
/// or validation message.
pub fn run(args: Args) -> Result<Outcome, String> {
    let show = match &args.scene {
        None => Show::of_scene(
            lightshow::showcase::default_scene(),
            std::path::Path::new("showcase"),
        ),
        Some(p) if p.extension().is_some_and(|e| e == "toml") => Show::load(p).map_err(|e| e.to_string())?,
        Some(p) => {
            let mut model = lightshow::scene::gltf::GltfModel::load(p).map_err(|e| e.to_string())?;
            if !model.has_camera() {
                model.frame(16.0 / 9.0, 0.0, 15.0);
            }
            let first = (!model.animations.is_empty()).then_some(0);
            Show::of_model(model, first, p)
        }
    };
    let event_loop = EventLoop::new().map_err(|e| e.to_string())?;
    let mut app = App {
        args,
        show,
        running: None,
        frames: 0,
        started: Instant::now(),
        yaw: 0.0,
        drag: None,
        cursor: (0.0, 0.0),
        error: None,
    };
    event_loop.run_app(&mut app).map_err(|e| e.to_string())?;
    let (mut messages, mut recreations, mut extent) = (0, 0, (0, 0));
    if let Some(r) = app.running.take() {
        if let Err(e) = r.windowed.wait_idle() {
            app.error.get_or_insert(e.to_string());
        }
        recreations = r.windowed.swapchain().recreations();
        extent = r.windowed.swapchain().extent();
        let canary = r.ctx.canary();
        drop(r);
        messages = canary.count();
    }
    println!(
        "present: {} frames, swapchain recreated {recreations} time(s), last {}x{}, {messages} validation message(s)",
        app.frames, extent.0, extent.1
    );
    if let Some(e) = app.error {
        return Err(e);
    }
    if messages > 0 {
        return Err(format!("validation reported {messages} message(s)"));
    }
    Ok(Outcome {
        frames: app.frames,
        recreations,
        extent,
        messages,
    })
}
