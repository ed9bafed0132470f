#pragma once
// Runs the hale executable as a user would and captures its exit code and output.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>

#include "tests/support/scratch.hpp"

namespace hale::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline std::string hale_exe() {
  const char* exe = std::getenv("HALE_EXE");
  return exe != nullptr ? exe : std::string(HALE_BINARY_DIR) + "/bin/hale";
}

inline CliResult run_hale(const std::string& args) {
  CliResult r;
  const std::string cmd = hale_exe() + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string temp_dir(const std::string& name) {
  const auto p = hale::testing::scratch_root() / ("hale_cli_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

}  // namespace hale::testing
