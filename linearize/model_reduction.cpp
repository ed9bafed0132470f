#include "linearize/model_reduction.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <set>

#include "common/error.hpp"

namespace hale::linearize {
namespace {

const std::set<std::string>& rigid_states() {
  static const std::set<std::string> s = {"x_e_m",     "y_e_m",   "z_e_m",   "roll_rad",
                                          "pitch_rad", "yaw_rad", "u_b_mps", "v_b_mps",
                                          "w_b_mps",   "p_radps", "q_radps", "r_radps"};
  return s;
}

// The unsteady aerodynamic lags: one group per surface and lag, over the strips or their shapes
// ("wing_strip07_wagner_lag_1_mps", "wing_shape02_wagner_lag_1_mps" -> "wing wagner_lag_1": one
// time constant per group); "" for other states.
std::string lag_group(const std::string& s) {
  for (const char* tag : {"_strip", "_shape"}) {
    const auto at = s.find(tag);
    if (at == std::string::npos || s.size() <= at + 9 ||
        !std::isdigit(static_cast<unsigned char>(s[at + 6])) ||
        !std::isdigit(static_cast<unsigned char>(s[at + 7])) || s[at + 8] != '_')
      continue;
    std::string lag = s.substr(at + 9);
    if (const auto unit = lag.rfind("_mps"); unit != std::string::npos && unit + 4 == lag.size())
      lag.resize(unit);
    return s.substr(0, at) + " " + lag;
  }
  return "";
}

bool is_lag_state(const std::string& name) {
  const auto dot = name.find('.');
  return !lag_group(dot == std::string::npos ? name : name.substr(dot + 1)).empty();
}

// "plant.wingsym_strip03_wagner_lag_1_mps", shape 0 -> "plant.wingsym_shape01_wagner_lag_1_mps".
std::string shape_name(const std::string& strip_state, int shape) {
  const auto at = strip_state.find("_strip");
  char number[32];
  std::snprintf(number, sizeof number, "_shape%02d_", shape + 1);
  return strip_state.substr(0, at) + number + strip_state.substr(at + 9);
}

// "plant.eta3_dot" -> "plant mode 3"; "law.veas_filter_2" -> "law veas_filter"; rigid -> "".
std::string group_of(const std::string& name) {
  const auto dot = name.find('.');
  const std::string block = dot == std::string::npos ? "" : name.substr(0, dot);
  std::string s = dot == std::string::npos ? name : name.substr(dot + 1);
  if (rigid_states().count(s) > 0) return "";
  const std::string pre = block.empty() ? "" : block + " ";
  if (s.rfind("eta", 0) == 0) {
    std::string digits;
    for (std::size_t i = 3; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i)
      digits += s[i];
    return pre + "mode " + digits;
  }
  for (const char* a : {"elevator", "aileron", "rudder"})
    if (s.rfind(a, 0) == 0) return pre + a + " actuator";
  if (const std::string lag = lag_group(s); !lag.empty()) return pre + lag;
  if (s.rfind("sensor_", 0) == 0) {
    const auto f = s.find("_filtered");
    return pre + s.substr(7, f - 7) + " sensor filter";
  }
  // Multi-state filters are named base_1, base_2, ...
  const auto us = s.rfind('_');
  if (us != std::string::npos && us + 1 < s.size() &&
      std::all_of(s.begin() + static_cast<std::ptrdiff_t>(us) + 1, s.end(),
                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }))
    s = s.substr(0, us);
  return pre + s;
}

Eigen::MatrixXd sub(const Eigen::MatrixXd& m, const std::vector<int>& r,
                    const std::vector<int>& c) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(c.size()));
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m(r[i], c[j]);
  return out;
}

Eigen::MatrixXd rows(const Eigen::MatrixXd& m, const std::vector<int>& r) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(r.size()), m.cols());
  for (std::size_t i = 0; i < r.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(r[i]);
  return out;
}

