#!/usr/bin/env python3
"""Trains the weights of the learned planner (python/glider_range/policy.py) by the
cross-entropy method, and writes them into its ``WEIGHTS = [...]`` line.

The policy scores each of eight headings by ``WEIGHTS · features`` (six per-heading
features, policy.py's module doc) and flies the best. Training searches those six numbers:

- **Episodes**: ``GliderRange-v0`` (glider_range.env) with ``split="train"`` (ocean seeds from
  1001 up, never the benchmark's 1..1000) and discrete actions, each decision being
  ``policy.best(obs, w)``; the environment homes the glider when ``policy.must_home`` says so,
  as the planner does, so an episode is the planner's mission with weights ``w``.
- **Score** of a candidate ``w``: the mean episode return over a fixed pool of training
  oceans, ``--oceans`` seeds from 1001 of each of ``--families`` (default 8 each of
  ``csf-seeded`` and ``dse-seeded``). An episode's return is its reconstruction skill S_rec,
  minus 1 if the glider was not recovered. Every candidate flies the same pool, so candidates
  are compared on the same oceans (and the planner seeds derived from them).
- **Cross-entropy method**: a diagonal Gaussian over the weights, started at the hand-set
  weights ``[1, -1, 2, 0, 1, 0.5]`` with standard deviation ``--sigma``; each iteration draws
  ``--population`` candidates (the current mean always among them), scores them, and moves the
  mean and deviation to the best ``--elite`` (smoothed by ``--smoothing``, the deviation
  floored at ``--min-sigma``). The policy takes the argmax of the scores, so only the weights'
  direction matters: every candidate is scaled to the hand-set weights' length before it flies,
  which keeps the search from drifting in scale.
- **Result**: the mean of the last iteration's distribution, scaled the same way, rounded to 4
  decimals; its score and the best candidate seen are printed. Seeded (``--seed``, NumPy's
  ``default_rng``), and the episodes are deterministic, so a rerun gives the same weights.
- **Validation**: the result and the hand-set weights are then scored on ``--validation``
  other training oceans per family (seeds from 2001, outside any pool), which chooses nothing:
  it says whether the pool's gain carries over to oceans the search did not see. The test
  split stays for scripts/eval-policy.py.

Run from the repository root with the package importable (the native module built)::

    PYTHONPATH=python target/py-venv/bin/python scripts/train-policy.py
    PYTHONPATH=python target/py-venv/bin/python scripts/train-policy.py --iterations 2 --dry-run

``--dry-run`` prints the weights without writing policy.py. The evaluation on held-out oceans
is scripts/eval-policy.py; docs/python.md, "A learned planner", gives the run and its results.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
POLICY = ROOT / "python" / "glider_range" / "policy.py"
HAND_SET = [1.0, -1.0, 2.0, 0.0, 1.0, 0.5]
#: Where the validation oceans start: training-split seeds well past any pool.
VALIDATION_FIRST_SEED = 2001


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--families", default="csf-seeded,dse-seeded", help="comma-separated families of the pool")
    p.add_argument("--oceans", type=int, default=8, help="training oceans per family (seeds 1001, 1002, ...)")
    p.add_argument("--iterations", type=int, default=20)
    p.add_argument("--population", type=int, default=20, help="candidates per iteration (the mean among them)")
    p.add_argument("--elite", type=int, default=5, help="best candidates the distribution moves to")
    p.add_argument("--sigma", type=float, default=1.0, help="initial standard deviation of every weight")
    p.add_argument("--min-sigma", type=float, default=0.05)
    p.add_argument("--smoothing", type=float, default=0.7, help="weight of the elite's statistics in each update")
    p.add_argument("--seed", type=int, default=1, help="seeds the candidates' draws (numpy default_rng)")
    p.add_argument("--validation", type=int, default=20,
                   help="training-split oceans per family outside the pool (seeds from 2001) the result is checked on (0: none)")
    p.add_argument("--dry-run", action="store_true", help="print the weights, leave policy.py as it is")
    return p.parse_args(argv)


def scaled(w: np.ndarray) -> np.ndarray:
    """``w`` at the hand-set weights' length (the policy's argmax ignores scale)."""
    n = float(np.linalg.norm(w))
    return w * (np.linalg.norm(HAND_SET) / n) if n > 0 else np.asarray(HAND_SET, float)


class Pool:
    """The fixed training oceans, flown in the environment with a weight vector's actions."""

    def __init__(self, families: list[str], per_family: int, first: int | None = None) -> None:
        from glider_range import env as gr_env, policy

        self.policy = policy
        first = gr_env.TRAIN_FIRST_SEED if first is None else first
        self.oceans = [(f, first + i) for f in families for i in range(per_family)]
        # The environment keeps every built ocean and its view (cache ≥ the pool).
        self.env = gr_env.GliderRangeEnv(families=families, split="train", action="discrete", cache=len(self.oceans) + 1)
        self.episodes = self.steps = 0

    def episode(self, family: str, seed: int, w: list[float]) -> tuple[float, bool]:
        obs, _ = self.env.reset(options={"family": family, "ocean_seed": seed})
        total, done, info = 0.0, False, {}
        while not done:
            obs, reward, done, _, info = self.env.step(self.policy.best(obs.tolist(), w))
            total += reward
            self.steps += 1
        self.episodes += 1
        return total, bool(info["recovered"])

    def score(self, w: np.ndarray) -> tuple[float, int]:
        """Mean return over the pool, and how many of its missions were recovered."""
        ws = [float(x) for x in w]
        runs = [self.episode(f, s, ws) for f, s in self.oceans]
        return float(np.mean([r for r, _ in runs])), sum(ok for _, ok in runs)


