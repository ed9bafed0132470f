#include "worstcase/takeoff_search.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/interpolation.hpp"
#include "models/gust.hpp"
#include "models/wind_series.hpp"
#include "sim/scenario_cache.hpp"
#include "worstcase/ascent.hpp"

namespace hale::worstcase {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

Overrides run_overrides(const TakeoffSearchSettings& s, const Realisation& r) {
  Overrides o = s.model_overrides;
  o.push_back({"scenario.wind.enabled", "true"});
  o.push_back({"scenario.sensors.noise", "false"});
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    o.push_back({s.parameters[i].key, exact_text(r.parameters[i])});
  return o;
}

// The wind's direction as load_gust reads it: a word for the vertical, else the vector.
std::string direction_word(const Eigen::Vector3d& d) {
  if (d == Eigen::Vector3d::UnitZ()) return "down";
  if (d == -Eigen::Vector3d::UnitZ()) return "up";
  return "";
}

models::WindSeries series_of(const TakeoffSearchSettings& s, const Realisation& r) {
  std::vector<Eigen::Vector3d> w;
  for (Eigen::Index i = 0; i < r.wind.size(); ++i) w.push_back(r.wind(i) * s.wind_direction_e);
  return {r.node_times_s, w, "worst-case search"};
}

// The shared state of one search: the scenario cache, the nominal run and the reference commands
// of the elevator disk per parameter set.
class Search {
 public:
  explicit Search(const TakeoffSearchSettings& s) : s_(s), cache_(s.scenario_file) {
    Realisation nominal;
    for (const auto& p : s.parameters) nominal.parameters.push_back(p.nominal);
    sim::Scenario sc = cache_.load(run_overrides(s_, nominal));
    sc.wind.enabled = false;
    const sim::SimulationResult r = sim::simulate(sc);
    ++simulations_;
    if (r.status != sim::RunStatus::kOk)
      throw InputError(s.scenario_file, "nominal run", sim::to_string(r.status),
                       "a nominal takeoff that ends ok: " + r.reason);
    nominal_veas_mps_ = sc.veas_mps;
    const Eigen::VectorXd h = r.column("altitude_m");
    nominal_h_ = std::vector<double>(h.data(), h.data() + h.size());
  }

  [[nodiscard]] double nominal_final() const { return nominal_h_.back(); }
  [[nodiscard]] double nominal_veas() const { return nominal_veas_mps_; }
  [[nodiscard]] int simulations() const { return simulations_; }

  sim::Scenario scenario_for(const Realisation& r) {
    sim::Scenario sc = cache_.load(run_overrides(s_, r));
    sc.wind.turbulence.reset();
    sc.wind.series.reset();
    sc.wind.series_file.clear();
    sc.wind.gust.reset();
    if (r.gust) {
      models::GustParams g;
      g.gradient_m = r.gradient_m;
      g.amplitude_mps = models::gust_amplitude_for_energy(r.energy_m3ps2, r.gradient_m);
      g.start_time_s = r.start_s;
      g.direction_e = s_.wind_direction_e * r.sign;
      sc.wind.gust = g;
    } else {
      sc.wind.series = series_of(s_, r);
    }
    if (r.delta.value != 0.0) {
      sim::ElevatorDisk d;
      d.kind = r.delta.all_pass ? sim::DiskDeltaKind::kAllPass : sim::DiskDeltaKind::kStatic;
      d.value = r.delta.value;
      d.pole_radps = r.delta.pole_radps;
      d.reference_command_rad = reference(r.parameters, sc);
      sc.elevator_disk = d;
    }
    return sc;
  }

  Evaluation evaluate(const Realisation& r, double push) {
    const sim::SimulationResult res = sim::simulate(scenario_for(r), {true, false});
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++simulations_;
    }
    Evaluation e;
    e.status = sim::to_string(res.status);
    e.reason = res.reason;
    const Eigen::VectorXd t = res.column("time_s");
    const Eigen::VectorXd h = res.column("altitude_m");
    if (h.size() == 0) {
      e.objective = -1e300;
      return e;
    }
    e.final_altitude_m = h(h.size() - 1);
    e.deviation_m = e.final_altitude_m - nominal_h_.back();
    e.objective = push * e.deviation_m;
    if (s_.objective == SearchObjective::kEnvelopeRatio) {
      e.objective = -1e300;
      for (Eigen::Index i = 0; i < h.size() && static_cast<std::size_t>(i) < nominal_h_.size();
           ++i) {
        if (t(i) <= s_.t0_s) continue;
        const double env = envelope_at(t(i));
        if (!(env > 0.0)) continue;
        const double ratio = push * (h(i) - nominal_h_[static_cast<std::size_t>(i)]) / env;
        if (ratio > e.objective) {
          e.objective = ratio;
          e.peak_time_s = t(i);
        }
      }
      e.peak_ratio = std::abs(e.objective);
    }
    return e;
  }