Eigen::MatrixXd cols(const Eigen::MatrixXd& m, const std::vector<int>& c) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(c.size()));
  for (std::size_t j = 0; j < c.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = m.col(c[j]);
  return out;
}

// Stable (every eigenvalue in the open left half plane) and so invertible.
bool stable_block(const Eigen::MatrixXd& a) {
  if (a.rows() == 0) return true;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  const double scale = std::max(1.0, ev.cwiseAbs().maxCoeff());
  for (const auto& l : ev)
    if (!(l.real() < -1e-9 * scale)) return false;
  return true;
}

}  // namespace

std::vector<StateGroup> state_groups(const LtvModel& model) {
  HALE_DEMAND(!model.models.empty(), "a model");
  const StateSpace& m0 = model.models.front();
  std::vector<StateGroup> groups;
  std::map<std::string, std::size_t> index;
  for (int i = 0; i < m0.nx(); ++i) {
    const std::string g = group_of(m0.state_names[static_cast<std::size_t>(i)]);
    if (g.empty()) continue;
    if (index.count(g) == 0) {
      index[g] = groups.size();
      groups.push_back({g, {}, 0.0, true});
    }
    groups[index[g]].states.push_back(i);
  }
  for (auto& g : groups)
    for (const auto& m : model.models) {
      const Eigen::MatrixXd a = sub(m.a, g.states, g.states);
      const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
      g.speed_radps = std::max(g.speed_radps, ev.cwiseAbs().maxCoeff());
      if (!stable_block(a)) g.residualisable = false;
    }
  return groups;
}

namespace {

bool stable_at_every_time(const LtvModel& model, const std::vector<int>& states) {
  for (const auto& m : model.models)
    if (!stable_block(sub(m.a, states, states))) return false;
  return true;
}

// Groups in the order given, each residualisable on its own, while the order exceeds `order`;
// with `check_each`, a group is taken only if the joint fast block stays stable at every grid
// time with it.
ReductionPlan pick_groups(const LtvModel& model, const std::vector<StateGroup>& groups, int order,
                          bool check_each) {
  ReductionPlan plan;
  plan.requested_order = order;
  const int n = model.models.front().nx();
  int count = n;
  for (const auto& g : groups) {
    if (count <= order) break;
    if (!g.residualisable) continue;
    std::vector<int> trial = plan.fast;
    trial.insert(trial.end(), g.states.begin(), g.states.end());
    std::sort(trial.begin(), trial.end());
    if (check_each && !stable_at_every_time(model, trial)) continue;
    plan.fast = trial;
    plan.residualised_groups.push_back(g.name);
    count -= static_cast<int>(g.states.size());
  }
  std::vector<bool> fast(static_cast<std::size_t>(n), false);
  for (int i : plan.fast) fast[static_cast<std::size_t>(i)] = true;
  for (int i = 0; i < n; ++i)
    if (!fast[static_cast<std::size_t>(i)]) plan.slow.push_back(i);
  plan.achieved_order = static_cast<int>(plan.slow.size());
  return plan;
}

}  // namespace

ReductionPlan plan_reduction(const LtvModel& model, int order) {
  std::vector<StateGroup> groups = state_groups(model);
  std::sort(groups.begin(), groups.end(),
            [](const StateGroup& a, const StateGroup& b) { return a.speed_radps > b.speed_radps; });
  // What residualisation needs is a stable (so invertible) joint fast block at every grid time.
  // The groups are taken fastest first and the joint block is checked once; only if it fails are
  // they taken again one at a time, with the joint block checked after each. (Checking after
  // each group always cost one eigenvalue problem of the growing block per group and grid time:
  // with the unsteady aerodynamics' lag states, 41 % of the 173 s of `hale linearize --order 12`.)
  ReductionPlan plan = pick_groups(model, groups, order, false);
  if (!stable_at_every_time(model, plan.fast)) plan = pick_groups(model, groups, order, true);
  return plan;
}

