#!/usr/bin/env bash
# Regenerates the known answers the format conformance tests compare against, from
# reference software: netCDF4-python (netCDF-C 4.9) for every NetCDF file, `ncdump -k`
# for each file's kind, GDAL's `gdalinfo -json -stats -checksum` for every GeoTIFF, and
# cftime for CF time units and calendars. Output: tests/data/formats/oracle/ (committed:
# known answers, numbers and metadata about each file, not the files), one per corpus file
# named by its path under ../shared/data (`currents/x.nc` -> `currents__x.nc.json`).
# The corpus is CORPUS below: the committed Debian-derived and generated files under
# tests/data/formats, and repository-origin files read from the shared data folder
# ($GLIDER_SHARED_DATA or ../shared/data; scripts/shared-data.sh). Each is staged under its
# name in a scratch folder so GDAL writes nothing beside the shared files.
#
# Needs: apt-get install -y gdal-bin netcdf-bin; Python 3 with venv; the shared data folder.
# The Python tools are installed once, at pinned versions, into ~/.cache/glider-range/oracle-venv.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/shared-data.sh
CORPUS=(
  bathymetry/gom_etopo5.nc bathymetry/gom_etopo5.tif bathymetry/other/bathy_1m.nc bathymetry/other/tut_bathy.nc
  conformance/gom_etopo5_{classic,64bit,cdf5,nc4,nc7}.nc
  conformance/netcdfc_ref_nctest_{classic,64bit_offset}.nc conformance/rasterio_{byte,float_nan,world.byte}.tif
  currents/{WCOFS_subset,globcurrent_20020101,gridded_current,nemo_ORCA025-N06_20000104d05U}.nc
  currents/{nemo_ORCA025-N06_20000104d05V,opendrift_Nordic_subset,opendrift_croco_his,wa_RTOFS_global}.nc
  geotiff-derived/gom_{cog,cog_large,float32_deflate_pred3,int16_lzw_strips,int32_deflate_tiles}.tif
  geotiff-derived/gom_{rotated_modeltransformation,utm16n}.tif
  geotiff/{gmt_earth_day_HD,rasterio_RGB.byte,rasterio_cogeo}.tif
  glider/{Murphy-20150809T135508Z_rt,profile,ru29-20140101T0942,ru30-20140702T2335}.nc
  netcdf-edge/netcdfc_{bad_cdf5_begin,nctest_netcdf4_classic,ref_hdf5_compat1,ref_nc_test_netcdf4_4_0}.nc
  netcdf-edge/netcdfc_ref_{test_corrupt_magic,tst_compounds,tst_dims,tst_irish_rover}.nc
  netcdf-edge/{scipy_example_1,tri_grid_example-FVCOM}.nc
)
VENV="${HOME}/.cache/glider-range/oracle-venv"
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import netCDF4, cftime' 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet netCDF4==1.7.5.1.post1 numpy==2.4.6 cftime==1.6.5
fi
for tool in ncdump gdalinfo; do
  command -v "$tool" >/dev/null || { echo "needs $tool: apt-get install -y gdal-bin netcdf-bin" >&2; exit 1; }
done
repo=$PWD
OUT=$repo/tests/data/formats/oracle
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
for name in "${CORPUS[@]}"; do
  src=$(corpus_path "$name") || { echo "regen-oracles: $name is in neither tests/data/formats nor $SHARED_DATA" >&2; exit 1; }
  mkdir -p "$stage/$(dirname "$name")"
  cp "$src" "$stage/$name"
done
rm -rf "$OUT" && mkdir -p "$OUT"
cd "$stage"
ln -s "$OUT" oracle
for rel in "${CORPUS[@]}"; do
  f="./$rel"; key="${rel//\//__}"
  case "$rel" in
    *.nc)
      "$VENV/bin/python" "$repo/scripts/oracles/netcdf_oracle.py" "$f" "$rel" > "oracle/${key}.json"
      printf '%s\n' "$(ncdump -k "$f" 2>&1 || true)" > "oracle/${key}.kind" ;;
    *.tif)
      gdalinfo -json -stats -checksum "$f" > "oracle/${key}.gdalinfo.json"
      rm -f "$f.aux.xml" ;;
  esac
done
"$VENV/bin/python" "$repo/scripts/oracles/time_oracle.py" > oracle/cf_time.json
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
echo "wrote $(ls "$OUT" | wc -l) files to $OUT"
