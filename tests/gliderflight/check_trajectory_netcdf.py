"""A run's trajectory.nc read by netCDF4-python (netCDF-C): `run --episode csf --planner
direct` writes the bundle and trajectory.nc; the file must be NetCDF classic, CF-1.8 with
featureType trajectory in the contiguous ragged-array form (one trajectory per glider,
cf_role trajectory_id, rowSize summing to the obs dimension with sample_dimension obs), carry
the run's fingerprint, and hold exactly track.csv's time, lat, lon and depth (doubles) and its
heading, altitude and currents to float precision, with a time axis that decodes to the
mission's start; and the IOOS compliance checker's CF 1.8 check (its packaged standard-name
table, offline) passes every test it runs.

Usage: check_trajectory_netcdf.py path/to/glider-range WORKDIR
"""
import csv
import json
import os
import subprocess
import sys

import cftime
import netCDF4
import numpy as np

cli, work = sys.argv[1], sys.argv[2]
subprocess.run([cli, "run", "--episode", "csf", "--planner", "direct", "--out", work], check=True, capture_output=True)
nc = netCDF4.Dataset(f"{work}/trajectory.nc")
result = json.load(open(f"{work}/result.json"))
track = list(csv.DictReader(open(f"{work}/track.csv")))
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


check(nc.data_model == "NETCDF3_CLASSIC", f"NetCDF classic ({nc.data_model})")
check(nc.Conventions == "CF-1.8" and nc.featureType == "trajectory", "CF-1.8, featureType trajectory")
check(nc.fingerprint == result["fingerprint"], "the run's fingerprint as a global attribute")
ids = [b"".join(row.compressed()).decode() if np.ma.isMaskedArray(row) else b"".join(row).decode().rstrip("\x00")
       for row in nc["trajectory"][:]]
check(nc["trajectory"].cf_role == "trajectory_id" and ids == [r["glider_id"] for r in result["runs"]],
      f"one trajectory per glider, cf_role trajectory_id: {ids}")
rows = nc["rowSize"][:]
check(nc["rowSize"].sample_dimension == "obs" and int(rows.sum()) == len(nc.dimensions["obs"]) == len(track),
      f"rowSize {list(rows)} sums to obs ({len(nc.dimensions['obs'])}) and track.csv's {len(track)} rows")
for name, col in [("time", "t_s"), ("lat", "lat_deg"), ("lon", "lon_deg"), ("depth", "depth_m")]:
    want = np.array([float(r[col]) for r in track])
    check(np.array_equal(nc[name][:].astype("f8"), want), f"{name}: {want.size} values equal track.csv's {col}")
for name, col in [("heading", "heading_deg"), ("altitude", "altitude_m"), ("u", "current_u_mps"), ("v", "current_v_mps")]:
    want = np.array([float(r[col]) if r[col] not in ("", None) else np.nan for r in track], dtype="f4").astype("f8")
    got = np.ma.filled(nc[name][:].astype("f8"), np.nan)
    ok = np.array_equal(np.isnan(got), np.isnan(want)) and np.array_equal(got[~np.isnan(got)], want[~np.isnan(want)])
    check(ok, f"{name}: equal to track.csv's {col} as floats (missing where it is empty)")
t0 = cftime.num2date(0.0, nc["time"].units, nc["time"].calendar)
start = result["mission"]["clock"]["start_utc"]
check(t0.strftime("%Y-%m-%dT%H:%M:%SZ") == start, f"time 0 decodes to the mission's start {start}")
checker = os.path.join(os.path.dirname(sys.executable), "compliance-checker")
subprocess.run([checker, "--test=cf:1.8", "-f", "json", "-o", f"{work}/cf-check.json", f"{work}/trajectory.nc"],
               check=True, capture_output=True)
cf = json.load(open(f"{work}/cf-check.json"))["cf:1.8"]
missed = [c["name"] for k in ("high_priorities", "medium_priorities", "low_priorities") for c in cf[k]
          if c["value"][0] != c["value"][1]]
check(cf["scored_points"] == cf["possible_points"] and not missed,
      f"IOOS compliance-checker {cf['cc_version']} CF 1.8: {cf['scored_points']}/{cf['possible_points']} {missed}")
sys.exit(1 if failures else 0)
