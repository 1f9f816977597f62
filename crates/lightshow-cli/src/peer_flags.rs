//! Flags users know from F3D and the Khronos render-fidelity conventions, beside lightshow's
//! own: `--resolution W,H`, `--camera-position`, `--camera-focal-point`, `--camera-view-up`,
//! `--background COLOUR`, `--hdri FILE` and `--up +Y|+Z` (`--animation-time` and `--animation-index` are
//! aliases of `--time` and `--animation`).

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use glam::Vec3;
use lightshow::scene::{Environment, EnvironmentSource, Scene, Texture, TextureRole, UpAxis};

#[derive(clap::Args, Default)]
pub struct PeerArgs {
    /// The image size, W,H in pixels (F3D's `--resolution`; or --width and --height).
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["width", "height"])]
    pub resolution: Option<Vec<u32>>,
    /// Where the camera is, X,Y,Z in world space (F3D's `--camera-position`; with
    /// `--camera-focal-point`).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, conflicts_with_all = ["look_at", "orbit", "turntable"], requires = "camera_focal_point")]
    pub camera_position: Option<Vec<f32>>,
    /// What the camera looks at, X,Y,Z (F3D's `--camera-focal-point`).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "camera_position"
    )]
    pub camera_focal_point: Option<Vec<f32>>,
    /// The camera's up direction, X,Y,Z (F3D's `--camera-view-up`; default +Y).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "camera_position"
    )]
    pub camera_view_up: Option<Vec<f32>>,
    /// The background colour: `#RRGGBB` or `R,G,B` from 0 to 1, in sRGB as F3D takes it.
    #[arg(long, allow_hyphen_values = true)]
    pub background: Option<String>,
    /// An environment lighting the scene (glTF's image-based lighting), seen in reflections
    /// and refractions, and drawn as the background unless `--background` or
    /// `--transparent` is given (F3D's `--hdri` with its skybox): one equirectangular 2:1
    /// image (`.hdr`, `.png`, `.jpg`), or six square cube faces `PX,NX,PY,NY,PZ,NZ`.
    #[arg(long, value_name = "FILE|PX,NX,PY,NY,PZ,NZ", value_delimiter = ',')]
    pub hdri: Option<Vec<PathBuf>>,
    /// The world's up axis, `+Y` (glTF's) or `+Z` (F3D's `--up`). It turns the framing,
    /// `--orbit` and `--turntable` views, the default of `--camera-view-up` and of
    /// `--look-at`'s UP, and the environment (`--hdri`, a show's equirectangular one, the
    /// default sky); a show's own cameras stay where it puts them.
    #[arg(long, value_name = "+Y|+Z", value_parser = parse_up, allow_hyphen_values = true)]
    pub up: Option<UpAxis>,
}

/// `+Y` or `+Z` (the sign optional, either case).
fn parse_up(text: &str) -> Result<UpAxis> {
    match text.trim_start_matches('+').to_ascii_uppercase().as_str() {
        "Y" => Ok(UpAxis::Y),
        "Z" => Ok(UpAxis::Z),
        _ => bail!("`{text}`: the up axis is +Y or +Z"),
    }
}

fn vec3(name: &str, values: &[f32]) -> Result<Vec3> {
    match *values {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok(Vec3::new(x, y, z)),
        _ => bail!("--{name} takes X,Y,Z: three finite numbers"),
    }
}

/// An sRGB 8-bit or unit value to linear (IEC 61966-2-1).
fn linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// `#RRGGBB` or `R,G,B` (0 to 1), sRGB, as linear RGBA.
pub fn parse_colour(text: &str) -> Result<[f32; 4]> {
    let srgb: [f32; 3] = if let Some(hex) = text.strip_prefix('#') {
        if hex.len() != 6 || !hex.chars().all(|c| c.is_ascii_hexdigit()) {
            bail!("--background {text}: a hex colour is #RRGGBB");
        }
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).expect("checked hex") as f32 / 255.0;
        [byte(0), byte(2), byte(4)]
    } else {
        let parts: Vec<f32> = text
            .split(',')
            .map(|p| p.trim().parse::<f32>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("--background {text}: expected #RRGGBB or R,G,B from 0 to 1"))?;
        match parts[..] {
            [r, g, b] if parts.iter().all(|v| (0.0..=1.0).contains(v)) => [r, g, b],
            _ => bail!("--background {text}: expected #RRGGBB or R,G,B, each from 0 to 1"),
        }
    };
    Ok([linear(srgb[0]), linear(srgb[1]), linear(srgb[2]), 1.0])
}