  // Evaluates a batch in parallel; references of new parameter sets first (one run each).
  std::vector<Evaluation> evaluate_all(const std::vector<Realisation>& batch, double push) {
    for (const auto& r : batch)
      if (r.delta.value != 0.0 && !has_reference(r.parameters))
        (void)reference(r.parameters, cache_.load(run_overrides(s_, r)));
    std::vector<Evaluation> out(batch.size());
    std::vector<Eigen::VectorXd> index(batch.size(), Eigen::VectorXd::Zero(1));
    for (std::size_t i = 0; i < batch.size(); ++i) index[i](0) = static_cast<double>(i);
    (void)evaluate_batch(
        [&](const Eigen::VectorXd& i) {
          const auto k = static_cast<std::size_t>(i(0));
          out[k] = evaluate(batch[k], push);
          return 0.0;
        },
        index, s_.threads);
    return out;
  }

 private:
  double envelope_at(double t) const {
    const auto& ts = s_.envelope_times_s;
    if (ts.empty()) return 0.0;
    if (ts.size() == 1) return s_.envelope_m.front();
    return interpolate(s_.envelope_m, locate_clamped(ts, t));  // held outside
  }

  bool has_reference(const std::vector<double>& params) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return references_.count(params) > 0;
  }

  std::shared_ptr<const std::vector<double>> reference(const std::vector<double>& params,
                                                       const sim::Scenario& sc) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto it = references_.find(params);
      if (it != references_.end()) return it->second;
    }
    auto ref = std::make_shared<const std::vector<double>>(sim::nominal_elevator_commands(sc));
    const std::lock_guard<std::mutex> lock(mutex_);
    ++simulations_;
    return references_.emplace(params, ref).first->second;
  }

  const TakeoffSearchSettings& s_;
  sim::ScenarioCache cache_;
  std::vector<double> nominal_h_;
  double nominal_veas_mps_ = 0.0;
  std::map<std::vector<double>, std::shared_ptr<const std::vector<double>>> references_;
  std::mutex mutex_;
  int simulations_ = 0;
};

// Compass coordinates: [Delta value, log10 pole (all-pass), parameters...].
struct Coordinates {
  bool all_pass = false;
  std::size_t n_params = 0;
  Eigen::VectorXd lower, upper;
};

Coordinates coordinates_for(const TakeoffSearchSettings& s, bool all_pass) {
  Coordinates c;
  c.all_pass = all_pass;
  c.n_params = s.parameters.size();
  const Eigen::Index n = (all_pass ? 2 : 1) + static_cast<Eigen::Index>(c.n_params);
  c.lower.resize(n);
  c.upper.resize(n);
  c.lower(0) = -s.b;
  c.upper(0) = s.b;
  if (all_pass) {
    c.lower(1) = -1.0;  // a from 0.1 to 100 rad/s
    c.upper(1) = 2.0;
  }
  for (std::size_t i = 0; i < c.n_params; ++i) {
    const auto k = static_cast<Eigen::Index>(i) + (all_pass ? 2 : 1);
    c.lower(k) = s.parameters[i].lo;
    c.upper(k) = s.parameters[i].hi;
  }
  return c;
}

Eigen::VectorXd to_coordinates(const Coordinates& c, const Realisation& r) {
  Eigen::VectorXd p(c.lower.size());
  p(0) = r.delta.value;
  if (c.all_pass) p(1) = std::log10(r.delta.pole_radps);
  for (std::size_t i = 0; i < c.n_params; ++i)
    p(static_cast<Eigen::Index>(i) + (c.all_pass ? 2 : 1)) = r.parameters[i];
  return p;
}

