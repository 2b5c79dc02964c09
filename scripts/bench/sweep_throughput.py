"""Throughput of `glider_range.sweep` (BENCHMARKS.md, "Sweeps"): the same missions flown by
direct in-process calls of the native run (the floor), and swept serially, on a process pool
and on a local Ray instance at 1 and 2 workers, each into a fresh directory; prints missions
per second at the larger size, and from the two sizes' best times a fixed cost (the intercept:
starting workers, parsing episodes, Parquet) and the per-mission overhead (the slope in
worker-seconds per mission, less the direct calls' slope); and the CPU seconds per mission of
the driver, its workers and (for Ray) every Ray process, which load on the machine disturbs
less than the wall time.

    PYTHONPATH=python target/py-venv/bin/python scripts/bench/sweep_throughput.py [SMALL LARGE] [ROUNDS]

(SMALL and LARGE are seed counts: 8 missions per seed.)
"""

from __future__ import annotations

import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import glider_range as gr
from glider_range import _glider_range as native
from glider_range.sweep import missions, sweep

EPISODES = ["csf", "dse"]
PLANNERS = ["direct", "transect", "science-astar", "adaptive-science"]
CONFIGS = [("direct calls", 1), ("serial", 1), ("process", 1), ("process", 2), ("ray", 1), ("ray", 2)]


def ray_cpu() -> dict[int, float]:
    """CPU seconds so far of every Ray process (workers, raylet, GCS, agents) by pid."""
    out = {}
    for d in Path("/proc").iterdir():
        try:
            if d.name.isdigit() and b"ray" in (d / "cmdline").read_bytes():
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
                out[int(d.name)] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        except (OSError, ValueError, IndexError):
            continue
    return out


def cpu(ray_before: dict[int, float] | None) -> float:
    """CPU seconds of this process and its reaped children, and of Ray's processes since ``ray_before``."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    total = own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime
    if ray_before is not None:
        total += sum(t - ray_before.get(pid, 0.0) for pid, t in ray_cpu().items())
    return total


def once(label: str, workers: int, seeds: str, times: dict[tuple[str, int, int], list[float]]) -> None:
    """One timed run of a configuration (wall and CPU seconds); a Ray instance is started
    (and timed) around it."""
    import ray

    tasks, _ = missions(EPISODES, PLANNERS, seeds, ["fixed"])
    key = (label, workers, len(tasks))
    if label == "direct calls":
        episodes = {e: gr.Episode.builtin(e) for e in EPISODES}
        cpu0, start = cpu(None), time.perf_counter()
        for t in tasks:
            native.run(episodes[t["source"]], t["planner"], t["planner_seed"], t["dive"], True)
        wall, used = time.perf_counter() - start, cpu(None) - cpu0
    else:
        before = None
        if label == "ray":
            begin = time.perf_counter()
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
            times.setdefault(("ray init", workers, len(tasks)), []).append(time.perf_counter() - begin)
            before = ray_cpu()
        with tempfile.TemporaryDirectory() as d:
            cpu0, start = cpu(before), time.perf_counter()
            sweep(EPISODES, PLANNERS, seeds, ["fixed"], out=Path(d), backend=label, workers=workers)
            wall, used = time.perf_counter() - start, cpu(before) - cpu0
        if label == "ray":
            ray.shutdown()
    times.setdefault(key, []).append(wall)
    times.setdefault(("cpu",) + key[1:] + (label,), []).append(used)  # type: ignore[operator]


def main() -> None:
    small, large = (int(a) for a in (sys.argv[1:3] if len(sys.argv) > 2 else (12, 36)))
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    times: dict[tuple[str, int, int], list[float]] = {}
    once("serial", 1, "1..1", {})  # warm: imports (pyarrow) and the built-in episodes' first parse
    for _ in range(rounds):  # every configuration once per round, so load drifts hit all alike
        for seeds in (f"1..{small}", f"1..{large}"):
            for label, workers in CONFIGS:
                once(label, workers, seeds, times)
    n1, n2 = (len(missions(EPISODES, PLANNERS, f"1..{k}", ["fixed"])[0]) for k in (small, large))
    best = {k: min(v) for k, v in times.items()}
    floor = (best[("direct calls", 1, n2)] - best[("direct calls", 1, n1)]) / (n2 - n1)
    print(f"{n1} and {n2} missions ({', '.join(EPISODES)} × {', '.join(PLANNERS)}, fixed dive), best of {rounds} rounds;")
    cpu_floor = min(times[("cpu", 1, n2, "direct calls")]) / n2
    print(f"direct calls: {floor * 1000:.2f} ms per mission (wall slope), {cpu_floor * 1000:.2f} ms CPU per mission")
    print("| run | wall (s), each round | missions/s | fixed cost (s) | overhead per mission (ms) | CPU per mission (ms) |")
    print("|---|---|---|---|---|---|")
    direct = ", ".join(f"{t:.2f}" for t in times[("direct calls", 1, n2)])
    print(f"| direct calls ×1, {n2} missions | {direct} | {n2 / best[('direct calls', 1, n2)]:.0f} | – | – | {cpu_floor * 1000:.1f} |")
    for label, workers in CONFIGS[1:]:
        t1, t2 = best[(label, workers, n1)], best[(label, workers, n2)]
        slope = (t2 - t1) / (n2 - n1)
        walls = ", ".join(f"{t:.2f}" for t in times[(label, workers, n2)])
        c1, c2 = (min(times[("cpu", workers, n, label)]) for n in (n1, n2))
        print(f"| {label} ×{workers}, {n2} missions | {walls} | {n2 / t2:.0f} | {t1 - slope * n1:.2f} | "
              f"{(slope * workers - floor) * 1000:.1f} | {c2 / n2 * 1000:.1f} (slope {(c2 - c1) / (n2 - n1) * 1000:.1f}) |")
    for workers in (1, 2):
        print(f"ray.init(num_cpus={workers}): {', '.join(f'{t:.2f}' for t in times[('ray init', workers, n2)])} s")


if __name__ == "__main__":
    main()
