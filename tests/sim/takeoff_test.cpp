// The nominal closed-loop takeoff against the scenario's requirements (paper Sec. IV and the
// design targets): 5-9 m at 15 s, no ground contact after release, the wing at least 2 deg below
// its stall angle, the elevator inside its limits; and the sensor models' effect on the result.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kStallMarginDeg = 2.0;

SimulationResult takeoff(const Overrides& o = {}) {
  return simulate(load_scenario(testing::source_path("data/scenarios/takeoff.yaml"), o));
}

TEST(Takeoff, NominalTakeoffMeetsTheScenarioRequirements) {
  const SimulationResult r = takeoff();
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  const auto h = r.column("altitude_m");
  EXPECT_GE(h(h.size() - 1), 5.0);
  EXPECT_LE(h(h.size() - 1), 9.0);
  const double release_altitude = 1.5;
  EXPECT_GE(r.min_altitude_after_release_m, release_altitude - 0.5)
      << "no sink towards the ground after release";
  const auto alpha = r.column("alpha_deg");
  const Scenario scenario = load_scenario(testing::source_path("data/scenarios/takeoff.yaml"));
  const auto& ac = *scenario.aircraft;
  const double stall_deg = ac.polars[0].stall_alpha_rad() * kRadToDeg;
  EXPECT_LT(alpha.maxCoeff(), stall_deg - kStallMarginDeg);
  const auto elevator = r.column("elevator_deg");
  const auto& act = ac.actuators[0];
  EXPECT_GT(elevator.minCoeff(), act.min_rad * kRadToDeg);
  EXPECT_LT(elevator.maxCoeff(), act.max_rad * kRadToDeg);
  // The release event is reported at the scenario's time.
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().name, "release");
  EXPECT_NEAR(r.events.front().time_s, 5.0, 1e-12);
}

double rms(const Eigen::VectorXd& v) {
  return std::sqrt(v.squaredNorm() / static_cast<double>(v.size()));
}

// The rows of `r` recorded while on the trailer (t < release): the aircraft is held there, so a
// measured signal differs between two runs by their noise alone.
Eigen::VectorXd on_trailer(const SimulationResult& r, const std::string& channel,
                           double release_s) {
  const auto t = r.column("time_s");
  const auto v = r.column(channel);
  Eigen::Index n = 0;
  while (n < t.size() && t(n) < release_s - 1e-9) ++n;
  return v.head(n);
}

