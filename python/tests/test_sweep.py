"""Sweeps against independent answers: a serial run (the process pool and Ray give the same
fingerprints), `glider-range bench` (a family's sweep is its dataset, mission for mission), and
the sweep directory after reruns, a truncated record, a failing mission, and a worker killed
mid-sweep (every mission present exactly once, fingerprints equal to the serial run's)."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any, Callable

import pytest

import glider_range as gr
from glider_range.sweep import Sweep, planner_seed, sweep

ROOT = Path(__file__).resolve().parents[2]
CLIS = [ROOT / "target/debug/glider-range", ROOT / "target/release/glider-range"]
CLI = os.environ.get("GLIDER_RANGE_CLI") or next((str(p) for p in CLIS if p.exists()), None)
SMALL = dict(episodes=["csf", "dse-seeded"], planners=["direct", "transect"], seeds="1..3", dives=["fixed"])
# Enough 10–20 ms missions that a kill lands mid-sweep on two workers.
KILL = dict(episodes=["csf", "dse"], planners=["direct", "transect", "science-astar", "adaptive-science"], seeds="1..15", dives=["fixed"])


def lines(directory: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in (directory / "results.jsonl").read_text().splitlines()]


def prints(records: Any) -> dict[str, str]:
    return {r["id"]: r["fingerprint"] for r in records}


@pytest.fixture(scope="module")
def serial_kill(tmp_path_factory: pytest.TempPathFactory) -> Sweep:
    return sweep(**KILL, out=tmp_path_factory.mktemp("serial-kill"), backend="serial")


def kill_mid_sweep(run: Callable[[Callable[[dict[str, Any]], None]], Sweep], busy: Callable[[], list[int]]) -> tuple[Sweep, int, int]:
    """Runs a sweep in a thread and SIGKILLs one busy worker once 8 missions are recorded:
    the sweep, the killed pid, and how many records there were at the kill."""
    seen: list[str] = []
    out: dict[str, Sweep] = {}
    thread = threading.Thread(target=lambda: out.setdefault("sweep", run(lambda r: seen.append(r["id"]))))
    thread.start()
    killed, at = 0, 0
    deadline = time.monotonic() + 60
    while thread.is_alive() and time.monotonic() < deadline:
        pids = busy() if not killed and len(seen) >= 8 else []
        if pids:
            os.kill(pids[0], signal.SIGKILL)
            killed, at = pids[0], len(seen)
        time.sleep(0.01)
    thread.join(timeout=60)
    assert "sweep" in out, "the sweep did not finish"
    return out["sweep"], killed, at


def processes() -> dict[int, tuple[int, str]]:
    """Every process's parent pid and command line."""
    out = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            out[int(d.name)] = (ppid, cmd)
    return out


def test_the_process_pool_gives_the_serial_records(tmp_path: Path) -> None:
    serial = sweep(**SMALL, out=tmp_path / "serial", backend="serial")
    pool = sweep(**SMALL, out=tmp_path / "pool", backend="process", workers=2)
    assert len(serial) == 12 and serial.ran == [r["id"] for r in serial.records]
    assert prints(serial) == prints(pool) and all(fp and fp.startswith("sha256:") for fp in prints(pool).values())
    assert [r["metrics"] for r in serial] == [r["metrics"] for r in pool]
    assert sorted(prints(lines(tmp_path / "pool"))) == sorted(prints(serial))
    # The built-in episode's seed seeds the planner; the family's draws the ocean.
    first = {r["id"]: r for r in serial}
    assert first["csf-transect-seed2-fixed"]["planner_seed"] == 2
    assert first["dse-seeded-transect-seed2-fixed"]["planner_seed"] == planner_seed(2) != 2
    assert first["csf-direct-seed1-fixed"]["fingerprint"] == gr.run("csf", planner="direct", seed=1, dive="fixed").fingerprint


