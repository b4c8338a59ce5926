#!/usr/bin/env bash
# `pip install .` into a fresh venv of Debian's Python (numpy from Debian: --system-site-
# packages), offline (--no-build-isolation --no-index, issue 28); then, from another folder,
# the installed module runs the quick start and says the project version `ddmesh --version`
# says.
#   python/tests/pip_install.sh SOURCE_DIR DDMESH_EXE
set -euo pipefail
src=$1 exe=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$tmp/venv"
"$tmp/venv/bin/pip" install --no-build-isolation --no-index -q "$src"
cd "$tmp"
"$tmp/venv/bin/python" - "$tmp/venv" "$("$exe" --version)" <<'PY'
import sys
import ddmesh
venv, version = sys.argv[1], sys.argv[2]
assert ddmesh.__file__.startswith(venv), f"imported {ddmesh.__file__}, not the venv's"
# The same project version; the commit is each build's (a program built before a commit says
# the commit before).
assert version.split(" (")[0] == "ddmesh " + ddmesh.__version__.split(" (")[0], (version, ddmesh.__version__)
sim = ddmesh.Simulation("two_spheres_collision", threads=2)
frames = [f.index for f in sim.run(frames=3)]
assert frames == [1, 2, 3], frames
assert sim.metrics()["materials"]["1"]["closed"]
print("pip install: ddmesh", ddmesh.__version__, "from", ddmesh.__file__)
PY
