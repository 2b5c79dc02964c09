"""The planner view as arrays, and the run's tables and bundle, against independent answers:
every array equals the view JSON's values taken by the rules of docs/planner-view.md (node
(i, j) of the mission grid is value ``j·nx + i``; a 4-D field's value (t, z, j, i) is
``((t·nz + z)·ny + j)·nx + i``), ``to_xarray()`` selects the same values by coordinate, the
view holds nothing named after the reference, the tables equal the CSV text read with the
csv module, and the bundle is a zip whose ``result.json`` carries the run's fingerprint.
NumPy, pandas and xarray stay optional: without them the view is a dict and the accessors
say what to install."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import glider_range as gr
from glider_range import PlannerView, tables

ROOT = Path(__file__).resolve().parents[2]


def nan_or(v: object) -> float:
    return math.nan if v is None else float(v)  # type: ignore[arg-type]


def same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))


@pytest.fixture(scope="module")
def text() -> str:
    return gr.episode("csf").planner_view()


@pytest.fixture(scope="module")
def raw(text: str) -> dict:
    return json.loads(text)


@pytest.fixture(scope="module")
def view(text: str) -> PlannerView:
    return PlannerView.from_json(text)


@pytest.fixture(scope="module")
def run() -> gr.Result:
    return gr.run("csf", planner="direct", seed=1, dive="fixed")


def edited(raw: dict, **fields: object) -> PlannerView:
    """The view with top-level fields replaced (a view the core could write for another episode)."""
    data = json.loads(json.dumps(raw))
    data.update(fields)
    return PlannerView.from_json(json.dumps(data))


def test_the_view_is_the_parsed_json_and_a_dict(text: str, raw: dict, view: PlannerView) -> None:
    assert isinstance(view, dict) and view == raw and json.loads(json.dumps(view)) == raw
    assert gr.planner_view("csf") == raw and gr.planner_view(gr.episode("csf"), dive="deep") == json.loads(
        gr.episode("csf").planner_view(dive="deep"))
    assert view.digest == raw["digest"] and view["format"] == "glider-range-planner-view/1"
    with pytest.raises(gr.InputError, match="not a planner view"):
        PlannerView.from_json(gr.episode("csf").to_json())
    with pytest.raises(gr.InputError, match="not JSON"):
        PlannerView.from_json("{")


def test_nothing_in_the_view_names_the_reference(text: str, view: PlannerView) -> None:
    assert "reference" not in view

    def keys(o: object) -> set[str]:
        if isinstance(o, dict):
            return set(o).union(*(keys(v) for v in o.values()))
        if isinstance(o, list):
            return set().union(*(keys(v) for v in o)) if o and isinstance(o[0], (dict, list)) else set()
        return set()

    every = keys(view)
    assert not {k for k in every if "reference" in k or "truth" in k or k == "environment"}, every
    assert "reference" not in text and not hasattr(view, "reference")
    ocean = gr.planner_view(gr.Episode.family("csf-eddy", 3))
    assert "reference" not in ocean and "reference" not in json.dumps(ocean)
    xr = pytest.importorskip("xarray")
    assert isinstance(view.to_xarray(), xr.Dataset) and not any("reference" in n for n in view.to_xarray().variables)


def test_the_mission_grid_axes_and_2d_fields_follow_the_row_major_rule(raw: dict, view: PlannerView) -> None:
    g = raw["bathymetry"]["depth_m"]["geometry"]
    nx, ny = g["lon"]["len"], g["lat"]["len"]
    assert view.shape == (ny, nx)
    assert view.lon.tolist() == [g["lon"]["start"] + i * g["lon"]["step"] for i in range(nx)]
    assert view.lat.tolist() == [g["lat"]["start"] + j * g["lat"]["step"] for j in range(ny)]
    values = raw["bathymetry"]["depth_m"]["values"]
    want = np.array([[nan_or(values[j * nx + i]) for i in range(nx)] for j in range(ny)])
    assert same(view.seabed_depth, want) and view.seabed_depth.dtype == np.float64
    assert view.cell_class.tolist() == [[raw["cell_class"][j * nx + i] for i in range(nx)] for j in range(ny)]
    for i, j in [(0, 0), (nx - 1, 0), (0, ny - 1), (17, 93), (nx - 1, ny - 1)]:
        k = view.cell_index(i, j)
        assert k == j * nx + i and view.cell_ij(k) == (i, j)
        assert view.seabed_depth[j, i] == nan_or(values[k]) or math.isnan(view.seabed_depth[j, i])
        assert view.cell_class[j, i] == raw["cell_class"][k]
    assert view.nearest_node(view.lon[17] + 0.3 * g["lon"]["step"], view.lat[93] - 0.3 * g["lat"]["step"]) == (17, 93)
    assert view.nearest_node(-200.0, 100.0) == (0, ny - 1)
    with pytest.raises(IndexError):
        view.cell_index(nx, 0)
    assert np.array_equal(view.ocean, view.cell_class == 0) and view.ocean.any() and not view.ocean.all()
    with pytest.raises(ValueError):
        view.seabed_depth[0, 0] = 1.0  # read-only: the view is of record


@pytest.mark.parametrize("name", ["prior", "uncertainty", "sampling_value"])
def test_the_4d_fields_are_time_depth_lat_lon(raw: dict, view: PlannerView, name: str) -> None:
    f = raw[name]["field"]
    a = f["axes"]
    nt, nz = len(a["time_s"]["values"]), len(a["depth_m"]["values"])
    ny, nx = a["geometry"]["lat"]["len"], a["geometry"]["lon"]["len"]
    field = getattr(view, name)
    assert field.shape == (nt, nz, ny, nx) and field.dims == ("time", "depth", "lat", "lon")
    assert field.time_s.tolist() == a["time_s"]["values"] and field.depth_m.tolist() == a["depth_m"]["values"]
    assert field.lon.tolist() == [a["geometry"]["lon"]["start"] + i * a["geometry"]["lon"]["step"] for i in range(nx)]
    want = np.empty((nt, nz, ny, nx))
    for t, z, j, i in np.ndindex(nt, nz, ny, nx):
        want[t, z, j, i] = nan_or(f["values"][((t * nz + z) * ny + j) * nx + i])
    assert same(field.values, want) and same(np.asarray(field), want)
    assert field.policy == raw[name]["policy"] and field.units == ("1" if name == "sampling_value" else raw["units"])
    assert nt > 1 and nz > 1  # the order is not tested on a degenerate axis


def test_the_currents_say_their_mode_and_are_arrays_when_gridded(raw: dict, view: PlannerView) -> None:
    c = view.currents
    f = raw["currents"]["field"]
    a = f["axes"]
    nt, nz = len(a["time_s"]["values"]), len(a["depth_m"]["values"])
    ny, nx = a["geometry"]["lat"]["len"], a["geometry"]["lon"]["len"]
    assert c.mode == "gridded" and c.gridded and c.u.shape == c.v.shape == (nt, nz, ny, nx)
    for t, z, j, i in [(0, 0, 0, 0), (nt - 1, 1, ny // 2, nx // 3), (1, nz - 1, ny - 1, nx - 1)]:
        k = ((t * nz + z) * ny + j) * nx + i
        assert c.u[t, z, j, i] == nan_or(f["u_mps"][k]) and c.v[t, z, j, i] == nan_or(f["v_mps"][k])
    assert c.policy == f["policy"] and c.time_s.tolist() == a["time_s"]["values"]
    off = edited(raw, currents={"mode": "off"}).currents
    assert off.mode == "off" and off.u is None and not off.gridded and "off" in repr(off)
    generator = {"generator": "uniform", "u_mps": 0.1, "v_mps": -0.05}
    analytic = edited(raw, currents={"mode": "analytic", "field": generator}).currents
    assert analytic.mode == "analytic" and analytic.generator == "uniform" and analytic.field == generator
    assert analytic.u is None and "uniform" in repr(analytic)


def test_the_mission_essentials_gliders_and_segments(raw: dict, view: PlannerView) -> None:
    g = raw["mission"]["fleet"][0]
    assert view.deployment == (g["deployment"]["lon_deg"], g["deployment"]["lat_deg"])
    assert view.recovery == (g["recovery"]["lon_deg"], g["recovery"]["lat_deg"])
    assert view.speed_mps == g["vehicle"]["speed_mps"] and view.horizon_s == raw["mission"]["clock"]["horizon_s"]
    assert view.start_utc == raw["mission"]["clock"]["start_utc"] and view.variable == raw["variable"]
    (glider,) = view.gliders
    assert glider.id == g["id"] and glider.preflight == raw["preflight"][0] and view.glider(g["id"]) == glider
    assert [s.cells.tolist() for s in view.segments] == [s["cells"] for s in raw["segments"]["segments"]]
    assert view.allowed(0) is None and view.allowed_mask(0).all()
    ny, nx = view.shape
    segments = dict(raw["segments"], allowed=[[0, 5, nx + 1]], targets=[{"name": "box", "at": {"lon_deg": -87.5, "lat_deg": 29.6}}])
    restricted = edited(raw, segments=segments)
    mask = restricted.allowed_mask(0)
    assert restricted.allowed(0).tolist() == [0, 5, nx + 1] and mask.sum() == 3 and mask[0, 0] and mask[0, 5] and mask[1, 1]
    assert [(t.name, t.at) for t in restricted.targets] == [("box", (-87.5, 29.6))]
    fleet = json.loads(json.dumps(raw["mission"]))
    fleet["fleet"].append(dict(fleet["fleet"][0], id="g2"))
    two = edited(raw, mission=fleet)
    with pytest.raises(ValueError, match="2 gliders"):
        two.deployment
    assert two.glider(1).id == two.glider("g2").id == "g2"


def test_to_xarray_selects_the_same_values_with_cf_attributes(raw: dict, view: PlannerView) -> None:
    xr = pytest.importorskip("xarray")
    ds = view.to_xarray()
    assert ds.attrs["Conventions"] == "CF-1.8" and ds.attrs["planner_view_digest"] == raw["digest"]
    nx = view.shape[1]
    j, i = 93, 17
    assert ds["seabed_depth"].sel(lat=view.lat[j], lon=view.lon[i]).item() == nan_or(raw["bathymetry"]["depth_m"]["values"][j * nx + i])
    assert ds["seabed_depth"].attrs["units"] == "m" and ds["seabed_depth"].attrs["positive"] == "down"
    assert ds["cell_class"].attrs["flag_meanings"].split() == list(gr.view.CELL_CLASSES)
    f = raw["prior"]["field"]
    a = f["axes"]
    nz, fy, fx = len(a["depth_m"]["values"]), a["geometry"]["lat"]["len"], a["geometry"]["lon"]["len"]
    t, z, j, i = 1, 3, 20, 11
    prior = ds["prior"]
    dims = prior.dims
    point = prior.sel({dims[0]: a["time_s"]["values"][t], dims[1]: a["depth_m"]["values"][z],
                       dims[2]: view.prior.lat[j], dims[3]: view.prior.lon[i]})
    assert point.item() == nan_or(f["values"][((t * nz + z) * fy + j) * fx + i])
    assert prior.attrs["units"] == raw["units"] and ds["sampling_value"].attrs["units"] == "1"
    assert ds[dims[0]].attrs["units"].startswith("seconds since 2024-06-01")
    assert str(xr.decode_cf(ds)[dims[0]].values[0]).startswith(raw["mission"]["clock"]["start_utc"][:19])
    u = ds["u"]
    assert same(u.values, view.currents.u) and u.attrs["standard_name"] == "eastward_sea_water_velocity"
    assert "u" not in edited(raw, currents={"mode": "off"}).to_xarray()


def csv_rows(r: gr.Result, name: str) -> tuple[list[str], list[list[str]]]:
    rows = list(csv.reader(io.StringIO(r.files()[name].decode())))
    return rows[0], rows[1:]


@pytest.mark.parametrize("table,file", [("trajectory", "track.csv"), ("observations", "observations.csv"), ("plan_track", "plan_track.csv")])
def test_tables_round_trip_the_csv_text(run: gr.Result, table: str, file: str) -> None:
    a = getattr(run, table)() if table != "plan_track" else run.table("plan_track")
    header, body = csv_rows(run, file)
    assert list(a.dtype.names) == header and len(a) == len(body) > 10
    for name in header:
        column = [r[header.index(name)] for r in body]
        kind = a.dtype[name].kind
        if name in ("waypoint", "leg", "qc_flag"):
            assert kind == "i" and a[name].tolist() == [int(v) for v in column]
        elif name == "in_shallow":
            assert kind == "b" and a[name].tolist() == [v == "true" for v in column]
        elif name in ("glider_id", "time_utc", "phase", "status", "qc"):
            assert kind == "U" and a[name].tolist() == column
        else:
            assert kind == "f" and same(a[name], np.array([float(v) if v else math.nan for v in column]))
    if table == "observations":
        assert len(a) == run.metrics["total_observations"] and set(a["qc_flag"].tolist()) <= {1, 4}


def test_tables_without_numpy_are_typed_rows(run: gr.Result, monkeypatch: pytest.MonkeyPatch) -> None:
    header, body = csv_rows(run, "observations.csv")
    monkeypatch.setitem(sys.modules, "numpy", None)
    rows = run.observations()
    assert isinstance(rows, list) and len(rows) == len(body) and list(rows[0]) == header
    assert rows[0]["qc_flag"] == int(body[0][header.index("qc_flag")]) and rows[0]["t_s"] == float(body[0][1])
    assert all(r["value"] is None for r, b in zip(rows, body) if b[header.index("value")] == "")


def test_pandas_frames(run: gr.Result) -> None:
    pd = pytest.importorskip("pandas")
    df = run.to_pandas()
    header, body = csv_rows(run, "track.csv")
    assert list(df.columns) == header and len(df) == len(body)
    assert df["t_s"].dtype == np.float64 and df["waypoint"].dtype == np.int64 and df["in_shallow"].dtype == bool
    assert isinstance(df["time_utc"].dtype, pd.DatetimeTZDtype) and df["time_utc"].iloc[0] == pd.Timestamp(body[0][2])
    assert df["glider_id"].dtype == "string" and (df["glider_id"] == "g1").all()
    obs = run.to_pandas("observations")
    assert len(obs) == run.metrics["total_observations"] and obs["qc_flag"].dtype == np.int64
    assert same(obs["value"].to_numpy(), run.observations()["value"])
    with pytest.raises(gr.InputError, match="no table"):
        run.to_pandas("nope")


def test_the_bundle_is_a_zip_with_the_runs_fingerprint(run: gr.Result, tmp_path: Path) -> None:
    data = run.bundle()
    assert data[:4] == b"PK\x03\x04" and data == run.bundle()
    z = zipfile.ZipFile(io.BytesIO(data))
    assert z.testzip() is None and z.namelist()[0] == "episode.json"
    assert json.loads(z.read("result.json"))["fingerprint"] == run.fingerprint
    assert z.read("track.csv") == run.files()["track.csv"]
    assert json.loads(z.read("episode.json")) == json.loads(run.episode.to_json())
    path = run.write_bundle(tmp_path / "out" / "run.zip")
    assert path.read_bytes() == data
    cli = os.environ.get("GLIDER_RANGE_CLI") or next(
        (str(p) for p in (ROOT / "target/debug/glider-range", ROOT / "target/release/glider-range") if p.exists()), None)
    if cli:  # the CLI's bundle of the same run, byte for byte
        subprocess.run([cli, "run", "--episode", "csf", "--planner", "direct", "--seed", "1", "--dive", "fixed",
                        "--out", str(tmp_path / "cli"), "--bundle", str(tmp_path / "cli.zip")], check=True, capture_output=True)
        assert (tmp_path / "cli.zip").read_bytes() == data


def test_without_numpy_xarray_or_pandas_the_accessors_say_what_to_install(raw: dict, run: gr.Result, monkeypatch: pytest.MonkeyPatch) -> None:
    fresh = PlannerView(json.loads(json.dumps(raw)))
    monkeypatch.setitem(sys.modules, "xarray", None)
    with pytest.raises(ImportError, match="pip install xarray"):
        fresh.to_xarray()
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        run.to_pandas()
    monkeypatch.setitem(sys.modules, "numpy", None)
    assert fresh["mission"]["clock"]["horizon_s"] == fresh.horizon_s and fresh.deployment == view_deployment(raw)
    with pytest.raises(ImportError, match="pip install numpy"):
        fresh.seabed_depth
    assert tables.rows("a,qc_flag\n1.5,4\n,1\n") == [{"a": 1.5, "qc_flag": 4}, {"a": None, "qc_flag": 1}]


def view_deployment(raw: dict) -> tuple[float, float]:
    d = raw["mission"]["fleet"][0]["deployment"]
    return (d["lon_deg"], d["lat_deg"])
