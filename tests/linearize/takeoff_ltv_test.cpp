// The linear time-varying closed loop along the nominal takeoff against its nonlinear counterpart
// (the 2 % criterion over the 10 s from release): the full nonlinear aircraft flying the
// recorded nominal commands plus the continuous law's deviation command, for a small elevator
// doublet and a small vertical gust; the simulator with its discrete flight-control software for a
// small updraft; and the determinism of the parallel linearisation.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "fcs/continuous_law.hpp"
#include "linearize/analysis_loop.hpp"
#include "linearize/ltv_model.hpp"
#include "linearize/structural_pruning.hpp"
#include "linearize/trajectory.hpp"
#include "linearize_test_support.hpp"
#include "models/wind_series.hpp"
#include "sim/scenario.hpp"

namespace hale::linearize {
namespace {

using testing::doublet;
using testing::one_minus_cos;
using testing::relative_l2;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLinearVsNonlinear = 0.02;  // the acceptance: relative L2 over 10 s
constexpr double kGridS = 0.05;

struct Takeoff {
  sim::Scenario scenario;
  NominalRun run;
  std::unique_ptr<sim::Dynamics> dynamics;
  std::vector<double> grid;
  LtvPlant plant;
};

Takeoff make_takeoff(const Overrides& overrides) {
  Takeoff r;
  r.scenario = sim::load_scenario(testing::source_path("data/scenarios/takeoff.yaml"), overrides);
  r.run = fly_nominal(r.scenario);
  if (!r.run.ok) throw std::runtime_error(r.run.reason);
  r.dynamics = std::make_unique<sim::Dynamics>(r.scenario.aircraft);
  r.grid = uniform_grid(r.scenario.release_s, r.scenario.end_s, kGridS);
  r.plant = linearize_along(*r.dynamics, NominalTrajectory(*r.dynamics, r.run.result), r.grid);
  for (auto& p : r.plant.points) remove_round_off(p);
  return r;
}

const Takeoff& takeoff() {
  static const Takeoff t = make_takeoff({});
  return t;
}

// The takeoff with the unsteady strip aerodynamics.
const Takeoff& unsteady_takeoff() {
  static const Takeoff t = make_takeoff({{"aircraft.aerodynamics.unsteady", "true"}});
  return t;
}

void expect_closed_loop_matches_nonlinear(const Takeoff& t) {
  ASSERT_TRUE(t.plant.ok) << t.plant.reason;
  const fcs::ContinuousLaw law = fcs::continuous_law(*t.scenario.laws, t.scenario.mode, false);
  const auto& sensors = t.scenario.aircraft->sensors;
  LoopOptions lo;
  lo.elevator = ElevatorLoop::kClosed;
  lo.monitor_outputs = {"sensed_pitch_rad", "sensed_pitch_rate_radps", "sensed_veas_mps"};
  LtvModel loop;
  loop.time_s = t.grid;
  for (const auto& p : t.plant.points)
    loop.models.push_back(analysis_loop(p.model, law, sensors, lo));
  const iqc::LtvSystem sys = to_ltv_system(loop);
  const StateSpace delays = sensor_delay_block(sensors, 0.0);

  std::vector<double> times;
  for (int k = 0; k <= 1000; ++k) times.push_back(t.scenario.release_s + 0.01 * k);
  struct Case {
    const char* name;
    double elevator_rad;
    double gust_mps;
  };
  for (const Case c :
       {Case{"elevator doublet", 0.5 * kDeg, 0.0}, Case{"vertical gust", 0.0, 0.05}}) {
    const auto de = [&](double tt) { return c.elevator_rad * doublet(tt, 6.0, 1.0); };
    const auto dw = [&](double tt) { return c.gust_mps * one_minus_cos(tt, 8.0, 2.0); };
    const std::vector<double> jumps = {6.0, 7.0, 8.0};
    const Eigen::MatrixXd nl = testing::nonlinear_loop_deviation(
        *t.dynamics, t.run.result, law, delays, de,
        [&](double tt) { return Eigen::Vector3d(0.0, 0.0, -dw(tt)); }, times, jumps);
    LinearSimulationOptions so;
    so.breakpoints = jumps;
    const LinearResponse lr = simulate_linear(
        sys,
        [&](double tt) {
          Eigen::VectorXd u(2);
          u << de(tt), -dw(tt);  // the linear wind input is the down component
          return u;
        },
        times, so);
    ASSERT_TRUE(lr.ok) << lr.reason;
    const StateSpace& m = loop.models.front();
    const std::vector<std::pair<std::string, int>> pairs = {
        {loop_channel::kE, plant_output::kAltitude},
        {"sensed_pitch_rad", static_cast<int>(models::SensorChannel::kPitch)},
        {"sensed_pitch_rate_radps", static_cast<int>(models::SensorChannel::kPitchRate)},
        {"sensed_veas_mps", static_cast<int>(models::SensorChannel::kVeas)}};
    for (const auto& [lin_name, nl_col] : pairs) {
      const double err = relative_l2(lr.outputs.col(m.output(lin_name)), nl.col(nl_col));
      std::cout << c.name << " " << lin_name << " rel L2 " << err << " peak "
                << nl.col(nl_col).cwiseAbs().maxCoeff() << "\n";
      EXPECT_LT(err, kLinearVsNonlinear) << c.name << ", " << lin_name;
    }
  }
}

TEST(TakeoffLtv, ClosedLoopMatchesNonlinearResponseToSmallInputs) {
  expect_closed_loop_matches_nonlinear(takeoff());
}

TEST(TakeoffLtv, ClosedLoopMatchesNonlinearResponseWithUnsteadyAerodynamics) {
  const auto start = std::chrono::steady_clock::now();
  const Takeoff& t = unsteady_takeoff();
  std::printf(
      "[ measured ] unsteady takeoff: %d plant states, nominal flight and linearisation on "
      "%zu points %.2f s\n",
      t.dynamics->layout().size(), t.grid.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  expect_closed_loop_matches_nonlinear(t);
}

// The same linear loop against the simulator itself, with the discrete flight-control software
// (sampling, hold, whole-sample delays) instead of the continuous law: a small uniform updraft
// replayed as a wind series. The analysis model must represent the simulated takeoff too.
TEST(TakeoffLtv, ClosedLoopMatchesTheSimulatorWithItsDiscreteFcs) {
  const Takeoff& t = takeoff();
  ASSERT_TRUE(t.plant.ok) << t.plant.reason;
  const fcs::ContinuousLaw law = fcs::continuous_law(*t.scenario.laws, t.scenario.mode, false);
  LoopOptions lo;
  lo.elevator = ElevatorLoop::kClosed;
  LtvModel loop;
  loop.time_s = t.grid;
  for (const auto& p : t.plant.points)
    loop.models.push_back(analysis_loop(p.model, law, t.scenario.aircraft->sensors, lo));
  constexpr double kUpdraftMps = 0.1;
  const auto updraft = [&](double tt) { return kUpdraftMps * one_minus_cos(tt, 8.0, 4.0); };
  std::vector<double> wt;
  std::vector<Eigen::Vector3d> wv;
  for (int k = 0; k <= 1500; ++k) {
    wt.push_back(0.01 * k);
    wv.push_back(Eigen::Vector3d(0.0, 0.0, -updraft(wt.back())));
  }
  sim::Scenario gusty = nominal_scenario(t.scenario);
  gusty.wind.enabled = true;
  gusty.wind.gust.reset();
  gusty.wind.series = models::WindSeries(wt, wv, "test updraft");
  const sim::SimulationResult r = sim::simulate(gusty);
  ASSERT_EQ(r.status, sim::RunStatus::kOk) << r.reason;
  const Eigen::VectorXd h0 = t.run.result.column("altitude_m"), h1 = r.column("altitude_m");
  const double dt = t.scenario.sample_period_s;
  const auto first = static_cast<Eigen::Index>(std::lround(t.scenario.release_s / dt));
  const auto last = static_cast<Eigen::Index>(std::lround(t.scenario.end_s / dt));
  ASSERT_EQ(h1.size(), last + 1);
  std::vector<double> times;
  for (Eigen::Index k = first; k <= last; ++k) times.push_back(static_cast<double>(k) * dt);
  const LinearResponse lr = simulate_linear(
      to_ltv_system(loop),
      [&](double tt) {
        Eigen::VectorXd u(2);
        u << 0.0, -updraft(tt);  // the linear wind input is the down component
        return u;
      },
      times);
  ASSERT_TRUE(lr.ok) << lr.reason;
  const Eigen::VectorXd dh =
      h1.segment(first, last - first + 1) - h0.segment(first, last - first + 1);
  const double err = relative_l2(lr.outputs.col(loop.models.front().output(loop_channel::kE)), dh);
  std::cout << "updraft: linear vs simulator rel L2 " << err << ", dh(T) " << dh(dh.size() - 1)
            << " m\n";
  EXPECT_LT(err, kLinearVsNonlinear);
}

TEST(TakeoffLtv, ParallelLinearisationIsBitIdenticalForAnyThreadCount) {
  const Takeoff& t = takeoff();
  const std::vector<double> few(t.grid.begin(), t.grid.begin() + 12);
  const NominalTrajectory traj(*t.dynamics, t.run.result);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const LtvPlant one = linearize_along(*t.dynamics, traj, few);
  omp_set_num_threads(3);
  const LtvPlant three = linearize_along(*t.dynamics, traj, few);
  omp_set_num_threads(saved);
  for (std::size_t k = 0; k < few.size(); ++k) {
    EXPECT_TRUE(one.points[k].model.a == three.points[k].model.a) << k;
    EXPECT_TRUE(one.points[k].model.b == three.points[k].model.b) << k;
    EXPECT_TRUE(one.points[k].model.c == three.points[k].model.c) << k;
  }
}

}  // namespace
}  // namespace hale::linearize
