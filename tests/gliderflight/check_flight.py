"""Parity of `glider-range flight` and `flight-calibrate` with gliderflight 1.2.1 itself on
a second, generated record (a 2 s time base, a different glider trim and surfacings),
run by tests/gliderflight/run.sh inside a venv it creates with pinned versions.

Usage: check_flight.py GLIDER_RANGE_BINARY WORKDIR GLIDERFLIGHT_REFERENCE_DIR
(the reference folder ../shared/reference/gliderflight: its params.json and the real
bass_2014 record, which are not committed; run.sh finds it)
Prints one line per check and exits non-zero on the first failure.
"""
import json
import subprocess
import sys
from functools import partial
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

import gliderflight
from gliderflight import gliderflight as gfmod

BIN, WORK, REFERENCE = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
WORK.mkdir(parents=True, exist_ok=True)
PARAMS = REFERENCE / "params.json"
BASS = REFERENCE / "bass_2014" / "input.csv"
p = json.loads(PARAMS.read_text())
m = p["model"]
gfmod.DEBUG_PARALLEL_EXECUTION = True  # serial, one interval (max_CPUs=1)
failures = 0


def check(name, ok, detail):
    global failures
    print(("ok   " if ok else "FAIL ") + name + ": " + detail)
    failures += 0 if ok else 1


def define(model):
    model.define(mg=m["mg"], Vg=m["Vg"], Cd0=m["Cd0"], ah=m["ah"], AR=m["AR"],
                 Omega=m["Omega_deg"] * np.pi / 180, S=m["S"], eOsborne=m["eOsborne"],
                 Cd1_hull=m["Cd1_hull"], epsilon=m["epsilon"])


# A generated record: three dives to 40-70 m on a 2 s base, pitch +-22..28 deg with
# smooth inflections, pumped volume +-240 cc, a stratified density, surfacings between.
rng = np.random.default_rng(20141218)
dt = 2.0
t, depth, pitch, vbp = [], [], [], []
clock = 0.0
for dive in range(3):
    zmax = 40 + 30 * rng.random()
    theta = np.deg2rad(22 + 6 * rng.random())
    for phase, (z0, z1, sgn) in enumerate([(0.3, zmax, -1), (zmax, 0.3, 1)]):
        rate = 0.11 + 0.03 * rng.random()
        n = int(abs(z1 - z0) / rate / dt)
        for k in range(n):
            f = k / n
            t.append(clock); clock += dt
            depth.append(z0 + (z1 - z0) * f)
            ramp = min(1.0, 8 * min(f, 1 - f) + 0.05)
            pitch.append(sgn * theta * ramp)
            vbp.append(sgn * 240 * min(1.0, 10 * f + 0.1))
    for k in range(30):  # at the surface
        t.append(clock); clock += dt
        depth.append(0.2); pitch.append(np.deg2rad(3)); vbp.append(240)
t = np.array(t); depth = np.array(depth)
pressure_bar = depth * 1025 * 9.81 / 1e5 + rng.normal(0, 2e-4, t.size)
density = 1024.0 + 0.03 * depth + rng.normal(0, 1e-3, t.size)
rec = np.column_stack([t, pressure_bar, np.array(pitch), np.array(vbp), density])
inp = WORK / "input.csv"
np.savetxt(inp, rec, delimiter=",", header="time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3",
           comments="", fmt="%.17g")
data = dict(time=t, pressure=rec[:, 1], pitch=rec[:, 2], buoyancy_change=rec[:, 3], density=rec[:, 4])
names = "t,u,w,U,alpha,pitch,ww,depth".split(",")


def ours(model, *extra):
    out = WORK / f"ours_{model}{'_tight' if extra else ''}.csv"
    subprocess.run([BIN, "flight", "--model", model, "--input", str(inp), "--params", str(PARAMS),
                    "--out", str(out), *extra], check=True, capture_output=True)
    return np.genfromtxt(out, delimiter=",", names=True)


def theirs(result):
    return {n: np.asarray(v, float) for n, v in zip(names, result)}


def report(a, b, rows, atol, rtol):
    worst = {}
    ok = True
    for n in names:
        d = np.abs(a[n][rows] - b[n][rows])
        worst[n] = float(d.max())
        ok &= bool(np.all(d <= atol + rtol * np.abs(b[n][rows])))
    return ok, " ".join(f"{k}={v:.1e}" for k, v in worst.items())


