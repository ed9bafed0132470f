#pragma once
// The wind of one run in the earth frame: a discrete 1-cos gust frozen in space (each point of the
// aircraft meets it at its own position, so wing and tail see it at different times) plus any
// number of time series (Dryden turbulence, a replayed worst-case wind) that act uniformly over
// the aircraft at time t.
#include <Eigen/Core>

#include <optional>
#include <vector>

#include "models/gust.hpp"
#include "models/wind_series.hpp"

namespace hale::sim {

struct WindField {
  bool enabled = true;
  std::optional<models::GustParams> gust;
  // Earth x of the gust front, set when the gust starts (start_s): the front then lies at the
  // foremost aerodynamic point, so the gust enters smoothly from zero.
  double gust_front_x_e_m = 0.0;
  bool gust_started = false;
  std::vector<models::WindSeries> series;
  // A uniform wind added everywhere (NED); linearisation perturbs it to get the wind input matrix.
  Eigen::Vector3d uniform_e = Eigen::Vector3d::Zero();

  // Air velocity (NED) at earth position r_e and time t.
  [[nodiscard]] Eigen::Vector3d at(double t, const Eigen::Vector3d& r_e) const {
    Eigen::Vector3d w = uniform_e;
    if (!enabled) return w;
    if (gust && gust_started) {
      // The aircraft flies towards +x_e: a point has penetrated the gust by x - x_front.
      const double s = r_e.x() - gust_front_x_e_m;
      w += models::one_minus_cosine_velocity(gust->gradient_m, gust->amplitude_mps, s) *
           gust->direction_e;
    }
    for (const auto& s : series) w += s.velocity_e(t);
    return w;
  }
  [[nodiscard]] bool has_spatial_gust() const { return enabled && gust && gust_started; }
};

}  // namespace hale::sim
