#include "iqc/problem_file.hpp"

#include <cmath>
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
  if (nt == 0) throw InputError(path, "t", "empty", "at least one time point");
  if (t.rows() != 1 && t.cols() != 1) throw InputError(path, "t", dims_text(t), "a vector");
  const std::size_t nx = A.rows(), nu = B.cols(), ny = C.rows();
  auto check = [&](const MatArray& a, const char* name, std::size_t r, std::size_t c) {
    const bool pages_ok = a.pages() == nt || a.pages() == 1;
    if (a.rows() != r || a.cols() != c || !pages_ok)
      throw InputError(
          path, name, dims_text(a),
          std::to_string(r) + "x" + std::to_string(c) + " (x " + std::to_string(nt) + " or 2-D)");
    for (std::size_t i = 0; i < a.values.size(); ++i)
      if (!std::isfinite(a.values[i]))
        throw InputError(path, std::string(name) + " entry " + std::to_string(i + 1),
                         num(a.values[i]), "a finite number");
  };
  if (nx == 0) throw InputError(path, "A", dims_text(A), "a square matrix with at least 1 state");
  check(A, "A", nx, nx);
  check(B, "B", nx, nu);
  check(C, "C", ny, nx);
  check(D, "D", ny, nu);
  check(t, "t", t.rows(), t.cols());
  for (std::size_t k = 1; k < nt; ++k)
    if (!(t.values[k] > t.values[k - 1]))
      throw InputError(path, "t(" + std::to_string(k + 1) + ")", num(t.values[k]),
                       "strictly increasing times");
  const bool lti = A.pages() == 1 && B.pages() == 1 && C.pages() == 1 && D.pages() == 1;
  const std::size_t n_samples = lti ? 1 : nt;
  std::vector<double> times;
  std::vector<StateSpaceSample> samples;
  for (std::size_t k = 0; k < n_samples; ++k) {
    times.push_back(t.values[k]);
    auto page = [&](const MatArray& a) { return a.page(a.pages() == 1 ? 0 : k); };
    samples.push_back({page(A), page(B), page(C), page(D)});
  }
  LtvSystem sys(times, samples);
  auto names = [&](const char* key, std::size_t count, std::vector<std::string>& out) {
    if (!mat.has_strings(key)) return;
    const auto& v = mat.strings.at(key);
    if (v.size() != count)
      throw InputError(path, key, std::to_string(v.size()) + " names",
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
  std::vector<Eigen::MatrixXd> A, B, C, D;
  for (const auto& s : sys.samples()) {
    A.push_back(s.A);
    B.push_back(s.B);
    C.push_back(s.C);
    D.push_back(s.D);
  }
  auto put = [&](const char* name, const std::vector<Eigen::MatrixXd>& v) {
    mat.arrays[name] = v.size() == 1 ? MatArray::from_matrix(v.front()) : MatArray::from_pages(v);
  };
  put("A", A);
  put("B", B);
  put("C", C);
  put("D", D);
  if (!sys.input_names.empty()) mat.strings["input_names"] = sys.input_names;
  if (!sys.output_names.empty()) mat.strings["output_names"] = sys.output_names;
  if (!sys.state_names.empty()) mat.strings["state_names"] = sys.state_names;
  write_mat_file(path, mat);
}

void validate_horizon(const AnalysisProblem& p, const std::string& file) {
  const auto& t = p.plant.time_s();
  if (!(p.horizon.tf_s > p.horizon.t0_s))
    throw InputError(file, "horizon_s", num(p.horizon.t0_s) + ", " + num(p.horizon.tf_s),
                     "[t0, T] with T > t0");
  if (!p.plant.is_lti() &&
      (p.horizon.t0_s < t.front() - 1e-12 || p.horizon.tf_s > t.back() + 1e-12))
    throw InputError(
        file, "horizon_s", num(p.horizon.t0_s) + ", " + num(p.horizon.tf_s),
        "a horizon inside the system grid [" + num(t.front()) + ", " + num(t.back()) + "]");
  if (p.metric == Metric::kL2ToEuclidean && p.ne() > 0) {
    const auto s = p.plant.at(p.horizon.tf_s);
    if (s.D.bottomRows(p.ne()).cwiseAbs().maxCoeff() > 0.0)
      throw InputError(file, "metric", "l2_to_euclidean",
                       "no feedthrough from [w; d] to e at T (D rows of e must be zero)");
  }
}

LoadedProblem load_problem(const std::string& path, const Overrides& overrides) {
  YAML::Node root = load_yaml_file(path);
  apply_overrides(root, overrides, path);
  const YamlMap top(root, path);
  top.allow_only({"system", "channels", "horizon_s", "metric", "disturbance_norm", "uncertainty",
                  "riccati", "bisection", "optimizer", "worst_case"});
  LoadedProblem out;
  out.problem_file = path;
  out.system_file = top.file_path("system");
  AnalysisProblem& p = out.problem;
  p.plant = read_system_file(out.system_file);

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

  const auto h = top.numbers("horizon_s");
  if (h.size() != 2) top.fail("horizon_s", std::to_string(h.size()) + " numbers", "[t0, T]");
  p.horizon = {h[0], h[1]};
  p.metric = top.choice("metric", {"l2_to_euclidean", "l2_to_l2"}, "l2_to_euclidean") == "l2_to_l2"
                 ? Metric::kL2ToL2
                 : Metric::kL2ToEuclidean;
  p.disturbance_norm = top.positive("disturbance_norm", 1.0);

  AnalysisSettings& s = p.settings;
  if (top.has("riccati")) {
    const YamlMap r = top.map("riccati");
    r.allow_only({"rel_tol", "member_rel_tol", "lshade_rel_tol", "abs_tol_ratio", "escape_ratio",
                  "member_escape_ratio", "max_steps", "linear_solver"});
    s.member_rel_tol = r.number_in("member_rel_tol", 1e-12, 1e-2, s.member_rel_tol);
    s.lshade_rel_tol = r.number_in("lshade_rel_tol", 1e-12, 1e-2, s.lshade_rel_tol);
    s.rde.ode.rel_tol = r.number_in("rel_tol", 1e-12, 1e-2, s.rde.ode.rel_tol);
    s.rde.abs_tol_ratio = r.number_in("abs_tol_ratio", 1e-16, 1e-2, s.rde.abs_tol_ratio);
    s.rde.escape_ratio = r.number_in("escape_ratio", 1e2, 1e15, s.rde.escape_ratio);
    s.member_escape_ratio = r.number_in("member_escape_ratio", 1e2, 1e15, s.member_escape_ratio);
    s.rde.ode.max_steps = r.integer("max_steps", static_cast<int>(s.rde.ode.max_steps));
    const std::string solver = r.choice(
        "linear_solver", {"newton_lyapunov", "krylov_lyapunov", "dense"}, "newton_lyapunov");
    s.rde.ode.linear_solver = solver == "dense"             ? LinearSolverKind::kDense
                              : solver == "krylov_lyapunov" ? LinearSolverKind::kKrylovLyapunov
                                                            : LinearSolverKind::kNewtonLyapunov;
  }
  s.gramian.rel_tol = s.rde.ode.rel_tol;
  if (top.has("bisection")) {
    const YamlMap b = top.map("bisection");
    b.allow_only({"rel_tol", "final_rel_tol", "polish_rel_tol", "max_gamma_ratio"});
    s.bisection.rel_tol = b.number_in("rel_tol", 1e-9, 0.5, s.bisection.rel_tol);
    s.polish_rel_tol = b.number_in("polish_rel_tol", 1e-9, 0.5, s.polish_rel_tol);
    s.final_rel_tol = b.number_in("final_rel_tol", 1e-9, 0.5, s.final_rel_tol);
    s.bisection.max_gamma_ratio =
        b.number_in("max_gamma_ratio", 2.0, 1e12, s.bisection.max_gamma_ratio);
  } else {
    s.bisection.rel_tol = 1e-3;
  }
  PdParameterisation pd;
  if (top.has("optimizer")) {
    const YamlMap o = top.map("optimizer");
    o.allow_only({"seed", "max_evaluations", "np_init_per_dim", "np_min", "p_best", "memory_size",
                  "archive_rate", "log10_range", "max_correlation", "stop_relative_spread",
                  "stall_generations", "seeded_stall_generations", "init_batch", "polish",
                  "threads", "lower_bound_samples", "restart_gap", "restarts"});
    s.optimizer.seed = static_cast<std::uint64_t>(o.integer("seed", 1));
    s.optimizer.max_evaluations = o.integer("max_evaluations", 0);
    s.optimizer.np_init_per_dim = o.integer("np_init_per_dim", 18);
    s.optimizer.np_min = o.integer("np_min", 4);
    s.optimizer.p_best = o.number_in("p_best", 0.0, 1.0, 0.11);
    s.optimizer.memory_size = o.integer("memory_size", 5);
    s.optimizer.archive_rate = o.number_in("archive_rate", 0.0, 10.0, 1.4);
    s.optimizer.stop_relative_spread =
        o.number_in("stop_relative_spread", 0.0, 1.0, s.optimizer.stop_relative_spread);
    s.optimizer.threads = o.integer("threads", 0);
    if (s.optimizer.threads < 0)
      o.fail("threads", std::to_string(s.optimizer.threads),
             "0 (the OpenMP default) or a count (bounded by the members and the processors)");
    s.optimizer.stall_generations = o.integer("stall_generations", s.optimizer.stall_generations);
    if (s.optimizer.stall_generations < 0)
      o.fail("stall_generations", std::to_string(s.optimizer.stall_generations),
             "0 (never) or more");
    s.optimizer.seeded_stall_generations =
        o.integer("seeded_stall_generations", s.optimizer.seeded_stall_generations);
    if (s.optimizer.seeded_stall_generations < 0)
      o.fail("seeded_stall_generations", std::to_string(s.optimizer.seeded_stall_generations),
             "0 (never) or more");
    s.optimizer.init_batch = o.integer("init_batch", s.optimizer.init_batch);
    if (s.optimizer.init_batch < 1)
      o.fail("init_batch", std::to_string(s.optimizer.init_batch), "at least 1");
    s.polish = o.flag("polish", s.polish);
    s.lower_bound_samples = o.integer("lower_bound_samples", s.lower_bound_samples);
    if (s.lower_bound_samples < 0 || s.lower_bound_samples > 1000)
      o.fail("lower_bound_samples", std::to_string(s.lower_bound_samples), "0 (no check) to 1000");
    s.restart_gap = o.number_in("restart_gap", 0.0, 1e6, s.restart_gap);
    s.restarts = o.integer("restarts", s.restarts);
    if (s.restarts < 0 || s.restarts > 10)
      o.fail("restarts", std::to_string(s.restarts), "an integer in [0, 10]");
    if (o.has("log10_range")) {
      const auto r = o.numbers("log10_range");
      if (r.size() != 2 || !(r[1] > r[0]))
        o.fail("log10_range", "", "[lower, upper] with upper > lower");
      pd.log10_lower = r[0];
      pd.log10_upper = r[1];
    }
    pd.max_correlation = o.number_in("max_correlation", 0.0, 0.999999, pd.max_correlation);
    if (s.optimizer.np_min < 4) o.fail("np_min", std::to_string(s.optimizer.np_min), "at least 4");
    if (s.optimizer.np_init_per_dim < 1)
      o.fail("np_init_per_dim", std::to_string(s.optimizer.np_init_per_dim), "at least 1");
  }
  if (top.has("worst_case")) {
    const YamlMap w = top.map("worst_case");
    w.allow_only({"samples"});
    s.worst_case_samples = w.integer("samples", s.worst_case_samples);
    if (s.worst_case_samples < 2)
      w.fail("samples", std::to_string(s.worst_case_samples), "at least 2");
  }

  validate_horizon(p, path);
  // The reference of the multiplier scales: the nominal gain (computed once here), so the log
  // search box is centred where the multiplier balances the disturbance supply gamma |d|^2.
  pd.reference = std::max(
      nominal_gain_euclidean(p.plant, {p.nw, p.nd(), p.nv, p.ne()}, p.horizon, s.gramian).gamma,
      1e-12);

  if (top.has("uncertainty")) {
    const YamlList list = top.list("uncertainty");
    int used_v = 0, used_w = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YamlMap u = list.map(i);
      const std::string cls = u.choice("class", {"dynamic_lti", "static_real", "sector"});
      int nv_k = p.nv - used_v, nw_k = p.nw - used_w;
      if (u.has("size")) {
        const auto sz = u.numbers("size");
        if (sz.size() != 2 || sz[0] < 1 || sz[1] < 1)
          u.fail("size", "", "[nv, nw] of this block, both >= 1");
        nv_k = static_cast<int>(sz[0]);
        nw_k = static_cast<int>(sz[1]);
      }
      if (cls == "dynamic_lti" || cls == "static_real") {
        u.allow_only({"class", "size", "bound", "basis", "nu", "rho", "g_max"});
        const double b = u.number_in("bound", 0.0, 1e6);
        const BasisKind basis =
            u.choice("basis", {"all_pass", "low_pass"}, "all_pass") == "low_pass"
                ? BasisKind::kLowPass
                : BasisKind::kAllPass;
        const int nu = u.integer("nu", 1);
        if (nu < 0 || nu > 6) u.fail("nu", std::to_string(nu), "an integer in [0, 6]");
        const double rho = u.number("rho", -1.0);
        if (!(rho < 0.0)) u.fail("rho", num(rho), "a pole rho < 0 (stable basis)");
        if (cls == "dynamic_lti") {
          p.uncertainty.add(make_dynamic_lti_block(nv_k, nw_k, b, basis, nu, rho, pd));
        } else {
          if (nv_k != nw_k) u.fail("size", "", "nv = nw for a static real parameter");
          p.uncertainty.add(
              make_static_real_block(nv_k, b, basis, nu, rho, pd, u.positive("g_max", 2.0)));
        }
      } else {
        u.allow_only({"class", "size", "sector"});
        const auto sec = u.numbers("sector");
        if (sec.size() != 2 || !(sec[1] > sec[0]))
          u.fail("sector", "", "[alpha, beta], beta > alpha");
        if (nv_k != nw_k) u.fail("size", "", "nv = nw for a sector block");
        p.uncertainty.add(make_sector_block(nv_k, sec[0], sec[1], pd));
      }
      used_v += nv_k;
      used_w += nw_k;
      if (used_v > p.nv || used_w > p.nw)
        throw InputError(path, list.path() + "." + std::to_string(i) + ".size",
                         std::to_string(used_v) + "/" + std::to_string(used_w),
                         "blocks within channels nv = " + std::to_string(p.nv) +
                             ", nw = " + std::to_string(p.nw));
    }
    if (used_v != p.nv || used_w != p.nw)
      throw InputError(
          path, "uncertainty",
          "blocks use nv = " + std::to_string(used_v) + ", nw = " + std::to_string(used_w),
          "blocks covering channels.nv = " + std::to_string(p.nv) +
              " and channels.nw = " + std::to_string(p.nw));
  } else if (p.nv != 0 || p.nw != 0) {
    top.fail("uncertainty", "<missing>", "an uncertainty list for nw, nv > 0");
  }
  return out;
}

}  // namespace hale::iqc