@pytest.mark.skipif(CLI is None, reason="no glider-range binary (cargo build -p glider_cli)")
def test_a_familys_sweep_is_the_benchs_dataset(tmp_path: Path) -> None:
    bench = tmp_path / "bench"
    subprocess.run([str(CLI), "bench", "--episodes", "csf-seeded", "--seeds", "1..2", "--no-parquet", "--resamples", "10", "--out", str(bench)],
                   check=True, capture_output=True)  # fmt: skip
    s = sweep("csf-seeded", gr.planners(), seeds="1..2", dives=["fixed"], out=tmp_path / "sweep", workers=2)
    rows = list(csv.DictReader((bench / "summary.csv").open()))
    assert {f"{r['episode']}-{r['planner']}-seed{r['seed']}-{r['dive']}": r["fingerprint"] for r in rows} == prints(s)
    dataset = {(d["planner"]["id"], d["planner"]["seed"]): d for d in map(json.loads, (bench / "dataset.jsonl").read_text().splitlines())}
    for r in s:
        d = dataset[(r["planner"], r["planner_seed"])]
        assert (d["fingerprint"], d["episode"]["digest"], d["labels"]) == (r["fingerprint"], r["episode_digest"], r["metrics"])


def test_a_rerun_skips_finished_missions_and_a_truncated_record(tmp_path: Path) -> None:
    first = sweep(**SMALL, out=tmp_path)
    again = sweep(**SMALL, out=tmp_path)
    assert again.ran == [] and again.skipped == [r["id"] for r in first] and prints(again) == prints(first)
    # A driver killed mid-write leaves half a line: it is dropped and its mission flown again.
    path = tmp_path / "results.jsonl"
    data = path.read_bytes()
    last = json.loads(data.splitlines()[-1])["id"]
    path.write_bytes(data[: len(data) - 40])
    healed = sweep(**SMALL, out=tmp_path, backend="serial")
    assert healed.ran == [last] and prints(healed) == prints(first)
    assert Counter(r["id"] for r in lines(tmp_path)) == Counter(list(prints(first)))
    # Artifacts asked for later: flown again for their files, with no second record.
    withfiles = sweep(**SMALL, out=tmp_path, backend="serial", artifacts=True)
    assert sorted(withfiles.ran) == sorted(prints(first)) and len(lines(tmp_path)) == len(first)
    result = json.loads((tmp_path / "missions" / last / "result.json").read_text())
    assert result["fingerprint"] == prints(first)[last]


def test_a_failing_mission_is_an_outcome_and_parquet_holds_every_record(tmp_path: Path) -> None:
    pack = json.loads(gr.episode("csf").to_json())
    pack["id"], pack["mission"]["clock"]["horizon_s"] = "csf-short", 3600.0  # shorter than the lower bound
    (tmp_path / "short").mkdir()
    (tmp_path / "short" / "episode.json").write_text(json.dumps(pack))
    s = sweep(["csf", tmp_path / "short"], ["direct"], seeds=[1, 2], dives=["fixed"], out=tmp_path / "out", workers=2)
    digest = gr.Episode.from_json(json.dumps(pack)).digest.split(":")[1][:8]
    bad = [r for r in s if r["episode"] == f"csf-short@{digest}"]
    assert len(bad) == 2 and s.errors == bad and len(s) == 4
    assert all(r["error"]["type"] == "PlanError" and "lower bound" in r["error"]["message"] and r["fingerprint"] is None for r in bad)
    assert sweep(["csf", tmp_path / "short"], ["direct"], seeds=[1, 2], dives=["fixed"], out=tmp_path / "out").ran == []
    pq = pytest.importorskip("pyarrow.parquet")
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    assert [(t["id"], t["fingerprint"], t["status"]) for t in table] == [(r["id"], r["fingerprint"], r["status"]) for r in s]
    assert table[0]["m_skill"] == s.records[0]["metrics"]["skill"] and table[-1]["error_type"] == "PlanError"
    pytest.importorskip("pandas")
    assert list(s.to_pandas()["id"]) == [r["id"] for r in s]


def test_the_process_pool_survives_a_killed_worker(tmp_path: Path, serial_kill: Sweep) -> None:
    me = os.getpid()

    def busy() -> list[int]:
        return [pid for pid, (ppid, cmd) in processes().items() if ppid == me and "spawn_main" in cmd]

    s, killed, at = kill_mid_sweep(lambda cb: sweep(**KILL, out=tmp_path, backend="process", workers=2, on_record=cb), busy)
    assert killed and at < len(serial_kill), "no pool worker was killed mid-sweep"
    assert len({r["worker_pid"] for r in s}) > 2, "no second pool took over"
    assert s.lost == [] and Counter(r["id"] for r in lines(tmp_path)) == Counter(list(prints(serial_kill)))
    assert prints(s) == prints(serial_kill)


