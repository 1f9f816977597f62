//! Show-file parsing: every section, good and bad, with the error's line and column.

use std::path::Path;

use glam::Vec3;

use super::*;
use lightshow::scene::{CombineOp, EnvironmentSource, FogMode, LightKind, ShadingModel, SpotFalloff};

const BOX: &str = "tests/data/gltf/Box/glTF-Binary/Box.glb";

/// The shows parsed here sit at the workspace's root, so their relative paths (`tests/data/…`,
/// `examples/shows/…`) name the repository's files.
const SHOW: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../show.toml");

fn show(text: &str) -> Show {
    Show::parse(text, Path::new(SHOW)).unwrap_or_else(|e| panic!("{e}"))
}

/// The error's line, column and message.
fn error(text: &str) -> (usize, usize, String) {
    match Show::parse(text, Path::new(SHOW)) {
        Ok(_) => panic!("parsed, but should not:\n{text}"),
        Err(ShowError::At {
            line,
            column,
            message,
            file,
        }) => {
            assert_eq!(file, Path::new(SHOW));
            (line, column, message)
        }
        Err(e) => panic!("not a placed error: {e}"),
    }
}

fn assert_error(text: &str, line: usize, column: usize, needles: &[&str]) {
    let (l, c, message) = error(text);
    assert_eq!((l, c), (line, column), "{message}");
    for n in needles {
        assert!(message.contains(n), "`{n}` not in: {message}");
    }
}

#[test]
fn an_empty_show_is_the_showcase() {
    let s = show("");
    let scene = s.pose(0.0);
    assert_eq!(scene, lightshow::showcase::default_scene());
    assert!(s.views.is_empty() && s.cameras.is_empty());
}

#[test]
fn scene_section_loads_a_model_or_a_builtin() {
    let s = show(&format!(
        "[scene]\nmodel = \"{BOX}\"\nbackground = [0.1, 0.2, 0.3]\n"
    ));
    let scene = s.pose(0.0);
    assert_eq!(scene.background, [0.1, 0.2, 0.3, 1.0]);
    assert!(matches!(s.base, ShowBase::Model(_)));
    let empty = show("[scene]\nbuiltin = \"empty\"\n");
    assert!(empty.pose(0.0).objects.is_empty());
    assert_error(
        "[scene]\nbuiltin = \"showcse\"\n",
        2,
        11,
        &["unknown variant `showcse`", "did you mean `showcase`?"],
    );
    assert_error(
        &format!("[scene]\nmodel = \"{BOX}\"\nbuiltin = \"empty\"\n"),
        3,
        11,
        &["not both"],
    );
    assert_error("[scene]\nmodel = \"missing.glb\"\n", 2, 9, &["missing.glb"]);
    assert_error(
        &format!("[scene]\nmodel = \"{BOX}\"\nanimation = 2\n"),
        3,
        13,
        &["0 animation(s)"],
    );
    assert_error(
        "[scene]\nmodle = \"x.glb\"\n",
        2,
        1,
        &["unknown field `modle`", "did you mean `model`?"],
    );
}

#[test]
fn output_section() {
    let s = show("[output]\nwidth = 320\nheight = 200\ntonemap = \"aces\"\ntime = 1.5\ntransparent = true\n");
    assert_eq!(s.output.width, Some(320));
    assert_eq!(s.output.tonemap, Some(Tonemap::Aces));
    assert_eq!(s.output.time, Some(1.5));
    assert_eq!(s.output.transparent, Some(true));
    assert_error("[output]\nwidth = 0\n", 2, 9, &["at least 1"]);
    assert_error("[output]\nwidth = \"wide\"\n", 2, 9, &["invalid type", "u32"]);
    assert_error(
        "[output]\ntonemap = \"nuetral\"\n",
        2,
        11,
        &["unknown variant", "did you mean `neutral`?"],
    );
    assert_error("[output]\nwidht = 3\n", 2, 1, &["did you mean `width`?"]);
}

