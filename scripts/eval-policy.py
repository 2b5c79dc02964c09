#!/usr/bin/env python3
"""Evaluates the learned planner (python/glider_range/policy.py) on held-out oceans beside
the built-in baselines, with bootstrap intervals.

- **Oceans**: seeds ``--seeds`` (default 1..30, the test split: scripts/train-policy.py
  trains on seeds from 1001) of each of ``--families`` (default ``csf-seeded`` and
  ``dse-seeded``), fixed dive, every planner given ``planner_seed(seed)`` as
  ``glider-range bench`` gives it, so the built-ins' missions are bench's.
- **Planners**: ``learned``, the module ``glider_range.policy`` with its trained WEIGHTS
  through ``glider_range.run(..., planner=policy)``; ``hand-set``, the same policy with its
  initial hand-set weights ``[1, -1, 2, 0, 1, 0.5]`` (an untrained control:
  :class:`Weighted`, policy.py's functions with other weights, recorded under its own name);
  ``direct``, ``science-astar`` and ``adaptive-science`` (closed loop), built-in.
- **Statistics**, per family and over both together: each planner's mean skill (S_rec, an
  unrecovered mission's skill as it is scored) with its 95 % percentile-bootstrap interval
  over the oceans, the recovered count, and the paired difference learned − each other
  planner with its 95 % paired bootstrap interval and the learned planner's win rate (ties
  count half). ``--resamples`` resamples (default 10,000) from ``default_rng(--bootstrap-seed)``.
- **Checks**: :class:`Weighted` with the trained weights flies exactly the policy's track
  (so the control differs from the learned planner by its weights alone), and the first
  ``--check`` learned runs have the fingerprint of ``glider-range run --episode
  DIR/episode.json --planner-cmd "python3 python/glider_range/policy.py" --seed S --dive
  fixed`` (the CLI, ``--cli``), the planner then being a separate CPython process.

Prints a markdown table; ``--out FILE.csv`` also writes one row per mission (family, seed,
planner_seed, planner, skill, recovered, fingerprint). Run from the repository root::

    PYTHONPATH=python target/py-venv/bin/python scripts/eval-policy.py --out target/eval-policy.csv
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import glider_range as gr
from glider_range import policy

ROOT = Path(__file__).resolve().parent.parent

HAND_SET = [1.0, -1.0, 2.0, 0.0, 1.0, 0.5]
BUILT_IN = ["direct", "science-astar", "adaptive-science"]


class Weighted:
    """policy.py's planner with other weights: its plan and on_surfacing, the same
    features, homing and waypoints, scored with ``weights``."""

    VERSION = policy.VERSION

    def __init__(self, weights: list[float], name: str) -> None:
        self.weights, self.NAME = list(weights), name
        self._charts: dict[str, policy.Chart] = {}
        self._homing: set[str] = set()

    def _next(self, chart: policy.Chart, state: dict) -> dict:
        return policy.waypoint(chart, state, policy.best(policy.observe(chart, state), self.weights))

    def plan(self, view, request):
        self._homing.clear()
        plans = []
        for k, gid in enumerate(request["gliders"]):
            chart = self._charts[gid] = policy.Chart(view, k)
            plans.append({"glider_id": gid, "waypoints": [self._next(chart, policy.start_state(chart))]})
        return plans

    def on_surfacing(self, state):
        gid = state["glider_id"]
        chart = self._charts[gid]
        if gid in self._homing:
            return None
        if policy.must_home(chart, state):
            self._homing.add(gid)
            return {"type": "replace", "waypoints": []}
        return {"type": "replace", "waypoints": [self._next(chart, state)]}


def parse_seeds(text: str) -> list[int]:
    if ".." in text:
        a, b = text.split("..")
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--families", default="csf-seeded,dse-seeded")
    p.add_argument("--seeds", default="1..30", help="ocean seeds: 1..30 or 1,2,3 (held out: below 1001)")
    p.add_argument("--resamples", type=int, default=10_000)
    p.add_argument("--bootstrap-seed", type=int, default=1)
    p.add_argument("--check", type=int, default=4, help="learned runs checked against the CLI's fingerprint (0: none)")
    p.add_argument("--cli", default=str(ROOT / "target/debug/glider-range"))
    p.add_argument("--out", help="write one row per mission to this CSV file")
    return p.parse_args(argv)


def mean_ci(x: np.ndarray, idx: np.ndarray) -> tuple[float, float, float]:
    """The mean and its 95 % percentile-bootstrap interval (``idx``: resampled indices)."""
    boot = x[idx].mean(axis=1)
    lo, hi = np.percentile(boot, [2.5, 97.5])
    return float(x.mean()), float(lo), float(hi)


def win_rate(d: np.ndarray) -> float:
    return float(((d > 0).sum() + 0.5 * (d == 0).sum()) / len(d))


def cli_fingerprint(cli: str, episode: gr.Episode, seed: int) -> str:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "episode.json"
        path.write_text(episode.to_json(), encoding="utf-8")
        out = Path(tmp) / "out"
        subprocess.run(
            [cli, "run", "--episode", str(path), "--planner-cmd", "python3 python/glider_range/policy.py",
             "--seed", str(seed), "--dive", "fixed", "--out", str(out)],
            cwd=ROOT, check=True, capture_output=True, text=True,
        )
        return json.loads((out / "result.json").read_text(encoding="utf-8"))["fingerprint"]


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    families, seeds = args.families.split(","), parse_seeds(args.seeds)
    if any(s >= 1001 for s in seeds):
        raise SystemExit("evaluate on held-out oceans: seeds below 1001 (the training split starts there)")
    planners: dict[str, object] = {"learned": policy, "hand-set": Weighted(HAND_SET, "cem-headings-hand-set")}
    planners.update({p: p for p in BUILT_IN})
    names = list(planners)
    print(f"learned weights {policy.WEIGHTS}; hand-set {HAND_SET}", file=sys.stderr)
    if Path(policy.__file__).resolve() != ROOT / "python/glider_range/policy.py":
        print(f"warning: glider_range.policy is {policy.__file__}, not this checkout's python/glider_range/policy.py "
              "(run with PYTHONPATH=python)", file=sys.stderr)

    t0 = time.perf_counter()
    rows = []
    for f in families:
        for s in seeds:
            ep, ps = gr.Episode.family(f, s), int(gr._native.planner_seed(s))
            for name, planner in planners.items():
                r = gr.run(ep, planner=planner, seed=ps, dive="fixed")
                m = r.metrics
                rows.append({"family": f, "seed": s, "planner_seed": ps, "planner": name,
                             "skill": float(m["skill"]), "recovered": bool(m["recovered"]), "fingerprint": r.fingerprint})
        print(f"{f}: {len(seeds)} oceans × {len(names)} planners [{time.perf_counter() - t0:.0f} s]", file=sys.stderr)

    # The control differs by its weights alone: with the trained ones it flies the policy's track.
    ep0, ps0 = gr.Episode.family(families[0], seeds[0]), int(gr._native.planner_seed(seeds[0]))
    same = gr.run(ep0, planner=Weighted(policy.WEIGHTS, "check"), seed=ps0, dive="fixed")
    ref = gr.run(ep0, planner=policy, seed=ps0, dive="fixed")
    faithful = same.files()["track.csv"] == ref.files()["track.csv"] and (
        json.dumps(same.metrics, sort_keys=True) == json.dumps(ref.metrics, sort_keys=True))
    print(f"check: Weighted(trained weights) flies the policy's own track on {families[0]} {seeds[0]}: "
          f"{'yes' if faithful else 'NO'}", file=sys.stderr)

    checks = []
    if args.check and (shutil.which(args.cli) or Path(args.cli).is_file()):
        learned = [r for r in rows if r["planner"] == "learned"]
        # Alternate the families: ocean 1 of each, then 2, ...
        learned.sort(key=lambda r: (seeds.index(r["seed"]), families.index(r["family"])))
        for r in learned[: args.check]:
            fp = cli_fingerprint(args.cli, gr.Episode.family(r["family"], r["seed"]), r["planner_seed"])
            checks.append((r, fp))
            print(f"check: {r['family']} {r['seed']} learned {r['fingerprint'][:23]}… CLI --planner-cmd "
                  f"{fp[:23]}… {'equal' if fp == r['fingerprint'] else 'DIFFERENT'}", file=sys.stderr)
    elif args.check:
        print(f"check: no CLI at {args.cli}; fingerprints not compared", file=sys.stderr)

    rng = np.random.default_rng(args.bootstrap_seed)
    groups = [(f, [f]) for f in families] + ([("both", families)] if len(families) > 1 else [])
    print(f"\nHeld-out oceans: seeds {args.seeds} of each family, fixed dive; mean S_rec [95 % bootstrap interval, "
          f"{args.resamples:,} resamples], recovered, and learned − planner paired over the oceans.\n")
    print("| family | planner | mean skill [95 % CI] | recovered | learned − planner [95 % paired CI] | learned wins |")
    print("|---|---|---|---|---|---|")
    for label, fams in groups:
        def values(name: str) -> np.ndarray:
            by = {(r["family"], r["seed"]): r for r in rows if r["planner"] == name and r["family"] in fams}
            return np.array([by[(f, s)]["skill"] for f in fams for s in seeds])

        n = len(fams) * len(seeds)
        idx = rng.integers(0, n, size=(args.resamples, n))
        learned = values("learned")
        for name in names:
            x = values(name)
            m, lo, hi = mean_ci(x, idx)
            rec = sum(r["recovered"] for r in rows if r["planner"] == name and r["family"] in fams)
            if name == "learned":
                diff, wins = "–", "–"
            else:
                d = learned - x
                dm, dlo, dhi = mean_ci(d, idx)
                diff, wins = f"{dm:+.4f} [{dlo:+.4f}, {dhi:+.4f}]", f"{win_rate(d):.2f}"
            print(f"| {label} | {name} | {m:.4f} [{lo:.4f}, {hi:.4f}] | {rec}/{n} | {diff} | {wins} |")
    if checks:
        ok = sum(fp == r["fingerprint"] for r, fp in checks)
        print(f"\nFingerprints: {ok} of {len(checks)} learned runs equal the CLI's `--planner-cmd \"python3 "
              f"python/glider_range/policy.py\"`; the control flies the policy's track with the trained weights: "
              f"{'yes' if faithful else 'no'}. {len(rows)} missions in {time.perf_counter() - t0:.0f} s.")
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        with out.open("w", newline="", encoding="utf-8") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {out}", file=sys.stderr)
    bad = (checks and any(fp != r["fingerprint"] for r, fp in checks)) or not faithful
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
