// The study's claims (checked every time, docs/study.md) and report.md.
#include <Eigen/Core>
#include <sundials/sundials_config.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "cli/study/study_steps.hpp"
#include "common/csv.hpp"
#include "common/interpolation.hpp"

namespace hale::study {
namespace {
using nlohmann::json;

// Bounds are bisected to 1e-4 relative (iqc::BisectionOptions::rel_tol): a smaller decrease
// with b is within the resolution of the computed values, not a failure of monotonicity.
constexpr double kMonotoneTolerance = 1e-4;

json claim(const std::string& name, const std::string& statement, bool holds,
           const std::string& detail) {
  return {{"name", name}, {"statement", statement}, {"holds", holds}, {"detail", detail}};
}

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string num(const std::optional<double>& v, int digits = 4) {
  return v ? num(*v, digits) : std::string("-");
}

std::string num(const json& v, int digits = 4) {
  if (v.is_null()) return "-";
  if (v.is_number()) return num(v.get<double>(), digits);
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// The intervals of the cover's grid where neighbouring bounds still differ by more than the
// tolerance, for the report.
std::string unresolved_text(const TrajectoryCover& cover) {
  std::string out;
  for (const UnresolvedInterval& u : cover.unresolved_intervals)
    out += (out.empty() ? ": " : "; ") + num(100.0 * u.difference, 3) + " % between " +
           num(u.from, 5) + " and " + num(u.to, 5) + ", as narrow as the grid may split";
  return out.empty() ? " within the grid's limit of points" : out;
}

// Markdown table cells: a '|' of |dh| would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

// The envelope of Fig. 9b: zero at release, the bound of horizon T at release + T, linear in
// between (as the paper draws it), held after the last horizon.
double envelope_at(double release_s, const std::vector<BoundRecord>& records, double t) {
  double t_prev = release_s;
  double b_prev = 0.0;
  for (const BoundRecord& r : records) {
    if (!r.feasible) return std::numeric_limits<double>::infinity();
    const double tk = r.final_time_s;
    const double bk = r.bound_m.value_or(std::nan(""));
    if (t <= tk) return b_prev + (bk - b_prev) * (t - t_prev) / (tk - t_prev);
    t_prev = tk;
    b_prev = bk;
  }
  return b_prev;
}

// Linear interpolation of (x, y) at xi, held outside.
double interpolate(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double xi) {
  if (x.size() == 1) return y(0);
  const std::span<const double> xs(x.data(), static_cast<std::size_t>(x.size()));
  const std::span<const double> ys(y.data(), static_cast<std::size_t>(y.size()));
  return hale::interpolate(ys, locate_clamped(xs, xi));
}

// Every lower bound against the upper bound that covers the same set: the search about the nominal
// trajectory against the IQC bound at its b, the search that also varies the covered dispersion
// against the covering envelope at T. Where a lower bound exceeds its upper bound, the detail says
// whether the linear analysis model itself reaches it (its own worst case) or only the nonlinear
// aircraft does.
json lower_bounds_claim(const StudyResults& done) {
  const std::string s =
      "every nonlinear lower bound (a trajectory found by the worst-case search) is at most the "
      "IQC bound that covers the same set";
  if (!done.lower_bounds || !done.lower_bounds->enabled)
    return claim("lower_below_upper", s, false, "not checked: no worst-case search");
  const LowerBoundsResult& lb = *done.lower_bounds;
  bool holds = true;
  std::string detail;
  std::string beyond;
  for (const SandwichRow& r : lb.rows) {
    const double b = r.b;
    if (!r.upper_m || !r.nonlinear_lower_m) continue;
    const double up = *r.upper_m, nl = *r.nonlinear_lower_m, lin = r.linear_lower_m;
    detail += (detail.empty() ? "" : "; ") + std::string("b = ") + num(b) + ": " + num(nl, 5) +
              " <= " + num(up, 5) + " m";
    if (nl > up || lin > up * (1.0 + 1e-6)) {
      holds = false;
      beyond +=
          " At b = " + num(b) + " the search found |dh(T)| = " + num(nl, 5) + " m (" +
          r.nonlinear_status + ", " + r.nonlinear_kind + ", " + r.nonlinear_delta + "), " +
          num(100.0 * (nl - up) / up, 3) + " % beyond the IQC bound " + num(up, 5) +
          " m; the analysis model's own worst case over the Delta family is " + num(lin, 5) +
          " m, so " +
          (lin > up
               ? std::string(
                     "the IQC bound does not cover even its own linear model (an engine failure)")
               : "the nonlinear aircraft goes " + num(100.0 * (nl - lin) / lin, 3) +
                     " % beyond what its linear analysis model reaches: the LTV model (reduced, "
                     "about the nominal "
                     "trajectory, with the continuous law) does not cover it there") +
          ".";
    }
  }
  for (const auto& [name, v] : lb.varied) {
    if (!v.covered_envelope_at_end_m || !v.covered) continue;
    const double up = *v.covered_envelope_at_end_m, nl = v.lower_m;
    std::string varied;
    for (const ParameterWorst& q : v.parameters) varied += (varied.empty() ? "" : ", ") + q.key;
    detail += "; with " + varied + " varied: " + num(nl, 5) + " <= " + num(up, 5) +
              " m (the covering envelope at T)";
    if (nl > up) {
      holds = false;
      beyond += " With " + varied + " varied the search found |dh(T)| = " + num(nl, 5) +
                " m beyond the covering envelope " + num(up, 5) + " m at T.";
    }
  }
  return claim("lower_below_upper", s, holds,
               holds ? detail : "FINDING:" + beyond + " (" + detail + ")");
}

}  // namespace

json check_claims(const StudyConfig& c, const StudyResults& done, const std::string& study_dir) {
  json claims = json::array();
  const bool have_mc = done.montecarlo && done.montecarlo->ok && done.montecarlo->summary;
  const bool have_bound = done.bounds && done.bounds->design_covered.feasible;

  // 1. Every Monte-Carlo |dh(t_end)| is at most the covered bound at the design margin.
  {
    const std::string s = "every Monte-Carlo |dh(t_end)| is at most the covered IQC bound at b = " +
                          num(c.design_bound) + " (the disk and the campaign's derivative factors)";
    if (!have_mc || !have_bound) {
      claims.push_back(
          claim("mc_within_bound", s, false, "not checked: the campaign or the bound is missing"));
    } else {
      const CampaignSummary& sum = *done.montecarlo->summary;
      const double worst = std::max(std::abs(sum.end_min), std::abs(sum.end_max));
      const double bound = done.bounds->design_covered.bound_m.value_or(std::nan(""));
      const long failed = sum.runs - sum.ok;
      const bool holds = worst <= bound && failed == 0;
      claims.push_back(claim("mc_within_bound", s, holds,
                             "largest |dh(t_end)| " + num(worst) + " m against " + num(bound) +
                                 " m; " + std::to_string(failed) + " runs failed"));
    }
  }
  // 2. Every Monte-Carlo dh(t) lies inside the envelope (with the trajectory cover if the study
  // has one: the largest bound about the trajectories plus the trajectory term).
  {
    const std::string s =
        "every Monte-Carlo dh(t) lies inside the envelope of the bounds over horizons";
    const std::optional<HorizonsResult>& hz = done.horizons;
    const TrajectoryCover* cover = hz && hz->cover ? &*hz->cover : nullptr;
    const bool covered = cover != nullptr && cover->dispersed;
    if (!have_mc || !hz) {
      claims.push_back(claim("mc_within_envelope", s, false,
                             "not checked: the campaign or the horizons are missing"));
    } else if (covered && !cover->ok) {
      claims.push_back(claim("mc_within_envelope", s, false,
                             "not checked: the trajectory cover failed (" + cover->reason + ")"));
    } else {
      const CsvTable env = read_csv(study_dir + "/6-montecarlo/envelope.csv");
      const Eigen::VectorXd t = env.col("time_s", "envelope.csv");
      const Eigen::VectorXd lo = env.col("dev_altitude_m_min", "envelope.csv");
      const Eigen::VectorXd hi = env.col("dev_altitude_m_max", "envelope.csv");
      const double release = hz->release_s;
      Eigen::VectorXd term_t, term;
      if (covered) {
        const CsvTable tt = read_csv(study_dir + "/4-horizons/trajectory_term.csv");
        term_t = tt.col("time_s", "trajectory_term.csv");
        term = tt.col("max_abs_dev_altitude_m", "trajectory_term.csv");
      }
      const auto envelope = [&](double time) {
        if (!covered) return envelope_at(release, hz->records, time);
        return envelope_at(release, cover->records, time) + interpolate(term_t, term, time);
      };
      double worst_ratio = 0.0, worst_t = release, worst_dev = 0.0;
      double nominal_ratio = 0.0, nominal_t = release;  // the nominal envelope alone
      bool holds = true;
      for (Eigen::Index i = 0; i < t.size(); ++i) {
        if (t(i) <= release) continue;
        const double dev = std::max(std::abs(lo(i)), std::abs(hi(i)));
        const double e = envelope(t(i));
        const double ratio = e > 0.0 ? dev / e : (dev > 0.0 ? INFINITY : 0.0);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_t = t(i);
          worst_dev = dev;
        }
        const double en = envelope_at(release, hz->records, t(i));
        const double rn = en > 0.0 ? dev / en : (dev > 0.0 ? INFINITY : 0.0);
        if (rn > nominal_ratio) {
          nominal_ratio = rn;
          nominal_t = t(i);
        }
        if (dev > e) holds = false;
      }
      std::string detail = "largest |dh(t)| / envelope(t) = " + num(worst_ratio) +
                           " at t = " + num(worst_t) + " s (|dh| " + num(worst_dev) +
                           " m, envelope " + num(envelope(worst_t)) + " m)";
      if (covered) {
        detail += "; the envelope covers " + cover->key + " in [" + num(cover->low) + ", " +
                  num(cover->high) + "]; the nominal envelope alone: largest ratio " +
                  num(nominal_ratio) + " at t = " + num(nominal_t) + " s";
      }
      claims.push_back(claim("mc_within_envelope", s, holds, detail));
    }
  }
  // 3. The worst-case replay is within the tolerance of the linear bound at a small b.
  {
    const std::string s =
        "the worst-case wind replayed in the nonlinear simulation gives |dh(T)| within " +
        num(100.0 * c.replay_tolerance) + " % of the linear bound at b = " + num(c.replay_bound);
    if (!done.worst_case || !done.worst_case->feasible) {
      claims.push_back(claim("replay_close_to_bound", s, false, "not checked: no worst-case wind"));
    } else {
      const WorstCaseResult& w = *done.worst_case;
      const double dev = w.down.deviation_m;
      const double bound = w.bound_m.value_or(std::nan(""));
      const double rel = std::abs(std::abs(dev) - bound) / bound;
      claims.push_back(claim("replay_close_to_bound", s, rel <= c.replay_tolerance,
                             "replayed dh(T) " + num(dev) + " m against " + num(bound) + " m (" +
                                 num(100.0 * rel, 3) + " %)"));
    }
  }
  // 4. The bound is non-decreasing in b.
  {
    const std::string s = "the bound is non-decreasing in b";
    if (!done.bounds) {
      claims.push_back(claim("bound_monotone_in_b", s, false, "not checked: no sweep"));
    } else {
      bool holds = true;
      std::string detail =
          "non-decreasing over every feasible b computed (the sweep and the design b)";
      double prev = -1.0;
      double prev_b = 0.0;
      std::vector<BoundRecord> points = done.bounds->sweep;
      points.push_back(done.bounds->design);
      std::stable_sort(points.begin(), points.end(),
                       [](const BoundRecord& a, const BoundRecord& b) { return a.b < b.b; });
      for (const BoundRecord& r : points) {
        if (!r.feasible) continue;
        const double v = r.bound_m.value_or(std::nan(""));
        if (prev >= 0.0 && v < prev * (1.0 - kMonotoneTolerance)) {
          holds = false;
          detail = "bound " + num(v, 6) + " m at b = " + num(r.b) + " below " + num(prev, 6) +
                   " m at b = " + num(prev_b);
        }
        prev = std::max(prev, v);
        prev_b = r.b;
      }
      claims.push_back(claim("bound_monotone_in_b", s, holds, detail));
    }
  }
  // 5. No trajectory found beyond the bound that covers it (lower <= upper).
  if (c.lower_bounds) claims.push_back(lower_bounds_claim(done));
  return claims;
}

void write_report(const StudyConfig& c, const StudyResults& done, const json& claims,
                  const std::string& study_dir) {
  std::ostringstream r;
  const json& p = c.paper;
  const auto paper = [&](const char* key) {
    return p.contains(key) ? num(p[key]) : std::string("-");
  };
  r << "# Takeoff study: " << c.name << "\n\n";
  bool all = true;
  for (const json& cl : claims) all = all && cl["holds"].get<bool>();
  r << (all ? "**All claims hold.**" : "**A CLAIM FAILS** (see Claims).") << "\n\n";
  r << "Study file `" << c.file << "`, scenario `" << c.scenario_file << "`, campaign `"
    << c.campaign_file << "`.\n\n";
  if (!c.model_overrides.empty()) {
    r << "Model overrides in every step:";
    for (const auto& o : c.model_overrides) r << " `" << o.path << "=" << o.value << "`";
    r << ".\n\n";
  }

  r << "## Results beside the reference paper\n\n| quantity | paper | this study "
       "|\n|---|---|---|\n";
  const std::optional<NominalResult>& nominal = done.nominal;
  const std::optional<BoundsResult>& bounds = done.bounds;
  const std::optional<WorstCaseResult>& worst = done.worst_case;
  const std::optional<MonteCarloResult>& mc = done.montecarlo;
  const CampaignSummary* summary = mc && mc->summary ? &*mc->summary : nullptr;
  r << "| nominal altitude at the end [m] | about 7 | "
    << (nominal ? num(nominal->final_altitude_m) : std::string("-")) << " |\n";
  r << "| design bound b | " << paper("design_bound") << " | " << num(c.design_bound) << " ("
    << num(disk_gain_margin_db(c.design_bound), 3) << " dB, "
    << num(disk_phase_margin_deg(c.design_bound), 3) << " deg) |\n";
  if (bounds) {
    r << "| bound at the design b, the paper's set (wind and disk) [m] | "
      << paper("design_bound_m") << " | " << num(bounds->design.bound_m) << " |\n";
    const BoundRecord& cov = bounds->design_covered;
    const BoundRecord& disk = bounds->design;
    std::string diff;
    if (cov.feasible && disk.feasible)
      diff = " (" +
             num(100.0 * (cov.bound_m.value_or(std::nan("")) / disk.bound_m.value_or(std::nan("")) -
                          1.0),
                 3) +
             " % above)";
    r << "| bound at the design b, covered (wind, disk and the derivative factors) [m] | - | "
      << num(cov.bound_m) << diff << " |\n";
    const PaperWindScaling& pw = bounds->paper_wind_scaling;
    r << "| bound with the paper's wind scaling (norm " << num(pw.norm) << ") [m] | "
      << paper("design_bound_m") << " | " << num(pw.bound_m) << " (covered "
      << num(pw.covered_bound_m) << ") |\n";
  }
  const bool edge_found = bounds && bounds->first_infeasible_b;
  r << "| largest feasible b | " << paper("largest_feasible_bound") << " | "
    << (edge_found || !bounds ? "" : "at least ")
    << num(bounds ? bounds->largest_feasible_b : std::nullopt)
    << (bounds && bounds->largest_feasible_gain_margin_db
            ? " (" + num(bounds->largest_feasible_gain_margin_db, 3) + " dB, " +
                  num(bounds->largest_feasible_phase_margin_deg, 3) + " deg)"
            : std::string())
    << " |\n";
  r << "| first b whose bound reaches the ground | " << paper("impact_bound") << " ("
    << (p.contains("impact_margins") ? num(p["impact_margins"]) : "-") << ") | "
    << (bounds && !bounds->impact_b ? "none up to b = " + num(bounds->sweep.back().b)
                                    : num(bounds ? bounds->impact_b : std::nullopt))
    << (bounds && bounds->impact_gain_margin_db
            ? " (" + num(bounds->impact_gain_margin_db, 3) + " dB, " +
                  num(bounds->impact_phase_margin_deg, 3) + " deg" +
                  (bounds->impact_by_infeasibility ? "; no feasible bound beyond it" : "") + ")"
            : std::string())
    << " |\n";
  r << "| clearance at the end (altitude - ground clearance) [m] | - | "
    << (bounds ? num(bounds->clearance_m) : std::string("-")) << " |\n";
  if (worst) {
    r << "| bound at b = " << num(c.replay_bound) << " [m] | " << paper("small_bound_m") << " | "
      << num(worst->bound_m) << " |\n";
    if (worst->feasible) {  // the replays
      r << "| worst-case wind replayed, dh(T) [m] | "
        << (p.contains("replay_deviation_m") ? "-" + num(p["replay_deviation_m"]) : "-") << " | "
        << num(worst->down.deviation_m) << " (opposite sign: "
        << num(worst->replays[0].deviation_m == worst->down.deviation_m
                   ? worst->replays[1].deviation_m
                   : worst->replays[0].deviation_m)
        << ") |\n";
    }
  }
  if (summary != nullptr) {
    r << "| Monte-Carlo runs (ok) | 1000 | " << summary->runs << " (" << summary->ok << ") |\n";
    r << "| Monte-Carlo dh(t_end) min / median / max [m] | - | " << num(summary->end_min) << " / "
      << num(summary->end_median) << " / " << num(summary->end_max) << " |\n";
  }
  r << "| runtime: one bound | " << paper("bound_runtime") << " | "
    << (bounds ? num(bounds->design.seconds, 3) + " s" : "-") << " |\n";
  r << "| runtime: sweep over b | " << paper("sweep_runtime") << " | "
    << (bounds ? num(bounds->seconds, 3) + " s" : "-") << " |\n";
  r << "| runtime: Monte-Carlo | " << paper("monte_carlo_runtime") << " | "
    << (mc ? num(mc->seconds, 3) + " s" : "-") << " |\n";
  const std::pair<const char*, const char*> steps[] = {
      {kNominalStep, "timeseries.csv, summary.json"},
      {kLinearizeStep, "plant.mat, analysis.mat, problem.yaml, summary.json"},
      {kBoundsStep, "sweep.csv, step.json"},
      {kHorizonsStep,
       "horizons.csv, horizons_cover.csv, trajectory_term.csv, trajectory_<value>/, step.json"},
      {kWorstCaseStep, "wind_plus.csv, wind_minus.csv, replay_plus/, replay_minus/"},
      {kMonteCarloStep, "records.csv, records.jsonl, cdf.csv, envelope.csv, summary.json"},
      {kLowerBoundsStep,
       "lower_bounds.csv, worst-design/, worst-covered_dispersion/, worst-all_parameters/"}};
  double total = 0.0;
  for (const auto& [name, outputs] : steps) total += done.seconds(name).value_or(0.0);
  r << "| runtime: whole chain | " << paper("chain_runtime") << " | " << num(total, 3)
    << " s |\n\n";

  if (bounds) {
    std::string factors;
    for (const std::string& k : bounds->covered_parameters)
      factors += (factors.empty() ? "" : ", ") + std::string("`") + k + "`";
    r << "What each bound covers: the paper's bound, every wind of L2 norm up to the campaign's "
         "most energetic gust "
         "and every LTI disk perturbation Delta at the elevator with ||Delta|| <= b, about the "
         "nominal trajectory with "
         "the nominal aerodynamic derivatives; the covered bound, the same and every constant "
         "factor of the campaign's "
         "range on "
      << (factors.empty() ? std::string("(no derivative factor is dispersed)") : factors)
      << " (static real blocks), so it holds for every Monte-Carlo run's derivatives. The bound "
         "with the paper's wind "
         "scaling is gamma times the Eq. 17 energy used as the wind's norm, as the paper scales "
         "its input "
         "(docs/study.md). The envelope's bounds are "
      << (done.horizons && done.horizons->set == "covered"
              ? "the covered set's about every trajectory of its grid, plus the trajectory term"
              : "the paper's set about every trajectory of its grid; the derivative factors "
                "enter it only through the trajectory term")
      << ".\n\n";
  }
  r << "## Claims\n\n| claim | holds | detail |\n|---|---|---|\n";
  for (const json& cl : claims) {
    r << "| " << cell(cl["statement"].get<std::string>()) << " | "
      << (cl["holds"].get<bool>() ? "yes" : "**NO**") << " | "
      << cell(cl["detail"].get<std::string>()) << " |\n";
  }

  r << "\n## Steps\n\n| step | seconds | outputs |\n|---|---|---|\n";
  for (const auto& [name, outputs] : steps) {
    const std::optional<double> seconds = done.seconds(name);
    r << "| " << name << " | " << (seconds ? num(*seconds, 3) : "not run") << " | " << outputs
      << " |\n";
  }

  if (done.horizons) {
    const HorizonsResult& hz = *done.horizons;
    const std::string& set = hz.set;
    const std::string set_text =
        set == "covered" ? "the covered set: the disk and the dispersed derivative factors"
                         : "the disk alone, the paper's set";
    r << "\n## Bounds over horizons (b = " << num(hz.b) << ", " << set_text
      << ")\n\n| T after release [s] | bound [m] |\n|---|---|\n";
    for (const BoundRecord& h : hz.records)
      r << "| " << num(h.horizon_s) << " | " << num(h.bound_m) << " |\n";
    if (hz.cover && hz.cover->dispersed && hz.cover->ok) {
      const TrajectoryCover& cover = *hz.cover;
      const std::string& key = cover.key;
      std::string grid;
      for (const double v : cover.grid) grid += (grid.empty() ? "" : ", ") + num(v, 5);
      r << "\nThe envelope covering the campaign's `" << key << "` in [" << num(cover.low) << ", "
        << num(cover.high) << "]: the largest bound ("
        << (set == "covered" ? "the covered set" : "the paper's set")
        << ") about the trajectories of the grid " << key << " = " << grid
        << ", plus the largest nonlinear trajectory difference over that range and the corners of "
           "the derivative "
           "factors' box ("
        << num(cover.term.max_m) << " m at most, " << num(cover.term.max_nominal_factors_m)
        << " m with the nominal factors; `4-horizons/trajectory_term.csv`). The grid was refined "
           "until the bounds "
           "about neighbouring trajectories differ by less than "
        << num(100.0 * cover.tolerance, 3) << " % at every horizon; the largest difference is "
        << num(100.0 * cover.largest_neighbour_difference, 3) << " %"
        << (cover.tolerance_met ? ""
                                : " (**the tolerance was not met**" + unresolved_text(cover) + ")")
        << ". At the grid values the cover is a guarantee (of the linear analysis); between them "
           "it rests on that "
           "tolerance: the bound of a trajectory between two grid values is taken to lie within it "
           "of theirs. Each grid trajectory's bounds are first those of a neighbouring "
           "trajectory's "
           "multipliers at the same horizon, verified about it (a few Riccati solves each); at "
           "every horizon the largest is then optimised until the largest is an optimised one "
           "(marked *), so the largest bound is what optimising every trajectory would give.\n\n"
        << "| T after release [s] |";
      for (const CoveredTrajectory& t : cover.trajectories) r << " " << num(t.value, 5) << " [m] |";
      r << " largest [m] |\n|---|";
      for (std::size_t i = 0; i <= cover.trajectories.size(); ++i) r << "---|";
      r << "\n";
      for (std::size_t i = 0; i < cover.records.size(); ++i) {
        r << "| " << num(cover.records[i].horizon_s) << " |";
        for (const CoveredTrajectory& t : cover.trajectories)
          r << " " << num(t.bounds_m[i]) << (t.records[i].optimised ? "*" : "") << " |";
        r << " " << num(cover.records[i].bound_m) << " |\n";
      }
    }
  }
  if (bounds) {
    r << "\n## Sweep over b (Fig. 7)\n\n| b | gain / phase margin | feasible | bound [m] | seconds "
         "|\n|---|---|---|---|---|\n";
    for (const BoundRecord& s : bounds->sweep) {
      r << "| " << num(s.b) << " | " << num(s.gain_margin_db, 3) << " dB / "
        << num(s.phase_margin_deg, 3) << " deg | " << (s.feasible ? "yes" : "no") << " | "
        << num(s.bound_m) << " | " << num(s.seconds, 3) << " |\n";
    }
  }
  if (done.lower_bounds && done.lower_bounds->enabled) {
    const LowerBoundsResult& lb = *done.lower_bounds;
    r << "\n## Lower and upper bounds (the worst-case search)\n\n"
         "|dh(T)| of a real trajectory (nonlinear lower bound), of the analysis model's worst case "
         "over the Delta "
         "family (linear lower bound), the IQC upper bound and the Monte-Carlo worst, about the "
         "nominal trajectory; "
         "gap = (upper - lower) / upper with the larger lower bound (docs/worstcase.md).\n\n"
         "| b | IQC upper [m] | linear lower [m] | nonlinear lower [m] | Monte-Carlo worst [m] | "
         "gap | worst found |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const SandwichRow& row : lb.rows) {
      r << "| " << num(row.b) << " | " << num(row.upper_m, 5) << " | " << num(row.linear_lower_m, 5)
        << " | " << num(row.nonlinear_lower_m, 5) << " | " << num(row.mc_worst_m, 4) << " | "
        << (row.gap ? num(100.0 * *row.gap, 3) + " %" : std::string("-")) << " | "
        << cell(row.nonlinear_kind + ", " + row.nonlinear_delta) << " |\n";
    }
    {  // the searches that vary the campaign's parameters too
      r << "\nAt the design b with the campaign's parameters varied as well (started from the "
           "worst above):\n\n"
           "| search | parameters (worst) | nonlinear lower [m] | covered by "
           "|\n|---|---|---|---|\n";
      for (const auto& [name, v] : lb.varied) {
        std::string params;
        for (const ParameterWorst& q : v.parameters)
          params += (params.empty() ? "" : ", ") + q.key + " = " + num(q.worst, 5) + " in [" +
                    num(q.low) + ", " + num(q.high) + "]";
        r << "| " << name << " | " << cell(params) << " | " << num(v.lower_m, 5) << " | "
          << (v.covered
                  ? "the covering envelope at T, " + num(v.covered_envelope_at_end_m, 5) + " m"
                  : std::string("no bound yet (the envelope's set does not cover every "
                                "parameter varied)"))
          << " |\n";
      }
    }
    r << "\nReplay the design b's worst: `" << lb.design_replay << "`.\n";
  }
  r << "\n## Figures\n\n![Fig. 7](figures/fig7_bound_vs_b.png)\n![Fig. "
       "8](figures/fig8_worst_case_replay.png)\n"
       "![Fig. 9a](figures/fig9a_cdf.png)\n![Fig. 9b](figures/fig9b_envelope.png)\n";
  r << "\n## Settings and versions\n\n- linearisation: order " << c.order << " (" << c.reduction
    << " reduction), grid " << c.grid_s << " s\n"
    << "- IQC: design b " << c.design_bound << ", sweep from " << c.sweep.start << " in steps of "
    << c.sweep.step << " to " << c.sweep.stop << " (edge to " << c.sweep.resolution
    << "), horizons b " << c.horizon_bound << ", replay b " << c.replay_bound << "\n"
    << "- envelope cover: "
    << (c.trajectory_cover.empty()
            ? std::string("none (the nominal envelope alone)")
            : c.trajectory_cover + ", " + std::to_string(c.trajectory_samples) +
                  " values across its range for the trajectory term, grid tolerance " +
                  num(100.0 * c.trajectory_tolerance, 3) + " % (at most " +
                  std::to_string(c.trajectory_grid_points) + " trajectories)")
    << "\n- covered bound: "
    << (c.parameter_cover ? "the campaign's derivative factors as static real blocks"
                          : "off (the disk only)")
    << "\n"
    << "- Monte-Carlo: "
    << (summary != nullptr ? num(static_cast<double>(summary->runs)) : std::string("-"))
    << " runs, master seed "
    << (summary != nullptr ? std::to_string(summary->master_seed) : std::string("null"))
    << ", campaign `" << c.campaign_file << "`\n"
    << "- hale " << HALE_VERSION << ", Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION
    << "." << EIGEN_MINOR_VERSION << ", SUNDIALS " << SUNDIALS_VERSION << ", compiler "
    << __VERSION__ << "\n";
  write_text_file(study_dir + "/report.md", r.str());
}

}  // namespace hale::study
