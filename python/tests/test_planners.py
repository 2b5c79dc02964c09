"""Python planners and plans through `glider_range.run`, against the CLI: a planner file
(loaded as a module, and as an object) gives the fingerprint `glider-range run
--planner-cmd "python3 FILE"` gives, open and closed loop; a plan file and a plan dict give
`run --plan`'s; a spec flown by a Python planner gives `run --spec --planner-cmd`'s; the
planner sees a PlannerView; a planner that raises, answers badly or is not a planner gets
the documented errors and events; a KeyboardInterrupt stops the run."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

import glider_range as gr
from glider_range import policy
from glider_range.sweep import planner_seed

ROOT = Path(__file__).resolve().parents[2]
CLI = os.environ.get("GLIDER_RANGE_CLI") or str(next(p for p in (ROOT / "target/debug/glider-range", ROOT / "target/release/glider-range") if p.exists()))
GREEDY = ROOT / "examples/planners/greedy_uncertainty.py"
POLICY = ROOT / "python/glider_range/policy.py"


def cli_fingerprint(out: Path, *args: str) -> str:
    subprocess.run([CLI, "run", *args, "--out", str(out)], check=True, capture_output=True, text=True)
    return json.loads((out / "result.json").read_text())["fingerprint"]


def events(r: gr.Result, kind: str) -> list[dict]:
    result = json.loads(r.files()["result.json"])
    return [e for run in result["runs"] for e in run["events"] if e["event"] == kind]


@pytest.mark.parametrize("path", [GREEDY, POLICY], ids=["greedy_uncertainty", "policy"])
def test_a_closed_loop_planner_file_has_the_cli_fingerprint(tmp_path: Path, path: Path) -> None:
    r = gr.run("csf", planner=str(path), seed=3)
    assert events(r, "replanned"), "it re-planned at surfacings"
    assert r.fingerprint == cli_fingerprint(tmp_path, "--episode", "csf", "--seed", "3", "--planner-cmd", f"python3 {path}")


def test_the_policy_module_and_a_seeded_ocean_have_the_cli_fingerprint(tmp_path: Path) -> None:
    ocean = gr.Episode.family("dse-seeded", 4)
    (tmp_path / "ocean").mkdir()
    (tmp_path / "ocean/episode.json").write_text(ocean.to_json())
    seed = gr._native.planner_seed(4)
    r = gr.run(ocean, planner=policy, seed=seed)
    assert r.fingerprint == cli_fingerprint(
        tmp_path / "out", "--episode", str(tmp_path / "ocean/episode.json"), "--seed", str(seed), "--planner-cmd", f"python3 {POLICY}"
    )


class StraightHome:
    """An open-loop object planner: the recovery point, from the PlannerView's arrays."""

    NAME, VERSION = "straight-home", "2"

    def __init__(self) -> None:
        self.views: list[gr.PlannerView] = []

    def plan(self, view: gr.PlannerView) -> list[dict]:
        self.views.append(view)
        g = view["mission"]["fleet"][0]
        return [{"glider_id": g["id"], "waypoints": [g["recovery"]]}]


def test_an_open_loop_object_sees_a_planner_view_and_flies_its_plan() -> None:
    planner = StraightHome()
    r = gr.run("csf", planner=planner, dive="fixed")
    (view,) = planner.views
    assert isinstance(view, gr.PlannerView) and "reference" not in view
    plan = json.loads(r.files()["plan.json"])
    assert plan["plans"][0]["provenance"]["planner"] == "straight-home"
    assert plan["plans"][0]["provenance"]["version"] == "2"
    # Its code is the SHA-256 of this test file, the file that defines the class.
    import hashlib

    assert plan["plans"][0]["provenance"]["params"]["code"] == ["sha256:" + hashlib.sha256(Path(__file__).read_bytes()).hexdigest()]
    assert not events(r, "replanned") and r.metrics["recovered"]


def test_a_plan_file_and_a_plan_dict_have_the_cli_fingerprint(tmp_path: Path) -> None:
    first = gr.run("dse", planner="bathy-astar", seed=2)
    path = tmp_path / "plan.json"
    path.write_bytes(first.files()["plan.json"])
    expected = cli_fingerprint(tmp_path / "cli", "--episode", "dse", "--plan", str(path))
    assert gr.run("dse", planner=path).fingerprint == expected
    assert gr.run("dse", planner=json.loads(path.read_text())).fingerprint == expected


def test_a_spec_flown_by_a_python_planner_has_the_cli_fingerprint(tmp_path: Path) -> None:
    spec = json.loads(subprocess.run([CLI, "spec", "--base", "csf"], check=True, capture_output=True, text=True).stdout)
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(spec))
    r = gr.run_spec(spec, planner=GREEDY, seed=2)
    assert r.fingerprint == cli_fingerprint(tmp_path / "cli", "--spec", str(path), "--seed", "2", "--planner-cmd", f"python3 {GREEDY}")


class Raises:
    name, version = "raises", "1"

    def plan(self, view, request):
        g = view["mission"]["fleet"][0]
        return [{"glider_id": g["id"], "waypoints": [g["recovery"]]}]

    def on_surfacing(self, state):
        raise ValueError("no idea where to go")


