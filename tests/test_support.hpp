// Helpers shared by the tests that run the command line.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace test_support {

struct Result {
  int code;            // exit code, -1 when killed
  std::string output;  // stdout and stderr
};

// The scene JSON of Enright's test shape: a sphere of radius 0.15 at `center` in the unit cube,
// at spacing h, moved by `motion`, for `frames` frames.
inline nlohmann::json sphere_in_unit_cube(double h, const nlohmann::json& motion,
                                          std::array<double, 3> center = {0.35, 0.35, 0.35},
                                          int frames = 20) {
  return {{"name", "test"},
          {"spacing", h},
          {"domain", {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}}},
          {"frames", frames},
          {"objects",
           {{{"shape", "sphere"},
             {"radius", 0.15},
             {"material", 1},
             {"transform", {{"translate", center}}}}}},
          {"motion", motion}};
}

// Runs a shell command, capturing stdout and stderr.
inline Result run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Runs the ddmesh executable with `args`.
inline Result run(const std::string& args) {
  return run_command(std::string(DDMESH_EXE) + " " + args);
}

// A new, empty folder under the system's temporary folder, named after the test process too,
// so that two test runs at once (two clones, say) do not share it.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("ddmesh_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace test_support
