//! A mutation fuzzer for the show-file parser: starts from the example shows in
//! `examples/shows/`, changes their TOML structurally (numbers swapped for hostile values —
//! NaN, infinities, zero, huge — strings for other names and paths, keys dropped or misspelt,
//! array entries duplicated or removed, values moved elsewhere) or as text (characters
//! flipped, lines cut, fragments spliced) or the paths it names (escapes, absolute paths,
//! schemes, bad escapes, NUL, and a FIFO, device links, links out of the folder and a loop
//! planted beside it: `fuzz_common::hazards`), then loads each result from a planted copy of
//! the shows' folder and poses every view. Any
//! outcome but a show or a typed error — a panic, or a run past five seconds — is saved under
//! `target/fuzz-show/` and counted.
//!
//! ```text
//! cargo run --release --example fuzz_show -- 900            # 15 minutes
//! cargo run --release --example fuzz_show -- --replay FILE  # one saved input, with a backtrace
//! ```

mod fuzz_common;

use std::path::{Path, PathBuf};

use fuzz_common::{Campaign, Rng, hazards, seconds_and_seed};
use lightshow_show::Show;
use toml::Value;

const HOSTILE_FLOATS: [f64; 12] = [
    0.0,
    -0.0,
    -1.0,
    1e-45,
    1e-7,
    1e7,
    3.4e38,
    1e39,
    -1e39,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

const HOSTILE_INTEGERS: [i64; 9] = [0, -1, 1, 2, 7, 65536, 4_294_967_295, 4_294_967_296, i64::MAX];

/// Names and paths a show might hold: valid ones in the wrong place, near misses, empties.
const STRINGS: [&str; 16] = [
    "",
    "phong",
    "pbr",
    "spot",
    "exp2",
    "mask",
    "showcase",
    "empty",
    "chrome",
    "glass",
    "textures/rug-weave.png",
    "textures/brick-heights.png",
    "showcase.toml",
    "../../tests/data/gltf/Box/glTF-Binary/Box.glb",
    "#ff00ff",
    "#zzzzzz",
];

/// Every path to a value inside `v`, as keys and indices.
fn paths(v: &Value, prefix: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(prefix.clone());
    match v {
        Value::Table(map) => {
            for (k, child) in map {
                prefix.push(Value::String(k.clone()));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                prefix.push(Value::Integer(i as i64));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, key| match (key, v) {
        (Value::String(k), Value::Table(t)) => t.get_mut(k).unwrap(),
        (Value::Integer(i), Value::Array(a)) => &mut a[*i as usize],
        _ => unreachable!("paths come from the same value"),
    })
}

/// One structural change.
fn mutate_value(root: &mut Value, rng: &mut Rng) {
    let mut all = Vec::new();
    paths(root, &mut Vec::new(), &mut all);
    let path = all[rng.below(all.len())].clone();
    let moved = {
        let other = &all[rng.below(all.len())];
        at(&mut root.clone(), other).clone()
    };
    let target = at(root, &path);
    match (rng.below(5), &mut *target) {
        (0 | 1, Value::Float(_)) => *target = Value::Float(HOSTILE_FLOATS[rng.below(12)]),
        (0 | 1, Value::Integer(_)) => *target = Value::Integer(HOSTILE_INTEGERS[rng.below(9)]),
        (0, Value::String(_)) => *target = Value::String(STRINGS[rng.below(16)].to_string()),
        // Paths the show names: escapes, schemes, special files (fuzz_common::hazards).
        (1, Value::String(own)) => *target = Value::String(hazards::mangle(own, rng)),
        (0, Value::Array(items)) if !items.is_empty() => {
            let copy = items[rng.below(items.len())].clone();
            items.push(copy);
        }
        (1, Value::Array(items)) if !items.is_empty() => {
            items.remove(rng.below(items.len()));
        }
        (2, Value::Table(map)) if !map.is_empty() => {
            let key = map.keys().nth(rng.below(map.len())).unwrap().clone();
            let value = map.remove(&key).unwrap();
            if rng.below(2) == 0 {
                // A misspelling: one character dropped.
                let mut k: Vec<char> = key.chars().collect();
                k.remove(rng.below(k.len()));
                map.insert(k.into_iter().collect(), value);
            }
        }
        (3, _) => *target = moved,
        _ => {
            *target = match rng.below(3) {
                0 => Value::Float(HOSTILE_FLOATS[rng.below(12)]),
                1 => Value::Integer(HOSTILE_INTEGERS[rng.below(9)]),
                _ => Value::String(STRINGS[rng.below(16)].to_string()),
            }
        }
    }
}

/// Text damage: a character changed, a cut, a splice of another part of the file.
fn mutate_text(text: &mut String, rng: &mut Rng) {
    if text.is_empty() {
        return;
    }
    let mut chars: Vec<char> = text.chars().collect();
    match rng.below(4) {
        0 => {
            let i = rng.below(chars.len());
            chars[i] = ['[', ']', '=', '"', '\n', '#', ',', '{', '}', '.', 'é', '\0'][rng.below(12)];
        }
        1 => chars.truncate(rng.below(chars.len())),
        2 => {
            let (a, b) = (rng.below(chars.len()), rng.below(chars.len()));
            let chunk: Vec<char> = chars[a.min(b)..a.max(b)].to_vec();
            let at = rng.below(chars.len());
            chars.splice(at..at, chunk);
        }
        _ => {
            let at = rng.below(chars.len());
            let fragment = [
                "\n[[view]]\ncamera = \"x\"\n",
                "\n[fog]\n",
                "= =",
                "\n[[mesh]]\n",
                "[[[",
                "\"\"\"",
            ];
            chars.splice(at..at, fragment[rng.below(fragment.len())].chars());
        }
    }
    *text = chars.into_iter().collect();
}

/// Loads `text` as if it were `path`, and poses every view of the result.
fn exercise(text: &str, path: &Path) -> Result<usize, String> {
    let show = Show::parse(text, path).map_err(|e| e.to_string())?;
    let mut objects = show.pose(0.0).objects.len();
    for &view in &show.views {
        objects += show.pose_view(0.5, view).objects.len();
    }
    Ok(objects)
}

fn main() {
    let shows = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/shows");
    if std::env::args().nth(1).as_deref() == Some("--replay") {
        let path = PathBuf::from(std::env::args().nth(2).expect("--replay FILE"));
        let text = std::fs::read_to_string(&path).unwrap();
        // Saved inputs keep the seed's folder for their relative paths.
        println!("{:?}", exercise(&text, &shows.join("replayed.toml")));
        return;
    }
    let (seconds, seed) = seconds_and_seed();
    let mut corpus: Vec<(String, Value)> = std::fs::read_dir(&shows)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                Value::Table(toml::from_str(&text).unwrap()),
            )
        })
        .collect();
    corpus.sort_by(|a, b| a.0.cmp(&b.0));
    println!(
        "fuzzing the show parser for {seconds} s from {} example shows, seed {seed}",
        corpus.len()
    );
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fuzz-show");
    // The shows load from a planted copy of their folder (textures, models and hazards).
    let arena = hazards::arena(&out.join("arena"));
    copy_tree(&shows, &arena);
    let mut campaign = Campaign::start(&out);
    let mut rng = Rng(seed);
    while campaign.elapsed().as_secs() < seconds {
        let (name, value) = &corpus[rng.below(corpus.len())];
        let mut value = value.clone();
        for _ in 0..1 + rng.below(3) {
            mutate_value(&mut value, &mut rng);
        }
        let mut text = match &value {
            Value::Table(t) => toml::to_string(t).unwrap_or_default(),
            _ => String::new(),
        };
        if rng.below(3) == 0 {
            mutate_text(&mut text, &mut rng);
        }
        let path = arena.join(name);
        let names_a_file = ["model", "texture", "_map", "file", "sky", "environment"]
            .iter()
            .any(|k| text.contains(k));
        let outcome = campaign.run(name, text.as_bytes(), || exercise(&text, &path));
        // Parsed far enough to resolve a path: accepted, or refused at one.
        let reached = match &outcome {
            Some(Ok(_)) => true,
            Some(Err(e)) => [
                "outside",
                "absolute path",
                "URI",
                "regular file",
                "No such file",
                "cannot be used as a file name",
            ]
            .iter()
            .any(|m| e.contains(m)),
            None => false,
        };
        if names_a_file && reached {
            campaign.reached_files += 1;
        }
    }
    campaign.finish("loaded");
}

/// Copies `from` into `to`, folders and files (the example shows with their textures and
/// models).
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}
