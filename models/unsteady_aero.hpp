#pragma once
// Unsteady thin-airfoil strip aerodynamics: a 2-D flat plate in incompressible flow, per unit span.
// Wagner's function in R. T. Jones's two-lag form and Kuessner's in a three-lag least-squares fit,
// Theodorsen's function exact and as the Wagner fit's own transfer function, and a five-state
// model of one strip for the simulator.
//
// Symbols and signs (Theodorsen, NACA Report 496, 1935; Bisplinghoff, Ashley & Halfman,
// Aeroelasticity, 1955): semi-chord b = c / 2, airspeed V, density rho; plunge h positive DOWN,
// pitch alpha positive nose up, lift positive up, pitching moment positive nose up about the
// elastic axis, which lies a b aft of mid-chord (a = -1/2: quarter chord). Reduced time
// s = 2 V t / c = V t / b (semi-chords travelled), reduced frequency k = omega b / V.
#include <Eigen/Core>

#include <array>
#include <cassert>
#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <string_view>

namespace hale::models {

// One exponential lag of an indicial function.
struct ExponentialLag {
  double amplitude = 0.0;  // [-]
  double rate = 0.0;       // [1 / semi-chord travelled], > 0
};

// An indicial (step) response as a sum of N exponential lags:
//   f(s) = 1 - sum_i amplitude_i exp(-rate_i s) for s >= 0, 0 for s < 0,
// so f(0+) = 1 - sum_i amplitude_i and f(inf) = 1.
template <std::size_t N>
struct IndicialLags {
  std::array<ExponentialLag, N> lags{};

