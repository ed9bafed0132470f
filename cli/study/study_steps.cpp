// The study's steps (study_steps.hpp): thin sequences of library calls, results as structs
// (study_results.hpp).
#include "cli/study/study_steps.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>
#include <tuple>

#include "cli/search_space.hpp"
#include "cli/takeoff_binding.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/threads.hpp"
#include "common/timing.hpp"
#include "iqc/analysis.hpp"
#include "iqc/problem_file.hpp"
#include "linearize/takeoff_analysis.hpp"
#include "linearize/wind_scaling.hpp"
#include "models/wind_series.hpp"
#include "montecarlo/campaign.hpp"
#include "montecarlo/command.hpp"
#include "sim/result_io.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "worstcase/sandwich.hpp"

namespace hale::study {
namespace {
using nlohmann::json;
namespace fs = std::filesystem;

// The nominal takeoff of the study: the scenario without wind and without sensor noise.
const Overrides kNominal = {{"scenario.wind.enabled", "false"},
                            {"scenario.sensors.noise", "false"}};

// The study's model overrides followed by `extra` (which win).
Overrides with_model(const StudyConfig& c, const Overrides& extra = {}) {
  Overrides all = c.model_overrides;
  all.insert(all.end(), extra.begin(), extra.end());
  return all;
}

// The derivative factors the covered bound carries (the campaign's, unless parameter_cover is off).
std::vector<linearize::ParameterRange> covered_parameters(const StudyConfig& c,
                                                          const sim::Scenario& sc) {
  if (!c.parameter_cover) return {};
  return linearize::campaign_parameter_ranges(c.campaign_file, sc.aircraft->uncertainty);
}

// The linearisation of the study (as hale linearize), its problem file written at bound b with
// the parameter channels of the covered bound.
linearize::TakeoffAnalysisSettings analysis_settings(const StudyConfig& c, const sim::Scenario& sc,
                                                     double b) {
  linearize::TakeoffAnalysisSettings s;
  s.grid_s = c.grid_s;
  s.order = c.order;
  s.reduction = linearize::reduction_method(c.reduction, "linearize.reduction");
  s.bound = b;
  s.wind.campaign_file = c.campaign_file;
  s.parameters = covered_parameters(c, sc);
  return s;
}

std::string parameter_key(const linearize::ParameterRange& r) {
  return std::string("aircraft.uncertainty.") + linearize::factor_name(r.factor) + "_factor";
}

double final_value(const sim::SimulationResult& r, const std::string& channel) {
  const int k = r.channel(channel);
  if (k < 0 || r.history.rows() == 0) return std::nan("");
  return r.history(r.history.rows() - 1, k);
}

iqc::AnalysisProblem load_problem_file(const std::string& file, const StepContext& x) {
  iqc::AnalysisProblem p = iqc::load_problem(file).problem;
  if (x.threads > 0) p.settings.optimizer.threads = x.threads;
  return p;
}

// The two sets of the study (docs/study.md, What each bound covers): the covered one (the disk
// and a static real block per dispersed derivative factor, as step 2 wrote it) and the paper's
// (the disk alone: the parameter blocks taken out, their Delta = 0).
struct StudyProblems {
  iqc::AnalysisProblem covered;
  iqc::AnalysisProblem disk;
  bool has_parameters = false;
};
StudyProblems split_problem(iqc::AnalysisProblem covered) {
  StudyProblems out;
  const std::vector<std::size_t> fixed = iqc::fixed_bound_blocks(covered);
  out.has_parameters = !fixed.empty();
  out.disk = iqc::without_blocks(covered, fixed);
  out.covered = std::move(covered);
  return out;
}
// The envelope's set: the covered one where step 2 wrote parameter channels, else the disk. Its
// analyses start at a neighbouring problem's optimum and only polish from there
// (optimizer.seeded_polish_only): a covered analysis from scratch costs about ten disk ones (11
// multiplier variables against 3), and the envelope needs one per horizon and trajectory.
iqc::AnalysisProblem envelope_problem(const StudyProblems& problems) {
  iqc::AnalysisProblem p = problems.has_parameters ? problems.covered : problems.disk;
  p.settings.seeded_polish_only = true;
  return p;
}
const char* envelope_set(const StudyProblems& problems) {
  return problems.has_parameters ? "covered" : "disk";
}

StudyProblems load_problems_from(const std::string& file, const StepContext& x) {
  return split_problem(load_problem_file(file, x));
}
StudyProblems load_problems(const StepContext& x) {
  return load_problems_from(x.study_dir + "/2-linearize/problem.yaml", x);
}

// A multiplier (search coordinates) that starts an analysis, or none.
using Seed = std::optional<std::vector<double>>;

// The record of an analysis at b.
BoundRecord record_of(const iqc::AnalysisResult& r, const iqc::AnalysisProblem& p, double b) {
  BoundRecord j;
  j.b = b;
  j.final_time_s = p.horizon.tf_s;
  j.feasible = r.feasible;
  if (r.feasible) {
    j.gamma = r.gamma;
    j.bound_m = r.bound;
    j.theta = r.theta;
  }
  j.reason = r.reason;
  j.nominal_gamma = r.nominal_gamma;
  j.riccati_solves = r.riccati_solves;
  j.seconds = r.seconds;
  j.gain_margin_db = disk_gain_margin_db(b);
  j.phase_margin_deg = disk_phase_margin_deg(b);
  return j;
}

std::string record_line(const BoundRecord& j) {
  std::ostringstream l;
  l << "    b = " << j.b << ", T = " << j.final_time_s << " s: "
    << (j.feasible ? "bound " + std::to_string(j.bound_m.value_or(std::nan(""))) + " m"
                   : "infeasible (" + j.reason + ")")
    << (j.optimised ? "" : ", the neighbour's multiplier") << " (" << j.seconds << " s)\n";
  return l.str();
}

// The problem at bound b and final time tf_s (if given).
iqc::AnalysisProblem at(iqc::AnalysisProblem p, double b, double tf_s) {
  p.uncertainty.set_bound(b);
  if (tf_s > 0.0) {
    p.horizon.tf_s = tf_s;
    iqc::validate_horizon(p, "horizons_s");
  }
  return p;
}

// One robust bound at b (and final time tf_s if given).
BoundRecord bound_record_quiet(const iqc::AnalysisProblem& problem, double b, double tf_s,
                               std::string& line, const Seed& seed = std::nullopt) {
  iqc::AnalysisProblem p = at(problem, b, tf_s);
  if (seed && !seed->empty()) p.settings.seeds.insert(p.settings.seeds.begin(), *seed);
  BoundRecord j = record_of(iqc::analyse(p), p, b);
  line = record_line(j);
  return j;
}

BoundRecord bound_record(const iqc::AnalysisProblem& p, double b, std::ostream& log,
                         double tf_s = -1.0, const Seed& seed = std::nullopt) {
  std::string line;
  BoundRecord j = bound_record_quiet(p, b, tf_s, line, seed);
  log << line << std::flush;
  return j;
}

// The bound at b and final time tf_s of the multiplier of `seed` (a neighbouring problem's
// record), verified at the final tolerance without a search over multipliers: a guaranteed bound,
// not optimised. Without a feasible seed: no bound (infeasible, not optimised).
BoundRecord verified_record(const iqc::AnalysisProblem& problem, double b, double tf_s,
                            const BoundRecord& seed) {
  const iqc::AnalysisProblem p = at(problem, b, tf_s);
  BoundRecord j;
  if (seed.feasible && seed.theta && seed.gamma) {
    j = record_of(iqc::analyse_multiplier(p, *seed.theta, *seed.gamma), p, b);
  } else {
    j = record_of(iqc::AnalysisResult{}, p, b);
    j.reason = "no neighbouring multiplier";
  }
  j.optimised = false;
  return j;
}

// f(i) for every i in [0, n) on up to `workers` OpenMP threads, dynamically scheduled (so each f
// must not depend on the others' order); the first exception thrown is rethrown after the loop.
template <class F>
void parallel_for(long n, int workers, const F& f) {
  std::exception_ptr failure;
  std::mutex failure_mutex;
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1L, std::min <long>(workers, n)))
  for (long i = 0; i < n; ++i) {
    try {
      f(static_cast<std::size_t>(i));
    } catch (...) {  // an exception must not leave the parallel region
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

// Independent bounds (b, final time) computed concurrently (OpenMP), one single-threaded
// analysis per worker: the population of one analysis does not keep two cores busy (its bisections
// are sequential), whole analyses do. Each analysis is deterministic for any thread count, so the
// results do not depend on the schedule; they come back in the order of `cases`.
// `seeds`, if given, holds one multiplier (search coordinates, or none) per case: the optimum of
// a neighbouring problem, the first member of that analysis's population.
std::vector<BoundRecord> bound_records(const iqc::AnalysisProblem& p,
                                       const std::vector<std::pair<double, double>>& cases,
                                       int workers, std::ostream& log,
                                       const std::vector<Seed>& seeds = {}) {
  std::vector<BoundRecord> out(cases.size());
  const auto seed_of = [&](std::size_t i) { return i < seeds.size() ? seeds[i] : Seed(); };
  if (workers <= 1 || cases.size() <= 1) {
    for (std::size_t i = 0; i < cases.size(); ++i)
      out[i] = bound_record(p, cases[i].first, log, cases[i].second, seed_of(i));
    return out;
  }
  iqc::AnalysisProblem single = p;
  single.settings.optimizer.threads = 1;
  std::mutex log_mutex;
  parallel_for(static_cast<long>(cases.size()), workers, [&](std::size_t k) {
    std::string line;
    out[k] = bound_record_quiet(single, cases[k].first, cases[k].second, line, seed_of(k));
    const std::lock_guard lock(log_mutex);
    log << line << std::flush;
  });
  return out;
}

// The result of an earlier step, which a later one needs (the study runs them in order and stops
// after a step that later ones cannot do without failed).
template <class Result>
const Result& finished(const std::optional<Result>& result, const char* step) {
  HALE_DEMAND(result.has_value(), std::string("the result of step ") + step);
  return *result;
}

int worker_count(const StepContext& x) {
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  return bounded_threads(x.threads, hw, std::numeric_limits<int>::max());
}

void write_records_csv(const std::string& path, const std::vector<BoundRecord>& records) {
  std::vector<std::string> cols = {
      "b",       "final_time_s",   "feasible",         "gamma",
      "bound_m", "gain_margin_db", "phase_margin_deg", "riccati_solves",
      "seconds"};
  Eigen::MatrixXd t(static_cast<Eigen::Index>(records.size()),
                    static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < records.size(); ++i) {
    const BoundRecord& r = records[i];
    const auto row = static_cast<Eigen::Index>(i);
    t(row, 0) = r.b;
    t(row, 1) = r.final_time_s;
    t(row, 2) = r.feasible ? 1.0 : 0.0;
    t(row, 3) = r.gamma.value_or(std::nan(""));
    t(row, 4) = r.bound_m.value_or(std::nan(""));
    t(row, 5) = r.gain_margin_db;
    t(row, 6) = r.phase_margin_deg;
    t(row, 7) = static_cast<double>(r.riccati_solves);
    t(row, 8) = r.seconds;
  }
  write_csv_file(path, cols, t);
}

}  // namespace

void nest_bounds(const iqc::AnalysisProblem& p, std::vector<BoundRecord>& sweep,
                 std::ostream& log) {
  for (std::size_t i = sweep.size(); i-- > 1;) {
    const BoundRecord& hi = sweep[i];
    BoundRecord& lo = sweep[i - 1];
    if (!hi.feasible || (lo.feasible && lo.gamma && hi.gamma && *lo.gamma <= *hi.gamma)) continue;
    BoundRecord v = verified_record(p, lo.b, -1.0, hi);
    if (!v.feasible || (lo.feasible && lo.gamma && *v.gamma >= *lo.gamma)) continue;
    v.riccati_solves += lo.riccati_solves;
    v.seconds += lo.seconds;
    log << "    b = " << lo.b << ": the multiplier of b = " << hi.b << " gives a lower bound, "
        << *v.bound_m << " m\n";
    lo = v;
  }
}

double disk_gain_margin_db(double b) { return 20.0 * std::log10((1.0 + b) / (1.0 - b)); }
double disk_phase_margin_deg(double b) { return 2.0 * std::atan(b) * 180.0 / std::numbers::pi; }

NominalResult step_nominal(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Scenario sc = sim::load_scenario(c.scenario_file, with_model(c, kNominal));
  const sim::SimulationResult r = sim::simulate(sc);
  sim::write_simulation_outputs(r, sc, x.dir);
  NominalResult j;
  j.status = sim::to_string(r.status);
  j.reason = r.reason;
  j.ok = r.status == sim::RunStatus::kOk;
  j.release_s = sc.release_s;
  j.end_s = sc.end_s;
  j.final_altitude_m = final_value(r, "altitude_m");
  j.min_altitude_after_release_m = r.min_altitude_after_release_m;
  j.ground_clearance_m = sc.aircraft->ground_clearance_m;
  j.clearance_at_end_m = final_value(r, "altitude_m") - sc.aircraft->ground_clearance_m;
  j.seconds = seconds_since(t0);
  return j;
}

LinearizeResult step_linearize(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Scenario sc = sim::load_scenario(c.scenario_file, with_model(c));
  const linearize::TakeoffAnalysisSettings s = analysis_settings(c, sc, c.design_bound);
  const linearize::TakeoffAnalysis a = linearize::analyse_takeoff(sc, s);
  if (a.ok) linearize::write_takeoff_analysis(a, s, x.dir);
  LinearizeResult j;
  j.ok = a.ok;
  j.reason = a.reason;
  if (a.ok) j.summary = linearize::summary_json(a, s);
  j.order = a.ok ? a.reduced.models.front().nx() : 0;
  j.nominal_gain = a.nominal_gain.gain;
  j.nominal_gain_full = a.nominal_gain_full.gain;
  j.disturbance_norm = a.wind.l2_norm;
  j.horizon_s = {a.t0_s, a.tf_s};
  j.seconds = seconds_since(t0);
  return j;
}

BoundsResult step_bounds(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  std::ostream& log = *x.log;
  const StudyProblems problems = load_problems(x);
  const iqc::AnalysisProblem& p = problems.disk;  // the sweep of Fig. 7 is the paper's set
  const double clearance = finished(x.done->nominal, kNominalStep).clearance_at_end_m;
  const LinearizeResult& linearized = finished(x.done->linearize, kLinearizeStep);
  BoundsResult j;
  log << "    design bound (the disk):\n";
  j.design = bound_record(p, c.design_bound, log);
  j.covered_parameters = linearized.parameter_channel_keys();
  if (problems.has_parameters) {
    log << "    covered bound (the disk and the dispersed derivative factors):\n";
    // Not seeded with the disk's optimum: the parameter blocks' G scalings decide feasibility, and
    // every start tried from it (with G = 0 or near the optimum's) was infeasible.
    j.design_covered = bound_record(problems.covered, c.design_bound, log);
  } else {
    j.design_covered = j.design;
  }
  // The paper's wind scaling: its Eq. 17 energy used as the L2 norm of the wind (docs/study.md).
  // The bound is linear in the norm: gamma times that number.
  const double paper_norm = linearized.wind_energy_m3ps2();
  const auto scaled = [&](const BoundRecord& r) {
    return r.feasible ? std::optional<double>(r.gamma.value_or(std::nan("")) * paper_norm)
                      : std::nullopt;
  };
  j.paper_wind_scaling = {paper_norm, scaled(j.design), scaled(j.design_covered)};
  // Fig. 7: coarse steps until infeasible, then bisection of the edge.
  std::vector<BoundRecord> sweep;
  double last_feasible = -1.0;
  double first_infeasible = -1.0;
  std::vector<double> coarse;
  for (int k = 0;; ++k) {
    const double b = std::min(c.sweep.start + k * c.sweep.step, c.sweep.stop);
    coarse.push_back(b);
    if (b >= c.sweep.stop) break;
  }
  // In waves of one point per worker, stopping after the first wave with an infeasible b.
  const int workers = worker_count(x);
  for (std::size_t k = 0; k < coarse.size() && first_infeasible < 0.0;) {
    std::vector<std::pair<double, double>> wave;
    for (; k < coarse.size() && wave.size() < static_cast<std::size_t>(workers); ++k)
      wave.emplace_back(coarse[k], -1.0);
    for (BoundRecord& r : bound_records(p, wave, workers, log)) {
      const double b = r.b;
      if (first_infeasible >= 0.0 && b > first_infeasible) continue;  // beyond the edge: not needed
      sweep.push_back(r);
      if (r.feasible) {
        last_feasible = std::max(last_feasible, b);
      } else if (first_infeasible < 0.0 || b < first_infeasible) {
        first_infeasible = b;
      }
    }
  }
  // Feasible points above the first infeasible one would make the edge ambiguous: keep the
  // contiguous feasible range only.
  if (first_infeasible >= 0.0) {
    last_feasible = -1.0;
    for (const BoundRecord& r : sweep) {
      if (r.feasible && r.b < first_infeasible) last_feasible = std::max(last_feasible, r.b);
    }
  }
  if (first_infeasible > 0.0 && last_feasible >= 0.0) {
    double lo = last_feasible;
    double hi = first_infeasible;
    while (hi - lo > c.sweep.resolution * (1.0 + 1e-9)) {
      const double mid = 0.5 * (lo + hi);
      BoundRecord r = bound_record(p, mid, log);
      (r.feasible ? lo : hi) = mid;
      sweep.push_back(r);
    }
    last_feasible = lo;
    first_infeasible = hi;
  }
  std::sort(sweep.begin(), sweep.end(),
            [](const BoundRecord& a, const BoundRecord& b) { return a.b < b.b; });
  nest_bounds(p, sweep, log);
  j.sweep = sweep;
  if (last_feasible >= 0.0) j.largest_feasible_b = last_feasible;
  if (first_infeasible >= 0.0) j.first_infeasible_b = first_infeasible;
  // The first b whose bound exceeds the clearance at the end (or that has no bound at all).
  double impact = -1.0;
  for (const BoundRecord& r : sweep) {
    if (!r.feasible || r.bound_m.value_or(std::nan("")) > clearance) {
      impact = r.b;
      break;
    }
  }
  j.clearance_m = clearance;
  if (impact >= 0.0) j.impact_b = impact;
  j.impact_by_infeasibility =
      impact >= 0.0 && first_infeasible >= 0.0 && impact >= first_infeasible;
  if (impact >= 0.0) {
    j.impact_gain_margin_db = disk_gain_margin_db(impact);
    j.impact_phase_margin_deg = disk_phase_margin_deg(impact);
  }
  if (last_feasible >= 0.0) {
    j.largest_feasible_gain_margin_db = disk_gain_margin_db(last_feasible);
    j.largest_feasible_phase_margin_deg = disk_phase_margin_deg(last_feasible);
  }
  write_records_csv(x.dir + "/sweep.csv", sweep);
  j.seconds = seconds_since(t0);
  return j;
}

// The range [low, high] of the value the campaign disperses under `key`, and its nominal; false if
// it does not disperse it. An unbounded dispersion cannot be covered (InputError).
struct DispersedValue {
  double low = 0.0;
  double high = 0.0;
  double nominal = 0.0;
};
bool dispersed_range(const StudyConfig& c, const std::string& key, DispersedValue& out) {
  const mc::Campaign campaign =
      mc::load_campaign(c.campaign_file, cli::bind_takeoff(c.scenario_file).nominal);
  for (const Dispersion& d : campaign.dispersions) {
    if (d.key != key) continue;
    out.nominal = d.nominal;
    if (d.distribution == Distribution::kNormal)
      throw InputError(c.file, "iqc.trajectory_cover.key", key,
                       "a key the campaign disperses over a bounded range (" + c.campaign_file +
                           " draws it from an unbounded normal)");
    std::tie(out.low, out.high) = value_range(d);
    return true;
  }
  return false;
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The corners of the box of the covered derivative factors, each as overrides, the nominal
// factors (no override) first.
std::vector<Overrides> parameter_corners(const std::vector<linearize::ParameterRange>& params) {
  std::vector<Overrides> out = {{}};
  const std::size_t corners = params.empty() ? 0 : std::size_t{1} << params.size();
  for (std::size_t k = 0; k < corners; ++k) {
    Overrides o;
    for (std::size_t i = 0; i < params.size(); ++i)
      o.push_back({parameter_key(params[i]),
                   number_text(((k >> i) & 1U) != 0 ? params[i].high : params[i].low)});
    out.push_back(o);
  }
  return out;
}

// The trajectory term: the largest |h(t; v, k) - h(t; nominal)| of the takeoff without wind over
// `samples` values v across [low, high] of the covered key, each with the covered derivative
// factors k at their nominal and at every corner of their box: the trajectories the analysis is
// not made about (docs/study.md). Nonlinear runs on the output grid, in parallel (each its own
// run; reduced in index order).
TrajectoryTerm trajectory_term(const StudyConfig& c, const std::string& key,
                               const DispersedValue& range,
                               const std::vector<linearize::ParameterRange>& params,
                               const std::string& file) {
  const sim::SimulationResult nominal =
      sim::simulate(sim::load_scenario(c.scenario_file, with_model(c, kNominal)));
  const int ch = nominal.channel("altitude_m");
  const int tc = nominal.channel("time_s");
  HALE_DEMAND(ch >= 0 && tc >= 0, "the simulation records time_s and altitude_m");
  // The scenarios, loaded in order (one aircraft per corner), then flown in parallel.
  const std::vector<Overrides> corners = parameter_corners(params);
  std::vector<sim::Scenario> cases;
  std::vector<std::string> labels;
  for (const Overrides& corner : corners) {
    Overrides o = kNominal;
    o.insert(o.end(), corner.begin(), corner.end());
    const sim::Scenario base = sim::load_scenario(c.scenario_file, with_model(c, o));
    for (int k = 0; k < c.trajectory_samples; ++k) {
      const double v = range.low + (range.high - range.low) * k / (c.trajectory_samples - 1);
      Overrides so = with_model(c, o);
      so.push_back({key, number_text(v)});
      // A scenario value reuses the corner's aircraft and laws; another one loads them again.
      cases.push_back(key.rfind("scenario.", 0) == 0
                          ? sim::load_scenario_with(c.scenario_file,
                                                    overrides_with_prefix(so, "scenario"),
                                                    base.aircraft, base.laws)
                          : sim::load_scenario(c.scenario_file, so));
      std::string label = key + " = " + number_text(v);
      for (const auto& q : corner) label += ", " + q.path + " = " + q.value;
      labels.push_back(label);
    }
  }
  std::vector<sim::SimulationResult> results(cases.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < cases.size(); ++i) results[i] = sim::simulate(cases[i]);

  const Eigen::Index n = nominal.history.rows();
  // time, max |dh| (all), dh at low, dh at high (nominal factors), max |dh| with the nominal
  // factors
  Eigen::MatrixXd table = Eigen::MatrixXd::Zero(n, 5);
  table.col(0) = nominal.history.col(tc);
  TrajectoryTerm term;
  term.runs = json::array();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const sim::SimulationResult& r = results[i];
    term.runs.push_back(
        {{"case", labels[i]}, {"status", sim::to_string(r.status)}, {"reason", r.reason}});
    if (r.status != sim::RunStatus::kOk || r.history.rows() != n) {
      TrajectoryTerm failed;
      failed.reason =
          "the takeoff at " + labels[i] + ": " + sim::to_string(r.status) + " " + r.reason;
      return failed;
    }
    const Eigen::VectorXd dh = r.history.col(ch) - nominal.history.col(ch);
    table.col(1) = table.col(1).cwiseMax(dh.cwiseAbs());
    const auto sample = static_cast<int>(i % static_cast<std::size_t>(c.trajectory_samples));
    if (i < static_cast<std::size_t>(c.trajectory_samples)) {  // the nominal factors
      table.col(4) = table.col(4).cwiseMax(dh.cwiseAbs());
      if (sample == 0) table.col(2) = dh;
      if (sample == c.trajectory_samples - 1) table.col(3) = dh;
    }
  }
  write_csv_file(file,
                 {"time_s", "max_abs_dev_altitude_m", "dev_altitude_m_at_low",
                  "dev_altitude_m_at_high", "max_abs_dev_altitude_m_nominal_factors"},
                 table);
  term.ok = true;
  term.parameters = json::array();
  for (const auto& q : params)
    term.parameters.push_back({{"key", parameter_key(q)}, {"low", q.low}, {"high", q.high}});
  term.max_m = table.col(1).maxCoeff();
  term.max_nominal_factors_m = table.col(4).maxCoeff();
  return term;
}

// The largest relative difference of two trajectories' bounds over the horizons (infinite where
// either is infeasible).
double neighbour_difference(const std::vector<BoundRecord>& a, const std::vector<BoundRecord>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].feasible || !b[i].feasible) return std::numeric_limits<double>::infinity();
    const double x = a[i].bound_m.value_or(std::nan("")), y = b[i].bound_m.value_or(std::nan(""));
    worst = std::max(worst, std::abs(x - y) / std::max(x, y));
  }
  return worst;
}

