"""A planner that does nothing, for measuring the doors themselves (BENCHMARKS.md, "The
page's sandbox door"): `plan` flies each glider from its deployment straight to its
recovery point and every surfacing keeps. Through the CLI it speaks glider-range-planner/1
as a process (`glider-range run --episode csf --planner-cmd "python3
scripts/bench/idle_planner.py"`); in the page, scripts/bench/sandbox.mjs loads the same file
in Pyodide and calls `plan` and `on_surfacing`.
"""

import json
import sys

NAME, VERSION = "idle", "1"


def plan(view, request):
    fleet = {g["id"]: g for g in view["mission"]["fleet"]}
    return [{"glider_id": i, "waypoints": [fleet[i]["deployment"], fleet[i]["recovery"]]} for i in request["gliders"]]


def on_surfacing(state):
    return {"type": "keep"}


def main():
    for line in sys.stdin:
        m = json.loads(line)
        if m["type"] == "hello":
            out = {"type": "hello", "name": NAME, "version": VERSION, "capabilities": ["plan", "surfacing"]}
        elif m["type"] == "plan":
            with open(m["view_path"]) as f:
                out = {"type": "plan", "plans": plan(json.load(f), m)}
        else:
            out = on_surfacing(m)
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
