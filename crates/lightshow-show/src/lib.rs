//! Show files: a TOML description that adds the chapter's effects to a glTF model or to a
//! built-in scene (classic lights with their attenuation, fog, mirrors, environment maps,
//! material overrides with combiner stages and maps, extra meshes), with named cameras,
//! the views to render, and the output's size, tone mapping and time. The schema is in
//! `docs/show-file.md`; examples are in `examples/shows/`.
//!
//! ```
//! let show = lightshow_show::Show::parse(
//!     r##"
//!     [scene]
//!     builtin = "empty"
//!     [[material]]
//!     name = "red"
//!     base_colour = "#d03020"
//!     [[mesh]]
//!     shape = "box"
//!     material = "red"
//!     [[light]]
//!     type = "directional"
//!     direction = [0.3, 1, 0.5]
//!     [[camera]]
//!     name = "front"
//!     eye = [0, 1, 3]
//!     target = [0, 0, 0]
//!     "##,
//!     std::path::Path::new("inline.toml"),
//! )?;
//! let scene = show.pose(0.0);
//! assert_eq!(scene.objects.len(), 1);
//! assert_eq!(scene.camera.eye, glam::Vec3::new(0.0, 1.0, 3.0));
//! # Ok::<(), lightshow_show::ShowError>(())
//! ```
//!
//! Paths in a show are relative to the show file. Every error names the file, line and
//! column, and a misspelt key, value or name points at the closest valid one.

mod build;
mod effects;
mod limits;
mod materials;
mod schema;

pub use limits::{MAX_MAGNITUDE, MAX_TABLES};

use std::path::{Path, PathBuf};

use glam::Vec3;

use lightshow::files::{FileError, LoadOptions, read_regular};
use lightshow::scene::gltf::GltfModel;
use lightshow::scene::{Camera, Environment, Fog, Light, Material, Mesh, Mirror, Object, Reflections, Scene};
use lightshow::scene::{SceneError, Texture, Tonemap, UpAxis};

/// The largest show file read: a show is written by hand (the examples are under 4 KiB) and
/// parsing takes some 60 times its size in memory.
pub const MAX_SHOW_BYTES: u64 = 4 << 20;

/// A show file that cannot be used, naming where and why.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ShowError {
    /// The show file cannot be read (missing, not a regular file, too large, not UTF-8), or
    /// its folder cannot be resolved.
    #[error("{source}")]
    File {
        /// The show file.
        file: PathBuf,
        /// Why.
        source: FileError,
    },
    /// The show file is not UTF-8 text.
    #[error("show file {}: not UTF-8 text ({source})", file.display())]
    NotText {
        /// The show file.
        file: PathBuf,
        /// Where the first invalid byte is.
        source: std::string::FromUtf8Error,
    },
    /// A key, value or name in the file is wrong.
    #[error("{}:{line}:{column}: {message}", file.display())]
    At {
        /// The show file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong, and what would fix it.
        message: String,
    },
    /// The scene the show makes fails validation.
    #[error("{}: the scene it makes is invalid: {source}", file.display())]
    Scene {
        /// The show file.
        file: PathBuf,
        /// The problem.
        source: SceneError,
    },
}

/// What the show starts from.
#[derive(Debug, Clone)]
pub enum ShowBase {
    /// A glTF model (posed by its animation at each frame's time).
    Model(Box<GltfModel>),
    /// A fixed scene: the built-in showcase or an empty stage.
    Scene(Box<Scene>),
}

/// A named camera of the show.
#[derive(Debug, Clone, PartialEq)]
pub struct ShowCamera {
    /// Its name, for `[[view]]`s and `--camera`.
    pub name: String,
    /// Where it is.
    pub camera: Camera,
}

/// One image a show asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShowView {
    /// One of [`Show::cameras`].
    Camera(usize),
    /// One of the model's own cameras (an index into [`GltfModel::camera_names`]).
    ModelCamera(usize),
    /// Yaw and pitch in degrees about the bounds' centre, at a distance in bounding radii.
    Orbit {
        /// Degrees about +Y from the front (+Z).
        yaw: f32,
        /// Degrees above.
        pitch: f32,
        /// Bounding radii from the centre.
        distance: f32,
    },
}

/// The output settings a show gives (each overridden by the command line's flags).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShowOutput {
    /// Image width.
    pub width: Option<u32>,
    /// Image height.
    pub height: Option<u32>,
    /// Tone mapping.
    pub tonemap: Option<Tonemap>,
    /// The time of the (first) frame, seconds.
    pub time: Option<f32>,
    /// Keep alpha (a transparent background).
    pub transparent: Option<bool>,
    /// Maximum anisotropic filtering.
    pub anisotropy: Option<f32>,
}