/// What the peer flags do to every scene, resolved once.
pub struct PeerSettings {
    up: UpAxis,
    camera: Option<(Vec3, Vec3, Vec3)>,
    background: Option<[f32; 4]>,
    /// The --hdri images: none, one equirectangular, or six faces.
    hdri: Vec<Texture>,
}

impl PeerArgs {
    /// `--resolution`, checked.
    pub fn size(&self) -> Result<Option<(u32, u32)>> {
        match self.resolution.as_deref() {
            None => Ok(None),
            Some(&[w, h]) => Ok(Some((w, h))),
            Some(_) => bail!("--resolution takes W,H: two whole numbers of pixels"),
        }
    }

    /// Checks the flags and loads the HDRI (read with the run's load options).
    pub fn resolve(&self, load: &lightshow::files::LoadOptions) -> Result<PeerSettings> {
        let camera = match (&self.camera_position, &self.camera_focal_point) {
            (Some(p), Some(f)) => {
                let (eye, target) = (vec3("camera-position", p)?, vec3("camera-focal-point", f)?);
                let up = self
                    .camera_view_up
                    .as_deref()
                    .map(|u| vec3("camera-view-up", u))
                    .transpose()?
                    .unwrap_or(self.up.unwrap_or_default().up());
                if !super::is_view(eye, target, up) {
                    bail!(
                        "--camera-position must differ from --camera-focal-point, and --camera-view-up must not lie along the view"
                    );
                }
                Some((eye, target, up))
            }
            _ => None,
        };
        let hdri = match self.hdri.as_deref() {
            None => Vec::new(),
            Some(paths) if paths.len() == 1 || paths.len() == 6 => paths
                .iter()
                .map(|path| {
                    lightshow::scene::load_texture_with(path, TextureRole::Colour, load)
                        .with_context(|| format!("--hdri {}", path.display()))
                })
                .collect::<Result<_>>()?,
            Some(paths) => bail!(
                "--hdri takes one equirectangular image or six cube faces PX,NX,PY,NY,PZ,NZ, not {} files",
                paths.len()
            ),
        };
        Ok(PeerSettings {
            up: self.up.unwrap_or_default(),
            camera,
            background: self.background.as_deref().map(parse_colour).transpose()?,
            hdri,
        })
    }
}

impl PeerSettings {
    /// Applies the flags to one image's scene.
    pub fn apply(&self, scene: &mut Scene) {
        if let Some((eye, target, up)) = self.camera {
            super::place_camera(&mut scene.camera, eye, target, up);
        }
        if let Some(background) = self.background {
            scene.background = background;
        }
        if !self.hdri.is_empty() {
            let first = scene.textures.len();
            scene.textures.extend(self.hdri.iter().cloned());
            let source = match self.hdri.len() {
                1 => EnvironmentSource::Equirect(first),
                _ => EnvironmentSource::Faces(std::array::from_fn(|k| first + k)),
            };
            scene.environment = Some(Environment {
                source,
                size: 256,
                sphere_map: None,
                up: UpAxis::Y,
                // Drawn behind the model too, as F3D's skybox, unless a colour is asked for.
                background: self.background.is_none(),
            });
        }
        // Every environment but a captured one (world space already) turns with the world;
        // cube faces the scene's validation refuses unless the world is +Y up.
        if let Some(environment) = &mut scene.environment
            && !matches!(environment.source, EnvironmentSource::Captured { .. })
        {
            environment.up = self.up;
        }
    }

    /// Whether the camera is placed by the flags (the show then aims its headlight).
    pub fn places_camera(&self) -> bool {
        self.camera.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_srgb_hex_or_unit_triples() {
        assert_eq!(parse_colour("#000000").unwrap(), [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(parse_colour("#ffffff").unwrap(), [1.0, 1.0, 1.0, 1.0]);
        // sRGB 0.5 is linear 0.214: the standard's value, written out.
        let grey = parse_colour("0.5,0.5,0.5").unwrap();
        assert!((grey[0] - 0.21404).abs() < 1e-4, "{grey:?}");
        let hex = parse_colour("#808080").unwrap();
        assert!((hex[0] - 0.21586).abs() < 1e-4, "{hex:?}");
        for bad in ["#12345", "#gggggg", "1,2,3", "0.5,0.5", "red"] {
            assert!(parse_colour(bad).is_err(), "{bad}");
        }
    }
}
