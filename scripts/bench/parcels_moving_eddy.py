"""Parcels 4 on the moving-eddy workload of BENCHMARKS.md: N drifters for 24 h, RK4,
5-minute steps, in Parcels' own moving-eddy dataset (flat mesh, U/V every minute,
linear in time), extended from 7 h to 25 h. Prints particle-steps per second and
writes final positions as CSV (x_m,y_m) for comparison with glider-range.

Usage: python parcels_moving_eddy.py N OUT.csv
"""

import sys
import time

import numpy as np
import parcels
from parcels._core.particle import get_default_particle
from parcels._datasets.structured import generated


def dataset(hours: int):
    # Parcels' moving_eddy_dataset, whose time axis stops at 7 h, rebuilt over `hours`.
    ds = generated.moving_eddy_dataset(xdim=2, ydim=2)
    f, u0, ug = ds.attrs["f"], ds.attrs["u_0"], ds.attrs["u_g"]
    time_axis = np.arange(np.timedelta64(0, "s"), np.timedelta64(hours, "h"), np.timedelta64(1, "m"))
    seconds = time_axis / np.timedelta64(1, "s")
    u = (ug + (u0 - ug) * np.cos(f * seconds)).astype(np.float32)
    v = (-(u0 - ug) * np.sin(f * seconds)).astype(np.float32)
    shape = (len(time_axis), 1, 2, 2)
    ds = ds.isel(time=[0] * len(time_axis)).assign_coords(time=("time", time_axis, {"axis": "T"}))
    ds["U"] = (("time", "depth", "YG", "XG"), np.broadcast_to(u[:, None, None, None], shape).copy())
    ds["V"] = (("time", "depth", "YG", "XG"), np.broadcast_to(v[:, None, None, None], shape).copy())
    return ds


def main():
    n = int(sys.argv[1])
    out = sys.argv[2]
    fieldset = parcels.FieldSet.from_sgrid_conventions(dataset(25), mesh="flat")
    # Starts spread along x; the eddy carries every particle about 6 km east and 5 km
    # south at most, which keeps them inside Parcels' 25 km square.
    x0 = np.linspace(2000.0, 15000.0, n)
    y0 = np.full(n, 12500.0)
    # Double-precision positions, as glider-range keeps them.
    particle = get_default_particle(np.float64)
    pset = parcels.ParticleSet(fieldset, particle, x=x0, y=y0, z=np.zeros(n), t=np.zeros(n, dtype="timedelta64[s]"))
    start = time.perf_counter()
    pset.execute(parcels.kernels.AdvectionRK4, dt=np.timedelta64(300, "s"), runtime=np.timedelta64(24, "h"), verbose_progress=False)
    elapsed = time.perf_counter() - start
    steps = 288
    print(f"parcels {parcels.__version__}: {n} particles x {steps} steps in {elapsed:.3f} s = {n * steps / elapsed:.4g} particle-steps/s")
    np.savetxt(out, np.column_stack([pset.x, pset.y]), delimiter=",", header="x_m,y_m", comments="", fmt="%.17g")


if __name__ == "__main__":
    main()
