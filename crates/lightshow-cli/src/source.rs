//! What `lightshow render` draws: the built-in showcase, a glTF model or a show file, all
//! held as a [`Show`], and where each image looks from.

use std::path::Path;

use anyhow::{Result, bail};
use lightshow::files::LoadOptions;
use lightshow::scene::Scene;
use lightshow::scene::gltf::{GltfModel, framing_camera};
use lightshow_show::{Show, ShowView};

/// The scene source and the name `{model}` stands for.
pub struct Source {
    pub show: Show,
    pub name: String,
}

/// Where one image looks from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pose {
    /// The source's own: a show's first view or camera, a model's camera, or a model framed
    /// from the front.
    Default,
    /// A show view, a named camera or an orbit at a distance in bounding radii.
    View(ShowView),
    /// Yaw and pitch in degrees, as close as the bounds fit the image.
    Framed { yaw: f32, pitch: f32 },
}

impl Source {
    /// The showcase (no path), a `.toml` show, or a `.gltf`/`.glb` model, read under
    /// `options`; `animation` overrides the show's.
    pub fn load(path: Option<&Path>, animation: Option<usize>, options: &LoadOptions) -> Result<Self> {
        let (mut show, name) = match path {
            None => (
                Show::of_scene(lightshow::showcase::default_scene(), Path::new("showcase")),
                "showcase".to_string(),
            ),
            Some(p) => {
                let stem = p
                    .file_stem()
                    .map_or("scene".to_string(), |s| s.to_string_lossy().into_owned());
                let is_show = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
                let show = if is_show {
                    Show::load_with(p, options)?
                } else {
                    let model = GltfModel::load_with(p, options)?;
                    let first = (!model.animations.is_empty()).then_some(0);
                    Show::of_model(model, first, p)
                };
                (show, stem)
            }
        };
        if let Some(a) = animation {
            if a >= show.animation_count() {
                bail!(
                    "--animation {a}: {} has {} animation(s)",
                    path.map_or("the showcase".into(), |p| p.display().to_string()),
                    show.animation_count()
                );
            }
            show.animation = Some(a);
        }
        Ok(Self { show, name })
    }

    /// The poses the source asks for when no flag names views: a show's views, or one.
    pub fn default_poses(&self) -> Vec<Pose> {
        if self.show.views.is_empty() {
            vec![Pose::Default]
        } else {
            self.show.views.iter().map(|&v| Pose::View(v)).collect()
        }
    }

    /// The scene at `time` from `pose`, for an image of `aspect` (width / height); framed
    /// poses frame `framing` (see [`Show::posed_bounds`]).
    pub fn scene(&self, pose: Pose, time: f32, aspect: f32, framing: (glam::Vec3, glam::Vec3)) -> Scene {
        let show = &self.show;
        let framed = |yaw, pitch| {
            let (lo, hi) = framing;
            show.pose_camera(time, framing_camera(lo, hi, aspect, yaw, pitch, show.up))
        };
        match pose {
            Pose::View(v) => show.pose_view(time, v),
            Pose::Framed { yaw, pitch } => framed(yaw, pitch),
            Pose::Default => {
                let is_model = matches!(show.base, lightshow_show::ShowBase::Model(_));
                if show.views.is_empty() && show.cameras.is_empty() && is_model && !show.model_has_camera() {
                    framed(0.0, 0.0)
                } else {
                    show.pose(time)
                }
            }
        }
    }
}
