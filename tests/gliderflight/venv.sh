#!/usr/bin/env bash
# Creates (only when missing) the venv with the reference Python tools at pinned versions,
# and prints its path (netCDF4-python too, for the NetCDF files the CLI writes, and the IOOS
# compliance checker for their CF check). Used by tests/gliderflight/run.sh and scripts/bench.sh flight.
set -euo pipefail
venv="${HOME}/.cache/glider-range/gliderflight-venv"
# compliance-checker carries its own CF standard-name table, so its CF check runs offline.
pins=(gliderflight==1.2.1 dbdreader==0.6.3 numpy==2.4.6 scipy==1.17.1 netCDF4==1.7.2 cftime==1.6.7
  compliance-checker==6.1.0 cf-units==3.3.1 pyarrow==26.0.1)
[ -x "$venv/bin/python" ] || python3 -m venv "$venv" >&2
if ! "$venv/bin/python" -c 'import gliderflight, dbdreader, netCDF4, scipy, compliance_checker, pyarrow' 2>/dev/null; then
  "$venv/bin/pip" install -q "${pins[@]}" >&2
fi
echo "$venv"
