#!/usr/bin/env python3
"""Fails when a tracked file is byte-identical to a repository-origin file of the shared
folder beside the project (issue 14; DEVELOPERS.md).

Every file under the shared data folder ($GLIDER_SHARED_DATA, else ../shared/data) and
under ../shared/reference/gliderflight ($GLIDER_SHARED_REFERENCE) is repository-origin
(its PROVENANCE.md names it `owner/name @commit`), except the Debian-derived files the
project may commit (COMMITTABLE) and PROVENANCE, README and LICENSE texts. Each candidate
is hashed once (SHA-256), and only where its size equals a tracked file's size.
Without the shared folder it says so and passes, unless GLIDER_REQUIRE_SHARED_DATA=1.

Usage: scripts/check-no-shared-copies.py
"""
import fnmatch
import hashlib
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DATA = Path(os.environ.get("GLIDER_SHARED_DATA") or REPO.parent / "shared" / "data")
REFERENCE = Path(os.environ.get("GLIDER_SHARED_REFERENCE") or REPO.parent / "shared" / "reference")
# From ../shared/data/PROVENANCE.md: data from Debian packages and what is rewritten from it.
COMMITTABLE = [
    "bathymetry/gom_etopo5.nc",
    "bathymetry/gom_etopo5.tif",
    "coast/gulf_gshhg_h.geojson",
    "conformance/gom_etopo5_*.nc",
]
TEXTS = ("PROVENANCE", "README", "LICENSE")


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def repository_origin():
    """Repository-origin files of the shared folders, as (path, label)."""
    out = []
    for root, label, sub in ((DATA, "../shared/data", ""), (REFERENCE, "../shared/reference", "gliderflight")):
        base = root / sub
        for p in sorted(base.rglob("*")):
            if not p.is_file() or p.name.upper().startswith(TEXTS):
                continue
            rel = p.relative_to(root).as_posix()
            if root == DATA and any(fnmatch.fnmatchcase(rel, pat) for pat in COMMITTABLE):
                continue
            out.append((p, f"{label}/{rel}"))
    return out


def main():
    missing = [str(d) for d in (DATA, REFERENCE / "gliderflight") if not d.is_dir()]
    if missing:
        if os.environ.get("GLIDER_REQUIRE_SHARED_DATA") == "1":
            print(f"check-no-shared-copies: {', '.join(missing)} missing and GLIDER_REQUIRE_SHARED_DATA=1", file=sys.stderr)
            return 1
        print(f"skipped: check-no-shared-copies: needs {', '.join(missing)} (set GLIDER_SHARED_DATA / GLIDER_SHARED_REFERENCE)")
        return 0
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, check=True, capture_output=True).stdout
    tracked = {}
    for name in listed.decode().split("\0"):
        p = REPO / name
        if name and p.is_file() and not p.is_symlink():
            tracked.setdefault(p.stat().st_size, []).append(name)
    origin = repository_origin()
    by_hash = {}
    for p, label in origin:
        if p.stat().st_size in tracked:
            by_hash.setdefault(sha256(p), []).append(label)
    copies = []
    for size in {p.stat().st_size for p, _ in origin} & tracked.keys():
        for name in tracked[size]:
            for label in by_hash.get(sha256(REPO / name), []):
                copies.append((name, label))
    for name, label in sorted(copies):
        print(f"check-no-shared-copies: {name} is a copy of the repository-origin file {label}", file=sys.stderr)
    if copies:
        print("Remove them (git rm) and read them from the shared folder at test time (DEVELOPERS.md).", file=sys.stderr)
        return 1
    print(f"check-no-shared-copies: no tracked file equals any of {len(origin)} repository-origin files under {DATA} and {REFERENCE / 'gliderflight'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
