#include "models/wind_series.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "tests/support/scratch.hpp"

namespace hale::models {
namespace {

class WindSeriesFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = hale::testing::scratch_root() /
           ("hale_wind_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& text) const {
    const auto path = (dir_ / "wind.csv").string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(WindSeriesFile, MissingColumnsAreZeroAndValuesInterpolateLinearly) {
  const WindSeries w = load_wind_series(write("time_s,wind_down_mps\n8,0\n9,-1\n11,1\n"));
  EXPECT_EQ(w.velocity_e(9.0), Eigen::Vector3d(0, 0, -1));  // exact at a knot
  EXPECT_NEAR((w.velocity_e(8.25) - Eigen::Vector3d(0, 0, -0.25)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((w.velocity_e(10.5) - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-15);
  EXPECT_EQ(w.velocity_e(11.0), Eigen::Vector3d(0, 0, 1));
  // Zero outside the time range.
  EXPECT_EQ(w.velocity_e(7.99), Eigen::Vector3d::Zero());
  EXPECT_EQ(w.velocity_e(11.01), Eigen::Vector3d::Zero());
  EXPECT_EQ(WindSeries().velocity_e(3.0), Eigen::Vector3d::Zero());
}

TEST_F(WindSeriesFile, WrittenSeriesReadsBackBitIdentically) {
  const std::vector<double> t = {0.0, 0.1, 0.30000000000000004, 1.0 / 3.0};
  const std::vector<Eigen::Vector3d> v = {
      {1.0 / 7.0, -2.0, 0.0}, {3e-17, 0.5, -1.0 / 3.0}, {0.0, 0.0, 1.0}, {2.0, 99.0 / 7.0, -0.25}};
  const WindSeries w(t, v, "memory");
  const std::string path = (dir_ / "out.csv").string();
  write_wind_series(path, w);
  const WindSeries r = load_wind_series(path);
  ASSERT_EQ(r.size(), w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(r.time_s()[i], t[i]);
    EXPECT_EQ(r.sample_e(i), v[i]);
  }
}

TEST_F(WindSeriesFile, BadInputNamesTheColumnAndRow) {
  const auto expect_key = [&](const std::string& text, const std::string& key) {
    try {
      (void)load_wind_series(write(text));
      ADD_FAILURE() << "expected InputError for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("wind.csv"), std::string::npos) << e.what();
    }
  };
  expect_key("time_s,wind_north_mps\n0,1\n1,2\n1,3\n", "time_s row 3");
  expect_key("time_s,wind_nort_mps\n0,1\n1,2\n", "wind_nort_mps");
  expect_key("time_s\n0\n1\n", "wind_north_mps");
  expect_key("wind_north_mps\n0\n1\n", "time_s");
  expect_key("time_s,wind_east_mps\n0,1\n", "time_s");
  expect_key("time_s,wind_east_mps\n0,1\n1,x\n", "wind_east_mps");
}

}  // namespace
}  // namespace hale::models
