// The MATLAB v5 reader of common/mat_io.hpp (read_mat_file) on files it did not write:
// - files written by matio here in the test (uncompressed and zlib-compressed doubles of rank 2
//   and 3, a double stored as bytes the way MATLAB saves integer-valued doubles, a char matrix, a
//   cell of strings, integer, single and logical arrays, a v7.3 HDF5 file); a compressed cell of
//   strings from matio is refused today (DISABLED_ReadsACompressedCellOfStringsWrittenByMatio);
// - files written by SciPy (scipy.io.savemat), committed in tests/common/data/ with the script
//   that made them (make_mat_fixtures.py; CI may have no SciPy): the doubles, defined there by
//   exact IEEE formulas that this test recomputes, must come back bit for bit (signed zero,
//   subnormal, extremes, inf and nan included), SciPy's 1-D arrays as 1 x n rows, its char
//   matrices and object arrays as string lists.
// SciPy saves a Python integer such as nw as int64 (read as a double) and a dict as a struct
// (not read, listed in `skipped`).
#include <gtest/gtest.h>
#include <matio.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/mat_io.hpp"
#include "tests/support/scratch.hpp"

namespace hale {
namespace {
namespace fs = std::filesystem;

std::string fixture(const std::string& name) {
  return std::string(HALE_SOURCE_DIR) + "/tests/common/data/" + name;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = hale::testing::scratch_root() / ("hale_mat_reader_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// As a_value() in make_mat_fixtures.py: the same operations in the same order.
double a_value(int i, int j, int k) {
  return (static_cast<double>(i + 1) - 2.5 * static_cast<double>(j + 1) +
          7.0 * static_cast<double>(k + 1)) /
         3.0;
}

// The InputError of read_mat_file(path), which must name the file and `variable`.
std::string refusal(const std::string& path, const std::string& variable) {
  try {
    (void)read_mat_file(path);
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(variable), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

// ---- files written by matio -----------------------------------------------------------------

class MatioFile {
 public:
  explicit MatioFile(const fs::path& path, mat_ft version = MAT_FT_MAT5)
      : mat_(Mat_CreateVer(path.c_str(), nullptr, version)) {}
  ~MatioFile() { close(); }
  MatioFile(const MatioFile&) = delete;
  MatioFile& operator=(const MatioFile&) = delete;
  [[nodiscard]] bool ok() const { return mat_ != nullptr; }
  void write(matvar_t* v, matio_compression compression = MAT_COMPRESSION_NONE) {
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(Mat_VarWrite(mat_, v, compression), 0);
    Mat_VarFree(v);
  }
  void close() {
    if (mat_ != nullptr) Mat_Close(mat_);
    mat_ = nullptr;
  }

 private:
  mat_t* mat_;
};

// A 1 x n cell of char row vectors (MATLAB cellstr), as matio builds it.
matvar_t* cell_of_strings(const char* name, const std::vector<std::string>& strings) {
  std::size_t cell_dims[2] = {1, strings.size()};
  matvar_t* cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, cell_dims, nullptr, 0);
  for (std::size_t i = 0; i < strings.size(); ++i) {
    std::size_t sd[2] = {1, strings[i].size()};
    // Copied (flag 0) into a cell element that the cell owns.
    Mat_VarSetCell(cell, static_cast<int>(i),
                   Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, sd,
                                 const_cast<char*>(strings[i].data()), 0));
  }
  return cell;
}

TEST(MatReader, ReadsDoublesAndStringsWrittenByMatio) {
  const fs::path p = fresh_dir("matio") / "m.mat";
  std::vector<double> cube(2 * 3 * 4);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i)
        cube[static_cast<std::size_t>(i + 2 * j + 6 * k)] = a_value(i, j, k);
  std::vector<double> plain = {std::numbers::pi, -0.0, 1e-310, -1.5e300};
  std::vector<std::uint8_t> bytes = {0, 1, 2, 250};  // MATLAB's storage of integer-valued doubles
  char chars[] = {'a', 'c', 'b', 'd', ' ', 'e'};     // rows "ab " and "cde", column-major
  {
    MatioFile f(p);
    ASSERT_TRUE(f.ok());
    std::size_t d3[3] = {2, 3, 4}, d2[2] = {2, 2}, d_row[2] = {1, 4}, d_chars[2] = {2, 3};
    f.write(Mat_VarCreate("cube", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, d3, cube.data(), 0),
            MAT_COMPRESSION_ZLIB);
    f.write(Mat_VarCreate("plain", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d2, plain.data(), 0));
    f.write(Mat_VarCreate("as_bytes", MAT_C_DOUBLE, MAT_T_UINT8, 2, d_row, bytes.data(), 0));
    f.write(Mat_VarCreate("rows", MAT_C_CHAR, MAT_T_UINT8, 2, d_chars, chars, 0));
    f.write(cell_of_strings(
        "names",
        {"alpha",
         "q_radps"}));  // uncompressed: see DISABLED_ReadsACompressedCellOfStringsWrittenByMatio
  }
  const MatContents c = read_mat_file(p.string());
  ASSERT_TRUE(c.has_array("cube"));
  const MatArray& a = c.arrays.at("cube");
  EXPECT_EQ(a.dims, (std::vector<std::size_t>{2, 3, 4}));
  ASSERT_EQ(a.pages(), 4u);
  for (int k = 0; k < 4; ++k) {
    const Eigen::MatrixXd page = a.page(static_cast<std::size_t>(k));
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i)
        EXPECT_TRUE(same_bits(page(i, j), a_value(i, j, k))) << i << j << k;
  }
  const MatArray& b = c.arrays.at("plain");
  ASSERT_EQ(b.values.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(same_bits(b.values[i], plain[i])) << i;
  EXPECT_EQ(c.arrays.at("as_bytes").values, (std::vector<double>{0.0, 1.0, 2.0, 250.0}));
  EXPECT_EQ(c.arrays.at("as_bytes").dims, (std::vector<std::size_t>{1, 4}));
  EXPECT_EQ(c.strings.at("rows"), (std::vector<std::string>{"ab", "cde"}));
  EXPECT_EQ(c.strings.at("names"), (std::vector<std::string>{"alpha", "q_radps"}));
  EXPECT_EQ(c.arrays.size(), 3u);
  EXPECT_EQ(c.strings.size(), 2u);
}

// Integer classes are read as doubles (exactly), up to 2^53; one beyond is refused naming it; a
// logical array is not read, and a reader that needs it is told what it is.
TEST(MatReader, IntegerVariablesWrittenByMatioAreReadExactlyUpTo2To53) {
  const fs::path p = fresh_dir("matio_int") / "m.mat";
  {
    MatioFile f(p);
    ASSERT_TRUE(f.ok());
    double t[2] = {0.0, 1.0};
    std::int64_t nw = 2;
    std::int64_t big[2] = {-(std::int64_t{1} << 53), std::int64_t{1} << 53};
    std::uint8_t flags[3] = {1, 0, 1};
    float half = 0.5F;
    std::size_t d_row[2] = {1, 2}, d1[2] = {1, 1}, d3[2] = {1, 3};
    f.write(Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d_row, t, 0));
    f.write(Mat_VarCreate("nw", MAT_C_INT64, MAT_T_INT64, 2, d1, &nw, 0), MAT_COMPRESSION_ZLIB);
    f.write(Mat_VarCreate("big", MAT_C_INT64, MAT_T_INT64, 2, d_row, big, 0));
    f.write(Mat_VarCreate("half", MAT_C_SINGLE, MAT_T_SINGLE, 2, d1, &half, 0));
    f.write(Mat_VarCreate("on", MAT_C_UINT8, MAT_T_UINT8, 2, d3, flags, MAT_F_LOGICAL));
  }
  const MatContents c = read_mat_file(p.string());
  EXPECT_EQ(c.arrays.at("nw").values, std::vector<double>{2.0});
  EXPECT_EQ(c.arrays.at("big").values,
            (std::vector<double>{-9007199254740992.0, 9007199254740992.0}));
  EXPECT_EQ(c.arrays.at("half").values, std::vector<double>{0.5});
  EXPECT_EQ(c.arrays.at("t").values, (std::vector<double>{0.0, 1.0}));
  EXPECT_FALSE(c.has_array("on"));
  EXPECT_EQ(c.skipped.at("on"), "a logical array");
  try {
    (void)c.array("on", p.string());
    ADD_FAILURE() << "a logical array was returned as numbers";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              p.string() + ": variable 'on': got 'a logical array', expected a real numeric array");
  }