  // f(0+): the part that responds at once (the direct feed-through of the state-space model).
  [[nodiscard]] constexpr double initial_response() const noexcept {
    double rest = 1.0;
    for (const ExponentialLag& lag : lags) rest -= lag.amplitude;
    return rest;
  }
};

inline constexpr std::size_t kWagnerLags = 2;
inline constexpr std::size_t kKuessnerLags = 3;
using WagnerIndicial = IndicialLags<kWagnerLags>;
using KuessnerIndicial = IndicialLags<kKuessnerLags>;

// Wagner's function phi(s): lift after a step in angle of attack, over its steady value.
// R. T. Jones, "The unsteady lift of a wing of finite aspect ratio", NACA Report 681 (1940), as
// given in Bisplinghoff, Ashley & Halfman (1955). Against the exact function (tests): -1.1 % at
// s = 1, +0.7 % at s = 5, -0.4 % at s = 20.
inline constexpr WagnerIndicial kWagnerJones{{{{0.165, 0.0455}, {0.335, 0.3}}}};

// Kuessner's function psi(s): lift after the leading edge enters a sharp-edged gust, over its
// steady value. psi(0) = 0 (the amplitudes sum to 1: no direct gust feed-through), psi(inf) = 1.
// A least-squares fit of the relative error to the exact function (Fourier inversion of Sears's
// function) over s in [0.5, 50], by scripts/fit-kuessner.py. Against the exact function (tests):
// +0.5 % at s = 1, +0.5 % at s = 5, -0.5 % at s = 20, within 1.2 % over s in [1, 50] and
// 1.4 % over [0.5, 50] (the script; below s = 0.5 the exact psi rises like sqrt(2 s) / pi, which
// no exponential follows). Its slow lags are those of Sears and Sparks (1941),
// 0.236 e^{-0.058 s} and 0.513 e^{-0.364 s}, to two or three digits; their fast lag
// 0.171 e^{-2.42 s} leaves psi(0) = 0.08 and -2.7 % at s = 1. The two-lag fit quoted with
// Jones's Wagner fit, 1 - 0.5 e^{-0.13 s} - 0.5 e^{-s}, misses by -9.5 % at s = 1 and +3.4 % at
// s = 20, and no two-lag form stays within 2.6 % over s in [1, 50] (the script).
inline constexpr KuessnerIndicial kKuessnerLeastSquares{
    {{{0.2333, 0.05777}, {0.5049, 0.3627}, {0.2618, 3.288}}}};

template <std::size_t N>
[[nodiscard]] double indicial_response(const IndicialLags<N>& f, double reduced_time) noexcept {
  if (reduced_time < 0.0) return 0.0;
  double response = 1.0;
  for (const ExponentialLag& lag : f.lags)
    response -= lag.amplitude * std::exp(-lag.rate * reduced_time);
  return response;
}

// The fit's transfer function p F(p) at p = i k (Laplace transform in reduced time):
//   f(0+) + sum_i amplitude_i rate_i / (i k + rate_i).
// For kWagnerJones this is the fit's own Theodorsen function, for kKuessnerLeastSquares its own
// Sears function referred to the leading edge; k >= 0.
template <std::size_t N>
[[nodiscard]] std::complex<double> indicial_transfer(const IndicialLags<N>& f,
                                                     double reduced_frequency) noexcept {
  const std::complex<double> p(0.0, reduced_frequency);
  std::complex<double> transfer = f.initial_response();
  for (const ExponentialLag& lag : f.lags) transfer += lag.amplitude * lag.rate / (p + lag.rate);
  return transfer;
}

[[nodiscard]] double wagner_jones(double reduced_time) noexcept;
[[nodiscard]] double kuessner_least_squares(double reduced_time) noexcept;
[[nodiscard]] std::complex<double> theodorsen_jones(double reduced_frequency) noexcept;

// Theodorsen's function C(k) = F + i G = H1(k) / (H1(k) + i H0(k)) with the Hankel functions of
// the second kind H_n = J_n - i Y_n (Boost.Math). C(0) = 1, C(inf) = 1/2. Throws InputError for
// k < 0 or NaN.
[[nodiscard]] std::complex<double> theodorsen_exact(double reduced_frequency);

// One strip: geometry and the indicial fits it uses (one immutable object shared by all runs).
struct UnsteadyStripSection {
  double semi_chord_m = 0.0;    // b = c / 2, > 0
  double elastic_axis_a = 0.0;  // a: elastic axis a b aft of mid-chord [-]
  WagnerIndicial wagner = kWagnerJones;
  KuessnerIndicial kuessner = kKuessnerLeastSquares;
};

// Throws InputError naming the field (e.g. "unsteady_strip.kuessner.lags.1.rate", lags counted
// from 0): b finite and > 0, a finite, lag rates finite and > 0, amplitudes finite.
void validate_unsteady_strip(const UnsteadyStripSection& section);

// Normal wash at the three-quarter chord from the motion, positive in the sense that raises the
// angle of attack: w_34 = V alpha + h_dot + b (1/2 - a) alpha_dot. A control surface or any other
// source of upwash adds its own 3/4-chord contribution to this before it enters the model.
[[nodiscard]] inline double three_quarter_chord_wash_mps(const UnsteadyStripSection& section,
                                                         double airspeed_mps, double alpha_rad,
                                                         double plunge_rate_mps,
                                                         double pitch_rate_radps) noexcept {
  return airspeed_mps * alpha_rad + plunge_rate_mps +
         section.semi_chord_m * (0.5 - section.elastic_axis_a) * pitch_rate_radps;
}

// The state-space strip model. States, all [m/s] (lagged washes; 0 = undisturbed air, equal to
// their inputs in steady flow), one per lag j of the fits, amplitude a_j and rate r_j for
// section.wagner.lags[j - 1], c_j and q_j for section.kuessner.lags[j - 1]:
//   0, 1     Wagner lags of w_34:        x_{j-1}' = r_j (V / b) (w_34 - x_{j-1}),  j = 1, 2
//   2, 3, 4  Kuessner lags of the gust:  x_{j+1}' = q_j (V / b) (w_g - x_{j+1}),   j = 1, 2, 3
// The lag rates are written in physical time with the current V, so V may vary in time (the
// indicial responses then hold in the reduced time s = integral of V / b dt).
// Loads, per unit span:
//   circulatory lift  L_c  = 2 pi rho V b [(1 - a1 - a2) w_34 + a1 x_0 + a2 x_1]
//   gust lift         L_g  = 2 pi rho V b [(1 - c1 - c2 - c3) w_g + c1 x_2 + c2 x_3 + c3 x_4]
//                     (1 - c1 - c2 - c3 = psi(0) = 0 for kKuessnerLeastSquares)
//   apparent mass     L_nc = pi rho b^2 (h_ddot + V alpha_dot - b a alpha_ddot)
//                     (at varying V it also has pi rho b^2 V_dot alpha, left out: about 0.3 % of
//                     the lift at 1 m/s^2 and 10 m/s on a 1 m chord)
//   moment about the elastic axis
//     M = pi rho b^2 [b a h_ddot - V b (1/2 - a) alpha_dot - b^2 (1/8 + a^2) alpha_ddot]
//         + b (1/2 + a) (L_c + L_g)
// Both circulatory lifts act at the quarter chord (for the gust: Sears's result that the lift of
// a sinusoidal gust acts there at every frequency). At constant V this is Theodorsen's lift and
// moment with C(k) replaced by the Wagner fit's transfer function.
inline constexpr int kUnsteadyStripStates = static_cast<int>(kWagnerLags + kKuessnerLags);
inline constexpr int kUnsteadyStripInputs = 5;
inline constexpr int kUnsteadyStripOutputs = 2;
inline constexpr std::array<std::string_view, kUnsteadyStripStates> kUnsteadyStripStateNames{
    "wagner_lag_1_mps", "wagner_lag_2_mps", "kuessner_lag_1_mps", "kuessner_lag_2_mps",
    "kuessner_lag_3_mps"};
using UnsteadyStripState = Eigen::Matrix<double, kUnsteadyStripStates, 1>;
// Order of u in UnsteadyStripStateSpace.
inline constexpr std::array<std::string_view, kUnsteadyStripInputs> kUnsteadyStripInputNames{
    "wash_34_mps", "gust_mps", "plunge_accel_mps2", "pitch_rate_radps", "pitch_accel_radps2"};
// Order of y in UnsteadyStripStateSpace.
inline constexpr std::array<std::string_view, kUnsteadyStripOutputs> kUnsteadyStripOutputNames{
    "lift_npm", "pitch_moment_ea_nmpm"};

struct UnsteadyStripInput {
  double airspeed_mps = 0.0;        // V >= 0, may vary in time
  double density_kgpm3 = 0.0;       // rho
  double wash_34_mps = 0.0;         // w_34 (three_quarter_chord_wash_mps plus any control upwash)
  double gust_mps = 0.0;            // w_g: gust upwash where the leading edge meets it
  double plunge_accel_mps2 = 0.0;   // h_ddot, h positive down
  double pitch_rate_radps = 0.0;    // alpha_dot
  double pitch_accel_radps2 = 0.0;  // alpha_ddot
};

struct UnsteadyStripLoads {
  double circulatory_lift_npm = 0.0;    // L_c [N/m]
  double gust_lift_npm = 0.0;           // L_g [N/m]
  double apparent_mass_lift_npm = 0.0;  // L_nc [N/m]
  double lift_npm = 0.0;                // L_c + L_g + L_nc [N/m]
  double pitch_moment_ea_nmpm = 0.0;    // M about the elastic axis, nose up [N m/m]
};

struct UnsteadyStripRates {
  UnsteadyStripState state_dot_mps2 = UnsteadyStripState::Zero();  // [m/s^2]
  UnsteadyStripLoads loads;
  // The washes the circulation sees: (1 - a1 - a2) w_34 + a1 x_0 + a2 x_1 and the gust's
  // counterpart (the simulator feeds them to the section polar).
  double circulatory_wash_mps = 0.0;
  double gust_wash_mps = 0.0;
};

// Helpers of unsteady_strip_rates (inline: the simulator's strips' loop calls it per strip).
namespace detail {
// Offsets of each fit's lags in the state vector.
inline constexpr Eigen::Index kWagnerFirstState = 0;
inline constexpr Eigen::Index kKuessnerFirstState = static_cast<Eigen::Index>(kWagnerLags);

// The lagged wash that the circulation sees, f(0+) w + sum_j a_j x_j (the direct part is the
// indicial response at s = 0+, the lags carry the rest), and the lags' derivatives
// x_j' = rate_j (ds/dt) (w - x_j), written into state_dot from `first`.
template <std::size_t N>
inline double lagged_wash_mps(const IndicialLags<N>& f, double wash_mps,
                              const Eigen::Ref<const UnsteadyStripState>& state_mps,
                              Eigen::Index first, double reduced_time_rate_ps,
                              UnsteadyStripState& state_dot_mps2) noexcept {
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
inline double apparent_mass_lift_npm(const UnsteadyStripSection& s,
                                     const UnsteadyStripInput& in) noexcept {
  const double b = s.semi_chord_m;
  return std::numbers::pi * in.density_kgpm3 * b * b *
         (in.plunge_accel_mps2 + in.airspeed_mps * in.pitch_rate_radps -
          b * s.elastic_axis_a * in.pitch_accel_radps2);
}

// pi rho b^2 [b a h_ddot - V b (1/2 - a) alpha_dot - b^2 (1/8 + a^2) alpha_ddot].
inline double apparent_mass_moment_nmpm(const UnsteadyStripSection& s,
                                        const UnsteadyStripInput& in) noexcept {
  const double b = s.semi_chord_m;
  const double a = s.elastic_axis_a;
  return std::numbers::pi * in.density_kgpm3 * b * b *
         (b * a * in.plunge_accel_mps2 - in.airspeed_mps * b * (0.5 - a) * in.pitch_rate_radps -
          b * b * (0.125 + a * a) * in.pitch_accel_radps2);
}
}  // namespace detail

// State derivative and loads for the hot path: no allocation, no exceptions. The section must
// have passed validate_unsteady_strip; V >= 0 (debug assert).
[[nodiscard]] inline UnsteadyStripRates unsteady_strip_rates(
    const UnsteadyStripSection& section, const Eigen::Ref<const UnsteadyStripState>& state_mps,
    const UnsteadyStripInput& input) noexcept {
  assert(section.semi_chord_m > 0.0 && input.airspeed_mps >= 0.0);
  const double b = section.semi_chord_m;
  const double reduced_time_rate_ps = input.airspeed_mps / b;  // ds/dt

  UnsteadyStripRates out;
  const double circulatory_wash_mps =
      detail::lagged_wash_mps(section.wagner, input.wash_34_mps, state_mps,
                              detail::kWagnerFirstState, reduced_time_rate_ps, out.state_dot_mps2);
  const double gust_wash_mps = detail::lagged_wash_mps(section.kuessner, input.gust_mps, state_mps,
                                                       detail::kKuessnerFirstState,
                                                       reduced_time_rate_ps, out.state_dot_mps2);

  out.circulatory_wash_mps = circulatory_wash_mps;
  out.gust_wash_mps = gust_wash_mps;
  UnsteadyStripLoads& loads = out.loads;
  const double lift_per_wash =
      2.0 * std::numbers::pi * input.density_kgpm3 * input.airspeed_mps * b;
  loads.circulatory_lift_npm = lift_per_wash * circulatory_wash_mps;
  loads.gust_lift_npm = lift_per_wash * gust_wash_mps;
  loads.apparent_mass_lift_npm = detail::apparent_mass_lift_npm(section, input);
  loads.lift_npm = loads.circulatory_lift_npm + loads.gust_lift_npm + loads.apparent_mass_lift_npm;
  const double quarter_chord_arm_m = b * (0.5 + section.elastic_axis_a);  // EA aft of c/4
  loads.pitch_moment_ea_nmpm =
      detail::apparent_mass_moment_nmpm(section, input) +
      quarter_chord_arm_m * (loads.circulatory_lift_npm + loads.gust_lift_npm);
  return out;
}

// x' = A x + B u, y = C x + D u at constant V and rho, with x, u and y ordered as the name arrays
// above. Exact (the model is linear in x and u at fixed V and rho), for linearisation checks.
struct UnsteadyStripStateSpace {
  Eigen::Matrix<double, kUnsteadyStripStates, kUnsteadyStripStates> a;
  Eigen::Matrix<double, kUnsteadyStripStates, kUnsteadyStripInputs> b;
  Eigen::Matrix<double, kUnsteadyStripOutputs, kUnsteadyStripStates> c;
  Eigen::Matrix<double, kUnsteadyStripOutputs, kUnsteadyStripInputs> d;
};

// Validates the section; throws InputError unless V > 0 and rho > 0 (both finite).
[[nodiscard]] UnsteadyStripStateSpace unsteady_strip_state_space(
    const UnsteadyStripSection& section, double airspeed_mps, double density_kgpm3);

}  // namespace hale::models
