// Input files: what is not a regular file, or is too large, is refused before it is read; YAML
// documents with repeated or composite keys are refused; messages never carry raw control bytes.
#include "common/input_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <sys/types.h>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/yaml_access.hpp"
#include "tests/support/scratch.hpp"

namespace hale {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = hale::testing::scratch_root() /
           ("hale_input_files_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

// The message of the InputError `f` throws; fails the test if it throws nothing or another type.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST_F(InputFiles, AFolderAFifoAndADeviceAreNotInputFiles) {
  const std::string fifo = (dir_ / "pipe").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO would block the reader forever, /dev/zero would be read without end.
  for (const std::string& path : {dir_.string(), fifo, std::string("/dev/zero")}) {
    const std::string yaml = input_error_of([&] { (void)load_yaml_file(path); });
    EXPECT_NE(yaml.find(path), std::string::npos) << yaml;
    EXPECT_NE(yaml.find("a regular file"), std::string::npos) << yaml;
    const std::string csv = input_error_of([&] { (void)read_csv(path); });
    EXPECT_NE(csv.find("a regular file"), std::string::npos) << csv;
  }
  const std::string missing = input_error_of([&] { (void)read_csv((dir_ / "none.csv").string()); });
  EXPECT_NE(missing.find("none.csv"), std::string::npos) << missing;
}

TEST_F(InputFiles, AFileBeyondTheLimitIsRefusedBeforeItIsRead) {
  const std::string path = write("big.csv", std::string(2000, 'x'));
  const std::string e = input_error_of([&] { (void)read_input_file(path, 1000); });
  EXPECT_NE(e.find("2000 bytes"), std::string::npos) << e;
  EXPECT_EQ(read_input_file(path, 2000).size(), 2000U);
}

TEST_F(InputFiles, ARecorderSeesEachReadWithADigestOfItsBytes) {
  const std::string a = write("a.yaml", "x: 1\n");
  InputRecorder outer;
  std::string first;
  {
    InputRecorder inner;
    (void)load_yaml_file(a);
    ASSERT_EQ(inner.files().size(), 1U);
    first = inner.files()[0].digest;
  }
  write("a.yaml", "x: 2\n");
  (void)load_yaml_file(a);
  ASSERT_EQ(outer.files().size(), 2U) << "the outer recorder saw both reads";
  EXPECT_EQ(outer.files()[0].digest, first);
  EXPECT_NE(outer.files()[1].digest, first) << "a changed byte changes the digest";
  // FNV-1a 64 of "a" (published test vector of the Fowler-Noll-Vo hash).
  EXPECT_EQ(content_digest("a"), "af63dc4c8601ec8c");
}

TEST_F(InputFiles, ARepeatedKeyIsRefusedAtItsLine) {
  const std::string path = write("dup.yaml", "mass:\n  mass_kg: 1\n  cg_m: 0\n  mass_kg: 2\n");
  const std::string e = input_error_of([&] { (void)load_yaml_file(path); });
  EXPECT_NE(e.find("mass.mass_kg"), std::string::npos) << e;
  EXPECT_NE(e.find(":4"), std::string::npos) << "the line of the second key: " << e;
  const std::string nested = write("dup2.yaml", "list:\n  - {a: 1, a: 2}\n");
  EXPECT_NE(input_error_of([&] { (void)load_yaml_file(nested); }).find("list.0.a"),
            std::string::npos);
}

TEST_F(InputFiles, AKeyThatIsAListOrMapIsRefused) {
  const std::string path = write("complex.yaml", "wing:\n  ? [a, b]\n  : 1\n");
  const std::string e = input_error_of([&] { (void)load_yaml_file(path); });
  EXPECT_NE(e.find("complex.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("plain keys"), std::string::npos) << e;
}

TEST_F(InputFiles, HugeNumbersAreRefusedAtTheirKey) {
  const YamlMap m(YAML::Load("a: 1e300\nb: [1, -2e13]\nc: 1e12\n"), "n.yaml");
  EXPECT_NE(input_error_of([&] { (void)m.number("a"); }).find("'a'"), std::string::npos);
  EXPECT_NE(input_error_of([&] { (void)m.numbers("b"); }).find("b.1"), std::string::npos);
  EXPECT_DOUBLE_EQ(m.number("c"), 1e12) << "the limit itself is accepted";
}

TEST_F(InputFiles, ControlBytesInAMessageArePrintedEscaped) {
  const InputError e("f.yaml", "key", std::string("a\x1b[2J\x01\xff") + "\xc2\xb0", "text");
  const std::string m = e.what();
  EXPECT_EQ(m.find('\x1b'), std::string::npos) << "no escape sequence reaches the terminal";
  EXPECT_NE(m.find("a\\x1b[2J\\x01\\xff"), std::string::npos) << m;
  EXPECT_NE(m.find("\xc2\xb0"), std::string::npos) << "valid UTF-8 (a degree sign) stays: " << m;
}

TEST_F(InputFiles, ACsvTableRefusesUnknownColumnsAndValuesOutOfRange) {
  const std::string path = write("t.csv", "a,b,extra\n1,2,3\n4,50,6\n");
  const CsvTable t = read_csv(path);
  const std::string cols = input_error_of([&] { t.allow_only(path, {"a", "b"}); });
  EXPECT_NE(cols.find("extra"), std::string::npos) << cols;
  const std::string range = input_error_of([&] { (void)t.col_in("b", path, 0.0, 10.0); });
  EXPECT_NE(range.find("data row 2"), std::string::npos) << range;
  EXPECT_NE(range.find("[0, 10]"), std::string::npos) << range;
  EXPECT_EQ(t.col_in("a", path, 1.0, 4.0).size(), 2);
}

}  // namespace
}  // namespace hale
