#pragma once
// The folder under which the tests write their files: one per build tree, under the system's
// temporary folder, so that two build trees on one machine (a second checkout, a sanitizer build)
// running their suites at the same time never share a file. Each test names its own subfolder.
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

namespace hale::testing {

inline std::filesystem::path scratch_root() {
  std::ostringstream name;
  name << "hale-tests-" << std::hex << std::hash<std::string>{}(HALE_BINARY_DIR);
  const std::filesystem::path root = std::filesystem::temp_directory_path() / name.str();
  std::filesystem::create_directories(root);
  return root;
}

}  // namespace hale::testing
