"""The CSV artifacts (``track.csv``, ``trajectory.csv``, ``observations.csv``,
``plan_track.csv``; docs/artifacts.md) as tables.

:func:`table` gives a NumPy structured array, one field per column, typed from the
column's meaning rather than guessed from its values (a time column whose every value is
whole is still a float): ``float64`` for measurements (NaN where the field is empty, e.g.
``altitude_m`` off the grid, ``value`` out of the domain), ``int64`` for counts and codes
(``waypoint``, ``leg``, ``qc_flag``: QARTOD 1 pass, 4 fail), ``bool`` for ``in_shallow``,
and text (``<U``) for ids, enums and ``time_utc``. A column this module does not know is
``float64`` when every non-empty value is a number and text otherwise.

Without NumPy it gives a list of dicts with the same typed values (``None`` for empty).
:func:`frame` gives a ``pandas.DataFrame`` with the same dtypes (text as pandas' string
dtype) and ``time_utc`` parsed to UTC timestamps; it needs pandas.
"""

from __future__ import annotations

import csv
import io
from typing import Any, Callable, Optional

__all__ = ["INTEGER_COLUMNS", "BOOLEAN_COLUMNS", "TEXT_COLUMNS", "frame", "rows", "table"]

#: Columns of whole numbers (indices, codes).
INTEGER_COLUMNS = frozenset({"waypoint", "leg", "qc_flag"})
#: Columns of ``true``/``false``.
BOOLEAN_COLUMNS = frozenset({"in_shallow"})
#: Columns of text: ids, enums, and the derived ``time_utc``.
TEXT_COLUMNS = frozenset({"glider_id", "time_utc", "phase", "status", "qc"})


def _read(text: str) -> tuple[list[str], list[list[str]]]:
    lines = list(csv.reader(io.StringIO(text)))
    if not lines:
        raise ValueError("an empty CSV artifact (no header)")
    return lines[0], lines[1:]


def _is_float(v: str) -> bool:
    try:
        float(v)
        return True
    except ValueError:
        return False


def _is_int(v: str) -> bool:
    try:
        int(v)
        return True
    except ValueError:
        return False


def _kind(name: str, values: list[str]) -> str:
    """``f`` (float64), ``i`` (int64), ``b`` (bool) or ``U`` (text) for column ``name``."""
    present = [v for v in values if v != ""]
    if name in TEXT_COLUMNS:
        return "U"
    if name in BOOLEAN_COLUMNS and len(present) == len(values) and all(v in ("true", "false") for v in values):
        return "b"
    if name in INTEGER_COLUMNS and len(present) == len(values) and all(_is_int(v) for v in values):
        return "i"
    if all(_is_float(v) for v in present):
        return "f"
    return "U"


_PARSE: dict[str, Callable[[str], Any]] = {
    "f": lambda v: float(v) if v != "" else float("nan"),
    "i": int,
    "b": lambda v: v == "true",
    "U": str,
}


def _columns(text: str) -> tuple[list[str], list[str], list[list[str]]]:
    header, body = _read(text)
    for n, r in enumerate(body, start=2):
        if len(r) != len(header):
            raise ValueError(f"line {n} has {len(r)} fields, the header {len(header)}")
    kinds = [_kind(h, [r[k] for r in body]) for k, h in enumerate(header)]
    return header, kinds, body


def rows(text: str) -> list[dict[str, Any]]:
    """A CSV artifact as a list of dicts of typed values (``None`` for an empty field)."""
    header, kinds, body = _columns(text)
    return [{h: (None if v == "" and kinds[k] == "f" else _PARSE[kinds[k]](v)) for k, (h, v) in enumerate(zip(header, r))} for r in body]


def table(text: str) -> Any:
    """A CSV artifact as a NumPy structured array (typed as the module says), or as
    :func:`rows` when NumPy is not installed."""
    try:
        import numpy as np
    except ImportError:
        return rows(text)
    header, kinds, body = _columns(text)
    dtype = []
    for k, h in enumerate(header):
        if kinds[k] == "U":
            dtype.append((h, f"U{max([len(r[k]) for r in body] + [1])}"))
        else:
            dtype.append((h, {"f": "f8", "i": "i8", "b": "?"}[kinds[k]]))
    parse = [_PARSE[c] for c in kinds]
    return np.array([tuple(p(v) for p, v in zip(parse, r)) for r in body], dtype=dtype)


def frame(text: str, index: Optional[str] = None) -> Any:
    """A CSV artifact as a ``pandas.DataFrame``: the columns of :func:`table` with their
    dtypes (text as pandas' ``string`` dtype, ``time_utc`` as UTC timestamps), indexed by
    column ``index`` if given. Needs pandas."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("tables as DataFrames need pandas: pip install pandas (or pip install 'glider_range[pandas]')") from e
    a = table(text)
    df = pd.DataFrame({name: a[name] for name in a.dtype.names})
    for name in a.dtype.names:
        if a.dtype[name].kind == "U":
            df[name] = df[name].astype("string")
    if "time_utc" in df.columns:
        df["time_utc"] = pd.to_datetime(df["time_utc"], utc=True)
    return df.set_index(index) if index else df
