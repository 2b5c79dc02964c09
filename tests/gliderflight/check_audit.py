"""Cross-check the dive segments `glider-range audit` finds in the real Slocum deployments
(../shared/data/glider, not committed) against an independent decode with dbdreader 0.6.3
(PyPI): the rules of docs/field-audit.md written again on dbdreader's MultiDBD, and per
deployment the count of segments, each segment's start and end fix (time to 1 ms, position
to 1e-6 degrees), its steering source and its persistence current (the last m_water_vx/vy
logged after the previous segment's end fix and before the dive's last deep sample; to
the 1e-3 m/s audit.csv prints) must agree.

Usage: check_audit.py GLIDER_RANGE_BINARY SHARED_GLIDER_DIR WORK_DIR
"""
import contextlib
import csv
import io
import glob
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import dbdreader

BIN, GLIDER, WORK = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
SURFACE_M, DIVE_M, GAP_S, JUMP_M = 2.0, 5.0, 12 * 3600.0, 50_000.0
# (folder with the flight files, cache folder, extra audit arguments)
DEPLOYMENTS = [
    ("maria997/realtime_raw", "maria997/cac", []),
    ("rosie713/realtime_raw", "rosie713/cac", []),
    ("bass-20160909T1733/binary", "bass-20160909T1733/cac", []),
    ("bass-20150407T1300", "bass-20160909T1733/cac", ["--cache"]),
]


def raw(m, name):
    try:
        # dbdreader prints a line for each file that lacks the sensor.
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            t, v = m.get(name)
    except dbdreader.DbdError:
        return np.array([]), np.array([])
    t, idx = np.unique(t, return_index=True)
    return t, v[idx]


def haversine_m(a, b):
    # Only to split deployments 50 km apart: a sphere is plenty.
    la1, lo1, la2, lo2 = map(math.radians, (a[1], a[2], b[1], b[2]))
    h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
    return 2 * 6371000 * math.asin(math.sqrt(h))


def expected_segments(folder, cac):
    files = sorted(glob.glob(str(GLIDER / folder / "*.sbd")) + glob.glob(str(GLIDER / folder / "*.dbd")))
    m = dbdreader.MultiDBD(filenames=files, cacheDir=str(GLIDER / cac))
    tlat, lat = raw(m, "m_gps_lat")
    tlon, lon = raw(m, "m_gps_lon")
    td, d = raw(m, "m_depth")
    common, ia, ib = np.intersect1d(tlat, tlon, return_indices=True)
    fixes = []
    for t, la, lo in zip(common, lat[ia], lon[ib]):
        if not (-90 <= la <= 90 and -180 <= lo <= 180):
            continue
        k = np.searchsorted(td, t, side="right")
        if k == 0 or d[k - 1] < SURFACE_M:
            fixes.append((t, la, lo))
            continue
        # Logged at depth: the same position again is no fix; a new one is the surfacing's
        # last fix logged late, timed at the last surface sample before it.
        if fixes and fixes[-1][1] == la and fixes[-1][2] == lo:
            continue
        shallow = np.nonzero(d[:k] < SURFACE_M)[0]
        if shallow.size and (not fixes or td[shallow[-1]] > fixes[-1][0]):
            fixes.append((td[shallow[-1]], la, lo))
    groups = []
    for f in fixes:
        if not groups or f[0] - groups[-1][-1][0] > GAP_S or haversine_m(groups[-1][-1], f) > JUMP_M:
            groups.append([f])
        else:
            groups[-1].append(f)
    tw, vx = raw(m, "m_water_vx")
    twy, vy = raw(m, "m_water_vy")
    wt, wa, wb = np.intersect1d(tw, twy, return_indices=True)
    water = [(t, u, v) for t, u, v in zip(wt, vx[wa], vy[wb]) if math.hypot(u, v) < 3.0]
    tla, wla = raw(m, "c_wpt_lat")
    tlo, wlo = raw(m, "c_wpt_lon")
    ct, ca, cb = np.intersect1d(tla, tlo, return_indices=True)
    wpts = [(t, la, lo) for t, la, lo in zip(ct, wla[ca], wlo[cb]) if -90 <= la <= 90 and not (la == 0 and lo == 0)]
    th, _ = raw(m, "c_heading")
    out = []
    for g in groups:
        segs = []
        # Commands logged 12 h before the deployment's first fix are another deployment's.
        since = g[0][0] - GAP_S
        ours = [w for w in wpts if w[0] >= since]
        held = th[th >= since]
        for a, b in zip(g, g[1:]):
            sel = (td > a[0]) & (td < b[0]) & (d > DIVE_M)
            if not sel.any():
                continue
            first, last = td[sel][0], td[sel][-1]
            persistence = None
            if segs:
                logged = [w for w in water if segs[-1][1][0] <= w[0] <= last]
                persistence = (logged[-1][1], logged[-1][2]) if logged else None
            # Which steering applied: a waypoint of this deployment in force at the dive's start
            # or set during it, else a commanded heading in force at its start, else the
            # measured heading.
            if any(w[0] <= first for w in ours) or any(first < w[0] < last for w in ours):
                steering = "commanded-waypoint"
            elif (held <= first).any():
                steering = "commanded-heading"
            else:
                steering = "measured-heading"
            segs.append((a, b, persistence, steering))
        out.append(segs)
    return out


