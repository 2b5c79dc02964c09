"""OpenDrift on the RTOFS workload of BENCHMARKS.md: the drifters glider-range seeded
(`glider-range drift-bench --currents FILE --starts STARTS.csv`), advected in the same
file for HOURS by OceanDrift with 4th-order Runge-Kutta, 5-minute steps, no wind, no
diffusion, no Stokes drift. OpenDrift interpolates and masks land its own way (its
generic CF reader; land from its GSHHG landmask, roaring-landmask, where an element
strands), so compare its spread, not parity. Prints particle-steps per second and writes final positions in
the starts' order as CSV (lon_deg,lat_deg,status), status `out` for deactivated elements.

Usage: python opendrift_rtofs.py FILE.nc STARTS.csv HOURS OUT.csv
"""

import csv
import logging
import sys
import time
from datetime import timedelta

import numpy as np
from opendrift.models.oceandrift import OceanDrift
from opendrift.readers import reader_netCDF_CF_generic


def main():
    path, starts, hours, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    with open(starts) as fh:
        rows = list(csv.DictReader(fh))
    lon = np.array([float(r["lon_deg"]) for r in rows])
    lat = np.array([float(r["lat_deg"]) for r in rows])
    n = len(lon)
    reader = reader_netCDF_CF_generic.Reader(
        path, standard_name_mapping={"water_u": "x_sea_water_velocity", "water_v": "y_sea_water_velocity"}
    )
    o = OceanDrift(loglevel=logging.WARNING)
    o.add_reader(reader)
    o.set_config("general:use_auto_landmask", True)
    o.set_config("drift:advection_scheme", "runge-kutta4")
    o.set_config("environment:constant:horizontal_diffusivity", 0)
    o.set_config("drift:stokes_drift", False)
    o.set_config("seed:wind_drift_factor", 0)
    o.set_config("environment:fallback:x_wind", 0)
    o.set_config("environment:fallback:y_wind", 0)
    o.set_config("drift:wind_uncertainty", 0)
    o.set_config("drift:current_uncertainty", 0)
    o.seed_elements(lon=lon, lat=lat, time=reader.start_time, z=0)
    steps = int(round(hours * 3600 / 300))
    t0 = time.perf_counter()
    o.run(duration=timedelta(hours=hours), time_step=300, time_step_output=int(hours * 3600))
    took = time.perf_counter() - t0
    lons, lats = o.result.lon.values, o.result.lat.values
    status = o.result.status.values
    active = []
    with open(out, "w") as fh:
        fh.write("lon_deg,lat_deg,status\n")
        for k in range(n):
            # The last finite position of each element; status 0 is active.
            row = np.where(np.isfinite(lons[k]))[0]
            j = row[-1] if row.size else 0
            ok = row.size and status[k, j] == 0 and j == lons.shape[1] - 1
            active.append(bool(ok))
            fh.write(f"{float(lons[k, j])!r},{float(lats[k, j])!r},{'active' if ok else 'out'}\n")
    print(f"opendrift: {n} particles x {steps} steps in {took:.3f} s = {n * steps / took:.4e} particle-steps/s ({sum(active)} still active)")


main()
