#!/usr/bin/env bash
# Renders, with F3D 4.0.0 from PyPI (offscreen, EGL on Mesa's llvmpipe), the silhouettes that
# tests/reference_masks.rs compares lightshow's with, into tests/data/reference-masks/ (masks,
# the still models they use and manifest.json: models, times, cameras, F3D's version). Run it
# after adding a model to scripts/reference_masks.py, and look at the masks before committing.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=()
for p in libegl1 libgl1-mesa-dri; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
python3 -m pip install --quiet 'f3d==4.0.0'
python3 scripts/reference_masks.py
