//! Every default docs/cli.md's "Defaults" table states, against the binary: each row against
//! what `--help` says (clap prints the defaults the code sets), every default `--help` states
//! against a row, so that neither side changes alone; and the defaults the help can only
//! describe in prose (the image size, the time) by rendering without the flag.

mod bin_support;

use std::collections::BTreeMap;
use std::path::Path;

use bin_support::{lightshow, scratch, stderr};

/// (command, flag) → default, from the document's table.
fn documented() -> BTreeMap<(String, String), String> {
    let doc =
        std::fs::read_to_string(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("docs/cli.md"))
            .unwrap();
    let table = doc
        .split("## Defaults")
        .nth(1)
        .expect("docs/cli.md has a Defaults section");
    table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| command") && !l.starts_with("|---"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            assert_eq!(cells.len(), 3, "a row is | command | flag | default |: {l}");
            (
                (cells[0].to_string(), cells[1].trim_matches('`').to_string()),
                cells[2].to_string(),
            )
        })
        .collect()
}

/// flag → default, as `lightshow COMMAND --help` states it: `[default: X]`, or `(default: X)`
/// in the flag's description.
fn stated(command: &str) -> BTreeMap<String, String> {
    let output = lightshow(&[command, "--help"], &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    let help = String::from_utf8_lossy(&output.stdout).into_owned();
    let mut out = BTreeMap::new();
    let mut flag: Option<String> = None;
    let mut text = String::new();
    let finish = |flag: &Option<String>, text: &str, out: &mut BTreeMap<String, String>| {
        let Some(flag) = flag else { return };
        for (open, close) in [("[default: ", "]"), ("(default: ", ")")] {
            if let Some(start) = text.find(open) {
                let rest = &text[start + open.len()..];
                out.insert(flag.clone(), rest[..rest.find(close).unwrap()].to_string());
            }
        }
    };
    for line in help.lines() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if (2..=6).contains(&indent) && trimmed.starts_with('-') {
            finish(&flag, &text, &mut out);
            text.clear();
            let long = trimmed
                .split([' ', ','])
                .find(|w| w.starts_with("--"))
                .map(|w| w.split('=').next().unwrap().to_string());
            flag = long;
        }
        text.push(' ');
        text.push_str(trimmed);
    }
    finish(&flag, &text, &mut out);
    out
}

#[test]
fn every_documented_default_is_the_binarys() {
    let documented = documented();
    assert!(documented.len() >= 10, "{documented:?}");
    for command in ["render", "conform"] {
        let stated = stated(command);
        for ((c, flag), default) in documented.iter().filter(|((c, _), _)| c == command) {
            assert_eq!(
                stated.get(flag),
                Some(default),
                "docs/cli.md says `{c} {flag}` defaults to `{default}`; --help says {:?}",
                stated.get(flag)
            );
        }
        for (flag, default) in &stated {
            assert!(
                documented.contains_key(&(command.to_string(), flag.clone())),
                "`{command} {flag}` defaults to `{default}` but docs/cli.md's Defaults table has no row for it"
            );
        }
    }
}

/// The defaults `--help` can only describe: a model renders at 1280×720 at time 0.
#[test]
fn prose_defaults_hold_when_rendering() {
    let dir = scratch("cli-defaults");
    let model = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .join("tests/data/gltf/BoxAnimated/glTF-Binary/BoxAnimated.glb");
    let (plain, at_zero, later) = (dir.join("a.png"), dir.join("b.png"), dir.join("c.png"));
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec!["render", model.to_str().unwrap(), "-o", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let output = lightshow(&args, &[]);
        assert!(output.status.success(), "{}", stderr(&output));
        image::open(out).unwrap().to_rgba8()
    };
    let image = run(&plain, &[]);
    assert_eq!(image.dimensions(), (1280, 720), "the default size");
    // (Compared as booleans: an image's Debug output is megabytes.)
    assert!(run(&at_zero, &["--time", "0"]) == image, "the default time is 0");
    assert!(
        run(&later, &["--time", "0.6"]) != image,
        "the model moves, so time shows"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
