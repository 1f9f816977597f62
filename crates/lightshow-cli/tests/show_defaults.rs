//! Every default `docs/show-file.md` states is the one a show gets when it leaves the key out.
//! The test reads the document: each table row that states a default (and each table of the
//! `[scene]` and `[output]` sections, whose every row has one) must be matched by a check
//! below, the check's phrase must stand in that row as written, and the numbers in the phrase
//! must be the loaded values. A default changed in the code without the document, or in the
//! document without the code, fails; so does a newly documented default without a check.

mod bin_support;

use std::path::{Path, PathBuf};

use glam::Vec3;
use lightshow::scene::{LightKind, Tonemap};
use lightshow_show::{Show, ShowBase};

fn doc() -> String {
    std::fs::read_to_string(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("docs/show-file.md"),
    )
    .unwrap()
}

/// Table rows of the document, as (section heading, first cell, whole row).
fn rows(doc: &str) -> Vec<(String, String, String)> {
    let mut section = String::new();
    let mut out = Vec::new();
    for line in doc.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            section = h.to_string();
        } else if line.starts_with("| `") {
            let key = line.split('|').nth(1).unwrap_or("").trim().to_string();
            out.push((section.clone(), key, line.to_string()));
        }
    }
    out
}

/// The numbers written in `text`, in order (`[1, 0, 0]`, `1280 × 720`, `0.5`).
fn numbers(text: &str) -> Vec<f32> {
    let mut out = Vec::new();
    let mut current = String::new();
    for c in text.chars().chain(std::iter::once(' ')) {
        if c.is_ascii_digit() || (c == '.' && !current.is_empty()) {
            current.push(c);
        } else if !current.is_empty() {
            out.push(current.trim_end_matches('.').parse().unwrap());
            current.clear();
        }
    }
    out
}

/// A show of `text` as if it stood in `tests/data/gltf/` (where its model paths point).
fn show(text: &str) -> Show {
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("tests/data/gltf/defaults.toml");
    Show::parse(text, &path).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: &[f32], b: &[f32]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
}

/// One documented default: where it is, the words that state it, and whether what a show
/// loads agrees with the numbers in those words.
struct Check {
    section: &'static str,
    key: &'static str,
    phrase: &'static str,
    holds: fn(&[f32]) -> Result<(), String>,
}

fn expect(got: &[f32], want: &[f32], what: &str) -> Result<(), String> {
    if close(got, want) {
        Ok(())
    } else {
        Err(format!("{what}: loaded {got:?}, documented {want:?}"))
    }
}

const LIGHT: &str = "[scene]\nbuiltin = \"empty\"\n[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n";
const FOG: &str = "[scene]\nbuiltin = \"empty\"\n[fog]\nmode = \"exp\"\ndensity = 0.1\n[fog.height]\ndensity = 1\nfalloff = 1\n";
const CAMERA: &str = "[[camera]]\nname = \"c\"\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n";
const MATERIAL: &str =
    "[[mesh]]\nshape = \"box\"\nmaterial = \"m\"\n[[material]]\nname = \"m\"\nalpha = \"mask\"\n";

