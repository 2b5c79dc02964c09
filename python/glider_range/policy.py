"""A learned closed-loop planner, and the observation the Gymnasium environment gives.

One file, the standard library only, so the same policy runs through every door with the
same fingerprint: from Python (``glider_range.run(planner=glider_range.policy)``), as a
process (``glider-range run --planner-cmd "python3 python/glider_range/policy.py"``) and
in the page (Routes → "Or run your own planner here", Pyodide). ``GliderRange-v0``
(:mod:`glider_range.env`) builds its observations with :func:`observe` and its waypoints
with :func:`waypoint`, so a policy trained there is this planner with other weights.

The observation at a decision (the deployment, then each scheduled surfacing) is what the
glider and its planner know: the sealed view and the surfacing message. For each of the
eight compass headings h (0 = north, clockwise, 45° apart) it holds :data:`FEATURES`
numbers about the leg of :data:`REACH_DIVES` dives' travel along h from the glider's fix:

0. ``value``: uncertainty × sampling value at the leg's end (the view's first time level,
   averaged over the depths the dive reaches), over its maximum on the grid;
1. ``covered``: the glider's own accepted observations near the leg's end, Gaussian-weighted
   with the evaluator's horizontal kernel scale, per dive's worth of observations;
2. ``open``: 1 when the leg stays in open water (cell class 0) at nine points, else 0;
3. ``homeward``: the cosine between h and the bearing to the recovery point;
4. ``urgency``: ``homeward`` × exp(−slack / 4 surface intervals), slack being the time left
   beyond the time home (:func:`home_s`: through the planner's currents, or the reported
   current where that is longer);
5. ``current``: the reported depth-averaged current along h, over the glider's speed;

then four about the glider: time left over the horizon, slack over the horizon, distance
home in legs, and accepted observations so far / 1000. That is ``8 × 6 + 4 = 52`` numbers,
heading-major (:func:`observe`).

The policy scores heading h as ``Σ_i WEIGHTS[i] · feature[h][i]`` and flies the best (the
first at a tie); it homes when :func:`must_home` says so. WEIGHTS were found by the
cross-entropy method on training oceans (``scripts/train-policy.py``; docs/python.md gives
the run and the held-out evaluation).
"""

import json
import math
import sys

NAME, VERSION = "cem-headings", "1"

#: Trained weights of the six per-heading features, written by `scripts/train-policy.py`.
WEIGHTS = [1.5702, -0.896, 1.2084, -0.1673, 1.2321, 0.9876]

HEADINGS = 8
FEATURES = 6
GLOBALS = 4
#: Length of the observation vector.
SIZE = HEADINGS * FEATURES + GLOBALS
#: A leg is this many dives' travel (speed × surface interval) long.
REACH_DIVES = 2.0
EARTH_M = 6371008.8


def _local_m(lon0, lat0, lon, lat):
    k = math.pi / 180.0
    return ((lon - lon0) * k * EARTH_M * math.cos(lat0 * k), (lat - lat0) * k * EARTH_M)


def _offset(lon, lat, east_m, north_m):
    k = math.pi / 180.0
    return (lon + east_m / (EARTH_M * math.cos(lat * k) * k), lat + north_m / (EARTH_M * k))


