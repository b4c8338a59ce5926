#!/usr/bin/env bash
# Set-up, build, then run the demo scene: two spheres of one material driven through each
# other, which merge into one body and tear apart again (200 frames, about 20 s on 2 cores),
# its PLY frames, PNG pictures, a contact sheet and an MP4 (with ffmpeg).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
out=out/demo
build/ddmesh run demo --out "$out" --force --threads "$(nproc)" --format ply,png "$@"
build/ddmesh movie "$out"
pieces=$(grep -o '"components":[0-9]*' "$out/metrics.jsonl" | cut -d: -f2 | tr -d '\n')
echo "surface pieces of the spheres' material, frame by frame: $pieces"
cat <<MSG

The demo is in $out/:
  frames/frame_00000.ply ...  every frame's surfaces (vertex colors, a material per vertex)
  png/frame_00000.png ...     the pictures; contact_sheet.png; movie.mp4 (when ffmpeg is there)
  metrics.jsonl, run.json     per-frame metrics (surface pieces, volume, timings), the settings
Open it in
  Blender:  build/ddmesh blender $out, then blender $out/scene.blend (apt-get install
            blender; add --render for Cycles pictures in $out/blender/)
  ParaView: File > Open, $out/frames/frame_..ply (ParaView plays the numbered files as one
            series); run with --format ply,vtu for the tetrahedra in $out/series.pvd
  MeshLab, Houdini: the PLY sequence; see docs/viewers.md
MSG