  const fs::path q = fresh_dir("matio_int_big") / "m.mat";
  {
    MatioFile f(q);
    ASSERT_TRUE(f.ok());
    std::int64_t beyond = (std::int64_t{1} << 53) + 1;
    std::size_t d1[2] = {1, 1};
    f.write(Mat_VarCreate("n", MAT_C_INT64, MAT_T_INT64, 2, d1, &beyond, 0));
  }
  const std::string what = refusal(q.string(), "variable 'n'");
  EXPECT_NE(what.find("2^53"), std::string::npos) << what;
}

// A cell of strings that matio (1.5.23) writes zlib-compressed: inside the compressed stream
// matio declares each cell element 8 bytes longer than it writes (64 declared, 56 written: flags
// 16, dimensions 16, the 8-byte tag of an empty name, the characters 16), so for two cells the
// array's tag declares 192 bytes and the stream inflates to a tag and 176. The scanner takes a
// compressed cell's extent from its parts and accepts it; matio's own reader then returns the
// second cell as something other than text ("names{2}: not a char array"), since it steps by
// the declared size. Enable when the reader decodes cells itself instead of through matio. hale
// writes its own cells uncompressed, so its files are not affected.
TEST(MatReader, DISABLED_ReadsACompressedCellOfStringsWrittenByMatio) {
  const fs::path p = fresh_dir("matio_cell") / "m.mat";
  {
    MatioFile f(p);
    ASSERT_TRUE(f.ok());
    f.write(cell_of_strings("names", {"alpha", "q_radps"}), MAT_COMPRESSION_ZLIB);
  }
  MatContents c;
  ASSERT_NO_THROW(c = read_mat_file(p.string()));
  EXPECT_EQ(c.strings.at("names"), (std::vector<std::string>{"alpha", "q_radps"}));
}

TEST(MatReader, MatlabV73FileIsAnInputErrorThatSaysSo) {
  const fs::path p = fresh_dir("matio_73") / "m.mat";
  {
    MatioFile f(p, MAT_FT_MAT73);
    if (!f.ok()) GTEST_SKIP() << "matio built without HDF5";
    double t[2] = {0.0, 1.0};
    std::size_t d_row[2] = {1, 2};
    f.write(Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d_row, t, 0));
  }
  const std::string what = refusal(p.string(), "");
  EXPECT_NE(what.find("v7.3"), std::string::npos) << what;
}

