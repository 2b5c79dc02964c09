"""Sweeps: many missions (episodes × seeds × dives × planners) flown in parallel, each result
written to a sweep directory as soon as it lands, so that a sweep can be stopped, killed and
rerun without flying a finished mission twice.

>>> import glider_range as gr
>>> s = gr.sweep(["csf", "dse-seeded"], ["direct", "science-astar"], seeds=range(1, 4),
...              dives=["fixed"], out="out/sweep")                       # doctest: +SKIP
>>> s.records[0]["id"], s.records[0]["fingerprint"]                     # doctest: +SKIP
('csf-direct-seed1-fixed', 'sha256:51be…')

Backends: ``"ray"`` flies each mission as a Ray task (``ray.init(num_cpus=workers)`` locally,
or ``address=`` to join an existing cluster), ``"process"`` a local
:class:`concurrent.futures.ProcessPoolExecutor`, ``"serial"`` this process; ``"auto"`` (the
default) is Ray when Ray is installed and already initialised or ``address`` is given, else
the process pool. Every backend gives the same records.

An episode is a built-in id (``csf``: the seed seeds the planner, ``glider-range run --seed``),
a seeded family (``csf-seeded``: the seed draws the ocean, ``Episode.family``, and the planner
gets ``planner_seed(seed)``, exactly as ``glider-range bench`` flies it), or an
``episode.json`` path (its text is shipped to the workers, so they need not see the file).
A planner is a built-in id or a Python planner file (``*.py`` defining ``plan(view, request)``
and optionally ``on_surfacing(state)``, docs/python.md): its bytes travel in each task and
each mission loads it afresh, so its fingerprint is ``glider_range.run(planner=FILE)``'s and
``glider-range run --planner-cmd "python3 FILE"``'s; it is named by the file's stem.

The mission id is ``{episode}-{planner}-seed{seed}-{dive}``, the folder name
``glider-range bench --artifacts`` gives the same case, with ``default`` for the episode's own
dive, ``-fe{E}`` added for a family whose planners see a forecast (``-forecast``, ``-daily``)
at another forecast error than 1 (the others ignore it; their records say ``None``) and ``-unchecked`` when
plans across land are let through; a file episode's label is its id and the first 8 hex
digits of its digest (``my-ocean@1a2b3c4d``). The directory holds ``results.jsonl`` (one
record per mission id, appended as missions finish), ``results.parquet`` (written at the end
from the JSONL when pyarrow is installed), ``sweep.json`` (the last call's matrix) and, with
``artifacts=True``, ``missions/<id>/`` (the files ``glider-range run --out`` writes).

Rerun and retry: a record in ``results.jsonl`` is final (an error of the mission, e.g. a
:class:`PlanError`, is an outcome, recorded as ``status: "error"``), so a rerun into the same
directory skips it; a truncated last line (a driver killed mid-write) is dropped. A worker
that dies takes its task with it: Ray retries it (``max_retries``), the process pool starts a
new pool and resubmits what had not finished (each such task charged one attempt). A mission that
runs out of attempts is not recorded, is listed in :attr:`Sweep.lost`, and the next rerun flies
it again.
"""

from __future__ import annotations

import json
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any, Union

from . import _glider_range as _native
from ._glider_range import Episode, InputError

__all__ = ["Sweep", "sweep"]

PathLike = Union[str, Path]
Record = dict[str, Any]
RESULTS = "results.jsonl"
DEFAULT_FORECAST_ERROR = 1.0
_CACHE: dict[tuple[Any, ...], Episode] = {}
_CACHE_SIZE = 16
_TEXTS: dict[str, str] = {}  # a process-pool worker's file episodes, given once at its start


def planner_seed(ocean_seed: int) -> int:
    """The seed ``glider-range bench`` gives the planners of a family's ocean ``ocean_seed``."""
    return int(_native.planner_seed(ocean_seed))


def _episode_of(task: Record, text: str | None) -> Episode:
    """The task's episode, cached per process: the planners of one ocean share its build."""
    key = (task["kind"], task["source"], task["seed"] if task["kind"] == "family" else None, task["forecast_error"])
    ep = _CACHE.get(key)
    if ep is None:
        if task["kind"] == "builtin":
            ep = Episode.builtin(task["source"])
        elif task["kind"] == "family":
            error = task["forecast_error"]
            ep = Episode.family(task["source"], task["seed"], DEFAULT_FORECAST_ERROR if error is None else error)
        else:
            ep = Episode.from_json(text if text is not None else _TEXTS[task["source"]])
        if len(_CACHE) >= _CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = ep
    return ep


