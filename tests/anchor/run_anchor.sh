#!/usr/bin/env bash
# The ctest `anchor_fenics_cylinder_bend` (label anchor; issue 26): the suite's elastic
# reference of the default cylinder against an independent FEniCSx solve at 30 and 60 degrees.
#   usage: run_anchor.sh EXPORTER OUT_DIR [H]
# Exit 77 (skipped) only when Debian's python3 cannot import dolfinx (scripts/install-deps.sh
# test installs it, with gmsh and scipy); otherwise compare.py's verdict.
set -euo pipefail
exporter=$1
out=$2
h=${3:-0.2}
here=$(cd "$(dirname "$0")" && pwd)
# Debian's interpreter: python3-dolfinx is installed for it, not for another python3 on PATH.
py=${CCM_ANCHOR_PYTHON:-/usr/bin/python3}
if ! "$py" -c "import dolfinx" 2>/dev/null; then
  echo "anchor: $py cannot import dolfinx (scripts/install-deps.sh test installs it); skipped"
  exit 77
fi
# With dolfinx there, a missing gmsh or scipy is a broken install, not a reason to skip.
"$py" -c "import gmsh, scipy"
mkdir -p "$out"
"$py" "$here/compare.py" --self-test
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
# FFCx's compiled forms go to the build tree, not the user's ~/.cache/fenics.
export XDG_CACHE_HOME="$out/cache"
"$exporter" "$out/suite.json" 0 30 60
"$py" "$here/fenics_cylinder_bend.py" --params "$out/suite.json" --out "$out/fenics.json" \
  --h "$h" --angles 0 30 60 --step 5
"$py" "$here/compare.py" --suite "$out/suite.json" --fenics "$out/fenics.json"
