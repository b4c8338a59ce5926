#include "ddmesh/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "ddmesh/core/error.hpp"

namespace ddmesh {

namespace {

// A file that cannot be written (no folder, no permission, a full disk) is the user's to
// fix: an InputError, exit code 2.
[[noreturn]] void fail(const std::string& path, const char* what) {
  throw InputError(path + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail(path, "cannot create");
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = std::fflush(f) == 0;
  const int saved = errno;
  if (std::fclose(f) != 0 || !written || !flushed) {
    errno = saved ? saved : errno;
    std::remove(tmp.c_str());
    fail(path, "write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    errno = e;
    fail(path, "cannot rename into place");
  }
}

void append_line(const std::string& path, std::string_view line) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) fail(path, "cannot open for appending");
  const long before = std::fseek(f, 0, SEEK_END) == 0 ? std::ftell(f) : -1;
  const bool ok = before >= 0 && std::fwrite(line.data(), 1, line.size(), f) == line.size() &&
                  std::fputc('\n', f) != EOF && std::fflush(f) == 0;
  const int saved = errno;
  if (std::fclose(f) != 0 || !ok) {
    // Cut off the part of the line that was written, so that every line stays whole.
    if (before >= 0) (void)!truncate(path.c_str(), before);
    errno = saved ? saved : errno;
    fail(path, "write failed");
  }
}

bool is_atomic_temporary(std::string_view filename) {
  const size_t at = filename.rfind(".tmp.");
  if (at == std::string_view::npos || at == 0 || at + 5 == filename.size()) return false;
  for (char c : filename.substr(at + 5))
    if (c < '0' || c > '9') return false;
  return true;
}

}  // namespace ddmesh
