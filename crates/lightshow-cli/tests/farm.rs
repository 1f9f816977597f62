//! The render tool as farms run it: frames are a function of their number only. The showcase
//! (an environment captured from the scene, drifting fog) and a glTF animation, split into 3
//! shards by `--shard`, by a Kubernetes Indexed Job's variables and by a Slurm array's,
//! equal one uninterrupted run byte for byte; so does a run killed (SIGKILL) part-way and
//! resumed with `--skip-existing`. An array task with nothing to render fails unless told
//! otherwise, and `--inputs` gives each task its own model.

mod bin_support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use bin_support::{assert_fails_with, lightshow, scratch, stderr};

const SIZE: [&str; 4] = ["--width", "96", "--height", "64"];

fn sample(path: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf")
        .join(path)
}

/// The files of `dir`, by name, with their bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

/// Renders `model` (None: the showcase) as frames 0..=5 into `dir`, with `extra` flags and
/// environment variables.
fn frames(model: Option<&Path>, dir: &Path, extra: &[&str], env: &[(&str, &str)]) {
    let template = dir.join("{frame:04}.png");
    let mut args = vec!["render"];
    let model = model.map(|m| m.to_str().unwrap().to_string());
    if let Some(m) = &model {
        args.push(m);
    }
    args.extend_from_slice(&["--frames", "0..5", "--fps", "1", "-o", template.to_str().unwrap()]);
    args.extend_from_slice(&SIZE);
    args.extend_from_slice(extra);
    let output = lightshow(&args, env);
    assert!(output.status.success(), "{args:?} {env:?}: {}", stderr(&output));
}

