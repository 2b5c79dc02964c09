#!/usr/bin/env bash
# Coverage-guided fuzzing of the formats parsers with cargo fuzz (libFuzzer, nightly).
#   ./scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60; the reported runs used 600)
# Seeds each corpus with the real files under 320 KiB (the format corpus, committed under
# tests/data/formats or read from ../shared/data (scripts/shared-data.sh; files missing
# there are skipped with a message), and tests/data/plans; bigger ones slow libFuzzer to a
# few executions a second, and the stable smoke test covers them), runs the netcdf, geotiff, plan and bundle targets with a 2 GiB RSS cap and a
# 256 MiB single-allocation cap (so an unbounded allocation is a crash, not a slow run),
# and prints each target's executions and any crash files. FUZZ_TIMEOUT sets libFuzzer's
# per-input timeout (default 20 s). Needs a nightly toolchain and cargo-fuzz 0.13.1; the
# stable test run covers the same bodies with tests/tests/fuzz_smoke.rs instead.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
if ! rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
  echo "fuzz.sh: no nightly toolchain (rustup toolchain install nightly)" >&2
  exit 2
fi
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --version 0.13.1 --locked

source scripts/shared-data.sh
# seed TARGET EXT: the corpus files with that extension (fuzz/corpus is ignored by git).
seed() {
  local target=$1 ext=$2 name f
  mkdir -p "fuzz/corpus/$target"
  for name in $(corpus_names | grep "\.$ext\$"); do
    f=$(corpus_path "$name") || { shared_or_skip "fuzz.sh seed $name" "$SHARED_DATA/$name" || continue; }
    [ "$(stat -c %s "$f")" -lt $((320 * 1024)) ] && cp "$f" "fuzz/corpus/$target/seed-$(basename "$f")"
  done
  return 0
}
seed netcdf nc
seed geotiff tif
mkdir -p fuzz/corpus/plan
for f in tests/data/plans/*; do cp "$f" "fuzz/corpus/plan/seed-$(basename "$f")"; done
mkdir -p fuzz/corpus/bundle
[ -s fuzz/corpus/bundle/seed-csf.zip ] || cargo run -q -p glider_cli -- run --episode csf --planner direct \
  --seed 1 --out target/fuzz-seed-run --bundle fuzz/corpus/bundle/seed-csf.zip >/dev/null

cd fuzz
for target in netcdf geotiff plan bundle; do
  log="target/fuzz-$target.log"
  mkdir -p target
  set +e
  cargo +nightly fuzz run -O "$target" "corpus/$target" -- \
    -max_total_time="$secs" -rss_limit_mb=2048 -malloc_limit_mb=256 -timeout="${FUZZ_TIMEOUT:-20}" \
    -max_len=327680 -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  echo "$target: exit $rc, ${runs:-?} executions in ${secs}s, $(ls "artifacts/$target" 2>/dev/null | wc -l) crash files"
  if [ "$rc" -ne 0 ]; then
    grep -E 'ERROR|panicked|SUMMARY' "$log" | head -5
    exit "$rc"
  fi
done
