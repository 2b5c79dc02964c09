"""Final positions of the RTOFS drifter workload (BENCHMARKS.md): glider-range against
Parcels (agreement: |difference| / |displacement| where both keep a drifter) and against
OpenDrift (spread: separation in km, since OpenDrift interpolates and masks land its own
way). Every CSV is lon_deg,lat_deg[,status] in the starts' order.

Usage: python compare_drifters.py STARTS.csv GLIDER_RANGE.csv PARCELS.csv OPENDRIFT.csv
"""

import csv
import math
import sys


def rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def quantile(v, p):
    return v[min(len(v) - 1, int(p * len(v)))] if v else float("nan")


starts, ours, parcels, opendrift = (rows(p) for p in sys.argv[1:5])
km_per_deg = 1852.0 * 60.0 / 1000.0
rel, sep, kept, only_ours, only_theirs = [], [], 0, 0, 0
for s, a, b in zip(starts, ours, parcels):
    ka, kb = a["status"] == "active", b["status"] == "active"
    if ka and kb:
        kept += 1
        c = math.cos(math.radians(float(s["lat_deg"])))
        disp = math.hypot((float(a["lon_deg"]) - float(s["lon_deg"])) * c, float(a["lat_deg"]) - float(s["lat_deg"]))
        diff = math.hypot((float(a["lon_deg"]) - float(b["lon_deg"])) * c, float(a["lat_deg"]) - float(b["lat_deg"]))
        if disp > 0:
            rel.append(diff / disp)
    elif ka:
        only_ours += 1
    elif kb:
        only_theirs += 1
rel.sort()
print(
    f"parcels: kept by both {kept}, only glider-range {only_ours}, only Parcels {only_theirs}; "
    f"|difference|/|displacement| median {quantile(rel, 0.5):.2e}, 99th {quantile(rel, 0.99):.2e}, max {rel[-1] if rel else float('nan'):.2e}"
)
both = 0
for s, a, b in zip(starts, ours, opendrift):
    if a["status"] == "active" and b["status"] == "active":
        both += 1
        c = math.cos(math.radians(float(s["lat_deg"])))
        sep.append(
            km_per_deg
            * math.hypot((float(a["lon_deg"]) - float(b["lon_deg"])) * c, float(a["lat_deg"]) - float(b["lat_deg"]))
        )
sep.sort()
od_active = sum(r["status"] == "active" for r in opendrift)
print(
    f"opendrift: {od_active} active at the end, {both} active in both; separation from glider-range "
    f"median {quantile(sep, 0.5):.3f} km, 90th {quantile(sep, 0.9):.3f} km, max {sep[-1] if sep else float('nan'):.3f} km"
)
