"""Throughput of GliderRange-v0 on one core: steps per second, a step being one surfacing
decision (one dive segment flown by the engine, its observations added to the evaluator's
map, the next observation built), with the oceans cached (the steps alone, and with their
resets) and with a fresh ocean at every reset (the family's ocean built and its view read);
beside it, whole missions of the same policy through `glider_range.run`.

    PYTHONPATH=python target/py-venv/bin/python scripts/bench/gym_steps.py [--seconds 10]

Prints one line per measurement (median of three runs); BENCHMARKS.md quotes them.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym

import glider_range as gr
from glider_range import policy


def run_for(seconds: float, fresh: bool) -> tuple[float, float, float]:
    """(steps/s counting steps only, steps/s counting resets too, steps per episode)."""
    env = gym.make("GliderRange-v0", action="discrete").unwrapped
    pool = [("csf-seeded", 1001 + k) for k in range(4)] + [("dse-seeded", 1001 + k) for k in range(4)]
    for f, s in pool:  # build the cached oceans before the clock starts
        env.reset(options={"family": f, "ocean_seed": s})
    steps = episodes = 0
    stepping = total = 0.0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        t0 = time.perf_counter()
        if fresh:
            obs, _ = env.reset(seed=episodes)
        else:
            f, s = pool[episodes % len(pool)]
            obs, _ = env.reset(options={"family": f, "ocean_seed": s})
        t1 = time.perf_counter()
        done = False
        while not done:
            obs, _, done, _, _ = env.step(policy.best(obs))
            steps += 1
        t2 = time.perf_counter()
        stepping += t2 - t1
        total += t2 - t0
        episodes += 1
    return steps / stepping, steps / total, steps / episodes


def missions_per_s(seconds: float) -> float:
    oceans = [gr.Episode.family("csf-seeded", 1001 + k) for k in range(4)]
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        gr.run(oceans[n % 4], planner=policy, seed=1)
        n += 1
    return n / (time.perf_counter() - start)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=10.0)
    a = p.parse_args()
    for fresh in (False, True):
        runs = [run_for(a.seconds, fresh) for _ in range(3)]
        only, total, per = (statistics.median(r[k] for r in runs) for k in range(3))
        label = "a fresh ocean at every reset" if fresh else "cached oceans"
        print(f"{label}: {only:.0f} steps/s stepping, {total:.0f} steps/s with resets, {per:.1f} steps per episode")
    m = statistics.median(missions_per_s(a.seconds) for _ in range(3))
    print(f"whole missions of the same policy through gr.run: {m:.1f} missions/s")


if __name__ == "__main__":
    main()
