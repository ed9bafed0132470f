#include "iqc/analysis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "common/interpolation.hpp"
#include "common/interrupt.hpp"
#include "common/threads.hpp"
#include "common/timing.hpp"
#include "iqc/vector_ode.hpp"

namespace hale::iqc {
namespace {

ExtendedSizes sizes_of(const AnalysisProblem& p) {
  return {p.nw, p.nd(), p.uncertainty.nz(), p.ne()};
}

ChannelSelection disturbance_channels(const AnalysisProblem& p) {
  return {p.nw, p.nd(), p.nv, p.ne()};
}

// Initial search point: every log-scale at the reference, every linear variable at 0.
std::vector<double> centre(const std::vector<ParameterSpec>& box) {
  std::vector<double> x;
  for (const auto& s : box) x.push_back(std::clamp(0.0, s.lower, s.upper));
  return x;
}

// The nominal gain (no uncertainty, w = 0): exact Gramian value for the Euclidean metric, the
// lower end of a tight bisection for the L2 metric (a value known infeasible, so a lower bound).
// A Gramian integration that fails (an overflow on the horizon) gives no gain: 0, with the reason
// in `failure`, rather than the gain of the part of the horizon it reached.
double nominal_lower_bound(const AnalysisProblem& p, long& solves, std::string* failure = nullptr) {
  const ChannelSelection ch = disturbance_channels(p);
  if (p.metric == Metric::kL2ToEuclidean) {
    const NominalGain g = nominal_gain_euclidean(p.plant, ch, p.horizon, p.settings.gramian);
    if (g.gramian.ok && std::isfinite(g.gamma)) return g.gamma;
    if (failure != nullptr)
      *failure = g.gramian.reason.empty() ? "a non-finite gain" : g.gramian.reason;
    return 0.0;
  }
  const LtvSystem G = nominal_part(p).plant;
  const ExtendedSizes sz{0, ch.input_count, 0, ch.output_count};
  BisectionOptions bo = p.settings.bisection;
  bo.rel_tol = p.settings.final_rel_tol;
  const Eigen::MatrixXd M(0, 0);
  const auto r = bisect_gamma(
      [&](double g) { return solve_rde(G, sz, M, g, p.metric, p.horizon, p.settings.rde); }, 0.0,
      1.0, bo);
  solves += r.solves;
  return r.feasible ? r.gamma_lower : 0.0;
}

// The problem's Riccati options with the reachable state sizes of H filled in (once per
// analysis: they set the absolute tolerances of every solve, riccati.hpp).
RdeOptions scaled_rde(const AnalysisProblem& p, const LtvSystem& H) {
  RdeOptions rde = p.settings.rde;
  if (rde.state_scale.size() != H.nx())
    rde.state_scale = reachable_state_scales(H, p.horizon, p.settings.gramian);
  return rde;
}

// The plant closed with the static w = L (C_v x + D_vd d), L = (I - Delta D_vw)^-1 Delta, from d
// to e; false if the loop is not well posed at some grid time.
bool close_static(const AnalysisProblem& p, const Eigen::MatrixXd& Delta, LtvSystem& closed) {
  const int nw = p.nw, nv = p.nv, nd = p.nd(), ne = p.ne();
  std::vector<StateSpaceSample> out;
  for (const auto& s : p.plant.samples()) {
    const Eigen::MatrixXd I_minus =
        Eigen::MatrixXd::Identity(nw, nw) - Delta * s.D.topLeftCorner(nv, nw);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(I_minus);
    if (!lu.isInvertible() || lu.rcond() < 1e-12) return false;
    const Eigen::MatrixXd L = lu.solve(Delta);
    const Eigen::MatrixXd Cv = s.C.topRows(nv), Dvd = s.D.topRightCorner(nv, nd);
    const Eigen::MatrixXd Bw = s.B.leftCols(nw), Dew = s.D.bottomLeftCorner(ne, nw);
    out.push_back({s.A + Bw * L * Cv, s.B.rightCols(nd) + Bw * L * Dvd,
                   s.C.bottomRows(ne) + Dew * L * Cv,
                   s.D.bottomRightCorner(ne, nd) + Dew * L * Dvd});
  }
  closed = LtvSystem(p.plant.time_s(), out);
  return true;
}

// One optimisation of the multiplier: L-SHADE, the polish and the final verification.
AnalysisResult analyse_once(const AnalysisProblem& p);

}  // namespace

AnalysisProblem nominal_part(const AnalysisProblem& p) {
  const ChannelSelection ch = disturbance_channels(p);
  std::vector<StateSpaceSample> s;
  for (const auto& k : p.plant.samples())
    s.push_back({k.A, k.B.rightCols(ch.input_count), k.C.bottomRows(ch.output_count),
                 k.D.bottomRightCorner(ch.output_count, ch.input_count)});
  AnalysisProblem q;
  q.plant = LtvSystem(p.plant.time_s(), s);
  // The names of the channels kept (the last inputs and outputs), where the plant has them.
  auto tail = [](const std::vector<std::string>& names, auto n) {
    return names.size() >= static_cast<std::size_t>(n)
               ? std::vector<std::string>(names.end() - n, names.end())
               : std::vector<std::string>();
  };
  q.plant.input_names = tail(p.plant.input_names, ch.input_count);
  q.plant.output_names = tail(p.plant.output_names, ch.output_count);
  q.plant.state_names = p.plant.state_names;
  q.horizon = p.horizon;
  q.metric = p.metric;
  q.disturbance_norm = p.disturbance_norm;
  q.settings = p.settings;
  q.settings.seeds.clear();
  q.settings.rde.state_scale.resize(0);
  return q;
}

AnalysisProblem without_blocks(const AnalysisProblem& p, const std::vector<std::size_t>& blocks) {
  const auto& all = p.uncertainty.blocks();
  std::vector<Eigen::Index> inputs, outputs;  // kept
  IqcMultiplier kept;
  int v0 = 0, w0 = 0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const IqcBlock& b = *all[k];
    if (std::find(blocks.begin(), blocks.end(), k) == blocks.end()) {
      kept.add(b.clone());
      for (int i = 0; i < b.nw(); ++i) inputs.push_back(w0 + i);
      for (int i = 0; i < b.nv(); ++i) outputs.push_back(v0 + i);
    }
    v0 += b.nv();
    w0 += b.nw();
  }
  for (int i = p.nw; i < p.plant.nu(); ++i) inputs.push_back(i);
  for (int i = p.nv; i < p.plant.ny(); ++i) outputs.push_back(i);
  std::vector<StateSpaceSample> s;
  for (const auto& k : p.plant.samples())
    s.push_back({k.A, k.B(Eigen::all, inputs), k.C(outputs, Eigen::all), k.D(outputs, inputs)});
  AnalysisProblem q = p;
  q.plant = LtvSystem(p.plant.time_s(), s);
  const auto pick = [](const std::vector<std::string>& names,
                       const std::vector<Eigen::Index>& index) {
    std::vector<std::string> out;
    if (names.empty()) return out;
    for (Eigen::Index i : index) out.push_back(names[static_cast<std::size_t>(i)]);
    return out;
  };
  q.plant.input_names = pick(p.plant.input_names, inputs);
  q.plant.output_names = pick(p.plant.output_names, outputs);
  q.plant.state_names = p.plant.state_names;
  q.nw = kept.nw();
  q.nv = kept.nv();
  q.uncertainty = std::move(kept);
  q.settings.seeds.clear();  // multipliers of the other set
  q.settings.rde.state_scale.resize(0);
  return q;
}

