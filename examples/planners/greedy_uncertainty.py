#!/usr/bin/env python3
"""A closed-loop greedy uncertainty planner for glider-range, in pure Python (no packages).

It speaks glider-range-planner/1 (docs/planner-protocol.md) on stdin/stdout.

* `plan`: it reads the sealed planner view the range hands it, and for each glider picks
  up to four waypoints where the prior's uncertainty times the sampling value is highest,
  within a corridor around the deployment-recovery line that the horizon allows, in open
  water, ordered along the way.
* `surfacing` (closed loop): each time a glider surfaces it counts the observations the
  gliders have reported into the evaluator's kernel weights (the view's
  `objective.kernel`), and sends the glider to the most uncertain, most valuable water
  that is still little covered, at least one dive away, reachable and with time to get
  home; with nothing worth the detour it keeps its waypoints.

Two ways in, one planner (the same answers, so the same fingerprint, through both):

* as a process speaking the protocol, through the CLI:

    glider-range run --episode csf --planner-cmd "python3 examples/planners/greedy_uncertainty.py" --out out/greedy

* in the page (Routes → run your own planner), which loads this file in Pyodide in a
  sandbox and calls `plan(view, request)` and `on_surfacing(state)`; `main()` only runs
  as a process.
"""

import json
import math
import sys

NAME, VERSION = "greedy-uncertainty", "0.2"
WAYPOINTS = 4
# Share of the distance the horizon allows through still water that the route may use.
BUDGET = 0.95
# At a surfacing: share of the time left the legs to a target and on home may take.
SURFACING_BUDGET = 0.8
# At a surfacing: candidates per grid axis, at most (keeps each answer to milliseconds).
CANDIDATES_PER_AXIS = 30
EARTH_M = 6371008.8


def local_m(lon0, lat0, lon, lat):
    """East/north metres of (lon, lat) from (lon0, lat0) on a local flat map."""
    k = math.pi / 180.0
    return ((lon - lon0) * k * EARTH_M * math.cos(lat0 * k), (lat - lat0) * k * EARTH_M)


def surface_values(field):
    """The field's first time and depth level, row-major, longitude fastest."""
    g = field["field"]["axes"]["geometry"]
    n = g["lon"]["len"] * g["lat"]["len"]
    return field["field"]["values"][:n]


def node(grid, k):
    nx = grid["lon"]["len"]
    i, j = k % nx, k // nx
    return grid["lon"]["start"] + i * grid["lon"]["step"], grid["lat"]["start"] + j * grid["lat"]["step"]


def plan_glider(view, glider, allowed):
    dep, rec = glider["deployment"], glider["recovery"]
    speed = glider["vehicle"]["speed_mps"]
    horizon = view["mission"]["clock"]["horizon_s"]
    reach_m = BUDGET * speed * horizon
    bx, by = local_m(dep["lon_deg"], dep["lat_deg"], rec["lon_deg"], rec["lat_deg"])
    line_m = math.hypot(bx, by) or 1.0
    # How far off the line a waypoint may be: half the spare distance.
    half_m = max(0.0, (reach_m - line_m) / 2.0)
    sigma = surface_values(view["uncertainty"])
    value = surface_values(view["sampling_value"])
    grid = view["uncertainty"]["field"]["axes"]["geometry"]
    clearance = glider["dive"]["min_altitude_m"] + 10.0
    candidates = []
    for k, (s, v) in enumerate(zip(sigma, value)):
        if s is None or v is None:
            continue
        lon, lat = node(grid, k)
        if not usable(view, lon, lat, clearance, allowed):
            continue
        x, y = local_m(dep["lon_deg"], dep["lat_deg"], lon, lat)
        along = (x * bx + y * by) / line_m
        off = abs(x * by - y * bx) / line_m
        if 0.1 * line_m < along < 0.9 * line_m and off <= half_m:
            candidates.append((-s * v, along, lon, lat))
    candidates.sort()
    chosen = []
    for _, along, lon, lat in candidates:
        # Spread the picks out along the way.
        if all(abs(along - a) > line_m / (2 * WAYPOINTS) for a, _, _ in chosen):
            chosen.append((along, lon, lat))
        if len(chosen) == WAYPOINTS:
            break
    chosen.sort()
    waypoints = [{"lon_deg": lon, "lat_deg": lat} for _, lon, lat in chosen]
    waypoints.append({"lon_deg": rec["lon_deg"], "lat_deg": rec["lat_deg"]})
    return {"glider_id": glider["id"], "waypoints": waypoints}