def _python_planner(ep: Episode, task: Record) -> Any:
    """Flies the task's Python planner file: written once per process under its own name
    (a fresh module per mission, as `glider-range run --planner-cmd` starts a fresh process)."""
    import tempfile

    from . import _load_module
    from ._planner import Adapter

    name, code = task["planner_file"]
    folder = Path(tempfile.gettempdir()) / f"glider-range-sweep-{os.getpid()}"
    folder.mkdir(exist_ok=True)
    path = folder / name
    if not path.is_file() or path.read_bytes() != code:
        path.write_bytes(code)
    adapter = Adapter(_load_module(path))
    return _native.run_object(ep, adapter, task["planner_seed"], task["dive"], task["check_plan"])


def _fly(task: Record, episode_json: str | None = None) -> Record:
    """One mission, in a worker: its record, and its artifact files when asked for. Any error
    of the mission is its outcome; only the death of the worker escapes."""
    start = time.perf_counter()
    record: Record = {k: task[k] for k in ("id", "episode", "planner", "seed", "planner_seed")}
    record["options"] = {k: task[k] for k in ("dive", "forecast_error", "check_plan")}
    files: dict[str, bytes] | None = None
    try:
        ep = _episode_of(task, episode_json)
        record["episode_digest"] = ep.digest
        if task.get("planner_file"):
            r = _python_planner(ep, task)
        else:
            r = _native.run(ep, task["planner"], task["planner_seed"], task["dive"], task["check_plan"])
        record.update(status="ok", error=None, fingerprint=r.fingerprint, metrics=json.loads(r.metrics_json()))
        if task["artifacts"]:
            files = dict(r.files())
    except Exception as e:  # noqa: BLE001 - a mission's failure is its record, not the sweep's
        record.setdefault("episode_digest", None)
        record.update(status="error", error={"type": type(e).__name__, "message": str(e)}, fingerprint=None, metrics=None)
    record["worker_pid"] = os.getpid()
    record["elapsed_s"] = round(time.perf_counter() - start, 6)
    return {"record": record, "files": files}


def _seeds(seeds: Union[int, str, Iterable[int]]) -> list[int]:
    """``3``, ``range(1, 4)``, ``[1, 2, 3]``, ``"1,2,3"`` or ``"1..3"`` (inclusive, as bench)."""
    try:
        if isinstance(seeds, int):
            out = [seeds]
        elif isinstance(seeds, str):
            a, sep, b = seeds.partition("..")
            out = list(range(int(a), int(b) + 1)) if sep else [int(s) for s in seeds.split(",")]
        else:
            out = [int(s) for s in seeds]
    except ValueError as e:
        raise InputError(f"seeds {seeds!r}: a list (1,2,3), an inclusive range (1..30) or whole numbers: {e}") from e
    if len(set(out)) != len(out) or any(s < 0 or s >= 1 << 64 for s in out):
        raise InputError(f"seeds {seeds!r}: each seed once, none negative")
    return out


def _episodes(episodes: Union[PathLike, Sequence[PathLike]]) -> list[tuple[str, str, str, str | None]]:
    """(label, kind, source, episode JSON for a file) per episode named."""
    names = [episodes] if isinstance(episodes, (str, Path)) else list(episodes)
    builtins, families = set(_native.episodes()), set(_native.family_ids())
    out = []
    for name in names:
        if isinstance(name, str) and name in builtins:
            out.append((name, "builtin", name, None))
        elif isinstance(name, str) and name in families:
            out.append((name, "family", name, None))
        else:
            path = Path(name)
            path = path / "episode.json" if path.is_dir() else path
            try:
                text = path.read_text(encoding="utf-8")
            except OSError as e:
                raise InputError(f"`{name}` is not a built-in episode, a family (gr.families()) nor a readable file: {e}") from e
            ep = Episode.from_json(text)
            safe = "".join(c if c.isalnum() or c in "._-" else "_" for c in ep.id)
            out.append((f"{safe}@{ep.digest.split(':')[-1][:8]}", "file", str(path), text))
    return out


