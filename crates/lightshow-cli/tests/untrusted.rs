//! Files from strangers and hostile file systems (docs/security.md), each class through the
//! library and through the `lightshow` binary: references confined to the input's folder,
//! only regular files read and never past their length, memory budgeted before allocating,
//! broken images refused, planted links and special files never written through, and no
//! temporary left behind by SIGTERM.

mod bin_support;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use bin_support::{lightshow, scratch, stderr};
use lightshow::files::LoadOptions;
use lightshow::scene::gltf::GltfModel;
use lightshow_show::Show;

/// One triangle's positions (then its u16 indices): what a leaking buffer would replace.
fn triangle_bytes() -> Vec<u8> {
    let mut bytes = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        v.iter().for_each(|c| bytes.extend_from_slice(&c.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0] {
        bytes.extend_from_slice(&i.to_le_bytes());
    }
    bytes
}

/// A one-triangle glTF whose buffer is `uri` (a file of [`triangle_bytes`]' length), with
/// `images` image URIs, each used by its own material.
fn gltf_json(uri: &str, images: &[&str]) -> String {
    let materials: Vec<serde_json::Value> = (0..images.len())
        .map(|i| serde_json::json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": i } } }))
        .collect();
    let primitives: Vec<serde_json::Value> = (0..images.len().max(1))
        .map(|i| {
            let mut p = serde_json::json!({ "attributes": { "POSITION": 0 }, "indices": 1 });
            if !images.is_empty() {
                p["material"] = i.into();
            }
            p
        })
        .collect();
    let mut json = serde_json::json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": primitives }],
        "buffers": [{ "uri": uri, "byteLength": 44 }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 36 },
            { "buffer": 0, "byteOffset": 36, "byteLength": 6 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
              "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR" }
        ]
    });
    if !images.is_empty() {
        json["images"] = images.iter().map(|u| serde_json::json!({ "uri": u })).collect();
        json["textures"] = (0..images.len())
            .map(|i| serde_json::json!({ "source": i }))
            .collect();
        json["materials"] = materials.into();
    }
    json.to_string()
}

/// A scratch folder with `model/` (where the glTF goes, holding `tri.bin`) and, outside
/// it, `secret.bin`: what a hostile file tries to read.
fn stage(name: &str) -> PathBuf {
    let dir = scratch(&format!("untrusted-{name}"));
    std::fs::create_dir_all(dir.join("model")).unwrap();
    std::fs::create_dir_all(dir.join("out")).unwrap();
    std::fs::write(dir.join("model/tri.bin"), triangle_bytes()).unwrap();
    std::fs::write(dir.join("secret.bin"), triangle_bytes()).unwrap();
    dir
}

fn write_model(dir: &Path, name: &str, json: &str) -> PathBuf {
    let path = dir.join("model").join(name);
    std::fs::write(&path, json).unwrap();
    path
}

/// Renders `input` small with `args`, into `out/`; returns the output and the image path.
fn render(dir: &Path, input: &Path, args: &[&str]) -> (std::process::Output, PathBuf) {
    let out = dir.join("out/image.png");
    let mut all = vec![
        "render",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "64",
        "--height",
        "48",
    ];
    all.extend_from_slice(args);
    (lightshow(&all, &[]), out)
}

/// Renders `input` (the showcase without one) at 32×32 into the file `out` names, with
/// environment variables `env`.
fn tiny(input: Option<&str>, out: &str, env: &[(&str, &str)]) -> std::process::Output {
    let mut args: Vec<&str> = vec!["render"];
    args.extend(input);
    args.extend(["-o", out, "--width", "32", "--height", "32"]);
    lightshow(&args, env)
}

/// The binary refused `input` within a few seconds, saying every needle, writing nothing.
fn refused_by_binary(dir: &Path, input: &Path, args: &[&str], needles: &[&str]) {
    let _ = std::fs::remove_file(dir.join("out/image.png"));
    let start = Instant::now();
    let (output, image) = render(dir, input, args);
    let text = stderr(&output);
    assert!(!output.status.success(), "rendered {}: {text}", input.display());
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "took {:?}",
        start.elapsed()
    );
    for needle in needles {
        assert!(text.contains(needle), "stderr lacks `{needle}`:\n{text}");
    }
    assert!(!text.contains("panicked"), "{text}");
    assert!(!image.exists(), "an image was written");
}

