#!/usr/bin/env bash
# lightshow as an engine meets it: a new crate outside the repository whose Cargo.toml has
# only the dependency line, with examples/render_gltf.rs as its main.rs, built on this machine
# as it is (no .cargo/config.toml, no environment) and run on BoxTextured.glb. Fails unless the
# PNG it writes shows the model. Run by scripts/test.sh.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo new --quiet --vcs none --name engine "$work/engine"
printf 'lightshow = { path = "%s" }\n' "$repo" >>"$work/engine/Cargo.toml"
cp "$repo/examples/render_gltf.rs" "$work/engine/src/main.rs"
cd "$work/engine"
echo "--- $work/engine/Cargo.toml"
cat Cargo.toml
# The engine's normal dependencies: the core only, none of the CLI's or the report's crates.
tree=$(cargo tree -e normal --prefix none | sed 's/ (\*)//' | sort -u)
cli_only=$(grep -E '^(clap|anyhow|indicatif|env_logger|quick-junit|regex|glob|strsim|lightshow-cli|lightshow-conform|lightshow-show) ' <<<"$tree" || true)
if [ -n "$cli_only" ]; then
  echo "outside crate: the core pulls in CLI or report crates:" >&2
  echo "$cli_only" >&2
  exit 1
fi
echo "outside crate: $(wc -l <<<"$tree") crates in its normal dependency tree (itself included), none CLI- or report-only"
# From the new crate's folder: cargo reads no configuration of the repository's.
cargo run --quiet -- "$repo/tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb" box.png
# The same file the example writes inside the repository: same code, same device, same bytes.
(cd "$repo" && cargo run --quiet --example render_gltf -- \
  tests/data/gltf/BoxTextured/glTF-Binary/BoxTextured.glb "$work/inside.png")
cmp box.png "$work/inside.png"
echo "outside crate: box.png ($(wc -c <box.png) bytes) equals the in-repository example's"
# A uniform image compresses to a few KB; the textured box is some 50 KB.
size=$(wc -c <box.png)
if [ "$size" -lt 20000 ]; then
  echo "outside crate: box.png is only $size bytes: the model did not render" >&2
  exit 1
fi
