#!/usr/bin/env bash
# Builds ddmesh with AddressSanitizer, UndefinedBehaviorSanitizer and DDMESH_ASSERT into
# build-asan/ (Debug optimizations -O1) and runs the test suite under them; any report fails
# the run.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DDDMESH_SANITIZE=address,undefined \
  -DDDMESH_ASSERTIONS=ON >/dev/null
cmake --build build-asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0
# The local update's 20 frames of every built-in scene take over 10 minutes under ASan: the
# other LocalUpdate.* tests cover it here, and the whole suite runs it without sanitizers.
ctest --test-dir build-asan --output-on-failure -j 2 -E 'LocalUpdate.BuiltinScenes' "$@"
