#include "ddmesh/run/output_folder.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "ddmesh/core/error.hpp"
#include "ddmesh/io/atomic_file.hpp"

namespace ddmesh {

namespace fs = std::filesystem;

void prepare_output_folder(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": exists and is not a folder");
    const bool empty = fs::is_empty(dir, ec);
    if (!empty && !fs::exists(dir / "run.json", ec))
      throw InputError(dir.string() +
                       ": folder is not empty and holds no ddmesh run; choose another --out");
    if (!empty && !force)
      throw InputError(dir.string() +
                       ": holds a previous ddmesh run; --force overwrites it, --resume goes on");
    for (const char* file : {"metrics.jsonl", "run.json", "series.pvd", kCheckpointFile})
      fs::remove(dir / file, ec);
    fs::remove_all(dir / "png", ec);
    fs::remove_all(dir / "frames", ec);
  }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw InputError(dir.string() + ": cannot create output folder: " + ec.message());
  // Probe that the folder is writable before the first frame is computed.
  const fs::path probe = dir / ".ddmesh_write_test";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw InputError(dir.string() + ": output folder is not writable");
  std::fclose(f);
  fs::remove(probe, ec);
}

std::string read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void check_resumable(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / "run.json", ec))
    throw InputError(dir.string() + ": holds no ddmesh run to resume");
  if (!fs::exists(dir / kCheckpointFile, ec))
    throw InputError((dir / kCheckpointFile).string() +
                     ": no checkpoint to resume from; run again with --force");
}

void remove_interrupted_writes(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& folder : {dir, dir / "frames", dir / "png"}) {
    if (!fs::is_directory(folder, ec)) continue;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.is_regular_file(ec) && is_atomic_temporary(e.path().filename().string()))
        stale.push_back(e.path());
    for (const fs::path& p : stale) fs::remove(p, ec);
  }
}

}  // namespace ddmesh
