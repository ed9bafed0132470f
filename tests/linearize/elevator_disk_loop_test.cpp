// The simulator's elevator disk element against the analysis interconnection: along the nominal
// takeoff, the plant with the element's own realisation (sim::realisation, what the simulator
// flies) in series at the elevator input, closed with the law, must have the wind-to-altitude
// response of the Fig. 6 disk LFT closed with the same Delta (close_delta, close_constant_delta).
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <functional>
#include <stdexcept>

#include "fcs/continuous_law.hpp"
#include "linearize/analysis_loop.hpp"
#include "linearize/interconnection.hpp"
#include "linearize/trajectory.hpp"
#include "linearize_test_support.hpp"
#include "sim/elevator_disk.hpp"
#include "sim/scenario.hpp"

namespace hale::linearize {
namespace {

constexpr double kResponseTol = 1e-6;  // relative, two realisations of one transfer function
constexpr double kMatrixTol = 1e-12;   // relative, one closed loop assembled two ways

// The simulator's element G = (1 + Delta) / (1 - Delta) as a block e_rad -> y_rad.
StateSpace element_block(const sim::ElevatorDisk& disk) {
  const sim::DiskElementRealisation r = sim::realisation(disk);
  StateSpace s;
  s.a = Eigen::MatrixXd::Constant(r.states, r.states, r.a);
  s.b = Eigen::MatrixXd::Constant(r.states, 1, r.b);
  s.c = Eigen::MatrixXd::Constant(1, r.states, r.c);
  s.d = Eigen::MatrixXd::Constant(1, 1, r.d);
  if (r.states == 1) s.state_names = {"x"};
  s.input_names = {"e_rad"};
  s.output_names = {"y_rad"};
  s.validate();
  return s;
}

// Delta itself as the analysis defines it: g (s - a) / (s + a) = g - 2 g a / (s + a).
StateSpace delta_block(double g, double a) {
  StateSpace s;
  s.a = Eigen::MatrixXd::Constant(1, 1, -a);
  s.b = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.c = Eigen::MatrixXd::Constant(1, 1, -2.0 * g * a);
  s.d = Eigen::MatrixXd::Constant(1, 1, g);
  s.state_names = {"x"};
  s.input_names = {"v"};
  s.output_names = {"w"};
  return s;
}

// The plant with the element between the command and its elevator input (same channel names).
StateSpace with_element(const StateSpace& plant, const sim::ElevatorDisk& disk) {
  Interconnection ic;
  ic.add_block("element", element_block(disk));
  ic.add_block("plant", plant);
  for (const auto& in : plant.input_names) {
    if (in == "elevator_cmd_rad")
      ic.external_input(in, "element.e_rad");
    else
      ic.external_input(in, "plant." + in);
  }
  ic.connect("element.y_rad", "plant.elevator_cmd_rad");
  for (const auto& out : plant.output_names) ic.external_output(out, "plant." + out);
  return ic.build();
}

sim::ElevatorDisk disk(sim::DiskDeltaKind kind, double value, double pole_radps = 1.0) {
  sim::ElevatorDisk d;
  d.kind = kind;
  d.value = value;
  d.pole_radps = pole_radps;
  return d;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

struct TakeoffPoints {
  std::vector<StateSpace> plants;
  fcs::ContinuousLaw law;
  models::SensorSuite sensors;
};

const TakeoffPoints& takeoff_points() {
  static const TakeoffPoints points = [] {
    const sim::Scenario sc =
        sim::load_scenario(testing::source_path("data/scenarios/takeoff.yaml"));
    const NominalRun run = fly_nominal(sc);
    if (!run.ok) throw std::runtime_error(run.reason);
    const sim::Dynamics d(sc.aircraft);
    const NominalTrajectory trajectory(d, run.result);
    TakeoffPoints p;
    for (double t : {5.5, 8.0, 11.0, 14.5})
      p.plants.push_back(linearize_plant(d, trajectory.at(t)).model);
    p.law = fcs::continuous_law(*sc.laws, sc.mode, sc.climb_rate_ref_mps.has_value());
    p.sensors = sc.aircraft->sensors;
    return p;
  }();
  return points;
}

// d -> e of the closed loop `closed` against that of the loop with the element, at every point.
void expect_same_wind_response(const sim::ElevatorDisk& element,
                               const std::function<StateSpace(const StateSpace&)>& close_lft) {
  const TakeoffPoints& p = takeoff_points();
  LoopOptions lft;
  LoopOptions closed = lft;
  closed.elevator = ElevatorLoop::kClosed;
  closed.elevator_gain = 1.0;
  for (std::size_t i = 0; i < p.plants.size(); ++i) {
    const StateSpace a =
        analysis_loop(with_element(p.plants[i], element), p.law, p.sensors, closed);
    const StateSpace b = close_lft(analysis_loop(p.plants[i], p.law, p.sensors, lft));
    const StateSpace nominal = analysis_loop(p.plants[i], p.law, p.sensors, closed);
    ASSERT_EQ(a.nx(), b.nx());
    const int da = a.input(loop_channel::kD), db = b.input(loop_channel::kD);
    const int ea = a.output(loop_channel::kE), eb = b.output(loop_channel::kE);
    double largest_change = 0.0;  // against the loop without the element
    for (double w : {0.05, 0.3, 1.0, 3.0, 10.0, 60.0}) {
      const auto ga = a.response({0.0, w})(ea, da);
      const auto gb = b.response({0.0, w})(eb, db);
      EXPECT_LT(std::abs(ga - gb), kResponseTol * std::abs(gb))
          << "point " << i << " at " << w << " rad/s: " << ga << " vs " << gb;
      const auto gn = nominal.response({0.0, w})(nominal.output(loop_channel::kE),
                                                 nominal.input(loop_channel::kD));
      largest_change = std::max(largest_change, std::abs(ga - gn) / std::abs(gn));
    }
    EXPECT_GT(largest_change, 1e-2) << "point " << i << ": the element must change the response";
  }
}

TEST(ElevatorDiskLoop, StaticElementEqualsTheDiskLftClosedWithTheSameDelta) {
  for (double delta : {0.4, -0.45}) {
    const auto element = disk(sim::DiskDeltaKind::kStatic, delta);
    expect_same_wind_response(element,
                              [&](const StateSpace& g) { return close_constant_delta(g, delta); });
    expect_same_wind_response(element, [&](const StateSpace& g) {
      return close_delta(g, static_gain(Eigen::MatrixXd::Constant(1, 1, delta), {"v"}, {"w"}));
    });
  }
}

TEST(ElevatorDiskLoop, AllPassElementEqualsTheDiskLftClosedWithTheSameDelta) {
  for (double g : {0.5, -0.5}) {
    for (double a : {0.7, 4.0}) {
      const auto element = disk(sim::DiskDeltaKind::kAllPass, g, a);
      expect_same_wind_response(
          element, [&](const StateSpace& lft) { return close_delta(lft, delta_block(g, a)); });
    }
  }
}

TEST(ElevatorDiskLoop, CloseDeltaKeepsTheLoopStatesAndAppendsDeltas) {
  const TakeoffPoints& p = takeoff_points();
  const StateSpace lft = analysis_loop(p.plants[1], p.law, p.sensors, LoopOptions{});
  const StateSpace closed = close_delta(lft, delta_block(0.3, 2.0));
  ASSERT_EQ(closed.nx(), lft.nx() + 1);
  EXPECT_TRUE(
      std::equal(lft.state_names.begin(), lft.state_names.end(), closed.state_names.begin()));
  EXPECT_EQ(closed.state_names.back(), "delta.x");
  EXPECT_EQ(closed.input_names, std::vector<std::string>{loop_channel::kD});
  EXPECT_EQ(closed.output_names, std::vector<std::string>{loop_channel::kE});
  // A Delta with a zero output closes to the open LFT with w = 0.
  const StateSpace open = close_delta(lft, delta_block(0.0, 2.0));
  const int d = lft.input(loop_channel::kD), e = lft.output(loop_channel::kE);
  EXPECT_LT(relative(open.a.topLeftCorner(lft.nx(), lft.nx()), lft.a), kMatrixTol);
  EXPECT_LT(relative(open.b.topRows(lft.nx()), lft.b.col(d)), kMatrixTol);
  EXPECT_LT(relative(open.c.leftCols(lft.nx()), lft.c.row(e)), kMatrixTol);
}

}  // namespace
}  // namespace hale::linearize
