"""The Python front against the CLI: the same inputs give the same fingerprints (built-in
planner, experiment spec with a planner, experiment spec with a plan), the planner view is
the CLI's file byte for byte, seeded oceans are repeatable, the GIL is released (two
threads fly at once and agree), and bad input raises one of the documented classes with
the core's message."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import glider_range as gr

ROOT = Path(__file__).resolve().parents[2]
CLI = os.environ.get("GLIDER_RANGE_CLI") or str(next(p for p in (ROOT / "target/debug/glider-range", ROOT / "target/release/glider-range") if p.exists()))


def cli(*args: str) -> str:
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout


def cli_fingerprint(tmp: Path, *args: str) -> str:
    out = tmp / "cli"
    cli("run", *args, "--out", str(out))
    return json.loads((out / "result.json").read_text())["fingerprint"]


@pytest.mark.parametrize("episode,planner,dive", [("csf", "direct", None), ("dse", "science-astar", "deep"), ("csf", "adaptive-science", "fixed")])
def test_a_built_in_planner_has_the_cli_fingerprint(tmp_path: Path, episode: str, planner: str, dive: str | None) -> None:
    r = gr.run(episode, planner=planner, seed=2, dive=dive)
    args = ["--episode", episode, "--planner", planner, "--seed", "2"] + (["--dive", dive] if dive else [])
    assert r.fingerprint == cli_fingerprint(tmp_path, *args)
    assert r.metrics["completed"] and r.metrics["skill"] is not None


def test_write_puts_the_clis_files_in_the_folder_trajectory_nc_included(tmp_path: Path) -> None:
    r = gr.run("dse", planner="transect", seed=2)
    cli("run", "--episode", "dse", "--planner", "transect", "--seed", "2", "--out", str(tmp_path / "cli"))
    written = r.write(tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert "trajectory.nc" in names and sorted(p.name for p in written.iterdir()) == names
    for name in names:
        assert (written / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert r.trajectory_netcdf()[:4] == b"CDF\x01"


def _fly_transect(ep: gr.Episode) -> gr.Result:
    return gr.run(ep, planner="transect", seed=2)


def test_episodes_and_results_pickle_and_cross_a_process_pool() -> None:
    ep = gr.episode("dse")
    again = pickle.loads(pickle.dumps(ep))
    assert again.digest == ep.digest and again.to_json() == ep.to_json()
    r = gr.run(ep, planner="transect", seed=2)
    back = pickle.loads(pickle.dumps(r))
    assert back.fingerprint == r.fingerprint and back.files() == r.files() and back.episode.digest == ep.digest
    with ProcessPoolExecutor(1) as pool:
        assert pool.submit(_fly_transect, ep).result().fingerprint == r.fingerprint
    files = r.files()
    files["track.csv"] = files["track.csv"][:-10]
    with pytest.raises(gr.InputError, match="track.csv"):
        gr._glider_range.RunResult.from_files(files)


def test_specs_have_the_cli_fingerprint_with_a_planner_and_with_a_plan(tmp_path: Path) -> None:
    spec = json.loads(cli("spec", "--base", "dse", "--dive", "shallow"))
    spec["route"] = {"source": "planner", "planner": "bathy-astar", "seed": 3}
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(spec))
    r = gr.run_spec(spec)
    assert r.fingerprint == cli_fingerprint(tmp_path, "--spec", str(path)) == gr.run_spec(path).fingerprint
    # The planner's plan, given back as a plan (the route stage of a hand-drawn route).
    plan = json.loads(r.files()["plan.json"])
    spec["route"] = {"source": "plan", "plan": plan}
    path.write_text(json.dumps(spec))
    assert gr.run_spec(json.dumps(spec)).fingerprint == cli_fingerprint(tmp_path / "plan", "--spec", str(path))


def test_the_planner_view_is_the_clis_file(tmp_path: Path) -> None:
    cli("planner-view", "--episode", "csf", "--out", str(tmp_path))
    assert gr.episode("csf").planner_view() == (tmp_path / "planner-view.json").read_text()
    assert "reference" not in json.loads(gr.episode("csf").planner_view())


def test_artifacts_tables_and_files() -> None:
    r = gr.run("csf", dive="fixed")
    track = r.trajectory()
    assert isinstance(track, np.ndarray) and {"t_s", "lon_deg", "lat_deg", "depth_m"} <= set(track.dtype.names)
    assert len(track) > 100 and np.all(np.diff(track["t_s"]) > 0)
    obs = r.observations()
    assert len(obs) == r.metrics["total_observations"]
    assert r.files()["result.json"].startswith(b"{")


def test_seeded_oceans_are_repeatable_and_differ_by_seed() -> None:
    a, again, b = (gr.Episode.family("csf-forecast", s) for s in (4, 4, 5))
    assert a.digest == again.digest != b.digest
    assert "csf-plume" in gr.families() and gr.run(a, planner="direct").fingerprint == gr.run(again, planner="direct").fingerprint


def test_runs_release_the_gil_and_agree_across_threads() -> None:
    ep = gr.episode("dse")
    with ThreadPoolExecutor(2) as pool:
        prints = list(pool.map(lambda s: gr.run(ep, planner="transect", seed=s).fingerprint, [1, 2, 1, 2]))
    assert prints[0] == prints[2] != prints[1] == prints[3]


def test_bad_input_raises_the_documented_classes_with_the_cores_message() -> None:
    with pytest.raises(gr.InputError, match="not a built-in episode"):
        gr.run("atlantis")
    with pytest.raises(gr.InputError, match="`teleport` is neither a built-in planner"):
        gr.run("csf", planner="teleport")
    with pytest.raises(gr.InputError, match="sideways"):
        gr.run("csf", dive="sideways")
    with pytest.raises(gr.InputError, match="experiment spec is not valid"):
        gr.run_spec("{}")
    spec = json.loads(cli("spec", "--base", "csf"))
    spec["mission"]["clock"]["horizon_s"] = 3600.0
    with pytest.raises(gr.PlanError, match="lower bound"):
        gr.run_spec(spec)
    assert issubclass(gr.PlanError, gr.GliderRangeError) and issubclass(gr.GliderRangeError, Exception)


def test_a_misspelt_member_of_an_episode_file_is_refused_by_its_path(tmp_path: Path) -> None:
    pack = json.loads((Path(__file__).parents[2] / "episodes" / "csf" / "episode.json").read_text())
    pack["mission"]["observation"]["noise_sd"] = 0.05
    (tmp_path / "episode.json").write_text(json.dumps(pack))
    with pytest.raises(gr.InputError, match=r"`mission\.observation\.noise_sd` is not a field of an episode pack"):
        gr.episode(tmp_path)
