#!/usr/bin/env bash
# Benchmarks reported in BENCHMARKS.md. Everything that is compared is measured in this
# one run, back to back, on this machine:
#   1. the reference mission natively and in wasm under node (three alternating rounds),
#   2. the 54-mission planner benchmark natively and in wasm under node,
#   3. criterion's view of the mission and its parts, and A* on 1000 x 1000 against pathfinding,
#   4. 100,000 passive drifters for 24 h against Parcels 4 (skip with SKIP_PARCELS=1).
# Results go to target/bench/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
out=target/bench
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(uname -sr)" | tee "$out/machine.txt"
echo "node $(node --version), $(rustc --version)" | tee -a "$out/machine.txt"

cargo build --release -p glider_cli
./scripts/build-web.sh node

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
  ./target/release/glider-range bench --out "$out/bench-native" | head -1 | tee -a "$out/benchmark54.txt"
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