#[test]
fn cameras_and_views() {
    let s = show(&format!(
        "[scene]\nmodel = \"{BOX}\"\n\
         [[camera]]\nname = \"front\"\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nfov = 30\n\
         [[camera]]\nname = \"side\"\norbit = [90, 0, 3]\n\
         [[view]]\ncamera = \"side\"\n[[view]]\norbit = [0, 45, 2]\n[[view]]\ncamera = \"front\"\n"
    ));
    assert_eq!(s.cameras.len(), 2);
    assert_eq!(
        s.views,
        vec![
            ShowView::Camera(1),
            ShowView::Orbit {
                yaw: 0.0,
                pitch: 45.0,
                distance: 2.0
            },
            ShowView::Camera(0)
        ]
    );
    let side = s.pose_view(0.0, s.views[0]).camera;
    let (lo, hi) = s.bounds;
    let radius = (hi - lo).length() / 2.0;
    let centre = (lo + hi) / 2.0;
    // Yaw 90° looks from +X, three bounding radii out.
    assert!(
        (side.eye - (centre + Vec3::X * 3.0 * radius)).length() < 1e-4,
        "{side:?}"
    );
    assert_eq!(s.pose(0.0).camera, s.cameras[1].camera, "the first view's camera");
    assert!((s.cameras[0].camera.fov_y - 30f32.to_radians()).abs() < 1e-6);
    assert_eq!(s.find_camera("1"), Ok(ShowView::Camera(1)));
    assert!(
        s.find_camera("sied")
            .unwrap_err()
            .contains("did you mean `side`?")
    );
    assert_error(
        "[[camera]]\nname = \"a\"\neye = [0, 0, 5]\ntarget = [0, 0, 5]\n[[view]]\ncamera = \"a\"\n",
        1,
        1,
        &["eye must differ"],
    );
    assert_error(
        "[[camera]]\nname = \"front\"\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n[[view]]\ncamera = \"frnot\"\n",
        6,
        10,
        &["no camera `frnot`", "did you mean `front`?"],
    );
    assert_error("[[view]]\norbit = [0, 0]\n", 2, 9, &["invalid length 2"]);
    assert_error(
        "[[camera]]\nname = \"a\"\neye = [0, 0, 1]\n",
        1,
        1,
        &["give `eye` and `target`"],
    );
    assert_error(
        "[[camera]]\nname = \"2\"\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n",
        1,
        1,
        &["not a number"],
    );
    assert_error(
        "[[camera]]\nname = \"a\"\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, nan, 0]\n",
        // At the number itself, not only its table.
        5,
        10,
        &["`nan`", "finite"],
    );
}

#[test]
fn lights_of_the_four_types() {
    let s = show(
        "[scene]\nbuiltin = \"empty\"\n\
         [[light]]\ntype = \"ambient\"\ncolour = [0.1, 0.1, 0.1]\n\
         [[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [0, 1, 0]\nintensity = 2\n\
         [[light]]\ntype = \"point\"\nposition = [1, 2, 3]\nattenuation = [1, 0.5, 0.25]\n\
         [[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\ncone = [10, 20]\n\
         [[light]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\nspot_exponent = 12\n",
    );
    let lights = s.pose(0.0).lights;
    assert_eq!(lights.len(), 5);
    assert_eq!(lights[1].colour, Vec3::splat(2.0));
    assert!(
        matches!(lights[2].kind, LightKind::Point { attenuation, .. } if attenuation.linear == 0.5 && attenuation.quadratic == 0.25)
    );
    assert!(
        matches!(lights[3].kind, LightKind::Spot { falloff: SpotFalloff::Cone { outer, .. }, .. } if (outer - 20f32.to_radians()).abs() < 1e-6)
    );
    assert!(matches!(lights[4].kind, LightKind::Spot { falloff: SpotFalloff::Exponent(e), .. } if e == 12.0));
    assert_error(
        "[[light]]\ntype = \"pont\"\nposition = [0, 0, 0]\n",
        2,
        8,
        &["unknown variant `pont`", "did you mean `point`?"],
    );
    assert_error("[[light]]\ntype = \"point\"\n", 1, 1, &["needs `position`"]);
    assert_error(
        "\n[[light]]\ntype = \"directional\"\ndirection = [0, 1, 0]\nposition = [1, 1, 1]\n",
        2,
        1,
        &["has no `position`"],
    );
    assert_error(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [0, 0, 0]\n",
        1,
        1,
        &["attenuation"],
    );
    assert_error(
        "[[light]]\ntype = \"spot\"\nposition = [0, 0, 0]\ndirection = [0, -1, 0]\n",
        1,
        1,
        &["spot_exponent"],
    );
    assert_error(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\ncolor = [1, 1, 1]\n",
        4,
        1,
        &["did you mean `colour`?"],
    );
}