class Chart:
    """What the policy reads of a sealed view, once per mission (glider ``k``)."""

    def __init__(self, view, k=0):
        glider = view["mission"]["fleet"][k]
        self.glider_id = glider["id"]
        self.recovery = (glider["recovery"]["lon_deg"], glider["recovery"]["lat_deg"])
        self.deployment = (glider["deployment"]["lon_deg"], glider["deployment"]["lat_deg"])
        self.speed_mps = glider["vehicle"]["speed_mps"]
        self.interval_s = glider["dive"]["surface_interval_s"] + glider["dive"]["surface_duration_s"]
        self.horizon_s = view["mission"]["clock"]["horizon_s"]
        self.per_dive = max(1.0, glider["dive"]["surface_interval_s"] / view["mission"]["observation"]["interval_s"])
        self.reach_m = REACH_DIVES * self.speed_mps * glider["dive"]["surface_interval_s"]
        self.kernel_m = view["objective"]["kernel"]["horizontal_scale_m"]
        self.grid = view["bathymetry"]["depth_m"]["geometry"]
        self.cell_class = view["cell_class"]
        self.target_m = glider["dive"]["target_depth_m"]
        self._value(view, self.target_m)
        self.set_currents(view["currents"])

    def set_currents(self, currents):
        """The currents the planner may use (the view's, or a refreshed forecast's), as
        the depth mean over the depths a dive reaches on their own grid; none when they
        are off or analytic (the reported current stands in)."""
        self.currents = None
        if currents.get("mode") != "gridded":
            return
        f = currents["field"]
        g, times = f["axes"]["geometry"], f["axes"]["time_s"]["values"]
        depths = f["axes"]["depth_m"]["values"]
        n = g["lon"]["len"] * g["lat"]["len"]
        levels = [d for d, z in enumerate(depths) if z <= self.target_m] or [0]
        mean = []
        for t in range(len(times)):
            for c in range(n):
                us = [f["u_mps"][(t * len(depths) + d) * n + c] for d in levels]
                vs = [f["v_mps"][(t * len(depths) + d) * n + c] for d in levels]
                us, vs = [x for x in us if x is not None], [x for x in vs if x is not None]
                mean.append((sum(us) / len(us) if us else 0.0, sum(vs) / len(vs) if vs else 0.0))
        self.currents = (g, times, n, mean)

    def current_at(self, lon, lat, t_s):
        """The depth-mean current (east, north, m/s) at the nearest node and time, or None."""
        if self.currents is None:
            return None
        g, times, n, mean = self.currents
        i = min(max(round((lon - g["lon"]["start"]) / g["lon"]["step"]), 0), g["lon"]["len"] - 1)
        j = min(max(round((lat - g["lat"]["start"]) / g["lat"]["step"]), 0), g["lat"]["len"] - 1)
        k = min(range(len(times)), key=lambda k: abs(times[k] - t_s))
        return mean[k * n + j * g["lon"]["len"] + i]

    def _value(self, view, target_m):
        u, v = view["uncertainty"]["field"], view["sampling_value"]["field"]
        g = u["axes"]["geometry"]
        depths = u["axes"]["depth_m"]["values"]
        n = g["lon"]["len"] * g["lat"]["len"]
        levels = [d for d, z in enumerate(depths) if z <= target_m] or [0]
        # A sampling value on other axes than the uncertainty's is left out (value = σ).
        same = v["axes"] == u["axes"]
        out = []
        for c in range(n):
            s, m = 0.0, 0
            for d in levels:
                a, b = u["values"][d * n + c], v["values"][d * n + c] if same else 1.0
                if a is not None and b is not None:
                    s, m = s + a * b, m + 1
            out.append(s / m if m else 0.0)
        top = max(out) if out and max(out) > 0 else 1.0
        self.value_grid, self.value = g, [x / top for x in out]

    def value_at(self, lon, lat):
        g = self.value_grid
        i = round((lon - g["lon"]["start"]) / g["lon"]["step"])
        j = round((lat - g["lat"]["start"]) / g["lat"]["step"])
        if 0 <= i < g["lon"]["len"] and 0 <= j < g["lat"]["len"]:
            return self.value[j * g["lon"]["len"] + i]
        return 0.0

    def open_at(self, lon, lat):
        g = self.grid
        i = round((lon - g["lon"]["start"]) / g["lon"]["step"])
        j = round((lat - g["lat"]["start"]) / g["lat"]["step"])
        return 0 <= i < g["lon"]["len"] and 0 <= j < g["lat"]["len"] and self.cell_class[j * g["lon"]["len"] + i] == 0

    def leg_open(self, a, b):
        return all(self.open_at(a[0] + (b[0] - a[0]) * t / 8, a[1] + (b[1] - a[1]) * t / 8) for t in range(9))


def start_state(chart):
    """The decision at deployment, in a surfacing message's shape."""
    return {
        "glider_id": chart.glider_id,
        "fix": {"t_s": 0.0, "lon_deg": chart.deployment[0], "lat_deg": chart.deployment[1]},
        "time_left_s": chart.horizon_s,
        "depth_averaged_current_mps": [0.0, 0.0],
        "observations": {"t_s": [], "lon_deg": [], "lat_deg": [], "depth_m": [], "value": []},
    }


def _here(state):
    return state["fix"]["lon_deg"], state["fix"]["lat_deg"]


def _ground_speed(chart, c, ux, uy):
    """Speed made good along (ux, uy) through current ``c``, crabbing against its cross
    component (at least a quarter of the glider's speed)."""
    along = c[0] * ux + c[1] * uy
    cross = c[1] * ux - c[0] * uy
    through = math.sqrt(max(chart.speed_mps**2 - cross**2, 0.0))
    return max(0.25 * chart.speed_mps, through + along)


def home_s(chart, state):
    """Time home on the straight line: through the planner's currents (the view's, or the
    latest forecast) piece by piece at the time the glider gets there, and through the
    last reported depth-averaged current; the longer of the two."""
    lon, lat = _here(state)
    x, y = _local_m(lon, lat, *chart.recovery)
    d = math.hypot(x, y)
    if d == 0.0:
        return 0.0
    ux, uy = x / d, y / d
    reported = d / _ground_speed(chart, state.get("depth_averaged_current_mps") or (0.0, 0.0), ux, uy)
    if chart.currents is None:
        return reported
    t, pieces = state["fix"]["t_s"], 16
    for k in range(pieces):
        f = (k + 0.5) / pieces
        c = chart.current_at(lon + (chart.recovery[0] - lon) * f, lat + (chart.recovery[1] - lat) * f, t)
        t += (d / pieces) / _ground_speed(chart, c, ux, uy)
    return max(reported, t - state["fix"]["t_s"])


