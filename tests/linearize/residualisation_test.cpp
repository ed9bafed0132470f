// Residualisation (linearize/model_reduction.hpp, residualise) against independent truths:
// - the steady-state (DC) gain G(0) = D - C A^-1 B of the full model, computed by a full-pivoting
//   LU of the whole A, equals that of the reduced model (the Schur complement identity: exact
//   whatever the time scales), for seeded random stable models whose fast states are interleaved
//   with the slow ones; one StateSpace and a constant three-point LtvModel with a ReductionPlan;
// - with a clear time-scale separation (fast eigenvalues ~100 times the slow ones) the reduced
//   frequency response stays close to the full one below the slow band;
// - the two-time-scale example x1' = -x1 + x2, eps x2' = -x2 + 0.5 x1 + u, y = x1 + 2 x2 + 0.1 u,
//   whose singular-perturbation limit (eps -> 0: x2 = u + 0.5 x1) is worked out by hand:
//   x1' = -0.5 x1 + u, y = 2 x1 + 2.1 u, for every eps; and the error of the reduced frequency
//   response is O(eps) (Tikhonov): ten times smaller eps, about ten times smaller error.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "common/random.hpp"
#include "linearize/model_reduction.hpp"
#include "tests/support/named_state_space.hpp"
#include "tests/support/random_matrices.hpp"

namespace hale::linearize {
namespace {

using hale::testing::gaussian;
using hale::testing::named;

constexpr double kDcRelTol = 1e-10;

Eigen::MatrixXd dc_gain(const StateSpace& m) {
  if (m.nx() == 0) return m.d;
  return m.d - m.c * m.a.fullPivLu().solve(m.b);
}

struct RandomModel {
  StateSpace model;
  std::vector<int> slow, fast;
};

// ns slow states (eigenvalues of order 1) and nf fast ones (of order `fast_scale`), coupled both
// ways, placed at random positions; the full model and the fast block are stable.
RandomModel random_two_scale_model(RandomEngine& rng, int ns, int nf, int nu, int ny,
                                   double fast_scale) {
  const int n = ns + nf;
  Eigen::MatrixXd a_ss = gaussian(rng, ns, ns);
  a_ss.diagonal().array() -= a_ss.eigenvalues().real().maxCoeff() + 1.0;
  Eigen::MatrixXd a_ff =
      fast_scale * (0.3 * gaussian(rng, nf, nf) - Eigen::MatrixXd::Identity(nf, nf));
  a_ff.diagonal().array() -= std::max(0.0, a_ff.eigenvalues().real().maxCoeff() + 0.5 * fast_scale);
  Eigen::MatrixXd block(n, n);
  block << a_ss, 0.5 * gaussian(rng, ns, nf), fast_scale * 0.5 * gaussian(rng, nf, ns), a_ff;
  // The couplings keep the whole model stable here (fast block dominant); checked anyway.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i)  // Fisher-Yates with the seeded engine
    std::swap(
        order[static_cast<std::size_t>(i)],
        order[static_cast<std::size_t>(std::min(i, static_cast<int>(uniform01(rng) * (i + 1))))]);
  // order[k]: the position of block state k in the model.
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]) = block(i, j);
  Eigen::MatrixXd b_block = gaussian(rng, n, nu);
  b_block.bottomRows(nf) *= fast_scale;  // fast states driven as hard as they decay
  Eigen::MatrixXd b(n, nu), c = Eigen::MatrixXd::Zero(ny, n);
  const Eigen::MatrixXd c_block = gaussian(rng, ny, n);
  for (int i = 0; i < n; ++i) {
    b.row(order[static_cast<std::size_t>(i)]) = b_block.row(i);
    c.col(order[static_cast<std::size_t>(i)]) = c_block.col(i);
  }
  RandomModel r{named(a, b, c, gaussian(rng, ny, nu)), {}, {}};
  for (int i = 0; i < ns; ++i) r.slow.push_back(order[static_cast<std::size_t>(i)]);
  for (int i = ns; i < n; ++i) r.fast.push_back(order[static_cast<std::size_t>(i)]);
  std::sort(r.slow.begin(), r.slow.end());
  std::sort(r.fast.begin(), r.fast.end());
  return r;
}

bool stable(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff() < 0.0; }

