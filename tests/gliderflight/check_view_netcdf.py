"""The sealed planner view's NetCDF copy read by netCDF4-python (netCDF-C): the CLI's
`planner-view --episode csf` writes planner-view.json and planner-view.nc; the NetCDF file
must be classic format, CF-1.8, carry the JSON view's digest, and hold exactly the JSON's
gridded values (missing where the JSON has null) on the JSON's axes, with a time axis that
decodes to the mission's start.

Usage: check_view_netcdf.py path/to/glider-range WORKDIR
"""
import json
import subprocess
import sys

import netCDF4
import numpy as np

cli, work = sys.argv[1], sys.argv[2]
subprocess.run([cli, "planner-view", "--episode", "csf", "--out", work], check=True, capture_output=True)
view = json.load(open(f"{work}/planner-view.json"))
nc = netCDF4.Dataset(f"{work}/planner-view.nc")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def axis(a):
    return a["start"] + a["step"] * np.arange(a["len"])


def same(name, var, values):
    got = np.ma.filled(var[:].astype("f8"), np.nan).ravel()
    want = np.array([np.nan if v is None else v for v in values], dtype="f4").astype("f8")
    ok = got.shape == want.shape and np.array_equal(np.isnan(got), np.isnan(want)) and np.array_equal(
        got[~np.isnan(got)], want[~np.isnan(want)])
    check(ok, f"{name}: {got.size} values equal the JSON view's (missing where it has null)")


check(nc.data_model == "NETCDF3_CLASSIC", f"classic format: {nc.data_model}")
check(nc.Conventions == "CF-1.8", f"Conventions {nc.Conventions}")
check(nc.planner_view_digest == view["digest"], f"carries the JSON view's digest {view['digest'][:19]}…")
g = view["bathymetry"]["depth_m"]["geometry"]
check(np.allclose(nc["lat"][:], axis(g["lat"]), rtol=0, atol=1e-12) and np.allclose(nc["lon"][:], axis(g["lon"]), rtol=0, atol=1e-12),
      f"mission grid axes {g['lat']['len']} × {g['lon']['len']}")
same("seabed_depth", nc["seabed_depth"], view["bathymetry"]["depth_m"]["values"])
classes = nc["cell_class"][:].ravel().tolist()
check(classes == view["cell_class"], "cell_class equals the JSON's codes")
check(nc["cell_class"].flag_meanings.split() == ["ocean", "shallow", "land", "no_go", "out_of_domain"], "cell_class flag_meanings")
for name in ["prior", "uncertainty", "sampling_value"]:
    f = view[name]["field"]
    a = f["axes"]
    var = nc[name]
    dims = var.dimensions
    check(np.array_equal(nc[dims[0]][:], a["time_s"]["values"]) and np.array_equal(nc[dims[1]][:], a["depth_m"]["values"]),
          f"{name}: time and depth axes {dims[0]}, {dims[1]}")
    check(np.allclose(nc[dims[2]][:], axis(a["geometry"]["lat"]), rtol=0, atol=1e-12), f"{name}: latitude axis {dims[2]}")
    same(name, var, f["values"])
t = nc["time"]
start = netCDF4.num2date(t[0], t.units)
check(start.isoformat().startswith(view["mission"]["clock"]["start_utc"][:19]), f"time decodes to the mission start: {start}")
if failures:
    sys.exit(f"{len(failures)} planner-view.nc check(s) failed")