#[test]
fn a_models_default_headlight_gives_way_to_the_shows_lights() {
    let base = show(&format!("[scene]\nmodel = \"{BOX}\"\n"))
        .pose(0.0)
        .lights
        .len();
    let s = show(&format!(
        "[scene]\nmodel = \"{BOX}\"\n[[light]]\ntype = \"point\"\nposition = [0, 2, 0]\n"
    ));
    let lights = s.pose(0.0).lights;
    assert_eq!(lights.len(), base, "the headlight is replaced by the one light");
    assert!(matches!(lights[0].kind, LightKind::Point { .. }));
    let replaced = show("[scene]\nreplace_lights = true\n[[light]]\ntype = \"ambient\"\n");
    assert_eq!(replaced.pose(0.0).lights.len(), 1);
}

#[test]
fn fog_section() {
    let s = show(
        "[scene]\nbuiltin = \"empty\"\n[fog]\nmode = \"exp2\"\ndensity = 0.1\ncolour = \"#808080\"\ndistance = \"depth\"\n\
         [fog.height]\ndensity = 0.5\nfalloff = 2\ntop = 1\n\
         [[fog.volume]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ndensity = 0.3\n\
         [[fog.volume]]\ncentre = [0, 1, 0]\nradius = 0.5\ndensity = 0.3\n",
    );
    let fog = s.pose(0.0).fog;
    assert_eq!(fog.mode, FogMode::Exp2 { density: 0.1 });
    assert!((fog.colour.x - lightshow::reference::colour::srgb_to_linear(128.0 / 255.0)).abs() < 1e-6);
    assert_eq!(fog.volumes.len(), 2);
    assert!(fog.height.is_some());
    let linear = show("[fog]\nmode = \"linear\"\nstart = 1\nend = 10\n")
        .pose(0.0)
        .fog;
    assert_eq!(
        linear.mode,
        FogMode::Linear {
            start: 1.0,
            end: 10.0
        }
    );
    assert_error(
        "[fog]\nmode = \"linear\"\nstart = 1\n",
        1,
        1,
        &["needs `start` and `end`"],
    );
    assert_error("\n\n[fog]\nmode = \"exp\"\ndensity = -1\n", 3, 1, &["density"]);
    assert_error("[fog]\nmode = \"exp3\"\n", 2, 8, &["unknown variant `exp3`"]);
    assert_error(
        "[fog]\nmode = \"exp\"\ndensity = 0.1\n[[fog.volume]]\ndensity = 1\ncentre = [0, 0, 0]\n",
        1,
        1,
        &["a volume is a box"],
    );
    assert_error("[fog]\ncolour = \"#80808\"\n", 2, 10, &["a colour"]);
    assert_error("[fog]\ncolour = [1, 1]\n", 2, 10, &["invalid length 2"]);
}