/// What a show adds to or changes in its base scene, applied after each pose.
#[derive(Debug, Clone, Default)]
struct Overlay {
    textures: Vec<Texture>,
    replaced_materials: Vec<(usize, Material)>,
    materials: Vec<Material>,
    meshes: Vec<Mesh>,
    objects: Vec<Object>,
    replace_lights: bool,
    drop_light: Option<usize>,
    /// The model's default headlight, when the show keeps it (adds no lights).
    headlight: Option<usize>,
    lights: Vec<Light>,
    fog: Option<Fog>,
    mirrors: Vec<Mirror>,
    reflections: Option<Reflections>,
    environment: Option<Environment>,
    background: Option<[f32; 4]>,
}

/// A loaded show: its base scene, what it adds, its cameras and views.
#[derive(Debug, Clone)]
pub struct Show {
    /// The show file.
    pub path: PathBuf,
    /// What it starts from.
    pub base: ShowBase,
    /// The model's animation that plays (`None`: the rest pose).
    pub animation: Option<usize>,
    /// The named cameras, in file order.
    pub cameras: Vec<ShowCamera>,
    /// The images to render, in file order (empty: one, from the default camera).
    pub views: Vec<ShowView>,
    /// Output settings.
    pub output: ShowOutput,
    /// The bounds of the whole scene at rest (model and extra meshes), for orbits.
    pub bounds: (Vec3, Vec3),
    /// The world's up axis for orbit views (+Y unless a caller says otherwise, as
    /// `lightshow render --up` does); the show's own cameras are placed as it says.
    pub up: UpAxis,
    overlay: Overlay,
}

impl Show {
    /// Reads and loads a show file (and the files it names) with the default
    /// [`LoadOptions`]: its paths read only under its folder.
    pub fn load(path: &Path) -> Result<Self, ShowError> {
        Self::load_with(path, &LoadOptions::default())
    }

