//! A mutation fuzzer for the glTF importer: starts from the sample models in
//! `tests/data/gltf/`, changes their JSON structurally (numbers swapped for hostile values,
//! keys dropped, array entries duplicated or removed) or their bytes (flips, overwrites,
//! truncations, splices) or the URIs of its buffers and images (escapes out of the folder,
//! absolute paths, `file:` and other schemes, malformed and non-UTF-8 percent-escapes, NUL
//! bytes, and names of a FIFO, symlinks to devices and out of the folder, a symlink loop and a
//! directory planted beside the model: `fuzz_common::hazards`), and imports each result from
//! inside that planted folder. Any outcome but `Ok` or a typed error — a panic, or a run past
//! the time limit — is saved under `target/fuzz-gltf/` and counted.
//!
//! ```text
//! cargo run --example fuzz_gltf -- 1800            # half an hour; prints execs and crashes
//! cargo run --example fuzz_gltf -- --replay FILE   # one saved input, with a backtrace
//! ```

mod fuzz_common;

use std::path::{Path, PathBuf};

use fuzz_common::{Campaign, Rng, hazards, seconds_and_seed};
use lightshow::scene::gltf::{GltfError, GltfModel};
use serde_json::Value;

/// Values that break importers: zero, negatives, off-by-one sizes, overflow bait.
const HOSTILE: [f64; 14] = [
    0.0,
    -1.0,
    1.0,
    2.0,
    3.0,
    255.0,
    65535.0,
    65536.0,
    2147483647.0,
    4294967295.0,
    4294967296.0,
    1e39,
    -1e39,
    1e-45,
];

/// A sample file split into its JSON and (for GLB) its binary chunk.
struct Seed {
    name: String,
    json: Value,
    bin: Option<Vec<u8>>,
    base: PathBuf,
}

fn seeds(root: &Path) -> Vec<Seed> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let bytes = std::fs::read(&path).unwrap();
            let (json, bin) = match path.extension().and_then(|e| e.to_str()) {
                Some("gltf") => (serde_json::from_slice(&bytes).unwrap(), None),
                Some("glb") => {
                    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
                    let json = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
                    let bin = bytes.get(20 + json_len + 8..).map(<[u8]>::to_vec);
                    (json, bin)
                }
                _ => continue,
            };
            out.push(Seed {
                name: path.strip_prefix(root).unwrap().display().to_string(),
                json,
                bin,
                base: path.parent().unwrap().to_path_buf(),
            });
        }
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// Every path to a value inside `v`, as a list of keys and indices.
fn paths(v: &Value, prefix: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(prefix.clone());
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                prefix.push(Value::String(k.clone()));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                prefix.push(Value::from(i));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, key| match key {
        Value::String(k) => &mut v[k.as_str()],
        other => &mut v[other.as_u64().unwrap() as usize],
    })
}

/// One structural change to the JSON.
fn mutate_json(json: &mut Value, rng: &mut Rng) {
    let mut all = Vec::new();
    paths(json, &mut Vec::new(), &mut all);
    let path = &all[rng.below(all.len())];
    let target = at(json, path);
    match (rng.below(4), &mut *target) {
        (0 | 1, Value::Number(_)) => *target = Value::from(HOSTILE[rng.below(HOSTILE.len())]),
        (0, Value::Array(items)) if !items.is_empty() => {
            let i = rng.below(items.len());
            let copy = items[i].clone();
            items.push(copy);
        }
        (1, Value::Array(items)) if !items.is_empty() => {
            items.remove(rng.below(items.len()));
        }
        (2, Value::Object(map)) if !map.is_empty() => {
            let key = map.keys().nth(rng.below(map.len())).unwrap().clone();
            map.remove(&key);
        }
        (3, _) => {
            // Swap in a value from elsewhere in the file (an index where an object was, …).
            let other = &all[rng.below(all.len())];
            let value = at(&mut json.clone(), other).clone();
            *at(json, path) = value;
        }
        _ => *target = Value::from(HOSTILE[rng.below(HOSTILE.len())]),
    }
}

/// Points one buffer's or image's `uri` somewhere hostile (or spells its own with escapes).
fn mutate_uri(json: &mut Value, rng: &mut Rng) {
    let kind = ["buffers", "images"][rng.below(2)];
    let Some(items) = json.get_mut(kind).and_then(Value::as_array_mut) else {
        return;
    };
    if items.is_empty() {
        return;
    }
    let pick = rng.below(items.len());
    let item = &mut items[pick];
    let own = item.get("uri").and_then(Value::as_str).unwrap_or("").to_string();
    if let Value::Object(map) = item {
        map.insert("uri".into(), Value::String(hazards::mangle(&own, rng)));
        if kind == "images" {
            map.remove("bufferView");
        }
    }
}

