// hale study end to end on a reduced study (fewer runs, a coarse sweep, five horizons): the claims
// are checked by the study itself and must hold; the figures' data files are checked here against
// truths independent of the step that wrote them (the Gramian value of the linearisation, the
// definition of an empirical CDF, the equality of two computations of the same bound).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"

namespace hale::testing {
namespace {
using nlohmann::json;

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// Rows of a CSV as numbers, header dropped.
std::vector<std::vector<double>> read_rows(const std::string& path,
                                           std::vector<std::string>* header = nullptr) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream s(line);
    std::string cell;
    std::vector<double> row;
    std::vector<std::string> names;
    while (std::getline(s, cell, ',')) {
      if (first)
        names.push_back(cell);
      else
        row.push_back(std::stod(cell));
    }
    if (first) {
      if (header != nullptr) *header = names;
      first = false;
    } else {
      rows.push_back(row);
    }
  }
  return rows;
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig + 1, 3) == "PNG" && std::filesystem::file_size(path) > 10000;
}

const std::string kReduced =
    " --set monte_carlo.runs=24 --set iqc.bound_sweep.start=0.001 --set iqc.bound_sweep.step=0.25"
    " --set iqc.bound_sweep.stop=0.51 --set 'iqc.horizons_s=[2, 4, 6, 8, 10]' --set "
    "lower_bounds.other_bounds=1"
    " --set lower_bounds.nodes=11 --set lower_bounds.iterations=1 --set lower_bounds.gust_grid=2 "
    "--quiet";