std::vector<LagShapes> lag_shapes(const LtvModel& model, const Eigen::MatrixXd& gramian,
                                  double relative_energy) {
  const StateSpace& m0 = model.models.front();
  HALE_DEMAND(gramian.rows() == m0.nx() && gramian.cols() == m0.nx(), "a Gramian of the model");
  std::vector<LagShapes> out;
  for (const StateGroup& g : state_groups(model)) {
    if (g.states.size() < 2 ||
        !is_lag_state(m0.state_names[static_cast<std::size_t>(g.states.front())]))
      continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sub(gramian, g.states, g.states));
    LagShapes s{g.name, g.states, es.eigenvectors().rowwise().reverse(), es.eigenvalues().reverse(),
                0};
    const double top = std::max(s.energy(0), 0.0);
    while (s.kept < s.energy.size() && s.energy(s.kept) >= relative_energy * top) ++s.kept;
    s.kept = std::max(s.kept, 1);
    const Eigen::MatrixXd minor = s.shapes.rightCols(s.shapes.cols() - s.kept);
    for (const auto& m : model.models)
      if (!stable_block(minor.transpose() * sub(m.a, g.states, g.states) * minor))
        s.kept = static_cast<int>(g.states.size());
    out.push_back(std::move(s));
  }
  return out;
}

LtvModel project_lag_shapes(const LtvModel& model, const std::vector<LagShapes>& shapes) {
  if (shapes.empty()) return model;
  LtvModel out;
  out.time_s = model.time_s;
  std::vector<bool> minor(static_cast<std::size_t>(model.models.front().nx()), false);
  for (const LagShapes& s : shapes)
    for (std::size_t k = static_cast<std::size_t>(s.kept); k < s.states.size(); ++k)
      minor[static_cast<std::size_t>(s.states[k])] = true;
  std::vector<int> slow, fast;
  for (std::size_t i = 0; i < minor.size(); ++i)
    (minor[i] ? fast : slow).push_back(static_cast<int>(i));
  for (const StateSpace& m : model.models) {
    // x = T z with T block diagonal and orthogonal: T' A T, T' B, C T, group by group.
    StateSpace t = m;
    for (const LagShapes& s : shapes) {
      const Eigen::MatrixXd& v = s.shapes;
      for (Eigen::MatrixXd* x : {&t.a, &t.b}) {
        const Eigen::MatrixXd r = v.transpose() * rows(*x, s.states);
        for (std::size_t k = 0; k < s.states.size(); ++k)
          x->row(s.states[k]) = r.row(static_cast<Eigen::Index>(k));
      }
      for (Eigen::MatrixXd* x : {&t.a, &t.c}) {
        const Eigen::MatrixXd c = cols(*x, s.states) * v;
        for (std::size_t k = 0; k < s.states.size(); ++k)
          x->col(s.states[k]) = c.col(static_cast<Eigen::Index>(k));
      }
      for (std::size_t k = 0; k < s.states.size(); ++k)
        t.state_names[static_cast<std::size_t>(s.states[k])] =
            shape_name(m.state_names[static_cast<std::size_t>(s.states[k])], static_cast<int>(k));
    }
    out.models.push_back(residualise(t, slow, fast));
  }
  return out;
}

namespace {

// L with L L' = G for a symmetric positive semidefinite G (eigenvalues below zero, round-off of
// the integration, taken as zero).
Eigen::MatrixXd psd_factor(const Eigen::MatrixXd& g) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (g + g.transpose()));
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace

BalancedCoordinates balanced_coordinates(const Eigen::MatrixXd& p, const Eigen::MatrixXd& q,
                                         int kept) {
  const Eigen::Index n = p.rows();
  HALE_DEMAND(p.cols() == n && q.rows() == n && q.cols() == n && kept >= 0 && kept <= n,
              "two Gramians of one model and at most its order");
  // x = S xs with s_i = (P_ii / Q_ii)^1/4 gives both Gramians the diagonal sqrt(P_ii Q_ii): states
  // in metres, radians and m/s then have comparable entries before the eigen-decompositions
  // (balancing itself does not depend on S).
  Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (p(i, i) > 0.0 && q(i, i) > 0.0) s(i) = std::pow(p(i, i) / q(i, i), 0.25);
  const Eigen::MatrixXd ps = s.cwiseInverse().asDiagonal() * p * s.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd qs = s.asDiagonal() * q * s.asDiagonal();
  const Eigen::MatrixXd lc = psd_factor(ps), lo = psd_factor(qs);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(lo.transpose() * lc,
                                           Eigen::ComputeFullU | Eigen::ComputeFullV);
  BalancedCoordinates out;
  out.singular_values = svd.singularValues();
  // Only coordinates with a singular value clear of round-off can be balanced.
  const double floor = 1e-13 * std::max(out.singular_values(0), 1e-300);
  out.kept = kept;
  while (out.kept > 0 && !(out.singular_values(out.kept - 1) > floor)) --out.kept;
  const Eigen::VectorXd inv_sqrt = out.singular_values.head(out.kept).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd t1 = lc * svd.matrixV().leftCols(out.kept) * inv_sqrt.asDiagonal();
  const Eigen::MatrixXd w1 = lo * svd.matrixU().leftCols(out.kept) * inv_sqrt.asDiagonal();
  // The complement: an orthonormal basis of the null space of W1' (the last columns of the full
  // Q of W1 = Q R), and W2' = T2'(I - T1 W1'), so that [W1'; W2'] [T1 T2] = I.
  const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(w1).householderQ();
  const Eigen::MatrixXd t2 = basis.rightCols(n - out.kept);
  const Eigen::MatrixXd w2t =
      t2.transpose() * (Eigen::MatrixXd::Identity(n, n) - t1 * w1.transpose());
  out.to_model.resize(n, n);
  out.to_model << t1, t2;
  out.to_model = s.asDiagonal() * out.to_model;
  out.from_model.resize(n, n);
  out.from_model << w1.transpose(), w2t;
  out.from_model = out.from_model * s.cwiseInverse().asDiagonal();
  return out;
}

LtvModel reduce_in_balanced_coordinates(const LtvModel& model, const std::vector<int>& states,
                                        const BalancedCoordinates& c,
                                        BalancedElimination elimination) {
  HALE_DEMAND(c.to_model.rows() == static_cast<Eigen::Index>(states.size()),
              "balanced coordinates of the states listed");
  std::vector<bool> balanced(static_cast<std::size_t>(model.models.front().nx()), false);
  for (int i : states) balanced[static_cast<std::size_t>(i)] = true;
  std::vector<int> slow, fast;
  for (std::size_t i = 0; i < balanced.size(); ++i)
    if (!balanced[i]) slow.push_back(static_cast<int>(i));
  for (int k = 0; k < static_cast<int>(states.size()); ++k)
    (k < c.kept ? slow : fast).push_back(states[static_cast<std::size_t>(k)]);
  std::sort(slow.begin(), slow.end());
  LtvModel out;
  out.time_s = model.time_s;
  for (const StateSpace& m : model.models) {
    StateSpace t = m;
    // Row block of the listed states: T^-1 (A, B); column block: (A, C) T.
    for (Eigen::MatrixXd* x : {&t.a, &t.b}) {
      const Eigen::MatrixXd r = c.from_model * rows(*x, states);
      for (std::size_t k = 0; k < states.size(); ++k)
        x->row(states[k]) = r.row(static_cast<Eigen::Index>(k));
    }
    for (Eigen::MatrixXd* x : {&t.a, &t.c}) {
      const Eigen::MatrixXd r = cols(*x, states) * c.to_model;
      for (std::size_t k = 0; k < states.size(); ++k)
        x->col(states[k]) = r.col(static_cast<Eigen::Index>(k));
    }
    for (std::size_t k = 0; k < states.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "balanced.z%02d", static_cast<int>(k) + 1);
      t.state_names[static_cast<std::size_t>(states[k])] = name;
    }
    out.models.push_back(elimination == BalancedElimination::kResidualise
                             ? residualise(t, slow, fast)
                             : t.keep_states(slow));
  }
  return out;
}

