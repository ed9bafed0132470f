#pragma once
// Section polar c_l, c_d, c_m(alpha) over the full circle, read from a CSV table
// (alpha_deg, cl, cd, cm) that includes the post-stall range. For the right-hand side it is
// resampled once, at load, onto a uniform 0.1 deg grid of values and slopes of the table's monotone
// cubic (PCHIP) interpolant, so that a lookup is one index computation and one cubic Hermite blend
// (no search in the hot loop). The coefficients are C1 in alpha: a kink at every table node would
// make the integrator restart its order each time a strip's angle crosses one.
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "common/interpolation.hpp"

namespace hale::models {

struct PolarPoint {
  double cl;
  double cd;
  double cm;
};

class AirfoilPolar {
 public:
  // alpha_rad must be strictly increasing and cover [-pi, pi].
  AirfoilPolar(std::string name, const std::vector<double>& alpha_rad,
               const std::vector<double>& cl, const std::vector<double>& cd,
               const std::vector<double>& cm);

  // Any alpha; wrapped into [-pi, pi). Inline: the strips' loop calls them several times each.
  [[nodiscard]] PolarPoint at(double alpha_rad) const noexcept {
    const auto [i, t] = cell_of(alpha_rad);
    return {hermite_unit(cl_[i], cl_[i + 1], dcl_[i], dcl_[i + 1], t),
            hermite_unit(cd_[i], cd_[i + 1], dcd_[i], dcd_[i + 1], t),
            hermite_unit(cm_[i], cm_[i + 1], dcm_[i], dcm_[i + 1], t)};
  }
  // c_l alone and its slope [1/rad]: the inner loop of the induced-angle iteration.
  [[nodiscard]] double lift(double alpha_rad, double& slope_per_rad) const noexcept {
    const auto [i, t] = cell_of(alpha_rad);
    slope_per_rad = hermite_unit_slope(cl_[i], cl_[i + 1], dcl_[i], dcl_[i + 1], t) * inv_step_;
    return hermite_unit(cl_[i], cl_[i + 1], dcl_[i], dcl_[i + 1], t);
  }

  // Largest c_l in attached flow and its angle (the stall angle), from the source table.
  [[nodiscard]] double cl_max() const { return cl_max_; }
  [[nodiscard]] double stall_alpha_rad() const { return stall_alpha_rad_; }
  // Lift-curve slope and zero-lift angle, fitted on [-2, 4] deg of the source table.
  [[nodiscard]] double lift_slope_per_rad() const { return lift_slope_; }
  [[nodiscard]] double zero_lift_alpha_rad() const { return zero_lift_alpha_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  struct Cell {
    std::size_t index;
    double t;  // position in the cell, [0, 1)
  };
  [[nodiscard]] Cell cell_of(double alpha_rad) const noexcept {
    // Wrap into [-pi, pi) only when needed: std::remainder is slow and the hot path rarely
    // leaves.
    constexpr double kPi = std::numbers::pi;
    double a = alpha_rad;
    if (a < -kPi || a >= kPi) a -= 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi));
    const double x = (a + kPi) * inv_step_;
    auto i = static_cast<std::size_t>(x);
    if (i >= cl_.size() - 1) i = cl_.size() - 2;
    return {i, x - static_cast<double>(i)};
  }

  std::string name_;
  double step_rad_;
  double inv_step_;
  // Values and slopes per radian at the grid nodes; the slopes are pre-multiplied by the step.
  std::vector<double> cl_, cd_, cm_;
  std::vector<double> dcl_, dcd_, dcm_;
  double cl_max_ = 0.0;
  double stall_alpha_rad_ = 0.0;
  double lift_slope_ = 0.0;
  double zero_lift_alpha_ = 0.0;
};

// Reads a polar CSV; validates columns, monotonic alpha, coverage of -180..180 deg and cd > 0.
AirfoilPolar load_airfoil_polar(const std::string& path);

}  // namespace hale::models