// The bounds at c.horizon_bound over the horizons of the nominal trajectory, longest first, each
// analysis started at the optimum of the horizon after it and the longest at `theta` (the design's
// optimum: the same problem when the horizon bound is the design b). Neighbouring horizons have
// neighbouring optima, so the polish alone goes a short way each time; started from the longest
// horizon's optimum, the shortest took five times the solves (1574 against 324). One after
// another, each analysis with every thread of the study.
std::vector<BoundRecord> chained_horizon_records(const StudyConfig& c, const StepContext& x,
                                                 const iqc::AnalysisProblem& p, const Seed& theta) {
  std::vector<BoundRecord> found(c.horizons_s.size());
  Seed seed = theta;
  for (std::size_t k = c.horizons_s.size(); k-- > 0;) {
    found[k] = bound_record(p, c.horizon_bound, *x.log, p.horizon.t0_s + c.horizons_s[k], seed);
    found[k].horizon_s = c.horizons_s[k];
    if (found[k].feasible) seed = found[k].theta;
  }
  return found;
}

// A trajectory of the envelope's grid: its analysis problem (the envelope's set) and its bounds
// over the horizons.
struct GridTrajectory {
  iqc::AnalysisProblem problem;
  std::vector<BoundRecord> records;
};
using TrajectoryGrid = std::map<double, GridTrajectory>;

