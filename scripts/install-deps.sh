#!/usr/bin/env bash
# Installs what lightshow needs to build and run on Debian 12 / Ubuntu, only where missing:
# the Vulkan loader, Mesa's CPU driver (lavapipe), the Khronos validation layer, and the static
# shaderc/glslang/SPIRV-Tools libraries that build.rs links, and whatever the sourcing script
# lists in `extra_packages`. Uses sudo when not root.
# Sourced by scripts/showcase.sh and scripts/test.sh.
set -euo pipefail

packages=(mesa-vulkan-drivers libvulkan1 libvulkan-dev vulkan-validationlayers libshaderc-dev
          build-essential ca-certificates curl
          # the window viewer under a virtual X server; winit loads these at run time
          xvfb xauth libxkbcommon-x11-0 libxcursor1 libxrandr2 libxi6 libx11-xcb1)
# What the sourcing script needs besides (scripts/test.sh: Chromium, for the report's test).
packages+=(${extra_packages[@]+"${extra_packages[@]}"})
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "lightshow: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Rust 1.85 or newer (edition 2024). Debian's own cargo is too old, so use rustup.
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
  export PATH="$HOME/.cargo/bin:$PATH"
fi
if ! command -v cargo >/dev/null 2>&1; then
  echo "lightshow: installing Rust with rustup" >&2
  curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal -c rustfmt,clippy
  export PATH="$HOME/.cargo/bin:$PATH"
fi
rust_minor=$(rustc --version | sed -E 's/^rustc 1\.([0-9]+).*/\1/')
if [ "$rust_minor" -lt 85 ]; then
  echo "lightshow needs Rust 1.85 or newer; found $(rustc --version). Run: rustup update stable" >&2
  exit 1
fi
