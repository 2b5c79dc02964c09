#!/usr/bin/env bash
# Benchmarks reported in BENCHMARKS.md. Everything that is compared is measured in this
# one run, back to back, on this machine:
#   1. the reference mission natively and in wasm under node (three alternating rounds),
#   2. the 54-mission planner benchmark natively and in wasm under node,
#   3. criterion's view of the mission and its parts, and A* on 1000 x 1000 against pathfinding,
#   4. 100,000 passive drifters for 24 h against Parcels 4, and 10,000 for 48 h in the real
#      RTOFS field against Parcels 4 and OpenDrift (skip both with SKIP_PARCELS=1),
#   5. NetCDF-4 decode throughput natively, in wasm under node and in netCDF-C (through
#      netCDF4-python) on one 250 MB deflate file, and the peak memory of a windowed read.
#   6. the page in headless Chromium: time to interactive, the reference mission in the
#      page's worker, against the native CLI in the same run; the outside-planner sandbox
#      door's cost per call (JavaScript and Pyodide).
#   7. the Mission View: LOD build, frame time and draw calls for 1024² and 4096² terrain
#      natively on lavapipe, then in headless Chromium on WebGL2 and WebGPU (SwiftShader).
#   8. the Slocum flight models on the real bass_2014 record natively, in wasm under node
#      and in gliderflight 1.2.1 itself (three alternating rounds).
# Results go to target/bench/. `./scripts/bench.sh formats`, `page`, `view`, `drift` or `flight` runs
# that section alone.

set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
out=target/bench
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(uname -sr)" | tee "$out/machine.txt"
echo "node $(node --version), $(rustc --version)" | tee -a "$out/machine.txt"

only="${1:-all}"
want() { [ "$only" = all ] || [ "$only" = "$1" ]; }

cargo build --release -p glider_cli
./scripts/build-web.sh node

if want flight; then
  echo "== flight models: native vs wasm (node) vs gliderflight 1.2.1, bass_2014 (1241 samples), 3 rounds"
  venv="$(tests/gliderflight/venv.sh)"
  # The gliderflight case is not committed (derived from GUTILS binaries): ../shared/reference.
  source scripts/shared-data.sh
  case_dir=$SHARED_REFERENCE/gliderflight
  [ -d "$case_dir" ] || { echo "bench.sh flight: needs $case_dir (set GLIDER_SHARED_REFERENCE)" >&2; exit 1; }
  : > "$out/flight.jsonl"
  for round in 1 2 3; do
    ./target/release/glider-range bench-flight --input $case_dir/bass_2014/input.csv --params $case_dir/params.json --runs 200 \
      | sed "s/^{/{\"round\":$round,\"target\":\"native\",/" | tee -a "$out/flight.jsonl"
    node scripts/bench/wasm_flight.cjs target/wasm-node $case_dir/bass_2014/input.csv $case_dir/params.json 50 \
      | sed "s/^{/{\"round\":$round,\"target\":\"wasm-node\",/" | tee -a "$out/flight.jsonl"
    "$venv/bin/python" scripts/bench/gliderflight_time.py $case_dir/bass_2014/input.csv $case_dir/params.json 3 \
      | sed "s/^{/{\"round\":$round,\"target\":\"gliderflight\",/" | tee -a "$out/flight.jsonl"
  done
  python3 - "$out/flight.jsonl" <<'PY' | tee "$out/flight.txt"
import json, sys, statistics
rows = [json.loads(l) for l in open(sys.argv[1])]
def pick(r, target, w):
    return next(x for x in rows if x["round"] == r and x["target"] == target and x["workload"] == w)
