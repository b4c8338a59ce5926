#include "heap.hpp"

#include <malloc.h>

namespace ddmesh {

bool keep_freed_memory_for_reuse() {
  constexpr int kLarge = 1 << 30;
  bool ok = mallopt(M_MMAP_THRESHOLD, kLarge) == 1;   // no mmap below 1 GiB
  ok = mallopt(M_TRIM_THRESHOLD, kLarge) == 1 && ok;  // keep up to 1 GiB freed at the top
  ok = mallopt(M_TOP_PAD, 64 << 20) == 1 && ok;       // grow the heap 64 MiB at a time
  return ok;
}

}  // namespace ddmesh