fn assert_split_runs_equal_one(model: Option<&Path>, label: &str) {
    let dir = scratch(&format!("farm-{label}"));
    let whole = dir.join("whole");
    frames(model, &whole, &[], &[]);
    let reference = files(&whole);
    assert_eq!(reference.len(), 6);
    assert!(
        reference.windows(2).any(|w| w[0].1 != w[1].1),
        "{label}: the frames do not change with time"
    );
    for (how, k) in ["flag", "kubernetes", "slurm"]
        .iter()
        .flat_map(|h| (0..3).map(move |k| (*h, k)))
    {
        let out = dir.join(how);
        let (index, task) = (k.to_string(), (k + 10).to_string());
        let shard = format!("{k}/3");
        match how {
            "flag" => frames(model, &out, &["--shard", &shard], &[]),
            "kubernetes" => frames(
                model,
                &out,
                &[],
                &[("JOB_COMPLETION_INDEX", &index), ("LIGHTSHOW_SHARD_COUNT", "3")],
            ),
            _ => frames(
                model,
                &out,
                &[],
                &[
                    ("SLURM_ARRAY_TASK_ID", &task),
                    ("SLURM_ARRAY_TASK_MIN", "10"),
                    ("SLURM_ARRAY_TASK_COUNT", "3"),
                ],
            ),
        }
    }
    for how in ["flag", "kubernetes", "slurm"] {
        assert_eq!(
            files(&dir.join(how)),
            reference,
            "{label}: 3 shards by {how} differ from one run"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn shards_equal_one_run_for_the_showcase() {
    assert_split_runs_equal_one(None, "showcase");
}

#[test]
fn shards_equal_one_run_for_a_gltf_animation() {
    assert_split_runs_equal_one(
        Some(&sample("RiggedSimple/glTF-Binary/RiggedSimple.glb")),
        "rigged",
    );
}

#[test]
fn a_killed_run_resumed_equals_one_run() {
    let dir = scratch("farm-resume");
    let whole = dir.join("whole");
    frames(None, &whole, &[], &[]);
    let resumed = dir.join("resumed");
    let template = resumed.join("{frame:04}.png");
    let mut child = Command::new(env!("CARGO_BIN_EXE_lightshow"))
        .args([
            "render",
            "--frames",
            "0..5",
            "--fps",
            "1",
            "--frames-in-flight",
            "1",
            "-o",
        ])
        .arg(&template)
        .args(SIZE)
        .env_remove("LIGHTSHOW_DEVICE")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Killed once a couple of frames are out: wherever the run then is.
    let started = Instant::now();
    let count = || {
        std::fs::read_dir(&resumed).map_or(0, |d| {
            d.filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "png"))
                .count()
        })
    };
    while count() < 2 && started.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let done = count();
    assert!(done >= 2, "the run wrote {done} frames before it was killed");
    frames(None, &resumed, &["--skip-existing"], &[]);
    let finished = files(&resumed);
    assert_eq!(finished, files(&whole), "killed after {done} frames and resumed");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn array_tasks_never_lose_output() {
    let dir = scratch("farm-array");
    let model = sample("BoxTextured/glTF-Binary/BoxTextured.glb");
    let one = dir.join("one.png");
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "3"),
        ("SLURM_ARRAY_TASK_MIN", "0"),
        ("SLURM_ARRAY_TASK_COUNT", "8"),
    ];
    let mut args = vec!["render", model.to_str().unwrap(), "-o", one.to_str().unwrap()];
    args.extend_from_slice(&SIZE);
    // One image for 8 tasks: task 3 has nothing, and says so, non-zero.
    assert_fails_with(&lightshow(&args, &slurm), "--inputs LIST.txt");
    assert!(!one.exists());
    let kubernetes = [("JOB_COMPLETION_INDEX", "2"), ("LIGHTSHOW_SHARD_COUNT", "4")];
    assert_fails_with(&lightshow(&args, &kubernetes), "shard 2/4 has nothing to render");
    args.push("--allow-empty-shard");
    assert!(lightshow(&args, &slurm).status.success());

    // One model per task: the index picks the list's line.
    let models = [
        "BoxTextured/glTF-Binary/BoxTextured.glb",
        "RiggedSimple/glTF-Binary/RiggedSimple.glb",
    ];
    let list = dir.join("models.txt");
    let lines: Vec<String> = models.iter().map(|m| sample(m).display().to_string()).collect();
    std::fs::write(&list, format!("# one a line\n{}\n", lines.join("\n"))).unwrap();
    let out = dir.join("out/{model}.png");
    for task in ["0", "1"] {
        let mut args = vec![
            "render",
            "--inputs",
            list.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(&SIZE);
        let env = [
            ("SLURM_ARRAY_TASK_ID", task),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ];
        let output = lightshow(&args, &env);
        assert!(output.status.success(), "task {task}: {}", stderr(&output));
    }
    let written: Vec<String> = files(&dir.join("out")).into_iter().map(|f| f.0).collect();
    assert_eq!(written, ["BoxTextured.png", "RiggedSimple.png"]);
    // Each equals that model rendered alone.
    let alone = dir.join("alone.png");
    let mut args = vec!["render", lines[1].as_str(), "-o", alone.to_str().unwrap()];
    args.extend_from_slice(&SIZE);
    assert!(lightshow(&args, &[]).status.success());
    assert_eq!(
        std::fs::read(dir.join("out/RiggedSimple.png")).unwrap(),
        std::fs::read(&alone).unwrap()
    );
    // A third task of two inputs has none, and fails; {model} is required for a list.
    let mut args = vec![
        "render",
        "--inputs",
        list.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&SIZE);
    assert_fails_with(
        &lightshow(
            &args,
            &[("JOB_COMPLETION_INDEX", "2"), ("LIGHTSHOW_SHARD_COUNT", "3")],
        ),
        "has no input",
    );
    let flat = dir.join("flat.png");
    let mut args = vec![
        "render",
        "--inputs",
        list.to_str().unwrap(),
        "-o",
        flat.to_str().unwrap(),
    ];
    args.extend_from_slice(&SIZE);
    assert_fails_with(&lightshow(&args, &[]), "put {model} in it");
    std::fs::remove_dir_all(dir).unwrap();
}

/// Two images that would get one name are refused before anything renders, for every kind of
/// sequence: a turntable, a views file, a frame range, and a show's views × frames; the
/// message names both images, and nothing is written.
#[test]
fn names_that_collide_are_refused_for_every_kind_of_sequence() {
    let dir = scratch("farm-collisions");
    let model = sample("BoxAnimated/glTF-Binary/BoxAnimated.glb");
    let model = model.to_str().unwrap();
    let views = dir.join("views.txt");
    std::fs::write(&views, "0,0\n90,10\n").unwrap();
    let show =
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("examples/shows/gltf-effects.toml");
    let out = |name: &str| dir.join("out").join(name).to_str().unwrap().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                model.into(),
                "--turntable".into(),
                "4".into(),
                "-o".into(),
                out("tt_{frame:04}.png"),
            ],
            "view 0, frame 0 and view 1, frame 0",
        ),
        (
            vec![
                model.into(),
                "--views".into(),
                views.to_str().unwrap().into(),
                "-o".into(),
                out("v.png"),
            ],
            "view 0, frame 0 and view 1, frame 0",
        ),
        (
            vec![
                model.into(),
                "--frames".into(),
                "0..3".into(),
                "-o".into(),
                out("{view}.png"),
            ],
            "view 0, frame 0 and view 0, frame 1",
        ),
        (
            vec![
                show.to_str().unwrap().into(),
                "--frames".into(),
                "0..1".into(),
                "-o".into(),
                out("{frame}.png"),
            ],
            "view 0, frame 0 and view 1, frame 0",
        ),
    ];
    for (args, says) in cases {
        let mut all: Vec<&str> = vec!["render"];
        all.extend(args.iter().map(String::as_str));
        all.extend_from_slice(&SIZE);
        let output = lightshow(&all, &[]);
        assert_fails_with(&output, says);
        assert_fails_with(&output, "would both be written to");
        assert!(!dir.join("out").exists(), "{all:?} wrote something");
    }
    // With the placeholders each needs, each renders.
    let mut all = vec!["render", model, "--turntable", "2", "-o"];
    let named = out("tt_{view}.png");
    all.push(&named);
    all.extend_from_slice(&SIZE);
    let output = lightshow(&all, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    std::fs::remove_dir_all(dir).unwrap();
}