Realisation from_coordinates(const Coordinates& c, const Realisation& base,
                             const Eigen::VectorXd& p) {
  Realisation r = base;
  r.delta.all_pass = c.all_pass;
  r.delta.value = p(0);
  if (c.all_pass) r.delta.pole_radps = std::pow(10.0, p(1));
  for (std::size_t i = 0; i < c.n_params; ++i)
    r.parameters[i] = p(static_cast<Eigen::Index>(i) + (c.all_pass ? 2 : 1));
  return r;
}

std::string line_of(const std::string& step, const SearchCandidate& c, int sims,
                    Clock::time_point t0) {
  std::ostringstream l;
  l << step << ": dh(T) = " << c.evaluation.deviation_m << " m (" << c.realisation.delta.describe()
    << "; " << sims << " runs, " << std::chrono::duration<double>(Clock::now() - t0).count()
    << " s)";
  return l.str();
}

}  // namespace

std::string exact_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

TakeoffSearchResult search_takeoff(const TakeoffSearchSettings& s) {
  const auto t_start = Clock::now();
  if (!(s.b >= 0.0 && s.b < 1.0))
    throw InputError("worst-case search", "b", exact_text(s.b), "a disk bound in [0, 1)");
  if (!(s.disturbance_norm > 0.0))
    throw InputError("worst-case search", "disturbance_norm", exact_text(s.disturbance_norm),
                     "a norm > 0");
  Search search(s);
  TakeoffSearchResult out;
  out.nominal_final_altitude_m = search.nominal_final();
  const WindBasis basis(s.t0_s, s.tf_s, s.nodes);
  const double radius = s.disturbance_norm;

  Realisation base;
  base.node_times_s = basis.times_s();
  for (const auto& p : s.parameters) base.parameters.push_back(p.nominal);

  // 1. Warm starts: every given wind, both signs, with every given Delta (and Delta = 0).
  std::vector<Realisation> starts;
  std::vector<DiskDelta> deltas = s.warm_deltas;
  if (deltas.empty()) deltas.push_back({});
  for (const auto& w : s.warm_winds) {
    const Eigen::VectorXd c = basis.project(w);
    if (!(basis.l2_norm(c) > 0.0)) continue;
    for (const double sign : {1.0, -1.0})
      for (const auto& d : deltas) {
        Realisation r = base;
        r.wind = basis.to_sphere(sign * c, radius);
        r.delta = d;
        starts.push_back(r);
      }
  }
  if (starts.empty()) {  // no warm wind: a constant wind of each sign
    for (const double sign : {1.0, -1.0}) {
      Realisation r = base;
      r.wind = basis.to_sphere(Eigen::VectorXd::Constant(basis.size(), sign), radius);
      r.delta = deltas.front();
      starts.push_back(r);
    }
  }
  // The warm starts are compared by |dh(T)|: each is then pushed in its own direction.
  std::vector<Evaluation> first = search.evaluate_all(starts, 1.0);
  std::size_t k_best = 0;
  double best_abs = -1.0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double v = s.objective == SearchObjective::kEnvelopeRatio
                         ? first[i].peak_ratio
                         : std::abs(first[i].deviation_m);
    if (v > best_abs) {
      best_abs = v;
      k_best = i;
    }
  }
  // Push towards the sign of its deviation (for the envelope: re-evaluated with that push).
  const double push = first[k_best].deviation_m < 0.0 ? -1.0 : 1.0;
  SearchCandidate cur{starts[k_best], search.evaluate_all({starts[k_best]}, push)[0]};
  out.log.push_back(line_of("warm start (" + std::to_string(starts.size()) + " candidates)", cur,
                            search.simulations(), t_start));

  const BatchObjective wind_objective = [&](const std::vector<Eigen::VectorXd>& winds) {
    std::vector<Realisation> batch(winds.size(), cur.realisation);
    for (std::size_t i = 0; i < winds.size(); ++i) batch[i].wind = winds[i];
    const auto ev = search.evaluate_all(batch, push);
    std::vector<double> v;
    for (const auto& e : ev) v.push_back(e.objective);
    return v;
  };
  AscentOptions ao;
  ao.max_iterations = s.ascent_iterations;
  for (int round = 0; round < s.rounds; ++round) {
    // 2. The wind, on the sphere.
    const AscentResult a = sphere_ascent(wind_objective, basis, radius, cur.realisation.wind,
                                         cur.evaluation.objective, ao);
    cur.realisation.wind = a.point;
    cur.evaluation = search.evaluate_all({cur.realisation}, push)[0];
    out.log.push_back(line_of("wind ascent " + std::to_string(round + 1) + " (" +
                                  std::to_string(a.iterations) + " iterations)",
                              cur, search.simulations(), t_start));
    // 3. Delta and the parameters, the wind held.
    if (s.b == 0.0 && s.parameters.empty()) break;
    const Coordinates co = coordinates_for(s, cur.realisation.delta.all_pass);
    const BatchObjective p_objective = [&](const std::vector<Eigen::VectorXd>& ps) {
      std::vector<Realisation> batch;
      for (const auto& p : ps) batch.push_back(from_coordinates(co, cur.realisation, p));
      const auto ev = search.evaluate_all(batch, push);
      std::vector<double> v;
      for (const auto& e : ev) v.push_back(e.objective);
      return v;
    };
    const AscentResult c =
        compass_ascent(p_objective, co.lower, co.upper, to_coordinates(co, cur.realisation),
                       cur.evaluation.objective, {});
    cur.realisation = from_coordinates(co, cur.realisation, c.point);
    cur.evaluation = search.evaluate_all({cur.realisation}, push)[0];
    out.log.push_back(line_of("Delta and parameters " + std::to_string(round + 1), cur,
                              search.simulations(), t_start));
  }
  out.best_series = cur;
  out.wind_l2_norm = basis.l2_norm(cur.realisation.wind);

  // 4. The 1-cos family at the campaign's energy, with the Delta and parameters found.
  double v_low = search.nominal_veas();
  for (const auto& p : s.parameters)
    if (p.key == "scenario.initial.veas_mps") v_low = std::min(v_low, p.lo);
  out.gust_energy_m3ps2 =
      std::min(s.gust_energy_m3ps2, s.disturbance_norm * s.disturbance_norm * v_low);
  if (s.one_minus_cosine && s.gust_grid >= 2) {
    std::vector<Realisation> grid;
    // Starts over the first 80 % of the horizon; a gust cut off at T has a smaller norm.
    for (int i = 0; i < s.gust_grid; ++i)
      for (int j = 0; j < s.gust_grid; ++j)
        for (const double sign : {1.0, -1.0}) {
          Realisation r = cur.realisation;
          r.gust = true;
          r.energy_m3ps2 = out.gust_energy_m3ps2;
          r.wind.resize(0);
          r.gradient_m =
              s.gradient_min_m + (s.gradient_max_m - s.gradient_min_m) * i / (s.gust_grid - 1);
          r.start_s = s.t0_s + (s.tf_s - s.t0_s) * 0.8 * j / (s.gust_grid - 1);
          r.sign = sign;
          grid.push_back(r);
        }
    const std::vector<Evaluation> ev = search.evaluate_all(grid, push);
    std::size_t g = 0;
    for (std::size_t i = 1; i < ev.size(); ++i)
      if (ev[i].objective > ev[g].objective) g = i;
    SearchCandidate gust{grid[g], ev[g]};
    const Eigen::Vector2d lower(s.gradient_min_m, s.t0_s), upper(s.gradient_max_m, s.tf_s - 0.5);
    const BatchObjective g_objective = [&](const std::vector<Eigen::VectorXd>& ps) {
      std::vector<Realisation> batch(ps.size(), gust.realisation);
      for (std::size_t i = 0; i < ps.size(); ++i) {
        batch[i].gradient_m = ps[i](0);
        batch[i].start_s = ps[i](1);
      }
      const auto e = search.evaluate_all(batch, push);
      std::vector<double> v;
      for (const auto& x : e) v.push_back(x.objective);
      return v;
    };
    CompassOptions gc;
    gc.initial_step = 0.5 / (s.gust_grid - 1);
    const AscentResult r =
        compass_ascent(g_objective, lower, upper,
                       Eigen::Vector2d(gust.realisation.gradient_m, gust.realisation.start_s),
                       gust.evaluation.objective, gc);
    gust.realisation.gradient_m = r.point(0);
    gust.realisation.start_s = r.point(1);
    gust.evaluation = search.evaluate_all({gust.realisation}, push)[0];
    out.log.push_back(
        line_of("1-cos family (" + std::to_string(grid.size()) + " gusts + refinement)", gust,
                search.simulations(), t_start));
    out.best_gust = gust;
  }
  out.best = out.best_series;
  if (out.best_gust && out.best_gust->evaluation.objective > out.best.evaluation.objective)
    out.best = *out.best_gust;
  out.simulations = search.simulations();
  out.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  return out;
}

