#include "worstcase/linear_search.hpp"

#include <algorithm>
#include <cmath>

#include "iqc/gramian.hpp"
#include "iqc/vector_ode.hpp"
#include "worstcase/ascent.hpp"

namespace hale::worstcase {
namespace {
iqc::ChannelSelection disturbance_to_error(const iqc::AnalysisProblem& p) {
  return {0, p.nd(), 0, p.ne()};
}

DiskDelta all_pass_of(const Eigen::VectorXd& p) { return {true, p(0), std::pow(10.0, p(1))}; }
}  // namespace

double closed_loop_gain(const iqc::AnalysisProblem& problem, const DiskDelta& delta) {
  iqc::LtvSystem closed;
  if (!close_with_delta(problem, delta, closed)) return 0.0;
  const iqc::NominalGain g = iqc::nominal_gain_euclidean(closed, disturbance_to_error(problem),
                                                         problem.horizon, problem.settings.gramian);
  return g.gramian.ok && std::isfinite(g.gamma) ? g.gamma : 0.0;
}

LinearLowerBound linear_lower_bound(const iqc::AnalysisProblem& problem, double b,
                                    const LinearSearchOptions& options) {
  LinearLowerBound out;
  std::vector<DiskDelta> grid;
  const int ns = std::max(options.static_samples, 2);
  for (int k = 0; k < ns; ++k) grid.push_back({false, -b + 2.0 * b * k / (ns - 1), 1.0});
  if (b > 0.0)
    for (const double a : options.poles_radps)
      for (const double g : {b, -b}) grid.push_back({true, g, a});
  std::vector<Eigen::VectorXd> index(grid.size(), Eigen::VectorXd::Zero(1));
  for (std::size_t i = 0; i < grid.size(); ++i) index[i](0) = static_cast<double>(i);
  const std::vector<double> gains = evaluate_batch(
      [&](const Eigen::VectorXd& i) {
        return closed_loop_gain(problem, grid[static_cast<std::size_t>(i(0))]);
      },
      index, options.threads);
  out.gramian_solves = static_cast<int>(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    out.evaluated.push_back({grid[i], gains[i]});
    if (gains[i] > out.best.gamma) out.best = out.evaluated.back();
    if (!grid[i].all_pass && gains[i] > out.best_static.gamma)
      out.best_static = out.evaluated.back();
  }
  // Refine the best all-pass in (g, log10 a).
  DeltaGain best_ap;
  for (const auto& e : out.evaluated)
    if (e.delta.all_pass && e.gamma > best_ap.gamma) best_ap = e;
  if (best_ap.gamma > 0.0 && options.refine_iterations > 0) {
    const double lo_a = std::log10(options.poles_radps.front()) - 0.5;
    const double hi_a = std::log10(options.poles_radps.back()) + 0.5;
    const Eigen::Vector2d lower(-b, lo_a), upper(b, hi_a);
    const Eigen::Vector2d start(best_ap.delta.value, std::log10(best_ap.delta.pole_radps));
    const BatchObjective f = [&](const std::vector<Eigen::VectorXd>& pts) {
      return evaluate_batch(
          [&](const Eigen::VectorXd& p) { return closed_loop_gain(problem, all_pass_of(p)); }, pts,
          options.threads);
    };
    CompassOptions co;
    co.initial_step = 0.125;
    co.max_iterations = options.refine_iterations;
    const AscentResult r = compass_ascent(f, lower, upper, start, best_ap.gamma, co);
    out.gramian_solves += r.evaluations;
    if (r.value > out.best.gamma) out.best = {all_pass_of(r.point), r.value};
  }
  out.bound = out.best.gamma * problem.disturbance_norm;
  return out;
}

iqc::Signal worst_wind(const iqc::AnalysisProblem& problem, const DiskDelta& delta, int samples) {
  iqc::LtvSystem closed;
  if (!close_with_delta(problem, delta, closed)) return {};
  const auto ch = disturbance_to_error(problem);
  const iqc::NominalGain g =
      iqc::nominal_gain_euclidean(closed, ch, problem.horizon, problem.settings.gramian);
  Eigen::VectorXd direction = g.direction;
  if (direction.size() > 0 && direction(0) < 0.0) direction = -direction;  // e(T) > 0
  iqc::Signal s = iqc::nominal_worst_case(closed, ch, problem.horizon, direction, samples,
                                          problem.settings.rde.ode.rel_tol);
  s.values *= problem.disturbance_norm;
  s.l2_norm *= problem.disturbance_norm;
  return s;
}

double simulate_final_output(const iqc::LtvSystem& closed, const iqc::Horizon& horizon,
                             const WindBasis& basis, const Eigen::VectorXd& c, double rel_tol) {
  const int n = closed.nx();
  iqc::StateSpaceSample s;
  iqc::VectorOdeFunctions f;
  f.rhs = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) {
    closed.at(t, s);
    xdot = s.A * x + s.B.col(0) * basis.value(c, t);
  };
  f.jacobian = [&](double t, const Eigen::VectorXd&, Eigen::MatrixXd& J) {
    closed.at(t, s);
    J = s.A;
  };
  // Through every node (the wind's kinks) to T.
  std::vector<double> times = {horizon.t0_s};
  for (const double t : basis.times_s())
    if (t > horizon.t0_s && t < horizon.tf_s) times.push_back(t);
  times.push_back(horizon.tf_s);
  const double scale = std::max(c.cwiseAbs().maxCoeff(), 1e-300);
  const auto r = iqc::integrate_vector_ode(f, Eigen::VectorXd::Zero(n), times, rel_tol,
                                           rel_tol * 1e-3 * scale);
  if (!r.ok) return std::nan("");
  const iqc::StateSpaceSample sT = closed.at(horizon.tf_s);
  return (sT.C.row(0) * r.states.back())(0) + sT.D(0, 0) * basis.value(c, horizon.tf_s);
}

}  // namespace hale::worstcase