// The bounds over the horizons about the trajectory at `value` of the covered key, as the
// linearisation step makes them (written to `dir`), each the bound of the multiplier of `seeds`
// (a neighbour's records at the same horizons) verified, not optimised (optimise_envelope).
// The wind's set is the campaign's (`wind`, made about the nominal scenario): a campaign dispersed
// about the trajectory's value instead would reach beyond the campaign's range (its lowest
// airspeed one dispersion below the grid's lowest, and so a larger wind norm).
GridTrajectory grid_trajectory(const StudyConfig& c, const StepContext& x, const std::string& key,
                               double value, const linearize::WindScaling& wind,
                               const std::vector<BoundRecord>& seeds, const std::string& dir,
                               std::string& failure) {
  *x.log << "    trajectory at " << key << " = " << value << ":\n" << std::flush;
  const sim::Scenario sc =
      sim::load_scenario(c.scenario_file, with_model(c, {{key, number_text(value)}}));
  linearize::TakeoffAnalysisSettings s = analysis_settings(c, sc, c.horizon_bound);
  s.wind.energy_m3ps2 = wind.energy_m3ps2;
  s.wind.airspeed_mps = wind.airspeed_mps;
  const linearize::TakeoffAnalysis a = linearize::analyse_takeoff(sc, s);
  if (!a.ok) {
    failure = "linearisation at " + key + " = " + number_text(value) + ": " + a.reason;
    return {};
  }
  linearize::write_takeoff_analysis(a, s, dir);
  GridTrajectory t{envelope_problem(load_problems_from(dir + "/problem.yaml", x)), {}};
  t.records.resize(c.horizons_s.size());
  parallel_for(static_cast<long>(c.horizons_s.size()), worker_count(x), [&](std::size_t i) {
    t.records[i] = verified_record(t.problem, c.horizon_bound,
                                   t.problem.horizon.t0_s + c.horizons_s[i], seeds.at(i));
    t.records[i].horizon_s = c.horizons_s[i];
  });
  for (const BoundRecord& r : t.records) *x.log << record_line(r);
  return t;
}

