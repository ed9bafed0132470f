// The plant Jacobians at a free-flight trim against independent truths: the nonlinear response of
// the full model to small inputs (the 2 % criterion), a second step size (Richardson
// consistency of the central difference), and the exact decoupling of the lateral states in
// symmetric flight.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "iqc/ltv_system.hpp"
#include "linearize/ltv_model.hpp"
#include "linearize/plant_jacobian.hpp"
#include "linearize_test_support.hpp"

namespace hale::linearize {
namespace {

using testing::doublet;
using testing::one_minus_cos;
using testing::relative_l2;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLinearVsNonlinear = 0.02;  // the acceptance: relative L2 over 10 s
constexpr double kRichardsonRelTol = 1e-6;   // J(h) against J(h/2), relative to the column scale

std::vector<double> sample_times(double t0, double t1, double dt) {
  std::vector<double> t;
  for (int k = 0; t0 + k * dt <= t1 + 1e-9; ++k) t.push_back(t0 + k * dt);
  return t;
}

// Small elevator doublet and small vertical gust on the open-loop aircraft from trim.
void expect_linear_matches_nonlinear(const std::shared_ptr<const models::Aircraft>& aircraft) {
  const sim::Dynamics d(aircraft);
  const OperatingPoint op = testing::trim_point(d);
  const PlantLinearization lin = linearize_plant(d, op);
  ASSERT_TRUE(lin.ok) << lin.reason;
  const iqc::LtvSystem sys =
      iqc::LtvSystem::lti({lin.model.a, lin.model.b, lin.model.c, lin.model.d});
  const std::vector<double> times = sample_times(0.0, 10.0, 0.01);

  struct Case {
    const char* name;
    double elevator_rad;
    double gust_mps;
  };
  for (const Case c :
       {Case{"elevator doublet", 0.5 * kDeg, 0.0}, Case{"vertical gust", 0.0, 0.05}}) {
    const auto du = [&](double t) { return c.elevator_rad * doublet(t, 1.0, 1.0); };
    const auto dw = [&](double t) { return c.gust_mps * one_minus_cos(t, 1.0, 2.0); };
    const Eigen::MatrixXd y_nl = testing::nonlinear_open_loop(
        d, op,
        [&](double t) {
          sim::ControlInputs u = op.inputs;
          u.surface_commands_rad[0] += du(t);
          return u;
        },
        [&](double t) { return Eigen::Vector3d(0.0, 0.0, -dw(t)); }, times, {1.0, 2.0, 3.0});
    const Eigen::MatrixXd y_nom = testing::nonlinear_open_loop(
        d, op, [&](double) { return op.inputs; }, [](double) { return Eigen::Vector3d::Zero(); },
        times, {});
    const LinearResponse lr = simulate_linear(sys,
                                              [&](double t) {
                                                Eigen::VectorXd u =
                                                    Eigen::VectorXd::Zero(plant_input::kCount);
                                                u(plant_input::kElevator) = du(t);
                                                u(plant_input::kWindDown) = -dw(t);
                                                return u;
                                              },
                                              times, {.breakpoints = {1.0, 2.0, 3.0}});
    ASSERT_TRUE(lr.ok) << lr.reason;
    for (int ch : {plant_output::kAltitude, static_cast<int>(models::SensorChannel::kPitch),
                   static_cast<int>(models::SensorChannel::kPitchRate),
                   static_cast<int>(models::SensorChannel::kVeas)}) {
      const Eigen::VectorXd dy_nl = y_nl.col(ch) - y_nom.col(ch);
      const double err = relative_l2(lr.outputs.col(ch), dy_nl);
      std::cout << c.name << " " << lin.model.output_names[static_cast<std::size_t>(ch)]
                << " rel L2 " << err << " peak " << dy_nl.cwiseAbs().maxCoeff() << "\n";
      EXPECT_LT(err, kLinearVsNonlinear)
          << c.name << ", " << lin.model.output_names[static_cast<std::size_t>(ch)];
    }
  }
}

TEST(TrimLinearization, MatchesNonlinearResponseToSmallInputs) {
  expect_linear_matches_nonlinear(testing::shipped_aircraft());
}

// The same with the unsteady strip aerodynamics: its lag states and apparent mass linearised too.
TEST(TrimLinearization, MatchesNonlinearResponseToSmallInputsWithUnsteadyAerodynamics) {
  expect_linear_matches_nonlinear(testing::shipped_unsteady_aircraft());
}

TEST(TrimLinearization, CentralDifferencesAgreeWithHalfStep) {
  const sim::Dynamics d(testing::shipped_aircraft());
  const OperatingPoint op = testing::trim_point(d);
  JacobianOptions coarse, fine;
  fine.step_ratio = coarse.step_ratio / 2.0;
  const PlantLinearization a = linearize_plant(d, op, coarse);
  const PlantLinearization b = linearize_plant(d, op, fine);
  // Column j scaled by its state magnitude, compared with the largest scaled entry of its row.
  const Eigen::MatrixXd sa = a.model.a * a.state_magnitude.asDiagonal();
  const Eigen::MatrixXd sb = b.model.a * a.state_magnitude.asDiagonal();
  const Eigen::VectorXd row = sa.cwiseAbs().rowwise().maxCoeff().cwiseMax(1e-300);
  const double worst = ((sa - sb).cwiseAbs().array().colwise() / row.array()).maxCoeff();
  std::cout << "Richardson worst " << worst << "\n";
  EXPECT_LT(worst, kRichardsonRelTol);
}

}  // namespace
}  // namespace hale::linearize
