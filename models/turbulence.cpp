#include "models/turbulence.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "common/random.hpp"

namespace hale::models {
namespace {

constexpr double kMetresPerFoot = 0.3048;

// u: first-order Gauss-Markov, exact: x+ = phi x + sigma sqrt(1 - phi^2) n.
struct FirstOrderShaper {
  double phi = 0.0;
  double noise_gain = 0.0;
  double x = 0.0;
  FirstOrderShaper(double sigma, double a, double dt, RandomEngine& engine)
      : phi(std::exp(-a * dt)),
        noise_gain(sigma * std::sqrt(-std::expm1(-2.0 * a * dt))),
        x(sigma * standard_normal(engine)) {}
  double step(RandomEngine& engine) {
    x = phi * x + noise_gain * standard_normal(engine);
    return x;
  }
};

// v, w: y = sigma sqrt(T) (a^2 + sqrt(3) a s) / (s + a)^2 applied to unit white noise, with
// a = V / L = 1 / T. States x1'' + 2 a x1' + a^2 x1 = noise, x2 = x1'; stationary covariance
// P = diag(1/(4 a^3), 1/(4 a)); exact step Phi = exp(A dt), noise covariance Q = P - Phi P Phi^T.
struct SecondOrderShaper {
  Eigen::Matrix2d phi;
  Eigen::Matrix2d noise_factor;  // lower-triangular L with L L^T = Q
  Eigen::RowVector2d output;
  Eigen::Vector2d x;

  SecondOrderShaper(double sigma, double a, double dt, RandomEngine& engine) {
    const double e = std::exp(-a * dt);
    phi << e * (1.0 + a * dt), e * dt, -e * a * a * dt, e * (1.0 - a * dt);
    const Eigen::Matrix2d p =
        Eigen::Vector2d(1.0 / (4.0 * a * a * a), 1.0 / (4.0 * a)).asDiagonal();
    const Eigen::Matrix2d q = p - phi * p * phi.transpose();
    const double l11 = std::sqrt(std::max(q(0, 0), 0.0));
    const double l21 = l11 > 0.0 ? q(1, 0) / l11 : 0.0;
    noise_factor << l11, 0.0, l21, std::sqrt(std::max(q(1, 1) - l21 * l21, 0.0));
    output << sigma * std::sqrt(1.0 / a) * a * a, sigma * std::sqrt(1.0 / a) * std::sqrt(3.0) * a;
    const double n1 = standard_normal(engine);
    const double n2 = standard_normal(engine);
    x << std::sqrt(p(0, 0)) * n1, std::sqrt(p(1, 1)) * n2;
  }
  double step(RandomEngine& engine) {
    const double n1 = standard_normal(engine);
    const double n2 = standard_normal(engine);
    x = phi * x + noise_factor * Eigen::Vector2d(n1, n2);
    return output * x;
  }
  [[nodiscard]] double value() const { return output * x; }
};

double lateral_psd(double sigma, double length, double v, double omega) {
  const double x2 = std::pow(length * omega / v, 2);
  return sigma * sigma * length / (std::numbers::pi * v) * (1.0 + 3.0 * x2) /
         ((1.0 + x2) * (1.0 + x2));
}

// Ranges of the settings: any takeoff, climb or cruise study lies well inside them.
constexpr double kMaxAirspeedMps = 1000.0;
constexpr double kMaxTimeS = 1e4;
constexpr double kMaxSamplePeriodS = 10.0;
constexpr double kMaxAltitudeM = 30000.0;
constexpr double kMaxWindMps = 100.0;
constexpr double kMaxScaleLengthM = 1e4;  // MIL-F-8785C: 533 m above 2000 ft

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("turbulence: " + what);
}

}  // namespace

DrydenParams dryden_low_altitude(double altitude_m, double wind_speed_20ft_mps) {
  const double h_ft = std::clamp(altitude_m / kMetresPerFoot, 10.0, 1000.0);
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenParams p;
  p.length_w_m = h_ft * kMetresPerFoot;
  p.length_u_m = h_ft / std::pow(k, 1.2) * kMetresPerFoot;
  p.length_v_m = p.length_u_m;
  p.sigma_w_mps = 0.1 * wind_speed_20ft_mps;
  p.sigma_u_mps = p.sigma_w_mps / std::pow(k, 0.4);
  p.sigma_v_mps = p.sigma_u_mps;
  return p;
}

double dryden_psd_u(const DrydenParams& p, double airspeed_mps, double omega_radps) {
  const double x = p.length_u_m * omega_radps / airspeed_mps;
  return p.sigma_u_mps * p.sigma_u_mps * 2.0 * p.length_u_m / (std::numbers::pi * airspeed_mps) /
         (1.0 + x * x);
}