// A bound's value for the envelope's choice: infinite where there is none.
double bound_or_infinity(const BoundRecord& r) {
  return r.feasible ? r.bound_m.value_or(std::nan("")) : std::numeric_limits<double>::infinity();
}

// Optimises the bound of horizon i about the trajectory at `value` (a seeded polish from the
// multiplier of the nearest optimised trajectory, single-threaded). An optimised bound is at most
// the verified one it replaces: the smaller of the two is kept.
void optimise_record(const StudyConfig& c, const StepContext& x, TrajectoryGrid& grid, double value,
                     std::size_t i, const char* why, std::mutex& log_mutex) {
  GridTrajectory& t = grid.at(value);
  BoundRecord& r = t.records[i];
  Seed seed = r.theta;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& [v, other] : grid) {
    const BoundRecord& n = other.records[i];
    if (n.optimised && n.feasible && std::abs(v - value) < nearest) {
      nearest = std::abs(v - value);
      seed = n.theta;
    }
  }
  iqc::AnalysisProblem single = t.problem;
  single.settings.optimizer.threads = 1;
  std::string line;
  BoundRecord o = bound_record_quiet(single, c.horizon_bound, r.final_time_s, line, seed);
  o.horizon_s = r.horizon_s;
  o.riccati_solves += r.riccati_solves;
  o.seconds += r.seconds;
  if (r.feasible && !(o.feasible && *o.bound_m < *r.bound_m)) {
    // The neighbour's multiplier stays the better one: keep it, now as the optimum found.
    const BoundRecord verified = r;
    o.feasible = true;
    o.gamma = verified.gamma;
    o.bound_m = verified.bound_m;
    o.theta = verified.theta;
    o.reason.clear();
  }
  r = o;
  const std::lock_guard lock(log_mutex);
  *x.log << "    " << why << " at T = " << c.horizons_s[i] << " s, optimised the trajectory at "
         << value << ":\n"
         << line << std::flush;
}

