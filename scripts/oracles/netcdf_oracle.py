"""Known answers for the NetCDF conformance tests, from netCDF4-python (netCDF-C).

For each file: its kind as `ncdump -k` names it, dimensions, and for every numeric
variable (all groups) the shape, CDL type, count of valid values after netCDF4-python's
automatic masking and scaling, min, max, mean, and 17 values at evenly spaced flat
indices (null where masked). Files netCDF-C cannot open are recorded with the error.

Run by scripts/regen-oracles.sh; the output is committed under tests/data/formats/oracle.
"""
import json
import math
import sys
import warnings

import netCDF4
import numpy as np

KINDS = {
    "NETCDF3_CLASSIC": "classic",
    "NETCDF3_64BIT_OFFSET": "64-bit offset",
    "NETCDF3_64BIT_DATA": "cdf5",
    "NETCDF4": "netCDF-4",
    "NETCDF4_CLASSIC": "netCDF-4 classic model",
}
CDL = {
    "i1": "byte", "u1": "ubyte", "i2": "short", "u2": "ushort", "i4": "int", "u4": "uint",
    "i8": "int64", "u8": "uint64", "f4": "float", "f8": "double",
}


def number(x):
    """JSON has no infinities or NaN; they are written as strings."""
    x = float(x)
    return x if np.isfinite(x) else str(x)


def walk(group, prefix, out_dims, out_vars):
    for name, d in group.dimensions.items():
        out_dims[prefix + name] = len(d)
    for name, v in group.variables.items():
        key = prefix + name
        dt = v.dtype
        code = getattr(dt, "str", "")[1:]
        if code not in CDL:
            out_vars[key] = {"shape": list(v.shape), "dtype": None}
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            data = v[...]
        # netCDF4-python's mask, plus NaN (never a value); infinities stay valid as they
        # do in netCDF-C.
        flat = np.ma.asarray(data, dtype="f8").ravel()
        flat = np.ma.masked_where(np.isnan(flat.filled(0.0)) | np.ma.getmaskarray(flat), flat)
        valid = int(flat.count())
        n = flat.size
        idx = sorted(set(int(round(i)) for i in np.linspace(0, n - 1, 17))) if n else []
        out_vars[key] = {
            "shape": list(v.shape),
            "dtype": CDL[code],
            "valid": valid,
            "min": number(flat.min()) if valid else None,
            "max": number(flat.max()) if valid else None,
            "mean": number(math.fsum(flat.compressed()) / valid) if valid else None,
            "samples": [[i, None if flat.mask is not np.ma.nomask and flat.mask[i] else number(flat.data[i])] for i in idx],
        }
    for name, g in group.groups.items():
        walk(g, prefix + name + "/", out_dims, out_vars)


def main(path, name):
    try:
        ds = netCDF4.Dataset(path)
    except Exception as e:  # netCDF-C's verdict is the answer
        json.dump({"file": name, "netcdf_c": "rejects", "error": str(e)}, sys.stdout, indent=1)
        return
    dims, vars_ = {}, {}
    try:
        walk(ds, "", dims, vars_)
        out = {"file": name, "netcdf_c": "opens", "format": KINDS[ds.file_format], "dimensions": dims, "variables": vars_}
    except Exception as e:
        out = {"file": name, "netcdf_c": "opens", "format": KINDS[ds.file_format], "error": str(e)}
    json.dump(out, sys.stdout, indent=1, sort_keys=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
