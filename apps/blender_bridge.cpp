#include "blender_bridge.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "ddmesh/core/error.hpp"

namespace ddmesh_cli {

namespace fs = std::filesystem;

namespace {

// The path of `program` on the PATH, "" when it is not there.
std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (size_t start = 0; start <= dirs.size();) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / program;
    if (end > start && access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate))
      return candidate.string();
    start = end + 1;
  }
  return "";
}

// scripts/blender_import.py: installed next to the program, or in the source tree.
std::string import_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/ddmesh/blender_import.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  if (fs::exists(DDMESH_BLENDER_SCRIPT, ec)) return DDMESH_BLENDER_SCRIPT;
  throw std::runtime_error("blender_import.py is neither in " +
                           (exe.parent_path().parent_path() / "share/ddmesh").string() +
                           " nor in " + fs::path(DDMESH_BLENDER_SCRIPT).parent_path().string());
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// What is wrong with DIR as a run folder to import, or "" when nothing is.
std::string diagnose_run_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return dir.string() + ": no such folder";
  const fs::path run_json = dir / "run.json";
  if (!fs::is_regular_file(run_json, ec)) return dir.string() + ": not a ddmesh run (no run.json)";
  const auto run = nlohmann::json::parse(std::ifstream(run_json), nullptr, false);
  if (run.is_discarded() || !run.is_object() || !run.contains("scene"))
    return run_json.string() + ": not a ddmesh run.json";
  for (const auto& e : fs::directory_iterator(dir / "frames", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) == 0 && e.path().extension() == ".ply") return "";
  }
  return dir.string() + ": no PLY frames in frames/ (run with --format ply, the default)";
}

}  // namespace

int blender(const BlenderOptions& o) {
  if (const std::string why = diagnose_run_folder(o.dir); !why.empty())
    throw ddmesh::InputError(why);
  if (!o.frames.empty() && !o.render)
    throw ddmesh::InputError("--frames chooses the frames to render: add --render");
  const std::string blender = find_on_path("blender");
  if (blender.empty())
    throw ddmesh::InputError(
        "Blender is not installed, or not on the PATH (apt-get install blender)");
  std::string command = shell_quote(blender) + " -b --factory-startup -noaudio -P " +
                        shell_quote(import_script()) + " -- " + shell_quote(o.dir) + " --samples " +
                        std::to_string(o.samples) + " --percent " + std::to_string(o.percent) +
                        (o.render ? " --render" : "");
  for (size_t k = 0; k < o.frames.size(); ++k)
    command += (k == 0 ? " --frames " : ",") + std::to_string(o.frames[k]);
  command += " 2>&1";
  // Blender's own lines (its banner, each render sample) are kept back, the script's shown;
  // the last of Blender's come out when it fails.
  FILE* out = popen(command.c_str(), "r");
  if (!out) throw std::runtime_error("cannot start " + blender);
  const std::string prefix = "blender_import: ", error_prefix = prefix + "error: ";
  std::deque<std::string> tail;
  std::string error;
  char buffer[4096];
  for (std::string line; std::fgets(buffer, sizeof buffer, out);) {
    line += buffer;
    if (line.back() != '\n') continue;
    if (line.rfind(error_prefix, 0) == 0) {
      error = line.substr(error_prefix.size(), line.size() - error_prefix.size() - 1);
    } else if (line.rfind(prefix, 0) == 0) {
      std::fputs(line.c_str() + prefix.size(), stdout);
      std::fflush(stdout);
    } else {
      tail.push_back(line);
      if (tail.size() > 30) tail.pop_front();
    }
    line.clear();
  }
  const int status = pclose(out);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (code == 2 && !error.empty()) throw ddmesh::InputError(error);
  if (code != 0) {
    for (const std::string& line : tail) std::fputs(line.c_str(), stderr);
    throw std::runtime_error("Blender failed (exit code " + std::to_string(code) + "): " + command);
  }
  return 0;
}

}  // namespace ddmesh_cli