std::vector<std::size_t> fixed_bound_blocks(const AnalysisProblem& p) {
  std::vector<std::size_t> out;
  const auto& all = p.uncertainty.blocks();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k]->bound_is_fixed()) out.push_back(k);
  return out;
}

SampledLowerBound sampled_lower_bound(const AnalysisProblem& p, int samples) {
  SampledLowerBound out;
  const auto& blocks = p.uncertainty.blocks();
  if (blocks.empty() || p.metric != Metric::kL2ToEuclidean || samples < 1) return out;
  // The gains of each block per sample: a common fraction of every range, then the corners.
  std::vector<std::vector<double>> sets;
  for (int i = 0; i < samples; ++i) {
    const double f = samples == 1 ? 1.0 : static_cast<double>(i) / (samples - 1);
    std::vector<double> d;
    for (const auto& b : blocks) {
      const auto [lo, hi] = b->static_gains();
      d.push_back(lo + f * (hi - lo));
    }
    sets.push_back(d);
  }
  if (blocks.size() >= 2 && blocks.size() <= 4)
    for (unsigned mask = 0; mask < (1u << blocks.size()); ++mask) {
      std::vector<double> d;
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        const auto [lo, hi] = blocks[k]->static_gains();
        d.push_back(((mask >> k) & 1u) != 0u ? hi : lo);
      }
      sets.push_back(d);
    }
  std::vector<double> gains(sets.size(), -1.0);
  const long n = static_cast<long>(sets.size());
  const int threads = bounded_threads(p.settings.optimizer.threads, omp_get_max_threads(), n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    const auto& d = sets[static_cast<std::size_t>(i)];
    Eigen::MatrixXd Delta = Eigen::MatrixXd::Zero(p.nw, p.nv);
    int row = 0, col = 0;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const int bw = blocks[k]->nw(), bv = blocks[k]->nv();
      for (int j = 0; j < std::min(bw, bv); ++j) Delta(row + j, col + j) = d[k];
      row += bw;
      col += bv;
    }
    LtvSystem closed;
    if (!close_static(p, Delta, closed)) continue;
    const NominalGain g =
        nominal_gain_euclidean(closed, {0, p.nd(), 0, p.ne()}, p.horizon, p.settings.gramian);
    if (g.gramian.ok && std::isfinite(g.gamma)) gains[static_cast<std::size_t>(i)] = g.gamma;
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (gains[i] < 0.0) continue;
    ++out.samples;
    if (gains[i] > out.gamma) {
      out.gamma = gains[i];
      out.deltas = sets[i];
    }
  }
  return out;
}