// Optimises the grid's bounds where they decide the envelope: at each horizon, the trajectory with
// the largest bound is optimised until the largest bound is an optimised one. So the envelope is
// the largest optimised bound, as if every trajectory had been optimised, with a fraction of the
// solves: a neighbour's multiplier is within about 1 % of a trajectory's optimum (docs/study.md).
// The horizons are independent, one single-threaded analysis per worker.
void optimise_envelope(const StudyConfig& c, const StepContext& x, TrajectoryGrid& grid) {
  std::mutex log_mutex;
  parallel_for(static_cast<long>(c.horizons_s.size()), worker_count(x), [&](std::size_t i) {
    for (;;) {
      auto top = grid.begin();
      for (auto it = grid.begin(); it != grid.end(); ++it)
        if (bound_or_infinity(it->second.records[i]) > bound_or_infinity(top->second.records[i]))
          top = it;
      if (top->second.records[i].optimised) return;  // (or an infeasible optimised one)
      optimise_record(c, x, grid, top->first, i, "envelope", log_mutex);
    }
  });
}

// Optimises, at each horizon, the larger bound of every pair of neighbouring trajectories whose
// bounds differ by more than the tolerance while that bound is only a neighbour's multiplier
// verified: such a bound can lie far above the trajectory's optimum (with the unsteady strips up
// to 20 %), and refining the grid for it would add trajectories (a linearisation each) for a
// difference the optimum does not have. A difference left with the larger bound optimised is
// real (the smaller one's optimum lies at or below it), and the interval is refined.
void optimise_differences(const StudyConfig& c, const StepContext& x, TrajectoryGrid& grid) {
  std::mutex log_mutex;
  const auto differ = [&](const BoundRecord& a, const BoundRecord& b) {
    if (!a.feasible || !b.feasible) return true;
    const double u = a.bound_m.value_or(std::nan("")), v = b.bound_m.value_or(std::nan(""));
    return std::abs(u - v) / std::max(u, v) > c.trajectory_tolerance;
  };
  parallel_for(static_cast<long>(c.horizons_s.size()), worker_count(x), [&](std::size_t i) {
    for (bool changed = true; changed;) {
      changed = false;
      for (auto it = grid.begin(); std::next(it) != grid.end() && !changed; ++it) {
        const auto next = std::next(it);
        const BoundRecord &a = it->second.records[i], &b = next->second.records[i];
        if (!differ(a, b)) continue;
        const auto larger = bound_or_infinity(a) >= bound_or_infinity(b) ? it : next;
        if (larger->second.records[i].optimised) continue;
        optimise_record(c, x, grid, larger->first, i, "grid difference", log_mutex);
        changed = true;
      }
    }
  });
}

