#include "common/csv.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "tests/support/scratch.hpp"

namespace hale {
namespace {

std::string temp_path(const std::string& name) {
  return (hale::testing::scratch_root() / ("hale_csv_" + name)).string();
}

TEST(Csv, WriteThenReadRoundTripsBitExactly) {
  Eigen::MatrixXd m(2, 2);
  m << 0.1, 1.0 / 3.0, -2.5e-17, 12345.678901234567;
  const auto path = temp_path("rt.csv");
  write_csv_file(path, {"time_s", "value_m"}, m);
  const auto t = read_csv(path);
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.columns[1], "value_m");
  EXPECT_EQ(t.values, m);  // 17 significant digits round-trip doubles exactly
  std::remove(path.c_str());
}

TEST(Csv, RaggedRowAndBadCellNameTheLine) {
  const auto path = temp_path("bad.csv");
  {
    std::ofstream f(path);
    f << "# comment\nJ,CT\n0.1,0.2\n0.3,abc\n";
  }
  try {
    (void)read_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("abc"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW((void)read_csv(temp_path("does_not_exist.csv")), InputError);
}

}  // namespace
}  // namespace hale