TEST(Study, ReducedStudyHoldsItsClaimsAndWritesConsistentFigureData) {
  const std::string dir = temp_dir("study");
  const std::string config = std::string(HALE_SOURCE_DIR) + "/data/studies/takeoff.yaml";
  const CliResult r = run_hale("study --config " + config + " --out " + dir + kReduced);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;

  // Every claim was checked; those of the paper hold. The lower-bound claim's verdict is what its
  // table says: every nonlinear lower bound at most the IQC bound at its b (a trajectory beyond it
  // is a finding the claim reports, docs/worstcase.md); the exit code is 0 exactly when all hold.
  const json claims = read_json(dir + "/claims.json");
  ASSERT_EQ(claims.size(), 5u);
  bool all = true;
  for (const json& c : claims) {
    all = all && c["holds"].get<bool>();
    if (c["name"] != "lower_below_upper") {
      EXPECT_TRUE(c["holds"].get<bool>()) << c.dump();
    }
  }
  EXPECT_EQ(r.exit_code, all ? 0 : 1) << r.output;
  {
    const auto rows = read_rows(
        dir + "/7-lower-bounds/lower_bounds.csv");  // b, upper, linear, nonlinear, mc, gap
    ASSERT_EQ(rows.size(), 2u);                     // the design b and one b of the sweep
    bool below = true;
    for (const auto& row : rows) {
      EXPECT_LE(row[2], row[1] * (1.0 + 1e-6))
          << "the IQC bound below the analysis model's own worst case, b = " << row[0];
      EXPECT_GT(row[3], 0.5 * row[1]) << "a search far below its bound, b = " << row[0];
      below = below && row[3] <= row[1];
      EXPECT_NEAR(row[5], (row[1] - std::max(row[2], row[3])) / row[1], 1e-12);
    }
    const auto lb = std::find_if(claims.begin(), claims.end(),
                                 [](const json& c) { return c["name"] == "lower_below_upper"; });
    ASSERT_NE(lb, claims.end());
    EXPECT_TRUE(below || !(*lb)["holds"].get<bool>()) << lb->dump();
  }
  // The envelope claim recomputed from the files it rests on: at every horizon time release + T,
  // every run's |dh| (envelope.csv, min and max over the runs) is at most the largest bound about
  // the three trajectories (horizons_cover.csv) plus the trajectory term at that time.
  const auto term = read_rows(dir + "/4-horizons/trajectory_term.csv");
  {
    const auto env = read_rows(dir + "/6-montecarlo/envelope.csv");
    const auto cover = read_rows(dir + "/4-horizons/horizons_cover.csv");
    ASSERT_EQ(cover.size(), 5u);
    int checked = 0;
    for (const auto& h : cover)
      for (const auto& e : env)
        if (std::abs(e[0] - h[1]) < 1e-9) {
          const auto row = std::find_if(term.begin(), term.end(), [&](const auto& q) {
            return std::abs(q[0] - e[0]) < 1e-9;
          });
          ASSERT_NE(row, term.end()) << "t = " << e[0];
          EXPECT_LE(std::max(std::abs(e[1]), std::abs(e[2])), h[4] + (*row)[1]) << "t = " << e[0];
          ++checked;
        }
    EXPECT_EQ(checked, 5);
  }
  // The trajectory term against two independent runs of hale sim (no wind, no noise) at the low
  // end of the campaign's take-off airspeed (9 m/s) and at the nominal: the term, a largest
  // |dh| over 21 airspeeds that include the ends, is at least their difference at every time.
  {
    const std::string low = temp_dir("study_v9"), nominal = temp_dir("study_v10");
    const std::string quiet =
        " --set scenario.wind.enabled=false --set scenario.sensors.noise=false";
    ASSERT_EQ(run_hale("sim --scenario data/scenarios/takeoff.yaml" + quiet +
                       " --set scenario.initial.veas_mps=9 --out " + low)
                  .exit_code,
              0);
    ASSERT_EQ(run_hale("sim --scenario data/scenarios/takeoff.yaml" + quiet + " --out " + nominal)
                  .exit_code,
              0);
    std::vector<std::string> head;
    const auto a = read_rows(low + "/timeseries.csv", &head);
    const auto b = read_rows(nominal + "/timeseries.csv");
    const auto col =
        static_cast<std::size_t>(std::find(head.begin(), head.end(), "altitude_m") - head.begin());
    ASSERT_LT(col, head.size());
    ASSERT_EQ(a.size(), term.size());
    double largest = 0.0;
    for (std::size_t i = 0; i < term.size(); ++i) {
      const double dh = a[i][col] - b[i][col];
      EXPECT_NEAR(term[i][2], dh, 1e-9) << "t = " << term[i][0];  // the low end's own column
      EXPECT_GE(term[i][1], std::abs(dh) - 1e-12) << "t = " << term[i][0];
      largest = std::max(largest, std::abs(dh));
    }
    EXPECT_GT(largest, 0.1);  // the airspeed changes the trajectory by decimetres
  }

  const json study = read_json(dir + "/study.json");
  const json& steps = study["steps"];
  const double norm = steps["2-linearize"]["disturbance_norm"];
  const double gramian = steps["2-linearize"]["nominal_gain"];
  // The study file's reduction method (linearize.reduction) is the one the linearisation used.
  const json lin_summary = read_json(dir + "/2-linearize/summary.json");
  EXPECT_EQ(lin_summary["reduction"]["method"], "groups");

  // The wind's set is the campaign's for every trajectory of the envelope's grid: the L2 norm of
  // its most energetic gust (1.2 m^3/s^2, data/campaigns/takeoff.yaml) met at its lowest take-off
  // airspeed, 9 m/s, a time-domain energy E / V (a 1-cos gust in space met at V). A problem made
  // about the trajectory at 9 m/s with the campaign dispersed about it would assume 8 m/s, about
  // the one at 11 m/s 10 m/s.
  EXPECT_NEAR(norm, std::sqrt(1.2 / 9.0), 1e-12);
  const json horizons = read_json(dir + "/4-horizons/step.json")["result"];
  const json& grid = horizons["cover"]["trajectories"];
  ASSERT_GE(grid.size(), 3u);
  int trajectory_problems = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/4-horizons")) {
    if (e.path().filename().string().rfind("trajectory_", 0) != 0 || !e.is_directory()) continue;
    std::ifstream in(e.path() / "problem.yaml");
    std::string line;
    double problem_norm = 0.0;
    while (std::getline(in, line))
      if (line.rfind("disturbance_norm:", 0) == 0) problem_norm = std::stod(line.substr(17));
    EXPECT_NEAR(problem_norm, norm, 1e-12) << e.path();
    ++trajectory_problems;
  }
  EXPECT_EQ(trajectory_problems + 1, static_cast<int>(grid.size()));  // the nominal's is step 2's
  // The envelope at each horizon is the largest bound over the grid, and that bound is an
  // optimised analysis's (the others may be a neighbour's multiplier, verified): so it equals the
  // envelope of optimised analyses of every trajectory. Every bound, optimised or not, is at least
  // its trajectory's nominal gain times the norm (the Gramian value: no wind set is smaller).
  const json& largest = horizons["cover"]["records"];
  for (std::size_t i = 0; i < largest.size(); ++i) {
    double top = 0.0;
    bool top_optimised = false;
    for (const json& t : grid) {
      const json& rec = t["records"][i];
      ASSERT_TRUE(rec["feasible"].get<bool>()) << rec.dump();
      const double bound = rec["bound_m"].get<double>();
      EXPECT_GE(bound, rec["nominal_gamma"].get<double>() * norm * (1.0 - 1e-6)) << rec.dump();
      if (bound > top) {
        top = bound;
        top_optimised = rec["optimised"].get<bool>();
      }
    }
    EXPECT_EQ(largest[i]["bound_m"].get<double>(), top) << "horizon " << i;
    EXPECT_TRUE(top_optimised) << "horizon " << i;
  }

  // Fig. 7 data: b = 0.001, 0.251, 0.501 and the stop 0.51, all feasible, bounds
  // non-decreasing, the smallest b at least the nominal Gramian bound and close to it.
  std::vector<std::string> head;
  const auto sweep = read_rows(dir + "/3-bounds/sweep.csv", &head);
  ASSERT_EQ(head.front(), "b");
  ASSERT_GE(sweep.size(), 3u);
  EXPECT_NEAR(sweep[0][0], 0.001, 1e-12);
  EXPECT_GE(sweep[0][4], gramian * norm * (1.0 - 1e-4));
  EXPECT_LE(sweep[0][4], gramian * norm * 1.01);
  for (std::size_t i = 1; i < sweep.size(); ++i) {
    EXPECT_EQ(sweep[i][2], 1.0);
    EXPECT_GE(sweep[i][4], sweep[i - 1][4] * (1.0 - 1e-4));
    // Disk margin equivalents of b: 20 log10((1+b)/(1-b)) dB and 2 atan(b).
    EXPECT_NEAR(sweep[i][5], 20.0 * std::log10((1 + sweep[i][0]) / (1 - sweep[i][0])), 1e-9);
    EXPECT_NEAR(sweep[i][6], 2.0 * std::atan(sweep[i][0]) * 180.0 / M_PI, 1e-9);
  }
  // Fig. 9b data: T = 10 s after release is the design problem itself, computed again.
  const auto hz = read_rows(dir + "/4-horizons/horizons.csv");
  ASSERT_EQ(hz.size(), 5u);
  EXPECT_LT(hz[0][4], hz[4][4]);
  // The envelope's set is the covered one (the study has parameter channels): its last horizon is
  // the covered design problem, its analysis started at that problem's optimum and polished.
  ASSERT_EQ(steps["4-horizons"]["set"], "covered");
  EXPECT_NEAR(hz[4][4], steps["3-bounds"]["design_covered"]["bound_m"].get<double>(),
              1e-3 * hz[4][4]);
  // Fig. 9a data: an empirical CDF of the 24 runs: k/n at the sorted values, the band around it.
  const auto cdf = read_rows(dir + "/6-montecarlo/cdf.csv");
  ASSERT_EQ(cdf.size(), 24u);
  for (std::size_t i = 0; i < cdf.size(); ++i) {
    EXPECT_NEAR(cdf[i][1], static_cast<double>(i + 1) / 24.0, 1e-12);
    if (i > 0) {
      EXPECT_GE(cdf[i][0], cdf[i - 1][0]);
    }
    EXPECT_LE(cdf[i][2], cdf[i][1]);
    EXPECT_GE(cdf[i][3], cdf[i][1]);
  }
  // Fig. 8 data: the replayed wind has the disturbance norm (trapezoidal quadrature).
  const int sign = steps["5-worst-case"]["down"]["sign"].get<double>() > 0 ? 1 : -1;
  const auto wind =
      read_rows(dir + "/5-worst-case/wind_" + std::string(sign > 0 ? "plus" : "minus") + ".csv");
  double energy = 0.0;
  for (std::size_t i = 1; i < wind.size(); ++i)
    energy += 0.5 * (wind[i][1] * wind[i][1] + wind[i - 1][1] * wind[i - 1][1]) *
              (wind[i][0] - wind[i - 1][0]);
  EXPECT_NEAR(std::sqrt(energy), norm, 2e-3 * norm);
  for (const char* f :
       {"fig7_bound_vs_b", "fig8_worst_case_replay", "fig9a_cdf", "fig9b_envelope"}) {
    EXPECT_TRUE(is_png(dir + "/figures/" + f + ".png")) << f;
    EXPECT_TRUE(std::filesystem::exists(dir + "/figures/" + f + ".svg")) << f;
  }
  std::ifstream report(dir + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(report)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(all ? "All claims hold" : "A CLAIM FAILS"), std::string::npos);
  EXPECT_NE(text.find("## Lower and upper bounds"), std::string::npos);

  // --resume keeps every finished step and reproduces the claims.
  const CliResult again =
      run_hale("study --config " + config + " --out " + dir + " --resume" + kReduced);
  ASSERT_EQ(again.exit_code, r.exit_code) << again.output;
  EXPECT_NE(again.output.find("[6/7] Monte-Carlo campaign: done before, kept"), std::string::npos)
      << again.output;
  EXPECT_EQ(read_json(dir + "/claims.json"), claims);
  // Without --resume an existing study is not overwritten; with other settings it is not resumed.
  EXPECT_EQ(run_hale("study --config " + config + " --out " + dir + kReduced).exit_code, 2);
  EXPECT_EQ(run_hale("study --config " + config + " --out " + dir + " --resume" + kReduced +
                     " --set monte_carlo.runs=25")
                .exit_code,
            2);
}

