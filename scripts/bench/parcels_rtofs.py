"""Parcels 4 on the RTOFS workload of BENCHMARKS.md: the drifters glider-range seeded
(`glider-range drift-bench --currents FILE --starts STARTS.csv`), advected in the same
file for HOURS with AdvectionRK4, 5-minute steps, `mesh="spherical"`, double-precision
particles. Masked (land) values are filled with 0 m/s, as glider-range's importer does;
a particle whose stage leaves the grid is deleted (the usual Parcels recovery kernel).
Prints particle-steps per second and writes final positions in the starts' order as
CSV (lon_deg,lat_deg,status), status `out` for deleted particles.

With `--regular-axes` the file's float32 longitudes and latitudes are replaced by the
regular axes glider-range's importer puts them on (first + k (last - first) / (n - 1)), so
both sides interpolate the same field; without it, Parcels uses the file's coordinates
(whose spacing wanders by 1e-4 of a cell).

Usage: python parcels_rtofs.py FILE.nc STARTS.csv HOURS OUT.csv [--regular-axes]
"""

import csv
import sys
import time

import numpy as np
import parcels
import xarray as xr
from parcels._core.particle import get_default_particle
from parcels._core.statuscodes import StatusCode


def delete_out_of_bounds(particles, fieldset):  # pragma: no cover (a Parcels kernel)
    particles.state = np.where(particles.state == StatusCode.ErrorOutOfBounds, StatusCode.Delete, particles.state)


def main():
    path, starts, hours, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    ds = xr.open_dataset(path)
    if "--regular-axes" in sys.argv[5:]:
        for c in ("lon", "lat"):
            v = ds[c].values.astype(np.float64)
            n = len(v)
            ds = ds.assign_coords({c: v[0] + np.arange(n) * ((v[-1] - v[0]) / (n - 1))})
    names = [v for v in ds.data_vars if v.lower() in ("water_u", "u", "uo")], [v for v in ds.data_vars if v.lower() in ("water_v", "v", "vo")]
    u = ds[names[0][0]].fillna(0.0).rename("U")
    v = ds[names[1][0]].fillna(0.0).rename("V")
    fieldset = parcels.FieldSet.from_sgrid_conventions(parcels.convert.copernicusmarine_to_sgrid(fields={"U": u, "V": v}), mesh="spherical")
    with open(starts) as fh:
        rows = list(csv.DictReader(fh))
    lon = np.array([float(r["lon_deg"]) for r in rows])
    lat = np.array([float(r["lat_deg"]) for r in rows])
    n = len(lon)
    particle = get_default_particle(np.float64).add_variable(parcels.Variable("pid", dtype=np.float64))
    pset = parcels.ParticleSet(fieldset, particle, x=lon, y=lat, z=np.zeros(n), t=np.full(n, ds.time.values[0]), pid=np.arange(n, dtype=np.float64))
    dt = np.timedelta64(300, "s")
    runtime = np.timedelta64(int(round(hours * 3600)), "s")
    steps = int(runtime / dt)
    t0 = time.perf_counter()
    pset.execute([parcels.kernels.AdvectionRK4, delete_out_of_bounds], dt=dt, runtime=runtime, verbose_progress=False)
    took = time.perf_counter() - t0
    print(f"parcels {parcels.__version__}: {n} particles x {steps} steps in {took:.3f} s = {n * steps / took:.4e} particle-steps/s ({len(pset)} still on the grid)")
    final = {int(p): (x, y) for p, x, y in zip(pset.pid, pset.x, pset.y)}
    with open(out, "w") as fh:
        fh.write("lon_deg,lat_deg,status\n")
        for k in range(n):
            x, y = final.get(k, (lon[k], lat[k]))
            fh.write(f"{float(x)!r},{float(y)!r},{'active' if k in final else 'out'}\n")


main()
