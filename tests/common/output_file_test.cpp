// Output paths: every writer goes through a temporary file renamed into place, so a path that
// exists and is not a regular file (directory, FIFO, device, symbolic link) must be refused before
// anything is written, and a failed write must leave no PATH.tmp behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/mat_io.hpp"
#include "tests/support/scratch.hpp"

namespace hale {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = hale::testing::scratch_root() / ("hale_output_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `write` on `path` and expects an InputError that names what is there.
template <class Write>
void expect_refused(const fs::path& path, const std::string& kind, Write write) {
  try {
    write(path.string());
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(kind), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(path.string() + ".tmp")))
      << "stray " << path << ".tmp";
}

TEST(OutputFile, NonRegularPathsAreRefusedAndLeftAsTheyWere) {
  const fs::path d = fresh_dir("kinds");
  const auto text = [](const std::string& p) { write_text_file(p, "x\n"); };
  const auto mat = [](const std::string& p) {
    MatContents c;
    c.arrays["a"] = MatArray{{1, 1}, {1.0}};
    write_mat_file(p, c);
  };
  fs::create_directories(d / "folder");
  expect_refused(d / "folder", "a directory", text);
  expect_refused(d / "folder", "a directory", mat);
  EXPECT_TRUE(fs::is_directory(d / "folder"));
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  expect_refused(d / "fifo", "a FIFO", text);
  EXPECT_TRUE(fs::is_fifo(d / "fifo"));
  fs::create_symlink(d / "elsewhere" / "target", d / "link");  // dangling
  expect_refused(d / "link", "a symbolic link", text);
  expect_refused(d / "link", "a symbolic link", mat);
  EXPECT_FALSE(fs::exists(d / "elsewhere"));
  // Devices take the same path as FIFOs (not tried here: a regression run as root would replace
  // the system's device node).
}

TEST(OutputFile, FailedWritesLeaveNoTemporaryFile) {
  const fs::path d = fresh_dir("failed");
  EXPECT_THROW(write_text_file((d / "missing" / "f.csv").string(), "x"), InputError);
  EXPECT_FALSE(fs::exists(d / "missing"));
  // A leftover PATH.tmp that is a folder is refused too (rename would fail after the work).
  fs::create_directories(d / "out.csv.tmp");
  EXPECT_THROW(write_csv_file((d / "out.csv").string(), {"a"}, Eigen::MatrixXd::Zero(1, 1)),
               InputError);
  EXPECT_FALSE(fs::exists(d / "out.csv"));
  // A regular file is replaced, and nothing else remains.
  write_text_file((d / "ok.txt").string(), "one\n");
  write_text_file((d / "ok.txt").string(), "two\n");
  std::ifstream in(d / "ok.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "two");
  EXPECT_FALSE(fs::exists(d / "ok.txt.tmp"));
  EXPECT_THROW(write_text_file("", "x"), InputError);
}

}  // namespace
}  // namespace hale
