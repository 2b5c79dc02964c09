#!/usr/bin/env bash
# Every test: formatting, lints, native tests (unit, known-answer, cross-crate, doc),
# the wasm build check, the core's tests and golden digest under node, the page's unit
# tests, types and module graph, and the page in headless Chromium. This is what CI runs
# (.ci/run, with GLIDER_REQUIRE_SHARED_DATA=1 so no test may skip for want of
# ../shared/data; DEVELOPERS.md).
set -euo pipefail
cd "$(dirname "$0")/.."
# A bless variable left in the environment would rewrite goldens instead of checking them.
unset GLIDER_BLESS GLIDER_VIEW_BLESS
# Every golden file: the end of this script fails if any of them changed.
GOLDENS=(crates/core/tests/golden crates/formats/tests/golden crates/view/tests/golden docs/schemas episodes)
./scripts/setup.sh browser

step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "no tracked file is a copy of a repository-origin file under ../shared"
scripts/check-no-shared-copies.py

step "cargo clippy --all-targets -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo doc -D warnings"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace

step "native tests (the Mission View's golden images render on lavapipe)"
cargo test --workspace

step "gliderflight 1.2.1, dbdreader 0.6.3, netCDF4 1.7.2, SciPy 1.17.1, pyarrow 26.0.1 and the IOOS compliance checker 6.1.0 themselves (PyPI, pinned venv) against the CLI"
cargo build -p glider_cli
tests/gliderflight/run.sh "${CARGO_TARGET_DIR:-target}/debug/glider-range"

step "RESULTS.md is the default benchmark's current table (scripts/results.sh rewrites it)"
results="${CARGO_TARGET_DIR:-target}/results-check"
"${CARGO_TARGET_DIR:-target}/debug/glider-range" bench --no-parquet --out "$results" >/dev/null
"${CARGO_TARGET_DIR:-target}/debug/glider-range" report "$results" --out "$results/RESULTS.md" >/dev/null
if ! diff -u RESULTS.md "$results/RESULTS.md"; then
  echo "RESULTS.md is stale: run scripts/results.sh and commit it, saying why the numbers moved" >&2
  exit 1
fi

step "cargo fuzz smoke run (only where a nightly toolchain is installed)"
if rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
  # A generous per-input timeout: the smoke run should catch hangs, not a busy machine.
  FUZZ_TIMEOUT=120 ./scripts/fuzz.sh 10
else
  echo "no nightly toolchain: the stable mutation smoke test (tests/tests/fuzz_smoke.rs) ran instead"
fi

step "glider_core builds for wasm32 and pulls in no platform crate"
cargo check -p glider_core --target wasm32-unknown-unknown
if cargo tree -p glider_core -e normal --prefix none | grep -E '^(wasm-bindgen|web-sys|js-sys|wgpu) '; then
  echo "glider_core must not depend on platform crates" >&2
  exit 1
fi

step "glider_core tests and golden digest in wasm under node (wasm-pack test --node)"
wasm-pack test --node crates/core

step "glider_formats import digests, the artifact bundle and the packs rebuilt from the compact relief in wasm under node equal the native goldens (wasm-pack)"
wasm-pack test --node crates/formats --test import_golden --test bundle_golden --test slocum_real --test builtin

step "the page's unit tests (node --test), types (tsc --checkJs); no module cycle in the Rust crates or the page"
node --test tests/page/
node_modules/.bin/tsc -p tsconfig.json --noEmit
python3 scripts/check-cycles.py

step "the Python package: the abi3 wheel (maturin), installed in a venv, pytest against the CLI's fingerprints"
cargo fmt --manifest-path python/Cargo.toml --check
cargo clippy --manifest-path python/Cargo.toml --all-targets -q -- -D warnings
wheel=$(./scripts/build-wheel.sh)
target/py-venv/bin/python -m pip install -q --force-reinstall --no-deps "$wheel"
target/py-venv/bin/python -m pytest -q -p no:cacheprovider python/tests --doctest-modules \
  "$(target/py-venv/bin/python -c 'import glider_range; print(glider_range.__file__)')"

step "page in headless Chromium"
./scripts/build-web.sh
node tests/browser/smoke.mjs
node tests/browser/walk.mjs
node tests/browser/lessons.mjs
node tests/browser/gallery.mjs
node tests/browser/planner.mjs
node tests/browser/report.mjs
node tests/browser/robust.mjs
node tests/browser/audit.mjs
node tests/browser/csp.mjs
node tests/browser/view.mjs

step "no golden file was rewritten (stage or commit a blessed golden before running this)"
if ! git diff --exit-code --stat -- "${GOLDENS[@]}" || [ -n "$(git status --porcelain --untracked-files=all -- "${GOLDENS[@]}" | grep '^??' || true)" ]; then
  git status --short -- "${GOLDENS[@]}" >&2
  echo "golden files differ from the index: a test wrote them. Review, then commit them with a reason." >&2
  exit 1
fi