TEST(Residualisation, PreservesTheSteadyStateGainOfRandomModels) {
  RandomEngine rng = make_engine(99, 0, RandomStream::kSampling);
  double worst = 0.0, worst_low = 0.0;
  int models = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int ns = 2 + trial % 5, nf = 1 + trial % 4;
    const RandomModel m = random_two_scale_model(rng, ns, nf, 2, 3, 100.0);
    if (!stable(m.model.a)) continue;
    ++models;
    const StateSpace r = residualise(m.model, m.slow, m.fast);
    ASSERT_EQ(r.nx(), ns);
    // The slow states keep their names and order.
    for (int i = 0; i < ns; ++i)
      EXPECT_EQ(r.state_names[static_cast<std::size_t>(i)],
                m.model.state_names[static_cast<std::size_t>(m.slow[static_cast<std::size_t>(i)])]);
    const Eigen::MatrixXd g_full = dc_gain(m.model), g_red = dc_gain(r);
    const double rel = (g_full - g_red).norm() / g_full.norm();
    EXPECT_LT(rel, kDcRelTol) << "trial " << trial;
    worst = std::max(worst, rel);
    // Below the slow band the responses agree to the time-scale ratio (1/100, with margin).
    for (double w : {0.01, 0.1}) {
      const Eigen::MatrixXcd gf = m.model.response({0.0, w}), gr = r.response({0.0, w});
      const double low = (gf - gr).norm() / gf.norm();
      EXPECT_LT(low, 0.05) << "trial " << trial << " w " << w;
      worst_low = std::max(worst_low, low);
    }
  }
  EXPECT_GE(models, 25) << "most random models are stable";
  std::printf(
      "[ measured ] residualisation: %d models, worst relative DC-gain difference %.2e, "
      "worst relative response difference at 0.01 and 0.1 rad/s %.2e\n",
      models, worst, worst_low);
}

TEST(Residualisation, ConstantLtvModelKeepsTheGainAtEveryGridTime) {
  RandomEngine rng = make_engine(5, 1, RandomStream::kSampling);
  RandomModel m = random_two_scale_model(rng, 4, 3, 1, 2, 50.0);
  ASSERT_TRUE(stable(m.model.a));
  LtvModel ltv;
  ltv.time_s = {0.0, 1.0, 2.5};
  ltv.models = {m.model, m.model, m.model};
  ReductionPlan plan;
  plan.slow = m.slow;
  plan.fast = m.fast;
  plan.requested_order = plan.achieved_order = 4;
  const LtvModel red = residualise(ltv, plan);
  ASSERT_EQ(red.time_s, ltv.time_s);
  ASSERT_EQ(red.models.size(), 3u);
  const Eigen::MatrixXd g = dc_gain(m.model);
  for (const StateSpace& r : red.models) {
    EXPECT_EQ(r.nx(), 4);
    EXPECT_LT((dc_gain(r) - g).norm() / g.norm(), kDcRelTol);
    EXPECT_TRUE(r.a == red.models.front().a) << "a constant model stays constant";
  }
  // No fast states: the model itself.
  const StateSpace same = residualise(m.model, {0, 1, 2, 3, 4, 5, 6}, {});
  EXPECT_TRUE(same.a == m.model.a && same.b == m.model.b && same.c == m.model.c &&
              same.d == m.model.d);
}

StateSpace two_time_scale(double eps) {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), d(1, 1);
  a << -1.0, 1.0, 0.5 / eps, -1.0 / eps;
  b << 0.0, 1.0 / eps;
  c << 1.0, 2.0;
  d << 0.1;
  return named(a, b, c, d);
}

TEST(Residualisation, TwoTimeScaleExampleMatchesTheSingularPerturbationLimit) {
  double previous_error = 0.0;
  for (double eps : {1e-2, 1e-3, 1e-4}) {
    const StateSpace full = two_time_scale(eps);
    const StateSpace r = residualise(full, {0}, {1});
    ASSERT_EQ(r.nx(), 1);
    // x1' = -0.5 x1 + u, y = 2 x1 + 2.1 u (worked out by hand above).
    EXPECT_NEAR(r.a(0, 0), -0.5, 1e-14);
    EXPECT_NEAR(r.b(0, 0), 1.0, 1e-14);
    EXPECT_NEAR(r.c(0, 0), 2.0, 1e-14);
    EXPECT_NEAR(r.d(0, 0), 2.1, 1e-14);
    // The error of the reduced model at w = 1 rad/s is first order in eps.
    const double error = std::abs(full.response({0.0, 1.0})(0, 0) - r.response({0.0, 1.0})(0, 0));
    std::printf("[ measured ] two-time-scale eps %.0e: |G_full(j) - G_red(j)| = %.3e\n", eps,
                error);
    EXPECT_LT(error, 10.0 * eps);
    if (previous_error > 0.0) {
      const double ratio = previous_error / error;
      EXPECT_GT(ratio, 8.0) << "eps " << eps;
      EXPECT_LT(ratio, 12.0) << "eps " << eps;
    }
    previous_error = error;
  }
}

}  // namespace
}  // namespace hale::linearize

