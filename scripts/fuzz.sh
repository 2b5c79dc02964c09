#!/usr/bin/env bash
# Coverage-guided fuzzing of the formats parsers with cargo fuzz (libFuzzer, nightly).
#   ./scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60; the reported runs used 600)
# Seeds each corpus with the real files under 320 KiB (the format corpus, committed under
# tests/data/formats or read from ../shared/data (scripts/shared-data.sh; files missing
# there are skipped with a message), and tests/data/plans; bigger ones slow libFuzzer to a
# few executions a second, and the stable smoke test covers them), runs the netcdf, geotiff, plan and bundle targets with a 2 GiB RSS cap and a
# 256 MiB single-allocation cap (so an unbounded allocation is a crash, not a slow run),
# and prints each target's executions and any crash files. FUZZ_TARGETS picks targets
# (default: the seven single-parser ones, then the two whole-path ones); FUZZ_RUNS stops each
# target after that many executions (the long runs: FUZZ_RUNS=1000000), within the seconds given. FUZZ_TIMEOUT sets libFuzzer's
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
# The single-parser targets: NetCDF by kind (its magic), GeoTIFFs, Slocum binaries (the
# shared data's real files), experiment specs (each built-in base's, from the CLI).
mkdir -p fuzz/corpus/netcdf-classic fuzz/corpus/netcdf4 fuzz/corpus/geotiff-read fuzz/corpus/slocum fuzz/corpus/spec fuzz/corpus/dac
for f in fuzz/corpus/netcdf/seed-*; do
  case "$(head -c 3 "$f")" in CDF) cp "$f" fuzz/corpus/netcdf-classic/ ;; *HD) cp "$f" fuzz/corpus/netcdf4/ ;; esac
done
# Small images only: one tile of a big COG takes milliseconds to inflate, and a corpus grown
# from it runs at a hundred executions a second; the whole-path target keeps the big ones.
for f in fuzz/corpus/geotiff/seed-*; do [ "$(stat -c %s "$f")" -lt 65536 ] && cp "$f" fuzz/corpus/geotiff-read/; done
if shared_or_skip "fuzz.sh seed slocum" "$SHARED_DATA/glider/bass-20150407T1300"; then
  for f in "$SHARED_DATA"/glider/bass-20150407T1300/*.[st]bd "$SHARED_DATA"/glider/rosie713/realtime_raw/*.sbd; do
    [ "$(stat -c %s "$f")" -lt $((64 * 1024)) ] && cp "$f" "fuzz/corpus/slocum/seed-$(basename "$f")"
  done
fi
# IOOS DAC profiles: the shared single-profile files and a few of pyglider's rosie713 profiles.
if shared_or_skip "fuzz.sh seed dac" "$SHARED_DATA/glider/rosie713/L0-profiles"; then
  for f in "$SHARED_DATA"/glider/*.nc "$SHARED_DATA"/glider/rosie713/L0-profiles/*T06*.nc; do
    [ "$(stat -c %s "$f")" -lt 327680 ] && cp "$f" "fuzz/corpus/dac/seed-$(basename "$f")"
  done
fi
for base in $(cargo run -q -p glider_cli -- episode list | awk '{print $1}'); do
  cargo run -q -p glider_cli -- spec --base "$base" > "fuzz/corpus/spec/seed-$base.json" 2>/dev/null || rm -f "fuzz/corpus/spec/seed-$base.json"
done
mkdir -p fuzz/corpus/plan
for f in tests/data/plans/*; do cp "$f" "fuzz/corpus/plan/seed-$(basename "$f")"; done
# The bundle seed is a whole, verifiable bundle under the 64 KiB input limit (26 KB: a
# 0.25 deg window without currents or science, fuzz/seeds/bundle-spec.json), not the CSF
# bundle: that one (800 KB, 2.7 MB inflated) was cut to 64 KiB, unreadable, and its
# mutants inflated megabytes per execution.
mkdir -p fuzz/corpus/bundle
rm -f fuzz/corpus/bundle/seed-csf.zip
[ -s fuzz/corpus/bundle/seed-small.zip ] || cargo run -q -p glider_cli -- run --spec fuzz/seeds/bundle-spec.json \
  --out target/fuzz-seed-run --bundle fuzz/corpus/bundle/seed-small.zip >/dev/null

# Single-parser targets take inputs up to 64 KiB (headers and the first blocks, thousands of
# executions a second); the whole-path targets up to 320 KiB.
max_len() { case $1 in netcdf | geotiff | dac) echo 327680 ;; *) echo 65536 ;; esac; }

cd fuzz
for target in ${FUZZ_TARGETS:-netcdf-classic netcdf4 geotiff-read slocum dac plan bundle spec netcdf geotiff}; do
  log="target/fuzz-$target.log"
  mkdir -p target
  set +e
  cargo +nightly fuzz run -O "$target" "corpus/$target" -- \
    -max_total_time="$secs" -rss_limit_mb=2048 -malloc_limit_mb=256 -timeout="${FUZZ_TIMEOUT:-20}" \
    -max_len="$(max_len "$target")" ${FUZZ_RUNS:+-runs="$FUZZ_RUNS"} -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  took=$(grep -E '^stat::' "$log" >/dev/null && grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  echo "$target: exit $rc, ${runs:-?} executions (${took:-within ${secs}s}; $cov), $(ls "artifacts/$target" 2>/dev/null | wc -l) crash files"
  if [ "$rc" -ne 0 ]; then
    grep -E 'ERROR|panicked|SUMMARY' "$log" | head -5
    exit "$rc"
  fi
done