AnalysisResult analyse(const AnalysisProblem& p) {
  if (p.uncertainty.is_zero()) {
    AnalysisResult r = analyse_once(nominal_part(p));
    r.multiplier = nlohmann::json::array();
    for (const auto& b : p.uncertainty.blocks())
      r.multiplier.push_back(
          {{"class", b->class_name()}, {"bound", 0.0}, {"analysed_as", "nominal (Delta = 0)"}});
    return r;
  }
  AnalysisResult out = analyse_once(p);
  const AnalysisSettings& s = p.settings;
  if (p.uncertainty.empty() || p.metric != Metric::kL2ToEuclidean || s.lower_bound_samples < 1 ||
      out.reason == "interrupted")
    return out;
  const auto start = std::chrono::steady_clock::now();
  const SampledLowerBound lower = sampled_lower_bound(p, s.lower_bound_samples);
  auto far_above = [&](const AnalysisResult& r) {
    return r.feasible && lower.gamma > 0.0 && r.gamma > lower.gamma * (1.0 + s.restart_gap);
  };
  double seconds = out.seconds;
  for (int k = 0; k < s.restarts && far_above(out); ++k) {
    AnalysisProblem again = p;
    again.settings.seeds.clear();
    again.settings.optimizer.seed = s.optimizer.seed + static_cast<std::uint64_t>(k) + 1;
    AnalysisResult r = analyse_once(again);
    seconds += r.seconds;
    const long solves = out.riccati_solves + r.riccati_solves;
    if (r.feasible && r.gamma < out.gamma) out = std::move(r);
    out.riccati_solves = solves;
    out.restarts = k + 1;
  }
  out.sampled_lower = lower.gamma;
  if (far_above(out)) {
    std::ostringstream w;
    w.precision(4);
    w << "the bound is " << 100.0 * (out.gamma / lower.gamma - 1.0)
      << " % above the best sampled static member of the set (" << lower.gamma << ") after "
      << out.restarts
      << " restart(s): the optimiser may have stopped in a poor valley, or the IQC "
         "relaxation (or a dynamic member) lies this far above the static members";
    out.warning += (out.warning.empty() ? "" : "; ") + w.str();
  }
  out.seconds = seconds + seconds_since(start);
  return out;
}

LtvSystem extended_system(const AnalysisProblem& p) {
  return extend_system(p.plant, p.nw, p.nv, p.uncertainty.filter());
}

BisectionResult gain_for_multiplier(const AnalysisProblem& p, const LtvSystem& H,
                                    const std::vector<double>& theta, double lower, double guess,
                                    const BisectionOptions& options, double upper_known) {
  return gain_for_multiplier(p, H, theta, lower, guess, options, p.settings.rde, upper_known);
}

BisectionResult gain_for_multiplier(const AnalysisProblem& p, const LtvSystem& H,
                                    const std::vector<double>& theta, double lower, double guess,
                                    const BisectionOptions& options, const RdeOptions& rde,
                                    double upper_known) {
  const Eigen::MatrixXd M = p.uncertainty.matrix(theta);
  const ExtendedSizes sz = sizes_of(p);
  SearchStart start;
  start.lower = lower;
  start.guess = guess;
  start.upper = upper_known;
  start.t0_s = p.horizon.t0_s;
  // The state sizes once for the whole search, as solve_rde would compute them for every solve.
  RdeOptions scaled = rde;
  if (scaled.state_scale.size() != H.nx())
    scaled.state_scale = reachable_state_scales(H, p.horizon, rde.ode);
  return search_gamma([&](double g) { return solve_rde(H, sz, M, g, p.metric, p.horizon, scaled); },
                      start, options);
}

namespace {

// A search stopped by Ctrl-C (common/interrupt.hpp) is no bound: infeasible, with the reason.
AnalysisResult interrupted(AnalysisResult out, std::chrono::steady_clock::time_point start,
                           long solves) {
  out.feasible = false;
  out.gamma = out.bound = 0.0;
  out.reason = "interrupted";
  out.riccati_solves = solves;
  out.seconds = seconds_since(start);
  return out;
}

// What every gamma search of one analysis shares: the extended system and its channel sizes, the
// lower end and first guess of the search, and the Riccati options of the final verification, the
// polish and L-SHADE's members. Members are explored with looser tolerances; the final bound is
// re-verified at the problem's tolerance, so they only steer the search. The polish compares
// values to 1e-4 with solves at member_rel_tol; L-SHADE's members, compared to 1e-3, use the
// looser lshade_rel_tol (gamma* moves by about the tolerance, relative).
struct SearchContext {
  SearchContext(const AnalysisProblem& problem, double lower_bound, double first_guess)
      : p(problem),
        H(extended_system(problem)),
        sz(sizes_of(problem)),
        lower(lower_bound),
        guess(first_guess),
        final_rde(scaled_rde(problem, H)) {
    member_rde = final_rde;
    member_rde.ode.rel_tol = std::max(p.settings.member_rel_tol, final_rde.ode.rel_tol);
    member_rde.escape_ratio = std::min(p.settings.member_escape_ratio, final_rde.escape_ratio);
    lshade_rde = member_rde;
    lshade_rde.ode.rel_tol = std::max(p.settings.lshade_rel_tol, member_rde.ode.rel_tol);
  }
  const AnalysisProblem& p;
  const LtvSystem H;
  const ExtendedSizes sz;
  const double lower;  // gamma* is at least this (the nominal gain when Delta = 0 is a member)
  const double guess;
  const RdeOptions final_rde;
  RdeOptions member_rde;
  RdeOptions lshade_rde;
  std::atomic<long> member_solves{0};  // of L-SHADE and the polish
  // Set when the first member (evaluated alone, before any other) found no feasible gamma because
  // its solve reached riccati.max_steps: every other member would spend the same steps for the
  // same outcome, so they are skipped and the final search reports the reason. Set before the
  // parallel evaluations, so the result does not depend on the thread count.
  std::atomic<bool> step_limited{false};

