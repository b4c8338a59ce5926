#!/usr/bin/env bash
# Runs every built-in scene with two ddmesh programs and compares what they write: every frame
# file (PLY, OBJ, VTU, PNG, series.pvd) byte for byte, metrics.jsonl and run.json but for
# their timings and memory. For changes that must not change any output.
#   scripts/same_outputs.sh OLD_DDMESH NEW_DDMESH [FRAMES (5)] [THREADS (2)] [SCENE ...]
# IGNORE_KEYS="key ..." leaves more metrics keys out (say remesh_mode cells_kept
# remesh_fallback, for a change of when the remesh is local).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 OLD_DDMESH NEW_DDMESH [FRAMES] [THREADS] [SCENE ...]" >&2; exit 2; }
old=$(realpath "$1") new=$(realpath "$2") frames=${3:-5} threads=${4:-2}
shift $(( $# < 4 ? $# : 4 ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || mapfile -t scenes < <("$new" scenes | awk '{print $1}')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# metrics.jsonl and run.json without what a run measures of its machine.
strip() {
  /usr/bin/python3 - "$1" <<'PY'
import json, os, sys
ignored = {"timings_s", "remesh_parts_s", "resident_bytes", "seconds", "relabel_share_of_frame",
           "relabel_share_of_steps", "out", "ddmesh_version", *os.environ.get("IGNORE_KEYS", "").split()}
def drop(j):
    if isinstance(j, dict):
        return {k: drop(v) for k, v in j.items() if k not in ignored}
    return [drop(v) for v in j] if isinstance(j, list) else j
path = sys.argv[1]
text = open(path).read()
lines = text.splitlines() if path.endswith(".jsonl") else [text]
for line in lines:
    print(json.dumps(drop(json.loads(line)), sort_keys=True))
PY
}
failed=0
for scene in "${scenes[@]}"; do
  for side in old new; do
    exe=$old; [ $side = new ] && exe=$new
    (cd "$(dirname "$0")/.." && "$exe" run "$scene" --frames "$frames" --threads "$threads" \
      --format ply,obj,vtu,png --checkpoint-every 0 --quiet --out "$work/$side/$scene" \
      >/dev/null 2>"$work/$side.$scene.err") || { echo "$scene: $side run failed"; cat "$work/$side.$scene.err"; failed=1; continue 2; }
  done
  differ=0
  for f in $(cd "$work/old/$scene" && find frames png series.pvd -type f 2>/dev/null | sort); do
    cmp -s "$work/old/$scene/$f" "$work/new/$scene/$f" || { echo "$scene: $f differs"; differ=1; }
  done
  [ "$(cd "$work/old/$scene" && find . -type f | sort)" = "$(cd "$work/new/$scene" && find . -type f | sort)" ] \
    || { echo "$scene: not the same files"; differ=1; }
  for f in metrics.jsonl run.json; do
    cmp -s <(strip "$work/old/$scene/$f") <(strip "$work/new/$scene/$f") \
      || { echo "$scene: $f differs"; differ=1; }
  done
  cmp -s "$work/old.$scene.err" "$work/new.$scene.err" || { echo "$scene: stderr differs"; differ=1; }
  files=$(cd "$work/old/$scene" && find . -type f | wc -l)
  [ $differ = 0 ] && echo "$scene: the same ($files files, $frames frames, $threads threads)"
  [ $differ = 0 ] || failed=1
done
exit $failed
