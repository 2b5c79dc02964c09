"""glider-range from Python: the same Rust core, episodes, planners and fingerprints as the
``glider-range`` CLI and the page.

>>> import glider_range as gr
>>> r = gr.run("csf", planner="direct", seed=1, dive="fixed")
>>> r.fingerprint == gr.run("csf", planner="direct", seed=1, dive="fixed").fingerprint
True
>>> round(r.metrics["skill"], 4)
0.1676

Errors are :class:`GliderRangeError` or one of its subclasses, :class:`InputError` (a file,
spec, id or value that cannot be used), :class:`PlanError` (no feasible plan) and
:class:`RunError` (the engine or the artifacts), each carrying the core's message.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Any, Union

from . import _glider_range as _native
from ._glider_range import Episode, GliderRangeError, InputError, PlanError, RunError
from .tables import frame as _frame, table as _table
from .view import PlannerView
from .sweep import Sweep, sweep

__all__ = [
    "Episode",
    "GliderRangeError",
    "InputError",
    "PlanError",
    "PlannerView",
    "Result",
    "RunError",
    "Sweep",
    "dives",
    "episode",
    "episodes",
    "families",
    "planner_view",
    "planners",
    "run",
    "run_spec",
    "sweep",
]
__version__ = "0.1.0"

try:  # GliderRange-v0, when gymnasium is installed (glider_range.env)
    from . import env as _env
except ImportError:
    pass
else:
    _env.register()

PathLike = Union[str, Path]


def episodes() -> list[str]:
    """The built-in episodes' ids (``csf``, ``dse``)."""
    return list(_native.episodes())


def planners() -> list[str]:
    """The built-in planners' ids, in the registry's order."""
    return list(_native.planner_ids())


def families() -> list[str]:
    """Every seeded ocean family's id (``csf-seeded``, ``dse-forecast``, ``csf-plume``, …)."""
    return list(_native.family_ids())


def dives() -> list[str]:
    """The dive policy presets' names (``fixed``, ``shallow``, ``deep``)."""
    return list(_native.dive_ids())


def episode(which: Union[str, Path, Episode]) -> Episode:
    """A built-in episode by id, or one from an ``episode.json`` file or its directory."""
    if isinstance(which, Episode):
        return which
    if isinstance(which, str) and which in episodes():
        return Episode.builtin(which)
    path = Path(which)
    if path.is_dir():
        path = path / "episode.json"
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise InputError(f"`{which}` is not a built-in episode ({', '.join(episodes())}) and {path} cannot be read: {e}") from e
    return Episode.from_json(text)


def planner_view(episode: Union[str, Path, Episode], dive: str | None = None) -> PlannerView:
    """The sealed planner view of ``episode``'s mission (with dive preset ``dive`` if
    given): ``planner-view.json`` parsed, a dict with NumPy accessors and ``to_xarray()``."""
    ep = globals()["episode"](episode)
    return PlannerView.from_json(ep.planner_view(dive=dive))


