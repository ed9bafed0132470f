#pragma once
// A linear time-varying model on a time grid (the same interpolation rule as the IQC engine:
// matrices linear in t between grid points), with the computations the linear analysis needs:
// the response to an input signal, the finite-horizon L2-to-Euclidean gain at the final time
// by the adjoint (the Gramian value sqrt(lambda_max(C W(T) C'))), and the envelope of that gain
// over every final time in the horizon.
#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

#include "iqc/ltv_system.hpp"
#include "linearize/state_space.hpp"

namespace hale::linearize {

struct LtvModel {
  std::vector<double> time_s;
  std::vector<StateSpace> models;  // same names and sizes at every grid time
};

// The model in the IQC engine's form (names of the first grid point).
iqc::LtvSystem to_ltv_system(const LtvModel& model);

struct LinearSimulationOptions {
  double rel_tol = 1e-9;
  double abs_tol = 1e-12;
  std::vector<double> breakpoints;  // times where the input jumps: the integrator restarts there
};

struct LinearResponse {
  bool ok = true;
  std::string reason;
  std::vector<double> time_s;
  Eigen::MatrixXd outputs;  // rows: times, columns: outputs
  Eigen::MatrixXd states;   // rows: times
};

// x' = A(t) x + B(t) u(t), x(t0) = 0, y = C x + D u, reported at `times` (ascending, from t0).
// The integrator restarts at the breakpoints, so an input may jump there.
LinearResponse simulate_linear(const iqc::LtvSystem& system,
                               const std::function<Eigen::VectorXd(double)>& input,
                               const std::vector<double>& times,
                               const LinearSimulationOptions& options = {});

struct GainResult {
  bool ok = true;
  std::string reason;
  double gain = 0.0;
};

// sup over inputs of |y(T)| / ||u||_L2[t0,T] for the input columns and output rows given, from
// W_y = integral of (B_u' Y)'(B_u' Y) dt with the adjoint Y' = -A' Y, Y(T) = C_y(T)'.
// The outputs must have no feedthrough from the inputs at T.
GainResult final_time_gain(const iqc::LtvSystem& system, const std::vector<int>& inputs,
                           const std::vector<int>& outputs, double t0_s, double tf_s,
                           const LinearSimulationOptions& options = {});

// max over t in [t0, T] of sqrt(lambda_max(C_y W(t) C_y')) with the controllability Gramian
// W' = A W + W A' + B_u B_u', W(t0) = 0: the L2-to-L_infinity gain of the selected channels
// (the largest |y(t)| any unit-energy input can cause at any time), evaluated at every internal
// step of the stiff matrix integrator. Also returns the value at T.
struct GainEnvelope {
  bool ok = true;
  std::string reason;
  double max_gain = 0.0;
  double max_gain_time_s = 0.0;
  double final_gain = 0.0;
  // The integral of W over [t0, T] (trapezoidal over the integrator's steps): the correlation of
  // the state responses to unit-energy inputs over the horizon, which a POD decomposes.
  Eigen::MatrixXd gramian_integral;
  // C_y W(t) C_y' at t0 and every internal step, for envelope_of_both.
  std::vector<double> history_t;
  std::vector<Eigen::MatrixXd> history;
};
GainEnvelope gain_envelope(const iqc::LtvSystem& system, const std::vector<int>& inputs,
                           const std::vector<int>& outputs, double t0_s, double tf_s,
                           double rel_tol = 1e-7);

// The envelope for the inputs of a and b together (disjoint sets of the same system, outputs and
// horizon): Gramians add over input columns, so C W C' is the sum of theirs, interpolated
// linearly onto the union of their step times (the final value and the integral are exact).
GainEnvelope envelope_of_both(const GainEnvelope& a, const GainEnvelope& b);

// The envelopes of a full model and of the error of a reduced one, from one integration of the
// error system [full; reduced] (error_system in linearize/model_reduction): the top-left
// full_states x full_states block of its Gramian is the full model's, and the full model's
// outputs are the first full_states columns of the error system's.
struct ErrorEnvelopes {
  GainEnvelope full;
  GainEnvelope error;
};
ErrorEnvelopes error_envelopes(const iqc::LtvSystem& error_system, int full_states,
                               const std::vector<int>& inputs, const std::vector<int>& outputs,
                               double t0_s, double tf_s, double rel_tol = 1e-7);

// The integral over [t0, T] of the observability Gramian of a final-time output and running
// outputs: -Q' = A'Q + QA + C_r'C_r, Q(T) = C_f(T)'C_f(T), integrated backward by the stiff matrix
// integrator. x'Q(t)x is the energy the outputs show from the state x at t (|y_f(T)|^2 plus the
// integral of |y_r|^2 to T): its integral over t weighs a state direction by how much it is seen
// from anywhere on the horizon, the dual of GainEnvelope::gramian_integral. Each output row is
// multiplied by its weight (the same number of weights as outputs).
struct ObservabilityIntegral {
  bool ok = true;
  std::string reason;
  Eigen::MatrixXd gramian_integral;
};
ObservabilityIntegral observability_integral(const iqc::LtvSystem& system,
                                             const std::vector<int>& final_outputs,
                                             const std::vector<double>& final_weights,
                                             const std::vector<int>& running_outputs,
                                             const std::vector<double>& running_weights,
                                             double t0_s, double tf_s, double rel_tol = 1e-7);

}  // namespace hale::linearize