@pytest.fixture(scope="module")
def local_ray() -> Any:
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_ray_gives_the_serial_records_and_files(tmp_path: Path, local_ray: Any) -> None:
    serial = sweep(**SMALL, out=tmp_path / "serial", backend="serial", artifacts=True)
    on_ray = sweep(**SMALL, out=tmp_path / "ray", artifacts=True)  # auto: Ray is initialised
    assert json.loads((tmp_path / "ray" / "sweep.json").read_text())["backend"] == "ray"
    assert prints(on_ray) == prints(serial) and [r["metrics"] for r in on_ray] == [r["metrics"] for r in serial]
    assert {r["worker_pid"] for r in on_ray}.isdisjoint({os.getpid()})
    for r in serial:
        for name in ("result.json", "track.csv", "observations.csv"):
            assert (tmp_path / "ray" / "missions" / r["id"] / name).read_bytes() == (tmp_path / "serial" / "missions" / r["id"] / name).read_bytes()


def test_ray_retries_the_missions_of_a_killed_worker(tmp_path: Path, local_ray: Any, serial_kill: Sweep) -> None:
    def busy() -> list[int]:
        return [pid for pid, (_, cmd) in processes().items() if cmd.startswith("ray::_fly")]

    s, killed, at = kill_mid_sweep(lambda cb: sweep(**KILL, out=tmp_path, backend="ray", on_record=cb), busy)
    assert killed and at < len(serial_kill), "no Ray worker was killed while flying a mission"
    assert killed not in {pid for pid, (_, cmd) in processes().items() if cmd.startswith("ray::")}
    assert s.lost == [] and len(s) == len(serial_kill) == 120
    assert Counter(r["id"] for r in lines(tmp_path)) == Counter(list(prints(serial_kill)))
    assert prints(lines(tmp_path)) == prints(serial_kill) == prints(s)


def test_a_python_planner_file_sweeps_to_its_run_fingerprints(tmp_path: Path) -> None:
    from glider_range import policy

    policy_file = Path(policy.__file__)
    s = gr.sweep(["csf-seeded"], [str(policy_file), "direct"], seeds=[1, 2], dives=["fixed"], out=tmp_path / "s", backend="process", workers=2)
    assert [r["id"] for r in s.records] == [f"csf-seeded-{p}-seed{k}-fixed" for k in (1, 2) for p in ("policy", "direct")]
    for k in (1, 2):
        expected = gr.run(gr.Episode.family("csf-seeded", k), planner=policy, seed=planner_seed(k), dive="fixed")
        (record,) = [r for r in s.records if r["id"] == f"csf-seeded-policy-seed{k}-fixed"]
        assert record["status"] == "ok" and record["fingerprint"] == expected.fingerprint


def test_one_dive_may_be_a_string_and_an_unknown_one_is_refused_before_anything_flies(tmp_path: Path) -> None:
    s = sweep("csf", "direct", 1, "fixed", out=str(tmp_path / "one"), backend="serial")
    assert [r["id"] for r in s.records] == ["csf-direct-seed1-fixed"]
    with pytest.raises(gr.InputError, match="unknown dive policy `FIXED`"):
        sweep("csf", "direct", 1, ["FIXED"], out=str(tmp_path / "bad"), backend="serial")
    assert not (tmp_path / "bad").exists() or not any((tmp_path / "bad").iterdir())


def test_only_a_forecast_familys_ids_and_records_carry_the_forecast_error() -> None:
    from glider_range.sweep import missions

    tasks, _ = missions(["csf-seeded", "csf-forecast"], ["direct"], [1], [None], 2.0, True)
    by_id = {t["id"]: t["forecast_error"] for t in tasks}
    assert by_id == {"csf-seeded-direct-seed1-default": None, "csf-forecast-direct-seed1-default-fe2": 2.0}
    for bad in (20.0, float("nan")):
        with pytest.raises(gr.InputError, match="must be between 0 and 10"):
            missions(["csf-seeded"], ["direct"], [1], [None], bad, True)
