// The Gramian envelopes of linearize/ltv_model.hpp against independent truths:
// - error_envelopes on a first-order pair, full x' = -a x + u and reduced x' = -b x + u (both
//   y = x), against the closed form: W_11 = (1 - e^{-2at}) / 2a, W_22 = (1 - e^{-2bt}) / 2b,
//   W_12 = (1 - e^{-(a+b)t}) / (a+b); the error energy W_11 - 2 W_12 + W_22 grows with t (its
//   derivative is (e^{-at} - e^{-bt})^2), so its envelope is its value at T;
// - envelope_of_both, the sum of two single-input envelopes, against one integration with both
//   inputs at a 1e4 times finer tolerance (Gramians add over input columns): the final value to
//   the integrator's tolerance, the Gramian integral to its trapezoid rule, the envelope to the
//   sampling between steps, on a seeded random time-varying model with two outputs.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/random.hpp"
#include "linearize/ltv_model.hpp"
#include "linearize/model_reduction.hpp"
#include "tests/support/named_state_space.hpp"
#include "tests/support/random_matrices.hpp"

namespace hale::linearize {
namespace {

using hale::testing::gaussian;
using hale::testing::named;

LtvModel constant(const StateSpace& m, double tf) {
  LtvModel model;
  model.time_s = {0.0, tf};
  model.models = {m, m};
  return model;
}

TEST(GainEnvelope, ErrorEnvelopesOfAFirstOrderPairMatchTheClosedForm) {
  const double a = 1.0, b = 2.5, tf = 3.0;
  const auto first_order = [](double rate) {
    return named(Eigen::MatrixXd::Constant(1, 1, -rate), Eigen::MatrixXd::Ones(1, 1),
                 Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  };
  const LtvModel full = constant(first_order(a), tf);
  const LtvModel reduced = constant(first_order(b), tf);
  const ErrorEnvelopes e =
      error_envelopes(to_ltv_system(error_system(full, reduced)), 1, {0}, {0}, 0.0, tf, 1e-9);
  ASSERT_TRUE(e.full.ok && e.error.ok) << e.full.reason << e.error.reason;
  const double w11 = (1.0 - std::exp(-2.0 * a * tf)) / (2.0 * a);
  const double w22 = (1.0 - std::exp(-2.0 * b * tf)) / (2.0 * b);
  const double w12 = (1.0 - std::exp(-(a + b) * tf)) / (a + b);
  const double full_gain = std::sqrt(w11), error_gain = std::sqrt(w11 - 2.0 * w12 + w22);
  std::printf("[ measured ] full %.12f (exact %.12f), error %.12f (exact %.12f)\n",
              e.full.final_gain, full_gain, e.error.final_gain, error_gain);
  EXPECT_NEAR(e.full.final_gain, full_gain, 1e-6 * full_gain);
  EXPECT_NEAR(e.full.max_gain, full_gain, 1e-6 * full_gain);
  EXPECT_NEAR(e.error.final_gain, error_gain, 1e-6 * error_gain);
  EXPECT_NEAR(e.error.max_gain, error_gain, 1e-6 * error_gain);
  // Its integral: trapezoidal over the integrator's steps, against the closed form
  // (t + (e^{-2at} - 1) / 2a) / 2a at T.
  const double integral = (tf + (std::exp(-2.0 * a * tf) - 1.0) / (2.0 * a)) / (2.0 * a);
  EXPECT_NEAR(e.full.gramian_integral(0, 0), integral, 1e-4 * integral);
}

TEST(GainEnvelope, EnvelopeOfBothInputsEqualsTheEnvelopeWithBoth) {
  RandomEngine rng = make_engine(11, 0, RandomStream::kSampling);
  const int n = 6;
  const auto stable = [&](double shift) {
    Eigen::MatrixXd a = gaussian(rng, n, n);
    const double spectral_abscissa = a.eigenvalues().real().maxCoeff();
    a -= (spectral_abscissa + shift) * Eigen::MatrixXd::Identity(n, n);
    return named(a, gaussian(rng, n, 2), gaussian(rng, 2, n), Eigen::MatrixXd::Zero(2, 2));
  };
  LtvModel model;
  model.time_s = {0.0, 2.0, 4.0};
  model.models = {stable(0.5), stable(1.0), stable(0.3)};
  for (auto& m : model.models) m.b = model.models.front().b;  // the inputs' columns stay put
  const iqc::LtvSystem sys = to_ltv_system(model);
  const GainEnvelope u0 = gain_envelope(sys, {0}, {0, 1}, 0.0, 4.0);
  const GainEnvelope u1 = gain_envelope(sys, {1}, {0, 1}, 0.0, 4.0);
  const GainEnvelope both = gain_envelope(sys, {0, 1}, {0, 1}, 0.0, 4.0);
  const GainEnvelope sum = envelope_of_both(u0, u1);
  ASSERT_TRUE(sum.ok && both.ok);
  // The reference: the same integration at a tolerance 1e4 times finer.
  const GainEnvelope fine = gain_envelope(sys, {0, 1}, {0, 1}, 0.0, 4.0, 1e-11);
  std::printf(
      "[ measured ] envelope %.9f (one integration %.9f, reference %.9f at t = %.6f s), final "
      "%.9f (%.9f)\n",
      sum.max_gain, both.max_gain, fine.max_gain, fine.max_gain_time_s, sum.final_gain,
      both.final_gain);
  // The final values are exact sums; the integrals are trapezoidal over each integration's own
  // steps (about 6e-5 from the reference here, either way). The envelope is a maximum over
  // sampled times, the sum's over the union of both step sets with the Gramians linear in
  // between: its peak here is at the kink of A(t) at t = 2 s, which a line across the steps
  // about it cuts by about 2e-4 (one integration with both inputs: 1e-5, by where its steps fell).
  EXPECT_NEAR(sum.final_gain, fine.final_gain, 1e-6 * fine.final_gain);
  EXPECT_LT((sum.gramian_integral - fine.gramian_integral).norm(),
            2e-4 * fine.gramian_integral.norm());
  EXPECT_NEAR(sum.max_gain, fine.max_gain, 1e-3 * fine.max_gain);
  EXPECT_LE(sum.max_gain, fine.max_gain * (1.0 + 1e-7)) << "a sampled maximum is not above it";
  // Each input alone reaches less than both together.
  EXPECT_LT(std::max(u0.max_gain, u1.max_gain), sum.max_gain);
}

}  // namespace
}  // namespace hale::linearize
