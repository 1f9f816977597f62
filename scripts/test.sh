#!/usr/bin/env bash
# The whole test suite: formatting, lints, docs, unit tests, and the GPU tests on the Vulkan
# device (lavapipe when there is no GPU) with validation and synchronization validation on.
set -euo pipefail
cd "$(dirname "$0")/.."
# Chromium opens the conformance report as a person would (crates/lightshow-cli/tests/report_browser.rs).
extra_packages=(chromium)
source scripts/install-deps.sh
components=$(rustup component list --installed 2>/dev/null || true)
if command -v rustup >/dev/null 2>&1; then
  for c in rustfmt clippy; do
    grep -q "^$c" <<<"$components" || rustup component add "$c"
  done
fi
set -x
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
# The core without its default glTF importer (an engine with its own asset pipeline).
cargo clippy -p lightshow --no-default-features --lib -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --quiet
cargo test --all-targets
cargo test --doc
# The crate as a dependency of a new crate outside the repository (no configuration copied).
bash scripts/outside-crate.sh
# The farm examples on real schedulers: a one-node Slurm cluster running docs/farm.md's sbatch
# array, and the Kubernetes Job validated against its schema with its command run per index.
bash scripts/slurm-test.sh
bash scripts/kubernetes-test.sh
# The window feature: the viewer presents 30 frames under Xvfb with validation on, the
# swapchain recreated once by a resize, and no validation message.
cargo clippy --features window --lib --example viewer --test present -- -D warnings
xvfb-run -a -s "-screen 0 1280x1024x24" cargo test --features window --test present
xvfb-run -a -s "-screen 0 1280x1024x24" cargo run --features window --example viewer -- --frames 30 --resize-at 10 --validate
