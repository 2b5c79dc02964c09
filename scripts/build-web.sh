#!/usr/bin/env bash
# Builds the wasm core for the page (web/pkg) and for node benchmarks (target/wasm-node).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p glider_web --target wasm32-unknown-unknown
wasm=target/wasm32-unknown-unknown/release/glider_web.wasm
wasm-bindgen --target web --no-typescript --out-dir web/pkg "$wasm"
# A Cloud-Optimized GeoTIFF the page can read windows of by HTTP range requests.
mkdir -p web/data
cp tests/data/formats/geotiff-derived/gom_cog_large.tif web/data/
if [ "${1:-}" = "node" ]; then
  wasm-bindgen --target nodejs --no-typescript --out-dir target/wasm-node "$wasm"
fi