namespace {

double largest_real_part(const Eigen::MatrixXd& a) {
  if (a.rows() == 0) return -1.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().real().maxCoeff();
}

}  // namespace

BalancedReduction balanced_reduction(const LtvModel& model, const BalancedReductionRequest& q) {
  BalancedReduction out;
  const StateSpace& m0 = model.models.front();
  const int n = m0.nx();
  HALE_DEMAND(q.order > 0 && q.order <= n, "an order up to the model's");
  const bool residualise_fast = q.elimination == BalancedElimination::kResidualise;
  std::vector<int> balanced;
  std::vector<int> physical;
  for (int i = 0; i < n; ++i) {
    bool read = false;
    for (const StateSpace& m : model.models)
      for (int y : q.final_outputs) read = read || m.c(y, i) != 0.0;
    (residualise_fast && read ? physical : balanced).push_back(i);
  }
  for (int i : physical) out.physical_states.push_back(m0.state_names[static_cast<std::size_t>(i)]);
  const int kept = q.order - static_cast<int>(physical.size());
  if (kept < 0) {
    out.ok = false;
    out.reason = "order " + std::to_string(q.order) + " below the " +
                 std::to_string(physical.size()) + " states the final outputs read";
    return out;
  }
  const iqc::LtvSystem sys = to_ltv_system(model);
  const GainEnvelope reach = gain_envelope(sys, q.inputs, q.final_outputs, q.t0_s, q.tf_s);
  const ObservabilityIntegral seen = observability_integral(
      sys, q.final_outputs, std::vector<double>(q.final_outputs.size(), 1.0), q.running_outputs,
      std::vector<double>(q.running_outputs.size(), q.running_weight), q.t0_s, q.tf_s);
  if (!reach.ok || !seen.ok) {
    out.ok = false;
    out.reason = "balancing Gramians: " + (reach.ok ? seen.reason : reach.reason);
    return out;
  }
  out.coordinates = balanced_coordinates(sub(reach.gramian_integral, balanced, balanced),
                                         sub(seen.gramian_integral, balanced, balanced), kept);
  out.model = reduce_in_balanced_coordinates(model, balanced, out.coordinates, q.elimination);
  // The fast block in balanced coordinates, as residualise() inverts it.
  if (residualise_fast && out.coordinates.kept < static_cast<int>(balanced.size())) {
    const Eigen::MatrixXd t2 = out.coordinates.to_model.rightCols(
        static_cast<Eigen::Index>(balanced.size()) - out.coordinates.kept);
    const Eigen::MatrixXd w2t = out.coordinates.from_model.bottomRows(t2.cols());
    for (std::size_t k = 0; k < model.models.size(); ++k) {
      const Eigen::MatrixXd a22 = w2t * sub(model.models[k].a, balanced, balanced) * t2;
      const double rcond = Eigen::PartialPivLU<Eigen::MatrixXd>(a22).rcond();
      if (!(rcond > 1e-12)) {
        out.ok = false;
        out.reason = "the eliminated balanced coordinates have a singular block at t = " +
                     std::to_string(model.time_s[k]) + " s (reciprocal condition " +
                     std::to_string(rcond) + ")";
        return out;
      }
    }
  }
  for (std::size_t k = 0; k < model.models.size(); ++k)
    if (largest_real_part(model.models[k].a) < 0.0 &&
        !(largest_real_part(out.model.models[k].a) < 0.0))
      ++out.grid_times_unstable;
  return out;
}

