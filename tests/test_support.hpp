// Helpers shared by the tests that run the command line.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace test_support {

struct Result {
  int code;            // exit code, -1 when killed
  std::string output;  // stdout and stderr
};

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
