// The monotone piecewise-cubic Hermite interpolant of common/interpolation.hpp (pchip_slopes with
// hermite / hermite_slope; used by the airfoil polars) against independent truths:
// - the knot slopes of small examples computed by hand from Fritsch and Butland's weighted
//   harmonic mean, d_i = (w1 + w2) / (w1 / delta_{i-1} + w2 / delta_i) with
//   w1 = 2 h_i + h_{i-1}, w2 = h_i + 2 h_{i-1} (zero where the secants change sign or one is
//   zero), and the three-point end formula d_0 = ((2 h_0 + h_1) delta_0 - h_0 delta_1) / (h_0 +
//   h_1) (zero if its sign differs from delta_0, 3 delta_0 if the secants change sign and it
//   exceeds that), the values of MATLAB's pchip; the same numbers come out of SciPy's
//   PchipInterpolator (checked when the test was written);
// - what the slopes reproduce exactly. The interior slope is a harmonic mean of the two secants,
//   which equals the derivative of the sampled function only where both secants equal it
//   (a linear function) or where it is set to zero at a stationary knot next to a flat segment;
//   the end formula is the derivative of the quadratic through the first three points. So the
//   interpolant is exact for (a) linear data on any knots, (b) staircase data (flat segments
//   between rising ones), where every slope is zero and each rising segment is the monotone
//   cubic y_i + (y_{i+1} - y_i)(3 t^2 - 2 t^3) exactly, and (c) its end slopes are exact for a
//   quadratic (its interior slopes are not: 1.96875 against 2 in the example below);
// - the interval location and linear blend every table of the project uses: the segment of a
//   query found against a linear scan, end values held exactly (lerp is exact at w = 0 and 1),
//   the last knot at or below a query at knots, between them and outside;
// - monotone data give a monotone interpolant: a dense check between the knots, each cell inside
//   [y_i, y_{i+1}], and the Fritsch-Carlson sufficient condition 0 <= d / delta <= 3 at both ends
//   of every cell; the interpolant is C1 and hermite_slope is the derivative of hermite (central
//   differences).
#include "common/interpolation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/random.hpp"