fn checks() -> Vec<Check> {
    vec![
        Check {
            section: "`[scene]`",
            key: "`model`",
            phrase: "| — |",
            holds: |_| match show("").base {
                ShowBase::Scene(_) => Ok(()),
                ShowBase::Model(_) => Err("a show without `model` loaded a model".into()),
            },
        },
        Check {
            section: "`[scene]`",
            key: "`builtin`",
            phrase: "`\"showcase\"` | a built-in",
            holds: |_| {
                let objects = show("").pose(0.0).objects.len();
                let showcase = lightshow::showcase::default_scene().objects.len();
                (objects == showcase)
                    .then_some(())
                    .ok_or(format!("{objects} objects where the showcase has {showcase}"))
            },
        },
        Check {
            section: "`[scene]`",
            key: "`animation`",
            phrase: "0 when the model has animations",
            holds: |n| {
                let s = show("[scene]\nmodel = \"AnimatedCube/glTF/AnimatedCube.gltf\"\n");
                expect(&[s.animation.map_or(-1.0, |a| a as f32)], n, "animation")?;
                let still = show("[scene]\nmodel = \"Box/glTF-Binary/Box.glb\"\n");
                still
                    .animation
                    .is_none()
                    .then_some(())
                    .ok_or("a model without animations got one".into())
            },
        },
        Check {
            section: "`[scene]`",
            key: "`replace_lights`",
            phrase: "| false |",
            holds: |_| {
                let base = lightshow::showcase::default_scene().lights.len();
                let lights = show("[[light]]\ntype = \"ambient\"\n").pose(0.0).lights.len();
                (lights == base + 1)
                    .then_some(())
                    .ok_or(format!("{lights} lights, not the {base} kept + 1"))
            },
        },
        Check {
            section: "`[scene]`",
            key: "`background`",
            phrase: "the base scene's",
            holds: |_| {
                let got = show("").pose(0.0).background;
                let base = lightshow::showcase::default_scene().background;
                expect(&got, &base, "background")
            },
        },
        Check {
            section: "`[output]`",
            key: "`width`, `height`",
            phrase: "1280 × 720",
            holds: |n| {
                let (w, h) = rendered_size(&[]);
                expect(&[w as f32, h as f32], n, "image size")
            },
        },
        Check {
            section: "`[output]`",
            key: "`tonemap`",
            phrase: "the scene's (glTF: neutral; built-in: none)",
            holds: |_| {
                let built_in = show("").pose(0.0).tonemap;
                let gltf = show("[scene]\nmodel = \"Box/glTF-Binary/Box.glb\"\n")
                    .pose(0.0)
                    .tonemap;
                (built_in == Tonemap::None && gltf == Tonemap::KhronosNeutral)
                    .then_some(())
                    .ok_or(format!("built-in {built_in:?}, glTF {gltf:?}"))
            },
        },
        Check {
            section: "`[output]`",
            key: "`time`",
            phrase: "| 0 |",
            holds: |n| expect(&[show("").output.time.unwrap_or(0.0)], n, "time"),
        },
        Check {
            section: "`[output]`",
            key: "`transparent`",
            phrase: "| false |",
            holds: |_| {
                let (_, _, alpha) = rendered(&["--width", "8", "--height", "8"]);
                (alpha == 255)
                    .then_some(())
                    .ok_or(format!("corner alpha {alpha}: transparent by default"))
            },
        },
        Check {
            section: "`[output]`",
            key: "`anisotropy`",
            phrase: "16, or 1 on a driver",
            holds: |n| {
                // The device's default is what the CLI uses: `lightshow info` says it.
                let info = bin_support::lightshow(&["info"], &[]);
                let text = String::from_utf8_lossy(&info.stdout).into_owned();
                let line = text
                    .lines()
                    .find(|l| l.contains("default anisotropy"))
                    .unwrap_or_default();
                let value = numbers(line.split(':').nth(1).unwrap_or(""));
                let first = value.first().copied().unwrap_or(-1.0);
                let worse = line.contains("worse than trilinear");
                let want = if worse { n[1] } else { n[0] };
                expect(&[first], &[want], "default anisotropy")
            },
        },
        Check {
            section: "`[[camera]]`: named cameras",
            key: "`up`",
            phrase: "default `[0, 1, 0]`",
            holds: |n| expect(&show(CAMERA).cameras[0].camera.up.to_array(), n, "up"),
        },
        Check {
            section: "`[[camera]]`: named cameras",
            key: "`fov`",
            phrase: "default 45",
            holds: |n| expect(&[show(CAMERA).cameras[0].camera.fov_y.to_degrees()], n, "fov"),
        },
        Check {
            section: "`[[camera]]`: named cameras",
            key: "`near`, `far`",
            phrase: "defaults from the scene",
            holds: |_| {
                let c = show(CAMERA).cameras[0].camera;
                (c.near > 0.0 && c.far > 5.0)
                    .then_some(())
                    .ok_or(format!("near {} far {}", c.near, c.far))
            },
        },
        Check {
            section: "`[[light]]`: the chapter's lights",
            key: "`colour`",
            phrase: "default white",
            holds: |_| {
                expect(
                    &show(LIGHT).pose(0.0).lights[0].colour.to_array(),
                    &[1.0; 3],
                    "colour",
                )
            },
        },
        Check {
            section: "`[[light]]`: the chapter's lights",
            key: "`intensity`",
            phrase: "multiplies the colour, default 1",
            holds: |n| expect(&[show(LIGHT).pose(0.0).lights[0].colour.x], n, "intensity"),
        },
        Check {
            section: "`[[light]]`: the chapter's lights",
            key: "`attenuation`",
            phrase: "default `[1, 0, 0]`",
            holds: |n| match show(LIGHT).pose(0.0).lights[0].kind {
                LightKind::Point { attenuation: a, .. } => expect(
                    &[a.constant, a.linear, a.quadratic],
                    &n[n.len() - 3..],
                    "attenuation",
                ),
                other => Err(format!("{other:?}")),
            },
        },
        Check {
            section: "`[[light]]`: the chapter's lights",
            key: "`range`",
            phrase: "none by default",
            holds: |_| {
                let r = show(LIGHT).pose(0.0).lights[0].range;
                r.is_none().then_some(()).ok_or(format!("range {r:?}"))
            },
        },
        Check {
            section: "`[fog]`",
            key: "`colour`",
            phrase: "default mid grey, linear `[0.5, 0.5, 0.5]`",
            holds: |n| expect(&show(FOG).pose(0.0).fog.colour.to_array(), n, "fog colour"),
        },
        Check {
            section: "`[fog]`",
            key: "`distance`",
            phrase: "eye distance (default)",
            holds: |_| {
                let d = show(FOG).pose(0.0).fog.distance;
                (d == lightshow::scene::FogDistance::Radial)
                    .then_some(())
                    .ok_or(format!("{d:?}"))
            },
        },
        Check {
            section: "`[fog]`",
            key: "`[fog.height]`",
            phrase: "`base` (default 0)",
            holds: |n| {
                expect(
                    &[show(FOG).pose(0.0).fog.height.unwrap().base],
                    &n[..1],
                    "height base",
                )
            },
        },
        Check {
            section: "`[[material]]`: overrides and new materials",
            key: "`texture`",
            phrase: "(sRGB by default)",
            holds: |_| {
                let s = show(&format!(
                    "{MATERIAL}texture = \"AnimatedCube/glTF/AnimatedCube_BaseColor.png\"\n"
                ));
                let scene = s.pose(0.0);
                let t = scene
                    .textures
                    .iter()
                    .find(|t| t.name == "AnimatedCube_BaseColor.png")
                    .unwrap();
                (t.encoding == lightshow::scene::TextureEncoding::Srgb)
                    .then_some(())
                    .ok_or(format!("{:?}", t.encoding))
            },
        },
        Check {
            section: "`[[material]]`: overrides and new materials",
            key: "`alpha`",
            phrase: "(default 0.5)",
            holds: |n| {
                let s = show(MATERIAL);
                let scene = s.pose(0.0);
                let m = scene.materials.iter().find(|m| m.name == "m").unwrap();
                match m.alpha {
                    lightshow::scene::AlphaMode::Mask(c) => expect(&[c], n, "alpha_cutoff"),
                    other => Err(format!("{other:?}")),
                }
            },
        },
        Check {
            section: "`[[mesh]]`: extra meshes",
            key: "`size`",
            phrase: "(default 1)",
            holds: |n| {
                let s = show("[[mesh]]\nshape = \"box\"\nmaterial = \"m\"\n[[material]]\nname = \"m\"\n");
                let scene = s.pose(0.0);
                let mesh = &scene.meshes[scene.objects.last().unwrap().mesh];
                let (lo, hi) = mesh
                    .vertices
                    .iter()
                    .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), v| {
                        (lo.min(v.position), hi.max(v.position))
                    });
                expect(&[(hi - lo).x], n, "box side")
            },
        },
    ]
}

