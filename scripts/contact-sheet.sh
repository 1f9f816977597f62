#!/usr/bin/env bash
# Renders every example show (each show's first view) at 320x180 and tiles them, in file-name
# order, into docs/example-shows.png (docs/example-shows.md names them).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --bin lightshow --example contact_sheet
work=$(mktemp -d)
tiles=()
for show in examples/shows/*.toml; do
  name=$(basename "$show" .toml)
  ./target/debug/lightshow render "$show" -o "$work/$name-{view}.png" --width 320 --height 180 >/dev/null
  tiles+=("$work/$name-0.png")
done
./target/debug/examples/contact_sheet docs/example-shows.png "${tiles[@]}"
rm -rf "$work"