#[test]
fn mirrors_and_reflections() {
    let s = show(
        "[scene]\nbuiltin = \"empty\"\n\
         [[mirror]]\nname = \"wall\"\ncentre = [0, 1, -2]\nnormal = [0, 0, 1]\nsize = [2, 1]\n\
         [[mirror]]\ncorners = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]\ntint = [1, 0.9, 0.9]\n\
         [reflections]\ndepth = 3\n",
    );
    let scene = s.pose(0.0);
    assert_eq!(scene.mirrors.len(), 2);
    assert!((scene.mirrors[0].normal() - Vec3::Z).length() < 1e-5);
    assert!((scene.mirrors[0].outline[1] - scene.mirrors[0].outline[0]).length() - 2.0 < 1e-5);
    assert_eq!(scene.reflections.depth, 3);
    assert_error(
        "[[mirror]]\ncentre = [0, 0, 0]\nnormal = [0, 0, 1]\n",
        1,
        1,
        &["size"],
    );
    assert_error(
        "[[mirror]]\ncorners = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\n",
        1,
        1,
        &["mirror `mirror 0`"],
    );
    assert_error("[reflections]\ndepht = 2\n", 2, 1, &["did you mean `depth`?"]);
}

#[test]
fn environment_section() {
    let s = show("[environment]\ncapture = [0, 1, 0]\nsize = 64\n");
    let env = s.pose(0.0).environment.unwrap();
    assert_eq!(env.size, 64);
    assert!(matches!(env.source, EnvironmentSource::Captured { .. }));
    let faces = show(
        "[environment]\nfaces = [\"examples/shows/textures/rug-weave.png\", \"examples/shows/textures/rug-weave.png\", \"examples/shows/textures/rug-weave.png\", \"examples/shows/textures/rug-weave.png\", \"examples/shows/textures/rug-weave.png\", \"examples/shows/textures/rug-weave.png\"]\n",
    );
    let EnvironmentSource::Faces(f) = faces.pose(0.0).environment.unwrap().source else {
        panic!("faces")
    };
    assert!(f.iter().all(|&i| i == f[0]), "one file is loaded once");
    assert_error(
        "\n[environment]\nfaces = [\"examples/shows/textures/sign-glow.png\", \"examples/shows/textures/sign-glow.png\", \"examples/shows/textures/sign-glow.png\", \"examples/shows/textures/sign-glow.png\", \"examples/shows/textures/sign-glow.png\", \"examples/shows/textures/sign-glow.png\"]\n",
        2,
        1,
        &["square"],
    );
    assert_error(
        "[environment]\nsize = 64\n",
        1,
        1,
        &["`faces`, `equirect` or `capture`"],
    );
    assert_error(
        "[environment]\ncapture = [0, 1, 0]\nsize = 100\n",
        1,
        1,
        &["power of two"],
    );
    assert_error(
        "[environment]\nequirect = \"nowhere.hdr\"\n",
        1,
        1,
        &["nowhere.hdr", "relative to the show file"],
    );
}

