#!/usr/bin/env bash
# Installs what ddmesh needs to build and test, with apt. Idempotent; quick when all is there.
#   --data  also what the tests read with: CGAL's sample meshes (Debian's libcgal-demo, a few
#           extracted into data/), VTK's Python reader (python3-vtk9), python3-matplotlib
#           for scripts/report.py, and ffmpeg for `ddmesh movie`'s MP4
#   --bench also what the comparison benchmarks need: OpenVDB (libopenvdb-dev), for
#           ddmesh_vs_openvdb
#   --fuzz  clang, its OpenMP and llvm-symbolizer, for the libFuzzer targets and sanitizers
#   --blender  Blender (Debian 12: 3.4), for `ddmesh blender` and its tests
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev libpng-dev
  pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-meshio
  python3-dev python3-setuptools python3-venv python3-pip
)
data=0
for arg in "$@"; do
  case "$arg" in
    --data) data=1; packages+=(libcgal-demo python3-vtk9 python3-matplotlib ffmpeg) ;;
    --bench) packages+=(libopenvdb-dev python3-openvdb) ;;
    --fuzz) packages+=(clang libomp-dev llvm) ;;
    --blender) packages+=(blender) ;;
    *) echo "setup.sh: unknown option $arg (known: --data, --bench, --fuzz, --blender)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
if [ "$data" = 1 ]; then
  meshes=(cow elephant fandisk knot1 anchor rotor)
  mkdir -p data
  for m in "${meshes[@]}"; do
    [ -f "data/$m.off" ] && continue
    tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O "data/meshes/$m.off" > "data/$m.off.tmp"
    mv "data/$m.off.tmp" "data/$m.off"
  done
  echo "setup: CGAL sample meshes in data/: ${meshes[*]}"
fi