std::string replay_command(const TakeoffSearchSettings& s, const Realisation& r,
                           const std::string& dir) {
  std::ostringstream c;
  c << "hale sim --scenario " << dir << "/scenario.yaml --out " << dir << "/replay";
  for (const auto& o : run_overrides(s, r))
    if (o.path.rfind("scenario.", 0) != 0) c << " --set " << o.path << "=" << o.value;
  return c.str();
}

void write_realisation(const TakeoffSearchSettings& s, const TakeoffSearchResult& result,
                       const SearchCandidate& cand, const std::string& dir) {
  fs::create_directories(dir);
  const Realisation& r = cand.realisation;
  YAML::Node root = load_yaml_file(s.scenario_file);
  apply_overrides(root, overrides_with_prefix(run_overrides(s, r), "scenario"), s.scenario_file);
  const YamlMap top(root, s.scenario_file);
  root["aircraft"] = fs::absolute(top.file_path("aircraft")).string();
  if (top.text("fcs") != "none") root["fcs"] = fs::absolute(top.file_path("fcs")).string();
  YAML::Node wind;
  wind["enabled"] = true;
  if (r.gust) {
    YAML::Node g;
    g["gradient_m"] = exact_text(r.gradient_m);
    g["energy_m3ps2"] = exact_text(r.energy_m3ps2);
    g["start_s"] = exact_text(r.start_s);
    const std::string word = direction_word(s.wind_direction_e);
    if (!word.empty()) {
      g["direction"] = word;
    } else {
      for (int i = 0; i < 3; ++i) g["direction"].push_back(exact_text(s.wind_direction_e(i)));
    }
    g["sign"] = exact_text(r.sign);
    wind["gust"] = g;
  } else {
    models::write_wind_series(dir + "/wind.csv", series_of(s, r));
    wind["series"] = "wind.csv";
  }
  root["wind"] = wind;
  if (r.delta.value != 0.0) {
    YAML::Node d;
    d["kind"] = r.delta.all_pass ? "all_pass" : "static";
    d["value"] = exact_text(r.delta.value);
    if (r.delta.all_pass) d["pole_radps"] = exact_text(r.delta.pole_radps);
    root["elevator_disk"] = d;
  }
  std::ostringstream yaml;
  yaml << "# The worst realisation found by hale worst-case; replay: " << replay_command(s, r, dir)
       << "\n"
       << root << "\n";
  write_text_file(dir + "/scenario.yaml", yaml.str());
  nlohmann::json j;
  j["kind"] = r.gust ? "one_minus_cosine" : "wind_series";
  j["deviation_m"] = cand.evaluation.deviation_m;
  j["objective"] = cand.evaluation.objective;
  j["status"] = cand.evaluation.status;
  j["reason"] = cand.evaluation.reason;
  j["nominal_final_altitude_m"] = result.nominal_final_altitude_m;
  j["final_altitude_m"] = cand.evaluation.final_altitude_m;
  j["delta"] = {{"kind", r.delta.all_pass ? "all_pass" : "static"},
                {"value", r.delta.value},
                {"pole_radps",
                 r.delta.all_pass ? nlohmann::json(r.delta.pole_radps) : nlohmann::json(nullptr)},
                {"describe", r.delta.describe()}};
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    j["parameters"][s.parameters[i].key] = r.parameters[i];
  if (r.gust)
    j["gust"] = {{"gradient_m", r.gradient_m},
                 {"energy_m3ps2", r.energy_m3ps2},
                 {"start_s", r.start_s},
                 {"sign", r.sign}};
  j["replay"] = replay_command(s, r, dir);
  write_text_file(dir + "/realisation.json", j.dump(2) + "\n");
}

}  // namespace hale::worstcase
