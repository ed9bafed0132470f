#pragma once
// The folder under which a test writes its files: one per build tree and test, under the
// system's temporary folder, so that two build trees on one machine (a second checkout, a
// sanitizer build) running their suites at the same time, and two tests of one program that
// ctest runs at the same time, never share a file. Each test names its own subfolders in it.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

namespace hale::testing {

inline std::filesystem::path scratch_root() {
  std::ostringstream name;
  name << "hale-tests-" << std::hex << std::hash<std::string>{}(HALE_BINARY_DIR);
  std::filesystem::path root = std::filesystem::temp_directory_path() / name.str();
  // Outside a test (a static initialiser) the build tree's folder itself.
  if (const auto* test = ::testing::UnitTest::GetInstance()->current_test_info(); test != nullptr)
    root /= std::string(test->test_suite_name()) + "." + test->name();
  std::filesystem::create_directories(root);
  return root;
}

}  // namespace hale::testing
