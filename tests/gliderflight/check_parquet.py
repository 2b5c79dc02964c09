"""The benchmark's Parquet tables read by pyarrow 26.0.1 (Apache Arrow's C++ reader) against the
same batch's summary.csv, dataset.jsonl and one mission's artifacts: `bench --preset paper
--episodes csf --seeds 1,2 --artifacts` writes parquet/{missions,plans,trajectories,observations,metrics}.parquet.

* missions: one row per summary.csv row, in its order, with the same fingerprint, planner,
  version, seed, dive and metrics (recovery time and skill null where summary.csv is empty);
* plans: each mission's waypoints equal dataset.jsonl's plan, in order;
* trajectories and observations: per mission as many rows as the mission's trajectory.csv and
  observations.csv, and for one mission the values themselves (positions and times exact,
  observed values with their nulls, QC flags);
* metrics: for every mission the fleet's skill and executed distance equal summary.csv's.

Usage: check_parquet.py path/to/glider-range WORKDIR
"""
import csv
import json
import math
import subprocess
import sys

import pyarrow.parquet as pq

cli, work = sys.argv[1], sys.argv[2]
subprocess.run([cli, "bench", "--preset", "paper", "--episodes", "csf", "--seeds", "1,2", "--artifacts", "--out", work],
               check=True, capture_output=True)
summary = list(csv.DictReader(open(f"{work}/summary.csv")))
dataset = [json.loads(line) for line in open(f"{work}/dataset.jsonl")]
t = {name: pq.read_table(f"{work}/parquet/{name}.parquet").to_pylist()
     for name in ["missions", "plans", "trajectories", "observations", "metrics"]}
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def same(a, b):
    if b in ("", None):
        return a is None
    if isinstance(a, bool):
        return str(a).lower() == b
    return a == type(a)(b) if not isinstance(a, float) else math.isclose(a, float(b), rel_tol=0, abs_tol=0)


m = t["missions"]
check(len(m) == len(summary), f"missions: {len(m)} rows, summary.csv {len(summary)}")
cols = ["fingerprint", "planner", "planner_version", "seed", "dive", "executed_distance_km", "duration_h", "completed",
        "recovered", "recovery_time_h", "hard_violations", "skill", "rmse_prior", "rmse_post", "replans", "planner_timed_out"]
bad = [(k, c) for k, (row, s) in enumerate(zip(m, summary)) for c in cols if not same(row[c], s[c])]
check(not bad and [r["mission"] for r in m] == list(range(len(m))), f"missions equal summary.csv in {len(cols)} columns {bad[:3]}")

plans = t["plans"]
want = [(k, p["glider_id"], w["lon_deg"], w["lat_deg"], w["acceptance_radius_m"], w["dwell_s"])
        for k, d in enumerate(dataset) for p in d["plan"]["plans"] for w in p["waypoints"]]
got = [(r["mission"], r["glider_id"], r["lon_deg"], r["lat_deg"], r["acceptance_radius_m"], r["dwell_s"]) for r in plans]
check(got == want, f"plans: {len(got)} waypoints equal dataset.jsonl's plans")


def artifact_dir(s):
    return f"{work}/{s['episode']}-{s['planner']}-seed{s['seed']}-{s['dive']}"


for name, file in [("trajectories", "trajectory.csv"), ("observations", "observations.csv")]:
    counts = [sum(1 for _ in open(f"{artifact_dir(s)}/{file}")) - 1 for s in summary]
    per = [0] * len(summary)
    for r in t[name]:
        per[r["mission"]] += 1
    check(per == counts, f"{name}: rows per mission equal each mission's {file} ({sum(counts)} rows)")

k = next(i for i, s in enumerate(summary) if s["planner"] == "science-astar")
traj = [r for r in t["trajectories"] if r["mission"] == k]
rows = list(csv.DictReader(open(f"{artifact_dir(summary[k])}/trajectory.csv")))
check(all(r["t_s"] == float(c["t_s"]) and r["lon_deg"] == float(c["lon_deg"]) and r["lat_deg"] == float(c["lat_deg"])
          and r["depth_m"] == float(c["depth_m"]) and r["phase"] == c["phase"] and r["status"] == c["status"]
          for r, c in zip(traj, rows)), f"trajectories of {summary[k]['planner']} seed {summary[k]['seed']} equal its trajectory.csv")
obs = [r for r in t["observations"] if r["mission"] == k]
rows = list(csv.DictReader(open(f"{artifact_dir(summary[k])}/observations.csv")))
check(all(r["t_s"] == float(c["t_s"]) and r["depth_m"] == float(c["depth_m"]) and same(r["value"], c["value"])
          and str(r["qc_flag"]) == c["qc_flag"] for r, c in zip(obs, rows)), "and its observations equal observations.csv")

fleet = {(r["mission"], r["metric"]): r["value"] for r in t["metrics"] if r["glider_id"] == ""}
ok = all(same(fleet.get((i, "executed_distance_km")), s["executed_distance_km"]) and
         (s["skill"] == "" or same(fleet.get((i, "skill")), s["skill"])) for i, s in enumerate(summary))
check(ok, f"metrics: the fleet's skill and executed distance equal summary.csv's ({len(t['metrics'])} rows in long form)")
sys.exit(1 if failures else 0)
