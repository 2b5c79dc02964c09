#!/usr/bin/env bash
# Creates (only when missing) the venv with the reference Python tools at pinned versions,
# and prints its path (netCDF4-python too, for the planner view's NetCDF copy). Used by tests/gliderflight/run.sh and scripts/bench.sh flight.
set -euo pipefail
venv="${HOME}/.cache/glider-range/gliderflight-venv"
pins=(gliderflight==1.2.1 dbdreader==0.6.3 numpy==2.4.6 scipy==1.17.1 netCDF4==1.7.2 cftime==1.6.7)
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import gliderflight, dbdreader, netCDF4' 2>/dev/null; then
  python3 -m venv "$venv" >&2
  "$venv/bin/pip" install -q "${pins[@]}" >&2
fi
echo "$venv"