#[test]
fn materials_override_by_name_and_define_new_ones() {
    let s = show(
        "[[material]]\nname = \"chrome\"\nreflectivity = 0.5\nshading = \"blinn-phong\"\n\
         [[material]]\nname = \"tiles\"\ntexture = { checker = { size = 64, squares = 8, colours = [\"#ffffff\", \"#000000\"] }, filter = \"nearest\", mipmaps = \"none\" }\n\
         light_map = \"examples/shows/textures/sign-glow.png\"\nstages = [{ texture = \"examples/shows/textures/sign-glow.png\", op = \"add\" }]\nheight_map = { texture = \"examples/shows/textures/sign-glow.png\", strength = 2 }\n\
         specular = [0.5, 0.5, 0.5]\nshininess = 20\nmapping = \"affine\"\nior = 1.33\n\
         [[mesh]]\nshape = \"quad\"\nsize = 2\nuv_repeat = 4\nposition = [0, 0.01, 0]\nrotation = [0, 45, 0]\nmaterial = \"tiles\"\n",
    );
    let scene = s.pose(0.0);
    let base = lightshow::showcase::default_scene();
    let chrome = scene.materials.iter().find(|m| m.name == "chrome").unwrap();
    assert_eq!(chrome.reflectivity, 0.5);
    assert_eq!(chrome.shading, ShadingModel::BlinnPhong);
    let tiles = scene.materials.last().unwrap();
    assert_eq!(tiles.name, "tiles");
    assert_eq!(tiles.stages.len(), 2);
    assert_eq!(tiles.stages[0].op, CombineOp::Add);
    assert_eq!(
        (tiles.stages[1].op, tiles.stages[1].uv_set),
        (CombineOp::Modulate, 1)
    );
    assert!(tiles.normal_map.is_some() && tiles.ior == Some(1.33));
    assert_eq!(scene.objects.len(), base.objects.len() + 1);
    let object = scene.objects.last().unwrap();
    assert_eq!(object.material, scene.materials.len() - 1);
    assert_eq!(
        scene.textures[tiles.base_texture.unwrap()].sampler.mip_mode,
        lightshow::sampling::MipMode::None
    );
    assert_error(
        "\n[[material]]\nname = \"chrom\"\nreflectivity = 1\n",
        3,
        8,
        &["overrides no material", "did you mean `chrome`?"],
    );
    assert_error(
        "[[material]]\nname = \"chrome\"\nshading = \"phnog\"\n",
        3,
        11,
        &["unknown variant `phnog`", "did you mean `phong`?"],
    );
    assert_error(
        "[[material]]\nname = \"chrome\"\nstages = [{ texture = \"a.png\", op = \"modulte\" }]\n",
        3,
        37,
        &["did you mean `modulate`?"],
    );
    assert_error(
        "[[material]]\nname = \"chrome\"\ntexture = { fiel = \"a.png\" }\n",
        3,
        13,
        &["unknown field `fiel`", "did you mean `file`?"],
    );
    assert_error(
        "[[material]]\nname = \"chrome\"\ntexture = \"nope.png\"\n",
        2,
        8,
        &["texture nope.png"],
    );
    assert_error(
        "[[material]]\nname = \"chrome\"\nreflectivity = 3\n",
        2,
        8,
        &["reflectivity"],
    );
    assert_error(
        "[[mesh]]\nshape = \"box\"\nmaterial = \"glas\"\n",
        3,
        12,
        &["no material `glas`", "did you mean `glass`?"],
    );
    assert_error(
        "[[mesh]]\nshape = \"cube\"\nmaterial = \"glass\"\n",
        2,
        9,
        &["unknown variant `cube`", "`box`"],
    );
    assert_error(
        "[[material]]\nname = \"chrome\"\nreflectivity = 0.5\n[[material]]\nname = \"chrome\"\nior = 1.2\n",
        5,
        8,
        &["overridden twice"],
    );
}

#[test]
fn positions_count_characters_not_bytes() {
    assert_eq!(build::line_column("é\nab", 4), (2, 2));
    assert_eq!(build::line_column("ab", 1), (1, 2));
}

#[test]
fn one_file_is_one_texture_however_it_is_spelt() {
    let s = show(
        "[scene]\nbuiltin = \"empty\"\n\
         [[material]]\nname = \"a\"\ntexture = \"examples/shows/textures/rug-weave.png\"\n\
         [[material]]\nname = \"b\"\ntexture = { file = \"./examples/shows/textures/rug-weave.png\", encoding = \"srgb\" }\n\
         [[material]]\nname = \"c\"\ntexture = { file = \"examples/shows/textures/rug-weave.png\", filter = \"nearest\" }\n\
         [[mesh]]\nshape = \"box\"\nmaterial = \"a\"\n[[mesh]]\nshape = \"box\"\nmaterial = \"b\"\n[[mesh]]\nshape = \"box\"\nmaterial = \"c\"\n",
    );
    let scene = s.pose(0.0);
    let t: Vec<usize> = scene.materials.iter().map(|m| m.base_texture.unwrap()).collect();
    assert_eq!(
        t[0], t[1],
        "the same file and settings, spelt two ways, load twice"
    );
    assert_ne!(t[0], t[2], "another sampler is another texture");
    assert_eq!(scene.textures.len(), 2);
}

