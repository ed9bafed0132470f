#include "models/gust.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "common/error.hpp"

namespace hale::models {
namespace {

// Composite Simpson rule, an independent quadrature of the energy integrals.
double simpson(const std::function<double(double)>& f, double a, double b, int intervals) {
  const double h = (b - a) / intervals;
  double sum = f(a) + f(b);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

constexpr double kEnergyRelTol = 1e-9;

TEST(Gust, ProfileIsZeroOutsideAndPeaksAtTheGradientDistance) {
  const double h = 20.0;
  const double u = 0.4;
  EXPECT_EQ(one_minus_cosine_velocity(h, u, -0.1), 0.0);
  EXPECT_EQ(one_minus_cosine_velocity(h, u, 2.0 * h + 1e-9), 0.0);
  EXPECT_EQ(one_minus_cosine_velocity(h, u, 1e3), 0.0);
  EXPECT_NEAR(one_minus_cosine_velocity(h, u, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(one_minus_cosine_velocity(h, u, h), u, 1e-15);
  EXPECT_NEAR(one_minus_cosine_velocity(h, u, 0.5 * h), 0.5 * u, 1e-15);
  EXPECT_NEAR(one_minus_cosine_velocity(h, u, 2.0 * h), 0.0, 1e-15);
}

TEST(Gust, SpatialEnergyIntegralEqualsThreeQuartersUSquaredH) {
  for (double h : {5.0, 12.5, 35.0}) {
    const double u = 0.7;
    const double quadrature =
        simpson([&](double x) { return std::pow(one_minus_cosine_velocity(h, u, x), 2); }, 0.0,
                2.0 * h, 2000);
    EXPECT_NEAR(quadrature / gust_spatial_energy(u, h), 1.0, kEnergyRelTol) << h;
    EXPECT_NEAR(gust_spatial_energy(u, h), 0.75 * u * u * h, 1e-15);
  }
}

TEST(Gust, ConstantEnergyAmplitudeReproducesTheEnergyForAllGradients) {
  constexpr double kEnergy = 1.2;  // paper default, m^3/s^2
  for (double h = 5.0; h <= 35.0; h += 2.5) {
    const double u = gust_amplitude_for_energy(kEnergy, h);
    EXPECT_NEAR(gust_spatial_energy(u, h) / kEnergy, 1.0, 1e-14) << h;
    const double quadrature =
        simpson([&](double x) { return std::pow(one_minus_cosine_velocity(h, u, x), 2); }, 0.0,
                2.0 * h, 2000);
    EXPECT_NEAR(quadrature / kEnergy, 1.0, kEnergyRelTol) << h;
  }
  // Longer gusts of the same energy are weaker: U scales with 1/sqrt(H).
  EXPECT_NEAR(gust_amplitude_for_energy(kEnergy, 5.0) / gust_amplitude_for_energy(kEnergy, 20.0),
              2.0, 1e-14);
}

TEST(Gust, TimeDomainEnergyIsSpatialEnergyOverAirspeed) {
  constexpr double kEnergy = 1.2;
  for (double v : {9.0, 10.0, 11.0}) {
    for (double h : {5.0, 35.0}) {
      GustParams g;
      g.gradient_m = h;
      g.amplitude_mps = gust_amplitude_for_energy(kEnergy, h);
      g.start_time_s = 8.0;
      const double t_end = g.start_time_s + 2.0 * h / v;
      // Integral of |u(t)|^2 dt of the gust met at constant airspeed, independently in time.
      const double quadrature = simpson(
          [&](double t) { return gust_velocity_e(g, gust_penetration_m(g, t, v)).squaredNorm(); },
          g.start_time_s, t_end, 4000);
      EXPECT_NEAR(quadrature / gust_time_energy_m2ps(kEnergy, v), 1.0, kEnergyRelTol);
      EXPECT_NEAR(gust_l2_norm(kEnergy, v), std::sqrt(quadrature), 1e-9);
    }
  }
}

TEST(Gust, LoadsAmplitudeOrEnergyAndDirections) {
  const GustParams a = load_gust(YamlMap(
      YAML::Load("{gradient_m: 10, amplitude_mps: 0.5, start_s: 8, direction: up}"), "g.yaml"));
  EXPECT_EQ(a.direction_e, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(a.amplitude_mps, 0.5);
  EXPECT_EQ(a.start_time_s, 8.0);
  const GustParams e = load_gust(
      YamlMap(YAML::Load("{gradient_m: 30, energy_m3ps2: 1.2, start_s: 8, direction: head}"),
              "g.yaml"),
      std::numbers::pi / 2.0);  // flying east: a head gust blows towards the west
  EXPECT_NEAR(gust_spatial_energy(e.amplitude_mps, e.gradient_m), 1.2, 1e-14);
  EXPECT_NEAR((e.direction_e - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-15);
  const GustParams v = load_gust(
      YamlMap(YAML::Load("{gradient_m: 30, energy_m3ps2: 1.2, start_s: 8, direction: [3, 0, -4]}"),
              "g.yaml"));
  EXPECT_NEAR((v.direction_e - Eigen::Vector3d(0.6, 0, -0.8)).norm(), 0.0, 1e-15);
}

TEST(Gust, SignMinusOneReversesTheDirection) {
  // "up" with sign -1 is the downdraft "down" (NED +z); the amplitude keeps its energy.
  const GustParams down = load_gust(YamlMap(
      YAML::Load("{gradient_m: 10, energy_m3ps2: 1.2, start_s: 8, direction: up, sign: -1}"),
      "g.yaml"));
  EXPECT_EQ(down.direction_e, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(gust_spatial_energy(down.amplitude_mps, down.gradient_m), 1.2, 1e-14);
  EXPECT_GT(gust_velocity_e(down, 10.0).z(), 0.0);  // mid-gust: blowing down
}

TEST(Gust, BadInputNamesTheKey) {
  const auto expect_key = [](const std::string& text, const std::string& key) {
    try {
      (void)load_gust(YamlMap(YAML::Load(text), "gust.yaml", "wind.gust"));
      ADD_FAILURE() << "expected InputError for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("{gradient_m: 10, amplitude_mps: 1, energy_m3ps2: 1, start_s: 8, direction: up}",
             "wind.gust.energy_m3ps2");
  expect_key("{gradient_m: 10, start_s: 8, direction: up}", "wind.gust.amplitude_mps");
  expect_key("{gradient_m: -1, amplitude_mps: 1, start_s: 8, direction: up}",
             "wind.gust.gradient_m");
  expect_key("{gradient_m: 10, amplitude_mps: 1, start_s: 8, direction: sideways}",
             "wind.gust.direction");
  expect_key("{gradient_m: 10, amplitude_mps: 1, start_s: 8, direction: [0, 0]}",
             "wind.gust.direction");
  expect_key("{gradient_m: 10, amplitude_mps: 1, start_time: 8, direction: up}",
             "wind.gust.start_time");
  expect_key("{gradient_m: 10, amplitude_mps: 1, start_s: 8, direction: up, sign: 0.5}",
             "wind.gust.sign");
}

}  // namespace
}  // namespace hale::models