class BadAnswer(Raises):
    def on_surfacing(self, state):
        return {"type": "replace", "waypoints": [{"lon_deg": 400.0, "lat_deg": 29.5}]}


def test_a_surfacing_that_raises_or_answers_badly_is_an_event_not_a_crash() -> None:
    with pytest.warns(RuntimeWarning, match="on_surfacing failed 1 time"):
        r = gr.run("csf", planner=Raises())
    (failed,) = events(r, "replan_failed")
    assert "the planner raised ValueError: no idea where to go" in failed["reason"]
    assert r.replan_failures() == [{"glider_id": "g1", **failed}]
    assert r.metrics["recovered"], "the glider kept its waypoints and flew home"
    with pytest.warns(RuntimeWarning, match="kept its waypoints"):
        bad = events(gr.run("csf", planner=BadAnswer()), "replan_failed")
    assert len(bad) > 1 and "`waypoints[0].lon_deg` is 400, not a longitude" in bad[0]["reason"]


def test_bad_planners_raise_the_documented_errors() -> None:
    with pytest.raises(TypeError, match="has no plan"):
        gr.run("csf", planner=object())
    with pytest.raises(gr.InputError, match="neither a built-in planner"):
        gr.run("csf", planner="no-such-planner")

    class Empty(Raises):
        def plan(self, view, request):
            return [{"glider_id": "g9", "waypoints": []}]

    with pytest.raises(gr.PlanError, match=r"`plans\[0\].glider_id` is `g9`, expected `g1`"):
        gr.run("csf", planner=Empty())

    class Broken(Raises):
        def plan(self, view, request):
            raise RuntimeError("out of ideas")

    with pytest.raises(gr.PlanError, match="the planner raised in `plan`: RuntimeError: out of ideas") as e:
        gr.run("csf", planner=Broken())
    assert isinstance(e.value.__cause__, RuntimeError)


def test_a_keyboard_interrupt_stops_the_run() -> None:
    class Interrupted(Raises):
        def on_surfacing(self, state):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        gr.run("csf", planner=Interrupted())


def test_numpy_numbers_in_an_answer_are_numbers() -> None:
    """A planner that answers in NumPy's float32 (what a learned policy gives) flies the plan
    of the same numbers as Python floats; it had failed in the package's own JSON."""
    np = pytest.importorskip("numpy")
    rec = {"lon_deg": -87.63, "lat_deg": 29.35}
    x, y = np.float32(-87.4), np.float32(29.7)

    class Float32:
        name, version = "numbers", "1"  # the same planner by name, so the same provenance

        def plan(self, view):
            return [{"glider_id": "g1", "waypoints": [{"lon_deg": x, "lat_deg": y}, rec]}]

    class Floats(Float32):
        def plan(self, view):
            return [{"glider_id": "g1", "waypoints": [{"lon_deg": float(x), "lat_deg": float(y)}, rec]}]

    assert gr.run("csf", planner=Float32()).fingerprint == gr.run("csf", planner=Floats()).fingerprint


def test_a_planner_file_imports_a_module_beside_it(tmp_path: Path) -> None:
    """As `python3 planner.py` would: the file's folder is on the path while it loads."""
    (tmp_path / "helper.py").write_text("RECOVERY = {'lon_deg': -87.63, 'lat_deg': 29.35}\n")
    planner = tmp_path / "split.py"
    planner.write_text("import helper\n\ndef plan(view):\n    return [{'glider_id': 'g1', 'waypoints': [helper.RECOVERY]}]\n")
    assert gr.run("csf", planner=str(planner)).metrics["recovered"]
    broken = tmp_path / "broken.py"
    broken.write_text("import no_such_module_here\n")
    with pytest.raises(gr.InputError, match="cannot be loaded"):
        gr.run("csf", planner=str(broken))


def test_a_familys_forecast_error_outside_0_to_10_is_refused() -> None:
    for e in (-1.0, float("nan"), 1e6):
        with pytest.raises(gr.InputError, match="must be between 0 and 10"):
            gr.Episode.family("csf-forecast", 1, e)


def test_a_seed_that_is_not_a_whole_number_from_0_is_an_input_error() -> None:
    for call in (
        lambda: gr.run("csf", seed=-1),
        lambda: gr.run("csf", seed=1.5),
        lambda: gr.Episode.family("dse-seeded", -1),
        lambda: planner_seed(-1),
    ):
        with pytest.raises(gr.InputError, match=r"seed (-1|1\.5) must be a whole number from 0"):
            call()


def test_a_missing_file_or_a_built_in_planner_given_to_a_spec_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(gr.InputError, match="reading the spec .*nope.json"):
        gr.run_spec(str(tmp_path / "nope.json"))
    with pytest.raises(gr.InputError, match="reading the planner view"):
        gr.PlannerView.from_file(tmp_path / "nope")
    with pytest.raises(gr.InputError, match="`science-astar` is a built-in planner: a spec names its own"):
        gr.run_spec(json.loads(subprocess.run([CLI, "spec"], check=True, capture_output=True, text=True).stdout), planner="science-astar")