# Steady: compare rows whose alpha comes from converged table nodes only.
sm = gliderflight.SteadyStateGliderModel(rho0=p["steady_state"]["rho0"])
define(sm)
st = theirs(sm.solve(dict(data)))
nodes = sm.pitch_i
ier = np.array([fsolve(sm.model_fun, x / 50, args=(x, sm.Cd0), full_output=1)[2] for x in nodes])
a = np.abs(rec[:, 2])
inside = (a >= nodes.min()) & (a <= nodes.max())
j = np.clip(np.searchsorted(nodes, a, side="right") - 1, 0, len(nodes) - 2)
good = ~inside | ((ier[j] == 1) & (ier[np.minimum(j + 1, len(nodes) - 1)] == 1))
ok, detail = report(ours("steady"), st, good, 1e-8, 1e-7)
check("steady model vs gliderflight", ok, f"{good.sum()} of {t.size} rows (atol 1e-8, rtol 1e-7): {detail}")

# Dynamic: gliderflight with the integrator tightened as the reference folder did (rtol 1e-9,
# atol 1e-12) against ours at the same tolerances; then both at scipy's defaults, each
# measured against that tight solution (the default run is only ~1 % accurate, and where a
# step straddles a surfacing the two loose runs part by more than either's own error).
dyn = p["dynamic"]
gfmod.solve_ivp = partial(solve_ivp, rtol=1e-9, atol=1e-12)
dm = gliderflight.DynamicGliderModel(rho0=dyn["rho0"], k1=dyn["k1"], k2=dyn["k2"], max_CPUs=1)
define(dm)
tight = theirs(dm.solve(dict(data)))
gfmod.solve_ivp = solve_ivp
mine_tight = ours("dynamic", "--rtol", "1e-9", "--atol", "1e-12")
# At rest (surface) the direction atan2(w, u) of a ~1e-9 m/s velocity is round-off: alpha
# is compared only where the glider moves.
moving = tight["U"] > 1e-3
others = [n for n in names if n != "alpha"]
ok = all(np.all(np.abs(mine_tight[n] - tight[n]) <= 1e-6 + 1e-6 * np.abs(tight[n])) for n in others)
ok_alpha, detail = report(mine_tight, tight, moving, 1e-6, 1e-6)
check("dynamic model (rtol 1e-9) vs gliderflight (rtol 1e-9)", ok and ok_alpha,
      f"atol 1e-6, rtol 1e-6; alpha on the {moving.sum()} moving rows: {detail}")
dm = gliderflight.DynamicGliderModel(rho0=dyn["rho0"], k1=dyn["k1"], k2=dyn["k2"], max_CPUs=1)
define(dm)
loose = theirs(dm.solve(dict(data)))
mine = ours("dynamic")
err = lambda x, n: float(np.abs(x[n] - tight[n]).max())
ok = all(err(mine, n) <= 2 * err(loose, n) + 1e-6 for n in ("u", "w", "U", "depth"))
check("dynamic model (default tolerances): error against the tight solution, ours vs gliderflight's", ok,
      " ".join(f"{n}: {err(mine, n):.1e} vs {err(loose, n):.1e}" for n in ("u", "w", "U", "depth"))
      + f"; ours - gliderflight's at defaults: U {float(np.abs(mine['U'] - loose['U']).max()):.1e}")

# Steady calibration of Cd0 and mg on the real bass_2014 record, same mask.
real = np.genfromtxt(BASS, delimiter=",", names=True)
cal = gliderflight.SteadyStateCalibrate(rho0=p["steady_state"]["rho0"])
define(cal)
cal.set_input_data(real["time_s"], real["pressure_bar"], real["pitch_rad"], real["buoyancy_change_cc"], real["density_kgm3"])
cal.OR(real["pressure_bar"] * 10 < 2.0)
cal.OR(np.abs(real["pitch_rad"]) < np.deg2rad(10.0))
fit = cal.calibrate("Cd0", "mg")
out = subprocess.run([BIN, "flight-calibrate", "--model", "steady", "--input",
                      str(BASS),
                      "--params", str(PARAMS), "--fit", "Cd0,mg"], check=True, capture_output=True, text=True)
mine = json.loads(out.stdout)["fitted"]
ok = abs(mine["Cd0"] - fit["Cd0"]) < 1e-6 and abs(mine["mg"] - fit["mg"]) < 1e-4
check("steady calibration (Cd0, mg) vs SteadyStateCalibrate", ok,
      f"ours Cd0={mine['Cd0']:.6f} mg={mine['mg']:.4f}; gliderflight Cd0={fit['Cd0']:.6f} mg={fit['mg']:.4f}")
sys.exit(1 if failures else 0)
