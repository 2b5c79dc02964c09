#!/usr/bin/env bash
# Builds the glider_range wheel (abi3: one wheel for CPython 3.11 and later) into
# target/wheels with maturin from a venv at target/py-venv (made, and the pinned
# python/requirements-test.txt installed, when missing), and prints the wheel's path. The
# wheel installs without Rust: `pip install target/wheels/glider_range-*.whl`.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${GLIDER_PY_VENV:-target/py-venv}"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
# Already satisfied pins install nothing (and need no network).
"$venv/bin/python" -m pip install -q -r python/requirements-test.txt
rm -f target/wheels/glider_range-*.whl
"$venv/bin/maturin" build --release --quiet -m python/Cargo.toml --out target/wheels >&2
ls target/wheels/glider_range-*.whl
