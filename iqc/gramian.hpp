#pragma once
// The nominal (no uncertainty) finite-horizon L2-to-Euclidean gain: with W the controllability
// Gramian of the disturbance input on [t0, T] (W' = AW + WA' + Bd Bd', W(t0) = 0), the gain is
// sqrt(lambda_max(Ce(T) W(T) Ce(T)')), and the worst-case disturbance is d(t) = Bd(t)' lambda(t)
// with the adjoint lambda' = -A' lambda, lambda(T) = Ce(T)' v for the top eigenvector v.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "iqc/ltv_system.hpp"
#include "iqc/matrix_ode.hpp"
#include "iqc/riccati.hpp"

namespace hale::iqc {

// Column range of the disturbance inputs and row range of the performance outputs of a plant.
struct ChannelSelection {
  int input_first = 0, input_count = 0;
  int output_first = 0, output_count = 0;
};

struct GramianResult {
  Eigen::MatrixXd W;  // at T
  MatrixOdeStats stats;
  bool ok = true;
  std::string reason;
};

GramianResult controllability_gramian(const LtvSystem& G, const ChannelSelection& channels,
                                      const Horizon& horizon, const MatrixOdeOptions& options);

// How large each state of G gets on the horizon: r_i = sqrt(max_t W_ii(t)) with W the
// controllability Gramian of all inputs from W(t0) = 0, i.e. the largest |x_i(t)| any input of
// unit L2 norm can cause. States no input reaches get 1e-6 of the largest r. The Riccati solver
// scales its absolute tolerances by these (riccati.hpp); controllability_gramian resolves each
// entry of W relative to the sizes of its own inputs' states the same way.
Eigen::VectorXd reachable_state_scales(const LtvSystem& G, const Horizon& horizon,
                                       const MatrixOdeOptions& options);

struct NominalGain {
  double gamma = 0.0;
  Eigen::VectorXd direction;  // unit eigenvector v in the output space
  GramianResult gramian;
};

NominalGain nominal_gain_euclidean(const LtvSystem& G, const ChannelSelection& channels,
                                   const Horizon& horizon, const MatrixOdeOptions& options);

// A disturbance signal sampled on times_s: values.row(i) is d(times_s[i]).
struct Signal {
  std::vector<double> times_s;
  Eigen::MatrixXd values;
  double l2_norm = 0.0;  // of the continuous signal (quadrature carried by the integrator)
};

// The nominal worst-case disturbance of unit L2 norm on `samples` equally spaced times.
Signal nominal_worst_case(const LtvSystem& G, const ChannelSelection& channels,
                          const Horizon& horizon, const Eigen::VectorXd& direction, int samples,
                          double rel_tol);

}  // namespace hale::iqc