for w in ("flight_steady", "flight_dynamic"):
    wasm_ratio, speedup = [], []
    for r in (1, 2, 3):
        n, m, g = pick(r, "native", w), pick(r, "wasm-node", w), pick(r, "gliderflight", w)
        assert n["digest"] == m["digest"], "wasm and native flight outputs differ"
        wasm_ratio.append(m["median_ms"] / n["median_ms"]); speedup.append(g["median_ms"] / n["median_ms"])
        print(f"{w} round {r}: native {n['median_ms']:.3f} ms, wasm {m['median_ms']:.3f} ms, gliderflight {g['median_ms']:.1f} ms")
    print(f"{w}: median wasm/native {statistics.median(wasm_ratio):.2f}, gliderflight/native {statistics.median(speedup):.0f}x, same digest")
PY
fi
[ "$only" = flight ] && exit 0

if want formats; then
  echo "== NetCDF-4 decode: native, wasm (node) and netCDF-C on one 250 MB deflate file, three rounds"
  venv="${HOME}/.cache/glider-range/oracle-venv"
  if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import netCDF4' 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q netCDF4==1.7.5.1.post1 numpy==2.4.6 cftime==1.6.5
  fi
  big="$out/big_deflate.nc"
  [ -s "$big" ] || "$venv/bin/python" scripts/bench/make_big_netcdf.py "$big"
  ls -l "$big" | awk '{print "file: " $5 " bytes"}' | tee "$out/decode.txt"
  : > "$out/decode.jsonl"
  cargo bench -p glider_formats --bench decode --no-run -q
  for round in 1 2 3; do
    cargo bench -q -p glider_formats --bench decode -- "$PWD/$big" elevation 1 | sed "s/\"round\":1,/\"round\":$round,/" | tee -a "$out/decode.jsonl"
    node scripts/bench/wasm_decode.cjs target/wasm-node "$big" elevation 1 | sed "s/\"round\":1,/\"round\":$round,/" | tee -a "$out/decode.jsonl"
    "$venv/bin/python" scripts/bench/netcdf_c_decode.py "$big" elevation 1 | sed "s/\"round\": 1,/\"round\": $round,/" | tee -a "$out/decode.jsonl"
  done
  python3 - "$out/decode.jsonl" <<'PY' | tee -a "$out/decode.txt"
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
full = [r for r in rows if r["kind"] == "full"]
def reader(r):
    return r["reader"].split(" ")[0]
by = {k: [r for r in full if reader(r) == k] for k in ("native", "wasm", "netCDF-C")}
assert len({(r["valid"], float(r["mean"])) for r in full}) == 1, "the three readers disagree on the values"
for k, rs in by.items():
    print(f"{k:9s} MB/s per round: " + ", ".join(f"{r['mb_per_s']:.1f}" for r in rs))
for rnd in (1, 2, 3):
    n, w, c = (next(r for r in by[k] if r["round"] == rnd)["mb_per_s"] for k in ("native", "wasm", "netCDF-C"))
    print(f"round {rnd}: native/netCDF-C {n / c:.2f}, wasm/native {w / n:.2f}")
win = [r for r in rows if r["kind"] == "window"]
print("windowed read peak / window bytes: " + ", ".join(f"{r['peak_over_window']:.3f}" for r in win))
print(f"all readers: {full[0]['valid']} valid values, mean {full[0]['mean']}")
PY
fi
[ "$only" = formats ] && exit 0

if want page; then
  echo "== the page in headless Chromium: time to interactive and the reference mission, against native"
  ./scripts/setup.sh browser
  ./scripts/build-web.sh
  node scripts/bench/page.mjs 5 20 | tee "$out/page.jsonl"
  ./target/release/glider-range bench-mission --runs 300 | tee -a "$out/page.jsonl"
  ./target/release/glider-range planner-view --episode csf --out "$out/view" >/dev/null
  node scripts/bench/sandbox.mjs "$out/view/planner-view.json" 200 | tee -a "$out/page.jsonl"
  node scripts/bench/robust.mjs csf-seeded 30 3 | tee -a "$out/page.jsonl"
fi
[ "$only" = page ] && exit 0