// Where neighbouring grid trajectories' bounds differ by more than the tolerance: the intervals
// to split (midpoint, the left neighbour's records as seeds) and those too narrow to split (an
// interval as narrow as an even grid of grid_points values would be: a difference that remains
// there is a jump of the bound with the value, which refinement does not remove; it is reported).
struct GridDifferences {
  double largest = 0.0;
  std::vector<std::pair<double, std::vector<BoundRecord>>> split;
  std::vector<UnresolvedInterval> unresolved;
};
GridDifferences grid_differences(const StudyConfig& c, const TrajectoryGrid& grid,
                                 double min_width) {
  GridDifferences out;
  for (auto it = grid.begin(); std::next(it) != grid.end(); ++it) {
    const auto next = std::next(it);
    const double d = neighbour_difference(it->second.records, next->second.records);
    out.largest = std::max(out.largest, d);
    if (d <= c.trajectory_tolerance) continue;
    if (next->first - it->first > min_width) {
      out.split.emplace_back(0.5 * (it->first + next->first), it->second.records);
    } else {
      out.unresolved.push_back({it->first, next->first, d});
    }
  }
  return out;
}

// The largest bound of each horizon over the grid (the envelope), with the solves and seconds
// of every trajectory's analyses.
std::vector<BoundRecord> largest_bounds(const TrajectoryGrid& grid, double nominal) {
  std::vector<BoundRecord> combined = grid.at(nominal).records;
  for (const auto& [value, t] : grid) {
    if (value == nominal) continue;
    for (std::size_t i = 0; i < t.records.size(); ++i) {
      BoundRecord& m = combined[i];
      const BoundRecord& r = t.records[i];
      m.gamma.reset();  // a largest bound over problems, not one problem's gain
      m.riccati_solves += r.riccati_solves;
      m.seconds += r.seconds;
      if (!r.feasible) {
        m.feasible = false;
        m.bound_m.reset();
      } else if (m.feasible) {
        m.bound_m = std::max(m.bound_m.value_or(std::nan("")), r.bound_m.value_or(std::nan("")));
      }
    }
  }
  return combined;
}

// The envelope's cover of a dispersed trajectory value (c.trajectory_cover): the bounds over the
// horizons about the trajectories of a grid of its values, refined until neighbouring
// bounds differ by less than the tolerance, and the trajectory term.
TrajectoryCover trajectory_cover(const StudyConfig& c, const StepContext& x,
                                 const iqc::AnalysisProblem& nominal_problem,
                                 const std::vector<BoundRecord>& nominal_records) {
  TrajectoryCover cover;
  cover.key = c.trajectory_cover;
  const std::string& key = cover.key;
  DispersedValue range;
  if (!dispersed_range(c, key, range)) return cover;
  cover.dispersed = true;
  cover.low = range.low;
  cover.high = range.high;
  cover.ok = true;
  const sim::Scenario sc = sim::load_scenario(c.scenario_file, with_model(c));
  cover.term =
      trajectory_term(c, key, range, covered_parameters(c, sc), x.dir + "/trajectory_term.csv");
  if (!cover.term.ok) {
    cover.ok = false;
    cover.reason = cover.term.reason;
    return cover;
  }
  // The grid: the nominal trajectory (its records given), both ends, then midpoints of every
  // interval whose ends' bounds differ by more than the tolerance, until none does or the grid
  // has grid_points values. The refinement compares the verified neighbour multipliers' bounds
  // (a few solves each), optimised first where they differ by more than the tolerance; the
  // envelope's decisive ones are optimised once the grid stands.
  TrajectoryGrid grid = {{range.nominal, {nominal_problem, nominal_records}}};
  const linearize::WindScaling wind =
      linearize::wind_scaling(sc, analysis_settings(c, sc, c.horizon_bound).wind);
  const auto add = [&](double value, const std::vector<BoundRecord>& seeds) {
    std::string failure;
    GridTrajectory t = grid_trajectory(c, x, key, value, wind, seeds,
                                       x.dir + "/trajectory_" + number_text(value), failure);
    if (!failure.empty()) {
      cover.ok = false;
      cover.reason = failure;
      return false;
    }
    grid[value] = std::move(t);
    return true;
  };
  for (double end : {range.low, range.high})
    if (!grid.contains(end) && !add(end, nominal_records)) return cover;
  const double min_width = (range.high - range.low) / (c.trajectory_grid_points - 1) * (1.0 + 1e-9);
  const auto full = [&] {
    return grid.size() >= static_cast<std::size_t>(c.trajectory_grid_points);
  };
  const auto differences = [&] {
    optimise_differences(c, x, grid);
    return grid_differences(c, grid, min_width);
  };
  for (GridDifferences d = differences(); !d.split.empty() && !full(); d = differences()) {
    for (const auto& [mid, seeds] : d.split) {
      if (full()) break;
      if (!add(mid, seeds)) return cover;
    }
  }
  optimise_envelope(c, x, grid);
  const GridDifferences d = grid_differences(c, grid, min_width);
  for (const auto& [value, t] : grid) {
    CoveredTrajectory ct{value, {}, t.records};
    for (const BoundRecord& r : t.records) ct.bounds_m.push_back(r.bound_m);
    cover.trajectories.push_back(ct);
    cover.grid.push_back(value);
  }
  cover.tolerance = c.trajectory_tolerance;
  cover.largest_neighbour_difference = d.largest;
  cover.tolerance_met = d.largest <= c.trajectory_tolerance;
  cover.unresolved_intervals = d.unresolved;  // narrowest intervals still above the tolerance
  cover.records = largest_bounds(grid, range.nominal);
  return cover;
}

void check_study_inputs(const StudyConfig& c) {
  DispersedValue range;
  if (!c.trajectory_cover.empty()) (void)dispersed_range(c, c.trajectory_cover, range);
  (void)covered_parameters(c, sim::load_scenario(c.scenario_file, with_model(c)));
}

HorizonsResult step_horizons(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  const StudyProblems problems = load_problems(x);
  const BoundsResult& bounds = finished(x.done->bounds, kBoundsStep);
  const BoundRecord& design = problems.has_parameters ? bounds.design_covered : bounds.design;
  HorizonsResult j;
  const iqc::AnalysisProblem envelope = envelope_problem(problems);
  j.records = chained_horizon_records(c, x, envelope, design.theta);
  write_records_csv(x.dir + "/horizons.csv", j.records);
  j.set = envelope_set(problems);
  j.b = c.horizon_bound;
  j.release_s = problems.disk.horizon.t0_s;
  if (!c.trajectory_cover.empty()) {
    j.cover = trajectory_cover(c, x, envelope, j.records);
    if (j.cover->ok)  // its records: the largest bounds over the grid
      write_records_csv(x.dir + "/horizons_cover.csv", j.cover->records);
  }
  j.seconds = seconds_since(t0);
  return j;
}

