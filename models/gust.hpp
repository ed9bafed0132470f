#pragma once
// Discrete 1-cosine gust (paper Eq. 16, CS/FAR 25.341) and its energy (paper Eq. 17), with the
// one conversion between the spatial energy and the time-domain L2 norm that the Monte-Carlo
// campaign and the IQC bound must share.
#include <Eigen/Core>

#include "common/yaml_access.hpp"

namespace hale::models {

// u = U/2 (1 - cos(pi x / H)) for 0 <= x <= 2H, zero before the gust (x < 0) and after it.
[[nodiscard]] double one_minus_cosine_velocity(double gradient_m, double amplitude_mps,
                                               double penetration_m) noexcept;

// E = integral over 0..2H of u(x)^2 dx = 3/4 U^2 H, in m^3/s^2.
[[nodiscard]] double gust_spatial_energy(double amplitude_mps, double gradient_m) noexcept;

// The amplitude with the given spatial energy: U = sqrt(4 E / (3 H)).
[[nodiscard]] double gust_amplitude_for_energy(double energy_m3ps2, double gradient_m) noexcept;

// THE conversion: a frozen gust met at constant airspeed V has x = V t, so the time-domain
// energy is integral of u(t)^2 dt = E / V (m^2/s), and its L2[0, T] norm is sqrt(E / V) when the
// whole gust lies inside [0, T].
[[nodiscard]] double gust_time_energy_m2ps(double spatial_energy_m3ps2,
                                           double airspeed_mps) noexcept;
[[nodiscard]] double gust_l2_norm(double spatial_energy_m3ps2, double airspeed_mps) noexcept;

struct GustParams {
  double gradient_m = 0.0;     // H, half the gust length
  double amplitude_mps = 0.0;  // U_ds
  double start_time_s = 0.0;   // time at which the aircraft enters the gust
  Eigen::Vector3d direction_e = -Eigen::Vector3d::UnitZ();  // unit NED vector of the wind
};

// Keys: gradient_m, exactly one of amplitude_mps / energy_m3ps2, start_s, direction (up, down,
// head, tail, or a 3-vector in NED that is normalised), sign (1, default, or -1: the gust blows
// against `direction`; a campaign draws it to fly both directions). head and tail are relative to
// the heading_rad of the take-off run (0 = north): a head gust blows against the flight direction.
GustParams load_gust(const YamlMap& map, double heading_rad = 0.0);

// Distance flown into the gust at constant airspeed, V (t - t_start); negative before the gust.
[[nodiscard]] double gust_penetration_m(const GustParams& gust, double time_s,
                                        double airspeed_mps) noexcept;

// Wind velocity of the gust in NED at a penetration distance.
[[nodiscard]] Eigen::Vector3d gust_velocity_e(const GustParams& gust,
                                              double penetration_m) noexcept;

}  // namespace hale::models
