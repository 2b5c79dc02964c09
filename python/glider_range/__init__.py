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

import csv
import io
import json
from pathlib import Path
from typing import Any, Union

from . import _glider_range as _native
from ._glider_range import Episode, GliderRangeError, InputError, PlanError, RunError

__all__ = [
    "Episode",
    "GliderRangeError",
    "InputError",
    "PlanError",
    "Result",
    "RunError",
    "episode",
    "episodes",
    "families",
    "planners",
    "run",
    "run_spec",
]
__version__ = "0.1.0"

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


def _table(text: str) -> Any:
    """A CSV artifact as a NumPy structured array when NumPy is installed (numeric columns
    as float64, the rest as text), else as a list of dicts."""
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    try:
        import numpy as np
    except ImportError:
        return [dict(zip(header, r)) for r in body]

    def numeric(k: int) -> bool:
        try:
            for r in body:
                float(r[k]) if r[k] != "" else None
            return True
        except ValueError:
            return False

    kinds = [numeric(k) for k in range(len(header))]
    width = {k: max([len(r[k]) for r in body] + [1]) for k in range(len(header)) if not kinds[k]}
    dtype = [(h, "f8" if kinds[k] else f"U{width[k]}") for k, h in enumerate(header)]
    values = [tuple((float(v) if v != "" else float("nan")) if kinds[k] else v for k, v in enumerate(r)) for r in body]
    return np.array(values, dtype=dtype)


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

    def files(self) -> dict[str, bytes]:
        """Every artifact file by name (``result.json``, ``track.csv``, ``observations.csv``, …)."""
        return dict(self._native.files())

    def write(self, directory: PathLike) -> Path:
        """Writes the artifacts into ``directory`` (created), as ``glider-range run --out`` does."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        for name, data in self.files().items():
            (out / name).write_bytes(data)
        return out

    def trajectory(self) -> Any:
        """The executed track (``track.csv``): a structured array, or rows without NumPy."""
        return _table(self.files()["track.csv"].decode())

    def observations(self) -> Any:
        """The observations (``observations.csv``): a structured array, or rows without NumPy."""
        return _table(self.files()["observations.csv"].decode())

    def __repr__(self) -> str:
        return f"Result(episode={self.episode.id!r}, fingerprint={self.fingerprint!r})"


def run(
    episode: Union[str, Path, Episode] = "csf",
    planner: str = "direct",
    seed: int = 1,
    dive: str | None = None,
    check_plan: bool = True,
) -> Result:
    """Flies ``episode`` with a built-in planner, as ``glider-range run --episode E --planner P
    --seed S [--dive D]`` does, to the same fingerprint. The GIL is released while it flies."""
    ep = globals()["episode"](episode)
    return Result(_native.run(ep, planner, seed, dive, check_plan), ep)


def run_spec(spec: Union[str, Path, dict[str, Any]]) -> Result:
    """Builds and flies an experiment spec (a dict, JSON text, or a ``spec.json`` path), as
    ``glider-range run --spec`` does."""
    if isinstance(spec, dict):
        text = json.dumps(spec)
    elif isinstance(spec, Path) or (isinstance(spec, str) and not spec.lstrip().startswith("{")):
        text = Path(spec).read_text(encoding="utf-8")
    else:
        text = spec
    ep, native = _native.run_spec(text)
    return Result(native, ep)
