#include "iqc/problem_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>

#include "common/error.hpp"
#include "common/mat_io.hpp"

namespace hale::iqc {
namespace {

std::string dims_text(const MatArray& a) {
  std::string s;
  for (std::size_t i = 0; i < a.dims.size(); ++i) s += (i ? "x" : "") + std::to_string(a.dims[i]);
  return s;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

LtvSystem read_system_file(const std::string& path) {
  const MatContents mat = read_mat_file(path);
  const MatArray& t = mat.array("t", path);
  const MatArray& A = mat.array("A", path);
  const MatArray& B = mat.array("B", path);
  const MatArray& C = mat.array("C", path);
  const MatArray& D = mat.array("D", path);
  const std::size_t nt = t.values.size();
  if (nt == 0) throw InputError::in_variable(path, "t", "empty", "at least one time point");
  if (t.rows() != 1 && t.cols() != 1)
    throw InputError::in_variable(path, "t", dims_text(t), "a vector");
  const std::size_t nx = A.rows(), nu = B.cols(), ny = C.rows();
  if (nx == 0 || nx > static_cast<std::size_t>(kMaxStates))
    throw InputError::in_variable(
        path, "A", dims_text(A),
        "a square matrix with 1 to " + std::to_string(kMaxStates) + " states");
  // The Riccati equation factors an (nw + nd)-square matrix at every step.
  const auto max_channels = static_cast<std::size_t>(kMaxChannels);
  if (nu > max_channels)
    throw InputError::in_variable(
        path, "B", dims_text(B),
        "at most " + std::to_string(kMaxChannels) + " inputs [w; d] (columns)");
  if (ny > max_channels)
    throw InputError::in_variable(
        path, "C", dims_text(C),
        "at most " + std::to_string(kMaxChannels) + " outputs [v; e] (rows)");
  // The entry of a series at a flat index as MATLAB names it, A(i,j,k) (1-based).
  auto where = [](const MatArray& a, const char* name, std::size_t i) {
    const std::size_t r = a.rows(), c = a.cols();
    return std::string(name) + " entry " + std::to_string(i + 1) + " = " + name + "(" +
           std::to_string(i % r + 1) + "," + std::to_string(i / r % c + 1) + "," +
           std::to_string(i / (r * c) + 1) + ")";
  };
  auto check = [&](const MatArray& a, const char* name, std::size_t r, std::size_t c) {
    const bool pages_ok = a.pages() == nt || a.pages() == 1;
    if (a.rows() != r || a.cols() != c || !pages_ok)
      throw InputError::in_variable(
          path, name, dims_text(a),
          std::to_string(r) + "x" + std::to_string(c) + " (x " + std::to_string(nt) + " or 2-D)");
    // Finite is not enough: entries near the largest double overflow the products of the
    // Riccati and Gramian equations (to inf and NaN, or a crash). No model in any unit system
    // needs more than kMaxSystemEntry.
    for (std::size_t i = 0; i < a.values.size(); ++i)
      if (!(std::abs(a.values[i]) <= kMaxSystemEntry))
        throw InputError::in_variable(
            path, where(a, name, i), num(a.values[i]),
            "a finite number of magnitude at most " + num(kMaxSystemEntry));
  };
  check(A, "A", nx, nx);
  check(B, "B", nx, nu);
  check(C, "C", ny, nx);
  check(D, "D", ny, nu);
  for (std::size_t k = 0; k < nt; ++k)
    if (!(std::abs(t.values[k]) <= kMaxTimeS))
      throw InputError::in_variable(path, "t(" + std::to_string(k + 1) + ")", num(t.values[k]),
                                    "a finite time of magnitude at most " + num(kMaxTimeS) + " s");
  for (std::size_t k = 1; k < nt; ++k)
    if (!(t.values[k] > t.values[k - 1]))
      throw InputError::in_variable(path, "t(" + std::to_string(k + 1) + ")", num(t.values[k]),
                                    "strictly increasing times");
  const bool lti = A.pages() == 1 && B.pages() == 1 && C.pages() == 1 && D.pages() == 1;
  const std::size_t n_samples = lti ? 1 : nt;
  // Every sample holds all four matrices: 2-D ones are repeated at each grid time, so a long grid
  // with one 3-D matrix could ask for far more memory than the file holds.
  const std::size_t per_sample = nx * nx + nx * nu + ny * nx + ny * nu;
  if (per_sample > kMaxMatEntries / n_samples)
    throw InputError::in_variable(
        path, "t",
        std::to_string(n_samples) + " grid times x " + std::to_string(per_sample) +
            " entries of A, B, C, D",
        "at most " + std::to_string(kMaxMatEntries) + " entries in all samples");
  std::vector<double> times;
  std::vector<StateSpaceSample> samples;
  times.reserve(n_samples);
  samples.reserve(n_samples);
  for (std::size_t k = 0; k < n_samples; ++k) {
    times.push_back(t.values[k]);
    auto page = [&](const MatArray& a) { return a.page(a.pages() == 1 ? 0 : k); };
    samples.push_back({page(A), page(B), page(C), page(D)});
  }
  LtvSystem sys(times, samples);
  auto names = [&](const char* key, std::size_t count, std::vector<std::string>& out) {
    if (mat.has_array(key) || mat.skipped.count(key) > 0)
      throw InputError::in_variable(path, key, mat.has_array(key) ? "numbers" : mat.skipped.at(key),
                                    "a list of names (a cell array of strings or a char matrix)");
    if (!mat.has_strings(key)) return;
    const auto& v = mat.strings.at(key);
    if (v.size() != count)
      throw InputError::in_variable(path, key, std::to_string(v.size()) + " names",
                                    std::to_string(count) + " names");
    out = v;
  };
  names("input_names", nu, sys.input_names);
  names("output_names", ny, sys.output_names);
  names("state_names", nx, sys.state_names);
  // A single time point with 2-D matrices is LTI; keep its time for reference.
  return sys;
}

void write_system_file(const std::string& path, const LtvSystem& sys) {
  MatContents mat;
  Eigen::VectorXd t(static_cast<Eigen::Index>(sys.time_s().size()));
  for (std::size_t k = 0; k < sys.time_s().size(); ++k)
    t(static_cast<Eigen::Index>(k)) = sys.time_s()[k];
  mat.arrays["t"] = MatArray::from_matrix(t.transpose());
  const SystemPages pages = system_pages(sys);
  auto put = [&](const char* name, const std::vector<Eigen::MatrixXd>& v) {
    mat.arrays[name] = v.size() == 1 ? MatArray::from_matrix(v.front()) : MatArray::from_pages(v);
  };
  put("A", pages.a);
  put("B", pages.b);
  put("C", pages.c);
  put("D", pages.d);
  if (!sys.input_names.empty()) mat.strings["input_names"] = sys.input_names;
  if (!sys.output_names.empty()) mat.strings["output_names"] = sys.output_names;
  if (!sys.state_names.empty()) mat.strings["state_names"] = sys.state_names;
  write_mat_file(path, mat);
}

void check_uncertainty_bound(double b, const std::string& what) {
  if (!(b >= 0.0 && b <= kMaxUncertaintyBound))
    throw InputError(what, "", num(b),
                     "a bound b in [0, " + num(kMaxUncertaintyBound) + "] (||Delta|| <= b)");
}

void check_threads_option(int threads, const std::string& what) {
  if (threads < 1 || threads > kMaxThreadsOption)
    throw InputError(what, "", std::to_string(threads),
                     "a thread count in [1, " + std::to_string(kMaxThreadsOption) + "]");
}

void validate_horizon(const AnalysisProblem& p, const std::string& file) {
  const auto& t = p.plant.time_s();
  const std::string value = num(p.horizon.t0_s) + ", " + num(p.horizon.tf_s);
  if (!(std::abs(p.horizon.t0_s) <= kMaxTimeS && std::abs(p.horizon.tf_s) <= kMaxTimeS))
    throw InputError(file, "horizon_s", value,
                     "[t0, T] with |t0|, |T| <= " + num(kMaxTimeS) + " s");
  if (!(p.horizon.tf_s > p.horizon.t0_s))
    throw InputError(file, "horizon_s", value, "[t0, T] with T > t0");
  // The work of every integration grows with the horizon; no finite-horizon question of this
  // engine spans more than kMaxHorizonLengthS (11.6 days).
  if (p.horizon.tf_s - p.horizon.t0_s > kMaxHorizonLengthS)
    throw InputError(file, "horizon_s", value,
                     "[t0, T] with T - t0 <= " + num(kMaxHorizonLengthS) + " s");
  if (!p.plant.is_lti() &&
      (p.horizon.t0_s < t.front() - 1e-12 || p.horizon.tf_s > t.back() + 1e-12))
    throw InputError(
        file, "horizon_s", value,
        "a horizon inside the system grid [" + num(t.front()) + ", " + num(t.back()) + "]");
  if (p.metric == Metric::kL2ToEuclidean && p.ne() > 0) {
    const auto s = p.plant.at(p.horizon.tf_s);
    if (s.D.bottomRows(p.ne()).cwiseAbs().maxCoeff() > 0.0)
      throw InputError(file, "metric", "l2_to_euclidean",
                       "no feedthrough from [w; d] to e at T (D rows of e must be zero)");
  }
}

namespace {

// Optimiser limits: the population and the evaluation budget set the memory and the work of the
// search (each evaluation is at least one Riccati solve).
constexpr int kMaxNpPerDim = 1000;
constexpr int kMaxNpMin = 1000;
constexpr int kMaxEvaluations = 1000000;
constexpr int kMaxMemorySize = 100;
constexpr int kMaxGenerations = 100000;
constexpr int kMaxInitBatch = 10000;
constexpr int kMaxLowerBoundSamples = 1000;
constexpr int kMaxRestarts = 10;
constexpr int kMaxRiccatiSteps = 10000000;
// Multiplier scales s = reference 10^theta: beyond 12 decades around the nominal gain the
// multiplier's products leave the range where the Riccati solution keeps any digits.
constexpr double kMaxLog10Range = 12.0;
constexpr double kMaxGMax = 100.0;
constexpr double kMaxDisturbanceNorm = 1e12;

void read_riccati(const YamlMap& r, AnalysisSettings& s) {
  r.allow_only({"rel_tol", "member_rel_tol", "lshade_rel_tol", "abs_tol_ratio", "escape_ratio",
                "member_escape_ratio", "max_steps", "linear_solver"});
  s.member_rel_tol = r.number_in("member_rel_tol", 1e-12, 1e-2, s.member_rel_tol);
  s.lshade_rel_tol = r.number_in("lshade_rel_tol", 1e-12, 1e-2, s.lshade_rel_tol);
  s.rde.ode.rel_tol = r.number_in("rel_tol", 1e-12, 1e-2, s.rde.ode.rel_tol);
  s.rde.abs_tol_ratio = r.number_in("abs_tol_ratio", 1e-16, 1e-2, s.rde.abs_tol_ratio);
  s.rde.escape_ratio = r.number_in("escape_ratio", 1e2, 1e12, s.rde.escape_ratio);
  s.member_escape_ratio = r.number_in("member_escape_ratio", 1e2, 1e12, s.member_escape_ratio);
  s.rde.ode.max_steps =
      r.integer_in("max_steps", 1, kMaxRiccatiSteps, static_cast<int>(s.rde.ode.max_steps));
  const std::string solver =
      r.choice("linear_solver", {"newton_lyapunov", "krylov_lyapunov", "dense"}, "newton_lyapunov");
  s.rde.ode.linear_solver = solver == "dense"             ? LinearSolverKind::kDense
                            : solver == "krylov_lyapunov" ? LinearSolverKind::kKrylovLyapunov
                                                          : LinearSolverKind::kNewtonLyapunov;
}

void read_bisection(const YamlMap& b, AnalysisSettings& s) {
  b.allow_only({"rel_tol", "final_rel_tol", "polish_rel_tol", "max_gamma_ratio"});
  s.bisection.rel_tol = b.number_in("rel_tol", 1e-9, 0.5, s.bisection.rel_tol);
  s.polish_rel_tol = b.number_in("polish_rel_tol", 1e-9, 0.5, s.polish_rel_tol);
  s.final_rel_tol = b.number_in("final_rel_tol", 1e-9, 0.5, s.final_rel_tol);
  s.bisection.max_gamma_ratio =
      b.number_in("max_gamma_ratio", 2.0, 1e12, s.bisection.max_gamma_ratio);
}

void read_optimizer(const YamlMap& o, AnalysisSettings& s, PdParameterisation& pd) {
  o.allow_only({"seed", "max_evaluations", "np_init_per_dim", "np_min", "p_best", "memory_size",
                "archive_rate", "log10_range", "max_correlation", "stop_relative_spread",
                "stall_generations", "seeded_stall_generations", "seeded_polish_only", "init_batch",
                "polish", "threads", "lower_bound_samples", "restart_gap", "restarts"});
  LshadeOptions& l = s.optimizer;  // its defaults are the defaults of the keys
  l.seed = static_cast<std::uint64_t>(
      o.integer_in("seed", 0, std::numeric_limits<int>::max(), static_cast<int>(l.seed)));
  // Absent: 5 NP_init (LshadeOptions::max_evaluations = 0); a given budget is at least one.
  l.max_evaluations = o.integer_in("max_evaluations", 1, kMaxEvaluations, l.max_evaluations);
  l.np_init_per_dim = o.integer_in("np_init_per_dim", 1, kMaxNpPerDim, l.np_init_per_dim);
  l.np_min = o.integer_in("np_min", 4, kMaxNpMin, l.np_min);
  l.p_best = o.positive_at_most("p_best", 1.0, l.p_best);
  l.memory_size = o.integer_in("memory_size", 1, kMaxMemorySize, l.memory_size);
  l.archive_rate = o.number_in("archive_rate", 0.0, 10.0, l.archive_rate);
  l.stop_relative_spread = o.number_in("stop_relative_spread", 0.0, 1.0, l.stop_relative_spread);
  l.threads = o.integer_in("threads", 0, kMaxThreadsOption, l.threads);
  l.stall_generations = o.integer_in("stall_generations", 0, kMaxGenerations, l.stall_generations);
  l.seeded_stall_generations =
      o.integer_in("seeded_stall_generations", 0, kMaxGenerations, l.seeded_stall_generations);
  l.init_batch = o.integer_in("init_batch", 1, kMaxInitBatch, l.init_batch);
  s.polish = o.flag("polish", s.polish);
  s.seeded_polish_only = o.flag("seeded_polish_only", s.seeded_polish_only);
  s.lower_bound_samples =
      o.integer_in("lower_bound_samples", 0, kMaxLowerBoundSamples, s.lower_bound_samples);
  s.restart_gap = o.number_in("restart_gap", 0.0, 1e6, s.restart_gap);
  s.restarts = o.integer_in("restarts", 0, kMaxRestarts, s.restarts);
  if (o.has("log10_range")) {
    const auto r = o.numbers("log10_range");
    const std::string range = "[-" + num(kMaxLog10Range) + ", " + num(kMaxLog10Range) + "]";
    if (r.size() != 2 || !(r[1] > r[0]) || r[0] < -kMaxLog10Range || r[1] > kMaxLog10Range)
      o.fail("log10_range",
             r.size() == 2 ? num(r[0]) + ", " + num(r[1]) : std::to_string(r.size()) + " numbers",
             "[lower, upper] with upper > lower, both in " + range + " decades");
    pd.log10_lower = r[0];
    pd.log10_upper = r[1];
  }
  pd.max_correlation = o.number_in("max_correlation", 0.0, 0.999999, pd.max_correlation);
}

}  // namespace

namespace {

using BlockMaker = std::function<std::unique_ptr<IqcBlock>(const PdParameterisation&)>;

void read_channels(const YamlMap& top, AnalysisProblem& p) {
  const YamlMap ch = top.map("channels");
  ch.allow_only({"nw", "nv"});
  p.nw = ch.integer("nw", 0);
  p.nv = ch.integer("nv", 0);
  if (p.nw < 0 || p.nw >= p.plant.nu())
    ch.fail("nw", std::to_string(p.nw),
            "0 <= nw < inputs of the system (" + std::to_string(p.plant.nu()) + ")");
  if (p.nv < 0 || p.nv >= p.plant.ny())
    ch.fail("nv", std::to_string(p.nv),
            "0 <= nv < outputs of the system (" + std::to_string(p.plant.ny()) + ")");
}

void read_horizon_and_metric(const YamlMap& top, AnalysisProblem& p) {
  const auto h = top.numbers("horizon_s");
  if (h.size() != 2) top.fail("horizon_s", std::to_string(h.size()) + " numbers", "[t0, T]");
  p.horizon = {h[0], h[1]};
  p.metric = top.choice("metric", {"l2_to_euclidean", "l2_to_l2"}, "l2_to_euclidean") == "l2_to_l2"
                 ? Metric::kL2ToL2
                 : Metric::kL2ToEuclidean;
  p.disturbance_norm = top.positive_at_most("disturbance_norm", kMaxDisturbanceNorm, 1.0);
}

// The settings sections (riccati, bisection, optimizer, worst_case); their keys' defaults are
// the settings' own.
void read_settings(const YamlMap& top, AnalysisProblem& p, PdParameterisation& pd) {
  AnalysisSettings& s = p.settings;
  // The members' bisection tolerance is 1e-3 whether or not the file has a `bisection` map
  // (BisectionOptions' own default, 1e-4, is the engine's, not the problem file's).
  s.bisection.rel_tol = 1e-3;
  if (top.has("riccati")) read_riccati(top.map("riccati"), s);
  s.gramian.rel_tol = s.rde.ode.rel_tol;
  s.gramian.max_steps = s.rde.ode.max_steps;
  if (top.has("bisection")) read_bisection(top.map("bisection"), s);
  if (top.has("optimizer")) read_optimizer(top.map("optimizer"), s, pd);
  if (top.has("worst_case")) {
    const YamlMap w = top.map("worst_case");
    w.allow_only({"samples"});
    s.worst_case_samples = w.integer_in("samples", 2, kMaxWorstCaseSamples, s.worst_case_samples);
    // The signal holds one value per sample and disturbance channel.
    if (static_cast<std::size_t>(s.worst_case_samples) * static_cast<std::size_t>(p.nd()) >
        kMaxMatEntries)
      w.fail("samples", std::to_string(s.worst_case_samples),
             "at most " + std::to_string(kMaxMatEntries / static_cast<std::size_t>(p.nd())) +
                 " samples of the " + std::to_string(p.nd()) + " disturbance channels");
  }
}

// The channels [nv, nw] of block `u` among those left by the blocks before it.
std::pair<int, int> block_channels(const YamlMap& u, const std::string& path,
                                   const std::string& key, const AnalysisProblem& p, int left_v,
                                   int left_w) {
  int nv_k = left_v, nw_k = left_w;
  if (u.has("size")) {
    const auto sz = u.numbers("size");
    auto channels = [](double n, int left) { return n >= 1 && n <= left && n == std::floor(n); };
    if (sz.size() != 2 || !channels(sz[0], left_v) || !channels(sz[1], left_w))
      u.fail(
          "size",
          sz.size() == 2 ? num(sz[0]) + ", " + num(sz[1]) : std::to_string(sz.size()) + " numbers",
          "[nv, nw] of this block: integers from 1 to the channels left (" +
              std::to_string(left_v) + ", " + std::to_string(left_w) + ")");
    nv_k = static_cast<int>(sz[0]);
    nw_k = static_cast<int>(sz[1]);
  }
  // A block without an input or an output of Delta covers nothing: with channels.nv or
  // channels.nw 0 (or used up by the blocks before) it would pass as an empty set.
  if (nv_k < 1 || nw_k < 1)
    throw InputError(path, key,
                     "a block on nv = " + std::to_string(nv_k) + ", nw = " + std::to_string(nw_k) +
                         " channels (left by channels.nv = " + std::to_string(p.nv) +
                         ", channels.nw = " + std::to_string(p.nw) + ")",
                     "at least one v and one w channel for every block", u.line());
  return {nv_k, nw_k};
}

// One block of the uncertainty list, read and checked, as a maker that builds it once the
// reference of the multiplier scales is known.
BlockMaker read_block(const YamlMap& u, int nv_k, int nw_k) {
  const std::string cls = u.choice("class", {"dynamic_lti", "static_real", "sector"});
  if (cls == "sector") {
    u.allow_only({"class", "size", "sector"});
    const auto sec = u.numbers("sector");
    if (sec.size() != 2 || !(sec[1] > sec[0]) || std::abs(sec[0]) > kMaxSectorSlope ||
        std::abs(sec[1]) > kMaxSectorSlope)
      u.fail("sector",
             sec.size() == 2 ? num(sec[0]) + ", " + num(sec[1])
                             : std::to_string(sec.size()) + " numbers",
             "[alpha, beta] with beta > alpha, both in [-" + num(kMaxSectorSlope) + ", " +
                 num(kMaxSectorSlope) + "]");
    if (nv_k != nw_k) u.fail("size", "", "nv = nw for a sector block");
    const double alpha = sec[0], beta = sec[1];
    return [=](const PdParameterisation& q) { return make_sector_block(nv_k, alpha, beta, q); };
  }
  if (cls == "dynamic_lti") {
    u.allow_only({"class", "size", "bound", "basis", "nu", "rho", "fixed_bound"});
  } else {
    u.allow_only({"class", "size", "bound", "basis", "nu", "rho", "g_max", "fixed_bound"});
  }
  const double b = u.number_in("bound", 0.0, kMaxUncertaintyBound);
  const bool fixed = u.flag("fixed_bound", false);
  const BasisKind basis = u.choice("basis", {"all_pass", "low_pass"}, "all_pass") == "low_pass"
                              ? BasisKind::kLowPass
                              : BasisKind::kAllPass;
  const int nu = u.integer_in("nu", 0, 6, 1);
  // The pole of the basis, rad/s: stable, and within the time scales a multiplier can resolve on
  // a horizon (faster poles only add stiff filter states, slower ones make the basis functions
  // indistinguishable from constants).
  const double rho = u.number_in("rho", kMinBasisPole, kMaxBasisPole, -1.0);
  if (cls == "dynamic_lti") {
    return [=](const PdParameterisation& q) {
      auto block = make_dynamic_lti_block(nv_k, nw_k, b, basis, nu, rho, q);
      if (fixed) block->fix_bound();
      return block;
    };
  }
  if (nv_k != nw_k) u.fail("size", "", "nv = nw for a static real parameter");
  const double g_max = u.positive_at_most("g_max", kMaxGMax, 2.0);
  return [=](const PdParameterisation& q) {
    auto block = make_static_real_block(nv_k, b, basis, nu, rho, q, g_max);
    if (fixed) block->fix_bound();
    return block;
  };
}

// The uncertainty list: every block read and checked, and together covering the channels.
std::vector<BlockMaker> read_blocks(const YamlMap& top, const std::string& path,
                                    const AnalysisProblem& p) {
  std::vector<BlockMaker> makers;
  if (!top.has("uncertainty")) {
    if (p.nv != 0 || p.nw != 0)
      top.fail("uncertainty", "<missing>", "an uncertainty list for nw, nv > 0");
    return makers;
  }
  const YamlList list = top.list("uncertainty");
  int used_v = 0, used_w = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap u = list.map(i);
    const std::string key = list.path() + "." + std::to_string(i);
    (void)u.choice("class", {"dynamic_lti", "static_real", "sector"});  // before its channels
    const auto [nv_k, nw_k] = block_channels(u, path, key, p, p.nv - used_v, p.nw - used_w);
    makers.push_back(read_block(u, nv_k, nw_k));
    used_v += nv_k;
    used_w += nw_k;
  }
  if (used_v != p.nv || used_w != p.nw)
    throw InputError(
        path, "uncertainty",
        "blocks use nv = " + std::to_string(used_v) + ", nw = " + std::to_string(used_w),
        "blocks covering channels.nv = " + std::to_string(p.nv) +
            " and channels.nw = " + std::to_string(p.nw));
  return makers;
}

// What the blocks make of the problem: the states of the Riccati equation (its cost is cubic in
// them, the dense solver's memory quartic) and the optimiser's population, within their limits.
void check_problem_size(const AnalysisProblem& p, const std::string& path) {
  const AnalysisSettings& s = p.settings;
  int n_ext = p.plant.nx();
  for (const auto& b : p.uncertainty.blocks()) n_ext += static_cast<int>(b->filter().A.rows());
  if (n_ext > kMaxStates)
    throw InputError(path, "uncertainty",
                     std::to_string(n_ext) + " states with the filters of the blocks",
                     "at most " + std::to_string(kMaxStates) + " states in all");
  if (s.rde.ode.linear_solver == LinearSolverKind::kDense && n_ext > kMaxDenseStates)
    throw InputError(path, "riccati.linear_solver",
                     "dense for " + std::to_string(n_ext) + " states",
                     "newton_lyapunov, or dense only up to " + std::to_string(kMaxDenseStates) +
                         " states (its Newton matrix has n^4 entries)");
  const int n_vars = p.uncertainty.num_parameters();
  if (n_vars > kMaxDecisionVariables)
    throw InputError(path, "uncertainty", std::to_string(n_vars) + " multiplier variables",
                     "at most " + std::to_string(kMaxDecisionVariables));
  const long np_init =
      std::max(static_cast<long>(s.optimizer.np_init_per_dim) * std::max(n_vars, 1),
               static_cast<long>(s.optimizer.np_min));
  if (np_init > kMaxPopulation)
    throw InputError(path, "optimizer.np_init_per_dim",
                     std::to_string(s.optimizer.np_init_per_dim) + " x " + std::to_string(n_vars) +
                         " variables = " + std::to_string(np_init),
                     "a population NP_init of at most " + std::to_string(kMaxPopulation));
}

// The reference of the multiplier scales: the nominal gain, so that the log search box is
// centred where the multiplier balances the disturbance supply gamma |d|^2. It needs the plant's
// Gramian, integrated here once (a block's scales are fixed when it is made). A Gramian that
// cannot be integrated leaves no reference: 1, and the analysis reports why.
double multiplier_scale_reference(const AnalysisProblem& p) {
  const NominalGain nominal =
      nominal_gain_euclidean(p.plant, {p.nw, p.nd(), p.nv, p.ne()}, p.horizon, p.settings.gramian);
  return nominal.gramian.ok && std::isfinite(nominal.gamma) ? std::max(nominal.gamma, 1e-12) : 1.0;
}

}  // namespace

LoadedProblem load_problem(const std::string& path, const Overrides& overrides) {
  YAML::Node root = load_yaml_file(path);
  // The keys with documented defaults can be set whether or not the file spells them out; the
  // readers below check every key of these sections.
  apply_overrides(
      root, overrides, path,
      {"metric", "disturbance_norm", "riccati", "bisection", "optimizer", "worst_case"});
  const YamlMap top(root, path);
  top.allow_only({"system", "channels", "horizon_s", "metric", "disturbance_norm", "uncertainty",
                  "riccati", "bisection", "optimizer", "worst_case"});
  LoadedProblem out;
  out.problem_file = path;
  out.system_file = top.file_path("system");
  AnalysisProblem& p = out.problem;
  p.plant = read_system_file(out.system_file);
  read_channels(top, p);
  read_horizon_and_metric(top, p);
  PdParameterisation pd;
  read_settings(top, p, pd);
  validate_horizon(p, path);
  // Every block is read and checked before the Gramian of the scale reference is integrated.
  const std::vector<BlockMaker> makers = read_blocks(top, path, p);
  for (const BlockMaker& make : makers) p.uncertainty.add(make(pd));
  check_problem_size(p, path);  // does not depend on the reference of the scales
  pd.reference = multiplier_scale_reference(p);
  p.uncertainty = IqcMultiplier();
  for (const BlockMaker& make : makers) p.uncertainty.add(make(pd));
  return out;
}

}  // namespace hale::iqc