  // A search from the lower end and the guess, with escape times measured from t0.
  [[nodiscard]] SearchStart start() const {
    SearchStart s;
    s.lower = lower;
    s.guess = guess;
    s.t0_s = p.horizon.t0_s;
    return s;
  }
  // The smallest feasible gamma of the multiplier M, solved with `rde`.
  [[nodiscard]] BisectionResult search(const Eigen::MatrixXd& M, const SearchStart& from,
                                       const BisectionOptions& options,
                                       const RdeOptions& rde) const {
    return search_gamma([&](double g) { return solve(M, g, rde); }, from, options);
  }
  [[nodiscard]] RdeResult solve(const Eigen::MatrixXd& M, double g, const RdeOptions& rde) const {
    return solve_rde(H, sz, M, g, p.metric, p.horizon, rde);
  }
  // How far a multiplier without a feasible gamma is from one, for L-SHADE's feasibility rule:
  // the share of the horizon the backward Riccati solution did not reach (it fails at time_s).
  // A solve stopped by its step limit says nothing about that.
  [[nodiscard]] double violation(const RdeResult& failed) const {
    if (failed.status == RdeStatus::kStepLimit) return std::numeric_limits<double>::infinity();
    const double span = p.horizon.tf_s - p.horizon.t0_s;
    return std::clamp((failed.time_s - p.horizon.t0_s) / span, 0.0, 1.0);
  }
};

// A member's value from a search: the gamma found, the margin slope for its children.
LazyValue member_value(const BisectionResult& r, const LazyValue& parent) {
  LazyValue v;
  if (r.feasible) {
    v.value = r.gamma;
    v.beats = true;
    v.aux = std::isfinite(r.margin_slope) ? r.margin_slope : parent.aux;
  }
  return v;
}

// L-SHADE's lazy objective: feasibility at the parent's gamma first, a search only for winners.
// A trial must beat its parent by more than the search resolution (a value within it is a tie,
// and resolving it would only reproduce the parent's value).
LazyObjective member_objective(SearchContext& x) {
  return [&x](const std::vector<double>& theta, const LazyValue& parent) {
    const BisectionOptions& search = x.p.settings.bisection;
    LazyValue v;
    if (x.step_limited.load()) return v;
    const Eigen::MatrixXd M = x.p.uncertainty.matrix(theta);
    SearchStart from = x.start();
    if (parent.beats) {
      // Beat the parent's value by the resolution; a parent without a feasible gamma (value
      // infinite) is beaten by a multiplier feasible at the top of the search range.
      const double g = std::isfinite(parent.value)
                           ? parent.value * (1.0 - search.rel_tol)
                           : search.max_gamma_ratio * std::max(x.guess, x.lower);
      if (!(g > x.lower)) return v;  // cannot beat the parent: the nominal gain is a lower bound
      const RdeResult probe = x.solve(M, g, x.lshade_rde);
      x.member_solves += 1;
      if (!probe.feasible()) {
        if (!std::isfinite(parent.value)) v.violation = x.violation(probe);
        return v;
      }
      from.upper = g;
      from.upper_margin = probe.margin;
      from.slope_hint = parent.aux;
    }
    const BisectionResult r = x.search(M, from, search, x.lshade_rde);
    x.member_solves += r.solves;
    if (!r.feasible && !parent.beats && r.last_infeasible.status == RdeStatus::kStepLimit)
      x.step_limited.store(true);
    LazyValue value = member_value(r, parent);
    if (!r.feasible) value.violation = x.violation(r.last_infeasible);
    return value;
  };
}

// The first members: the seeds (neighbouring analyses' optima, clamped to the box), then the
// centre of the box.
std::vector<std::vector<double>> initial_members(const AnalysisProblem& p,
                                                 const std::vector<ParameterSpec>& box) {
  std::vector<std::vector<double>> initial;
  for (auto seed : p.settings.seeds) {
    if (seed.size() != box.size()) continue;
    for (std::size_t j = 0; j < box.size(); ++j)
      seed[j] = std::clamp(seed[j], box[j].lower, box[j].upper);
    initial.push_back(seed);
  }
  const std::vector<double> middle = centre(box);
  if (std::find(initial.begin(), initial.end(), middle) == initial.end()) initial.push_back(middle);
  return initial;
}

// The global search: L-SHADE from the initial members, or, with seeded_polish_only and a seed,
// the seed alone (L-SHADE only if the seed has no feasible gamma).
LshadeResult global_search(SearchContext& x, const std::vector<ParameterSpec>& box,
                           const std::vector<std::vector<double>>& initial, bool seeded) {
  const AnalysisSettings& s = x.p.settings;
  const LazyObjective objective = member_objective(x);
  LshadeResult opt;
  if (s.seeded_polish_only && s.polish && seeded) {
    const LazyValue v = objective(initial.front(), LazyValue{});
    opt.best_x = initial.front();
    opt.best_value = v.beats ? v.value : std::numeric_limits<double>::infinity();
    opt.best_aux = v.aux;
    opt.evaluations = 1;
  }
  if (std::isfinite(opt.best_value)) return opt;
  LshadeOptions lo = s.optimizer;
  if (!s.seeds.empty()) lo.stall_generations = lo.seeded_stall_generations;
  return lshade_minimize(objective, box, lo, initial);
}

// Compass search from the global search's best point, in the search coordinates (log scales:
// large relative changes) and in the coordinates in which M is linear (where gamma* is
// quasi-convex), at a finer search resolution. `from_seed`: the start is a seed L-SHADE did not
// improve (a neighbouring optimum), so the steps start smaller.
LshadeResult polish(SearchContext& x, const std::vector<ParameterSpec>& box,
                    const LshadeResult& opt, bool from_seed) {
  const AnalysisSettings& s = x.p.settings;
  BisectionOptions fine_members = s.bisection;
  fine_members.rel_tol = s.polish_rel_tol;
  PolishOptions po;
  po.threads = s.optimizer.threads;
  po.rel_tol = s.polish_rel_tol;
  if (from_seed) po.initial_step *= 0.25;
  PolishObjective pobj;
  pobj.probe = [&](const std::vector<double>& theta, double level) {
    const RdeResult r = x.solve(x.p.uncertainty.matrix(theta), level, x.member_rde);
    x.member_solves += 1;
    PolishProbe pr;
    pr.feasible = r.feasible();
    pr.margin = r.margin;
    pr.score = std::isfinite(r.margin) ? r.margin : 0.0;
    return pr;
  };
  pobj.resolve = [&](const std::vector<double>& theta, double level, const PolishProbe& pr,
                     const LazyValue& parent) {
    SearchStart from = x.start();
    from.upper = level;
    from.upper_margin = pr.margin;
    from.slope_hint = parent.aux;
    const BisectionResult r =
        x.search(x.p.uncertainty.matrix(theta), from, fine_members, x.member_rde);
    x.member_solves += r.solves;
    return member_value(r, parent);
  };
  PolishCoordinates search_coords;
  search_coords.to_linear = [&](const std::vector<double>& th, std::vector<double>& y,
                                std::vector<double>& scale) {
    y = th;
    scale.resize(box.size());
    for (std::size_t j = 0; j < box.size(); ++j) scale[j] = 0.5 * (box[j].upper - box[j].lower);
  };
  search_coords.to_theta = [](const std::vector<double>& y, std::vector<double>& th) {
    th = y;
    return true;
  };
  PolishCoordinates linear_coords;
  linear_coords.to_linear = [&](const std::vector<double>& th, std::vector<double>& y,
                                std::vector<double>& scale) {
    x.p.uncertainty.linear_coordinates(th, y, scale);
  };
  linear_coords.to_theta = [&](const std::vector<double>& y, std::vector<double>& th) {
    return x.p.uncertainty.theta_from_linear(y, th);
  };
  return compass_polish(pobj, box, opt, po, {search_coords, linear_coords});
}

// The final refinement of one multiplier to the final tolerance, into `out` (gamma, bound,
// multiplier, the reason when infeasible); `solves` so far are added to its count.
void verify_best(const SearchContext& x, const std::vector<double>& theta, const SearchStart& from,
                 long solves, AnalysisResult& out) {
  const AnalysisProblem& p = x.p;
  BisectionOptions fine = p.settings.bisection;
  fine.rel_tol = p.settings.final_rel_tol;
  const BisectionResult final_r = x.search(p.uncertainty.matrix(theta), from, fine, x.final_rde);
  out.bisection_iterations = final_r.solves;
  out.riccati_solves = solves + final_r.solves;
  out.stats = final_r.stats;
  out.theta = theta;
  out.multiplier = p.uncertainty.describe(theta);
  out.feasible = final_r.feasible;
  out.gamma_lower = final_r.gamma_lower;
  if (final_r.feasible) {
    out.gamma = final_r.gamma;
    out.bound = out.gamma * p.disturbance_norm;
    if (final_r.last_infeasible.status == RdeStatus::kStepLimit) {
      // Still a guaranteed bound, but not resolved to final_rel_tol: say so.
      std::ostringstream w;
      w.precision(6);
      w << "the final search stopped at a solve that reached riccati.max_steps: the bound is "
           "verified, but gamma* is only known to lie above "
        << final_r.gamma_lower;
      out.warning += (out.warning.empty() ? "" : "; ") + w.str();
    }
  } else {
    out.reason = final_r.last_infeasible.reason.empty()
                     ? std::string("no feasible gamma below the search limit")
                     : final_r.last_infeasible.reason;
    // A solve stopped by its step limit decided nothing: no gamma to name for it.
    if (final_r.last_infeasible.status != RdeStatus::kStepLimit) {
      std::ostringstream s;
      s.precision(6);
      s << " (at gamma = " << final_r.gamma_lower << ")";
      out.reason += s.str();
    }
  }
}

// The nominal gain into out.nominal_gamma (a warning if the Gramian fails); the search's lower
// end (the nominal gain when Delta = 0 is a member of the set).
double nominal_start(const AnalysisProblem& p, long& solves, AnalysisResult& out) {
  std::string gramian_failure;
  out.nominal_gamma = nominal_lower_bound(p, solves, &gramian_failure);
  if (!gramian_failure.empty())
    out.warning = "the nominal gain could not be computed (Gramian: " + gramian_failure +
                  "): nominal_gamma is 0 and the search has no lower bound";
  return p.uncertainty.contains_zero() ? out.nominal_gamma : 0.0;
}

AnalysisResult analyse_once(const AnalysisProblem& p) {
  const auto start = std::chrono::steady_clock::now();
  AnalysisResult out;
  if (interrupt_requested()) return interrupted(std::move(out), start, 0);
  long solves = 0;
  const double lower = nominal_start(p, solves, out);
  SearchContext x(p, lower, std::max(out.nominal_gamma, 1e-12) * 2.0);
  const auto box = p.uncertainty.parameters();
  std::vector<double> best_theta = centre(box);
  SearchStart final_start = x.start();
  if (!box.empty()) {
    const std::vector<std::vector<double>> initial = initial_members(p, box);
    const bool seeded = std::any_of(p.settings.seeds.begin(), p.settings.seeds.end(),
                                    [&](const auto& s) { return s.size() == box.size(); });
    LshadeResult opt = global_search(x, box, initial, seeded);
    out.optimizer_solves = x.member_solves.load();
    if (p.settings.polish) {
      const LshadeResult pol = polish(x, box, opt, seeded && opt.best_x == initial.front());
      opt.best_x = pol.best_x;
      opt.best_value = pol.best_value;
      opt.best_aux = pol.best_aux;
      out.polish_iterations = pol.generations;
      out.polish_solves = x.member_solves.load() - out.optimizer_solves;
    }
    best_theta = opt.best_x;
    out.optimizer_generations = opt.generations;
    out.optimizer_evaluations = opt.evaluations;
    if (interrupt_requested())
      return interrupted(std::move(out), start, solves + x.member_solves.load());
    if (std::isfinite(opt.best_value)) {
      // Start at the member's value (verified at the looser tolerance), stepping up by 1 % if the
      // tighter tolerance moves gamma* above it, with the member's margin slope as the model.
      final_start.guess = opt.best_value;
      final_start.growth = 1.01;
      final_start.slope_hint = opt.best_aux;
    }
  }
  verify_best(x, best_theta, final_start, solves + x.member_solves.load(), out);
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace

namespace {

std::vector<std::size_t> sorted_order(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  return order;
}

// Analyses of `problems` in the given order, each seeded with the optimum of the last feasible
// one before it.
std::vector<AnalysisResult> warm_chain(const std::vector<AnalysisProblem>& problems,
                                       const std::vector<std::size_t>& order) {
  std::vector<AnalysisResult> out(problems.size());
  const std::vector<double>* seed = nullptr;
  for (std::size_t k : order) {
    AnalysisProblem p = problems[k];
    if (seed != nullptr) p.settings.seeds.insert(p.settings.seeds.begin(), *seed);
    out[k] = analyse(p);
    if (out[k].feasible) seed = &out[k].theta;
  }
  return out;
}

}  // namespace

BisectionResult verify_multiplier(const AnalysisProblem& p, const std::vector<double>& theta,
                                  double guess) {
  long solves = 0;
  const SearchContext x(p, p.uncertainty.contains_zero() ? nominal_lower_bound(p, solves) : 0.0,
                        guess);
  SearchStart from = x.start();
  from.growth = 1.01;
  BisectionOptions fine = p.settings.bisection;
  fine.rel_tol = p.settings.final_rel_tol;
  return x.search(p.uncertainty.matrix(theta), from, fine, x.final_rde);
}

AnalysisResult analyse_multiplier(const AnalysisProblem& p, const std::vector<double>& theta,
                                  double guess) {
  const auto start = std::chrono::steady_clock::now();
  AnalysisResult out;
  if (interrupt_requested()) return interrupted(std::move(out), start, 0);
  HALE_DEMAND(theta.size() == p.uncertainty.parameters().size(),
              "a multiplier with one value per search coordinate");
  long solves = 0;
  const double lower = nominal_start(p, solves, out);
  const SearchContext x(p, lower, guess);
  SearchStart from = x.start();
  from.growth = 1.01;
  verify_best(x, theta, from, solves, out);
  out.seconds = seconds_since(start);
  return out;
}

std::vector<AnalysisResult> sweep_bound(const AnalysisProblem& base,
                                        const std::vector<double>& bounds) {
  std::vector<AnalysisProblem> problems(bounds.size(), base);
  for (std::size_t k = 0; k < bounds.size(); ++k) problems[k].uncertainty.set_bound(bounds[k]);
  const std::vector<std::size_t> order = sorted_order(bounds);
  std::vector<AnalysisResult> out = warm_chain(problems, order);
  // A multiplier for b covers every smaller b (the uncertainty sets are nested), so the bound
  // of b_k is at most the bound of any larger b: where an analysis missed that, the multiplier of
  // the next larger b is verified at b_k.
  for (std::size_t i = order.size(); i-- > 1;) {
    const std::size_t hi = order[i], k = order[i - 1];
    if (!out[hi].feasible || (out[k].feasible && out[k].gamma <= out[hi].gamma)) continue;
    const auto start = std::chrono::steady_clock::now();
    const BisectionResult r = verify_multiplier(problems[k], out[hi].theta, out[hi].gamma);
    AnalysisResult& a = out[k];
    a.riccati_solves += r.solves;
    a.seconds += seconds_since(start);
    if (!r.feasible || (a.feasible && r.gamma >= a.gamma)) continue;
    a.feasible = true;
    a.reason.clear();
    a.gamma = r.gamma;
    a.gamma_lower = r.gamma_lower;
    a.bound = r.gamma * problems[k].disturbance_norm;
    a.theta = out[hi].theta;
    a.multiplier = problems[k].uncertainty.describe(a.theta);
    a.bisection_iterations = r.solves;
  }
  return out;
}

std::vector<AnalysisResult> sweep_final_time(const AnalysisProblem& base,
                                             const std::vector<double>& final_times_s) {
  std::vector<AnalysisProblem> problems(final_times_s.size(), base);
  for (std::size_t k = 0; k < final_times_s.size(); ++k)
    problems[k].horizon.tf_s = final_times_s[k];
  return warm_chain(problems, sorted_order(final_times_s));
}

Signal worst_case_disturbance(const AnalysisProblem& p, const AnalysisResult& result) {
  if (p.uncertainty.is_zero()) return worst_case_disturbance(nominal_part(p), result);
  const ChannelSelection ch = disturbance_channels(p);
  const int samples = std::max(p.settings.worst_case_samples, 2);
  Signal sig;
  if (p.uncertainty.empty() && p.metric == Metric::kL2ToEuclidean) {
    const NominalGain ng = nominal_gain_euclidean(p.plant, ch, p.horizon, p.settings.gramian);
    sig = nominal_worst_case(p.plant, ch, p.horizon, ng.direction, samples,
                             p.settings.rde.ode.rel_tol);
  } else {
    // Riccati solution at the largest infeasible gamma: P escapes at t_e just after t0; the
    // state starts at t_e in the top eigenvector of P(t_e) divided by its eigenvalue (nearly
    // zero, the conjugate point) and is driven by the maximising inputs [w; d] = -R^-1 U x.
    const LtvSystem H = extended_system(p);
    const Eigen::MatrixXd M = p.uncertainty.matrix(result.theta);
    const ExtendedSizes sz = sizes_of(p);
    RdeOptions opt = scaled_rde(p, H);
    opt.keep_trajectory = true;
    const double g = result.gamma_lower > 0.0 ? result.gamma_lower : result.gamma;
    const RdeResult r = solve_rde(H, sz, M, g, p.metric, p.horizon, opt);
    const auto& tr = r.trajectory;
    sig.times_s.resize(static_cast<std::size_t>(samples));
    sig.values = Eigen::MatrixXd::Zero(samples, ch.input_count);
    for (int i = 0; i < samples; ++i)
      sig.times_s[static_cast<std::size_t>(i)] =
          p.horizon.t0_s + (p.horizon.tf_s - p.horizon.t0_s) * i / (samples - 1);
    if (tr.t_s.size() < 2) return sig;
    // Trajectory from T backward; reverse to increasing time.
    std::vector<double> ts(tr.t_s.rbegin(), tr.t_s.rend());
    std::vector<Eigen::MatrixXd> Ps(tr.P.rbegin(), tr.P.rend());
    const double t_e = ts.front();
    auto P_at = [&](double t) {
      const Segment s = locate_clamped(ts, t);  // the end values outside
      Eigen::MatrixXd out;
      lerp_into(Ps[s.index], Ps[s.index + 1], s.weight, out);
      return out;
    };
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (Ps.front() + Ps.front().transpose()));
    const Eigen::Index top = Ps.front().rows() - 1;
    const double emax = std::max(eig.eigenvalues()(top), 1e-300);
    const Eigen::VectorXd x0 = eig.eigenvectors().col(top) / emax;
    StateSpaceSample s;
    Eigen::MatrixXd Kin;
    VectorOdeFunctions f;
    f.jacobian = [&](double t, const Eigen::VectorXd&, Eigen::MatrixXd& J) {
      H.at(t, s);
      worst_case_gain(H, sz, M, g, p.metric, t, P_at(t), Kin);
      J = s.A + s.B * Kin;
    };
    f.rhs = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) {
      Eigen::MatrixXd J;
      f.jacobian(t, x, J);
      xdot = J * x;
    };
    std::vector<double> times = {t_e};
    for (double t : sig.times_s)
      if (t > t_e) times.push_back(t);
    const auto sim = integrate_vector_ode(f, x0, times, 1e-8, 1e-14 * x0.norm());
    if (!sim.ok) return sig;
    std::size_t j = 1;
    for (int i = 0; i < samples; ++i) {
      const double t = sig.times_s[static_cast<std::size_t>(i)];
      if (t <= t_e) continue;
      worst_case_gain(H, sz, M, g, p.metric, t, P_at(t), Kin);
      sig.values.row(i) = (Kin.bottomRows(ch.input_count) * sim.states[j]).transpose();
      ++j;
    }
    // Unit L2 norm by the trapezoidal rule on the samples.
    double e2 = 0.0;
    for (int i = 0; i + 1 < samples; ++i)
      e2 +=
          0.5 * (sig.values.row(i).squaredNorm() + sig.values.row(i + 1).squaredNorm()) *
          (sig.times_s[static_cast<std::size_t>(i) + 1] - sig.times_s[static_cast<std::size_t>(i)]);
    if (e2 > 0.0) sig.values /= std::sqrt(e2);
    sig.l2_norm = e2 > 0.0 ? 1.0 : 0.0;
  }
  sig.values *= p.disturbance_norm;
  sig.l2_norm *= p.disturbance_norm;
  return sig;
}

