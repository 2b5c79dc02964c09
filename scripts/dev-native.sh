#!/usr/bin/env bash
# For working on the Python package: builds the native module (release) and puts it in
# python/glider_range/ (gitignored), so `PYTHONPATH=python` imports the package from the
# source tree without a wheel. Replaces the file by a rename, so running interpreters keep
# the copy they loaded.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --manifest-path python/Cargo.toml --features pyo3/extension-module
cp python/target/release/lib_glider_range.so python/glider_range/.native.tmp
mv python/glider_range/.native.tmp python/glider_range/_glider_range.abi3.so
