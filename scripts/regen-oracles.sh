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
for f in $(find . -name '*.tif' ! -path './oracle/*' | sort); do
  rel="${f#./}"; key="${rel//\//__}"
  gdalinfo -json -stats -checksum "$f" > "oracle/${key}.gdalinfo.json"
  rm -f "$f.aux.xml"
done
"$VENV/bin/python" ../../../scripts/oracles/time_oracle.py > oracle/cf_time.json
# Map projections: lon/lat to UTM (north and south, WGS 84 and NAD83) and Web Mercator.
{
  echo '{"gdal": "'"$(gdalinfo --version)"'", "cases": ['
  first=1
  for case in "32616|-87 29.5;-89.95 18.2;-84.05 30.9;-87 0.001;-92.5 25.0;-81.0 24.0" \
              "32716|-87 -0.001;-88.5 -33.0;-85.2 -60.0" \
              "26916|-87 29.5;-90.1 27.0" \
              "3857|-87 29.5;14.5 -33.9;179.9 80.0"; do
    epsg="${case%%|*}"; pts="${case#*|}"
    while IFS= read -r p; do
      xy=$(echo "$p" | gdaltransform -s_srs EPSG:4326 -t_srs "EPSG:$epsg" -output_xy)
      [ $first = 1 ] || echo ','
      first=0
      printf '{"epsg": %s, "lonlat": [%s], "xy": [%s]}' "$epsg" "${p// /, }" "$(echo $xy | tr ' ' ',')"
    done < <(echo "$pts" | tr ';' '\n')
  done
  echo ']}'
} > oracle/projections.json
# Warps back to lon/lat (bilinear, exact transformer, finer than the source so GDAL's
# kernel is the plain 2x2 one): what the raster importer must give.
gdalwarp -q -overwrite -et 0 -r bilinear -t_srs EPSG:4326 -te -96 19 -82 30 -ts 280 220 \
  geotiff-derived/gom_utm16n.tif oracle/warp_utm16n_to_4326.tif
gdalwarp -q -overwrite -et 0 -r bilinear -t_srs EPSG:4326 -te -97 19 -81 30 -ts 320 220 \
  geotiff-derived/gom_rotated_modeltransformation.tif oracle/warp_rotated_to_4326.tif
rm -f oracle/*.aux.xml
echo "wrote $(ls oracle | wc -l) files to $OUT"
