#!/usr/bin/env bash
# Set-up, build, then run the demo scene (a rotating, jittered torus beside a sphere).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/ddmesh run demo --out out/demo --force --threads "$(nproc)" "$@"
echo "Open out/demo/frames/frame_*.ply in Blender or MeshLab; metrics in out/demo/metrics.jsonl."
