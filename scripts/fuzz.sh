#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer and UBSan on) into build-fuzz/ and
# runs each for SECONDS (default 60) from its committed corpus in fuzz/corpus/. A crash, a
# leak or a sanitizer report fails the run; libFuzzer leaves the input as build-fuzz/crash-*
# (make it a regression test, and add it to the corpus).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DDDMESH_TESTS=OFF -DDDMESH_FUZZ=ON -DDDMESH_ASSERTIONS=ON \
  -DDDMESH_SANITIZE=fuzzer-no-link,address,undefined >/dev/null
cmake --build build-fuzz --target fuzz_scene fuzz_mesh
for target in scene mesh; do
  work="build-fuzz/corpus_$target"
  mkdir -p "$work"
  echo "fuzz_$target: $seconds s"
  (cd build-fuzz && "./fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -print_final_stats=1 "corpus_$target" "../fuzz/corpus/$target" 2>&1 | tail -12)
done