    /// [`Show::load`] under `options`.
    pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Self, ShowError> {
        let bytes =
            read_regular(path, MAX_SHOW_BYTES, "a show file's limit").map_err(|source| ShowError::File {
                file: path.to_path_buf(),
                source,
            })?;
        let text = String::from_utf8(bytes).map_err(|source| ShowError::NotText {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse_with(&text, path, options)
    }

    /// Loads a show from its text with the default [`LoadOptions`]; `path` names it in
    /// errors and anchors relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ShowError> {
        Self::parse_with(text, path, &LoadOptions::default())
    }

    /// [`Show::parse`] under `options`.
    pub fn parse_with(text: &str, path: &Path, options: &LoadOptions) -> Result<Self, ShowError> {
        if text.len() as u64 > MAX_SHOW_BYTES {
            return Err(ShowError::File {
                file: path.to_path_buf(),
                source: FileError::TooLarge {
                    path: path.to_path_buf(),
                    size: text.len() as u64,
                    limit: MAX_SHOW_BYTES,
                    why: "a show file's limit".into(),
                },
            });
        }
        build::build(text, path, options)
    }

    /// The scene at `time` seconds: the base posed (a model's animation), then the show's
    /// additions, seen from the first view's camera (or the base scene's).
    pub fn pose(&self, time: f32) -> Scene {
        match (self.views.first(), self.cameras.first()) {
            (Some(&view), _) => self.pose_view(time, view),
            (None, Some(_)) => self.pose_view(time, ShowView::Camera(0)),
            (None, None) => self.base_pose(time, None),
        }
    }

    /// The scene at `time` seen from `view`.
    pub fn pose_view(&self, time: f32, view: ShowView) -> Scene {
        let (lo, hi) = self.bounds;
        match view {
            ShowView::ModelCamera(i) => self.base_pose(time, Some(i)),
            ShowView::Camera(i) => {
                let mut scene = self.base_pose(time, None);
                scene.camera = self.cameras[i].camera;
                self.aim_headlight(&mut scene);
                scene
            }
            ShowView::Orbit { yaw, pitch, distance } => {
                let mut scene = self.base_pose(time, None);
                scene.camera = lightshow::scene::gltf::orbit_camera(lo, hi, yaw, pitch, distance, self.up);
                self.aim_headlight(&mut scene);
                scene
            }
        }
    }

    /// The bounds of the scene as posed at each of `times`, together: what a framing that
    /// must hold the model at all of them (a sequence's frames, or one `--time`) looks at.
    /// The rest bounds when nothing is drawn.
    pub fn posed_bounds(&self, times: &[f32]) -> (Vec3, Vec3) {
        times
            .iter()
            .filter_map(|&t| self.base_pose(t, None).world_bounds())
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
            .unwrap_or(self.bounds)
    }

    /// A show of a glTF model as it is: no additions, its own cameras and animation.
    pub fn of_model(model: GltfModel, animation: Option<usize>, path: &Path) -> Self {
        let headlight = model.headlight();
        let bounds = model.bounds;
        Self {
            path: path.to_path_buf(),
            base: ShowBase::Model(Box::new(model)),
            animation,
            cameras: Vec::new(),
            views: Vec::new(),
            output: ShowOutput::default(),
            bounds,
            up: UpAxis::Y,
            overlay: Overlay {
                headlight,
                ..Overlay::default()
            },
        }
    }

    /// A show of a fixed scene as it is (the built-in showcase, say).
    pub fn of_scene(scene: Scene, path: &Path) -> Self {
        let bounds = build::union(
            build::scene_bounds(&scene, 0),
            build::scene_bounds(&scene, usize::MAX),
        );
        Self {
            path: path.to_path_buf(),
            base: ShowBase::Scene(Box::new(scene)),
            animation: None,
            cameras: Vec::new(),
            views: Vec::new(),
            output: ShowOutput::default(),
            bounds,
            up: UpAxis::Y,
            overlay: Overlay::default(),
        }
    }

    /// Whether the base is a model that places its own camera.
    pub fn model_has_camera(&self) -> bool {
        matches!(&self.base, ShowBase::Model(m) if m.has_camera())
    }

    /// The model's animations (0 for a fixed scene).
    pub fn animation_count(&self) -> usize {
        match &self.base {
            ShowBase::Model(m) => m.animations.len(),
            ShowBase::Scene(_) => 0,
        }
    }

    /// The scene at `time` seen from `camera` (a model's headlight follows it).
    pub fn pose_camera(&self, time: f32, camera: Camera) -> Scene {
        let mut scene = self.base_pose(time, None);
        scene.camera = camera;
        self.aim_headlight(&mut scene);
        scene
    }

    /// The index of a camera by name or number: the model's cameras first (in node order),
    /// then the show's; `Err` lists the names there are, nearest first.
    pub fn find_camera(&self, name_or_index: &str) -> Result<ShowView, String> {
        let model_names: Vec<String> = match &self.base {
            ShowBase::Model(m) => m.camera_names().iter().map(|s| s.to_string()).collect(),
            ShowBase::Scene(_) => Vec::new(),
        };
        let all: Vec<String> = model_names
            .iter()
            .cloned()
            .chain(self.cameras.iter().map(|c| c.name.clone()))
            .collect();
        let pick = |i: usize| {
            if i < model_names.len() {
                ShowView::ModelCamera(i)
            } else {
                ShowView::Camera(i - model_names.len())
            }
        };
        if let Ok(i) = name_or_index.parse::<usize>() {
            return if i < all.len() {
                Ok(pick(i))
            } else {
                Err(format!(
                    "camera {i}: there are {} camera(s){}",
                    all.len(),
                    list_names(&all)
                ))
            };
        }
        match all.iter().position(|n| n == name_or_index) {
            Some(i) => Ok(pick(i)),
            None => Err(format!(
                "no camera `{name_or_index}`{}{}",
                closest(name_or_index, all.iter().map(String::as_str))
                    .map_or(String::new(), |c| format!("; did you mean `{c}`?")),
                list_names(&all)
            )),
        }
    }

    /// Points a model's default headlight (kept when the show adds no lights) along the
    /// camera that replaced the model's.
    pub fn aim_headlight(&self, scene: &mut Scene) {
        if let Some(h) = self.overlay.headlight
            && let Some(light) = scene.lights.get_mut(h)
        {
            light.kind = lightshow::scene::LightKind::Directional {
                direction: scene.camera.eye - scene.camera.target,
            };
        }
    }

    fn base_pose(&self, time: f32, model_camera: Option<usize>) -> Scene {
        let mut scene = match &self.base {
            ShowBase::Model(m) => match model_camera {
                Some(c) => m.pose_from(self.animation, time, Some(c)),
                None => m.pose(self.animation, time),
            },
            ShowBase::Scene(s) => (**s).clone(),
        };
        self.overlay.apply(&mut scene);
        scene
    }
}

impl Overlay {
    fn apply(&self, scene: &mut Scene) {
        scene.textures.extend(self.textures.iter().cloned());
        for (i, m) in &self.replaced_materials {
            scene.materials[*i] = m.clone();
        }
        scene.materials.extend(self.materials.iter().cloned());
        scene.meshes.extend(self.meshes.iter().cloned());
        scene.objects.extend(self.objects.iter().cloned());
        if self.replace_lights {
            scene.lights.clear();
        } else if let Some(h) = self.drop_light {
            scene.lights.remove(h);
        }
        scene.lights.extend(self.lights.iter().cloned());
        if let Some(fog) = &self.fog {
            scene.fog = fog.clone();
        }
        scene.mirrors.extend(self.mirrors.iter().cloned());
        if let Some(r) = self.reflections {
            scene.reflections = r;
        }
        if let Some(e) = &self.environment {
            scene.environment = Some(e.clone());
        }
        if let Some(b) = self.background {
            scene.background = b;
        }
    }
}

/// The candidate nearest to `word` when it is near enough to be a likely misspelling.
pub(crate) fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| {
            (
                strsim::damerau_levenshtein(&word.to_lowercase(), &c.to_lowercase()),
                c,
            )
        })
        .filter(|&(d, c)| d <= (c.chars().count().max(word.chars().count()) / 3).max(2))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

fn list_names(names: &[String]) -> String {
    if names.is_empty() {
        String::new()
    } else {
        format!(
            " (cameras: {})",
            names
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

#[cfg(test)]
mod tests;
