"""The door for Python planners: any object (or module) with ``plan(view, request)`` and,
closed loop, ``on_surfacing(state)``, with the planner protocol's semantics
(docs/planner-protocol.md) and the page's Python door's arguments:

- ``plan(view, request)``: ``view`` is the sealed planner view (a :class:`PlannerView`, a
  ``dict`` of the parsed ``planner-view.json`` with NumPy accessors), ``request`` is
  ``{"gliders": [...], "seed": n}``; it returns the ``plans`` list of a ``plan`` answer
  (``[{"glider_id": "g1", "waypoints": [{"lon_deg": ..., "lat_deg": ...}, ...]}]``) or the
  whole answer (``{"type": "plan", "plans": [...]}``). A ``plan(view)`` of one argument
  is given the view alone.
- ``on_surfacing(state)``: ``state`` is the ``surfacing`` message (a dict); it returns
  ``None`` or ``{"type": "keep"}`` to fly on, ``{"type": "replace", "waypoints": [...]}``,
  or a list of waypoints (a replacement).

The name and version recorded in the plan are the object's ``NAME``/``name`` and
``VERSION``/``version`` (a module's file name and ``"0"`` when absent, as in the page), and
its code is the SHA-256 of the file that defines it (a module's file, an object's class's
module's file): the digest ``glider-range run --planner-cmd "python3 FILE"`` records for
the same file, so the same planner gives the same fingerprint through every door.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import types
from pathlib import Path
from typing import Any


def _source_file(planner: Any) -> Path | None:
    target = planner if isinstance(planner, types.ModuleType) else type(planner)
    try:
        name = inspect.getsourcefile(target)
    except (TypeError, OSError):
        # Defined at a prompt or in a notebook cell: no file, so no code digest.
        return None
    return Path(name) if name else None


def _accepts_request(fn: Any) -> bool:
    """Whether ``fn`` takes a second argument (``plan(view, request)``)."""
    try:
        params = list(inspect.signature(fn).parameters.values())
    except (TypeError, ValueError):
        return True
    if any(p.kind == p.VAR_POSITIONAL for p in params):
        return True
    return len([p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]) >= 2


def _plain(value: Any) -> Any:
    """A NumPy scalar or array in an answer as the number or list it holds (``json`` takes
    only Python's own ``float``, so ``np.float32(29.35)`` had failed the planner)."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"Object of type {type(value).__name__} is not JSON serializable")


class Adapter:
    """What the native module calls: the protocol's text in and out."""

    def __init__(self, planner: Any) -> None:
        if not callable(getattr(planner, "plan", None)):
            raise TypeError(
                f"{planner!r} is not a planner: it has no plan(view, request) method "
                "(or give a built-in planner's id, see glider_range.planners())"
            )
        self.planner = planner
        source = _source_file(planner)
        fallback = source.name if source and isinstance(planner, types.ModuleType) else type(planner).__name__
        self.name = str(getattr(planner, "NAME", getattr(planner, "name", fallback)))
        self.version = str(getattr(planner, "VERSION", getattr(planner, "version", "0")))
        self.closed_loop = callable(getattr(planner, "on_surfacing", None))
        self.code = ["sha256:" + hashlib.sha256(source.read_bytes()).hexdigest()] if source and source.is_file() else []
        self._two = _accepts_request(planner.plan)

    def plan(self, view_text: str, gliders: list[str], seed: int) -> str:
        from .view import PlannerView

        view = PlannerView.from_json(view_text)
        request = {"gliders": list(gliders), "seed": seed}
        plans = self.planner.plan(view, request) if self._two else self.planner.plan(view)
        answer = plans if isinstance(plans, dict) else {"type": "plan", "plans": plans}
        return json.dumps(answer, default=_plain)

    def on_surfacing(self, state_text: str) -> str:
        answer = self.planner.on_surfacing(json.loads(state_text))
        if answer is None:
            answer = {"type": "keep"}
        elif isinstance(answer, (list, tuple)):
            answer = {"type": "replace", "waypoints": list(answer)}
        return json.dumps(answer, default=_plain)
