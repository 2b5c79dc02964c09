#!/usr/bin/env python3
"""A greedy uncertainty planner for glider-range, in pure Python (no packages).

It speaks glider-range-planner/1 (docs/planner-protocol.md) on stdin/stdout: it reads the
sealed planner view the range hands it, and for each glider picks up to four waypoints
where the prior's uncertainty times the sampling value is highest, within a corridor
around the deployment-recovery line that the horizon allows, in open water, ordered along
the way. Run it through the range:

    glider-range run --episode csf --planner-cmd "python3 examples/planners/greedy_uncertainty.py" --out out/greedy
"""

import json
import math
import sys

NAME, VERSION = "greedy-uncertainty", "0.1"
WAYPOINTS = 4
# Share of the distance the horizon allows through still water that the route may use.
BUDGET = 0.95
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
    bathy_grid = view["bathymetry"]["depth_m"]["geometry"]
    depth = view["bathymetry"]["depth_m"]["values"]
    clearance = glider["dive"]["min_altitude_m"] + 10.0
    candidates = []
    for k, (s, v) in enumerate(zip(sigma, value)):
        if s is None or v is None:
            continue
        lon, lat = node(grid, k)
        # The nearest mission-grid node must be open water, deep enough, and allowed.
        bi = round((lon - bathy_grid["lon"]["start"]) / bathy_grid["lon"]["step"])
        bj = round((lat - bathy_grid["lat"]["start"]) / bathy_grid["lat"]["step"])
        if not (0 <= bi < bathy_grid["lon"]["len"] and 0 <= bj < bathy_grid["lat"]["len"]):
            continue
        b = bj * bathy_grid["lon"]["len"] + bi
        if view["cell_class"][b] != 0 or depth[b] is None or depth[b] < clearance:
            continue
        if allowed is not None and b not in allowed:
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


def answer(message):
    if message["type"] == "hello":
        return {"type": "hello", "name": NAME, "version": VERSION, "capabilities": ["plan"]}
    if message["type"] == "plan":
        with open(message["view_path"]) as f:
            view = json.load(f)
        fleet = {g["id"]: (k, g) for k, g in enumerate(view["mission"]["fleet"])}
        plans = []
        for gid in message["gliders"]:
            k, g = fleet[gid]
            allowed = view["segments"]["allowed"][k]
            plans.append(plan_glider(view, g, None if allowed is None else set(allowed)))
        return {"type": "plan", "plans": plans}
    raise ValueError("unknown message type " + repr(message["type"]))


def main():
    for line in sys.stdin:
        if line.strip():
            print(json.dumps(answer(json.loads(line))), flush=True)


if __name__ == "__main__":
    main()
