#!/usr/bin/env bash
# The Kubernetes Indexed Job of docs/farm.md: validated against the batch/v1 Job schema with
# kubernetes-validate (from PyPI, into a virtual environment under target/), and its
# container's command run locally for every index (scripts/kubernetes-test.py says how).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/kubernetes-venv
if [ ! -x "$venv/bin/kubernetes-validate" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check kubernetes-validate==1.37.0
fi
cargo build --quiet --bin lightshow
PATH="$PWD/$venv/bin:$PATH" "$venv/bin/python" scripts/kubernetes-test.py "$PWD/target/debug/lightshow"
