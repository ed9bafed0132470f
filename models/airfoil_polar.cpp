#include "models/airfoil_polar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::models {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kGridStepDeg = 0.1;

// Table value at xi, end values held outside (the table covers the full circle anyway).
double table_at(const std::vector<double>& x, const std::vector<double>& y, double xi) {
  return interpolate(y, locate_clamped(x, xi));
}

}  // namespace

AirfoilPolar::AirfoilPolar(std::string name, const std::vector<double>& alpha_rad,
                           const std::vector<double>& cl, const std::vector<double>& cd,
                           const std::vector<double>& cm)
    : name_(std::move(name)), step_rad_(kGridStepDeg * kPi / 180.0), inv_step_(1.0 / step_rad_) {
  const auto n = static_cast<std::size_t>(std::lround(360.0 / kGridStepDeg)) + 1;
  const std::vector<double>* source[3] = {&cl, &cd, &cm};
  std::vector<double>* values[3] = {&cl_, &cd_, &cm_};
  std::vector<double>* slopes[3] = {&dcl_, &dcd_, &dcm_};
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> d = pchip_slopes(alpha_rad, *source[c]);
    values[c]->resize(n);
    slopes[c]->resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double a = -kPi + static_cast<double>(i) * step_rad_;
      const Segment seg = locate_clamped(alpha_rad, a);
      (*values[c])[i] = hermite(alpha_rad, *source[c], d, seg);
      (*slopes[c])[i] = hermite_slope(alpha_rad, *source[c], d, seg) * step_rad_;
    }
  }
  // Attached-flow characteristics from the source table: the first c_l maximum above zero lift.
  const double deg = kPi / 180.0;
  double best = -1e9;
  for (std::size_t i = 0; i < alpha_rad.size(); ++i) {
    if (alpha_rad[i] < -5.0 * deg || alpha_rad[i] > 30.0 * deg) continue;
    if (cl[i] > best) {
      best = cl[i];
      stall_alpha_rad_ = alpha_rad[i];
    }
  }
  cl_max_ = best;
  const double a1 = -2.0 * deg;
  const double a2 = 4.0 * deg;
  lift_slope_ = (table_at(alpha_rad, cl, a2) - table_at(alpha_rad, cl, a1)) / (a2 - a1);
  zero_lift_alpha_ = a1 - table_at(alpha_rad, cl, a1) / lift_slope_;
}

AirfoilPolar load_airfoil_polar(const std::string& path) {
  const CsvTable t = read_csv(path);
  t.allow_only(path, {"alpha_deg", "cl", "cd", "cm"});
  // A section coefficient beyond a few units is no airfoil (thin-plate theory peaks near 2).
  constexpr double kMaxSectionCoefficient = 10.0;
  const Eigen::VectorXd a = t.col("alpha_deg", path);
  const Eigen::VectorXd cl = t.col_in("cl", path, -kMaxSectionCoefficient, kMaxSectionCoefficient);
  const Eigen::VectorXd cd = t.col_in("cd", path, 0.0, kMaxSectionCoefficient);
  const Eigen::VectorXd cm = t.col_in("cm", path, -kMaxSectionCoefficient, kMaxSectionCoefficient);
  if (a.size() < 4)
    throw InputError(path, "alpha_deg", std::to_string(a.size()) + " rows", "at least 4 rows");
  std::vector<double> ar(a.size()), clv(a.size()), cdv(a.size()), cmv(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (i > 0 && !(a(i) > a(i - 1)))
      throw InputError(path, "alpha_deg", std::to_string(a(i)),
                       "strictly increasing angles (row " + std::to_string(i + 1) + ")");
    if (!(cd(i) > 0.0))
      throw InputError(path, "cd", std::to_string(cd(i)), "a drag coefficient > 0");
    ar[static_cast<std::size_t>(i)] = a(i) * kPi / 180.0;
    clv[static_cast<std::size_t>(i)] = cl(i);
    cdv[static_cast<std::size_t>(i)] = cd(i);
    cmv[static_cast<std::size_t>(i)] = cm(i);
  }
  if (a(0) > -180.0 + 1e-9 || a(a.size() - 1) < 180.0 - 1e-9)
    throw InputError(path, "alpha_deg",
                     std::to_string(a(0)) + ".." + std::to_string(a(a.size() - 1)),
                     "a table covering -180..180 deg (post-stall included)");
  std::string name = path.substr(path.find_last_of('/') + 1);
  return {name, ar, clv, cdv, cmv};
}

}  // namespace hale::models
