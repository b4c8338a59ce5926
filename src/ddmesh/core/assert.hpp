// ddmesh: DDMESH_ASSERT, a check of an internal invariant (an index in range, a map that
// names a place), active in Debug builds and in the sanitizer and fuzzing builds (CMake option
// DDMESH_ASSERTIONS), compiled away in Release. A failure prints the condition and where, and
// aborts: it is a bug of ddmesh, never a user's input (inputs are checked with InputError).
#pragma once

#if !defined(NDEBUG) || defined(DDMESH_ASSERTIONS)
#include <cstdio>
#include <cstdlib>

namespace ddmesh::detail {
[[noreturn]] inline void assert_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: ddmesh internal error: DDMESH_ASSERT(%s) failed\n", file, line,
               condition);
  std::abort();
}
}  // namespace ddmesh::detail

#define DDMESH_ASSERT(condition) \
  ((condition) ? void(0) : ::ddmesh::detail::assert_failed(#condition, __FILE__, __LINE__))
#else
#define DDMESH_ASSERT(condition) void(0)
#endif
