"""netCDF-C's side of the decode benchmark, through netCDF4-python (netCDF-C 4.9 and
HDF5 bundled in its wheel): reads VARIABLE in slabs of whole chunk rows, with CF masking
on (the default, as ours decodes), and prints one JSON line like
`cargo bench --bench decode`: MB/s of float32 output values, with the valid count, min,
max and mean computed as `inspect` does (so all three readers check one another).

usage: python netcdf_c_decode.py FILE VARIABLE [ROUNDS]
"""
import json
import sys
import time

import netCDF4
import numpy as np

path, name = sys.argv[1], sys.argv[2]
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 1
ds = netCDF4.Dataset(path)
v = ds[name]
rows = v.chunking()[0] if v.chunking() != "contiguous" else 256
for r in range(1, rounds + 1):
    t0 = time.perf_counter()
    count, valid, total, lo, hi = 0, 0, 0.0, np.inf, -np.inf
    for r0 in range(0, v.shape[0], rows):
        a = v[r0 : r0 + rows, ...]
        count += a.size
        valid += int(np.ma.count(a))
        total += float(np.ma.sum(a, dtype=np.float64))
        lo, hi = min(lo, float(a.min())), max(hi, float(a.max()))
    secs = time.perf_counter() - t0
    print(json.dumps({
        "round": r, "reader": f"netCDF-C {netCDF4.__netcdf4libversion__} (netCDF4-python {netCDF4.__version__})",
        "kind": "full", "values": count, "valid": valid, "mean": f"{total / valid:.9e}",
        "min": lo, "max": hi, "seconds": round(secs, 4), "mb_per_s": round(count * 4 / secs / 1e6, 1),
    }))
