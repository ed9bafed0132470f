#pragma once
// A benchmark's scratch folder: one per process under the system's temporary folder, so that two
// benchmark programs running at the same time (two build trees, a benchmark beside the test
// suite) never share a file; removed with everything in it when the program ends.
#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>

namespace hale::bench {

inline std::filesystem::path scratch_dir(const std::string& name) {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("hale-bench-" + std::to_string(::getpid()));
    Root() { std::filesystem::create_directories(path); }
    Root(const Root&) = delete;
    Root& operator=(const Root&) = delete;
    ~Root() {
      std::error_code ignored;  // a folder that cannot be removed is left behind, not an error
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Root root;
  return root.path / name;
}

}  // namespace hale::bench
