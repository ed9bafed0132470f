#include "linearize/mirror_lags.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "common/error.hpp"
#include "models/unsteady_aero.hpp"

namespace hale::linearize {
namespace {

std::string strip_prefix(const std::string& surface, int strip) {
  char number[16];
  std::snprintf(number, sizeof number, "%02d", strip + 1);
  return surface + "_strip" + number + "_";
}

// The strip of the same surface at the mirror image of `j` (y -> -y, same chord), or -1.
int mirror_strip(const models::Aircraft& aircraft, const models::SurfaceInfo& surface, int j) {
  const models::Strip& a = aircraft.strips[static_cast<std::size_t>(surface.first_strip + j)];
  const Eigen::Vector3d image(a.r_b.x(), -a.r_b.y(), a.r_b.z());
  const double tol = 1e-9 * (1.0 + a.r_b.norm());
  for (int k = 0; k < surface.strip_count; ++k) {
    if (k == j) continue;
    const models::Strip& b = aircraft.strips[static_cast<std::size_t>(surface.first_strip + k)];
    if ((b.r_b - image).norm() <= tol && std::abs(b.chord_m - a.chord_m) <= tol) return k;
  }
  return -1;
}

}  // namespace

MirrorLags mirror_lags(const models::Aircraft& aircraft, const sim::StateLayout& layout) {
  MirrorLags out;
  if (layout.aero_lag_count() == 0) return out;
  std::map<std::string, int> index;
  const std::vector<std::string> names = layout.names();
  for (std::size_t i = 0; i < names.size(); ++i) index[names[i]] = static_cast<int>(i);
  for (const models::SurfaceInfo& surface : aircraft.surfaces) {
    int pair = 0;
    for (int j = 0; j < surface.strip_count; ++j) {
      const models::Strip& strip =
          aircraft.strips[static_cast<std::size_t>(surface.first_strip + j)];
      if (!(strip.r_b.y() < 0.0)) continue;  // each pair once, from its left strip
      const int k = mirror_strip(aircraft, surface, j);
      if (k < 0) continue;
      const std::string number = strip_prefix("", pair++).substr(1);  // "strip03_"
      for (const std::string_view lag : models::kUnsteadyStripStateNames) {
        const auto l = index.find(strip_prefix(surface.name, j) + std::string(lag));
        const auto r = index.find(strip_prefix(surface.name, k) + std::string(lag));
        HALE_DEMAND(l != index.end() && r != index.end(), "every strip has its lag states");
        out.pairs.push_back({l->second, r->second});
        out.symmetric_names.push_back(surface.name + "sym_" + number + std::string(lag));
        out.antisymmetric_names.push_back(surface.name + "anti_" + number + std::string(lag));
      }
    }
  }
  return out;
}

void to_mirror_coordinates(PlantLinearization& lin, const MirrorLags& lags) {
  StateSpace& m = lin.model;
  for (std::size_t p = 0; p < lags.pairs.size(); ++p) {
    const int l = lags.pairs[p].left;
    const int r = lags.pairs[p].right;
    // Columns (A T, C T): the symmetric part moves both lags, the antisymmetric part opposite.
    for (Eigen::MatrixXd* x : {&m.a, &m.c}) {
      const Eigen::VectorXd cl = x->col(l), cr = x->col(r);
      x->col(l) = cl + cr;
      x->col(r) = cl - cr;
    }
    // Rows (T^-1 A, T^-1 B): s' = (x_l' + x_r') / 2, a' = (x_l' - x_r') / 2.
    for (Eigen::MatrixXd* x : {&m.a, &m.b}) {
      const Eigen::RowVectorXd rl = x->row(l), rr = x->row(r);
      x->row(l) = 0.5 * (rl + rr);
      x->row(r) = 0.5 * (rl - rr);
    }
    // The operating point and its derivative in the same coordinates (z = T^-1 x).
    for (Eigen::VectorXd* v : {&lin.point.state, &lin.xdot}) {
      const double vl = (*v)(l), vr = (*v)(r);
      (*v)(l) = 0.5 * (vl + vr);
      (*v)(r) = 0.5 * (vl - vr);
    }
    const double magnitude = std::max(lin.state_magnitude(l), lin.state_magnitude(r));
    lin.state_magnitude(l) = lin.state_magnitude(r) = magnitude;
    m.state_names[static_cast<std::size_t>(l)] = lags.symmetric_names[p];
    m.state_names[static_cast<std::size_t>(r)] = lags.antisymmetric_names[p];
  }
}

}  // namespace hale::linearize
