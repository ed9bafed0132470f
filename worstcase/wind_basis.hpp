#pragma once
// The finite-dimensional family of wind signals the search optimises over: piecewise-linear
// functions on `nodes` equally spaced times over the horizon [t0, T] (hat functions, the linear
// interpolation that models::WindSeries replays exactly), with the L2[t0, T] norm taken exactly
// through the basis's mass matrix M: ||d||^2 = c' M c.
#include <Eigen/Core>

#include <vector>

#include "iqc/gramian.hpp"

namespace hale::worstcase {

class WindBasis {
 public:
  // nodes >= 2, t1 > t0.
  WindBasis(double t0_s, double t1_s, int nodes);

  [[nodiscard]] int size() const { return static_cast<int>(times_.size()); }
  [[nodiscard]] const std::vector<double>& times_s() const { return times_; }
  [[nodiscard]] double spacing_s() const { return spacing_; }

  // ||c||_M = sqrt(c' M c), the L2 norm of the signal with node values c.
  [[nodiscard]] double l2_norm(const Eigen::VectorXd& c) const;
  // M^-1 g (tridiagonal solve): the Riesz representer of a gradient g = dJ/dc.
  [[nodiscard]] Eigen::VectorXd solve_mass(const Eigen::VectorXd& g) const;
  // c scaled onto the sphere ||c||_M = radius (c != 0).
  [[nodiscard]] Eigen::VectorXd to_sphere(const Eigen::VectorXd& c, double radius) const;
  // The L2-orthogonal projection of a sampled signal (linear between its samples, column
  // `channel`) onto the basis: c = M^-1 (integral phi_i d dt), the integrals by Simpson's rule
  // on each interval of a fine grid.
  [[nodiscard]] Eigen::VectorXd project(const iqc::Signal& signal, int channel = 0) const;
  // The value of the piecewise-linear signal at t (zero outside [t0, T]).
  [[nodiscard]] double value(const Eigen::VectorXd& c, double t) const;

 private:
  std::vector<double> times_;
  double spacing_ = 0.0;
};

}  // namespace hale::worstcase