nlohmann::json to_json(const AnalysisResult& r, const AnalysisProblem& p) {
  nlohmann::json j;
  j["feasible"] = r.feasible;
  j["gamma"] = r.feasible ? nlohmann::json(r.gamma) : nlohmann::json(nullptr);
  j["bound"] = r.feasible ? nlohmann::json(r.bound) : nlohmann::json(nullptr);
  j["reason"] = r.feasible ? nlohmann::json(nullptr) : nlohmann::json(r.reason);
  j["gamma_infeasible_below"] = r.gamma_lower;
  j["disturbance_norm"] = p.disturbance_norm;
  j["metric"] = p.metric == Metric::kL2ToEuclidean ? "l2_to_euclidean" : "l2_to_l2";
  j["horizon_s"] = {p.horizon.t0_s, p.horizon.tf_s};
  j["nominal_gamma"] = r.nominal_gamma;
  j["multiplier"] = r.multiplier;
  j["bisection_iterations"] = r.bisection_iterations;
  j["optimizer_generations"] = r.optimizer_generations;
  j["optimizer_evaluations"] = r.optimizer_evaluations;
  j["polish_iterations"] = r.polish_iterations;
  j["optimizer_riccati_solves"] = r.optimizer_solves;
  j["polish_riccati_solves"] = r.polish_solves;
  j["riccati_solves"] = r.riccati_solves;
  j["sampled_lower_bound"] =
      r.sampled_lower > 0.0 ? nlohmann::json(r.sampled_lower) : nlohmann::json(nullptr);
  j["restarts"] = r.restarts;
  j["warning"] = r.warning.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.warning);
  j["seconds"] = r.seconds;
  j["seconds_per_riccati_solve"] =
      r.riccati_solves > 0 ? r.seconds / static_cast<double>(r.riccati_solves) : 0.0;
  return j;
}

std::vector<double> parse_range(const std::string& text, const std::string& what) {
  std::vector<double> parts;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ':')) {
    try {
      std::size_t used = 0;
      parts.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(what, "", text, "START:STEP:STOP with numbers");
    }
  }
  if (parts.size() != 3 ||
      !std::all_of(parts.begin(), parts.end(), [](double v) { return std::isfinite(v); }))
    throw InputError(what, "", text, "START:STEP:STOP with three finite numbers");
  if (!(parts[1] > 0.0) || parts[2] < parts[0])
    throw InputError(what, "", text, "START:STEP:STOP with STEP > 0 and STOP >= START");
  const double count = std::floor((parts[2] - parts[0]) / parts[1] + 1e-9) + 1.0;
  if (count > static_cast<double>(kMaxSweepPoints))
    throw InputError(
        what, "", text,
        "at most " + std::to_string(kMaxSweepPoints) + " points (STOP - START) / STEP + 1");
  std::vector<double> out;
  const auto n = static_cast<long>(count) - 1;
  for (long i = 0; i <= n; ++i) out.push_back(parts[0] + static_cast<double>(i) * parts[1]);
  return out;
}

}  // namespace hale::iqc