def slack_s(chart, state):
    """Time left beyond the time home."""
    return state["time_left_s"] - home_s(chart, state)


def must_home(chart, state):
    """Whether the glider must head home now: less than a fifth of the time home and
    one and a half dives to spare."""
    return state["time_left_s"] < 1.2 * home_s(chart, state) + 1.5 * chart.interval_s


def leg_end(chart, state, h):
    """Where the leg along heading index ``h`` ends."""
    lon, lat = _here(state)
    a = h * 2.0 * math.pi / HEADINGS
    return _offset(lon, lat, chart.reach_m * math.sin(a), chart.reach_m * math.cos(a))


def observe(chart, state):
    """The observation vector (52 numbers, the layout above)."""
    lon, lat = _here(state)
    own = state["observations"]
    pts = [_local_m(lon, lat, a, b) for a, b in zip(own["lon_deg"], own["lat_deg"])]
    hx, hy = _local_m(lon, lat, *chart.recovery)
    home_m = math.hypot(hx, hy)
    slack = slack_s(chart, state)
    urgency = math.exp(-max(slack, 0.0) / (4.0 * chart.interval_s))
    cu, cv = state.get("depth_averaged_current_mps") or (0.0, 0.0)
    two_l2 = 2.0 * chart.kernel_m * chart.kernel_m
    out = []
    for h in range(HEADINGS):
        a = h * 2.0 * math.pi / HEADINGS
        ex, ey = chart.reach_m * math.sin(a), chart.reach_m * math.cos(a)
        end = leg_end(chart, state, h)
        covered = sum(math.exp(-((px - ex) ** 2 + (py - ey) ** 2) / two_l2) for px, py in pts) / chart.per_dive
        homeward = (math.sin(a) * hx + math.cos(a) * hy) / home_m if home_m > 0 else 0.0
        out += [
            chart.value_at(*end),
            min(covered, 10.0),
            1.0 if chart.leg_open((lon, lat), end) else 0.0,
            homeward,
            homeward * urgency,
            (cu * math.sin(a) + cv * math.cos(a)) / chart.speed_mps,
        ]
    out += [
        state["time_left_s"] / chart.horizon_s,
        slack / chart.horizon_s,
        home_m / chart.reach_m,
        len(pts) / 1000.0,
    ]
    return out


def scores(obs, weights=None):
    """Each heading's score under ``weights`` (default :data:`WEIGHTS`)."""
    w = WEIGHTS if weights is None else weights
    return [sum(w[i] * obs[h * FEATURES + i] for i in range(FEATURES)) for h in range(HEADINGS)]


def best(obs, weights=None):
    """The heading index with the highest score (the first at a tie)."""
    s = scores(obs, weights)
    return max(range(HEADINGS), key=lambda h: s[h])


def waypoint(chart, state, h):
    """The waypoint of heading index ``h``: the leg's end, rounded to 1e-7°."""
    lon, lat = leg_end(chart, state, h)
    return {"lon_deg": round(lon, 7), "lat_deg": round(lat, 7)}


_charts = {}
_homing = set()


def plan(view, request):
    """The first leg of every glider, from its deployment."""
    plans = []
    _homing.clear()
    for k, gid in enumerate(request["gliders"]):
        chart = _charts[gid] = Chart(view, k)
        state = start_state(chart)
        plans.append({"glider_id": gid, "waypoints": [waypoint(chart, state, best(observe(chart, state)))]})
    return plans


def on_surfacing(state):
    """The next leg, or home when time runs short (then keep)."""
    gid = state["glider_id"]
    if "forecast" in state:
        for c in _charts.values():
            c.set_currents(state["forecast"]["currents"])
    chart = _charts[gid]
    if gid in _homing:
        return None
    if must_home(chart, state):
        _homing.add(gid)
        return {"type": "replace", "waypoints": []}
    return {"type": "replace", "waypoints": [waypoint(chart, state, best(observe(chart, state)))]}


def main():
    """The planner protocol on stdin/stdout (docs/planner-protocol.md)."""
    for line in sys.stdin:
        m = json.loads(line)
        if m["type"] == "hello":
            answer = {"type": "hello", "name": NAME, "version": VERSION, "capabilities": ["plan", "surfacing"]}
        elif m["type"] == "plan":
            with open(m["view_path"], encoding="utf-8") as f:
                view = json.load(f)
            answer = {"type": "plan", "plans": plan(view, {"gliders": m["gliders"], "seed": m["seed"]})}
        else:
            answer = on_surfacing(m) or {"type": "keep"}
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