if want view; then
  echo "== the Mission View: native (lavapipe) then headless Chromium (SwiftShader), one after the other"
  ./scripts/setup.sh browser
  cargo run --release -q -p glider_view --example bench | tee "$out/view.txt"
  [ -f web/dist/pkg-view/glider_view_bg.wasm ] || ./scripts/build-web.sh
  node scripts/bench/view.mjs 10 | tee -a "$out/view.txt"
fi
[ "$only" = view ] && exit 0

if want drift && [ "${SKIP_PARCELS:-0}" != 1 ]; then
  echo "== 10,000 drifters, 48 h, RK4, 5 min steps, the real RTOFS field: glider-range, Parcels 4, OpenDrift"
  source scripts/shared-data.sh
  rtofs="$SHARED_DATA/currents/wa_RTOFS_global.nc"
  if [ -f "$rtofs" ]; then
    venv="${HOME}/.cache/glider-range/parcels-4.0.2"
    if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import parcels; assert parcels.__version__ == '4.0.2'" 2>/dev/null; then
      python3 -m venv "$venv"
      "$venv/bin/pip" install -q parcels==4.0.2
    fi
    od="${HOME}/.cache/glider-range/opendrift-1.14.13"
    if [ ! -x "$od/bin/python" ] || ! "$od/bin/python" -c "import opendrift; assert opendrift.__version__ == '1.14.13'" 2>/dev/null; then
      python3 -m venv "$od"
      "$od/bin/pip" install -q opendrift==1.14.13
    fi
    d="$out/rtofs"
    mkdir -p "$d"
    # One thread each; ours before and after the others, so all see the same stretch of a shared machine.
    export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
    t="/usr/bin/time -f peak_rss_kb=%M"
    $t ./target/release/glider-range drift-bench --currents "$rtofs" --particles 10000 --hours 48 \
      --starts "$d/starts.csv" --out "$d/glider-range.csv" 2>&1 | tee "$d/drift.txt"
    $t "$venv/bin/python" scripts/bench/parcels_rtofs.py "$rtofs" "$d/starts.csv" 48 "$d/parcels.csv" --regular-axes 2>&1 \
      | grep -E "^parcels|peak_rss" | tee -a "$d/drift.txt"
    $t "$venv/bin/python" scripts/bench/parcels_rtofs.py "$rtofs" "$d/starts.csv" 48 "$d/parcels-file-axes.csv" 2>&1 \
      | grep -E "^parcels|peak_rss" | sed 's/^/file axes: /' | tee -a "$d/drift.txt"
    $t "$od/bin/python" scripts/bench/opendrift_rtofs.py "$rtofs" "$d/starts.csv" 48 "$d/opendrift.csv" 2>&1 \
      | grep -E "^opendrift|peak_rss" | tee -a "$d/drift.txt"
    $t ./target/release/glider-range drift-bench --currents "$rtofs" --particles 10000 --hours 48 2>&1 | tee -a "$d/drift.txt"
    python3 scripts/bench/compare_drifters.py "$d/starts.csv" "$d/glider-range.csv" "$d/parcels.csv" "$d/opendrift.csv" | tee -a "$d/drift.txt"
    python3 scripts/bench/compare_drifters.py "$d/starts.csv" "$d/glider-range.csv" "$d/parcels-file-axes.csv" "$d/opendrift.csv" \
      | sed -n "1s/^/file axes: /p" | tee -a "$d/drift.txt"
  else
    echo "skipped: $rtofs is missing (../shared/data, DEVELOPERS.md)"
  fi
fi
[ "$only" = drift ] && exit 0

echo "== reference mission: native vs wasm (node), median of 300 runs, 3 rounds"
: > "$out/mission.jsonl"
for round in 1 2 3; do
  ./target/release/glider-range bench-mission --runs 300 | sed "s/^{/{\"round\":$round,\"target\":\"native\",/" | tee -a "$out/mission.jsonl"
  node scripts/bench/wasm_mission.cjs target/wasm-node 300 | sed "s/^{/{\"round\":$round,\"target\":\"wasm-node\",/" | tee -a "$out/mission.jsonl"