// Sensor noise (models/sensor.hpp): white, one-sided PSD N^2 up to the Nyquist frequency, so one
// sample has sigma = N / sqrt(2 dt); independent for another seed. Checked against that truth on
// the measured pitch attitude, and on the elevator command it drives: at least the direct path
// k_theta sigma_theta of the pitch law (fcs/control_laws.hpp), and linear in the noise (twice
// every density, twice the change, for the same seed).
TEST(Takeoff, SensorNoiseIsDeterministicForASeedAndChangesWithIt) {
  const Overrides base = {{"scenario.timeline.end_s", "8"}};
  auto with = [&](Overrides extra) {
    Overrides o = base;
    o.insert(o.end(), extra.begin(), extra.end());
    return o;
  };
  const Scenario scenario =
      load_scenario(testing::source_path("data/scenarios/takeoff.yaml"), base);
  const SimulationResult a = takeoff(base);
  const SimulationResult b = takeoff(base);
  const SimulationResult c = takeoff(with({{"scenario.sensors.seed", "2"}}));
  const SimulationResult quiet = takeoff(with({{"scenario.sensors.noise", "false"}}));
  // The same seed with every noise density doubled (file keys and units of sensors.yaml).
  struct NoiseKey {
    models::SensorChannel channel;
    const char* key;
    double si_per_file_unit;
  };
  constexpr double kDeg = std::numbers::pi / 180.0;
  const NoiseKey keys[] = {
      {models::SensorChannel::kPitchRate, "pitch_rate.noise_dps_per_sqrt_hz", kDeg},
      {models::SensorChannel::kPitch, "pitch.noise_deg_per_sqrt_hz", kDeg},
      {models::SensorChannel::kRoll, "roll.noise_deg_per_sqrt_hz", kDeg},
      {models::SensorChannel::kRollRate, "roll_rate.noise_dps_per_sqrt_hz", kDeg},
      {models::SensorChannel::kYawRate, "yaw_rate.noise_dps_per_sqrt_hz", kDeg},
      {models::SensorChannel::kVeas, "veas.noise_mps_per_sqrt_hz", 1.0},
      {models::SensorChannel::kAltitude, "altitude.noise_m_per_sqrt_hz", 1.0},
      {models::SensorChannel::kClimbRate, "climb_rate.noise_mps_per_sqrt_hz", 1.0}};
  Overrides twice;
  for (const NoiseKey& k : keys) {
    std::ostringstream v;
    v.precision(17);
    v << 2.0 * scenario.aircraft->sensors[k.channel].noise_density / k.si_per_file_unit;
    twice.push_back({std::string("aircraft.sensors.") + k.key, v.str()});
  }
  const SimulationResult doubled = takeoff(with(twice));
  for (const SimulationResult* r : {&a, &b, &c, &quiet, &doubled})
    ASSERT_EQ(r->status, RunStatus::kOk) << r->reason;
  ASSERT_EQ(a.history.rows(), b.history.rows());
  EXPECT_TRUE((a.history.array() == b.history.array()).all()) << "same seed, bit-identical";

  const double dt = scenario.sample_period_s;
  const double n_theta = scenario.aircraft->sensors[models::SensorChannel::kPitch].noise_density;
  const double sigma_theta = n_theta / std::sqrt(2.0 * dt);  // rad per sample
  ASSERT_GT(sigma_theta, 0.0);
  const double release = scenario.release_s;
  const std::string pitch = "measured_pitch_rad";
  const double noise_a = rms(on_trailer(a, pitch, release) - on_trailer(quiet, pitch, release));
  const double noise_ac = rms(on_trailer(a, pitch, release) - on_trailer(c, pitch, release));
  const auto samples = on_trailer(a, pitch, release).size();
  std::printf(
      "[ measured ] pitch noise on the trailer (%ld samples): %.4g rad against sigma %.4g; "
      "seed 1 - seed 2: %.4g against sqrt(2) sigma %.4g\n",
      static_cast<long>(samples), noise_a, sigma_theta, noise_ac, std::sqrt(2.0) * sigma_theta);
  // The sampling error of an rms of 250 independent samples is 1/sqrt(2 * 250) = 4.5 %.
  EXPECT_NEAR(noise_a / sigma_theta, 1.0, 0.15);
  EXPECT_NEAR(noise_ac / (std::sqrt(2.0) * sigma_theta), 1.0, 0.15)
      << "another seed: independent noise";

  // The elevator command after release, where the laws fly on the noisy measurements.
  auto after_release = [&](const SimulationResult& r) {
    const auto t = r.column("time_s");
    const auto e = r.column("elevator_cmd_deg");
    Eigen::Index first = 0;
    while (first < t.size() && t(first) < release) ++first;
    return Eigen::VectorXd(e.tail(e.size() - first) * (std::numbers::pi / 180.0));
  };
  const Eigen::VectorXd e_quiet = after_release(quiet);
  const Eigen::VectorXd de = after_release(a) - e_quiet;
  const Eigen::VectorXd de2 = after_release(doubled) - e_quiet;
  const Eigen::VectorXd de_c = after_release(c) - e_quiet;
  const Eigen::VectorXd de_seed = after_release(a) - after_release(c);
  const double direct = scenario.laws->pitch.k_theta * sigma_theta;  // rad of elevator
  std::printf(
      "[ measured ] elevator command noise after release: %.4g rad (direct path k_theta "
      "sigma %.4g); seed 1 - seed 2: %.4g against %.4g for independent noises; doubled "
      "densities: %.4g, linearity error %.2e\n",
      rms(de), direct, rms(de_seed), std::hypot(rms(de), rms(de_c)), rms(de2),
      rms(de2 - 2.0 * de) / rms(2.0 * de));
  EXPECT_GT(rms(de), 0.9 * direct) << "at least the attitude noise through k_theta";
  EXPECT_LT(rms(de), 2.0 * direct) << "the other paths are filtered: the same order";
  // Independent noises: the variances of the two responses add.
  EXPECT_NEAR(rms(de_seed) / std::hypot(rms(de), rms(de_c)), 1.0, 0.2) << "another seed";
  EXPECT_LT(rms(de2 - 2.0 * de), 0.01 * rms(2.0 * de)) << "linear in the noise at this level";
}

TEST(Takeoff, SensorDelayChangesTheResponse) {
  const Overrides base = {{"scenario.timeline.end_s", "9"}, {"scenario.sensors.noise", "false"}};
  Overrides delayed = base;
  delayed.push_back({"aircraft.sensors.pitch_rate.delay_s", "0.1"});
  const SimulationResult a = takeoff(base);
  const SimulationResult b = takeoff(delayed);
  ASSERT_EQ(a.status, RunStatus::kOk) << a.reason;
  ASSERT_EQ(b.status, RunStatus::kOk) << b.reason;
  EXPECT_GT((a.column("elevator_deg") - b.column("elevator_deg")).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace hale::sim