/// Renders the showcase through the binary with `args` and no size flags unless given; its
/// PNG's size and top-left alpha.
fn rendered(args: &[&str]) -> (u32, u32, u8) {
    let dir = bin_support::scratch("defaults");
    let out: PathBuf = dir.join("d.png");
    let mut all = vec!["render", "-o", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let output = bin_support::lightshow(&all, &[]);
    assert!(output.status.success(), "{}", bin_support::stderr(&output));
    let image = image::open(&out).unwrap().to_rgba8();
    std::fs::remove_dir_all(dir).unwrap();
    (image.width(), image.height(), image.get_pixel(0, 0).0[3])
}

fn rendered_size(args: &[&str]) -> (u32, u32) {
    let (w, h, _) = rendered(args);
    (w, h)
}

#[test]
fn every_documented_default_is_the_loaded_one() {
    let doc = doc();
    let rows = rows(&doc);
    let checks = checks();
    let mut problems = Vec::new();
    for check in &checks {
        let row = rows
            .iter()
            .find(|(section, key, _)| section.starts_with(check.section) && key == check.key);
        let Some((_, _, row)) = row else {
            problems.push(format!(
                "{} {}: no such row in docs/show-file.md",
                check.section, check.key
            ));
            continue;
        };
        if !row.contains(check.phrase) {
            problems.push(format!(
                "{} {}: the row no longer says `{}`: {row}",
                check.section, check.key, check.phrase
            ));
            continue;
        }
        if let Err(e) = (check.holds)(&numbers(check.phrase)) {
            problems.push(format!("{} {}: {e}", check.section, check.key));
        }
    }
    // Every row that states a default has its check.
    for (section, key, row) in &rows {
        let states_default = row.to_lowercase().contains("default")
            || section.starts_with("`[scene]`")
            || section.starts_with("`[output]`");
        let checked = checks
            .iter()
            .any(|c| section.starts_with(c.section) && key == c.key);
        if states_default && !checked {
            problems.push(format!(
                "{section} {key}: a documented default with no check: {row}"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_number_reader_reads_what_the_document_writes() {
    assert_eq!(numbers("default `[1, 0, 0]`"), vec![1.0, 0.0, 0.0]);
    assert_eq!(numbers("1280 × 720"), vec![1280.0, 720.0]);
    assert_eq!(numbers("(default 0.5)"), vec![0.5]);
    assert_eq!(numbers("linear `[0.5, 0.5, 0.5]`."), vec![0.5, 0.5, 0.5]);
}