class ClosedLoop:
    """What the planner remembers between surfacings: the view, each glider's candidate
    targets [lon, lat, σ·V, kernel weight of the observations so far, x_m, y_m]."""

    def __init__(self, view):
        self.view = view
        self.kernel = view["objective"]["kernel"]
        self.depths = view["objective"]["lattice"]["depths_m"]
        self.counted = {}
        # One flat map for the whole grid (a few tens of km): each observation is placed on
        # it once, and its distance to every candidate is a subtraction.
        d = view["domain"]
        self.origin = (0.5 * (d["west_deg"] + d["east_deg"]), 0.5 * (d["south_deg"] + d["north_deg"]))
        self.candidates = [self.candidates_for(view, k, g) for k, g in enumerate(view["mission"]["fleet"])]
        for cands in self.candidates:
            for c in cands:
                c.extend(local_m(*self.origin, c[0], c[1]))

    @staticmethod
    def candidates_for(view, k, glider):
        grid = view["uncertainty"]["field"]["axes"]["geometry"]
        sigma = surface_values(view["uncertainty"])
        value = surface_values(view["sampling_value"])
        allowed = view["segments"]["allowed"][k]
        allowed = None if allowed is None else set(allowed)
        clearance = glider["dive"]["min_altitude_m"] + 10.0
        nx, ny = grid["lon"]["len"], grid["lat"]["len"]
        si = max(1, -(-nx // CANDIDATES_PER_AXIS))
        sj = max(1, -(-ny // CANDIDATES_PER_AXIS))
        out = []
        for j in range(sj // 2, ny, sj):
            for i in range(si // 2, nx, si):
                c = j * nx + i
                s, v = sigma[c], value[c]
                if s is None or v is None:
                    continue
                lon, lat = node(grid, c)
                if not usable(view, lon, lat, clearance, allowed):
                    continue
                out.append([lon, lat, s * v, 0.0])
        return out

    def count(self, observations):
        """Adds each new observation's kernel weight to every glider's candidates."""
        lh, lz = self.kernel["horizontal_scale_m"], self.kernel["vertical_scale_m"]
        reach = 4.0 * lh
        for lon, lat, z in observations:
            wz = sum(math.exp(-0.5 * ((d - z) / lz) ** 2) for d in self.depths) / len(self.depths)
            ox, oy = local_m(*self.origin, lon, lat)
            for cands in self.candidates:
                for c in cands:
                    x, y = c[4] - ox, c[5] - oy
                    if -reach < x < reach and -reach < y < reach:
                        c[3] += wz * math.exp(-0.5 * (x * x + y * y) / (lh * lh))

    def surfacing(self, m):
        k, gid = m["glider_index"], m["glider_id"]
        obs = m["observations"]
        start = self.counted.get(gid, 0)
        self.count(list(zip(obs["lon_deg"], obs["lat_deg"], obs["depth_m"]))[start:])
        self.counted[gid] = len(obs["t_s"])
        glider = self.view["mission"]["fleet"][k]
        rec = glider["recovery"]
        fix = m["fix"]
        speed = glider["vehicle"]["speed_mps"]
        one_dive_m = speed * glider["dive"]["surface_interval_s"]
        budget_m = SURFACING_BUDGET * speed * m["time_left_s"]
        lam = self.kernel["prior_weight"]
        best = None
        for lon, lat, worth, weight, _, _ in self.candidates[k]:
            out = math.hypot(*local_m(fix["lon_deg"], fix["lat_deg"], lon, lat))
            home = math.hypot(*local_m(lon, lat, rec["lon_deg"], rec["lat_deg"]))
            if out < one_dive_m or out + home > budget_m:
                continue
            score = worth * lam / (lam + weight)
            if (best is None or score > best[0]) and open_leg(self.view, fix, (lon, lat)) and open_leg(
                self.view, {"lon_deg": lon, "lat_deg": lat}, (rec["lon_deg"], rec["lat_deg"])
            ):
                best = (score, lon, lat)
        if best is None:
            return {"type": "keep"}
        return {"type": "replace", "waypoints": [{"lon_deg": best[1], "lat_deg": best[2]}]}


def bathy_cell(grid, lon, lat):
    """The mission-grid cell nearest (lon, lat), or None off the grid."""
    i = round((lon - grid["lon"]["start"]) / grid["lon"]["step"])
    j = round((lat - grid["lat"]["start"]) / grid["lat"]["step"])
    if 0 <= i < grid["lon"]["len"] and 0 <= j < grid["lat"]["len"]:
        return j * grid["lon"]["len"] + i
    return None


def usable(view, lon, lat, clearance, allowed):
    """Whether the mission-grid node nearest (lon, lat) is open water (class 0), at least
    `clearance` deep, and among the `allowed` cells (None: all)."""
    b = bathy_cell(view["bathymetry"]["depth_m"]["geometry"], lon, lat)
    depth = view["bathymetry"]["depth_m"]["values"]
    if b is None or view["cell_class"][b] != 0 or depth[b] is None or depth[b] < clearance:
        return False
    return allowed is None or b in allowed


def open_leg(view, a, b):
    """Whether the straight leg from fix `a` to (lon, lat) `b` stays in open water
    (cell class 0 or 1: ocean or shallow), sampled about every 200 m."""
    grid = view["bathymetry"]["depth_m"]["geometry"]
    n = max(2, int(math.hypot(*local_m(a["lon_deg"], a["lat_deg"], b[0], b[1])) / 200.0))
    for s in range(n + 1):
        f = s / n
        c = bathy_cell(grid, a["lon_deg"] + f * (b[0] - a["lon_deg"]), a["lat_deg"] + f * (b[1] - a["lat_deg"]))
        if c is None or view["cell_class"][c] > 1:
            return False
    return True


# What `plan` remembers for `on_surfacing`: the closed loop's candidates and counts.
_loop = None


def plan(view, request):
    """The plans for the gliders `request["gliders"]` names, in that order (the page's
    Python door calls this, and the protocol's `plan` message below)."""
    global _loop
    fleet = {g["id"]: (k, g) for k, g in enumerate(view["mission"]["fleet"])}
    plans = []
    for gid in request["gliders"]:
        k, g = fleet[gid]
        allowed = view["segments"]["allowed"][k]
        plans.append(plan_glider(view, g, None if allowed is None else set(allowed)))
    _loop = ClosedLoop(view)
    return plans


def on_surfacing(state):
    """The answer to the protocol's `surfacing` message: keep or replace."""
    return _loop.surfacing(state)


def answer(message):
    if message["type"] == "hello":
        return {"type": "hello", "name": NAME, "version": VERSION, "capabilities": ["plan", "surfacing"]}
    if message["type"] == "plan":
        with open(message["view_path"]) as f:
            view = json.load(f)
        return {"type": "plan", "plans": plan(view, {"gliders": message["gliders"], "seed": message["seed"]})}
    if message["type"] == "surfacing":
        return on_surfacing(message)
    raise ValueError("unknown message type " + repr(message["type"]))


def main():
    for line in sys.stdin:
        if line.strip():
            print(json.dumps(answer(json.loads(line))), flush=True)


if __name__ == "__main__":
    main()