namespace hale::linearize {
namespace {

// The unsteady aerodynamic lags group by surface and lag over the strips (one time constant per
// group, so a slow Wagner lag is never residualised with a fast Kuessner one); a downwash lag is
// its own group.
TEST(Residualisation, UnsteadyLagsGroupBySurfaceAndLag) {
  const std::vector<std::string> names = {
      "plant.wing_strip01_wagner_lag_1_mps",    "plant.wing_strip02_wagner_lag_1_mps",
      "plant.wing_strip01_kuessner_lag_3_mps",  "plant.horizontal_tail_strip04_wagner_lag_1_mps",
      "plant.horizontal_tail_downwash_lag_rad", "plant.eta3"};
  StateSpace m;
  const auto n = static_cast<Eigen::Index>(names.size());
  m.a = -Eigen::VectorXd::LinSpaced(n, 1.0, static_cast<double>(n)).asDiagonal().toDenseMatrix();
  m.b = Eigen::MatrixXd::Zero(n, 1);
  m.c = Eigen::MatrixXd::Zero(1, n);
  m.d = Eigen::MatrixXd::Zero(1, 1);
  m.state_names = names;
  m.input_names = {"u"};
  m.output_names = {"y"};
  LtvModel model;
  model.time_s = {0.0};
  model.models = {m};
  const std::vector<StateGroup> groups = state_groups(model);
  std::vector<std::pair<std::string, std::vector<int>>> got;
  for (const auto& g : groups) got.emplace_back(g.name, g.states);
  const std::vector<std::pair<std::string, std::vector<int>>> expected = {
      {"plant wing wagner_lag_1", {0, 1}},
      {"plant wing kuessner_lag_3", {2}},
      {"plant horizontal_tail wagner_lag_1", {3}},
      {"plant horizontal_tail_downwash_lag_rad", {4}},
      {"plant mode 3", {5}}};
  EXPECT_EQ(got, expected);
}

// Two groups each stable alone whose joint block is not (A_ff = [-2 3; 3 -1.5] has the eigenvalue
// (-3.5 + sqrt(36.25)) / 2 = 1.26 > 0): the plan takes the faster one and leaves the other, so
// the block it residualises stays invertible and stable at every grid time.
TEST(Residualisation, GroupsWhoseJointBlockIsUnstableAreNotBothResidualised) {
  StateSpace m;
  m.a = (Eigen::MatrixXd(3, 3) << -2.0, 3.0, 0.1, 3.0, -1.5, 0.1, 0.1, 0.1, -0.1).finished();
  m.b = Eigen::MatrixXd::Ones(3, 1);
  m.c = Eigen::MatrixXd::Ones(1, 3);
  m.d = Eigen::MatrixXd::Zero(1, 1);
  m.state_names = {"law.alpha", "law.beta", "plant.q_radps"};
  m.input_names = {"u"};
  m.output_names = {"y"};
  LtvModel model;
  model.time_s = {0.0, 1.0};
  model.models = {m, m};
  const ReductionPlan plan = plan_reduction(model, 1);
  EXPECT_EQ(plan.residualised_groups, std::vector<std::string>{"law alpha"});
  EXPECT_EQ(plan.fast, std::vector<int>{0});
  EXPECT_EQ(plan.achieved_order, 2);
}

// A lag group of six strips with one time constant (A_gg = -3 I), driven by a rigid state q and
// the input u through the spanwise shapes p and r: x_g = p x_p + r x_r with x_p' = -3 x_p + q,
// x_r' = -3 x_r + u exactly, so its states span two shapes. The Gramian's group block has rank
// two, two shapes are kept, and the projected model (3 states) has the full model's frequency
// response at every frequency (the residualised shapes are never excited: exact, not only at DC).
LtvModel low_rank_lag_model(const Eigen::VectorXd& input_over_group) {
  constexpr int kStrips = 6;
  const Eigen::VectorXd p = Eigen::VectorXd::LinSpaced(kStrips, 1.0, 2.0);
  StateSpace m;
  m.a = -3.0 * Eigen::MatrixXd::Identity(kStrips + 1, kStrips + 1);
  m.a(0, 0) = -1.0;
  m.a.block(1, 0, kStrips, 1) = p;
  m.b = Eigen::MatrixXd::Zero(kStrips + 1, 1);
  m.b(0, 0) = 1.0;
  m.b.block(1, 0, kStrips, 1) = input_over_group;
  m.c = Eigen::MatrixXd::Ones(1, kStrips + 1);
  m.c(0, 3) = -2.0;
  m.d = Eigen::MatrixXd::Zero(1, 1);
  m.state_names = {"plant.q_radps"};
  for (int j = 0; j < kStrips; ++j)
    m.state_names.push_back("plant.wingsym_strip0" + std::to_string(j + 1) + "_wagner_lag_1_mps");
  m.input_names = {"u"};
  m.output_names = {"y"};
  LtvModel model;
  model.time_s = {0.0, 5.0};
  model.models = {m, m};
  return model;
}

TEST(LagShapeReduction, ProjectionIsExactOnALowRankGroup) {
  const Eigen::VectorXd r = (Eigen::VectorXd(6) << 0.5, -1.0, 0.0, 2.0, 1.0, -0.5).finished();
  const LtvModel model = low_rank_lag_model(r);
  const GainEnvelope g = gain_envelope(to_ltv_system(model), {0}, {0}, 0.0, 5.0);
  ASSERT_TRUE(g.ok) << g.reason;
  const std::vector<LagShapes> shapes = lag_shapes(model, g.gramian_integral, 1e-8);
  ASSERT_EQ(shapes.size(), 1u);
  EXPECT_EQ(shapes.front().group, "plant wingsym wagner_lag_1");
  EXPECT_EQ(shapes.front().kept, 2);
  EXPECT_LT(shapes.front().energy(2), 1e-10 * shapes.front().energy(0));
  const LtvModel projected = project_lag_shapes(model, shapes);
  const StateSpace& full = model.models.front();
  const StateSpace& reduced = projected.models.front();
  ASSERT_EQ(reduced.nx(), 3);
  EXPECT_EQ(reduced.state_names[1], "plant.wingsym_shape01_wagner_lag_1_mps");
  EXPECT_EQ(state_groups(projected).back().name, "plant wingsym wagner_lag_1");
  for (double w : {0.0, 0.1, 1.0, 3.0, 10.0, 100.0}) {
    const std::complex<double> gf = full.response({0.0, w})(0, 0);
    const std::complex<double> gr = reduced.response({0.0, w})(0, 0);
    EXPECT_LT(std::abs(gf - gr), 1e-9 * std::abs(gf)) << "at " << w << " rad/s";
  }
}

// With one shape kept of a group whose input excites every shape, the residualised shapes keep
// the steady-state gain exact (the Schur complement identity, as for residualise) while the
// response at higher frequency differs.
TEST(LagShapeReduction, ResidualisedShapesKeepTheSteadyStateGain) {
  const Eigen::VectorXd r = (Eigen::VectorXd(6) << 3.0, -1.0, 0.2, 2.0, 1.0, -0.5).finished();
  const LtvModel model = low_rank_lag_model(r);
  const GainEnvelope g = gain_envelope(to_ltv_system(model), {0}, {0}, 0.0, 5.0);
  ASSERT_TRUE(g.ok) << g.reason;
  const std::vector<LagShapes> shapes = lag_shapes(model, g.gramian_integral, 0.5);
  ASSERT_EQ(shapes.size(), 1u);
  ASSERT_EQ(shapes.front().kept, 1);
  const StateSpace& full = model.models.front();
  const LtvModel projected = project_lag_shapes(model, shapes);
  const StateSpace& reduced = projected.models.front();
  ASSERT_EQ(reduced.nx(), 2);
  const Eigen::MatrixXd dc_full = dc_gain(full), dc_reduced = dc_gain(reduced);
  EXPECT_NEAR(dc_reduced(0, 0), dc_full(0, 0), kDcRelTol * std::abs(dc_full(0, 0)));
  EXPECT_GT(std::abs(full.response({0.0, 3.0})(0, 0) - reduced.response({0.0, 3.0})(0, 0)),
            1e-3 * std::abs(full.response({0.0, 3.0})(0, 0)));
}

}  // namespace
}  // namespace hale::linearize