class Result:
    """A scored mission: its fingerprint, metrics and artifact files."""

    def __init__(self, native: Any, episode: Episode) -> None:
        self._native = native
        self.episode = episode
        self._metrics: dict[str, Any] | None = None

    @property
    def fingerprint(self) -> str:
        """SHA-256 over every input and result: the CLI's and the page's for the same inputs."""
        return self._native.fingerprint

    @property
    def metrics(self) -> dict[str, Any]:
        """Operational, dive and science metrics (``skill`` is S_rec), as ``result.json`` has them."""
        if self._metrics is None:
            self._metrics = json.loads(self._native.metrics_json())
        return self._metrics

    def replan_failures(self) -> list[dict[str, Any]]:
        """Each closed-loop answer refused or not given (``result.json``'s ``replan_failed``
        events, with the glider's id): each time, the glider kept its waypoints."""
        result = json.loads(self.files()["result.json"])
        return [
            {"glider_id": run.get("glider_id"), **e}
            for run in result.get("runs", [])
            for e in run.get("events", [])
            if e.get("event") == "replan_failed"
        ]

    def files(self) -> dict[str, bytes]:
        """Every artifact file by name (``result.json``, ``track.csv``, ``observations.csv``, …)."""
        return dict(self._native.files())

    def trajectory_netcdf(self) -> bytes:
        """The executed trajectory as CF-1.8 NetCDF classic (``trajectory.nc``: every
        integration step of every glider, one ragged-array trajectory each), for xarray and
        netCDF4; a copy of ``track.csv`` outside the checksummed manifest."""
        return bytes(self._native.trajectory_netcdf())

    def write(self, directory: PathLike) -> Path:
        """Writes the artifacts into ``directory`` (created), with ``trajectory.nc`` beside
        them, as ``glider-range run --out`` does."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        for name, data in self.files().items():
            (out / name).write_bytes(data)
        (out / "trajectory.nc").write_bytes(self.trajectory_netcdf())
        return out

    def _csv(self, name: str) -> str:
        file = name if name.endswith(".csv") else f"{name}.csv"
        files = self.files()
        if file not in files:
            tables = sorted(f[:-4] for f in files if f.endswith(".csv"))
            raise InputError(f"no table `{name}`: the run's tables are {', '.join(tables)}")
        return files[file].decode()

    def table(self, name: str) -> Any:
        """A CSV artifact (``track``, ``trajectory``, ``observations``, ``plan_track``) as a
        NumPy structured array, typed per column (:mod:`glider_range.tables`), or rows without
        NumPy."""
        return _table(self._csv(name))

    def trajectory(self) -> Any:
        """The executed track (``track.csv``): a structured array, or rows without NumPy."""
        return self.table("track")

    def observations(self) -> Any:
        """The observations (``observations.csv``): a structured array, or rows without NumPy."""
        return self.table("observations")

    def to_pandas(self, name: str = "track") -> Any:
        """A CSV artifact (``track``, the default, ``trajectory``, ``observations``,
        ``plan_track``) as a ``pandas.DataFrame`` with :meth:`table`'s dtypes and
        ``time_utc`` as UTC timestamps. Needs pandas."""
        return _frame(self._csv(name))

    def bundle(self) -> bytes:
        """The run as one checksummed zip (``episode.json`` and the eight artifacts), the
        bytes ``glider-range run --bundle`` writes; ``glider-range verify`` checks it."""
        return bytes(self._native.bundle(self.episode))

    def write_bundle(self, path: PathLike) -> Path:
        """Writes :meth:`bundle` to ``path`` (its directory created)."""
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(self.bundle())
        return out

    def __repr__(self) -> str:
        return f"Result(episode={self.episode.id!r}, fingerprint={self.fingerprint!r})"


def _load_module(path: Path) -> Any:
    """A planner file as a module (not ``__main__``, so its protocol ``main()`` does not run)."""
    import importlib.util

    import sys

    spec = importlib.util.spec_from_file_location(path.stem, path)
    if spec is None or spec.loader is None:
        raise InputError(f"{path} cannot be loaded as a Python module")
    module = importlib.util.module_from_spec(spec)
    # Its folder is on the path while it loads, as `python3 planner.py` would put it, so a
    # planner split across files beside it imports the same from every door.
    folder = str(path.resolve().parent)
    sys.path.insert(0, folder)
    try:
        spec.loader.exec_module(module)
    except ImportError as e:
        raise InputError(f"{path} cannot be loaded: {e}") from e
    finally:
        sys.path.remove(folder)
    return module


def run(
    episode: Union[str, Path, Episode] = "csf",
    planner: Any = "direct",
    seed: int = 1,
    dive: str | None = None,
    check_plan: bool = True,
) -> Result:
    """Flies ``episode`` and scores it, to the fingerprint the CLI gives for the same inputs.

    ``planner`` is one of:

    - a built-in planner's id (``"direct"``, ``"science-astar"``, …, see :func:`planners`):
      ``glider-range run --episode E --planner P --seed S [--dive D]``;
    - a plan: a ``plan.json``, GeoJSON or CSV file's path, or a ``plan.json`` dict:
      ``run --plan FILE``;
    - a Python planner: an object or module with ``plan(view, request)`` and optionally
      ``on_surfacing(state)`` (see :mod:`glider_range._planner`), or a ``.py`` file defining
      them: ``run --planner-cmd "python3 FILE"``, called in-process.

    ``seed`` seeds the planner. The GIL is released while the mission flies (a Python
    planner takes it back for each of its calls).
    """
    ep = globals()["episode"](episode)
    if isinstance(planner, str) and planner in planners():
        return Result(_native.run(ep, planner, seed, dive, check_plan), ep)
    if isinstance(planner, dict):
        data = json.dumps(planner).encode()
        return Result(_native.run_plan_file(ep, "plan.json", data, dive, check_plan), ep)
    if isinstance(planner, (str, Path)):
        path = Path(planner)
        if not path.is_file():
            raise InputError(
                f"planner `{planner}` is neither a built-in planner ({', '.join(planners())}) nor a file"
            )
        if path.suffix == ".py":
            planner = _load_module(path)
        else:
            return Result(_native.run_plan_file(ep, path.name, path.read_bytes(), dive, check_plan), ep)
    from ._planner import Adapter

    adapter = Adapter(planner)
    result = Result(_native.run_object(ep, adapter, seed, dive, check_plan), ep)
    if adapter.closed_loop and (failed := result.replan_failures()):
        # A bug in on_surfacing flies the glider on its old orders, as if open loop: say so.
        first = failed[0]
        warnings.warn(
            f"the planner's on_surfacing failed {len(failed)} time(s), first for glider {first['glider_id']} at "
            f"t = {first['t_s']:g} s: {first['reason']}; each time the glider kept its waypoints "
            "(Result.replan_failures())",
            RuntimeWarning,
            stacklevel=2,
        )
    return result


def run_spec(spec: Union[str, Path, dict[str, Any]], planner: Any = None, seed: int = 1) -> Result:
    """Builds and flies an experiment spec (a dict, JSON text, or a ``spec.json`` path), as
    ``glider-range run --spec`` does; with ``planner`` (a Python planner or a ``.py`` file,
    see :func:`run`), that planner plans the spec's mission instead of the spec's route, as
    ``run --spec SPEC --planner-cmd CMD --seed S`` does."""
    if isinstance(spec, dict):
        text = json.dumps(spec)
    elif isinstance(spec, Path) or (isinstance(spec, str) and not spec.lstrip().startswith("{")):
        try:
            text = Path(spec).read_text(encoding="utf-8")
        except OSError as e:
            raise InputError(f"reading the spec {spec}: {e.strerror or e}") from e
    else:
        text = spec
    if planner is None:
        ep, native = _native.run_spec(text)
        return Result(native, ep)
    from ._planner import Adapter

    if isinstance(planner, str) and planner in planners():
        raise InputError(
            f"`{planner}` is a built-in planner: a spec names its own, in its route "
            f'({{"source": "planner", "planner": "{planner}", "seed": S}}); `planner=` is for a Python planner'
        )
    if isinstance(planner, (str, Path)):
        planner = _load_module(Path(planner))
    ep, native = _native.run_spec(text, Adapter(planner), seed)
    return Result(native, ep)
