"""Writes the large NetCDF-4 file of the decode benchmark: the real ETOPO5 Gulf of Mexico
relief (tests/data/formats/conformance/gom_etopo5_nc4.nc, 157 x 216 float32) tiled to
ROWS x COLS, alternate tiles mirrored so the relief stays continuous across tile edges,
stored with shuffle + deflate level 4 in 256 x 256 chunks, as model archives ship it.

usage: python make_big_netcdf.py OUT.nc [ROWS COLS]   (default 16384 x 16384: 1 GiB of
float32 values, about 250 MB on disk)
"""
import sys

import netCDF4
import numpy as np

out = sys.argv[1]
rows, cols = (int(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) > 3 else (16384, 16384)
src = netCDF4.Dataset("tests/data/formats/conformance/gom_etopo5_nc4.nc")
tile = np.asarray(src["elevation"][:], dtype=np.float32)
th, tw = tile.shape
# One row of tiles, mirrored alternately in both directions, cut to width.
quad = np.block([[tile, tile[:, ::-1]], [tile[::-1, :], tile[::-1, ::-1]]])
band = np.tile(quad, (1, cols // (2 * tw) + 1))[:, :cols]

ds = netCDF4.Dataset(out, "w", format="NETCDF4")
ds.createDimension("lat", rows)
ds.createDimension("lon", cols)
lat = ds.createVariable("lat", "f8", ("lat",))
lon = ds.createVariable("lon", "f8", ("lon",))
lat.units, lat.standard_name = "degrees_north", "latitude"
lon.units, lon.standard_name = "degrees_east", "longitude"
step = 1.0 / 120.0
lat[:] = -30.0 + step * np.arange(rows)
lon[:] = -100.0 + step * np.arange(cols)
v = ds.createVariable(
    "elevation", "f4", ("lat", "lon"), zlib=True, complevel=4, shuffle=True, chunksizes=(256, 256)
)
v.units, v.positive = "m", "up"
v.long_name = "ETOPO5 Gulf of Mexico relief, tiled for the decode benchmark"
ds.source = "tiling of ETOPO5 (NOAA/NGDC) via Debian ferret-datasets 7.6.0-5; see tests/data/formats/PROVENANCE.md"
slab = 256
for r0 in range(0, rows, slab):
    r = np.arange(r0, min(r0 + slab, rows)) % (2 * th)
    v[r0 : r0 + len(r), :] = band[r, :]
ds.close()
