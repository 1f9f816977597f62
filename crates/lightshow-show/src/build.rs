//! From a parsed show file to a [`Show`]: paths resolved beside the file, textures loaded,
//! names looked up (with the closest valid name when one is wrong), and each item checked by
//! the scene's own validation, its errors placed at the item's line and column.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use glam::{EulerRot, Mat4, Quat, Vec3, Vec4};
use toml::Spanned;

use super::effects::{environment, fog, light, mirror};
use super::materials::{TextureLoader, apply_material};
use super::schema::*;
use super::{Overlay, Show, ShowBase, ShowCamera, ShowError, ShowOutput, ShowView, closest};
use lightshow::files::{LoadOptions, MemoryBudget, ReadScope};
use lightshow::scene::gltf::{GltfModel, orbit_camera};
use lightshow::scene::{Camera, Material, Mesh, Object, Reflections, Scene, Tonemap, UpAxis};

/// Where in the file, and how to say what is wrong there.
pub(super) struct Source<'a> {
    pub(super) file: &'a Path,
    pub(super) text: &'a str,
    /// Where the show's paths may resolve: its folder, and any the caller allows.
    pub(super) scope: ReadScope,
    pub(super) options: &'a LoadOptions,
    /// The load's memory, shared by the show's model and its textures.
    pub(super) budget: MemoryBudget,
}

