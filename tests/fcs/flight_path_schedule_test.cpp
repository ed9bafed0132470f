// The MANAGED-mode flight-path source: interpolation against the straight lines it is built from,
// CSV reading, and input errors.
#include "fcs/flight_path_schedule.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "tests/support/scratch.hpp"

namespace hale::fcs {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = (hale::testing::scratch_root() / ("hale_fcs_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

TEST(FlightPathSchedule, InterpolatesLinearlyAndHoldsBeyondTheEnds) {
  // veas = 10 + 0.5 t and hdot = 1 - 0.1 t on [0, 4]: any interpolant of samples of a line must
  // reproduce the line.
  const FlightPathSchedule s({0.0, 1.0, 4.0}, {10.0, 10.5, 12.0}, {1.0, 0.9, 0.6}, "test");
  for (const double t : {0.0, 0.3, 1.0, 2.7, 3.99, 4.0}) {
    const FlightPathCommand c = s.at(t);
    EXPECT_NEAR(c.veas_mps, 10.0 + 0.5 * t, 1e-12) << t;
    EXPECT_NEAR(c.climb_rate_mps, 1.0 - 0.1 * t, 1e-12) << t;
    EXPECT_TRUE(c.climb_rate_given);
  }
  EXPECT_DOUBLE_EQ(s.at(-5.0).veas_mps, 10.0);
  EXPECT_DOUBLE_EQ(s.at(50.0).veas_mps, 12.0);
}

TEST(FlightPathSchedule, ReadsCsvWithOptionalClimbRate) {
  const auto path = write_temp("speed_only.csv", "# speed only\ntime_s,veas_mps\n0,10\n10,11\n");
  const FlightPathSchedule s = FlightPathSchedule::from_csv(path);
  EXPECT_FALSE(s.has_climb_rate());
  EXPECT_FALSE(s.at(5.0).climb_rate_given);
  EXPECT_NEAR(s.at(5.0).veas_mps, 10.5, 1e-12);
  std::remove(path.c_str());
}

TEST(FlightPathSchedule, BadTablesNameTheProblem) {
  EXPECT_THROW(FlightPathSchedule({0.0, 0.0}, {10.0, 10.0}, {}, "t"), InputError);
  EXPECT_THROW(FlightPathSchedule({0.0, 1.0}, {10.0, -1.0}, {}, "t"), InputError);
  EXPECT_THROW(FlightPathSchedule({}, {}, {}, "t"), InputError);
  const auto path = write_temp("no_speed.csv", "time_s,climb_rate_mps\n0,1\n");
  try {
    (void)FlightPathSchedule::from_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("veas_mps"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hale::fcs