TEST(Study, BadStudyFileNamesTheKey) {
  const std::string dir = temp_dir("study_bad");
  const std::string config = std::string(HALE_SOURCE_DIR) + "/data/studies/takeoff.yaml";
  const CliResult r =
      run_hale("study --config " + config + " --out " + dir + " --set iqc.design_bound=1.5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("iqc.design_bound"), std::string::npos) << r.output;
  const CliResult h =
      run_hale("study --config " + config + " --out " + dir + " --set 'iqc.horizons_s=[5, 3]'");
  EXPECT_EQ(h.exit_code, 2) << h.output;
  EXPECT_NE(h.output.find("horizons_s"), std::string::npos) << h.output;
  const CliResult s = run_hale("study --config " + config + " --out " + dir +
                               " --set iqc.trajectory_cover.samples=1");
  EXPECT_EQ(s.exit_code, 2) << s.output;
  EXPECT_NE(s.output.find("iqc.trajectory_cover.samples"), std::string::npos) << s.output;
  const CliResult m =
      run_hale("study --config " + config + " --out " + dir + " --set linearize.reduction=modal");
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_NE(m.output.find("linearize.reduction"), std::string::npos) << m.output;

  // The envelope cannot cover a take-off airspeed drawn from an unbounded normal: bad input,
  // found before any step runs (no study.json written).
  std::ifstream shipped(std::string(HALE_SOURCE_DIR) + "/data/campaigns/takeoff.yaml");
  std::string text((std::istreambuf_iterator<char>(shipped)), std::istreambuf_iterator<char>());
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("scenario: ../scenarios/takeoff.yaml",
          "scenario: " + std::string(HALE_SOURCE_DIR) + "/data/scenarios/takeoff.yaml");
  replace("distribution: uniform\n    reference: offset\n    min: -1.0\n    max: 1.0",
          "distribution: normal\n    reference: offset\n    mean: 0.0\n    sigma: 0.3");
  const std::string normal_dir = temp_dir("study_normal");
  std::filesystem::create_directories(normal_dir);
  std::ofstream(normal_dir + "/campaign.yaml") << text;
  const CliResult n = run_hale("study --config " + config + " --out " + normal_dir +
                               "/out --set campaign=" + normal_dir + "/campaign.yaml");
  EXPECT_EQ(n.exit_code, 2) << n.output;
  EXPECT_NE(n.output.find("iqc.trajectory_cover.key"), std::string::npos) << n.output;
  EXPECT_NE(n.output.find("unbounded normal"), std::string::npos) << n.output;
  EXPECT_FALSE(std::filesystem::exists(normal_dir + "/out/study.json"));
}

}  // namespace
}  // namespace hale::testing