impl Source<'_> {
    pub(super) fn at(&self, span: Range<usize>, message: impl Into<String>) -> ShowError {
        let (line, column) = line_column(self.text, span.start);
        ShowError::At {
            file: self.file.to_path_buf(),
            line,
            column,
            message: message.into(),
        }
    }

    /// The file `path` names (a `what`: model, texture), confined to the show's scope; the
    /// error is placed at `span`.
    pub(super) fn path(&self, what: &str, path: &str, span: Range<usize>) -> Result<PathBuf, ShowError> {
        self.scope.resolve_path(path).map_err(|e| {
            self.at(
                span,
                format!("{what} {path}: {e} (paths are relative to the show file)"),
            )
        })
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub(super) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Adds "did you mean" to serde's "unknown field `x`, expected one of `a`, `b`" and
/// "unknown variant" messages.
fn with_suggestion(message: &str) -> String {
    let quoted: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    if (message.starts_with("unknown field") || message.starts_with("unknown variant")) && quoted.len() > 1 {
        if let Some(best) = closest(quoted[0], quoted[1..].iter().copied()) {
            return format!("{message}; did you mean `{best}`?");
        }
    }
    message.to_string()
}

pub(super) fn build(text: &str, file: &Path, options: &LoadOptions) -> Result<Show, ShowError> {
    let dir = lightshow::files::folder_of(file);
    let src = Source {
        file,
        text,
        scope: ReadScope::new(dir, options).map_err(|source| ShowError::File {
            file: file.to_path_buf(),
            source,
        })?,
        options,
        budget: MemoryBudget::new(options.max_memory),
    };
    super::limits::check_numbers(&src)?;
    let parsed: ShowFile = toml::from_str(text)
        .map_err(|e| src.at(e.span().unwrap_or(0..0), with_suggestion(e.message().trim_end())))?;
    super::limits::check_counts(&parsed, &src)?;
    let scene_spec = parsed.scene.as_ref();
    let (base, animation) = load_base(&src, scene_spec)?;
    let rest = match &base {
        ShowBase::Model(m) => m.scene.clone(),
        ShowBase::Scene(s) => (**s).clone(),
    };
    let mut textures = TextureLoader::new(&src, rest.textures.len());
    let mut overlay = Overlay {
        background: scene_spec.and_then(|s| s.background).map(|c| c.0),
        replace_lights: scene_spec.is_some_and(|s| s.replace_lights),
        ..Overlay::default()
    };

    // Materials: overrides of the base's by name, and new ones for the show's meshes.
    let used_by_meshes: Vec<&str> = parsed
        .mesh
        .iter()
        .map(|m| m.get_ref().material.get_ref().as_str())
        .collect();
    let mut new_material_index: HashMap<String, usize> = HashMap::new();
    let mut overridden: Vec<String> = Vec::new();
    for spec in &parsed.material {
        let spec = spec.get_ref();
        let name = spec.name.get_ref();
        if name.is_empty() {
            return Err(src.at(spec.name.span(), "a material needs a name"));
        }
        if overridden.contains(name) {
            return Err(src.at(
                spec.name.span(),
                format!("material `{name}` is overridden twice: merge the two"),
            ));
        }
        let matches: Vec<usize> = (0..rest.materials.len())
            .filter(|&i| rest.materials[i].name == *name)
            .collect();
        if matches.is_empty() {
            if !used_by_meshes.contains(&name.as_str()) {
                let names = rest
                    .materials
                    .iter()
                    .map(|m| m.name.as_str())
                    .filter(|n| !n.is_empty());
                return Err(src.at(
                    spec.name.span(),
                    format!(
                        "material `{name}` overrides no material of the base scene and no [[mesh]] uses it{}",
                        closest(name, names).map_or(String::new(), |c| format!("; did you mean `{c}`?"))
                    ),
                ));
            }
            if new_material_index.contains_key(name) {
                return Err(src.at(spec.name.span(), format!("material `{name}` is defined twice")));
            }
            let mut m = Material::coloured(Vec4::ONE);
            m.name = name.clone();
            apply_material(&src, &mut textures, spec, &mut m)?;
            new_material_index.insert(name.clone(), rest.materials.len() + overlay.materials.len());
            overlay.materials.push(m);
        } else {
            overridden.push(name.clone());
            for i in matches {
                let mut m = rest.materials[i].clone();
                apply_material(&src, &mut textures, spec, &mut m)?;
                overlay.replaced_materials.push((i, m));
            }
        }
    }

    // Extra meshes.
    for spec in &parsed.mesh {
        let span = spec.span();
        let spec = spec.get_ref();
        let material_name = spec.material.get_ref();
        let material = match new_material_index.get(material_name) {
            Some(&i) => i,
            None => match rest.materials.iter().position(|m| m.name == *material_name) {
                Some(i) => i,
                None => {
                    let names = rest
                        .materials
                        .iter()
                        .map(|m| m.name.as_str())
                        .chain(new_material_index.keys().map(String::as_str))
                        .filter(|n| !n.is_empty());
                    return Err(src.at(
                        spec.material.span(),
                        format!(
                            "no material `{material_name}`: define it with [[material]] name = \"{material_name}\"{}",
                            closest(material_name, names).map_or(String::new(), |c| format!(", or did you mean `{c}`?"))
                        ),
                    ));
                }
            },
        };
        let label = spec
            .name
            .clone()
            .unwrap_or_else(|| format!("{:?}", spec.shape).to_lowercase());
        let size = spec.size.unwrap_or(1.0);
        if !(size.is_finite() && size > 0.0) {
            return Err(src.at(span, format!("mesh `{label}`: size must be positive, got {size}")));
        }
        let mesh = match spec.shape {
            ShapeSpec::Quad => Mesh::plane(size, spec.uv_repeat.unwrap_or(1.0)),
            ShapeSpec::Box => Mesh::cube(size),
            ShapeSpec::Sphere => Mesh::sphere(size, 64, 32),
        };
        if spec.uv_repeat.is_some() && spec.shape != ShapeSpec::Quad {
            return Err(src.at(span, format!("mesh `{label}`: uv_repeat applies to quads only")));
        }
        let r = spec.rotation.unwrap_or([0.0; 3]).map(f32::to_radians);
        let transform = Mat4::from_scale_rotation_translation(
            Vec3::from(spec.scale.unwrap_or([1.0; 3])),
            Quat::from_euler(EulerRot::ZYX, r[2], r[1], r[0]),
            Vec3::from(spec.position.unwrap_or([0.0; 3])),
        );
        if !transform.is_finite() || transform.determinant().abs() < 1e-12 {
            return Err(src.at(
                span,
                format!("mesh `{label}`: its scale, rotation or position make no usable transform"),
            ));
        }
        overlay.objects.push(Object {
            mesh: rest.meshes.len() + overlay.meshes.len(),
            material,
            transform,
        });
        overlay.meshes.push(mesh);
    }

    // Lights: added to the base's (whose default headlight and sky give way to them).
    for spec in &parsed.light {
        let light = light(spec.get_ref()).map_err(|m| src.at(spec.span(), m))?;
        light.validate().map_err(|e| src.at(spec.span(), e.to_string()))?;
        overlay.lights.push(light);
    }
    let headlight = match &base {
        ShowBase::Model(m) => m.headlight(),
        ShowBase::Scene(_) => None,
    };
    if !overlay.lights.is_empty() && !overlay.replace_lights {
        overlay.drop_light = headlight;
    }
    if overlay.lights.is_empty() && !overlay.replace_lights {
        overlay.headlight = headlight;
    }

    if let Some(spec) = &parsed.fog {
        let fog = fog(spec.get_ref()).map_err(|m| src.at(spec.span(), m))?;
        fog.validate().map_err(|e| src.at(spec.span(), e.to_string()))?;
        overlay.fog = Some(fog);
    }
    for (i, spec) in parsed.mirror.iter().enumerate() {
        let mirror = mirror(spec.get_ref(), i).map_err(|m| src.at(spec.span(), m))?;
        mirror
            .validate()
            .map_err(|e| src.at(spec.span(), e.to_string()))?;
        overlay.mirrors.push(mirror);
    }
    if let Some(r) = &parsed.reflections {
        let default = if rest.mirrors.is_empty() {
            Reflections::default()
        } else {
            rest.reflections
        };
        overlay.reflections = Some(Reflections {
            depth: r.depth.unwrap_or(default.depth),
            max_views: r.max_views.unwrap_or(default.max_views),
            cheap_shading: r.cheap_shading.unwrap_or(default.cheap_shading),
        });
    }
    if let Some(spec) = &parsed.environment {
        overlay.environment = Some(environment(&src, &mut textures, spec)?);
    }
    overlay.textures = textures.into_textures();

    let mut show = Show {
        path: file.to_path_buf(),
        base,
        animation,
        cameras: Vec::new(),
        views: Vec::new(),
        output: output(&src, parsed.output.as_ref())?,
        bounds: (Vec3::ZERO, Vec3::ZERO),
        up: UpAxis::Y,
        overlay,
    };
    // Check the whole scene once, at rest.
    let posed = show.base_pose(0.0, None);
    if let Err(source) = posed.validate() {
        // A material's problem is placed at the [[material]] that set it.
        if let lightshow::scene::SceneError::Material { material, .. } = &source
            && let Some(spec) = parsed
                .material
                .iter()
                .find(|m| *material == format!("material `{}`", m.get_ref().name.get_ref()))
        {
            return Err(src.at(spec.get_ref().name.span(), source.to_string()));
        }
        if let (lightshow::scene::SceneError::Environment(_), Some(spec)) = (&source, &parsed.environment) {
            return Err(src.at(spec.span(), source.to_string()));
        }
        return Err(ShowError::Scene {
            file: file.to_path_buf(),
            source,
        });
    }
    show.bounds = match &show.base {
        ShowBase::Model(m) => union(m.bounds, scene_bounds(&posed, rest.objects.len())),
        ShowBase::Scene(_) => union(scene_bounds(&posed, 0), scene_bounds(&posed, usize::MAX)),
    };
    for spec in &parsed.camera {
        let camera =
            camera(spec.get_ref(), show.bounds, &posed.camera).map_err(|m| src.at(spec.span(), m))?;
        let name = spec.get_ref().name.clone();
        let model_cameras = match &show.base {
            ShowBase::Model(m) => m.camera_names().iter().map(|n| n.to_string()).collect(),
            ShowBase::Scene(_) => Vec::new(),
        };
        if show.cameras.iter().any(|c| c.name == name) || model_cameras.contains(&name) {
            return Err(src.at(
                spec.span(),
                format!("camera `{name}` is defined twice (the model's cameras count)"),
            ));
        }
        if name.is_empty() || name.parse::<usize>().is_ok() {
            return Err(src.at(
                spec.span(),
                format!("camera name `{name}`: use a name, not a number (numbers pick cameras by index)"),
            ));
        }
        show.cameras.push(ShowCamera { name, camera });
    }
    for spec in &parsed.view {
        let view = spec.get_ref();
        show.views.push(match (&view.camera, view.orbit) {
            (Some(name), None) => show
                .find_camera(name.get_ref())
                .map_err(|m| src.at(name.span(), m))?,
            (None, Some([yaw, pitch, distance])) => {
                if ![yaw, pitch, distance].iter().all(|v| v.is_finite()) || distance <= 0.0 {
                    return Err(src.at(
                        spec.span(),
                        "orbit takes finite [yaw, pitch, distance], distance > 0",
                    ));
                }
                ShowView::Orbit { yaw, pitch, distance }
            }
            _ => {
                return Err(src.at(
                    spec.span(),
                    "a view names a `camera` or gives an `orbit`, one of the two",
                ));
            }
        });
    }
    Ok(show)
}

fn load_base(src: &Source<'_>, spec: Option<&SceneSpec>) -> Result<(ShowBase, Option<usize>), ShowError> {
    let model = spec.and_then(|s| s.model.as_ref());
    let builtin = spec.and_then(|s| s.builtin.as_ref());
    let animation = spec.and_then(|s| s.animation.as_ref());
    match (model, builtin) {
        (Some(_), Some(b)) => Err(src.at(b.span(), "give `model` or `builtin`, not both")),
        (Some(path), None) => {
            let full = src.path("model", path.get_ref(), path.span())?;
            let model =
                GltfModel::load_with(&full, src.options).map_err(|e| src.at(path.span(), e.to_string()))?;
            let animation = match animation {
                Some(a) if *a.get_ref() >= model.animations.len() => {
                    return Err(src.at(
                        a.span(),
                        format!(
                            "animation {}: {} has {} animation(s)",
                            a.get_ref(),
                            path.get_ref(),
                            model.animations.len()
                        ),
                    ));
                }
                Some(a) => Some(*a.get_ref()),
                None => (!model.animations.is_empty()).then_some(0),
            };
            Ok((ShowBase::Model(Box::new(model)), animation))
        }
        (None, builtin) => {
            if let Some(a) = animation {
                return Err(src.at(a.span(), "`animation` needs a `model`"));
            }
            let scene = match builtin.map_or(Builtin::Showcase, |b| *b.get_ref()) {
                Builtin::Showcase => lightshow::showcase::default_scene(),
                Builtin::Empty => empty_scene(),
            };
            Ok((ShowBase::Scene(Box::new(scene)), None))
        }
    }
}

/// An empty stage: nothing, no lights, a dark grey background.
fn empty_scene() -> Scene {
    Scene {
        background: [0.05, 0.05, 0.06, 1.0],
        ..Scene::with_camera(Camera {
            eye: Vec3::new(0.0, 1.0, 4.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 45f32.to_radians(),
            near: 0.05,
            far: 500.0,
            orthographic: None,
        })
    }
}

fn output(src: &Source<'_>, spec: Option<&OutputSpec>) -> Result<ShowOutput, ShowError> {
    let Some(spec) = spec else {
        return Ok(ShowOutput::default());
    };
    let size = |v: &Option<Spanned<u32>>| -> Result<Option<u32>, ShowError> {
        match v {
            Some(s) if *s.get_ref() == 0 => Err(src.at(s.span(), "width and height must be at least 1")),
            Some(s) => Ok(Some(*s.get_ref())),
            None => Ok(None),
        }
    };
    if let Some(t) = &spec.time
        && !t.get_ref().is_finite()
    {
        return Err(src.at(t.span(), "time must be a finite number of seconds"));
    }
    if let Some(a) = &spec.anisotropy
        && (a.get_ref().is_nan() || *a.get_ref() < 1.0)
    {
        return Err(src.at(a.span(), "anisotropy must be at least 1"));
    }
    Ok(ShowOutput {
        width: size(&spec.width)?,
        height: size(&spec.height)?,
        tonemap: spec.tonemap.map(|t| match t {
            TonemapSpec::None => Tonemap::None,
            TonemapSpec::Neutral => Tonemap::KhronosNeutral,
            TonemapSpec::Aces => Tonemap::Aces,
        }),
        time: spec.time.as_ref().map(|t| *t.get_ref()),
        transparent: spec.transparent,
        anisotropy: spec.anisotropy.as_ref().map(|a| *a.get_ref()),
    })
}

fn camera(spec: &CameraSpec, bounds: (Vec3, Vec3), base: &Camera) -> Result<Camera, String> {
    let mut camera = match (spec.eye, spec.target, spec.orbit) {
        (Some(eye), Some(target), None) => {
            let (eye, target) = (Vec3::from(eye), Vec3::from(target));
            Camera {
                eye,
                target,
                up: Vec3::Y,
                fov_y: 45f32.to_radians(),
                near: base.near.min(0.1),
                far: base.far.max(4.0 * (eye - target).length()),
                orthographic: None,
            }
        }
        (None, None, Some([yaw, pitch, distance])) => {
            if !(distance.is_finite() && distance > 0.0 && yaw.is_finite() && pitch.is_finite()) {
                return Err("orbit takes finite [yaw, pitch, distance], distance > 0".into());
            }
            orbit_camera(bounds.0, bounds.1, yaw, pitch, distance, UpAxis::Y)
        }
        _ => {
            return Err(format!(
                "camera `{}`: give `eye` and `target`, or `orbit` = [yaw, pitch, distance]",
                spec.name
            ));
        }
    };
    if let Some(up) = spec.up {
        camera.up = Vec3::from(up);
        if !camera.up.is_finite() {
            return Err(format!("camera `{}`: `up` must be finite", spec.name));
        }
    }
    if let Some(fov) = spec.fov {
        if !(fov > 0.0 && fov < 180.0) {
            return Err(format!(
                "camera `{}`: fov must be between 0 and 180 degrees",
                spec.name
            ));
        }
        camera.fov_y = fov.to_radians();
    }
    if let Some(h) = spec.ortho_height {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("camera `{}`: ortho_height must be positive", spec.name));
        }
        camera.orthographic = Some(h);
    }
    camera.near = spec.near.unwrap_or(camera.near);
    camera.far = spec.far.unwrap_or(camera.far);
    let forward = camera.target - camera.eye;
    if !(camera.eye.is_finite() && camera.target.is_finite() && forward.length() > 1e-6) {
        return Err(format!(
            "camera `{}`: the eye must differ from the target",
            spec.name
        ));
    }
    if camera.up.cross(forward).length() < 1e-6 * forward.length() {
        return Err(format!(
            "camera `{}`: `up` is along the view direction; give another `up`",
            spec.name
        ));
    }
    if !(camera.near > 0.0 && camera.far > camera.near && camera.far.is_finite()) {
        return Err(format!("camera `{}`: needs 0 < near < far", spec.name));
    }
    Ok(camera)
}
/// Bounds of the objects from `first` on, at their transforms (empty: a unit box).
pub(super) fn scene_bounds(scene: &Scene, first: usize) -> (Vec3, Vec3) {
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for object in &scene.objects[first.min(scene.objects.len())..] {
        for v in &scene.meshes[object.mesh].vertices {
            let p = object.transform.transform_point3(v.position);
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if lo.x > hi.x {
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY))
    } else {
        (lo, hi)
    }
}

pub(super) fn union(a: (Vec3, Vec3), b: (Vec3, Vec3)) -> (Vec3, Vec3) {
    let (lo, hi) = (a.0.min(b.0), a.1.max(b.1));
    if lo.x > hi.x {
        (Vec3::splat(-1.0), Vec3::splat(1.0))
    } else {
        (lo, hi)
    }
}
