"""Cross-check `glider-range inspect` on six real USF Slocum binaries (SECOORA/GUTILS test
files in ../shared/data/glider, not committed) against dbdreader 0.6.3 (PyPI): per file and sensor, the number of new values and their
min, max and mean, which must agree to float round-off. Also checks that a factored file
without its cache is refused by name.

Usage: check_slocum.py GLIDER_RANGE_BINARY SHARED_GLIDER_DIR
(SHARED_GLIDER_DIR is ../shared/data/glider; run.sh finds it)
"""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import dbdreader

BIN, GLIDER = sys.argv[1], Path(sys.argv[2])
DATA = GLIDER / "bass-20150407T1300"
CAC = GLIDER / "bass-20160909T1733" / "cac"
# 2014-02-18 flight and science files, two of them with the sensor list factored out.
FILES = ["usf-bass-2014-042-0-13.tbd", "usf-bass-2014-048-1-0.sbd", "usf-bass-2014-048-1-0.tbd",
         "usf-bass-2014-048-1-1.sbd", "usf-bass-2014-048-1-2.sbd", "usf-bass-2014-048-1-2.tbd"]
failures = 0
for path in [DATA / f for f in FILES]:
    ours = json.loads(subprocess.run([BIN, "inspect", "--json", "--cache", str(CAC), str(path)],
                                     check=True, capture_output=True, text=True).stdout)["variables"]
    f = dbdreader.DBD(str(path), cacheDir=str(CAC))
    bad, compared = [], 0
    for name in f.parameterNames:
        try:
            _, v = f.get(name)
        except dbdreader.DbdError:
            v = np.array([])
        mine = ours.get(name)
        if mine is None:
            bad.append(f"{name}: missing")
            continue
        v = v[~np.isnan(v)]
        if mine["valid"] != v.size:
            bad.append(f"{name}: {mine['valid']} values, dbdreader {v.size}")
            continue
        if v.size:
            for key, want in (("min", v.min()), ("max", v.max()), ("mean", v.mean())):
                if abs(mine[key] - want) > 1e-9 * max(1.0, abs(want)):
                    bad.append(f"{name}: {key} {mine[key]!r} vs {want!r}")
        compared += 1
    ok = not bad and compared == len(f.parameterNames)
    failures += 0 if ok else 1
    print(("ok   " if ok else "FAIL ") + f"{path.name}: {compared} sensors agree with dbdreader"
          + ("" if ok else "; " + "; ".join(bad[:5])))
    f.close()

factored = DATA / "usf-bass-2014-048-1-2.sbd"
r = subprocess.run([BIN, "inspect", "--cache", str(DATA), str(factored)], capture_output=True, text=True)
ok = r.returncode != 0 and "0b7d8ab7.cac" in r.stderr
failures += 0 if ok else 1
print(("ok   " if ok else "FAIL ") + "a factored file without its cache is refused naming 0b7d8ab7.cac")
sys.exit(1 if failures else 0)