def missions(
    episodes: Union[PathLike, Sequence[PathLike]],
    planners: Union[str, Sequence[str]],
    seeds: Union[int, str, Iterable[int]],
    dives: Sequence[str | None] = (None,),
    forecast_error: float = DEFAULT_FORECAST_ERROR,
    check_plan: bool = True,
) -> tuple[list[Record], dict[str, str]]:
    """The sweep's tasks in matrix order (episode, seed, dive, planner) and the file episodes'
    JSON by source path."""
    planner_ids = [planners] if isinstance(planners, str) else [str(p) for p in planners]
    # One dive as a bare string, as one planner may be; each is checked before anything flies.
    dive_list: list[str | None] = [dives] if isinstance(dives, str) else list(dives)
    presets = list(_native.dive_ids())
    for d in dive_list:
        if d is not None and d not in presets:
            raise InputError(f"unknown dive policy `{d}` (known: {', '.join(presets)})")
    known = list(_native.planner_ids())
    # A Python planner file travels in its task as bytes (its code digest is over them), so
    # a cluster's workers need no shared filesystem; it is named by its file's stem.
    files: dict[str, tuple[str, bytes]] = {}
    for p in planner_ids:
        if p in known:
            continue
        path = Path(p)
        if path.suffix != ".py" or not path.is_file():
            raise InputError(f"`{p}` is neither a built-in planner ({', '.join(known)}) nor a Python planner file (.py)")
        files[p] = (path.name, path.read_bytes())
    # Refused for every family, as bench does, though only a forecast family uses it.
    _native.check_forecast_error(forecast_error)
    tasks, texts = [], {}
    for label, kind, source, text in _episodes(episodes):
        if text is not None:
            texts[source] = text
        # Only a family whose planners see a forecast depends on its error level.
        takes_error = kind == "family" and _native.family_takes_forecast_error(source)
        for seed in _seeds(seeds):
            for dive in dive_list:
                for planner in planner_ids:
                    suffix = f"-fe{forecast_error:g}" if takes_error and forecast_error != DEFAULT_FORECAST_ERROR else ""
                    suffix += "" if check_plan else "-unchecked"
                    name = Path(files[planner][0]).stem if planner in files else planner
                    tasks.append({
                        "id": f"{label}-{name}-seed{seed}-{dive or 'default'}{suffix}",
                        "episode": label, "kind": kind, "source": source, "planner": name, "seed": seed,
                        "planner_file": files.get(planner),
                        "planner_seed": planner_seed(seed) if kind == "family" else seed,
                        "dive": dive, "forecast_error": forecast_error if takes_error else None,
                        "check_plan": check_plan,
                    })
    ids = [t["id"] for t in tasks]
    if len(set(ids)) != len(ids):
        raise InputError("the sweep names a mission twice (an episode, planner, seed or dive repeated)")
    return tasks, texts


def read_records(directory: PathLike) -> dict[str, Record]:
    """The records of ``DIR/results.jsonl`` by mission id (the first of an id wins), dropping
    and cutting off a truncated last line so that appending goes on cleanly."""
    path = Path(directory) / RESULTS
    if not path.exists():
        return {}
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        data = data[: data.rfind(b"\n") + 1]
        with path.open("r+b") as f:
            f.truncate(len(data))
    out: dict[str, Record] = {}
    for n, line in enumerate(data.splitlines(), 1):
        try:
            record = json.loads(line)
        except ValueError:
            warnings.warn(f"{path}:{n}: not a JSON record, skipped", stacklevel=2)
            continue
        out.setdefault(record["id"], record)
    return out


def _write_artifacts(directory: Path, mission_id: str, files: dict[str, bytes]) -> None:
    """``missions/<id>/`` whole or not at all: written aside, then renamed into place."""
    final = directory / "missions" / mission_id
    tmp = final.with_name(f".{mission_id}.partial")
    tmp.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        (tmp / name).write_bytes(data)
    if final.exists():
        for old in final.iterdir():
            old.unlink()
        final.rmdir()
    tmp.rename(final)