double dryden_psd_v(const DrydenParams& p, double airspeed_mps, double omega_radps) {
  return lateral_psd(p.sigma_v_mps, p.length_v_m, airspeed_mps, omega_radps);
}

double dryden_psd_w(const DrydenParams& p, double airspeed_mps, double omega_radps) {
  return lateral_psd(p.sigma_w_mps, p.length_w_m, airspeed_mps, omega_radps);
}

TurbulenceSettings load_turbulence(const YamlMap& map, double heading_rad) {
  map.allow_only({"airspeed_mps", "start_s", "duration_s", "sample_period_s", "altitude_m",
                  "wind_speed_20ft_mps", "sigma_u_mps", "sigma_v_mps", "sigma_w_mps", "length_u_m",
                  "length_v_m", "length_w_m"});
  TurbulenceSettings s;
  s.airspeed_mps = map.positive_at_most("airspeed_mps", kMaxAirspeedMps);
  s.start_time_s = map.number_in("start_s", 0.0, kMaxTimeS);
  s.duration_s = map.positive_at_most("duration_s", kMaxTimeS);
  s.sample_period_s = map.positive_at_most("sample_period_s", kMaxSamplePeriodS);
  if (s.duration_s / s.sample_period_s > 1e8) {
    map.fail("sample_period_s", std::to_string(s.sample_period_s),
             "a period giving at most 1e8 samples over duration_s");
  }
  s.heading_rad = heading_rad;
  const bool low_altitude = map.has("altitude_m") || map.has("wind_speed_20ft_mps");
  DrydenParams& p = s.intensity;
  if (low_altitude) {
    p = dryden_low_altitude(map.number_in("altitude_m", 0.0, kMaxAltitudeM),
                            map.number_in("wind_speed_20ft_mps", 0.0, kMaxWindMps));
  }
  const auto value = [&](const char* key, double& field, bool length) {
    if (!low_altitude || map.has(key))
      field = length ? map.positive_at_most(key, kMaxScaleLengthM)
                     : map.number_in(key, 0.0, kMaxWindMps);
  };
  value("sigma_u_mps", p.sigma_u_mps, false);
  value("sigma_v_mps", p.sigma_v_mps, false);
  value("sigma_w_mps", p.sigma_w_mps, false);
  value("length_u_m", p.length_u_m, true);
  value("length_v_m", p.length_v_m, true);
  value("length_w_m", p.length_w_m, true);
  return s;
}

WindSeries generate_dryden_series(const TurbulenceSettings& s, std::uint64_t master_seed,
                                  std::uint64_t run_index) {
  const DrydenParams& p = s.intensity;
  require(s.airspeed_mps > 0.0, "airspeed_mps must be > 0");
  require(s.sample_period_s > 0.0 && s.duration_s > 0.0,
          "duration_s and sample_period_s must be > 0");
  require(p.length_u_m > 0.0 && p.length_v_m > 0.0 && p.length_w_m > 0.0,
          "scale lengths must be > 0");
  require(p.sigma_u_mps >= 0.0 && p.sigma_v_mps >= 0.0 && p.sigma_w_mps >= 0.0,
          "intensities must be >= 0");
  const double dt = s.sample_period_s;
  const auto steps = static_cast<std::size_t>(std::llround(s.duration_s / dt));
  require(steps >= 1, "duration_s must cover at least one sample period");

  RandomEngine engine = make_engine(master_seed, run_index, RandomStream::kTurbulence);
  const double v = s.airspeed_mps;
  FirstOrderShaper u(p.sigma_u_mps, v / p.length_u_m, dt, engine);
  SecondOrderShaper lat(p.sigma_v_mps, v / p.length_v_m, dt, engine);
  SecondOrderShaper vert(p.sigma_w_mps, v / p.length_w_m, dt, engine);

  const double c = std::cos(s.heading_rad);
  const double sn = std::sin(s.heading_rad);
  std::vector<double> time(steps + 1);
  std::vector<Eigen::Vector3d> wind(steps + 1);
  double wu = u.x;
  double wv = lat.value();
  double ww = vert.value();
  for (std::size_t k = 0; k <= steps; ++k) {
    if (k > 0) {
      wu = u.step(engine);
      wv = lat.step(engine);
      ww = vert.step(engine);
    }
    time[k] = s.start_time_s + static_cast<double>(k) * dt;
    wind[k] = Eigen::Vector3d(c * wu - sn * wv, sn * wu + c * wv, ww);
  }
  return {std::move(time), wind, "generated turbulence"};
}

}  // namespace hale::models
