#include "models/unsteady_aero.hpp"

#include <boost/math/special_functions/bessel.hpp>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "common/error.hpp"

namespace hale::models {
namespace {

using Complex = std::complex<double>;

// Below this k, C(k) - 1 = O(k ln k) is far below double resolution, while Y_1 ~ -2 / (pi k)
// approaches overflow near the bottom of the double range.
constexpr double kTheodorsenTinyK = 1e-300;

std::string number_text(double v) {
  std::ostringstream s;
  s << v + 0.0;  // + 0.0: no "-0"
  return s.str();
}

void require(bool ok, const std::string& key, double value, const std::string& expected) {
  if (!ok) throw InputError("", key, number_text(value), expected);
}

void require_positive(const std::string& key, double value) {
  require(std::isfinite(value) && value > 0.0, key, value, "a finite number > 0");
}

template <std::size_t N>
void validate_fit(const std::string& key, const IndicialLags<N>& f) {
  for (std::size_t j = 0; j < N; ++j) {
    const std::string lag_key = key + ".lags." + std::to_string(j);
    const ExponentialLag& lag = f.lags[j];
    require(std::isfinite(lag.amplitude), lag_key + ".amplitude", lag.amplitude, "a finite number");
    require_positive(lag_key + ".rate", lag.rate);
  }
}

UnsteadyStripInput input_from_vector(double airspeed_mps, double density_kgpm3,
                                     const Eigen::Matrix<double, kUnsteadyStripInputs, 1>& u) {
  UnsteadyStripInput in;
  in.airspeed_mps = airspeed_mps;
  in.density_kgpm3 = density_kgpm3;
  in.wash_34_mps = u(0);
  in.gust_mps = u(1);
  in.plunge_accel_mps2 = u(2);
  in.pitch_rate_radps = u(3);
  in.pitch_accel_radps2 = u(4);
  return in;
}

Eigen::Vector2d outputs(const UnsteadyStripLoads& loads) {
  return {loads.lift_npm, loads.pitch_moment_ea_nmpm};
}

}  // namespace

double wagner_jones(double reduced_time) noexcept {
  return indicial_response(kWagnerJones, reduced_time);
}

double kuessner_least_squares(double reduced_time) noexcept {
  return indicial_response(kKuessnerLeastSquares, reduced_time);
}

std::complex<double> theodorsen_jones(double reduced_frequency) noexcept {
  return indicial_transfer(kWagnerJones, reduced_frequency);
}

std::complex<double> theodorsen_exact(double reduced_frequency) {
  const double k = reduced_frequency;
  require(!std::isnan(k) && k >= 0.0, "reduced_frequency", k, "a number >= 0");
  if (k < kTheodorsenTinyK) return 1.0;
  if (std::isinf(k)) return 0.5;
  namespace bm = boost::math;
  const Complex h0(bm::cyl_bessel_j(0, k), -bm::cyl_neumann(0, k));  // H0^(2) = J0 - i Y0
  const Complex h1(bm::cyl_bessel_j(1, k), -bm::cyl_neumann(1, k));
  return h1 / (h1 + Complex(0.0, 1.0) * h0);
}

void validate_unsteady_strip(const UnsteadyStripSection& section) {
  require_positive("unsteady_strip.semi_chord_m", section.semi_chord_m);
  require(std::isfinite(section.elastic_axis_a), "unsteady_strip.elastic_axis_a",
          section.elastic_axis_a, "a finite number");
  validate_fit("unsteady_strip.wagner", section.wagner);
  validate_fit("unsteady_strip.kuessner", section.kuessner);
}

UnsteadyStripStateSpace unsteady_strip_state_space(const UnsteadyStripSection& section,
                                                   double airspeed_mps, double density_kgpm3) {
  validate_unsteady_strip(section);
  require_positive("airspeed_mps", airspeed_mps);
  require_positive("density_kgpm3", density_kgpm3);
  // Linear in (x, u) at fixed V and rho: each column is the response to one unit vector, exactly,
  // and the matrices cannot drift from the hot-path maths.
  UnsteadyStripStateSpace ss;
  const Eigen::Matrix<double, kUnsteadyStripInputs, 1> no_input =
      Eigen::Matrix<double, kUnsteadyStripInputs, 1>::Zero();
  const UnsteadyStripInput calm = input_from_vector(airspeed_mps, density_kgpm3, no_input);
  for (int j = 0; j < kUnsteadyStripStates; ++j) {
    const UnsteadyStripRates r = unsteady_strip_rates(section, UnsteadyStripState::Unit(j), calm);
    ss.a.col(j) = r.state_dot_mps2;
    ss.c.col(j) = outputs(r.loads);
  }
  for (int j = 0; j < kUnsteadyStripInputs; ++j) {
    const UnsteadyStripInput in = input_from_vector(
        airspeed_mps, density_kgpm3, Eigen::Matrix<double, kUnsteadyStripInputs, 1>::Unit(j));
    const UnsteadyStripRates r = unsteady_strip_rates(section, UnsteadyStripState::Zero(), in);
    ss.b.col(j) = r.state_dot_mps2;
    ss.d.col(j) = outputs(r.loads);
  }
  return ss;
}

}  // namespace hale::models
