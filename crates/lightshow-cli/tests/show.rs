//! Show files through the binary: every example show renders (with validation, and not to
//! a flat image), the showcase written as a show renders as the built-in one does, and the
//! flags that go with shows: `--camera`, `--transparent`, the show's own output settings.

mod bin_support;

use std::path::{Path, PathBuf};

use bin_support::{assert_empty, assert_fails_with, lightshow, scratch, stderr};

fn example(name: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("examples/shows")
        .join(name)
}

/// Renders with validation and reads the PNG back.
fn render(args: &[&str], output: &Path) -> image::RgbaImage {
    let mut all = vec!["--validate", "render", "-o", output.to_str().unwrap()];
    all.extend_from_slice(args);
    let run = lightshow(&all, &[]);
    assert!(run.status.success(), "lightshow {all:?} failed: {}", stderr(&run));
    image::open(output).expect("a PNG").to_rgba8()
}

/// The standard deviation of the image's luma, in codes: a flat image is near 0.
fn contrast(image: &image::RgbaImage) -> f64 {
    let luma: Vec<f64> = image
        .pixels()
        .map(|p| 0.299 * p.0[0] as f64 + 0.587 * p.0[1] as f64 + 0.114 * p.0[2] as f64)
        .collect();
    let mean = luma.iter().sum::<f64>() / luma.len() as f64;
    (luma.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luma.len() as f64).sqrt()
}