WorstCaseResult step_worst_case(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  iqc::AnalysisProblem p = load_problems(x).disk;  // the paper's comparison: the disk alone
  p.uncertainty.set_bound(c.replay_bound);
  const iqc::AnalysisResult r = iqc::analyse(p);
  WorstCaseResult j;
  j.b = c.replay_bound;
  j.feasible = r.feasible;
  j.reason = r.reason;
  if (r.feasible) j.bound_m = r.bound;
  j.gamma = r.gamma;
  j.nominal_gamma = r.nominal_gamma;
  j.iqc_seconds = r.seconds;
  if (!r.feasible) {
    j.seconds = seconds_since(t0);
    return j;
  }
  // The wind to replay: the exact worst case of the nominal system (Gramian and adjoint), as in
  // the paper, whose bound at a small b it is compared with.
  iqc::AnalysisProblem nominal = p;
  nominal.uncertainty = iqc::IqcMultiplier();
  const iqc::AnalysisResult rn = iqc::analyse(nominal);
  const iqc::Signal sig = iqc::worst_case_disturbance(nominal, rn);
  j.nominal_bound_m = rn.bound;
  const std::string channel = p.plant.input_names.size() > static_cast<std::size_t>(p.nw)
                                  ? p.plant.input_names[static_cast<std::size_t>(p.nw)]
                                  : "wind_down_mps";
  const double nominal_h = finished(x.done->nominal, kNominalStep).final_altitude_m;
  // The disturbance set is symmetric: both signs are worst cases of |e(T)|; the nonlinear
  // aircraft answers them differently, so both are replayed.
  for (double sign : {1.0, -1.0}) {
    const std::string tag = sign > 0 ? "plus" : "minus";
    Eigen::MatrixXd table(sig.values.rows(), 2);
    for (Eigen::Index i = 0; i < sig.values.rows(); ++i) {
      table(i, 0) = sig.times_s[static_cast<std::size_t>(i)];
      table(i, 1) = sign * sig.values(i, 0);
    }
    const std::string wind_file = x.dir + "/wind_" + tag + ".csv";
    write_csv_file(wind_file, {"time_s", channel}, table);
    sim::Scenario sc = sim::load_scenario(
        c.scenario_file,
        with_model(c, {{"scenario.wind.enabled", "true"}, {"scenario.sensors.noise", "false"}}));
    sc.wind.gust.reset();
    sc.wind.turbulence.reset();
    sc.wind.series = models::load_wind_series(wind_file);
    sc.wind.series_file = wind_file;
    const sim::SimulationResult sr = sim::simulate(sc);
    sim::write_simulation_outputs(sr, sc, x.dir + "/replay_" + tag);
    j.replays.push_back({sign, sim::to_string(sr.status), sr.reason, final_value(sr, "altitude_m"),
                         final_value(sr, "altitude_m") - nominal_h});
  }
  // The downward replay is the one that matters for the ground; report it first.
  const bool minus_down = j.replays[1].deviation_m < j.replays[0].deviation_m;
  j.down = j.replays[minus_down ? 1 : 0];
  j.wind_l2_norm = sig.l2_norm;
  j.seconds = seconds_since(t0);
  return j;
}

MonteCarloResult step_montecarlo(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  mc::CampaignOptions o;
  o.campaign_file = c.campaign_file;
  if (c.runs) o.runs = *c.runs;
  o.threads = x.threads;
  o.out_dir = x.dir;
  o.resume = x.resume && fs::exists(x.dir + "/journal.jsonl");
  // The bound that covers the campaign's set.
  const BoundRecord& design = finished(x.done->bounds, kBoundsStep).design_covered;
  if (design.bound_m) o.bound = *design.bound_m;
  o.quiet = x.quiet;
  for (const auto& m : c.model_overrides) o.set.push_back(m.path + "=" + m.value);
  std::ostringstream out;
  const int code = mc::run_campaign_command(o, cli::bind_takeoff, out);
  MonteCarloResult j;
  j.exit_code = code;
  j.ok = code == 0;
  j.output = out.str();
  if (code == 0) {
    std::ifstream in(x.dir + "/summary.json");
    j.summary = json::parse(in).get<CampaignSummary>();
  }
  j.seconds = seconds_since(t0);
  return j;
}