/// Lights: exactly the cap is accepted, one more is refused at the one too many.
#[test]
fn the_light_cap_is_exact() {
    let lights = |n: usize| {
        "[scene]\nbuiltin = \"empty\"\n".to_string() + &"[[light]]\ntype = \"ambient\"\n".repeat(n)
    };
    let cap = lightshow::scene::MAX_LIGHTS;
    assert!(Show::parse(&lights(cap), std::path::Path::new("cap.toml")).is_ok());
    let e = Show::parse(&lights(cap + 1), std::path::Path::new("cap.toml"))
        .unwrap_err()
        .to_string();
    // The first table past the cap: its line, after the [scene] table's two lines.
    assert!(
        e.contains(&format!("cap.toml:{}:1", 3 + 2 * cap)) && e.contains("at most 256"),
        "{e}"
    );
}

/// An animation index must be below the model's count: one animation means index 0 only.
#[test]
fn the_animation_index_is_below_the_count() {
    let cube = "tests/data/gltf/AnimatedCube/glTF/AnimatedCube.gltf";
    assert_eq!(
        show(&format!("[scene]\nmodel = \"{cube}\"\nanimation = 0\n")).animation,
        Some(0)
    );
    let (line, _, message) = error(&format!("[scene]\nmodel = \"{cube}\"\nanimation = 1\n"));
    assert_eq!(line, 3, "{message}");
    assert!(message.contains("1 animation(s)"), "{message}");
}

/// `[fog] distance` picks the distance the classic factor is taken over.
#[test]
fn fog_distance_depth_is_view_depth() {
    let fog = |d: &str| {
        show(&format!("[fog]\nmode = \"exp\"\ndensity = 0.1\n{d}"))
            .pose(0.0)
            .fog
            .distance
    };
    assert_eq!(
        fog("distance = \"depth\"\n"),
        lightshow::scene::FogDistance::ViewDepth
    );
    assert_eq!(
        fog("distance = \"radial\"\n"),
        lightshow::scene::FogDistance::Radial
    );
}

/// Columns count characters, not bytes: an error after non-ASCII text on its line.
#[test]
fn columns_count_characters() {
    assert_error(
        "[[material]]\nname = \"chrome\"\ntexture = { file = \"é.png\", fiel = 1 }\n",
        3,
        29,
        &["unknown field `fiel`"],
    );
}

/// The "did you mean" threshold: a third of the longer word's length, at least 2 edits.
/// (Found unguarded by a `cargo mutants` shard over src/show.)
#[test]
fn suggestions_come_within_a_third_of_the_word() {
    use super::closest;
    // 9 letters: 3 edits are near enough, 4 are not.
    assert_eq!(closest("abcdefghi", ["abcxyzghi"]), Some("abcxyzghi"));
    assert_eq!(closest("abcdefghi", ["abwxyzghi"]), None);
    assert_eq!(closest("abcdefghi", ["zzzzzzzzz"]), None);
    // Short words still allow 2.
    assert_eq!(closest("fov", ["fog"]), Some("fog"));
    assert_eq!(closest("ab", ["xy"]), Some("xy"));
    assert_eq!(closest("abc", ["xyz"]), None);
}

#[test]
fn an_environment_is_the_background_only_when_asked() {
    let capture = |extra: &str| {
        let s = show(&format!("[environment]\ncapture = [0, 1, 0]\n{extra}"));
        s.pose(0.0)
            .environment
            .expect("the show has an environment")
            .background
    };
    assert!(!capture(""));
    assert!(capture("background = true\n"));
    assert!(!capture("background = false\n"));
}
