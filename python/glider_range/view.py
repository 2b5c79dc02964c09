"""The sealed planner view from Python: :class:`PlannerView`, the parsed
``planner-view.json`` (docs/planner-view.md) with NumPy accessors and ``to_xarray()``.

A :class:`PlannerView` *is* the parsed JSON: a ``dict`` subclass, so a planner written for
the JSON protocol (``view["bathymetry"]["depth_m"]["values"]``) runs unchanged when it is
given one, and ``json.dumps(view)`` gives the same document back. The accessors read the
same values into arrays, in the view's own conventions:

- the mission grid: ``view.lon``, ``view.lat`` (1-D, degrees east/north), node ``(i, j)``
  (longitude index ``i``, latitude index ``j``) is flat cell ``j·nx + i``
  (:meth:`PlannerView.cell_index`), and the 2-D fields are indexed ``[j, i]``: shape
  ``(lat, lon)``, as ``values`` reshaped row-major, longitude fastest;
- ``view.seabed_depth`` (m, positive down, NaN where the JSON has ``null``) and
  ``view.cell_class`` (codes of :data:`CELL_CLASSES`) on that grid;
- ``view.prior``, ``view.uncertainty`` (σ) and ``view.sampling_value`` (V, 0..1): a
  :class:`Field` each, ``values`` of shape ``(time, depth, lat, lon)`` on its own axes;
- ``view.currents``: a :class:`Currents` saying its mode (``off``, ``analytic`` with the
  generator's parameters, or ``gridded`` with ``u``/``v`` as 4-D arrays and their axes);
- ``view.segments``, ``view.targets``, ``view.allowed(k)`` / ``view.allowed_mask(k)``: the
  task decomposition and the cells glider ``k`` (fleet order) may use;
- ``view.gliders`` (a :class:`Glider` each) and, for the one glider of a single-glider
  mission, ``view.deployment``, ``view.recovery``, ``view.speed_mps``; ``view.start_utc``
  and ``view.horizon_s`` for the clock.

Coordinates are degrees (WGS84), depths metres positive down, times seconds since
``start_utc``. NumPy is optional: without it the view is still a plain dict and only the
array accessors raise ``ImportError``. Arrays are computed once and read-only (treat the
view as immutable: editing the dict does not refresh them). ``to_xarray()`` gives the
gridded fields as an ``xarray.Dataset`` with CF attributes, as ``planner-view.nc`` holds
them (plus gridded currents).

Nothing here adds to the view: it is the file's content only, which holds nothing of the
hidden reference (docs/planner-view.md, "The boundary").
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Union

from ._glider_range import InputError

__all__ = ["CELL_CLASSES", "Currents", "Field", "Glider", "PlannerView", "Segment", "Target"]

#: Format tag of the file.
PLANNER_VIEW_FORMAT = "glider-range-planner-view/1"
#: Meaning of each ``cell_class`` code (0 ocean, 1 shallow, 2 land, 3 no-go, 4 out of domain).
CELL_CLASSES = ("ocean", "shallow", "land", "no_go", "out_of_domain")


def _np() -> Any:
    try:
        import numpy
    except ImportError as e:
        raise ImportError(
            "the planner view's array accessors need NumPy (pip install numpy); "
            "without it, read the view as the dict it is"
        ) from e
    return numpy


def _frozen(a: Any) -> Any:
    a.flags.writeable = False
    return a


def _floats(values: list[Any], shape: tuple[int, ...]) -> Any:
    """JSON numbers (``null`` for missing) as a float64 array of ``shape``, NaN for null."""
    np = _np()
    a = np.array(values, dtype=np.float64)
    if a.size != int(np.prod(shape)):
        raise ValueError(f"{a.size} values do not fill a grid of shape {shape}")
    return _frozen(a.reshape(shape))


def _regular(axis: dict[str, Any]) -> Any:
    """A ``{start, step, len}`` axis's coordinates: ``start + i·step``."""
    np = _np()
    return _frozen(axis["start"] + axis["step"] * np.arange(axis["len"], dtype=np.float64))


def _points(axis: dict[str, Any]) -> Any:
    """A ``{values}`` axis's coordinates (time, depth levels)."""
    return _frozen(_np().array(axis["values"], dtype="f8"))


def _lonlat(p: dict[str, Any]) -> tuple[float, float]:
    return (float(p["lon_deg"]), float(p["lat_deg"]))


