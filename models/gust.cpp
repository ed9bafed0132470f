#include "models/gust.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

namespace hale::models {

double one_minus_cosine_velocity(double gradient_m, double amplitude_mps,
                                 double penetration_m) noexcept {
  assert(gradient_m > 0.0);
  if (penetration_m < 0.0 || penetration_m > 2.0 * gradient_m) return 0.0;
  return 0.5 * amplitude_mps * (1.0 - std::cos(std::numbers::pi * penetration_m / gradient_m));
}

double gust_spatial_energy(double amplitude_mps, double gradient_m) noexcept {
  return 0.75 * amplitude_mps * amplitude_mps * gradient_m;
}

double gust_amplitude_for_energy(double energy_m3ps2, double gradient_m) noexcept {
  assert(energy_m3ps2 >= 0.0 && gradient_m > 0.0);
  return std::sqrt(4.0 * energy_m3ps2 / (3.0 * gradient_m));
}

double gust_time_energy_m2ps(double spatial_energy_m3ps2, double airspeed_mps) noexcept {
  assert(airspeed_mps > 0.0);
  return spatial_energy_m3ps2 / airspeed_mps;
}

double gust_l2_norm(double spatial_energy_m3ps2, double airspeed_mps) noexcept {
  return std::sqrt(gust_time_energy_m2ps(spatial_energy_m3ps2, airspeed_mps));
}

namespace {
// Certification gusts have gradients of 9 to 107 m (30 to 350 ft) and design velocities below
// 30 m/s; the ranges leave room for any study while refusing typos and unit slips.
constexpr double kMinGradientM = 1.0;
constexpr double kMaxGradientM = 500.0;
constexpr double kMaxAmplitudeMps = 100.0;
constexpr double kMaxEnergyM3ps2 = 1e7;  // 3/4 U^2 H with U = 100 m/s and H = 500 m is 3.75e6
constexpr double kMaxStartS = 1e4;
}  // namespace

GustParams load_gust(const YamlMap& map, double heading_rad) {
  map.allow_only({"gradient_m", "amplitude_mps", "energy_m3ps2", "start_s", "direction", "sign"});
  GustParams g;
  g.gradient_m = map.number_in("gradient_m", kMinGradientM, kMaxGradientM);
  const bool has_amplitude = map.has("amplitude_mps");
  if (has_amplitude == map.has("energy_m3ps2")) {
    map.fail(has_amplitude ? "energy_m3ps2" : "amplitude_mps",
             has_amplitude ? "both given" : "<missing>",
             "exactly one of amplitude_mps and energy_m3ps2");
  }
  g.amplitude_mps = has_amplitude
                        ? map.number_in("amplitude_mps", -kMaxAmplitudeMps, kMaxAmplitudeMps)
                        : gust_amplitude_for_energy(
                              map.number_in("energy_m3ps2", 0.0, kMaxEnergyM3ps2), g.gradient_m);
  g.start_time_s = map.number_in("start_s", 0.0, kMaxStartS);

  const Eigen::Vector3d forward_e(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  if (map.node()["direction"].IsSequence()) {
    const auto v = map.numbers("direction");
    const Eigen::Vector3d d =
        v.size() == 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d::Zero();
    if (!(d.norm() > 1e-9)) map.fail("direction", "<list>", "a non-zero NED vector of 3 numbers");
    g.direction_e = d.normalized();
  } else {
    const std::string word = map.choice("direction", {"up", "down", "head", "tail"});
    if (word == "up") g.direction_e = -Eigen::Vector3d::UnitZ();
    if (word == "down") g.direction_e = Eigen::Vector3d::UnitZ();
    if (word == "head") g.direction_e = -forward_e;
    if (word == "tail") g.direction_e = forward_e;
  }
  // A number rather than a word so that a campaign can draw it (a discrete dispersion of -1, 1).
  const double sign = map.number("sign", 1.0);
  if (sign != 1.0 && sign != -1.0)
    map.fail("sign", std::to_string(sign), "1 (along direction) or -1 (against it)");
  g.direction_e *= sign;
  return g;
}

double gust_penetration_m(const GustParams& gust, double time_s, double airspeed_mps) noexcept {
  return airspeed_mps * (time_s - gust.start_time_s);
}

Eigen::Vector3d gust_velocity_e(const GustParams& gust, double penetration_m) noexcept {
  return one_minus_cosine_velocity(gust.gradient_m, gust.amplitude_mps, penetration_m) *
         gust.direction_e;
}

}  // namespace hale::models