namespace hale {
namespace {

constexpr double kSlopeRelTol = 1e-14;  // hand formula against the code: a few roundings
constexpr int kPointsPerCell = 200;

double value_at(const std::vector<double>& xs, const std::vector<double>& ys,
                const std::vector<double>& ds, double x) {
  return hermite(xs, ys, ds, locate_clamped(xs, x));
}

void expect_slopes(const std::vector<double>& xs, const std::vector<double>& ys,
                   const std::vector<double>& expected) {
  const std::vector<double> d = pchip_slopes(xs, ys);
  ASSERT_EQ(d.size(), expected.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    EXPECT_NEAR(d[i], expected[i], kSlopeRelTol * std::max(1.0, std::abs(expected[i])))
        << "knot " << i;
}

TEST(Pchip, SlopesOfSmallExamplesAgainstTheHandFormula) {
  // Increasing, unequal spacing: h = 1, 2, 1; delta = 1, 1/2, 2.
  //   d_1 = 9 / (5 / 1 + 4 / 0.5) = 9/13,  d_2 = 9 / (4 / 0.5 + 5 / 2) = 6/7,
  //   d_0 = (4 * 1 - 1 * 0.5) / 3 = 7/6,   d_3 = (4 * 2 - 1 * 0.5) / 3 = 5/2.
  expect_slopes({0, 1, 3, 4}, {0, 1, 2, 4}, {7.0 / 6.0, 9.0 / 13.0, 6.0 / 7.0, 2.5});
  // A maximum at x = 2 and both end rules: delta = 0.1, 2.9, -0.5.
  //   d_1 = harmonic mean 2 * 0.1 * 2.9 / 3.0 = 0.58/3; d_2 = 0 (sign change);
  //   d_0 = (3 * 0.1 - 2.9) / 2 = -1.3, against the sign of delta_0: 0;
  //   d_3 = (3 * -0.5 - 2.9) / 2 = -2.2, secants change sign and |d_3| > 3 |delta_2|: -1.5.
  expect_slopes({0, 1, 2, 3}, {0, 0.1, 3, 2.5}, {0.0, 0.58 / 3.0, 0.0, -1.5});
  // Three points of the quadratic x^2 + x: the end slopes are its derivatives 1 and 5 exactly,
  // the interior one the harmonic mean 6 / (3.5 / 1.5 + 2.5 / 3.5) = 1.96875, not f'(0.5) = 2.
  expect_slopes({0, 0.5, 2}, {0, 0.75, 6}, {1.0, 1.96875, 5.0});
  // Two points: the secant at both ends.
  expect_slopes({1, 3}, {2, -1}, {-1.5, -1.5});
}

TEST(Pchip, LinearDataAreReproducedExactly) {
  RandomEngine rng = make_engine(31, 0, RandomStream::kSampling);
  std::vector<double> xs = {-2.0};
  for (int i = 1; i < 12; ++i) xs.push_back(xs.back() + 0.05 + 2.0 * uniform01(rng));
  const double a = 0.7, b = -1.9;
  std::vector<double> ys;
  for (double x : xs) ys.push_back(a + b * x);
  const std::vector<double> d = pchip_slopes(xs, ys);
  for (double di : d) EXPECT_NEAR(di, b, 1e-13);
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (int k = 0; k <= kPointsPerCell; ++k) {
      const double x = xs[i] + (xs[i + 1] - xs[i]) * k / kPointsPerCell;
      worst = std::max(worst, std::abs(value_at(xs, ys, d, x) - (a + b * x)));
      EXPECT_NEAR(hermite_slope(xs, ys, d, locate_clamped(xs, x)), b, 1e-12);
    }
  EXPECT_LT(worst, 1e-13);
}

// Plateaus between rising steps: every knot slope is zero and each step is the smoothstep cubic.
TEST(Pchip, StaircaseDataGiveTheSmoothstepCubicExactly) {
  const std::vector<double> xs = {0.0, 0.5, 1.7, 2.0, 3.5, 3.6, 5.0};
  const std::vector<double> ys = {1.0, 1.0, 4.0, 4.0, 4.5, 4.5, 4.5};
  const std::vector<double> d = pchip_slopes(xs, ys);
  for (double di : d) EXPECT_EQ(di, 0.0);
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    for (int k = 0; k <= kPointsPerCell; ++k) {
      const double t = static_cast<double>(k) / kPointsPerCell;
      const double x = xs[i] + (xs[i + 1] - xs[i]) * t;
      const double s = (x - xs[i]) / (xs[i + 1] - xs[i]);  // t up to the rounding of x
      const double exact = ys[i] + (ys[i + 1] - ys[i]) * (3.0 * s * s - 2.0 * s * s * s);
      EXPECT_NEAR(value_at(xs, ys, d, x), exact, 1e-14) << "x = " << x;
    }
}

// Random monotone data (increasing and decreasing; some flat steps, some steep ones).
TEST(Pchip, MonotoneDataGiveAMonotoneC1Interpolant) {
  RandomEngine rng = make_engine(77, 0, RandomStream::kSampling);
  for (int trial = 0; trial < 20; ++trial) {
    const double direction = trial % 2 ? -1.0 : 1.0;
    std::vector<double> xs = {0.0}, ys = {0.0};
    for (int i = 1; i < 15; ++i) {
      xs.push_back(xs.back() + 0.01 + uniform01(rng));
      const double u = uniform01(rng);
      const double step = u < 0.2 ? 0.0 : (u > 0.9 ? 50.0 * uniform01(rng) : uniform01(rng));
      ys.push_back(ys.back() + direction * step);
    }
    const std::vector<double> d = pchip_slopes(xs, ys);
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const double delta = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]);
      if (delta == 0.0) {
        EXPECT_EQ(d[i], 0.0);
        EXPECT_EQ(d[i + 1], 0.0);
      } else {
        // Fritsch-Carlson: (alpha, beta) in [0, 3]^2 is inside the monotonicity region.
        const double alpha = d[i] / delta, beta = d[i + 1] / delta;
        EXPECT_GE(alpha, 0.0);
        EXPECT_LE(alpha, 3.0 + 1e-12);
        EXPECT_GE(beta, 0.0);
        EXPECT_LE(beta, 3.0 + 1e-12);
      }
      const double lo = std::min(ys[i], ys[i + 1]), hi = std::max(ys[i], ys[i + 1]);
      const double tol = 1e-12 * std::max(1.0, hi - lo);
      double previous = ys[i];
      for (int k = 1; k <= kPointsPerCell; ++k) {
        const double x = xs[i] + (xs[i + 1] - xs[i]) * k / kPointsPerCell;
        const double y = value_at(xs, ys, d, x);
        EXPECT_GE(direction * (y - previous), -tol)
            << "trial " << trial << " cell " << i << " k " << k;
        EXPECT_GE(y, lo - tol);
        EXPECT_LE(y, hi + tol);
        previous = y;
      }
    }
    // C1 at the interior knots: both cells give the knot value and the knot slope.
    for (std::size_t i = 1; i + 1 < xs.size(); ++i) {
      const Segment left{i - 1, 1.0}, right{i, 0.0};
      EXPECT_NEAR(hermite(xs, ys, d, left), ys[i], 1e-12 * std::max(1.0, std::abs(ys[i])));
      EXPECT_NEAR(hermite(xs, ys, d, right), ys[i], 1e-12 * std::max(1.0, std::abs(ys[i])));
      const double scale = std::max(1.0, std::abs(d[i]));
      EXPECT_NEAR(hermite_slope(xs, ys, d, left), d[i], 1e-10 * scale);
      EXPECT_NEAR(hermite_slope(xs, ys, d, right), d[i], 1e-10 * scale);
    }
    // hermite_slope is the derivative of hermite: central differences of step 1e-4 of the cell
    // inside each cell (truncation error (dx/h)^2 of the cell's slope scale, about 1e-8 of it).
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const double h = xs[i + 1] - xs[i];
      const double scale =
          std::max({1.0, std::abs(ys[i + 1] - ys[i]) / h, std::abs(d[i]), std::abs(d[i + 1])});
      for (double t : {0.2, 0.5, 0.8}) {
        const double x = xs[i] + h * t;
        const double dx = 1e-4 * h;
        const double fd = (value_at(xs, ys, d, x + dx) - value_at(xs, ys, d, x - dx)) / (2.0 * dx);
        EXPECT_NEAR(hermite_slope(xs, ys, d, locate_clamped(xs, x)), fd, 1e-6 * scale);
      }
    }
  }
}

