#pragma once
// The worst case of the linear analysis model (the exported Fig. 6 interconnection): for one
// Delta of the disk family the plant closed with it is an LTV system whose worst wind and gain
// are exact (controllability Gramian and adjoint, iqc/gramian.hpp); the largest gain over the
// searched family is a lower bound of the linear robust gain that the IQC bound must not be
// below, and the worst winds start the search in the nonlinear simulation.
#include <Eigen/Core>

#include <vector>

#include "iqc/analysis.hpp"
#include "worstcase/disk_delta.hpp"
#include "worstcase/wind_basis.hpp"

namespace hale::worstcase {

struct LinearSearchOptions {
  int static_samples = 9;  // delta = -b + 2 b k / (samples - 1), as iqc::sampled_lower_bound
  std::vector<double> poles_radps = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0};  // all-pass a
  int refine_iterations = 8;  // compass on (g, log10 a) from the best all-pass
  int threads = 0;
};

struct DeltaGain {
  DiskDelta delta;
  double gamma = 0.0;  // exact gain d -> e(T) of the closed loop (0: not well posed)
};

struct LinearLowerBound {
  DeltaGain best;         // largest gain found
  DeltaGain best_static;  // largest over the static samples
  std::vector<DeltaGain> evaluated;
  double bound = 0.0;  // best.gamma * disturbance_norm
  int gramian_solves = 0;
};

// Exact gain of the plant closed with one Delta.
double closed_loop_gain(const iqc::AnalysisProblem& problem, const DiskDelta& delta);

LinearLowerBound linear_lower_bound(const iqc::AnalysisProblem& problem, double b,
                                    const LinearSearchOptions& options = {});

// The worst wind of the plant closed with `delta`, scaled to the disturbance norm, signed so that
// e(T) > 0 (first output); `samples` equally spaced times over the horizon.
iqc::Signal worst_wind(const iqc::AnalysisProblem& problem, const DiskDelta& delta, int samples);

// e(T) (first output) of a closed LTV system driven by the piecewise-linear wind c of `basis`
// (first disturbance input) from x(t0) = 0: the linear simulation the search is checked on.
double simulate_final_output(const iqc::LtvSystem& closed, const iqc::Horizon& horizon,
                             const WindBasis& basis, const Eigen::VectorXd& c,
                             double rel_tol = 1e-9);

}  // namespace hale::worstcase