def _columns(records: list[Record]) -> dict[str, list[Any]]:
    """Flat columns: the record's fields, its scalar metrics by name (each column of one type),
    and every metric as ``metrics_json``."""
    cols: dict[str, list[Any]] = {k: [] for k in ("id", "episode", "episode_digest", "planner", "seed", "planner_seed",
                                                  "dive", "forecast_error", "check_plan", "status", "error_type",
                                                  "error", "fingerprint", "metrics_json")}
    fields = list(cols)
    names = sorted({k for r in records for k, v in (r.get("metrics") or {}).items() if not isinstance(v, (dict, list))})
    cols.update({f"m_{k}": [] for k in names})
    for r in records:
        m, opts, err = r.get("metrics") or {}, r["options"], r.get("error") or {}
        row = {**{k: r.get(k) for k in ("id", "episode", "episode_digest", "planner", "seed", "planner_seed", "status", "fingerprint")},
               **opts, "error_type": err.get("type"), "error": err.get("message"),
               "metrics_json": json.dumps(m, sort_keys=True) if r.get("metrics") is not None else None}
        for k in fields:
            cols[k].append(row.get(k))
        for k in names:
            cols[f"m_{k}"].append(m.get(k))
    for k, values in cols.items():
        present = [v for v in values if v is not None]
        kinds = {bool if isinstance(v, bool) else float if isinstance(v, (int, float)) else str for v in present}
        if len(kinds) > 1:  # mixed: as JSON text
            cols[k] = [None if v is None else json.dumps(v) for v in values]
        elif kinds == {float} and any(isinstance(v, float) for v in present):  # 99 and 95.5: both float
            cols[k] = [None if v is None else float(v) for v in values]
    return cols


