#!/usr/bin/env bash
# Cross-checks against the reference Python tools, each run unchanged from PyPI in a venv
# created here at pinned versions (only when missing): gliderflight 1.2.1 on a generated
# second flight record and in calibration on the real bass_2014 record (check_flight.py,
# with ../shared/reference/gliderflight), dbdreader 0.6.3 on real Slocum binaries
# (check_slocum.py, with ../shared/data/glider) and again on the dive segments the field audit
# finds (check_audit.py). Neither folder is committed
# (scripts/shared-data.sh finds them); a check whose folder is missing is skipped with a
# message, or fails when GLIDER_REQUIRE_SHARED_DATA=1. netCDF4-python reads the sealed planner
# view's NetCDF copy (check_view_netcdf.py); NumPy and SciPy the benchmark's statistics
# (check_stats.py).
# Usage: tests/gliderflight/run.sh [path/to/glider-range]
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/shared-data.sh
bin="${1:-target/release/glider-range}"
[ -x "$bin" ] || cargo build --release -p glider_cli
venv="$(tests/gliderflight/venv.sh)"
work="${CARGO_TARGET_DIR:-target}/gliderflight-check"
# netCDF4-python (netCDF-C) reads the planner view's NetCDF copy; no shared data needed.
"$venv/bin/python" tests/gliderflight/check_view_netcdf.py "$bin" "$work/planner-view"
# netCDF4-python reads a run's CF trajectory file back against its track.csv.
"$venv/bin/python" tests/gliderflight/check_trajectory_netcdf.py "$bin" "$work/trajectory"
# pyarrow reads the benchmark's Parquet tables against its CSV, JSON lines and artifacts.
"$venv/bin/python" tests/gliderflight/check_parquet.py "$bin" "$work/parquet"
# NumPy and SciPy recompute the benchmark's statistics (stats.json) from its summary.csv.
"$venv/bin/python" tests/gliderflight/check_stats.py "$bin" "$work/stats"
if shared_or_skip "tests/gliderflight/check_flight.py" "$SHARED_REFERENCE/gliderflight"; then
  "$venv/bin/python" tests/gliderflight/check_flight.py "$bin" "$work" "$SHARED_REFERENCE/gliderflight"
fi
if shared_or_skip "tests/gliderflight/check_slocum.py" "$SHARED_DATA/glider/bass-20150407T1300"; then
  "$venv/bin/python" tests/gliderflight/check_slocum.py "$bin" "$SHARED_DATA/glider"
fi
if shared_or_skip "tests/gliderflight/check_audit.py" "$SHARED_DATA/glider/maria997"; then
  "$venv/bin/python" tests/gliderflight/check_audit.py "$bin" "$SHARED_DATA/glider" "$work/audit"
fi
