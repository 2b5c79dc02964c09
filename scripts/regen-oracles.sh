#!/usr/bin/env bash
# Regenerates the known answers the format conformance tests compare against, from
# reference software: netCDF4-python (netCDF-C 4.9) for every NetCDF file, `ncdump -k`
# for each file's kind, GDAL's `gdalinfo -json -stats -checksum` for every GeoTIFF, and
# cftime for CF time units and calendars. Output: tests/data/formats/oracle/ (committed).
#
# Needs: apt-get install -y gdal-bin netcdf-bin; Python 3 with venv. The Python tools are
# installed once, at pinned versions, into ~/.cache/glider-range/oracle-venv.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${HOME}/.cache/glider-range/oracle-venv"
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import netCDF4, cftime' 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet netCDF4==1.7.5.1.post1 numpy==2.4.6 cftime==1.6.5
fi
for tool in ncdump gdalinfo; do
  command -v "$tool" >/dev/null || { echo "needs $tool: apt-get install -y gdal-bin netcdf-bin" >&2; exit 1; }
done
OUT=tests/data/formats/oracle
rm -rf "$OUT" && mkdir -p "$OUT"
cd tests/data/formats
for f in $(find . -name '*.nc' | sort) ../gom_etopo5.nc; do
  rel="${f#./}"; rel="${rel#../}"
  key="${rel//\//__}"
  "$VENV/bin/python" ../../../scripts/oracles/netcdf_oracle.py "$f" "$rel" > "oracle/${key}.json"
  printf '%s\n' "$(ncdump -k "$f" 2>&1 || true)" > "oracle/${key}.kind"
done
for f in $(find . -name '*.tif' | sort); do
  rel="${f#./}"; key="${rel//\//__}"
  gdalinfo -json -stats -checksum "$f" > "oracle/${key}.gdalinfo.json"
  rm -f "$f.aux.xml"
done
"$VENV/bin/python" ../../../scripts/oracles/time_oracle.py > oracle/cf_time.json
echo "wrote $(ls oracle | wc -l) files to $OUT"
