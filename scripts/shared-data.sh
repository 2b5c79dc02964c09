# Sourced by the scripts that read data from the shared folder beside the project
# (DEVELOPERS.md). The same rule as the Rust tests' glider_testdata crate:
#   SHARED_DATA       $GLIDER_SHARED_DATA, else <repo>/../shared/data
#   SHARED_REFERENCE  $GLIDER_SHARED_REFERENCE, else <repo>/../shared/reference
#   corpus_path NAME  prints where the format-corpus file NAME (its path under
#                     ../shared/data) is: the committed copy under tests/data/formats (or
#                     tests/data/gom_etopo5.nc for bathymetry/gom_etopo5.nc), else the
#                     shared file; returns 1 when neither exists
#   corpus_names      prints the corpus names, one per oracle in tests/data/formats/oracle
#   shared_or_skip WHAT PATH...
#                     returns 0 when every PATH exists; otherwise prints
#                     "skipped: WHAT: needs PATH (...)" and returns 1, or exits 1 when
#                     GLIDER_REQUIRE_SHARED_DATA=1 (CI)
_repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SHARED_DATA="${GLIDER_SHARED_DATA:-$_repo/../shared/data}"
SHARED_REFERENCE="${GLIDER_SHARED_REFERENCE:-$_repo/../shared/reference}"

corpus_path() {
  local name=$1
  if [ "$name" = bathymetry/gom_etopo5.nc ]; then
    echo "$_repo/tests/data/gom_etopo5.nc"
  elif [ -f "$_repo/tests/data/formats/$name" ]; then
    echo "$_repo/tests/data/formats/$name"
  elif [ -f "$SHARED_DATA/$name" ]; then
    echo "$SHARED_DATA/$name"
  else
    return 1
  fi
}

corpus_names() {
  local f
  for f in "$_repo"/tests/data/formats/oracle/*.nc.json "$_repo"/tests/data/formats/oracle/*.tif.gdalinfo.json; do
    f="${f##*/}"
    f="${f%.json}"
    f="${f%.gdalinfo}"
    echo "${f//__//}"
  done | sort
}

shared_or_skip() {
  local what=$1 p
  shift
  for p in "$@"; do
    [ -e "$p" ] && continue
    if [ "${GLIDER_REQUIRE_SHARED_DATA:-}" = 1 ]; then
      echo "$what: needs $p, which is missing, and GLIDER_REQUIRE_SHARED_DATA=1 forbids skipping" >&2
      exit 1
    fi
    echo "skipped: $what: needs $p (set GLIDER_SHARED_DATA / GLIDER_SHARED_REFERENCE)" >&2
    return 1
  done
}
