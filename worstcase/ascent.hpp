#pragma once
// The optimiser of the search, deterministic for any thread count: every batch of trial points is
// evaluated in parallel (OpenMP, one evaluation per trial, results stored by index) and reduced in
// index order.
//
// sphere_ascent maximises J(c) over the wind coefficients on the sphere ||c||_M = r (the worst
// case of a signal norm bound lies on its boundary). Each iteration takes the gradient g of J by
// forward differences along every basis function (n + 1 evaluations, in parallel) and moves to
// the maximiser of the linearised objective on the sphere, c* = r M^-1 g / ||M^-1 g||_M, which for
// a linear J (a linear system's e(T)) is the exact optimum in one step; for a nonlinear J it is
// accepted only if it improves J, else the step is shortened along the great circle towards it.
//
// compass_ascent maximises J(p) over a box of a few parameters (the uncertainty, the campaign's
// parameters): all 2k neighbours p +- h_k e_k in parallel, the best improving one moves the point,
// no improvement halves h.
#include <Eigen/Core>

#include <functional>
#include <vector>

#include "worstcase/wind_basis.hpp"

namespace hale::worstcase {

// A batch of evaluations: values[i] = J(points[i]), in parallel, bit-identical for any threads.
using BatchObjective =
    std::function<std::vector<double>(const std::vector<Eigen::VectorXd>& points)>;

// Evaluates `f` on every point with `threads` OpenMP threads (0: all cores, bounded by the batch).
std::vector<double> evaluate_batch(const std::function<double(const Eigen::VectorXd&)>& f,
                                   const std::vector<Eigen::VectorXd>& points, int threads);

struct AscentOptions {
  int max_iterations = 4;
  double fd_step_ratio = 0.02;  // forward-difference step: this * r / sqrt(T - t0) per node
  double rel_tol = 1e-3;        // stop when an iteration improves J by less (relative)
  int line_search_steps = 2;    // halvings of the great-circle step when c* does not improve
};

struct AscentResult {
  Eigen::VectorXd point;
  double value = 0.0;
  int evaluations = 0;
  int iterations = 0;
};

AscentResult sphere_ascent(const BatchObjective& objective, const WindBasis& basis, double radius,
                           const Eigen::VectorXd& start, double start_value,
                           const AscentOptions& options);

struct CompassOptions {
  double initial_step = 0.25;  // fraction of each box width
  double min_step = 0.03;
  int max_iterations = 8;
};

AscentResult compass_ascent(const BatchObjective& objective, const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper, const Eigen::VectorXd& start,
                            double start_value, const CompassOptions& options);

}  // namespace hale::worstcase
