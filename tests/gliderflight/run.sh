#!/usr/bin/env bash
# Cross-checks against the reference Python tools, each run unchanged from PyPI in a venv
# created here at pinned versions (only when missing): gliderflight 1.2.1 on a generated
# second flight record and in calibration (check_flight.py), dbdreader 0.6.3 on the real
# Slocum binaries in tests/data/slocum (check_slocum.py).
# Usage: tests/gliderflight/run.sh [path/to/glider-range]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-target/release/glider-range}"
[ -x "$bin" ] || cargo build --release -p glider_cli
venv="$(tests/gliderflight/venv.sh)"
work="${CARGO_TARGET_DIR:-target}/gliderflight-check"
"$venv/bin/python" tests/gliderflight/check_flight.py "$bin" "$work"
"$venv/bin/python" tests/gliderflight/check_slocum.py "$bin"