#[test]
fn every_example_show_renders() {
    let dir = scratch("show-examples");
    let mut shows: Vec<PathBuf> = std::fs::read_dir(example(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    shows.sort();
    assert!(shows.len() >= 12, "examples/shows holds {} shows", shows.len());
    for show in &shows {
        let name = show.file_stem().unwrap().to_string_lossy().into_owned();
        let template = dir.join(format!("{name}_{{view}}.png"));
        let run = lightshow(
            &[
                "--validate",
                "render",
                show.to_str().unwrap(),
                "-o",
                template.to_str().unwrap(),
                "--width",
                "96",
                "--height",
                "54",
            ],
            &[],
        );
        assert!(run.status.success(), "{name}: {}", stderr(&run));
        let first = image::open(dir.join(format!("{name}_0.png"))).unwrap().to_rgba8();
        assert_eq!(first.dimensions(), (96, 54));
        let c = contrast(&first);
        assert!(
            c > 8.0,
            "{name} renders almost flat (luma deviation {c:.1} codes)"
        );
    }
}

#[test]
fn the_showcase_show_renders_as_the_builtin_showcase() {
    let dir = scratch("show-showcase");
    let size = ["--width", "160", "--height", "90"];
    let builtin = render(&size, &dir.join("builtin.png"));
    let mut args = vec![example("showcase.toml").to_str().unwrap().to_string()];
    args.extend(size.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let show = render(&args, &dir.join("show.png"));
    let differing = builtin
        .pixels()
        .zip(show.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(
        differing, 0,
        "{differing} pixels differ from the built-in showcase"
    );
}

#[test]
fn the_shows_output_settings_apply_and_flags_override_them() {
    let dir = scratch("show-output");
    let show = dir.join("small.toml");
    std::fs::write(
        &show,
        "[scene]\nbuiltin = \"showcase\"\n[output]\nwidth = 40\nheight = 30\ntime = 2.0\n",
    )
    .unwrap();
    let own = render(&[show.to_str().unwrap()], &dir.join("own.png"));
    assert_eq!(own.dimensions(), (40, 30));
    let flagged = render(&[show.to_str().unwrap(), "--width", "50"], &dir.join("flag.png"));
    assert_eq!(flagged.dimensions(), (50, 30));
    // The show's time moves the drifting fog; --time 2 on the built-in gives the same image.
    let builtin = render(
        &["--width", "40", "--height", "30", "--time", "2"],
        &dir.join("b.png"),
    );
    assert!(own == builtin, "the show's time is not the frame's time");
}

#[test]
fn camera_flag_picks_a_camera_by_name_or_index() {
    let dir = scratch("show-camera");
    let show = example("gltf-effects.toml");
    let s = show.to_str().unwrap();
    let views = dir.join("v{view}.png");
    let run = lightshow(
        &[
            "--validate",
            "render",
            s,
            "-o",
            views.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "48",
        ],
        &[],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let view0 = image::open(dir.join("v0.png")).unwrap().to_rgba8();
    let view1 = image::open(dir.join("v1.png")).unwrap().to_rgba8();
    assert!(view0 != view1, "the show's views are all alike");
    let size = ["--width", "64", "--height", "48"];
    let by_name = render(
        &[&[s, "--camera", "above"][..], &size[..]].concat(),
        &dir.join("n.png"),
    );
    assert!(
        by_name == view0,
        "--camera above differs from the show's view of that camera"
    );
    let by_index = render(
        &[&[s, "--camera", "0"][..], &size[..]].concat(),
        &dir.join("i.png"),
    );
    assert!(
        by_index == view0,
        "--camera 0 (the model has no cameras) is not `above`"
    );
    assert_fails_with(
        &lightshow(&["render", s, "-o", "x.png", "--camera", "abve"], &[]),
        "did you mean `above`?",
    );
    assert_fails_with(
        &lightshow(&["render", s, "-o", "x.png", "--camera", "7"], &[]),
        "1 camera(s)",
    );
    assert_fails_with(
        &lightshow(
            &["render", s, "-o", "x.png", "--camera", "above", "--orbit", "0,0"],
            &[],
        ),
        "cannot be used with",
    );
}

#[test]
fn transparent_keeps_alpha_as_the_twin_says() {
    let dir = scratch("show-transparent");
    let model = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf/AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb");
    // The model's bed turned invisible (blended, alpha 0), so that its blended quad is seen
    // against the background: a masked quad's pixels are fully opaque or gone, and the bed
    // behind them would make every blended pixel opaque too.
    std::fs::copy(&model, dir.join("AlphaBlendModeTest.glb")).unwrap();
    let show = dir.join("bedless.toml");
    std::fs::write(
        &show,
        "[scene]\nmodel = \"AlphaBlendModeTest.glb\"\n\
         [[material]]\nname = \"MatBed\"\nalpha = \"blend\"\nbase_colour = \"#ffffff00\"\n",
    )
    .unwrap();
    let m = show.to_str().unwrap();
    let size = ["--width", "96", "--height", "64"];
    let opaque = render(&[&[m][..], &size[..]].concat(), &dir.join("opaque.png"));
    let clear = render(
        &[&[m, "--transparent"][..], &size[..]].concat(),
        &dir.join("clear.png"),
    );
    let exr = dir.join("clear.exr");
    let run = lightshow(
        &[
            &[
                "--validate",
                "render",
                m,
                "--transparent",
                "-o",
                exr.to_str().unwrap(),
            ][..],
            &size[..],
        ]
        .concat(),
        &[],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let hdr = image::open(&exr).unwrap().to_rgba32f();
    let (mut background, mut solid, mut partial, mut worst) = (0, 0, 0, 0u8);
    for ((o, c), h) in opaque.pixels().zip(clear.pixels()).zip(hdr.pixels()) {
        match c.0[3] {
            0 => background += 1,
            255 => {
                solid += 1;
                // Opaque surfaces are the same with or without a background.
                assert_eq!(o.0[..3], c.0[..3], "an opaque pixel changed colour");
            }
            _ => partial += 1,
        }
        // The PNG is the twin's straight-alpha display of the premultiplied EXR.
        let twin = lightshow::reference::tonemap::display_straight(
            lightshow::scene::Tonemap::KhronosNeutral,
            glam::Vec4::from(h.0),
        );
        for (k, (t, p)) in twin.iter().zip(c.0).enumerate() {
            if c.0[3] > 8 || k == 3 {
                worst = worst.max(t.abs_diff(p));
            }
        }
    }
    assert!(
        background > 500 && solid > 500 && partial > 100,
        "{background} clear, {solid} solid, {partial} partial pixels"
    );
    // Half-float storage of the premultiplied colour, divided by a small alpha, moves a code
    // or two: 2 codes allowed where alpha > 8/255.
    assert!(worst <= 2, "the PNG is {worst} codes from the twin of the EXR");
    let corner = opaque.get_pixel(0, 0).0;
    assert_eq!(corner[3], 255, "without --transparent the background is opaque");
}

#[test]
fn bad_shows_fail_with_the_place_and_write_nothing() {
    let dir = scratch("show-bad");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let cases: [(&str, &str, &str); 6] = [
        (
            "misspelt.toml",
            "[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\ncolor = [1, 1, 1]\n",
            "misspelt.toml:4:1: unknown field `color`",
        ),
        (
            "type.toml",
            "[output]\nwidth = \"wide\"\n",
            "type.toml:2:9: invalid type",
        ),
        (
            "missing.toml",
            "[[material]]\nname = \"chrome\"\ntexture = \"no-such.png\"\n",
            "missing.toml:2:8: texture no-such.png",
        ),
        (
            "model.toml",
            "[scene]\nmodel = \"nowhere.glb\"\n",
            "model.toml:2:9",
        ),
        (
            "name.toml",
            "[[mesh]]\nshape = \"box\"\nmaterial = \"chrme\"\n",
            "did you mean `chrome`?",
        ),
        (
            "value.toml",
            "[fog]\nmode = \"linear\"\nstart = 10\nend = 2\n",
            "value.toml:1:1",
        ),
    ];
    for (name, text, needle) in cases {
        let show = dir.join(name);
        std::fs::write(&show, text).unwrap();
        let target = out.join("x.png");
        assert_fails_with(
            &lightshow(
                &["render", show.to_str().unwrap(), "-o", target.to_str().unwrap()],
                &[],
            ),
            needle,
        );
    }
    assert_empty(&out);
}

/// Four like boxes at north, east, south and west under light from straight above.
const FOUR_BOXES: &str = r##"
[scene]
builtin = "empty"
[[material]]
name = "white"
base_colour = [0.8, 0.8, 0.8]
[[material]]
name = "marked"
base_colour = [0.8, 0.8, 0.8]
[[mesh]]
shape = "box"
position = [2, 0, 0]
material = "marked"
[[mesh]]
shape = "box"
position = [-2, 0, 0]
material = "white"
[[mesh]]
shape = "box"
position = [0, 0, 2]
material = "white"
[[mesh]]
shape = "box"
position = [0, 0, -2]
material = "white"
[[light]]
type = "ambient"
colour = [0.2, 0.2, 0.2]
[[light]]
type = "directional"
direction = [0, 1, 0]
"##;

fn fraction_differing(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let far = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 8))
        .count();
    far as f64 / (a.width() * a.height()) as f64
}

/// `--turntable 4` renders yaw 0, 90, 180 and 270 (each equal to a single `--orbit` run), so
/// a scene with four-fold symmetry looks the same from all four, and marking one box (in
/// material only) makes the views tell the turn apart.
#[test]
fn turntable_of_a_symmetric_scene_turns_by_quarters() {
    let dir = scratch("show-turntable");
    let size = ["--width", "64", "--height", "48"];
    let run = |show: &Path, template: &Path| {
        let out = lightshow(
            &[
                &[
                    "--validate",
                    "render",
                    show.to_str().unwrap(),
                    "-o",
                    template.to_str().unwrap(),
                    "--turntable",
                    "4",
                ][..],
                &size[..],
            ]
            .concat(),
            &[],
        );
        assert!(out.status.success(), "{}", stderr(&out));
        (0..4)
            .map(|k| {
                image::open(template.to_str().unwrap().replace("{view}", &k.to_string()))
                    .unwrap()
                    .to_rgba8()
            })
            .collect::<Vec<_>>()
    };
    let symmetric = dir.join("symmetric.toml");
    std::fs::write(&symmetric, FOUR_BOXES).unwrap();
    let views = run(&symmetric, &dir.join("s_{view}.png"));
    for k in 1..4 {
        // Rasterising rotated geometry moves edges by a pixel here and there.
        let f = fraction_differing(&views[0], &views[k]);
        assert!(
            f < 0.01,
            "view {k} of the symmetric scene differs from view 0 on {:.1}% of pixels",
            f * 100.0
        );
    }
    for (k, yaw) in ["0", "90", "180", "270"].iter().enumerate() {
        let single = render(
            &[
                &[symmetric.to_str().unwrap(), "--orbit", &format!("{yaw},15")][..],
                &size[..],
            ]
            .concat(),
            &dir.join(format!("o{k}.png")),
        );
        assert!(
            single == views[k],
            "turntable view {k} is not the --orbit {yaw},15 view"
        );
    }
    let marked = dir.join("marked.toml");
    std::fs::write(
        &marked,
        FOUR_BOXES.replace(
            "name = \"marked\"\nbase_colour = [0.8, 0.8, 0.8]",
            "name = \"marked\"\nbase_colour = [0.8, 0.1, 0.1]",
        ),
    )
    .unwrap();
    let views = run(&marked, &dir.join("m_{view}.png"));
    for k in 1..4 {
        let f = fraction_differing(&views[0], &views[k]);
        assert!(
            f > 0.01,
            "view {k} of the marked scene looks like view 0: the turntable does not turn"
        );
    }
}

/// `--orbit YAW,PITCH,DIST` is the show's `orbit = [yaw, pitch, distance]` view, and
/// sequences give the same bytes with 1 or 3 frames in flight.
#[test]
fn orbit_distance_and_frames_in_flight_flags() {
    let dir = scratch("show-orbit");
    let show = example("gltf-effects.toml");
    let s = show.to_str().unwrap();
    let size = ["--width", "64", "--height", "48"];
    let views = dir.join("v{view}.png");
    let run = lightshow(
        &[&["render", s, "-o", views.to_str().unwrap()][..], &size[..]].concat(),
        &[],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let view1 = image::open(dir.join("v1.png")).unwrap().to_rgba8();
    let orbit = render(
        &[&[s, "--orbit", "60,10,2.2"][..], &size[..]].concat(),
        &dir.join("o.png"),
    );
    assert!(
        orbit == view1,
        "--orbit 60,10,2.2 differs from the show's orbit = [60, 10, 2.2]"
    );
    let frames = |fif: &str, sub: &str| {
        let d = dir.join(sub);
        std::fs::create_dir_all(&d).unwrap();
        let t = d.join("{frame:02}.png");
        let run = lightshow(
            &[
                &[
                    "--validate",
                    "render",
                    "-o",
                    t.to_str().unwrap(),
                    "--frames",
                    "0..4",
                    "--frames-in-flight",
                    fif,
                ][..],
                &size[..],
            ]
            .concat(),
            &[],
        );
        assert!(run.status.success(), "{}", stderr(&run));
        (0..5)
            .map(|k| std::fs::read(d.join(format!("{k:02}.png"))).unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(
        frames("1", "one"),
        frames("3", "three"),
        "frames in flight change the images"
    );
    assert_fails_with(
        &lightshow(&["render", "-o", "x.png", "--frames-in-flight", "0"], &[]),
        "--frames-in-flight",
    );
}

// --- Each example show's effect, as a person would see it ------------------------------

/// A copy of example `name` beside its textures in `dir`, with `drop` applied to its text.
fn variant(dir: &Path, name: &str, drop: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(example(name)).unwrap();
    let textures = dir.join("textures");
    if !textures.exists() {
        std::fs::create_dir_all(&textures).unwrap();
        for entry in std::fs::read_dir(example("textures")).unwrap() {
            let entry = entry.unwrap();
            std::fs::copy(entry.path(), textures.join(entry.file_name())).unwrap();
        }
    }
    let path = dir.join(format!("variant-{name}"));
    std::fs::write(&path, drop(&text)).unwrap();
    path
}

/// The text without every `[[table]]` block of that name.
fn without_tables(text: &str, table: &str) -> String {
    let header = format!("[[{table}]]");
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.trim() == header;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn luma(p: &image::Rgba<u8>) -> f64 {
    0.299 * p.0[0] as f64 + 0.587 * p.0[1] as f64 + 0.114 * p.0[2] as f64
}

fn is_red(p: &image::Rgba<u8>) -> bool {
    p.0[0] as i32 > p.0[1] as i32 + 50 && p.0[0] as i32 > p.0[2] as i32 + 50
}

fn is_grey(p: &image::Rgba<u8>) -> bool {
    let (max, min) = (p.0[..3].iter().max().unwrap(), p.0[..3].iter().min().unwrap());
    max - min < 40
}

/// How many 4-connected blobs of at least `least` pixels `mask` holds.
fn blobs(mask: &[bool], width: u32, least: usize) -> usize {
    let mut seen = vec![false; mask.len()];
    let mut count = 0;
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        let (mut stack, mut size) = (vec![start], 0);
        seen[start] = true;
        while let Some(i) = stack.pop() {
            size += 1;
            let x = i as u32 % width;
            let mut push = |j: usize| {
                if mask[j] && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            };
            if x > 0 {
                push(i - 1);
            }
            if x + 1 < width {
                push(i + 1);
            }
            if i >= width as usize {
                push(i - width as usize);
            }
            if i + (width as usize) < mask.len() {
                push(i + width as usize);
            }
        }
        count += usize::from(size >= least);
    }
    count
}

const PROPERTY_SIZE: [&str; 4] = ["--width", "480", "--height", "270"];

/// Renders the show at `path` at the property tests' size.
fn render_show(path: &Path, output: &Path) -> image::RgbaImage {
    let mut args = vec![path.to_str().unwrap()];
    args.extend_from_slice(&PROPERTY_SIZE);
    render(&args, output)
}

/// mirrors.toml: inside what the mirrors change, the reflected floor's checker (its light and
/// dark squares) and the reflected box and sphere at several depths of the recursion.
#[test]
fn mirrors_show_reflects_the_floor_and_recurses() {
    let dir = scratch("show-mirrors");
    let with = render_show(&example("mirrors.toml"), &dir.join("with.png"));
    let plain = variant(&dir, "mirrors.toml", |t| without_tables(t, "mirror"));
    let without = render_show(&plain, &dir.join("without.png"));
    let mask: Vec<bool> = with.pixels().zip(without.pixels()).map(|(a, b)| a != b).collect();
    let inside: Vec<&image::Rgba<u8>> = with
        .pixels()
        .zip(&mask)
        .filter(|(_, m)| **m)
        .map(|(p, _)| p)
        .collect();
    let n = inside.len() as f64;
    assert!(n > 0.1 * (480.0 * 270.0), "the mirrors change {n} pixels");
    let light = inside.iter().filter(|p| is_grey(p) && luma(p) > 150.0).count() as f64;
    let dark = inside.iter().filter(|p| is_grey(p) && luma(p) < 110.0).count() as f64;
    assert!(
        light > 0.03 * n && dark > 0.03 * n,
        "no reflected checker: {light} light, {dark} dark of {n}"
    );
    let red: Vec<bool> = with.pixels().zip(&mask).map(|(p, m)| *m && is_red(p)).collect();
    let reflections = blobs(&red, 480, 12);
    assert!(
        reflections >= 4,
        "{reflections} reflected objects: the box and sphere at 2 depths at least"
    );
}

/// mipmaps.toml: where the floors meet the horizon, the anisotropic (right) floor keeps more
/// of its checks' contrast than the trilinear (left) one, which blurs them to grey.
#[test]
fn mipmaps_show_anisotropic_keeps_far_contrast() {
    let dir = scratch("show-mipmaps");
    let image = render_show(&example("mipmaps.toml"), &dir.join("m.png"));
    let (w, h) = image.dimensions();
    // The band just below the horizon: the first rows (from the top) of the left floor
    // whose luma varies, and the 12 rows below.
    let varies = |y: u32| {
        let row: Vec<f64> = (w / 40..w / 3).map(|x| luma(image.get_pixel(x, y))).collect();
        row.iter().cloned().fold(f64::MIN, f64::max) - row.iter().cloned().fold(f64::MAX, f64::min) > 30.0
    };
    let top = (h / 3..h)
        .find(|&y| varies(y))
        .expect("a floor below the horizon");
    let contrast = |x0: u32, x1: u32| {
        let values: Vec<f64> = (top..top + 12)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .map(|(x, y)| luma(image.get_pixel(x, y)))
            .collect();
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64).sqrt()
    };
    // The outer thirds: the affine quad hangs over the middle.
    let (trilinear, anisotropic) = (contrast(w / 40, w / 3), contrast(w * 2 / 3, w * 39 / 40));
    assert!(
        anisotropic > 1.3 * trilinear,
        "far contrast: anisotropic {anisotropic:.1}, trilinear {trilinear:.1} (rows {top}..)"
    );
}

/// fog-volumetric.toml: the bank (left) and the blob (right of centre) each turn a patch of
/// the dark wall and boxes pale, towards the fog's colour.
#[test]
fn fog_volumetric_show_bank_and_blob_read_as_haze() {
    let dir = scratch("show-fog");
    let with = render_show(&example("fog-volumetric.toml"), &dir.join("with.png"));
    let plain = variant(&dir, "fog-volumetric.toml", |t| without_tables(t, "fog.volume"));
    let without = render_show(&plain, &dir.join("without.png"));
    let (w, h) = with.dimensions();
    let mut paler = [0usize; 2];
    let mut darker = 0;
    for y in 0..h {
        for x in 0..w {
            let (a, b) = (luma(with.get_pixel(x, y)), luma(without.get_pixel(x, y)));
            if a > b + 12.0 {
                paler[usize::from(x > w * 2 / 5)] += 1;
            } else if a + 12.0 < b {
                darker += 1;
            }
        }
    }
    let area = (w * h) as usize;
    assert!(paler[0] > area / 50, "the bank pales {} pixels", paler[0]);
    assert!(paler[1] > area / 50, "the blob pales {} pixels", paler[1]);
    assert!(darker < area / 500, "fog darkened {darker} pixels");
}

/// maps.toml: on the rug, the light map's sunlit patch keeps the weave's brightness while the
/// room around it is dim: the ratio to the rug without its light map has both.
#[test]
fn maps_show_light_map_is_visible() {
    let dir = scratch("show-maps");
    let with = render_show(&example("maps.toml"), &dir.join("with.png"));
    let plain = variant(&dir, "maps.toml", |t| {
        t.lines()
            .filter(|l| !l.starts_with("light_map"))
            .collect::<Vec<_>>()
            .join("\n")
    });
    let without = render_show(&plain, &dir.join("without.png"));
    let ratios: Vec<f64> = with
        .pixels()
        .zip(without.pixels())
        .filter(|(_, b)| luma(b) > 40.0 && !is_grey(b))
        .map(|(a, b)| luma(a) / luma(b))
        .collect();
    let n = ratios.len() as f64;
    assert!(n > 0.1 * 480.0 * 270.0, "{n} rug pixels");
    let dim = ratios.iter().filter(|&&r| r < 0.7).count() as f64;
    let sunlit = ratios.iter().filter(|&&r| r > 0.9).count() as f64;
    assert!(
        dim > 0.25 * n && sunlit > 0.1 * n,
        "{dim} dim and {sunlit} sunlit of {n} rug pixels"
    );
}
