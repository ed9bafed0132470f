#include "worstcase/sandwich.hpp"

#include <chrono>
#include <cmath>

#include "common/error.hpp"

namespace hale::worstcase {

double Sandwich::lower_m() const { return std::max(linear.bound, nonlinear_lower_m); }

double Sandwich::gap() const {
  if (!iqc_feasible || !(upper_m > 0.0)) return std::nan("");
  return (upper_m - lower_m()) / upper_m;
}

Eigen::Vector3d wind_direction_of(const iqc::AnalysisProblem& p) {
  const auto& names = p.plant.input_names;
  const std::string name =
      names.size() > static_cast<std::size_t>(p.nw) ? names[static_cast<std::size_t>(p.nw)] : "";
  if (name == "wind_north_mps") return Eigen::Vector3d::UnitX();
  if (name == "wind_east_mps") return Eigen::Vector3d::UnitY();
  if (name == "wind_down_mps") return Eigen::Vector3d::UnitZ();
  throw InputError(
      "analysis problem", "disturbance input", name.empty() ? "<unnamed>" : name,
      "a wind input named wind_north_mps, wind_east_mps or wind_down_mps (hale linearize)");
}

void complete_search_settings(const iqc::AnalysisProblem& problem, double b,
                              TakeoffSearchSettings& search) {
  search.b = b;
  search.disturbance_norm = problem.disturbance_norm;
  search.t0_s = problem.horizon.t0_s;
  search.tf_s = problem.horizon.tf_s;
  search.wind_direction_e = wind_direction_of(problem);
}

iqc::Signal wind_signal(const Realisation& r) {
  iqc::Signal s;
  s.times_s = r.node_times_s;
  s.values = r.wind;
  return s;
}

Sandwich sandwich_at(const iqc::AnalysisProblem& problem, double b, TakeoffSearchSettings search,
                     std::optional<double> known_upper) {
  Sandwich out;
  out.b = b;
  out.disturbance_norm = problem.disturbance_norm;
  iqc::AnalysisProblem p = problem;
  p.uncertainty.set_bound(b);
  constexpr int kSamples = 401;
  std::optional<iqc::Signal> iqc_wind;
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  auto t = Clock::now();
  if (known_upper) {
    out.iqc_feasible = std::isfinite(*known_upper);
    out.upper_m = out.iqc_feasible ? *known_upper : 0.0;
  } else {
    const iqc::AnalysisResult r = iqc::analyse(p);
    out.iqc_feasible = r.feasible;
    out.upper_m = r.feasible ? r.bound : 0.0;
    out.iqc_reason = r.reason;
    p.settings.worst_case_samples = kSamples;
    if (r.feasible) iqc_wind = iqc::worst_case_disturbance(p, r);
  }
  out.iqc_seconds = since(t);
  t = Clock::now();
  LinearSearchOptions lo;
  lo.threads = search.threads;
  out.linear = linear_lower_bound(problem, b, lo);
  out.linear_seconds = since(t);
  if (search.scenario_file.empty()) return out;

  complete_search_settings(problem, b, search);
  if (iqc_wind) search.warm_winds.push_back(*iqc_wind);
  search.warm_winds.push_back(worst_wind(problem, out.linear.best.delta, kSamples));
  search.warm_deltas.push_back(out.linear.best.delta);
  if (out.linear.best_static.delta.value != out.linear.best.delta.value ||
      out.linear.best_static.delta.all_pass != out.linear.best.delta.all_pass)
    search.warm_deltas.push_back(out.linear.best_static.delta);
  out.nonlinear = search_takeoff(search);
  out.nonlinear_lower_m = std::abs(out.nonlinear->best.evaluation.deviation_m);
  return out;
}

nlohmann::json to_json(const Sandwich& s) {
  using nlohmann::json;
  json j;
  j["b"] = s.b;
  j["iqc_feasible"] = s.iqc_feasible;
  j["upper_m"] = s.iqc_feasible ? json(s.upper_m) : json(nullptr);
  j["iqc_reason"] = s.iqc_reason;
  j["linear_lower_m"] = s.linear.bound;
  j["linear_worst_delta"] = s.linear.best.delta.describe();
  j["linear_best_static_m"] = s.linear.best_static.gamma * s.disturbance_norm;
  j["linear_gramian_solves"] = s.linear.gramian_solves;
  j["iqc_seconds"] = s.iqc_seconds;
  j["linear_seconds"] = s.linear_seconds;
  if (s.nonlinear) {
    const auto& n = *s.nonlinear;
    j["nonlinear_lower_m"] = s.nonlinear_lower_m;
    j["nonlinear_deviation_m"] = n.best.evaluation.deviation_m;
    j["nonlinear_status"] = n.best.evaluation.status;
    j["nonlinear_kind"] = n.best.realisation.gust ? "one_minus_cosine" : "wind_series";
    j["nonlinear_delta"] = n.best.realisation.delta.describe();
    j["series_deviation_m"] = n.best_series.evaluation.deviation_m;
    j["gust_deviation_m"] = n.best_gust ? json(n.best_gust->evaluation.deviation_m) : json(nullptr);
    j["simulations"] = n.simulations;
    j["search_seconds"] = n.seconds;
    j["log"] = n.log;
  } else {
    j["nonlinear_lower_m"] = nullptr;
  }
  j["gap"] = std::isfinite(s.gap()) ? json(s.gap()) : json(nullptr);
  return j;
}

}  // namespace hale::worstcase
