// ddmesh: how much of the process's memory is resident.
#pragma once

#include <cstddef>

namespace ddmesh {

// The process's resident set and its high-water mark (Linux: /proc/self/status), in bytes; 0
// where they cannot be read.
size_t resident_bytes();
size_t peak_resident_bytes();
// The machine's physical memory, in bytes (sysconf); 0 where it cannot be read.
size_t physical_bytes();
// Starts a new high-water mark at the current resident set (Linux: /proc/self/clear_refs).
void reset_peak_resident_bytes();

}  // namespace ddmesh
