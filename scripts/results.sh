#!/usr/bin/env bash
# Regenerates RESULTS.md: the default benchmark (`glider-range bench`, the robust preset: four
# seeded families × every built-in planner × seeds 1..30), release build, then its tables as
# Markdown (`glider-range report DIR --out RESULTS.md`). About 10 s after the build; the
# results are deterministic, so a rerun on any machine writes the same file.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p glider_cli
out="${CARGO_TARGET_DIR:-target}/results"
./target/release/glider-range bench --no-parquet --out "$out" >/dev/null
./target/release/glider-range report "$out" --out RESULTS.md
