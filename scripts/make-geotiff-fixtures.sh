#!/usr/bin/env bash
# Writes the derived GeoTIFFs under tests/data/formats/geotiff-derived from the real
# ETOPO5 Gulf GeoTIFF with GDAL (apt-get install -y gdal-bin), covering what the reader
# must handle: Int16/Int32/Float32, strips and tiles, LZW/deflate with predictors 2 and 3,
# GDAL_NODATA, a rotated grid (ModelTransformation tag), COGs with overviews, and a
# UTM projection. Run once; the outputs are committed, then scripts/regen-oracles.sh
# records GDAL's answers for them.
set -euo pipefail
cd "$(dirname "$0")/../tests/data/formats"
src=bathymetry/gom_etopo5.tif
out=geotiff-derived
mkdir -p "$out"
export GDAL_PAM_ENABLED=NO
gdal_translate -q -ot Int16 -a_nodata 0 -co COMPRESS=LZW -co PREDICTOR=2 "$src" "$out/gom_int16_lzw_strips.tif"
gdal_translate -q -ot Int32 -a_nodata -32768 -co COMPRESS=DEFLATE -co TILED=YES -co BLOCKXSIZE=64 -co BLOCKYSIZE=64 "$src" "$out/gom_int32_deflate_tiles.tif"
gdal_translate -q -a_nodata -9999 -co COMPRESS=DEFLATE -co PREDICTOR=3 -co TILED=YES -co BLOCKXSIZE=32 -co BLOCKYSIZE=32 "$src" "$out/gom_float32_deflate_pred3.tif"
gdal_translate -q -of COG -co BLOCKSIZE=64 -co COMPRESS=DEFLATE -co RESAMPLING=AVERAGE -co OVERVIEW_COUNT=2 "$src" "$out/gom_cog.tif"
# A larger COG (the relief resampled 10x, cubic) so a windowed read over HTTP range
# requests fetches visibly less than the file: the page's COG test reads it.
gdal_translate -q -of COG -outsize 2160 1570 -r cubic -ot Int16 -co BLOCKSIZE=256 -co COMPRESS=DEFLATE -co PREDICTOR=2 -co RESAMPLING=AVERAGE "$src" "$out/gom_cog_large.tif"
gdalwarp -q -t_srs EPSG:32616 -r bilinear -tr 9000 9000 -te 0 2000000 1800000 3400000 -dstnodata -99999 "$src" "$out/gom_utm16n.tif"
# A slightly rotated copy: GDAL writes ModelTransformation instead of tiepoint + scale.
cat > /tmp/gom_rotated.vrt <<VRT
<VRTDataset rasterXSize="216" rasterYSize="157">
  <SRS>EPSG:4326</SRS>
  <GeoTransform>-98.0392405649456, 0.0833341051169253, 0.0004, 31.041666666666668, 0.0003, -0.0833333333333333</GeoTransform>
  <VRTRasterBand dataType="Float32" band="1">
    <SimpleSource><SourceFilename relativeToVRT="0">$(pwd)/$src</SourceFilename><SourceBand>1</SourceBand></SimpleSource>
  </VRTRasterBand>
</VRTDataset>
VRT
gdal_translate -q /tmp/gom_rotated.vrt "$out/gom_rotated_modeltransformation.tif"
rm -f /tmp/gom_rotated.vrt
ls -l "$out"