def write_parquet(directory: PathLike, order: Sequence[str] = ()) -> Path | None:
    """``DIR/results.parquet`` from ``results.jsonl`` (``order``'s ids first, the rest by id), or
    None without pyarrow. Scalar metrics are columns ``m_<name>``."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    records = read_records(directory)
    rank = {k: n for n, k in enumerate(order)}
    rows = sorted(records.values(), key=lambda r: (rank.get(r["id"], len(rank)), r["id"]))
    path = Path(directory) / "results.parquet"
    tmp = path.with_suffix(".parquet.partial")
    pq.write_table(pa.table(_columns(rows)), tmp)
    tmp.replace(path)
    return path


class Sweep:
    """What a sweep left in its directory: every mission's record in matrix order."""

    def __init__(self, directory: Path, order: list[str], records: dict[str, Record], ran: list[str], lost: list[str]):
        self.directory = directory
        self.records: list[Record] = [records[k] for k in order if k in records]
        self.ran, self.lost = ran, lost
        flown = set(ran)
        self.skipped = [k for k in order if k in records and k not in flown]

    @property
    def errors(self) -> list[Record]:
        """The records of missions that ended in an error."""
        return [r for r in self.records if r["status"] != "ok"]

    @property
    def fingerprints(self) -> dict[str, str | None]:
        """Fingerprint by mission id."""
        return {r["id"]: r["fingerprint"] for r in self.records}

    def to_pandas(self) -> Any:
        """The records as a pandas DataFrame, one row per mission (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(_columns(self.records))

    def __len__(self) -> int:
        return len(self.records)

    def __iter__(self) -> Iterator[Record]:
        return iter(self.records)

    def __repr__(self) -> str:
        return (f"Sweep({str(self.directory)!r}, missions={len(self.records)}, ran={len(self.ran)}, "
                f"skipped={len(self.skipped)}, errors={len(self.errors)}, lost={len(self.lost)})")


def _install(texts: dict[str, str]) -> None:
    _TEXTS.update(texts)


def _run_serial(tasks: list[Record], texts: dict[str, str], done: Callable[[Record], None]) -> list[str]:
    for t in tasks:
        done(_fly(t, texts.get(t["source"])))
    return []


def _run_process(tasks: list[Record], texts: dict[str, str], done: Callable[[Record], None], retries: int, workers: int) -> list[str]:
    """A process pool; when a worker dies the pool breaks, and what was in flight goes to a new one."""
    import multiprocessing

    attempts = {t["id"]: 0 for t in tasks}
    todo, lost = list(tasks), []
    while todo:
        context = multiprocessing.get_context("spawn")  # the same start in every OS, no forked locks
        pool = ProcessPoolExecutor(workers, mp_context=context, initializer=_install, initargs=(texts,))
        # Set before the submit, which can raise (a script without `if __name__ ==
        # "__main__":` re-runs in each spawned worker): the `finally` reads it.
        futures: dict = {}
        try:
            futures = {pool.submit(_fly, t): t for t in todo}
            todo = []
            pending = set(futures)
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    task = futures.pop(f)  # and its result with it, once written
                    try:
                        out = f.result()
                    except BrokenProcessPool:
                        attempts[task["id"]] += 1
                        (todo if attempts[task["id"]] <= retries else lost).append(task)
                        continue
                    done(out)
        finally:
            pool.shutdown(wait=not futures, cancel_futures=True)
    return [t["id"] for t in lost]


def _run_ray(tasks: list[Record], texts: dict[str, str], done: Callable[[Record], None], retries: int, workers: int | None, address: str | None) -> list[str]:
    import ray

    started = not ray.is_initialized()
    if started:
        kwargs: dict[str, Any] = {"address": address} if address else {"num_cpus": workers, "include_dashboard": False}
        ray.init(**kwargs, log_to_driver=False)
    try:
        remote = ray.remote(num_cpus=1, max_retries=retries, retry_exceptions=False)(_fly)
        shared = {src: ray.put(text) for src, text in texts.items()}
        refs = {remote.remote(t, shared.get(t["source"])): t for t in tasks}
        pending, lost = list(refs), []
        while pending:
            finished, pending = ray.wait(pending, num_returns=min(len(pending), 32), timeout=0.1)
            for ref in finished:
                task = refs.pop(ref)  # so the object store lets the result go once written
                try:
                    out = ray.get(ref)
                except ray.exceptions.RayError:
                    lost.append(task["id"])
                    continue
                done(out)
        return lost
    finally:
        if started:
            ray.shutdown()


def _backend(backend: str, address: str | None) -> str:
    """``auto``: Ray when it is installed and initialised or an address is given, else processes."""
    if backend not in ("auto", "ray", "process", "serial"):
        raise InputError(f"backend `{backend}`: expected auto, ray, process or serial")
    if backend != "auto":
        return backend
    try:
        import ray
    except ImportError:
        return "process"
    return "ray" if address or ray.is_initialized() else "process"


def sweep(
    episodes: Union[PathLike, Sequence[PathLike]],
    planners: Union[str, Sequence[str]] = "direct",
    seeds: Union[int, str, Iterable[int]] = 1,
    dives: Sequence[str | None] = (None,),
    *,
    out: PathLike,
    backend: str = "auto",
    workers: int | None = None,
    address: str | None = None,
    artifacts: bool = False,
    forecast_error: float = DEFAULT_FORECAST_ERROR,
    check_plan: bool = True,
    max_retries: int = 3,
    on_record: Callable[[Record], None] | None = None,
) -> Sweep:
    """Flies every mission of ``episodes`` × ``seeds`` × ``dives`` × ``planners`` (built-in
    planner ids, or Python planner files ``*.py``) not yet recorded in ``out`` and returns the sweep's records (see the module
    doc for ids, the directory, backends and retries). ``workers`` defaults to every core (for
    Ray, the local instance's ``num_cpus``; a cluster brings its own); ``on_record`` is called
    in the driver with each new record as it is written."""
    directory = Path(out)
    directory.mkdir(parents=True, exist_ok=True)
    tasks, texts = missions(episodes, planners, seeds, dives, forecast_error, check_plan)
    order = [t["id"] for t in tasks]
    records = read_records(directory)
    backend = _backend(backend, address)

    def wanted(t: Record) -> bool:
        record = records.get(t["id"])
        if record is None:
            return True
        return artifacts and record["status"] == "ok" and not (directory / "missions" / t["id"]).is_dir()

    todo = [dict(t, artifacts=artifacts) for t in tasks if wanted(t)]
    meta = {"glider_range_sweep": 1, "backend": backend, "artifacts": artifacts, "missions": order}
    (directory / "sweep.json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    ran: list[str] = []
    # A progress line on a terminal's stderr only: logs and notebooks stay quiet.
    tty = sys.stderr.isatty()
    with (directory / RESULTS).open("a", encoding="utf-8") as results:

        def done(out: Record) -> None:
            record = out["record"]
            if out["files"] is not None:
                _write_artifacts(directory, record["id"], out["files"])
            ran.append(record["id"])
            if tty:
                print(f"\r{len(ran)}/{len(todo)} missions flown", end="\n" if len(ran) == len(todo) else "", file=sys.stderr, flush=True)
            if record["id"] in records:  # flown again only for its missing artifacts
                return
            records[record["id"]] = record
            results.write(json.dumps(record, sort_keys=True) + "\n")
            results.flush()
            if on_record is not None:
                on_record(record)

        n = workers or os.cpu_count() or 1
        if not todo:
            lost: list[str] = []
        elif backend == "serial":
            lost = _run_serial(todo, texts, done)
        elif backend == "process":
            lost = _run_process(todo, texts, done, max_retries, min(n, len(todo)))
        else:
            lost = _run_ray(todo, texts, done, max_retries, workers or os.cpu_count(), address)
    if lost:
        warnings.warn(f"{len(lost)} missions lost with their workers after {max_retries} retries; rerun to fly them: {', '.join(lost)}", stacklevel=2)
    write_parquet(directory, order)
    return Sweep(directory, order, records, ran, lost)