/// Whether any buffer or image names an external file (not the GLB chunk, not a data: URI).
fn names_a_file(json: &Value) -> bool {
    ["buffers", "images"].iter().any(|kind| {
        json.get(kind).and_then(Value::as_array).is_some_and(|items| {
            items.iter().any(|i| {
                i.get("uri")
                    .and_then(Value::as_str)
                    .is_some_and(|u| !u.starts_with("data:"))
            })
        })
    })
}

fn glb(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
    let pad = |n: usize| (4 - n % 4) % 4;
    let json_len = json.len() + pad(json.len());
    let bin_len = bin.map_or(0, |b| 8 + b.len() + pad(b.len()));
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((12 + 8 + json_len + bin_len) as u32).to_le_bytes());
    out.extend_from_slice(&(json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.extend(std::iter::repeat_n(b' ', pad(json.len())));
    if let Some(b) = bin {
        out.extend_from_slice(&((b.len() + pad(b.len())) as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(b);
        out.extend(std::iter::repeat_n(0, pad(b.len())));
    }
    out
}

/// Raw byte damage: flips, overwrites, a truncation or a splice.
fn mutate_bytes(bytes: &mut Vec<u8>, rng: &mut Rng) {
    if bytes.is_empty() {
        return;
    }
    match rng.below(4) {
        0 => {
            for _ in 0..1 + rng.below(8) {
                let i = rng.below(bytes.len());
                bytes[i] ^= 1 << rng.below(8);
            }
        }
        1 => {
            let i = rng.below(bytes.len());
            let value = [0u8, 0xff, 0x7f, 0x80][rng.below(4)];
            for b in bytes.iter_mut().skip(i).take(4) {
                *b = value;
            }
        }
        2 => bytes.truncate(rng.below(bytes.len())),
        _ => {
            let (a, b) = (rng.below(bytes.len()), rng.below(bytes.len()));
            let chunk: Vec<u8> = bytes[a.min(b)..a.max(b)].to_vec();
            let at = rng.below(bytes.len());
            bytes.splice(at..at, chunk);
        }
    }
}

fn main() {
    // `fuzz_gltf --replay FILE`: import one saved input, panicking with a backtrace.
    if std::env::args().nth(1).as_deref() == Some("--replay") {
        let path = PathBuf::from(std::env::args().nth(2).expect("--replay FILE"));
        let bytes = std::fs::read(&path).unwrap();
        let outcome = GltfModel::from_bytes(&bytes, path.parent(), &path.display().to_string());
        println!("{:?}", outcome.map(|_| "imported"));
        return;
    }
    let (seconds, seed) = seconds_and_seed();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf");
    let corpus = seeds(&root);
    println!(
        "fuzzing the glTF importer for {seconds} s from {} seed files, seed {seed}",
        corpus.len()
    );
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fuzz-gltf");
    // Each seed loads from a planted folder holding copies of its own files.
    let arenas: Vec<PathBuf> = corpus
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let model = hazards::arena(&out.join(format!("arena/{i}")));
            hazards::copy_files(&s.base, &model);
            model
        })
        .collect();
    let mut campaign = Campaign::start(&out);
    let mut rng = Rng(seed);
    while campaign.elapsed().as_secs() < seconds {
        let pick = rng.below(corpus.len());
        let (s, base) = (&corpus[pick], &arenas[pick]);
        let mut json = s.json.clone();
        for _ in 0..1 + rng.below(3) {
            if rng.below(3) == 0 {
                mutate_uri(&mut json, &mut rng);
            } else {
                mutate_json(&mut json, &mut rng);
            }
        }
        let external = names_a_file(&json);
        let text = serde_json::to_vec(&json).unwrap();
        let mut bytes = if s.bin.is_some() {
            glb(&text, s.bin.as_deref())
        } else {
            text
        };
        if rng.below(3) == 0 {
            mutate_bytes(&mut bytes, &mut rng);
        }
        let outcome = campaign.run(&s.name, &bytes, || {
            GltfModel::from_bytes(&bytes, Some(base), &s.name).map(|_| ())
        });
        // Past the parser and its checks to where files are resolved and read.
        let reached = matches!(
            outcome,
            Some(Ok(()) | Err(GltfError::Resource { .. } | GltfError::File { .. } | GltfError::Image { .. }))
        );
        if external && reached {
            campaign.reached_files += 1;
        }
    }
    campaign.finish("imported");
}
