#include "models/unsteady_aero.hpp"

#include <boost/math/special_functions/bessel.hpp>

#include <cassert>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.hpp"

namespace hale::models {
namespace {

using std::numbers::pi;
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

// Offsets of each fit's lags in the state vector.
constexpr Eigen::Index kWagnerFirstState = 0;
constexpr Eigen::Index kKuessnerFirstState = static_cast<Eigen::Index>(kWagnerLags);

// The lagged wash that the circulation sees, f(0+) w + sum_j a_j x_j (the direct part is the
// indicial response at s = 0+, the lags carry the rest), and the lags' derivatives
// x_j' = rate_j (ds/dt) (w - x_j), written into state_dot from `first`.
template <std::size_t N>
double lagged_wash_mps(const IndicialLags<N>& f, double wash_mps,
                       const Eigen::Ref<const UnsteadyStripState>& state_mps, Eigen::Index first,
                       double reduced_time_rate_ps, UnsteadyStripState& state_dot_mps2) noexcept {
  double wash = f.initial_response() * wash_mps;
  for (std::size_t j = 0; j < N; ++j) {
    const Eigen::Index i = first + static_cast<Eigen::Index>(j);
    const ExponentialLag& lag = f.lags[j];
    wash += lag.amplitude * state_mps(i);
    state_dot_mps2(i) = lag.rate * reduced_time_rate_ps * (wash_mps - state_mps(i));
  }
  return wash;
}

// pi rho b^2 (h_ddot + V alpha_dot - b a alpha_ddot).
double apparent_mass_lift_npm(const UnsteadyStripSection& s,
                              const UnsteadyStripInput& in) noexcept {
  const double b = s.semi_chord_m;
  return pi * in.density_kgpm3 * b * b *
         (in.plunge_accel_mps2 + in.airspeed_mps * in.pitch_rate_radps -
          b * s.elastic_axis_a * in.pitch_accel_radps2);
}

// pi rho b^2 [b a h_ddot - V b (1/2 - a) alpha_dot - b^2 (1/8 + a^2) alpha_ddot].
double apparent_mass_moment_nmpm(const UnsteadyStripSection& s,
                                 const UnsteadyStripInput& in) noexcept {
  const double b = s.semi_chord_m;
  const double a = s.elastic_axis_a;
  return pi * in.density_kgpm3 * b * b *
         (b * a * in.plunge_accel_mps2 - in.airspeed_mps * b * (0.5 - a) * in.pitch_rate_radps -
          b * b * (0.125 + a * a) * in.pitch_accel_radps2);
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

double three_quarter_chord_wash_mps(const UnsteadyStripSection& section, double airspeed_mps,
                                    double alpha_rad, double plunge_rate_mps,
                                    double pitch_rate_radps) noexcept {
  return airspeed_mps * alpha_rad + plunge_rate_mps +
         section.semi_chord_m * (0.5 - section.elastic_axis_a) * pitch_rate_radps;
}

UnsteadyStripRates unsteady_strip_rates(const UnsteadyStripSection& section,
                                        const Eigen::Ref<const UnsteadyStripState>& state_mps,
                                        const UnsteadyStripInput& input) noexcept {
  assert(section.semi_chord_m > 0.0 && input.airspeed_mps >= 0.0);
  const double b = section.semi_chord_m;
  const double reduced_time_rate_ps = input.airspeed_mps / b;  // ds/dt

  UnsteadyStripRates out;
  const double circulatory_wash_mps =
      lagged_wash_mps(section.wagner, input.wash_34_mps, state_mps, kWagnerFirstState,
                      reduced_time_rate_ps, out.state_dot_mps2);
  const double gust_wash_mps =
      lagged_wash_mps(section.kuessner, input.gust_mps, state_mps, kKuessnerFirstState,
                      reduced_time_rate_ps, out.state_dot_mps2);

  out.circulatory_wash_mps = circulatory_wash_mps;
  out.gust_wash_mps = gust_wash_mps;
  UnsteadyStripLoads& loads = out.loads;
  const double lift_per_wash = 2.0 * pi * input.density_kgpm3 * input.airspeed_mps * b;
  loads.circulatory_lift_npm = lift_per_wash * circulatory_wash_mps;
  loads.gust_lift_npm = lift_per_wash * gust_wash_mps;
  loads.apparent_mass_lift_npm = apparent_mass_lift_npm(section, input);
  loads.lift_npm = loads.circulatory_lift_npm + loads.gust_lift_npm + loads.apparent_mass_lift_npm;
  const double quarter_chord_arm_m = b * (0.5 + section.elastic_axis_a);  // EA aft of c/4
  loads.pitch_moment_ea_nmpm =
      apparent_mass_moment_nmpm(section, input) +
      quarter_chord_arm_m * (loads.circulatory_lift_npm + loads.gust_lift_npm);
  return out;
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