def fmt(w: np.ndarray) -> str:
    return "[" + ", ".join(f"{x:.4f}" for x in w) + "]"


def write_weights(weights: list[float], command: str) -> None:
    text = POLICY.read_text(encoding="utf-8")
    pattern = re.compile(r"^#:[^\n]*\nWEIGHTS = \[[^\]\n]*\]$", re.M)
    if len(pattern.findall(text)) != 1:
        raise SystemExit(f"{POLICY}: no single '#: ...' comment line followed by 'WEIGHTS = [...]'")
    line = "WEIGHTS = [" + ", ".join(repr(w) for w in weights) + "]"
    comment = f"#: Trained weights of the six per-heading features, written by `{command}`."
    POLICY.write_text(pattern.sub(lambda _: comment + "\n" + line, text), encoding="utf-8")


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    if not 1 <= args.elite <= args.population - 1:
        raise SystemExit("--elite must be at least 1 and below --population")
    t0 = time.perf_counter()
    pool = Pool(args.families.split(","), args.oceans)
    rng = np.random.default_rng(args.seed)
    mean = scaled(np.asarray(HAND_SET, float))
    sigma = np.full(len(HAND_SET), args.sigma)
    base, base_ok = pool.score(mean)
    print(f"pool: {len(pool.oceans)} training oceans ({args.oceans} each of {args.families}, seeds from 1001); "
          f"hand-set weights {fmt(mean)} score {base:.4f} ({base_ok}/{len(pool.oceans)} recovered) "
          f"[{time.perf_counter() - t0:.1f} s, the oceans built]", flush=True)
    best_w, best_s = mean.copy(), base
    for it in range(1, args.iterations + 1):
        draws = mean + sigma * rng.standard_normal((args.population - 1, len(HAND_SET)))
        cands = np.vstack([mean, draws])
        cands = np.array([scaled(c) for c in cands])
        results = [pool.score(c) for c in cands]
        s = np.array([r for r, _ in results])
        order = np.argsort(-s, kind="stable")
        elite = cands[order[: args.elite]]
        if s[order[0]] > best_s:
            best_w, best_s = cands[order[0]].copy(), float(s[order[0]])
        a = args.smoothing
        mean = scaled(a * elite.mean(axis=0) + (1 - a) * mean)
        sigma = np.maximum(a * elite.std(axis=0) + (1 - a) * sigma, args.min_sigma)
        print(f"iteration {it:2d}: mean score {s[0]:.4f} ({results[0][1]}/{len(pool.oceans)} recovered), "
              f"best {s[order[0]]:.4f}, elite mean {s[order[: args.elite]].mean():.4f}; "
              f"next mean {fmt(mean)} sigma {np.round(sigma, 3).tolist()} [{time.perf_counter() - t0:.0f} s]", flush=True)
    final = [round(float(x), 4) for x in mean]
    score, ok = pool.score(np.asarray(final))
    wall = time.perf_counter() - t0
    print(f"final weights {final}: score {score:.4f} ({ok}/{len(pool.oceans)} recovered) against the hand-set "
          f"{base:.4f}; best candidate seen {fmt(best_w)} {best_s:.4f}")
    print(f"{pool.episodes} episodes, {pool.steps} steps in {wall:.0f} s ({pool.steps / wall:.0f} steps/s)")
    if args.validation:
        # Not used to choose anything: whether the pool's gain holds on other training oceans.
        val = Pool(args.families.split(","), args.validation, first=VALIDATION_FIRST_SEED)
        (vh, vh_ok), (vf, vf_ok) = val.score(np.asarray(HAND_SET)), val.score(np.asarray(final))
        print(f"validation, {len(val.oceans)} other training oceans (seeds from {VALIDATION_FIRST_SEED}): final {vf:.4f} "
              f"({vf_ok} recovered), hand-set {vh:.4f} ({vh_ok} recovered), difference {vf - vh:+.4f}")
    command = "scripts/train-policy.py " + " ".join(sys.argv[1:] if argv is None else argv)
    command = command.strip()
    if args.dry_run:
        print(f"--dry-run: {POLICY.relative_to(ROOT)} left as it is")
    else:
        write_weights(final, command)
        print(f"wrote WEIGHTS = {final} into {POLICY.relative_to(ROOT)}")
    print(f"command: PYTHONPATH=python target/py-venv/bin/python {command}")


if __name__ == "__main__":
    main()
