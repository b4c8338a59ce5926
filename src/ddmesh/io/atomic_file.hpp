// ddmesh: files written whole or not at all: a temporary name, then a rename.
#pragma once

#include <string>
#include <string_view>

namespace ddmesh {

// Writes `content` to `path` through a temporary file in the same folder, checking every
// write, then renames it into place. Throws InputError naming the file on failure (a full
// disk, a folder that went away), leaving no temporary behind.
void write_file_atomic(const std::string& path, std::string_view content);

// Whether a file name is that of write_file_atomic's temporary ("NAME.tmp.PID"): one that a
// killed process leaves behind.
bool is_atomic_temporary(std::string_view filename);

// Appends one line (a '\n' is added) to `path`, checking the write; a failed write is
// cut off again, so the file keeps whole lines only.
void append_line(const std::string& path, std::string_view line);

}  // namespace ddmesh
