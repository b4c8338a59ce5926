#!/usr/bin/env bash
# Builds the tests with ThreadSanitizer into build-tsan/ (clang, -O1) and runs the parallel
# tests under it: every locator on 1, 2 and 4 threads, the local update's parallel search for
# changed cells, the surface step's and the repairs' chunked loops, and whole runs whose files
# must not depend on the thread count. LLVM's OpenMP runtime loads its Archer tool, which tells
# TSan about OpenMP's barriers and reductions; any race report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-tsan -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DDDMESH_SANITIZE=thread -DDDMESH_ASSERTIONS=ON \
  >/dev/null
cmake --build build-tsan --target ddmesh_tests
archer="$(dirname "$(dirname "$(clang++ -print-resource-dir)")")/libarcher.so"
[ -f "$archer" ] || { echo "tsan.sh: no $archer (scripts/setup.sh --fuzz installs libomp-dev)" >&2; exit 2; }
export OMP_TOOL_LIBRARIES="$archer"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp \
  external_symbolizer_path=$PWD/scripts/tsan/llvm-symbolizer"
build-tsan/tests/ddmesh_tests \
  --gtest_filter='Locators.*:Relabel.EveryLocatorGivesTheBruteForceLabelsOnAnyThreadCount:RegionGrid.*:Cli.OutputsDoNotDependOnThreadsOrLocator:LocalUpdate.ManyChunksOfCellsGiveTheSameCavityOnAnyThreadCount:SurfaceStages.*:VertexClasses.*:Chunked.*:Resampling.TheMerge*:Fans.*:BucketSort.*'
