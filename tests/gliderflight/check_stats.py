"""The benchmark's statistics (stats.json) recomputed from its summary.csv with NumPy and SciPy
1.17.1: `bench --preset paper --episodes csf --seeds 1..8` gives 72 missions in three families. For every
family, metric and planner:

* n and the mean equal NumPy's (to round-off);
* the percentile-bootstrap interval of the mean agrees with `scipy.stats.bootstrap`
  (method "percentile", 10,000 resamples, its own random stream) to within 6 % of the
  interval's width, the Monte Carlo error of two independent bootstraps (exact for a
  constant sample);
* the paired difference against `direct` (seeds where both have a value), its interval the
  same way, and the win rate (ties half) equal a direct count;
* the mean Kendall τ-b of each complete seed's values against the planners' means equals
  `scipy.stats.kendalltau` (its default, τ-b) to round-off;
* each planner's probability of ranking first agrees with a NumPy bootstrap of the seeds
  to within 0.03.

Usage: check_stats.py path/to/glider-range WORKDIR
"""
import csv
import json
import subprocess
import sys

import numpy as np
from scipy import stats as sps

cli, work = sys.argv[1], sys.argv[2]
subprocess.run([cli, "bench", "--preset", "paper", "--episodes", "csf", "--seeds", "1..8", "--out", work], check=True, capture_output=True)
rows = list(csv.DictReader(open(f"{work}/summary.csv")))
result = json.load(open(f"{work}/stats.json"))
failures = []
checked = {"means": 0, "intervals": 0, "paired": 0, "tau": 0, "first": 0}
rng = np.random.default_rng(20261220)


def fail(what):
    print("FAIL " + what)
    failures.append(what)


def value(text):
    return float(text) if text not in ("", None) else np.nan


def interval_agrees(x, got, what):
    x = np.asarray(x)
    if np.ptp(x) == 0:
        ok = np.isclose(got["lo"], x[0], rtol=1e-12) and np.isclose(got["hi"], x[0], rtol=1e-12)
    else:
        ref = sps.bootstrap((x,), np.mean, n_resamples=10_000, method="percentile", confidence_level=0.95,
                            random_state=rng).confidence_interval
        tol = 0.06 * (ref.high - ref.low)
        ok = abs(got["lo"] - ref.low) <= tol and abs(got["hi"] - ref.high) <= tol
    if not ok:
        fail(f"{what}: interval [{got['lo']}, {got['hi']}] against SciPy's")
    checked["intervals"] += 1


for fam in result["families"]:
    episode, dive = fam["family"].split("/")
    seeds = fam["seeds"]
    members = [r for r in rows if r["episode"] == episode and r["dive"] == dive]
    for table in fam["metrics"]:
        metric, higher = table["metric"], table["higher_is_better"]
        values = {p: np.array([value(next((r[metric] for r in members if r["planner"] == p and int(r["seed"]) == s), ""))
                               for s in seeds]) for p in fam["planners"]}
        base = values[result["baseline"]]
        for row in table["rows"]:
            x = values[row["planner"]]
            own = x[~np.isnan(x)]
            what = f"{fam['family']} {metric} {row['planner']}"
            if row["n"] != own.size or (own.size and not np.isclose(row["mean"]["estimate"], own.mean(), rtol=1e-12, atol=1e-15)):
                fail(f"{what}: n {row['n']} mean {row['mean']} against {own.size}, {own.mean() if own.size else None}")
            checked["means"] += 1
            if own.size:
                interval_agrees(own, row["mean"], what)
            if row["vs_baseline"] is not None:
                both = ~np.isnan(x) & ~np.isnan(base)
                d = x[both] - base[both]
                wins = np.where(d == 0, 0.5, (d > 0) if higher else (d < 0)).mean()
                p = row["vs_baseline"]
                if p["n"] != d.size or not np.isclose(p["difference"]["estimate"], d.mean(), rtol=1e-12, atol=1e-15) \
                        or not np.isclose(p["win_rate"], wins):
                    fail(f"{what}: paired {p} against n {d.size}, {d.mean()}, wins {wins}")
                interval_agrees(d, p["difference"], what + " minus baseline")
                checked["paired"] += 1
        table_full = np.array([values[p] for p in fam["planners"]])
        complete = ~np.isnan(table_full).any(axis=0)
        full = table_full[:, complete]
        if table["complete_seeds"] != full.shape[1]:
            fail(f"{fam['family']} {metric}: {table['complete_seeds']} complete seeds against {full.shape[1]}")
        if full.shape[1]:
            means = full.mean(axis=1)
            taus = [sps.kendalltau(full[:, k], means).statistic for k in range(full.shape[1])]
            taus = [t for t in taus if np.isfinite(t)]
            want = float(np.mean(taus)) if taus else None
            got = table["kendall_tau_mean"]
            if (want is None) != (got is None) or (want is not None and abs(got - want) > 1e-12):
                fail(f"{fam['family']} {metric}: Kendall tau-b mean {got} against SciPy's {want}")
            checked["tau"] += 1
            idx = rng.integers(0, full.shape[1], size=(10_000, full.shape[1]))
            boot = full[:, idx].mean(axis=2)
            best = boot.max(axis=0) if higher else boot.min(axis=0)
            ties = (boot == best)
            first = (ties / ties.sum(axis=0)).mean(axis=1)
            for row, f in zip(table["rows"], first):
                if abs(row["p_first"] - f) > 0.03:
                    fail(f"{fam['family']} {metric} {row['planner']}: P(first) {row['p_first']} against {f:.3f}")
                checked["first"] += 1

print(("ok   " if not failures else "FAIL ") +
      "stats.json against NumPy and SciPy: " + ", ".join(f"{k} {v}" for k, v in checked.items()))
sys.exit(1 if failures else 0)