StateSpace residualise(const StateSpace& m, const std::vector<int>& slow,
                       const std::vector<int>& fast) {
  if (fast.empty()) return m.keep_states(slow);
  const Eigen::MatrixXd ass = sub(m.a, slow, slow), asf = sub(m.a, slow, fast);
  const Eigen::MatrixXd afs = sub(m.a, fast, slow), aff = sub(m.a, fast, fast);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(aff);
  const Eigen::MatrixXd x_s = lu.solve(afs);              // A_ff^-1 A_fs
  const Eigen::MatrixXd x_u = lu.solve(rows(m.b, fast));  // A_ff^-1 B_f
  StateSpace r = m.keep_states(slow);
  r.a = ass - asf * x_s;
  r.b = rows(m.b, slow) - asf * x_u;
  r.c = cols(m.c, slow) - cols(m.c, fast) * x_s;
  r.d = m.d - cols(m.c, fast) * x_u;
  return r;
}

LtvModel residualise(const LtvModel& model, const ReductionPlan& plan) {
  LtvModel out;
  out.time_s = model.time_s;
  for (const auto& m : model.models) out.models.push_back(residualise(m, plan.slow, plan.fast));
  return out;
}

double frozen_relative_error(const StateSpace& full, const StateSpace& reduced, int input,
                             int output) {
  std::vector<double> w;
  for (int i = 0; i <= 500; ++i) w.push_back(std::pow(10.0, -2.0 + i / 100.0));
  for (const StateSpace* m : {&full, &reduced}) {
    if (m->nx() == 0) continue;
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(m->a, false).eigenvalues();
    for (const auto& l : ev)
      if (std::abs(l.imag()) > 1e-2) w.push_back(std::abs(l.imag()));
  }
  double err = 0.0, ref = 0.0;
  for (double x : w) {
    const std::complex<double> gf = full.response({0.0, x})(output, input);
    const std::complex<double> gr = reduced.response({0.0, x})(output, input);
    err = std::max(err, std::abs(gf - gr));
    ref = std::max(ref, std::abs(gf));
  }
  return ref > 0.0 ? err / ref : 0.0;
}

LtvModel error_system(const LtvModel& full, const LtvModel& reduced) {
  HALE_DEMAND(full.time_s == reduced.time_s, "same grid");
  LtvModel e;
  e.time_s = full.time_s;
  for (std::size_t k = 0; k < full.models.size(); ++k) {
    const StateSpace& f = full.models[k];
    const StateSpace& r = reduced.models[k];
    StateSpace s;
    const int nf = f.nx(), nr = r.nx();
    s.a = Eigen::MatrixXd::Zero(nf + nr, nf + nr);
    s.a.topLeftCorner(nf, nf) = f.a;
    s.a.bottomRightCorner(nr, nr) = r.a;
    s.b = Eigen::MatrixXd(nf + nr, f.nu());
    s.b << f.b, r.b;
    s.c = Eigen::MatrixXd(f.ny(), nf + nr);
    s.c << f.c, -r.c;
    s.d = f.d - r.d;
    for (const auto& n : f.state_names) s.state_names.push_back("full." + n);
    for (const auto& n : r.state_names) s.state_names.push_back("reduced." + n);
    s.input_names = f.input_names;
    s.output_names = f.output_names;
    e.models.push_back(std::move(s));
  }
  return e;
}

ReductionError reduction_error(const GainEnvelope& full, const GainEnvelope& error) {
  ReductionError out;
  if (!full.ok || !error.ok) {
    out.ok = false;
    out.reason = !full.ok ? full.reason : error.reason;
    return out;
  }
  out.error_envelope = error.max_gain;
  out.error_final = error.final_gain;
  out.full_envelope = full.max_gain;
  out.full_final = full.final_gain;
  out.relative_final = full.final_gain > 0.0 ? error.final_gain / full.final_gain : 0.0;
  return out;
}

}  // namespace hale::linearize
