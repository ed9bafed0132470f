#pragma once
// 1-D table lookup, the one implementation of the project: where a query lies in a table
// (locate, locate_clamped, last_at_or_below), linear interpolation (lerp, interpolate) and the
// monotone cubic Hermite (pchip_slopes, hermite). The per-call functions allocate nothing and
// never throw; tables are checked once, when they are loaded, with require_strictly_increasing().
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace hale {

// Where a query lies in a table: between xs[index] and xs[index + 1], at `weight` along that
// segment (0 at xs[index], 1 at xs[index + 1]). Outside the table the end segment is used and the
// weight leaves [0, 1], which is linear extrapolation; callers clamp the weight to hold instead.
struct Segment {
  std::size_t index = 0;
  double weight = 0.0;
};

// xs must hold at least two strictly increasing values (checked at load time).
inline Segment locate(std::span<const double> xs, double x) noexcept {
  assert(xs.size() >= 2);
  // upper_bound finds the first knot above x; the segment starts one before it.
  const auto above = std::upper_bound(xs.begin() + 1, xs.end() - 1, x);
  const auto i = static_cast<std::size_t>(above - xs.begin()) - 1;
  return {i, (x - xs[i]) / (xs[i + 1] - xs[i])};
}

// The same segment with the weight limited to [0, 1]: end values are held outside the table.
inline Segment locate_clamped(std::span<const double> xs, double x) noexcept {
  Segment s = locate(xs, x);
  s.weight = std::clamp(s.weight, 0.0, 1.0);
  return s;
}

// The index of the last knot at or below x: 0 below the first, xs.size() - 1 at or above the
// last (xs non-empty and increasing).
inline std::size_t last_at_or_below(std::span<const double> xs, double x) noexcept {
  assert(!xs.empty());
  const auto above = std::upper_bound(xs.begin(), xs.end(), x);
  return above == xs.begin() ? 0 : static_cast<std::size_t>(above - xs.begin()) - 1;
}

// The linear blend (1 - w) a + w b of two values: scalars, or Eigen matrices written into `out`
// without a temporary. Exact at both ends (w = 0 gives a, w = 1 gives b).
template <class T>
[[nodiscard]] inline T lerp(const T& a, const T& b, double w) noexcept {
  return (1.0 - w) * a + w * b;
}
template <class Matrix, class Out>
inline void lerp_into(const Matrix& a, const Matrix& b, double w, Out& out) {
  out = (1.0 - w) * a + w * b;
}

inline double interpolate(std::span<const double> ys, Segment s) noexcept {
  assert(s.index + 1 < ys.size());
  return lerp(ys[s.index], ys[s.index + 1], s.weight);
}

// Node slopes of the monotone piecewise-cubic Hermite interpolant (Fritsch and Carlson 1980, with
// the three-point end formula of Fritsch and Butland as in MATLAB's pchip). Linear interpolation
// has a kink at every node, which a multistep integrator sees as a discontinuity of the right-hand
// side each time a strip's angle of attack crosses one; the Hermite form is C1 and keeps the
// table's monotonicity (no overshoot at stall). xs strictly increasing, at least two points.
inline std::vector<double> pchip_slopes(std::span<const double> xs, std::span<const double> ys) {
  const std::size_t n = xs.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = xs[i + 1] - xs[i];
    delta[i] = (ys[i + 1] - ys[i]) / h[i];
  }
  if (n == 2) return {delta[0], delta[0]};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0.0) continue;  // local extremum: flat
    const double w1 = 2.0 * h[i] + h[i - 1];
    const double w2 = h[i] + 2.0 * h[i - 1];
    d[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
  }
  const auto end_slope = [](double h0, double h1, double d0, double d1) {
    double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0.0)
      s = 0.0;
    else if (d0 * d1 <= 0.0 && std::abs(s) > std::abs(3.0 * d0))
      s = 3.0 * d0;
    return s;
  };
  d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  return d;
}

// The cubic Hermite on a unit cell: values y0, y1 and slopes m0, m1 per cell width, at t in [0, 1],
// and its derivative d/dt.
inline double hermite_unit(double y0, double y1, double m0, double m1, double t) noexcept {
  const double t2 = t * t;
  const double t3 = t2 * t;
  return (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * m0 + (3.0 * t2 - 2.0 * t3) * y1 +
         (t3 - t2) * m1;
}
inline double hermite_unit_slope(double y0, double y1, double m0, double m1, double t) noexcept {
  const double t2 = t * t;
  return (6.0 * t2 - 6.0 * t) * (y0 - y1) + (3.0 * t2 - 4.0 * t + 1.0) * m0 +
         (3.0 * t2 - 2.0 * t) * m1;
}

// Cubic Hermite value on segment s of (xs, ys) with node slopes ds; the weight is clamped to
// [0, 1] by the caller when end values are to be held.
inline double hermite(std::span<const double> xs, std::span<const double> ys,
                      std::span<const double> ds, Segment s) noexcept {
  const std::size_t i = s.index;
  const double h = xs[i + 1] - xs[i];
  return hermite_unit(ys[i], ys[i + 1], h * ds[i], h * ds[i + 1], s.weight);
}

// Derivative dy/dx of the same cubic.
inline double hermite_slope(std::span<const double> xs, std::span<const double> ys,
                            std::span<const double> ds, Segment s) noexcept {
  const std::size_t i = s.index;
  const double h = xs[i + 1] - xs[i];
  return hermite_unit_slope(ys[i], ys[i + 1], h * ds[i], h * ds[i + 1], s.weight) / h;
}

// Throws InputError naming `file` and `column` unless xs has at least `min_points` finite,
// strictly increasing values.
inline void require_strictly_increasing(std::span<const double> xs, const std::string& file,
                                        const std::string& column, std::size_t min_points = 2) {
  if (xs.size() < min_points) {
    throw InputError(file, column, std::to_string(xs.size()) + " rows",
                     "at least " + std::to_string(min_points) + " rows");
  }
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i])) {
      throw InputError(file, column + " row " + std::to_string(i + 1), std::to_string(xs[i]),
                       "a finite number");
    }
    if (i > 0 && !(xs[i] > xs[i - 1])) {
      throw InputError(file, column + " row " + std::to_string(i + 1), std::to_string(xs[i]),
                       "a value above the previous row's " + std::to_string(xs[i - 1]) +
                           " (strictly increasing)");
    }
  }
}

}  // namespace hale
