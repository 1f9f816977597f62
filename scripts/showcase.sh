#!/usr/bin/env bash
# Renders the built-in showcase scene to showcase.png (or the path given), offscreen.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/install-deps.sh
out="${1:-showcase.png}"
cargo run --release --quiet -- render -o "$out" --width 1920 --height 1080 --timings
