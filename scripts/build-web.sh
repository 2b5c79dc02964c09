#!/usr/bin/env bash
# Builds the static site into web/dist/ (ignored by git): the science worker's wasm core
# (pkg/), the files worker's file readers (pkg-files/) and the Mission View (pkg-view/)
# (release, wasm-bindgen 0.2.130 --target web, then npm binaryen's wasm-opt -O3; never
# Debian's binaryen, see ../shared/TOOLCHAIN.md), the page's modules, styles, vendored uPlot, the
# service worker, the coastline, and a COG the page reads by range requests. Records the
# wasm sizes, raw and gzip, in web/dist/build-info.json.
# `build-web.sh node` also writes the nodejs-target modules for benchmarks (target/wasm-node).
#
# Only what changed is rebuilt: the inputs are hashed (SHA-256 of every file the wasm is
# built from, and of the page's files, with the tool versions and this script). When the
# wasm's inputs are unchanged, the optimized modules of the last build
# (target/web-build/) are reused without running cargo, wasm-bindgen or wasm-opt; when
# nothing changed at all, web/dist is left as it is. Each skip is said.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=${CARGO_TARGET_DIR:-target}
cache=$target_dir/web-build
dist=web/dist
digest() { find "$@" -type f -not -path 'web/dist/*' -print0 2>/dev/null | sort -z | xargs -0 -r sha256sum | sha256sum | cut -c1-64; }
wasm_inputs=$({
  digest crates Cargo.toml Cargo.lock episodes tests/data/flight
  rustc --version; wasm-bindgen --version; node_modules/.bin/wasm-opt --version; sha256sum "$0"
} | sha256sum | cut -c1-64)
source scripts/shared-data.sh
# The field audit's built-in examples: real deployments read from ../shared/data (never
# committed, DEVELOPERS.md); (name, flight files, caches) per example.
audit_examples=(
  "maria997|maria997/realtime_raw|maria997/cac|C-PROOF Slocum maria 997, Saanich Inlet BC, 2022-06-14..16"
  "rosie713|rosie713/realtime_raw|rosie713/cac|C-PROOF Slocum rosie 713, off Calvert Island BC, 2019-06-20"
  "bass-2016|bass-20160909T1733/binary|bass-20160909T1733/cac|USF Slocum bass, east Florida shelf, 2016-09-09..10"
)
page_inputs=$({
  echo "$wasm_inputs"
  for e in "${audit_examples[@]}"; do IFS='|' read -r _ files cac _ <<<"$e"; digest "$SHARED_DATA/glider/$files" "$SHARED_DATA/glider/$cac"; done
  digest web examples/planners node_modules/uplot/dist node_modules/pyodide/package.json \
    tests/data/formats/geotiff-derived/gom_cog_large.tif episodes/region/gulf_gshhg_h.geojson
} | sha256sum | cut -c1-64)
node_module() {
  [ "${1:-}" != "node" ] || [ -f target/wasm-node/glider_web_files.js ]
}
if [ -f "$dist/.inputs-sha256" ] && [ "$(cat "$dist/.inputs-sha256")" = "$page_inputs" ] && node_module "${1:-}"; then
  echo "web/dist is current (inputs sha256:${page_inputs:0:16}…): nothing rebuilt"
  exit 0
fi
rm -rf "$dist"
mkdir -p "$dist/data" "$dist/app" "$dist/vendor"
if [ -f "$cache/inputs-sha256" ] && [ "$(cat "$cache/inputs-sha256")" = "$wasm_inputs" ]; then
  echo "the wasm's inputs are unchanged (sha256:${wasm_inputs:0:16}…): reusing $cache, no cargo, wasm-bindgen or wasm-opt"
else
  cargo build --release -p glider_web -p glider_web_files -p glider_view --target wasm32-unknown-unknown
  wasm=$target_dir/wasm32-unknown-unknown/release/glider_web.wasm
  rm -rf "$cache"
  mkdir -p "$cache/pkg" "$cache/pkg-files" "$cache/pkg-view"
  opt() {
    node_modules/.bin/wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
      --enable-mutable-globals "$1" -o "$1.opt"
    mv "$1.opt" "$1"
  }
  wasm-bindgen --target web --no-typescript --out-dir "$cache/pkg" "$wasm"
  stat -c %s "$cache/pkg/glider_web_bg.wasm" > "$cache/bindgen-bytes"
  opt "$cache/pkg/glider_web_bg.wasm"
  # The file readers are a module of their own, loaded by files-worker.js when a file is read.
  wasm-bindgen --target web --no-typescript --out-dir "$cache/pkg-files" "$target_dir/wasm32-unknown-unknown/release/glider_web_files.wasm"
  opt "$cache/pkg-files/glider_web_files_bg.wasm"
  # The Mission View is a second module (wgpu), loaded by view-worker.js only when shown.
  wasm-bindgen --target web --no-typescript --out-dir "$cache/pkg-view" "$target_dir/wasm32-unknown-unknown/release/glider_view.wasm"
  opt "$cache/pkg-view/glider_view_bg.wasm"
  rm -rf target/wasm-node
  echo "$wasm_inputs" > "$cache/inputs-sha256"
fi
if ! node_module "${1:-}"; then
  cargo build --release -p glider_web -p glider_web_files --target wasm32-unknown-unknown
  for m in glider_web glider_web_files; do
    wasm-bindgen --target nodejs --no-typescript --out-dir target/wasm-node "$target_dir/wasm32-unknown-unknown/release/$m.wasm"
  done
