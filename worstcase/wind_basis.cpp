#include "worstcase/wind_basis.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::worstcase {
namespace {
// Linear interpolation of a sampled signal, zero outside its samples.
double sample_at(const iqc::Signal& s, int channel, double t) {
  const auto& ts = s.times_s;
  if (ts.empty() || t < ts.front() || t > ts.back()) return 0.0;
  if (ts.size() == 1) return s.values(0, channel);
  const Segment g = locate(ts, t);
  const auto k = static_cast<Eigen::Index>(g.index);
  return lerp(s.values(k, channel), s.values(k + 1, channel), g.weight);
}
}  // namespace

WindBasis::WindBasis(double t0_s, double t1_s, int nodes) {
  if (nodes < 2 || !(t1_s > t0_s))
    throw LogicError("WindBasis: needs >= 2 nodes on an interval of positive length");
  spacing_ = (t1_s - t0_s) / (nodes - 1);
  for (int i = 0; i < nodes; ++i) times_.push_back(i + 1 == nodes ? t1_s : t0_s + i * spacing_);
}

double WindBasis::l2_norm(const Eigen::VectorXd& c) const {
  // M = h/6 tridiag(1, 4, 1) with h/3 at both ends (exact integral of products of hats).
  const Eigen::Index n = c.size();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double diag = (i == 0 || i == n - 1) ? 2.0 : 4.0;
    sum += diag * c(i) * c(i);
    if (i + 1 < n) sum += 2.0 * c(i) * c(i + 1);
  }
  return std::sqrt(std::max(0.0, sum * spacing_ / 6.0));
}

Eigen::VectorXd WindBasis::solve_mass(const Eigen::VectorXd& g) const {
  // Thomas algorithm on the (diagonally dominant) tridiagonal mass matrix.
  const Eigen::Index n = g.size();
  Eigen::VectorXd c_prime(n), x(n), d(n);
  const double h = spacing_ / 6.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double diag = ((i == 0 || i == n - 1) ? 2.0 : 4.0) * h;
    const double lower = i > 0 ? h : 0.0;
    const double denom = diag - lower * (i > 0 ? c_prime(i - 1) : 0.0);
    c_prime(i) = h / denom;
    d(i) = (g(i) - lower * (i > 0 ? d(i - 1) : 0.0)) / denom;
  }
  x(n - 1) = d(n - 1);
  for (Eigen::Index i = n - 2; i >= 0; --i) x(i) = d(i) - c_prime(i) * x(i + 1);
  return x;
}

Eigen::VectorXd WindBasis::to_sphere(const Eigen::VectorXd& c, double radius) const {
  const double n = l2_norm(c);
  assert(n > 0.0);
  return c * (radius / n);
}

Eigen::VectorXd WindBasis::project(const iqc::Signal& signal, int channel) const {
  const int n = size();
  Eigen::VectorXd load = Eigen::VectorXd::Zero(n);
  constexpr int kSub = 16;  // Simpson panels per basis interval
  for (int i = 0; i + 1 < n; ++i) {
    const double a = times_[static_cast<std::size_t>(i)];
    const double h = (times_[static_cast<std::size_t>(i) + 1] - a) / kSub;
    for (int k = 0; k < kSub; ++k) {
      for (const auto& [frac, weight] :
           {std::pair{0.0, 1.0}, std::pair{0.5, 4.0}, std::pair{1.0, 1.0}}) {
        const double s = (k + frac) / kSub;  // position in the interval, 0..1
        const double d = sample_at(signal, channel, a + (k + frac) * h);
        const double q = weight * h / 6.0 * d;
        load(i) += q * (1.0 - s);
        load(i + 1) += q * s;
      }
    }
  }
  return solve_mass(load);
}

double WindBasis::value(const Eigen::VectorXd& c, double t) const {
  if (t < times_.front() || t > times_.back()) return 0.0;
  const auto k = std::min<std::size_t>(static_cast<std::size_t>((t - times_.front()) / spacing_),
                                       times_.size() - 2);
  const double w = std::clamp((t - times_[k]) / spacing_, 0.0, 1.0);
  return (1.0 - w) * c(static_cast<Eigen::Index>(k)) + w * c(static_cast<Eigen::Index>(k) + 1);
}

}  // namespace hale::worstcase
