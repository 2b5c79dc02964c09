"""Times gliderflight 1.2.1 (PyPI, unchanged) on one flight record: SteadyStateGliderModel
and DynamicGliderModel (serial, one interval) with the params.json coefficients, the same
workload as `glider-range bench-flight`. Usage: gliderflight_time.py INPUT.csv PARAMS.json [N]"""
import json
import sys
import time

import numpy as np
import gliderflight
from gliderflight import gliderflight as gfmod

inp, params = sys.argv[1], json.load(open(sys.argv[2]))
n = int(sys.argv[3]) if len(sys.argv) > 3 else 3
d = np.genfromtxt(inp, delimiter=",", names=True)
m = params["model"]
gfmod.DEBUG_PARALLEL_EXECUTION = True
data = dict(time=d["time_s"], pressure=d["pressure_bar"], pitch=d["pitch_rad"],
            buoyancy_change=d["buoyancy_change_cc"], density=d["density_kgm3"])


def make(kind):
    if kind == "steady":
        g = gliderflight.SteadyStateGliderModel(rho0=params["steady_state"]["rho0"])
    else:
        dyn = params["dynamic"]
        g = gliderflight.DynamicGliderModel(rho0=dyn["rho0"], k1=dyn["k1"], k2=dyn["k2"], max_CPUs=1)
    g.define(mg=m["mg"], Vg=m["Vg"], Cd0=m["Cd0"], ah=m["ah"], AR=m["AR"], Omega=m["Omega_deg"] * np.pi / 180,
             S=m["S"], eOsborne=m["eOsborne"], Cd1_hull=m["Cd1_hull"], epsilon=m["epsilon"])
    return g


for kind in ("steady", "dynamic"):
    samples = []
    for _ in range(n):
        g = make(kind)  # a fresh model each run, so the steady table is rebuilt as in ours
        t0 = time.perf_counter()
        g.solve(dict(data))
        samples.append((time.perf_counter() - t0) * 1000)
    samples.sort()
    med = samples[len(samples) // 2]
    print(json.dumps({"workload": f"flight_{kind}", "tool": "gliderflight 1.2.1", "rows": int(d.size), "runs": n,
                      "median_ms": med, "us_per_sample": med * 1000 / d.size}))