namespace {
// The b of the sweep for the further searches: `count` feasible ones other than the design b,
// spread evenly over the feasible range (by index of the sorted records).
std::vector<BoundRecord> other_bound_records(const StudyConfig& c, const BoundsResult& bounds) {
  std::vector<BoundRecord> feasible;
  for (const BoundRecord& r : bounds.sweep)
    if (r.feasible && std::abs(r.b - c.design_bound) > 1e-9) feasible.push_back(r);
  std::vector<BoundRecord> out;
  const auto n = static_cast<int>(feasible.size());
  const int k = std::min(c.lower_other_bounds, n);
  for (int i = 0; i < k; ++i) {
    const int index =
        k == 1 ? n - 1 : static_cast<int>(std::lround(static_cast<double>(i) * (n - 1) / (k - 1)));
    out.push_back(feasible[static_cast<std::size_t>(index)]);
  }
  return out;
}

// The envelope that covers the campaign's dispersed trajectory value at T (the largest bound about
// the trajectories at the ends of its range plus the trajectory term), or NaN.
double covered_envelope_at_end(const StepContext& x) {
  const HorizonsResult& hz = finished(x.done->horizons, kHorizonsStep);
  if (!hz.cover || !hz.cover->ok || !hz.cover->dispersed) return std::nan("");
  const BoundRecord& last = hz.cover->records.back();
  if (!last.feasible) return std::nan("");
  const CsvTable tt = read_csv(x.study_dir + "/4-horizons/trajectory_term.csv");
  const Eigen::VectorXd term = tt.col("max_abs_dev_altitude_m", "trajectory_term.csv");
  return last.bound_m.value_or(std::nan("")) + term(term.size() - 1);
}

// Whether the envelope's set covers every parameter a search varied: the envelope's dispersed
// key, and the derivative factors of its set when that is the covered one.
bool envelope_covers_parameters(const StudyConfig& c, const StepContext& x,
                                const std::vector<ParameterWorst>& params) {
  const bool covered_set = x.done->horizons && x.done->horizons->set == "covered";
  const std::vector<std::string> none;
  const std::vector<std::string>& factors =
      x.done->bounds ? x.done->bounds->covered_parameters : none;
  for (const ParameterWorst& q : params) {
    const bool factor = std::find(factors.begin(), factors.end(), q.key) != factors.end();
    if (q.key != c.trajectory_cover && !(covered_set && factor)) return false;
  }
  return true;
}

// The largest |dh(t_end)| of the campaign, or NaN.
double campaign_worst(const StepContext& x) {
  const MonteCarloResult& mc = finished(x.done->montecarlo, kMonteCarloStep);
  if (!mc.ok || !mc.summary) return std::nan("");
  return std::max(std::abs(mc.summary->end_min), std::abs(mc.summary->end_max));
}

// The search settings of the study: its scenario and model, the campaign's 1-cos family.
worstcase::TakeoffSearchSettings base_search(const StudyConfig& c, const StepContext& x) {
  worstcase::TakeoffSearchSettings s;
  s.scenario_file = c.scenario_file;
  s.model_overrides = c.model_overrides;
  s.threads = x.threads;
  s.nodes = c.lower_nodes;
  s.ascent_iterations = c.lower_iterations;
  s.gust_grid = c.lower_gust_grid;
  cli::apply_campaign(c.campaign_file, c.scenario_file, false, s);
  return s;
}

// A search at the design b that also varies the campaign's parameters (all of them, or only the
// covered dispersion), started from the design's worst; written to dir.
VariedSearch varied_search(const StudyConfig& c,
                           const worstcase::TakeoffSearchSettings& design_settings,
                           const worstcase::TakeoffSearchResult& design, bool all,
                           const std::string& dir) {
  worstcase::TakeoffSearchSettings s = design_settings;
  cli::apply_campaign(c.campaign_file, c.scenario_file, true, s);
  if (!all)
    std::erase_if(s.parameters,
                  [&](const worstcase::ParameterRange& r) { return r.key != c.trajectory_cover; });
  s.warm_winds = {worstcase::wind_signal(design.best_series.realisation)};
  s.warm_deltas = {design.best_series.realisation.delta};
  s.rounds = 1;
  const worstcase::TakeoffSearchResult r = worstcase::search_takeoff(s);
  worstcase::write_realisation(s, r, r.best, dir);
  VariedSearch j;
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    j.parameters.push_back({s.parameters[i].key, s.parameters[i].lo, s.parameters[i].hi,
                            r.best.realisation.parameters[i]});
  j.deviation_m = r.best.evaluation.deviation_m;
  j.lower_m = std::abs(r.best.evaluation.deviation_m);
  j.status = r.best.evaluation.status;
  j.delta = r.best.realisation.delta.describe();
  j.kind = r.best.realisation.gust ? "one_minus_cosine" : "wind_series";
  j.simulations = r.simulations;
  j.seconds = r.seconds;
  return j;
}

void log_sandwich(std::ostream& log, const std::vector<SandwichRow>& rows) {
  const auto text = [](const std::optional<double>& v, double scale = 1.0) {
    std::ostringstream t;
    t.precision(6);
    if (!v) {
      t << "-";
    } else {
      t << scale * *v;
    }
    return t.str();
  };
  log << "    the sandwich, |dh(T)| [m]: linear lower, nonlinear lower (a trajectory) and IQC "
         "upper, gap\n";
  for (const SandwichRow& r : rows)
    log << "      b = " << text(r.b) << ": " << text(r.linear_lower_m) << ", "
        << text(r.nonlinear_lower_m) << ", " << text(r.upper_m) << ", gap " << text(r.gap, 100.0)
        << " %\n";
}

void write_lower_bounds_csv(const std::string& path, const std::vector<SandwichRow>& rows) {
  const double nan = std::nan("");
  Eigen::MatrixXd table(static_cast<Eigen::Index>(rows.size()), 6);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SandwichRow& r = rows[i];
    table.row(static_cast<Eigen::Index>(i)) << r.b, r.upper_m.value_or(nan), r.linear_lower_m,
        r.nonlinear_lower_m.value_or(nan), r.mc_worst_m, r.gap.value_or(nan);
  }
  write_csv_file(path,
                 {"b", "iqc_upper_m", "linear_lower_m", "nonlinear_lower_m", "mc_worst_m", "gap"},
                 table);
}
}  // namespace

LowerBoundsResult step_lower_bounds(const StudyConfig& c, const StepContext& x) {
  const auto t0 = std::chrono::steady_clock::now();
  std::ostream& log = *x.log;
  LowerBoundsResult j;
  j.enabled = c.lower_bounds;
  if (!c.lower_bounds) return j;
  const iqc::AnalysisProblem p = load_problems(x).disk;  // the search's Delta is the disk's
  const worstcase::TakeoffSearchSettings base = base_search(c, x);
  const double mc_worst = campaign_worst(x);
  std::vector<SandwichRow>& rows = j.rows;

  // At the design b: wind and Delta about the nominal trajectory (against the bound).
  log << "    design b = " << c.design_bound << ": wind and Delta\n";
  const worstcase::Sandwich design = worstcase::sandwich_at(p, c.design_bound, base);
  worstcase::TakeoffSearchSettings design_settings = base;
  worstcase::complete_search_settings(p, c.design_bound, design_settings);
  worstcase::write_realisation(design_settings, *design.nonlinear, design.nonlinear->best,
                               x.dir + "/worst-design");
  rows.push_back(SandwichRow::of(worstcase::to_json(design), "nominal", mc_worst));
  for (const auto& l : design.nonlinear->log) log << "      " << l << "\n";

  // With the covered dispersion and with every campaign parameter, against the envelope that
  // covers them at T (where it does).
  for (const bool all : {false, true}) {
    if (!all && c.trajectory_cover.empty()) continue;
    const std::string name = all ? "all_parameters" : "covered_dispersion";
    log << "    design b: wind, Delta and "
        << (all ? "every campaign parameter" : c.trajectory_cover) << "\n";
    VariedSearch v =
        varied_search(c, design_settings, *design.nonlinear, all, x.dir + "/worst-" + name);
    // The covering envelope at T (the bounds about the grid of the covered dispersion plus the
    // trajectory term) covers the search that varies that dispersion, and, when its bounds are the
    // covered set's, also every derivative factor that set covers.
    const double covered = covered_envelope_at_end(x);
    if (std::isfinite(covered)) v.covered_envelope_at_end_m = covered;
    v.covered = !all || envelope_covers_parameters(c, x, v.parameters);
    // The runs and the seconds as JSON prints them.
    log << "      |dh(T)| = " << v.lower_m << " m (" << json(v.simulations) << " runs, "
        << json(v.seconds) << " s)\n";
    j.varied[name] = v;
  }

  // Further b of the sweep: wind and Delta, a shorter search, the sweep's bound.
  worstcase::TakeoffSearchSettings quick = base;
  quick.rounds = 1;
  quick.ascent_iterations = std::min(2, c.lower_iterations);
  quick.one_minus_cosine = false;
  for (const BoundRecord& rec : other_bound_records(c, finished(x.done->bounds, kBoundsStep))) {
    const double b = rec.b;
    log << "    b = " << b << ": wind and Delta\n";
    rows.push_back(SandwichRow::of(
        worstcase::to_json(worstcase::sandwich_at(p, b, quick, rec.bound_m.value_or(std::nan("")))),
        "nominal", mc_worst));
  }
  std::sort(rows.begin(), rows.end(),
            [](const SandwichRow& a, const SandwichRow& b) { return a.b < b.b; });
  log_sandwich(log, rows);
  write_lower_bounds_csv(x.dir + "/lower_bounds.csv", rows);
  j.design_replay = worstcase::replay_command(design_settings, design.nonlinear->best.realisation,
                                              x.dir + "/worst-design");
  j.seconds = seconds_since(t0);
  return j;
}

}  // namespace hale::study