failures = 0
for folder, cac, extra in DEPLOYMENTS:
    out = WORK / folder.replace("/", "_")
    args = [BIN, "audit", str(GLIDER / folder), "--out", str(out), "--resamples", "10"]
    if extra:
        args += ["--cache", str(GLIDER / cac)]
    subprocess.run(args, check=True, capture_output=True, text=True)
    with open(out / "audit.csv") as fh:
        rows = list(csv.DictReader(fh))
    ours = {}
    for r in rows:
        ours.setdefault(r["deployment"], []).append(r)
    want = [s for s in expected_segments(folder, cac)]
    got = [ours[k] for k in sorted(ours)]
    bad = []
    # Deployments without a segment have no rows: compare the non-empty ones in time order.
    want = [w for w in want if w]
    if len(want) != len(got):
        bad.append(f"{len(got)} deployments with segments, dbdreader {len(want)}")
    for w, g in zip(want, got):
        if len(w) != len(g):
            bad.append(f"{g[0]['deployment']}: {len(g)} segments, dbdreader {len(w)}")
            continue
        for (a, b, persistence, steering), r in zip(w, g):
            if not r["steering"].startswith(steering):
                bad.append(f"{r['deployment']}#{r['segment']} steering: {r['steering']} vs dbdreader {steering}")
            mine = (float(r["persistence_u_mps"]), float(r["persistence_v_mps"])) if r["persistence_u_mps"] else None
            if (mine is None) != (persistence is None) or (mine and max(abs(mine[0] - persistence[0]), abs(mine[1] - persistence[1])) > 6e-4):
                bad.append(f"{r['deployment']}#{r['segment']} persistence: {mine} vs dbdreader {persistence}")
            for fix, side in ((a, "start"), (b, "end")):
                from datetime import datetime, timezone
                t = datetime.strptime(r[f"{side}_utc"], "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc).timestamp()
                if abs(t - fix[0]) > 1e-3 or abs(float(r[f"{side}_lat_deg"]) - fix[1]) > 1e-6 or abs(float(r[f"{side}_lon_deg"]) - fix[2]) > 1e-6:
                    bad.append(f"{r['deployment']}#{r['segment']} {side}: {r[f'{side}_utc']} {r[f'{side}_lat_deg']} {r[f'{side}_lon_deg']} vs {fix}")
    n = sum(len(w) for w in want)
    ok = not bad
    failures += 0 if ok else 1
    print(("ok   " if ok else "FAIL ") + f"{folder}: {n} segments agree with dbdreader" + ("" if ok else "; " + "; ".join(bad[:5])))
sys.exit(1 if failures else 0)