@dataclass(frozen=True, eq=False)
class Field:
    """A 4-D field of the view: ``values[t, z, j, i]`` at time ``time_s[t]``, depth
    ``depth_m[z]``, latitude ``lat[j]`` and longitude ``lon[i]`` (NaN where missing), with
    the out-of-support ``policy`` (``{time, depth, horizontal}``: ``clamp``, ``zero`` or
    ``error``) and ``units``. ``np.asarray(field)`` is ``values``."""

    name: str
    values: Any
    time_s: Any
    depth_m: Any
    lat: Any
    lon: Any
    policy: dict[str, str]
    units: str

    @property
    def dims(self) -> tuple[str, str, str, str]:
        return ("time", "depth", "lat", "lon")

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.values.shape)

    def __array__(self, dtype: Any = None, copy: Any = None) -> Any:
        a = self.values if dtype is None else self.values.astype(dtype)
        return a.copy() if copy and a is self.values else a

    def __repr__(self) -> str:
        return f"Field({self.name!r}, shape={self.shape} (time, depth, lat, lon), units={self.units!r})"


@dataclass(frozen=True, eq=False)
class Currents:
    """The currents a planner may use. ``mode`` is ``off`` (none), ``analytic`` (a
    closed-form generator: ``generator`` is its name, ``field`` its parameters as in the
    episode) or ``gridded`` (``u``, ``v``: eastward and northward m/s as (time, depth, lat,
    lon) arrays on ``time_s``, ``depth_m``, ``lat``, ``lon``, with ``policy``)."""

    mode: str
    field: Optional[dict[str, Any]] = None
    u: Any = None
    v: Any = None
    time_s: Any = None
    depth_m: Any = None
    lat: Any = None
    lon: Any = None
    policy: Optional[dict[str, str]] = None

    @property
    def gridded(self) -> bool:
        return self.mode == "gridded"

    @property
    def generator(self) -> Optional[str]:
        """The analytic generator's name (``gaussian_eddy``, ``uniform``, …), else ``None``."""
        return self.field.get("generator") if self.mode == "analytic" and self.field else None

    def __repr__(self) -> str:
        if self.mode == "gridded":
            return f"Currents('gridded', u/v shape={tuple(self.u.shape)} (time, depth, lat, lon))"
        if self.mode == "analytic":
            return f"Currents('analytic', generator={self.generator!r})"
        return f"Currents({self.mode!r})"


@dataclass(frozen=True)
class Glider:
    """One glider of the fleet, as a planner sees it: points are ``(lon_deg, lat_deg)``."""

    index: int
    id: str
    deployment: tuple[float, float]
    recovery: tuple[float, float]
    recovery_radius_m: float
    speed_mps: float
    dive: dict[str, Any]
    preflight: dict[str, Any]


@dataclass(frozen=True, eq=False)
class Segment:
    """A named segment of the mission grid: its flat cell indices (``j·nx + i``)."""

    name: str
    cells: Any


@dataclass(frozen=True)
class Target:
    """A target region every route must visit, at its centroid ``(lon_deg, lat_deg)``."""

    name: str
    at: tuple[float, float]


def _cached(fn: Any) -> property:
    name = fn.__name__

    def get(self: "PlannerView") -> Any:
        cache = self.__dict__.setdefault("_cache", {})
        if name not in cache:
            cache[name] = fn(self)
        return cache[name]

    get.__doc__ = fn.__doc__
    return property(get)


