// ddmesh's programs: how the process's heap treats the large arrays of each frame.
#pragma once

namespace ddmesh {

// Every frame allocates and frees arrays of tens of megabytes (cells, neighbors, the cavity's
// places). glibc serves blocks above its mmap threshold (at most 32 MB by default) with fresh
// mmaps and hands freed heap memory back to the system, so each frame pays a page fault for
// every page it writes, which on a virtual machine is a large part of a local update (bench
// remesh, cube_weathering at 2.65 M cells: the splice 0.29 -> 0.05 s). This serves large
// blocks from the heap and keeps freed memory for the next frame's arrays; the resident memory
// is then the peak's. For programs (the CLI, the benchmarks), not for a library's host
// process. Returns false where the C library refused a setting.
bool keep_freed_memory_for_reuse();

}  // namespace ddmesh
