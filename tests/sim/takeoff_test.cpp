// The nominal closed-loop takeoff against the scenario's requirements (paper Sec. IV and the
// design targets): 5-9 m at 15 s, no ground contact after release, the wing at least 2 deg below
// its stall angle, the elevator inside its limits; and the sensor models' effect on the result.
#include <gtest/gtest.h>

#include <numbers>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kStallMarginDeg = 2.0;

SimulationResult takeoff(const Overrides& o = {}) {
  return simulate(load_scenario(testing::source_path("data/scenarios/takeoff.yaml"), o));
}

TEST(Takeoff, NominalTakeoffMeetsTheScenarioRequirements) {
  const SimulationResult r = takeoff();
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  const auto h = r.column("altitude_m");
  EXPECT_GE(h(h.size() - 1), 5.0);
  EXPECT_LE(h(h.size() - 1), 9.0);
  const double release_altitude = 1.5;
  EXPECT_GE(r.min_altitude_after_release_m, release_altitude - 0.5) << "no sink towards the ground after release";
  const auto alpha = r.column("alpha_deg");
  const Scenario scenario = load_scenario(testing::source_path("data/scenarios/takeoff.yaml"));
  const auto& ac = *scenario.aircraft;
  const double stall_deg = ac.polars[0].stall_alpha_rad() * kRadToDeg;
  EXPECT_LT(alpha.maxCoeff(), stall_deg - kStallMarginDeg);
  const auto elevator = r.column("elevator_deg");
  const auto& act = ac.actuators[0];
  EXPECT_GT(elevator.minCoeff(), act.min_rad * kRadToDeg);
  EXPECT_LT(elevator.maxCoeff(), act.max_rad * kRadToDeg);
  // The release event is reported at the scenario's time.
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().name, "release");
  EXPECT_NEAR(r.events.front().time_s, 5.0, 1e-12);
}

TEST(Takeoff, SensorNoiseIsDeterministicForASeedAndChangesWithIt) {
  const SimulationResult a = takeoff({{"scenario.timeline.end_s", "8"}});
  const SimulationResult b = takeoff({{"scenario.timeline.end_s", "8"}});
  const SimulationResult c = takeoff({{"scenario.timeline.end_s", "8"}, {"scenario.sensors.seed", "2"}});
  const SimulationResult quiet = takeoff({{"scenario.timeline.end_s", "8"}, {"scenario.sensors.noise", "false"}});
  ASSERT_EQ(a.history.rows(), b.history.rows());
  EXPECT_TRUE((a.history.array() == b.history.array()).all()) << "same seed, bit-identical";
  const double da = (a.column("elevator_deg") - c.column("elevator_deg")).cwiseAbs().maxCoeff();
  const double dq = (a.column("elevator_deg") - quiet.column("elevator_deg")).cwiseAbs().maxCoeff();
  EXPECT_GT(da, 1e-6) << "another seed gives other noise";
  EXPECT_GT(dq, 1e-6) << "noise changes the commands";
}

TEST(Takeoff, SensorDelayChangesTheResponse) {
  const Overrides base = {{"scenario.timeline.end_s", "9"}, {"scenario.sensors.noise", "false"}};
  Overrides delayed = base;
  delayed.push_back({"aircraft.sensors.pitch_rate.delay_s", "0.1"});
  const SimulationResult a = takeoff(base);
  const SimulationResult b = takeoff(delayed);
  ASSERT_EQ(a.status, RunStatus::kOk) << a.reason;
  ASSERT_EQ(b.status, RunStatus::kOk) << b.reason;
  EXPECT_GT((a.column("elevator_deg") - b.column("elevator_deg")).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace hale::sim