// ---- files written by SciPy -----------------------------------------------------------------

void expect_scipy_system(const MatContents& c) {
  // t: a 1-D NumPy array, saved as a 1 x 5 row.
  const MatArray& t = c.arrays.at("t");
  EXPECT_EQ(t.dims, (std::vector<std::size_t>{1, 5}));
  for (int k = 0; k < 5; ++k)
    EXPECT_TRUE(same_bits(t.values[static_cast<std::size_t>(k)], k / 4.0));
  const MatArray& A = c.arrays.at("A");
  EXPECT_EQ(A.dims, (std::vector<std::size_t>{3, 3, 5}));
  for (int k = 0; k < 5; ++k) {
    const Eigen::MatrixXd page = A.page(static_cast<std::size_t>(k));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_TRUE(same_bits(page(i, j), a_value(i, j, k))) << i << j << k;
  }
  const MatArray& B = c.arrays.at("B");
  EXPECT_EQ(B.dims, (std::vector<std::size_t>{3, 2}));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_TRUE(same_bits(B.page(0)(i, j), a_value(i, j, 0) / 7.0));
  const MatArray& C = c.arrays.at("C");
  EXPECT_EQ(C.dims, (std::vector<std::size_t>{2, 3}));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_TRUE(same_bits(C.page(0)(i, j), a_value(i, j, 1) * 0.5));
  EXPECT_EQ(c.arrays.at("D").values, std::vector<double>(4, 0.0));
}