#[test]
fn references_out_of_the_model_folder_are_refused() {
    let dir = stage("escape");
    let secret = dir.join("secret.bin").display().to_string();
    let cases = [
        ("../secret.bin".to_string(), "outside"),
        ("%2e%2e/secret.bin".to_string(), "outside"),
        ("..%2Fsecret.bin".to_string(), "outside"),
        ("sub/../../secret.bin".to_string(), "No such file"),
        (secret.clone(), "absolute path"),
        (format!("file://{secret}"), "`file:` URI"),
        (format!("file:{secret}"), "`file:` URI"),
        ("/proc/self/environ".to_string(), "absolute path"),
        ("/dev/zero".to_string(), "absolute path"),
        ("https://example.com/tri.bin".to_string(), "`https:` URI"),
    ];
    for (uri, rule) in &cases {
        let path = write_model(&dir, "leak.gltf", &gltf_json(uri, &[]));
        let e = GltfModel::load(&path).unwrap_err().to_string();
        assert!(e.contains(rule) && e.contains("leak.gltf"), "{uri}: {e}");
        refused_by_binary(&dir, &path, &[], &[rule, "leak.gltf", "buffer 0"]);
    }
    // The same for an image.
    std::fs::write(dir.join("secret.png"), png(4, 4)).unwrap();
    let path = write_model(&dir, "leak.gltf", &gltf_json("tri.bin", &["../secret.png"]));
    let e = GltfModel::load(&path).unwrap_err().to_string();
    assert!(e.contains("outside") && e.contains("image 0"), "{e}");
    // The file itself loads once the folder is allowed, by flag, variable or option.
    let path = write_model(&dir, "leak.gltf", &gltf_json("../secret.bin", &[]));
    let options = LoadOptions::default().allow_path(&dir);
    assert!(GltfModel::load_with(&path, &options).is_ok());
    let allow = dir.display().to_string();
    let (output, image) = render(&dir, &path, &["--allow-path", &allow]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(image.exists());
    let out = dir.join("out/env.png");
    let output = tiny(
        Some(path.to_str().unwrap()),
        out.to_str().unwrap(),
        &[(
            "LIGHTSHOW_ALLOW_PATH",
            &format!("/nonexistent-but-harmless:{allow}"),
        )],
    );
    // A missing folder in the list is an error naming it, not a silent widening.
    assert!(!output.status.success() && stderr(&output).contains("/nonexistent-but-harmless"));
    let output = tiny(
        Some(path.to_str().unwrap()),
        out.to_str().unwrap(),
        &[("LIGHTSHOW_ALLOW_PATH", &allow)],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_symlink_out_of_the_folder_is_refused() {
    let dir = stage("symlink");
    std::os::unix::fs::symlink(dir.join("secret.bin"), dir.join("model/link.bin")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("model/zero.bin")).unwrap();
    for link in ["link.bin", "zero.bin"] {
        let path = write_model(&dir, "link.gltf", &gltf_json(link, &[]));
        let e = GltfModel::load(&path).unwrap_err().to_string();
        assert!(e.contains("outside"), "{link}: {e}");
        refused_by_binary(&dir, &path, &[], &["outside", link]);
    }
    // A link that stays inside is followed.
    std::os::unix::fs::symlink("tri.bin", dir.join("model/alias.bin")).unwrap();
    let path = write_model(&dir, "alias.gltf", &gltf_json("alias.bin", &[]));
    assert!(GltfModel::load(&path).is_ok());
    std::fs::remove_dir_all(dir).unwrap();
}

/// Makes a FIFO at `path`.
#[cfg(unix)]
fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.display().to_string()).unwrap();
    // SAFETY: a path in a scratch folder.
    assert_eq!(
        unsafe { libc::mkfifo(c.as_ptr(), 0o600) },
        0,
        "mkfifo {}",
        path.display()
    );
}

#[cfg(unix)]
#[test]
fn devices_fifos_and_stdin_are_refused_within_seconds() {
    let dir = stage("special");
    mkfifo(&dir.join("model/pipe.bin"));
    mkfifo(&dir.join("model/pipe.gltf"));
    let cases: [(&str, &[&str], &str); 3] = [
        ("pipe.bin", &[], "a FIFO"),
        ("/dev/zero", &["--allow-path", "/dev"], "a character device"),
        (
            "/dev/stdin",
            &["--allow-path", "/dev", "--allow-path", "/proc"],
            "not a regular file",
        ),
    ];
    for (uri, args, why) in cases {
        let path = write_model(&dir, "special.gltf", &gltf_json(uri, &[]));
        let start = Instant::now();
        let options = args
            .chunks(2)
            .fold(LoadOptions::default(), |o, pair| o.allow_path(pair[1]));
        let e = GltfModel::load_with(&path, &options).unwrap_err().to_string();
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "{uri}: {:?}",
            start.elapsed()
        );
        // /dev/stdin resolves to the test's own stdin: a pipe, a terminal or /dev/null.
        if uri != "/dev/stdin" {
            assert!(e.contains(why), "{uri}: {e}");
        }
        refused_by_binary(&dir, &path, args, &["buffer 0"]);
    }
    // The input itself: a FIFO, stdin, a device.
    for input in [
        dir.join("model/pipe.gltf"),
        PathBuf::from("/dev/stdin"),
        PathBuf::from("/dev/zero"),
    ] {
        let e = GltfModel::load(&input).unwrap_err().to_string();
        assert!(
            e.contains("not a regular file") || e.contains("a FIFO") || e.contains("a character device"),
            "{e}"
        );
        refused_by_binary(&dir, &input, &[], &["regular file"]);
    }
    // A show naming a FIFO as its model or texture.
    let show = dir.join("model/show.toml");
    std::fs::write(&show, "[scene]\nmodel = \"pipe.gltf\"\n").unwrap();
    refused_by_binary(&dir, &show, &[], &["show.toml:2:9", "a FIFO"]);
    std::fs::write(
        &show,
        format!("{SHOW_MESH}[[material]]\nname = \"m\"\ntexture = \"pipe.bin\"\n"),
    )
    .unwrap();
    let e = Show::load(&show).unwrap_err().to_string();
    assert!(e.contains("a FIFO"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn caches_that_are_fifos_or_huge_are_ignored_without_hanging() {
    let dir = stage("caches");
    let cache = dir.join("cache");
    std::fs::create_dir_all(&cache).unwrap();
    // Make the real cache files once, then replace each with a FIFO.
    let out = dir.join("out/a.png");
    let run = || {
        let start = Instant::now();
        let output = tiny(
            None,
            out.to_str().unwrap(),
            &[("LIGHTSHOW_PIPELINE_CACHE_DIR", cache.to_str().unwrap())],
        );
        assert!(output.status.success(), "{}", stderr(&output));
        assert!(start.elapsed() < Duration::from_secs(60), "{:?}", start.elapsed());
        stderr(&output)
    };
    run();
    let files: Vec<PathBuf> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "bin"))
        .collect();
    assert!(!files.is_empty(), "no cache files were written");
    for file in &files {
        std::fs::remove_file(file).unwrap();
        mkfifo(file);
    }
    let warnings = run();
    assert!(warnings.contains("a FIFO"), "{warnings}");
    // A sparse file far larger than any cache: refused by its size, not read.
    for file in &files {
        std::fs::remove_file(file).unwrap();
        std::fs::File::create(file).unwrap().set_len(1 << 30).unwrap();
    }
    let warnings = run();
    assert!(warnings.contains("more than the"), "{warnings}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_percent_escape_that_is_not_utf8_is_a_file_name_not_a_panic() {
    let dir = stage("utf8");
    let path = write_model(&dir, "bytes.gltf", &gltf_json("%ff%fe.bin", &[]));
    let e = GltfModel::load(&path).unwrap_err().to_string();
    assert!(e.contains("No such file"), "{e}");
    refused_by_binary(&dir, &path, &[], &["buffer 0"]);
    // Where a file has that name, it loads.
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let name = std::ffi::OsStr::from_bytes(b"\xff\xfe.bin");
        std::fs::write(dir.join("model").join(name), triangle_bytes()).unwrap();
        assert!(GltfModel::load(&path).is_ok());
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn uris_with_spaces_and_escapes_still_load() {
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf/Box With Spaces/glTF/Box With Spaces.gltf");
    let model = GltfModel::load(&path).unwrap();
    // The base colour, normal and metallic-roughness maps, each found through its spaced name.
    let named: Vec<&str> = model.scene.textures.iter().map(|t| t.name.as_str()).collect();
    for name in ["glTF Logo With Spaces", "Normal Map", "Roughness Metallic"] {
        assert!(
            named.iter().any(|n| n.contains(name)),
            "{name} not among {named:?}"
        );
    }
}

/// A quad that uses material `m`, so that a show's `[[material]] name = "m"` is drawn.
const SHOW_MESH: &str = "[[mesh]]\nshape = \"quad\"\nmaterial = \"m\"\n\n";

fn png(width: u32, height: u32) -> Vec<u8> {
    let image = image::RgbaImage::from_fn(width, height, |x, y| image::Rgba([x as u8, y as u8, 40, 255]));
    let mut bytes = Vec::new();
    image::DynamicImage::ImageRgba8(image)
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .unwrap();
    bytes
}

#[test]
fn one_image_named_24_times_is_decoded_once_and_bombs_are_refused() {
    let dir = stage("bomb");
    // 2048² RGBA: 16 MiB decoded from a small file.
    std::fs::write(dir.join("model/big.png"), png(2048, 2048)).unwrap();
    let uris = ["big.png"; 24];
    let path = write_model(&dir, "many.gltf", &gltf_json("tri.bin", &uris));
    // One decode (16 MiB as stored, 16 MiB as RGBA, 21 MiB on the GPU) fits 64 MiB; 24 would not.
    let options = LoadOptions::default().with_max_memory(64 << 20);
    let model = GltfModel::load_with(&path, &options).unwrap();
    let big: Vec<_> = model
        .scene
        .textures
        .iter()
        .filter(|t| t.pixels.dimensions() == (2048, 2048))
        .collect();
    assert_eq!(
        big.len(),
        1,
        "24 images of one file and one sampler make one texture"
    );
    assert!(model.scene.materials.len() >= 24);
    let (output, _) = render(&dir, &path, &["--max-memory", "64M"]);
    assert!(output.status.success(), "{}", stderr(&output));
    // Under a budget smaller than one decode: refused, naming the image, its size and the budget.
    let small = LoadOptions::default().with_max_memory(8 << 20);
    let e = GltfModel::load_with(&path, &small).unwrap_err().to_string();
    assert!(
        e.contains("image 0: `big.png`: decoding it (2048x2048") && e.contains("8.0 MiB allowed"),
        "{e}"
    );
    refused_by_binary(
        &dir,
        &path,
        &["--max-memory", "8M"],
        &["2048x2048", "--max-memory"],
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn truncated_jpegs_are_refused_unless_lenient() {
    let dir = stage("jpeg");
    // Large enough that both cuts fall in the entropy-coded data, past the tables.
    let image = image::RgbImage::from_fn(512, 512, |x, y| {
        image::Rgb([((x * 7) ^ (y * 3)) as u8, (x * y) as u8, (y * 5) as u8])
    });
    let mut jpeg = Vec::new();
    image::DynamicImage::ImageRgb8(image)
        .write_to(&mut std::io::Cursor::new(&mut jpeg), image::ImageFormat::Jpeg)
        .unwrap();
    for (name, cut) in [("half.jpg", jpeg.len() / 2), ("tenth.jpg", jpeg.len() / 10)] {
        std::fs::write(dir.join("model").join(name), &jpeg[..cut]).unwrap();
        let path = write_model(&dir, "cut.gltf", &gltf_json("tri.bin", &[name]));
        let e = GltfModel::load(&path).unwrap_err().to_string();
        assert!(
            e.contains("truncated") && e.contains(name) && e.contains("image 0"),
            "{e}"
        );
        refused_by_binary(&dir, &path, &[], &["truncated", name]);
        let show = dir.join("model/cut.toml");
        std::fs::write(
            &show,
            format!("{SHOW_MESH}[[material]]\nname = \"m\"\ntexture = \"{name}\"\n"),
        )
        .unwrap();
        let e = Show::load(&show).unwrap_err().to_string();
        assert!(e.contains("cut.toml:6:") && e.contains("truncated"), "{e}");
        let lenient = LoadOptions::default().with_lenient_images(true);
        assert!(GltfModel::load_with(&path, &lenient).is_ok());
        let (output, image) = render(&dir, &path, &["--lenient-images"]);
        assert!(output.status.success(), "{}", stderr(&output));
        assert!(
            stderr(&output).contains("truncated"),
            "no warning: {}",
            stderr(&output)
        );
        assert!(image.exists());
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn absurd_values_are_refused_where_the_file_says_them() {
    let dir = stage("values");
    // 1.8e308 is past f64's range: the text, as an attacker writes it.
    let json = gltf_json("tri.bin", &[]).replace(
        r#""nodes":[{"mesh":0}]"#,
        r#""nodes":[{"mesh":0,"scale":[1.8e308,1,1]}]"#,
    );
    assert!(json.contains("1.8e308"));
    let path = write_model(&dir, "huge.gltf", &json);
    // Refused by the JSON parser, at its line and column.
    let e = GltfModel::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("huge.gltf") && e.contains("number out of range at line 1 column"),
        "{e}"
    );
    refused_by_binary(&dir, &path, &[], &["huge.gltf", "out of range"]);
    // Past f32's range but within f64's: refused by the value check, at its JSON path.
    let path = write_model(&dir, "f32.gltf", &json.replace("1.8e308", "1e39"));
    let e = GltfModel::load(&path).unwrap_err().to_string();
    assert!(e.contains("nodes[0].scale[0]") && e.contains("finite"), "{e}");
    let show = dir.join("model/repeat.toml");
    std::fs::write(&show, "[[material]]\nname = \"m\"\nuv_repeat = 1e308\n").unwrap();
    let e = Show::load(&show).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}:3:", show.display())), "{e}");
    refused_by_binary(&dir, &show, &[], &["repeat.toml:3:"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn show_paths_are_confined_to_the_show_folder() {
    let dir = stage("show");
    let model = write_model(&dir, "tri.gltf", &gltf_json("tri.bin", &[]));
    std::fs::write(dir.join("secret.png"), png(4, 4)).unwrap();
    let shows = [
        ("[scene]\nmodel = \"../secret.bin\"\n", "outside"),
        (
            &*format!("[scene]\nmodel = \"{}\"\n", model.display()),
            "absolute path",
        ),
        (
            &*format!("{SHOW_MESH}[[material]]\nname = \"m\"\ntexture = \"../secret.png\"\n"),
            "outside",
        ),
        (
            &*format!("{SHOW_MESH}[[material]]\nname = \"m\"\ntexture = \"file:secret.png\"\n"),
            "`file:` URI",
        ),
    ];
    let show = dir.join("model/show.toml");
    for (text, rule) in shows {
        std::fs::write(&show, text).unwrap();
        let e = Show::load(&show).unwrap_err().to_string();
        assert!(e.contains(rule) && e.contains("show.toml:"), "{text}: {e}");
        refused_by_binary(&dir, &show, &[], &[rule]);
    }
    // A show's own model inside its folder loads, and an allowed folder widens it.
    std::fs::write(&show, "[scene]\nmodel = \"tri.gltf\"\n").unwrap();
    assert!(Show::load(&show).is_ok());
    std::fs::write(
        &show,
        format!("{SHOW_MESH}[[material]]\nname = \"m\"\ntexture = \"../secret.png\"\n"),
    )
    .unwrap();
    assert!(Show::load_with(&show, &LoadOptions::default().allow_path(&dir)).is_ok());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_baseline_with_an_unknown_status_is_refused() {
    let dir = stage("baseline");
    let baseline = dir.join("bl.txt");
    std::fs::write(&baseline, "clear_colour,Banana\n").unwrap();
    let out = dir.join("report");
    let output = lightshow(
        &[
            "conform",
            "--filter",
            "clear_colour",
            "--baseline",
            baseline.to_str().unwrap(),
            "--report",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(!output.status.success(), "{}", stderr(&output));
    let text = stderr(&output);
    assert!(
        text.contains("bl.txt:1") && text.contains("`Banana` is not a status"),
        "{text}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// `-o` onto a character device made with mknod in a scratch folder (the null device's
/// numbers, 1:3): written straight to, still a device afterwards. Needs CAP_MKNOD (root, as CI
/// runs); without it the test fails, saying so.
#[cfg(unix)]
#[test]
fn output_onto_a_device_or_fifo_is_written_through_never_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let dir = stage("device");
    let device = dir.join("out/null");
    let c = std::ffi::CString::new(device.display().to_string()).unwrap();
    // SAFETY: a path in our scratch folder.
    let made = unsafe { libc::mknod(c.as_ptr(), libc::S_IFCHR | 0o666, libc::makedev(1, 3)) };
    assert_eq!(
        made,
        0,
        "mknod needs CAP_MKNOD (run as root): {}",
        std::io::Error::last_os_error()
    );
    let output = tiny(None, device.to_str().unwrap(), &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(device.symlink_metadata().unwrap().file_type().is_char_device());
    // The full device (1:7): a write failure is said as one, not as "decoding".
    let full = dir.join("out/full.exr");
    let c = std::ffi::CString::new(full.display().to_string()).unwrap();
    // SAFETY: as above.
    assert_eq!(
        unsafe { libc::mknod(c.as_ptr(), libc::S_IFCHR | 0o666, libc::makedev(1, 7)) },
        0
    );
    let output = tiny(None, full.to_str().unwrap(), &[]);
    let text = stderr(&output);
    assert!(
        !output.status.success() && text.contains("No space left on device"),
        "{text}"
    );
    assert!(!text.contains("decoding"), "{text}");
    assert!(full.symlink_metadata().unwrap().file_type().is_char_device());
    // A FIFO with a reader gets the PNG; without one the write is refused, not waited on.
    let fifo = dir.join("out/pipe.png");
    mkfifo(&fifo);
    let output = tiny(None, fifo.to_str().unwrap(), &[]);
    assert!(
        !output.status.success() && stderr(&output).contains("no process is reading"),
        "{}",
        stderr(&output)
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let output = loop {
        let o = tiny(None, fifo.to_str().unwrap(), &[]);
        if o.status.success() || !stderr(&o).contains("no process is reading") {
            break o;
        }
    };
    assert!(output.status.success(), "{}", stderr(&output));
    let bytes = reader.join().unwrap();
    assert_eq!(
        image::load_from_memory(&bytes).unwrap().to_rgba8().dimensions(),
        (32, 32)
    );
    assert!(fifo.symlink_metadata().unwrap().file_type().is_fifo());
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn planted_symlinks_at_the_output_are_not_written_through() {
    let dir = stage("planted");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, b"precious").unwrap();
    let out = dir.join("out/frame.png");
    // Where the old temporaries were (PID 1 in a container), and the output itself.
    for name in [".frame.png.1.tmp", ".frame.png.tmp", "frame.png"] {
        std::os::unix::fs::symlink(&victim, dir.join("out").join(name)).unwrap();
    }
    let output = tiny(None, out.to_str().unwrap(), &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
    assert!(out.symlink_metadata().unwrap().file_type().is_file());
    std::fs::remove_dir_all(dir).unwrap();
}

/// SIGTERM at several moments of a sequence: the process ends by SIGTERM and no temporary is
/// left, whatever it was doing.
#[cfg(unix)]
#[test]
fn sigterm_mid_sequence_leaves_no_temporary() {
    let dir = stage("sigterm");
    for delay_ms in [400u64, 900, 1500] {
        let out = dir.join("out");
        let _ = std::fs::remove_dir_all(&out);
        std::fs::create_dir_all(&out).unwrap();
        let pattern = out.join("f{frame:04}.png");
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_lightshow"))
            .args([
                "render",
                "--frames",
                "0..400",
                "--width",
                "640",
                "--height",
                "480",
                "-o",
                pattern.to_str().unwrap(),
            ])
            .env_remove("LIGHTSHOW_DEVICE")
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        // SAFETY: signalling our own child.
        unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
        let status = child.wait().unwrap();
        // Ended by SIGTERM itself (after the cleanup), not by a crash or a plain exit.
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(status.signal(), Some(libc::SIGTERM), "{status:?}");
        let left: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "after SIGTERM at {delay_ms} ms: {left:?}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}
