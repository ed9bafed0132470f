// The CSV tables of an aircraft refuse a column they do not read (it would be ignored silently)
// and values outside their documented ranges, naming the file, the column and the range. Each
// case changes one thing in a copy of a shipped table, which itself loads.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "models/airfoil_polar.hpp"
#include "models/propulsion.hpp"
#include "models/wind_series.hpp"
#include "tests/support/scratch.hpp"

namespace hale::models {
namespace {

namespace fs = std::filesystem;

std::string shipped(const std::string& relative) {
  std::ifstream in(std::string(HALE_SOURCE_DIR) + "/" + relative);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class TableInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = hale::testing::scratch_root() /
           ("hale_tables_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) const {
    const auto path = (dir_ / "table.csv").string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

// Replaces the first occurrence of `from` in `text` by `to` (the change must apply).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The table with one more column: `name` after `header`, a 0 after every data row.
std::string with_extra_column(const std::string& table, const std::string& header,
                              const std::string& name) {
  std::string out;
  bool data = false;
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    const bool comment = line.empty() || line[0] == '#';
    if (line == header) {
      line += "," + name;
      data = true;
    } else if (data && !comment) {
      line += ",0";
    }
    out += line + "\n";
  }
  EXPECT_TRUE(data) << "header " << header << " not found";
  return out;
}

template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST_F(TableInput, AnAirfoilPolarRefusesAnExtraColumnAndAnAbsurdCoefficient) {
  const std::string polar = shipped("data/hale/airfoils/hale-wing.csv");
  EXPECT_NO_THROW((void)load_airfoil_polar(write(polar)));
  const std::string extra = with_extra_column(polar, "alpha_deg,cl,cd,cm", "cl_unsteady");
  const std::string column = input_error_of([&] { (void)load_airfoil_polar(write(extra)); });
  EXPECT_NE(column.find("cl_unsteady"), std::string::npos) << column;
  const std::string huge = input_error_of([&] {
    (void)load_airfoil_polar(write(replaced(polar, "-180.000,0.000000,", "-180.000,1e300,")));
  });
  EXPECT_NE(huge.find("'cl'"), std::string::npos) << huge;
}

TEST_F(TableInput, APropellerTableRefusesAnExtraColumn) {
  const std::string table = shipped("data/hale/propeller.csv");  // windmill values: propulsion.yaml
  EXPECT_NO_THROW((void)load_propeller_table(write(table), -0.113, -0.122));
  const std::string extra =
      with_extra_column(table, "advance_ratio,thrust_coefficient,power_coefficient", "efficiency");
  const std::string column =
      input_error_of([&] { (void)load_propeller_table(write(extra), -0.113, -0.122); });
  EXPECT_NE(column.find("efficiency"), std::string::npos) << column;
}

TEST_F(TableInput, AWindSeriesRefusesAWindOf1e300) {
  const std::string ok = "time_s,wind_down_mps\n0,0\n1,-2\n2,0\n";
  EXPECT_NO_THROW((void)load_wind_series(write(ok)));
  const std::string e =
      input_error_of([&] { (void)load_wind_series(write(replaced(ok, "1,-2", "1,1e300"))); });
  EXPECT_NE(e.find("wind_down_mps"), std::string::npos) << e;
  EXPECT_NE(e.find("[-100, 100]"), std::string::npos) << e;
}

}  // namespace
}  // namespace hale::models