class PlannerView(dict):
    """The sealed planner view: the parsed ``planner-view.json`` (a ``dict``) with NumPy
    accessors. Build it with :meth:`from_json` (or :meth:`from_file`, or
    ``glider_range.planner_view(episode)``)."""

    @classmethod
    def from_json(cls, text: Union[str, bytes]) -> "PlannerView":
        """Parses the view's JSON text (``Episode.planner_view()``, ``planner-view.json``);
        :class:`~glider_range.InputError` if it is not a planner view."""
        try:
            data = json.loads(text)
        except ValueError as e:
            raise InputError(f"the planner view is not JSON: {e}") from e
        if not isinstance(data, dict) or data.get("format") != PLANNER_VIEW_FORMAT:
            got = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise InputError(f"not a planner view: format {got!r}, expected {PLANNER_VIEW_FORMAT!r}")
        return cls(data)

    @classmethod
    def from_file(cls, path: Union[str, Path]) -> "PlannerView":
        """Reads ``planner-view.json`` (or a directory holding it, as ``planner-view --out`` writes)."""
        p = Path(path)
        if p.is_dir():
            p = p / "planner-view.json"
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as e:
            raise InputError(f"reading the planner view {p}: {e.strerror or e}") from e
        return cls.from_json(text)

    def __repr__(self) -> str:
        return f"PlannerView(digest={self.get('digest')!r}, gliders={[g['id'] for g in self['mission']['fleet']]!r})"

    # ----- mission essentials -------------------------------------------------------------

    @property
    def digest(self) -> str:
        """``sha256:`` of the file's canonical JSON with ``digest`` empty."""
        return self["digest"]

    @property
    def start_utc(self) -> str:
        """The mission's epoch (RFC 3339, UTC): every time is seconds since it."""
        return self["mission"]["clock"]["start_utc"]

    @property
    def horizon_s(self) -> float:
        """The mission horizon (s): the time every glider has to reach its recovery point."""
        return float(self["mission"]["clock"]["horizon_s"])

    @property
    def variable(self) -> str:
        """The science objective's variable (``units`` are :attr:`units`)."""
        return self["variable"]

    @property
    def units(self) -> str:
        return self["units"]

    @property
    def gliders(self) -> list[Glider]:
        """Every glider, fleet order, with its mission entry and preflight numbers."""
        pre = {p["glider_id"]: p for p in self["preflight"]}
        return [
            Glider(
                index=k,
                id=g["id"],
                deployment=_lonlat(g["deployment"]),
                recovery=_lonlat(g["recovery"]),
                recovery_radius_m=float(g["recovery_radius_m"]),
                speed_mps=float(g["vehicle"]["speed_mps"]),
                dive=g["dive"],
                preflight=pre.get(g["id"], {}),
            )
            for k, g in enumerate(self["mission"]["fleet"])
        ]

    def glider(self, k: Union[int, str, None] = None) -> Glider:
        """Glider ``k`` (index in fleet order, or id); without ``k``, the mission's only one."""
        gliders = self.gliders
        if k is None:
            if len(gliders) != 1:
                raise ValueError(f"the fleet has {len(gliders)} gliders ({', '.join(g.id for g in gliders)}): name one, view.glider(k)")
            return gliders[0]
        if isinstance(k, str):
            for g in gliders:
                if g.id == k:
                    return g
            raise KeyError(f"no glider {k!r} in the fleet ({', '.join(g.id for g in gliders)})")
        return gliders[k]

    @property
    def deployment(self) -> tuple[float, float]:
        """The single glider's deployment ``(lon_deg, lat_deg)`` (a fleet: ``glider(k)``)."""
        return self.glider().deployment

    @property
    def recovery(self) -> tuple[float, float]:
        """The single glider's recovery point ``(lon_deg, lat_deg)``."""
        return self.glider().recovery

    @property
    def speed_mps(self) -> float:
        """The single glider's through-water speed (m/s, the kinematic tier's)."""
        return self.glider().speed_mps

    # ----- the mission grid ---------------------------------------------------------------

    @property
    def geometry(self) -> dict[str, Any]:
        """The mission grid: ``{lon, lat}``, each ``{start, step, len}``."""
        return self["bathymetry"]["depth_m"]["geometry"]

    @property
    def shape(self) -> tuple[int, int]:
        """The mission grid's ``(lat, lon)`` shape: ``(ny, nx)``."""
        g = self.geometry
        return (int(g["lat"]["len"]), int(g["lon"]["len"]))

    @_cached
    def lon(self) -> Any:
        """The mission grid's longitudes (degrees east), node ``i`` at ``start + i·step``."""
        return _regular(self.geometry["lon"])

    @_cached
    def lat(self) -> Any:
        """The mission grid's latitudes (degrees north)."""
        return _regular(self.geometry["lat"])

    def cell_index(self, i: int, j: int) -> int:
        """The flat index of node (longitude ``i``, latitude ``j``): ``j·nx + i``."""
        ny, nx = self.shape
        if not (0 <= i < nx and 0 <= j < ny):
            raise IndexError(f"node ({i}, {j}) is outside the {nx} × {ny} mission grid")
        return j * nx + i

    def cell_ij(self, cell: int) -> tuple[int, int]:
        """The node ``(i, j)`` of flat index ``cell`` (the inverse of :meth:`cell_index`)."""
        ny, nx = self.shape
        if not 0 <= cell < nx * ny:
            raise IndexError(f"cell {cell} is outside the {nx} × {ny} mission grid")
        return (cell % nx, cell // nx)

    def nearest_node(self, lon_deg: float, lat_deg: float) -> tuple[int, int]:
        """The mission-grid node ``(i, j)`` nearest a point (clamped to the grid)."""
        g = self.geometry
        ny, nx = self.shape
        i = round((lon_deg - g["lon"]["start"]) / g["lon"]["step"])
        j = round((lat_deg - g["lat"]["start"]) / g["lat"]["step"])
        return (min(max(i, 0), nx - 1), min(max(j, 0), ny - 1))

    @_cached
    def seabed_depth(self) -> Any:
        """Seabed depth (m, positive down, negative on land) as ``[lat, lon]``; NaN: no data."""
        return _floats(self["bathymetry"]["depth_m"]["values"], self.shape)

    @_cached
    def cell_class(self) -> Any:
        """Each node's class code as ``[lat, lon]`` (uint8, :data:`CELL_CLASSES`)."""
        np = _np()
        a = np.asarray(self["cell_class"], dtype=np.uint8)
        return _frozen(a.reshape(self.shape))

    @_cached
    def ocean(self) -> Any:
        """``[lat, lon]`` booleans: the nodes of class ``ocean`` (0), where a route may go."""
        return _frozen(self.cell_class == 0)

    # ----- the science fields -------------------------------------------------------------

    def field(self, name: str) -> Field:
        """``prior``, ``uncertainty`` or ``sampling_value`` as a :class:`Field`."""
        if name not in ("prior", "uncertainty", "sampling_value"):
            raise KeyError(f"no field {name!r}: prior, uncertainty or sampling_value")
        cache = self.__dict__.setdefault("_cache", {})
        key = f"field:{name}"
        if key not in cache:
            sf = self[name]
            f, axes = sf["field"], sf["field"]["axes"]
            time_s, depth_m = _points(axes["time_s"]), _points(axes["depth_m"])
            lat, lon = _regular(axes["geometry"]["lat"]), _regular(axes["geometry"]["lon"])
            shape = (time_s.size, depth_m.size, lat.size, lon.size)
            units = "1" if name == "sampling_value" else self["units"]
            cache[key] = Field(name, _floats(f["values"], shape), time_s, depth_m, lat, lon, dict(sf["policy"]), units)
        return cache[key]

    @property
    def prior(self) -> Field:
        """The planner's prior of :attr:`variable` (its units), (time, depth, lat, lon)."""
        return self.field("prior")

    @property
    def uncertainty(self) -> Field:
        """The prior's uncertainty as a standard deviation σ (the variable's units)."""
        return self.field("uncertainty")

    @property
    def sampling_value(self) -> Field:
        """The sampling value V: a dimensionless weight in 0..1 of where sampling matters."""
        return self.field("sampling_value")

    @_cached
    def currents(self) -> Currents:
        """The currents a planner may use (see :class:`Currents`)."""
        c = self["currents"]
        mode = c["mode"]
        if mode != "gridded":
            return Currents(mode=mode, field=c.get("field"))
        f = c["field"]
        axes = f["axes"]
        time_s, depth_m = _points(axes["time_s"]), _points(axes["depth_m"])
        lat, lon = _regular(axes["geometry"]["lat"]), _regular(axes["geometry"]["lon"])
        shape = (time_s.size, depth_m.size, lat.size, lon.size)
        return Currents(
            mode=mode,
            field=None,
            u=_floats(f["u_mps"], shape),
            v=_floats(f["v_mps"], shape),
            time_s=time_s,
            depth_m=depth_m,
            lat=lat,
            lon=lon,
            policy=dict(f["policy"]),
        )

    # ----- segments -----------------------------------------------------------------------

    @property
    def segments(self) -> list[Segment]:
        """The mission grid's segments, each with its flat cell indices."""
        np = _np()
        return [Segment(s["name"], _frozen(np.asarray(s["cells"], dtype=np.int64))) for s in self["segments"]["segments"]]

    @property
    def targets(self) -> list[Target]:
        """The target regions every route must visit, in track order."""
        return [Target(t["name"], _lonlat(t["at"])) for t in self["segments"]["targets"]]

    def allowed(self, k: Union[int, str] = 0) -> Any:
        """The flat cells glider ``k`` (fleet index or id) may use, or ``None`` for all."""
        index = self.glider(k).index
        cells = self["segments"]["allowed"][index]
        return None if cells is None else _frozen(_np().array(cells, dtype="i8"))

    def allowed_mask(self, k: Union[int, str] = 0) -> Any:
        """``[lat, lon]`` booleans: the nodes glider ``k``'s planner may use (all when unrestricted)."""
        np = _np()
        cells = self.allowed(k)
        ny, nx = self.shape
        if cells is None:
            return np.ones((ny, nx), dtype=bool)
        mask = np.zeros(ny * nx, dtype=bool)
        mask[cells] = True
        return mask.reshape(ny, nx)

    # ----- xarray -------------------------------------------------------------------------

    def to_xarray(self) -> Any:
        """The gridded fields as an ``xarray.Dataset`` with CF attributes, named as in
        ``planner-view.nc``: ``seabed_depth`` and ``cell_class`` (``flag_values``,
        ``flag_meanings``) on the mission grid's ``lat``, ``lon``; ``prior``,
        ``uncertainty`` and ``sampling_value`` on ``(time, depth, lat, lon)`` (``time`` in
        seconds since ``start_utc``, CF units so that ``xr.decode_cf`` makes it datetimes);
        gridded currents as ``u``, ``v`` (m s-1) on the same dimensions. A field whose axis
        differs from the one of that name already in the dataset gets its own
        (``lat_field``, ``time_uncertainty``, ``depth_currents``, …). Needs xarray."""
        try:
            import xarray as xr
        except ImportError as e:
            raise ImportError(
                "PlannerView.to_xarray() needs xarray: pip install xarray (or pip install 'glider_range[xarray]')"
            ) from e
        np = _np()
        epoch = self.start_utc.replace("T", " ").replace("Z", "")
        kinds = {
            "time": {"standard_name": "time", "units": f"seconds since {epoch}", "calendar": "standard", "axis": "T"},
            "depth": {"standard_name": "depth", "units": "m", "positive": "down", "axis": "Z"},
            "lat": {"standard_name": "latitude", "units": "degrees_north", "axis": "Y"},
            "lon": {"standard_name": "longitude", "units": "degrees_east", "axis": "X"},
        }
        coords: dict[str, Any] = {}

        def axis(kind: str, values: Any, *alternatives: str) -> str:
            """The dimension holding ``values``: ``kind`` or the first free alternative."""
            for name in (kind, *alternatives):
                if name not in coords:
                    coords[name] = (name, values, kinds[kind])
                    return name
                if np.array_equal(coords[name][1], values):
                    return name
            raise ValueError(f"no free name for a {kind} axis")  # pragma: no cover

        lat, lon = axis("lat", self.lat), axis("lon", self.lon)
        data: dict[str, Any] = {
            "seabed_depth": ((lat, lon), self.seabed_depth, {
                "standard_name": "sea_floor_depth_below_sea_surface", "units": "m", "positive": "down",
                "long_name": "seabed depth of the mission grid (negative on land)"}),
            "cell_class": ((lat, lon), self.cell_class.astype(np.int8), {
                "long_name": "class of each mission-grid node",
                "flag_values": np.arange(len(CELL_CLASSES), dtype=np.int8),
                "flag_meanings": " ".join(CELL_CLASSES)}),
        }
        long_names = {"prior": "planner prior", "uncertainty": "prior uncertainty (standard deviation)", "sampling_value": "sampling value"}
        for name, long_name in long_names.items():
            f = self.field(name)
            dims = (axis("time", f.time_s, f"time_{name}"), axis("depth", f.depth_m, f"depth_{name}"),
                    axis("lat", f.lat, "lat_field", f"lat_field_{name}"), axis("lon", f.lon, "lon_field", f"lon_field_{name}"))
            data[name] = (dims, f.values, {"long_name": long_name, "units": f.units})
        c = self.currents
        if c.gridded:
            dims = (axis("time", c.time_s, "time_currents"), axis("depth", c.depth_m, "depth_currents"),
                    axis("lat", c.lat, "lat_currents"), axis("lon", c.lon, "lon_currents"))
            data["u"] = (dims, c.u, {"standard_name": "eastward_sea_water_velocity", "units": "m s-1"})
            data["v"] = (dims, c.v, {"standard_name": "northward_sea_water_velocity", "units": "m s-1"})
        attrs = {
            "Conventions": "CF-1.8",
            "title": "glider-range sealed planner view: gridded fields",
            "planner_view_format": self["format"],
            "planner_view_digest": self.digest,
            "start_utc": self.start_utc,
            "horizon_s": self.horizon_s,
            "variable": self.variable,
            "variable_units": self.units,
            "currents_mode": c.mode,
            "source": "glider_range.PlannerView.to_xarray; the JSON planner view is the view of record",
        }
        if c.mode == "analytic":
            attrs["currents_field"] = json.dumps(c.field, sort_keys=True)
        return xr.Dataset(data_vars=data, coords=coords, attrs=attrs)