fi
cp -r "$cache/pkg" "$cache/pkg-files" "$cache/pkg-view" "$dist/"
bg="$dist/pkg/glider_web_bg.wasm"
files_bg="$dist/pkg-files/glider_web_files_bg.wasm"
view_bg="$dist/pkg-view/glider_view_bg.wasm"
bindgen_bytes=$(cat "$cache/bindgen-bytes")
cp web/*.html web/*.js web/style.css "$dist/"
# The Content-Security-Policy allows one inline script, the planner sandbox frame's (outside.js
# puts sandbox.js in its srcdoc, which inherits the page's policy): by its SHA-256.
sandbox_sha=$(openssl dgst -sha256 -binary web/sandbox.js | base64)
sed -i "s|__SANDBOX_SHA256__|$sandbox_sha|" "$dist/index.html"
cp web/app/*.js "$dist/app/"
# Every page module preloaded from the start, so the import graph arrives in one round
# instead of one per level of imports (boot.js starts the science worker meanwhile).
preload=$(cd "$dist" && for m in app/*.js; do printf '<link rel="modulepreload" href="%s">' "$m"; done)
sed -i "s|<!-- __MODULEPRELOAD__ -->|$preload|" "$dist/index.html"
cp node_modules/uplot/dist/uPlot.esm.js node_modules/uplot/dist/uPlot.min.css "$dist/vendor/"
# Pyodide (npm, pinned) for Python planners in the sandbox: the files web/app/outside.js names.
mkdir -p "$dist/pyodide"
node --input-type=module -e 'const { PYODIDE_FILES } = await import("./web/app/outside.js"); console.log(PYODIDE_FILES.join("\n"))' |
  while read -r f; do cp "node_modules/pyodide/$f" "$dist/pyodide/"; done
cp tests/data/formats/geotiff-derived/gom_cog_large.tif episodes/region/gulf_gshhg_h.geojson "$dist/data/"
# The example outside planners the Routes tab links to (and runs in its sandbox).
mkdir -p "$dist/examples/planners"
cp examples/planners/lawnmower.mjs examples/planners/greedy_uncertainty.py "$dist/examples/planners/"
# The guided lessons (docs/lessons.md): web/lessons/index.json lists the built-in ones.
mkdir -p "$dist/lessons"
cp web/lessons/*.json "$dist/lessons/"
# Field-audit examples (docs/field-audit.md), flight files and caches only, when the
# shared folder is there; without it the page audits dropped files only.
mkdir -p "$dist/examples/field"
echo "[" > "$dist/examples/field/index.json"
sep=""
for e in "${audit_examples[@]}"; do
  IFS='|' read -r name files cac title <<<"$e"
  [ -d "$SHARED_DATA/glider/$files" ] && [ -d "$SHARED_DATA/glider/$cac" ] || { echo "field-audit example $name skipped: $SHARED_DATA/glider/$files is missing"; continue; }
  mkdir -p "$dist/examples/field/$name"
  cp "$SHARED_DATA/glider/$files"/*.sbd "$SHARED_DATA/glider/$cac"/*.cac "$dist/examples/field/$name/"
  list=$(cd "$dist/examples/field/$name" && ls | sort | sed 's/.*/"&"/' | paste -sd, -)
  printf '%s{"name": "%s", "title": "%s", "files": [%s]}\n' "$sep" "$name" "$title" "$list" >> "$dist/examples/field/index.json"
  sep=","
done
echo "]" >> "$dist/examples/field/index.json"
# The service worker's cache is named after every file it may serve, so a build that
# changes any of them (a page module, the view's wasm) replaces it, not only a new core wasm;
# it caches every page module for offline use, listed here so the list cannot go stale.
build=$(find "$dist" -type f ! -name sw.js -print0 | sort -z | xargs -0 cat | sha256sum | cut -c1-16)
modules=$(cd "$dist" && printf '"%s", ' app/*.js)
lessons=$(cd "$dist" && printf '"%s", ' lessons/*.json)
pyodide=$(cd "$dist" && printf '"%s", ' pyodide/*)
sed -i -e "s/__BUILD__/$build/" -e "s|\"__APP_MODULES__\"|${modules%, }|" -e "s|\"__LESSONS__\"|${lessons%, }|" \
  -e "s|\"__PYODIDE__\"|${pyodide%, }|" "$dist/sw.js"
node -e '
  const fs = require("fs"), zlib = require("zlib");
  const [bg, before, out, viewBg, filesBg] = process.argv.slice(1);
  const bytes = fs.readFileSync(bg);
  const view = fs.readFileSync(viewBg);
  const files = fs.readFileSync(filesBg);
  const info = {
    wasm_bytes_before_wasm_opt: Number(before),
    wasm_bytes: bytes.length,
    wasm_gzip_bytes: zlib.gzipSync(bytes, { level: 9 }).length,
    wasm_bindgen: "0.2.130",
    wasm_opt: "binaryen 132 -O3",
    view_wasm_bytes: view.length,
    view_wasm_gzip_bytes: zlib.gzipSync(view, { level: 9 }).length,
    files_wasm_bytes: files.length,
    files_wasm_gzip_bytes: zlib.gzipSync(files, { level: 9 }).length,
  };
  fs.writeFileSync(out, JSON.stringify(info, null, 2) + "\n");
  console.log(`wasm: ${info.wasm_bytes} bytes (${info.wasm_gzip_bytes} gzip; ${before} before wasm-opt)`);
  console.log(`view wasm: ${info.view_wasm_bytes} bytes (${info.view_wasm_gzip_bytes} gzip)`);
  console.log(`files wasm: ${info.files_wasm_bytes} bytes (${info.files_wasm_gzip_bytes} gzip)`);
' "$bg" "$bindgen_bytes" "$dist/build-info.json" "$view_bg" "$files_bg"
echo "$page_inputs" > "$dist/.inputs-sha256"
