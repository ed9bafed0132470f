#include "worstcase/ascent.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "common/threads.hpp"

namespace hale::worstcase {

std::vector<double> evaluate_batch(const std::function<double(const Eigen::VectorXd&)>& f,
                                   const std::vector<Eigen::VectorXd>& points, int threads) {
  std::vector<double> values(points.size());
  const int n = static_cast<int>(points.size());
  const int workers = bounded_threads(threads, omp_get_max_threads(), n);
#pragma omp parallel for schedule(dynamic) num_threads(workers)
  for (int i = 0; i < n; ++i)
    values[static_cast<std::size_t>(i)] = f(points[static_cast<std::size_t>(i)]);
  return values;
}

namespace {
// The point on the great circle from a to b (both on the sphere of radius r) at fraction s.
Eigen::VectorXd along_circle(const WindBasis& basis, double r, const Eigen::VectorXd& a,
                             const Eigen::VectorXd& b, double s) {
  const Eigen::VectorXd mix = (1.0 - s) * a + s * b;
  return basis.l2_norm(mix) > 0.0 ? basis.to_sphere(mix, r) : b;
}
}  // namespace

AscentResult sphere_ascent(const BatchObjective& objective, const WindBasis& basis, double radius,
                           const Eigen::VectorXd& start, double start_value,
                           const AscentOptions& options) {
  AscentResult r{basis.to_sphere(start, radius), start_value, 0, 0};
  const int n = basis.size();
  const double step =
      options.fd_step_ratio * radius / std::sqrt(basis.times_s().back() - basis.times_s().front());
  for (int it = 0; it < options.max_iterations; ++it) {
    std::vector<Eigen::VectorXd> probes(static_cast<std::size_t>(n), r.point);
    for (int i = 0; i < n; ++i) probes[static_cast<std::size_t>(i)](i) += step;
    const std::vector<double> f = objective(probes);
    r.evaluations += n;
    Eigen::VectorXd g(n);
    for (int i = 0; i < n; ++i) g(i) = (f[static_cast<std::size_t>(i)] - r.value) / step;
    const Eigen::VectorXd riesz = basis.solve_mass(g);
    if (!(basis.l2_norm(riesz) > 0.0) || !riesz.allFinite()) break;
    const Eigen::VectorXd target = basis.to_sphere(riesz, radius);
    // The full step and its shortened versions, evaluated together.
    std::vector<Eigen::VectorXd> trials = {target};
    for (int k = 1; k <= options.line_search_steps; ++k)
      trials.push_back(along_circle(basis, radius, r.point, target, std::pow(0.5, k)));
    const std::vector<double> v = objective(trials);
    r.evaluations += static_cast<int>(trials.size());
    ++r.iterations;
    const auto best = static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
    if (!(v[best] > r.value)) break;
    const double gain = v[best] - r.value;
    r.point = trials[best];
    r.value = v[best];
    if (gain <= options.rel_tol * std::abs(r.value)) break;
  }
  return r;
}

AscentResult compass_ascent(const BatchObjective& objective, const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper, const Eigen::VectorXd& start,
                            double start_value, const CompassOptions& options) {
  AscentResult r{start, start_value, 0, 0};
  const Eigen::Index k = start.size();
  double h = options.initial_step;
  for (int it = 0; it < options.max_iterations && h >= options.min_step && k > 0; ++it) {
    std::vector<Eigen::VectorXd> trials;
    for (Eigen::Index i = 0; i < k; ++i) {
      for (const double dir : {1.0, -1.0}) {
        Eigen::VectorXd p = r.point;
        p(i) = std::clamp(p(i) + dir * h * (upper(i) - lower(i)), lower(i), upper(i));
        if (p(i) != r.point(i)) trials.push_back(p);
      }
    }
    if (trials.empty()) break;
    const std::vector<double> v = objective(trials);
    r.evaluations += static_cast<int>(trials.size());
    ++r.iterations;
    const auto best = static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
    if (v[best] > r.value) {
      r.point = trials[best];
      r.value = v[best];
    } else {
      h *= 0.5;
    }
  }
  return r;
}

}  // namespace hale::worstcase