done
python3 - "$out/mission.jsonl" <<'PY'
import json, sys, statistics
rows = [json.loads(l) for l in open(sys.argv[1])]
for r in (1, 2, 3):
    n = next(x for x in rows if x["round"] == r and x["target"] == "native")
    w = next(x for x in rows if x["round"] == r and x["target"] == "wasm-node")
    assert n["fingerprint"] == w["fingerprint"], "wasm and native fingerprints differ"
    print(f"round {r}: native {n['median_ms']:.3f} ms, wasm {w['median_ms']:.3f} ms, wasm/native {w['median_ms'] / n['median_ms']:.2f}")
ratios = [next(x for x in rows if x["round"] == r and x["target"] == "wasm-node")["median_ms"] / next(x for x in rows if x["round"] == r and x["target"] == "native")["median_ms"] for r in (1, 2, 3)]
print(f"median wasm/native ratio over rounds: {statistics.median(ratios):.2f}; same fingerprint {rows[0]['fingerprint']}")
PY

echo "== 54-mission benchmark: native vs wasm (node), three rounds each"
for round in 1 2 3; do
  ./target/release/glider-range bench --preset paper --out "$out/bench-native" | head -1 | tee -a "$out/benchmark54.txt"
  node scripts/bench/wasm_benchmark.cjs target/wasm-node crates/core/tests/golden/benchmark-54.txt 1 | tee -a "$out/benchmark54.txt"
done

echo "== criterion: mission and parts; A* 1000 x 1000 against pathfinding"
cargo bench -p glider_core --bench mission 2>&1 | grep -E "^[a-z_]+ +time:|^[a-z_]+$|time:" | tee "$out/criterion.txt"
cargo bench -p glider_core --bench astar 2>&1 | grep -E "^astar|time:" | tee -a "$out/criterion.txt"

if [ "${SKIP_PARCELS:-0}" != 1 ]; then
  echo "== 100,000 drifters, 24 h, RK4, 5 min steps, Parcels' moving eddy"
  venv="${HOME}/.cache/glider-range/parcels-4.0.2"
  if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import parcels; assert parcels.__version__ == '4.0.2'" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q parcels==4.0.2
  fi
  # Ours before and after Parcels, so both see the same stretch of a shared machine.
  ./target/release/glider-range drift-bench --particles 100000 --out "$out/drift-glider-range.csv" | tee "$out/drift.txt"
  "$venv/bin/python" scripts/bench/parcels_moving_eddy.py 100000 "$out/drift-parcels.csv" 2>&1 | grep -v Warning | tee -a "$out/drift.txt"
  ./target/release/glider-range drift-bench --particles 100000 | tee -a "$out/drift.txt"
  python3 - "$out" <<'PY'
import csv, re, sys
d = sys.argv[1]
a = [tuple(map(float, r)) for r in list(csv.reader(open(f"{d}/drift-glider-range.csv")))[1:]]
b = [tuple(map(float, r)) for r in list(csv.reader(open(f"{d}/drift-parcels.csv")))[1:]]
rel = max(max(abs(x1 - x2) / abs(x2), abs(y1 - y2) / abs(y2)) for (x1, y1), (x2, y2) in zip(a, b))
text = open(f"{d}/drift.txt").read()
ours = [float(x) for x in re.findall(r"glider-range: .*= ([0-9.e+]+) particle-steps/s", text)]
theirs = float(re.search(r"parcels .*= ([0-9.e+]+) particle-steps/s", text).group(1))
mean = sum(ours) / len(ours)
print(f"final positions: max relative difference {rel:.2e} over {len(a)} drifters")
print(f"glider-range {mean:.3e} (runs {', '.join(f'{x:.3e}' for x in ours)}) vs Parcels {theirs:.3e} particle-steps/s: {mean / theirs:.1f}x")
PY
fi