TEST(MatReader, DoublesAndStringsWrittenByScipyRoundTripExactly) {
  for (const char* name : {"scipy_system.mat", "scipy_system_compressed.mat"}) {
    SCOPED_TRACE(name);
    const MatContents c = read_mat_file(fixture(name));
    expect_scipy_system(c);
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<double> special = {
        0.0,     -0.0, 5e-324,    2.2250738585072014e-308, 1.7976931348623157e308,
        -1e-300, 0.1,  1.0 / 3.0, std::numbers::pi,        inf,
        -inf};
    const MatArray& s = c.arrays.at("special");
    EXPECT_EQ(s.dims, (std::vector<std::size_t>{12, 1}));
    ASSERT_EQ(s.values.size(), 12u);
    for (std::size_t i = 0; i < special.size(); ++i)
      EXPECT_TRUE(same_bits(s.values[i], special[i])) << i;
    EXPECT_TRUE(std::isnan(s.values[11]));
    EXPECT_EQ(c.arrays.at("empty").dims, (std::vector<std::size_t>{0, 3}));
    EXPECT_TRUE(c.arrays.at("empty").values.empty());
    EXPECT_EQ(c.strings.at("input_names"), (std::vector<std::string>{"w_elevator", "d_gust"}));
    EXPECT_EQ(c.strings.at("output_names"), (std::vector<std::string>{"v", "dh_m"}));
    EXPECT_EQ(c.strings.at("title"), (std::vector<std::string>{"HALE fixture"}));
    EXPECT_EQ(c.arrays.size(), 7u);
    EXPECT_EQ(c.strings.size(), 3u);
  }
}

// SciPy saves a Python integer as int64: read as a double.
TEST(MatReader, ScipyInt64CountScalarIsAccepted) {
  MatContents c;
  ASSERT_NO_THROW(c = read_mat_file(fixture("scipy_int64_count.mat")));
  expect_scipy_system(c);
  ASSERT_TRUE(c.has_array("nw"));
  EXPECT_EQ(c.arrays.at("nw").values, std::vector<double>{1.0});
  EXPECT_EQ(c.arrays.at("nv").values, std::vector<double>{1.0});
}

// Variables that are not read (SciPy writes a dict as a struct) do not refuse the file; they are
// listed with what they are, and the int32 array is read as numbers.
TEST(MatReader, ScipyExtraVariablesAreIgnored) {
  MatContents c;
  ASSERT_NO_THROW(c = read_mat_file(fixture("scipy_extra_variables.mat")));
  expect_scipy_system(c);
  EXPECT_EQ(c.arrays.at("scale").values, std::vector<double>{2.5});
  EXPECT_EQ(c.strings.at("note"), std::vector<std::string>{"generated by scipy"});
  EXPECT_EQ(c.arrays.at("flags").values, (std::vector<double>{1.0, 0.0, 1.0}));
  EXPECT_EQ(c.skipped, (std::map<std::string, std::string>{{"meta", "a struct"}}));
}

}  // namespace
}  // namespace hale
