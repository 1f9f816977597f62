//! The mutation list (`crates/mutate/mutations.toml`) stays runnable: every entry's `find`
//! occurs exactly once in its file, so code that moves cannot silently retire a mutation
//! (the mutation tool refuses such an entry, but only when it is run).

use std::path::Path;

#[test]
fn every_find_occurs_exactly_once() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let list = std::fs::read_to_string(root.join("crates/mutate/mutations.toml")).expect("the mutation list");
    let list: toml::Table = list.parse().expect("the mutation list is TOML");
    let mutations = list["mutation"].as_array().expect("[[mutation]] entries");
    assert!(mutations.len() > 100, "{} mutations", mutations.len());
    let stale: Vec<String> = mutations
        .iter()
        .filter_map(|m| {
            let field = |name: &str| m[name].as_str().expect("string fields").to_owned();
            let (name, file, find) = (field("name"), field("file"), field("find"));
            let text = std::fs::read_to_string(root.join(&file)).unwrap_or_default();
            let count = text.matches(find.as_str()).count();
            (count != 1).then(|| format!("`{name}`: its find occurs {count} times in {file}"))
        })
        .collect();
    assert!(
        stale.is_empty(),
        "stale mutations (update their find):\n{}",
        stale.join("\n")
    );
}