// The segment of every query against a plain scan (the first knot above the query, the segment
// before it, end segments outside), and the values held exactly at and beyond the ends.
TEST(TableLookup, LocateAgreesWithAScanAndHoldsTheEndsExactly) {
  const std::vector<double> xs = {-1.0, 0.0, 0.5, 2.0, 7.25};
  const std::vector<double> ys = {0.1, -3.0, 1.0 / 3.0, 2.0, 1e-300};
  for (double x = -3.0; x <= 9.0; x += 0.0625) {
    std::size_t i = 0;
    while (i + 2 < xs.size() && x >= xs[i + 1]) ++i;  // the scan
    const Segment s = locate(xs, x);
    EXPECT_EQ(s.index, i) << x;
    EXPECT_DOUBLE_EQ(s.weight, (x - xs[i]) / (xs[i + 1] - xs[i])) << x;
    const Segment c = locate_clamped(xs, x);
    EXPECT_EQ(c.index, i);
    EXPECT_GE(c.weight, 0.0);
    EXPECT_LE(c.weight, 1.0);
  }
  EXPECT_EQ(interpolate(ys, locate_clamped(xs, -5.0)), ys.front());
  EXPECT_EQ(interpolate(ys, locate_clamped(xs, 100.0)), ys.back());
  for (std::size_t k = 0; k < xs.size(); ++k)  // at every knot, the knot's value exactly
    EXPECT_EQ(interpolate(ys, locate_clamped(xs, xs[k])), ys[k]) << k;
  EXPECT_EQ(lerp(2.0, 5.0, 0.0), 2.0);
  EXPECT_EQ(lerp(1.0 / 3.0, 0.1, 1.0), 0.1);
  EXPECT_EQ(lerp(2.0, 6.0, 0.25), 3.0);
}

TEST(TableLookup, LastKnotAtOrBelow) {
  const std::vector<double> xs = {0.0, 1.0, 2.5};
  EXPECT_EQ(last_at_or_below(xs, -1.0), 0u);
  EXPECT_EQ(last_at_or_below(xs, 0.0), 0u);
  EXPECT_EQ(last_at_or_below(xs, 0.999), 0u);
  EXPECT_EQ(last_at_or_below(xs, 1.0), 1u);
  EXPECT_EQ(last_at_or_below(xs, 2.5), 2u);
  EXPECT_EQ(last_at_or_below(xs, 9.0), 2u);
  EXPECT_EQ(last_at_or_below(std::vector<double>{4.0}, 9.0), 0u);
}

}  // namespace
}  // namespace hale
