// hale regress on whole studies: a study rerun with another thread count passes against its
// baseline (the study is deterministic, so every quantity is equal); a study of a changed law
// (the shipped attitude gain times 1.1) is reported as a regression, and every line it flags
// really is beyond its tolerance; a run folder that is not a study, or a tolerance file with an
// unknown key, is bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "changed_gain.hpp"
#include "cli_runner.hpp"
#include "common/yaml_access.hpp"

namespace hale::testing {
namespace {

// A small study: 16 runs, a two-point sweep, two horizons about three trajectories (the nominal
// and the ends of the airspeed range), no lower bounds (their regression is not compared;
// tests/cli/study_test.cpp runs them and the refined airspeed grid).
const std::string kSmall =
    " --config data/studies/takeoff.yaml --set monte_carlo.runs=16 --set iqc.bound_sweep.step=0.5"
    " --set iqc.bound_sweep.stop=0.51 --set 'iqc.horizons_s=[5, 10]'"
    " --set iqc.trajectory_cover.grid_points=3 --set lower_bounds.enabled=false --quiet";

// The study exits 1 if a claim fails; the comparison needs only a finished study.
void run_study(const std::string& dir, const std::string& extra) {
  const CliResult r = run_hale("study" + kSmall + extra + " --out " + dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  ASSERT_TRUE(std::ifstream(dir + "/study.json").good()) << r.output;
}

TEST(StudyRegress, RerunPassesAndChangedLawIsReported) {
  const std::string base = temp_dir("sreg_base"), rerun = temp_dir("sreg_rerun"),
                    changed = temp_dir("sreg_changed");
  run_study(base, " --threads 2");
  run_study(rerun, " --threads 1 --no-figures");
  run_study(changed, " --threads 2 --no-figures --set fcs.pitch.k_theta=" + changed_gain());

  const CliResult same = run_hale("regress --baseline " + base + " --run " + rerun);
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_EQ(same.output.find("REGRESSION"), std::string::npos) << same.output;
  EXPECT_NE(same.output.find("bound at the design b"), std::string::npos) << same.output;
  EXPECT_NE(same.output.find("Monte-Carlo dh(t_end) quantile 0.5"), std::string::npos)
      << same.output;

  // Grid points equal to the rounding of start + k step are the same points (another
  // floating-point evaluation order moves b by an ulp); a grid that really differs is not
  // comparable.
  for (const double shift : {1e-16, 1e-6}) {
    const std::string moved = temp_dir(shift < 1e-9 ? "sreg_ulp" : "sreg_moved");
    std::filesystem::create_directories(moved);
    std::ifstream in(rerun + "/study.json");
    nlohmann::json j = nlohmann::json::parse(in);
    for (auto& point : j["steps"]["3-bounds"]["sweep"])
      point["b"] = point["b"].get<double>() * (1.0 + shift) + shift;
    std::ofstream(moved + "/study.json") << j.dump(2);
    std::filesystem::copy_file(rerun + "/claims.json", moved + "/claims.json",
                               std::filesystem::copy_options::overwrite_existing);
    const CliResult r = run_hale("regress --baseline " + base + " --run " + moved);
    EXPECT_EQ(r.exit_code, shift < 1e-9 ? 0 : 2) << shift << ": " << r.output;
  }

  const CliResult diff = run_hale("regress --baseline " + base + " --run " + changed);
  EXPECT_EQ(diff.exit_code, 1) << diff.output;
  int flagged = 0;
  std::istringstream lines(diff.output);
  std::string line;
  while (std::getline(lines, line)) {
    const auto at = line.find("REGRESSION");
    if (at == std::string::npos) continue;
    ++flagged;
    // quantity (56 columns), baseline, run, allowed.
    std::istringstream numbers(line.substr(56, at - 56));
    double b = 0, r = 0, allowed = 0;
    ASSERT_TRUE(numbers >> b >> r >> allowed) << line;
    EXPECT_GT(std::abs(r - b), allowed) << line;
  }
  EXPECT_GT(flagged, 0) << diff.output;

  // worse_only: an improvement beyond the tolerance passes, a deterioration still fails.
  const std::string tol = temp_dir("sreg_worse_only");
  std::filesystem::create_directories(tol);
  std::ofstream(tol + "/t.yaml") << "study: {worse_only: true}\n";
  const CliResult lenient = run_hale("regress --baseline " + base + " --run " + changed +
                                     " --tolerance " + tol + "/t.yaml");
  EXPECT_EQ(lenient.output.find("REGRESSION (better)"), std::string::npos) << lenient.output;
  std::istringstream lenient_lines(lenient.output);
  while (std::getline(lenient_lines, line)) {  // what fails leniently fails strictly too
    if (line.find("REGRESSION") != std::string::npos) {
      EXPECT_NE(diff.output.find(line), std::string::npos) << line;
    }
  }
}

TEST(StudyRegress, BadInputExitsWithTwo) {
  const std::string base = temp_dir("sreg_bad_base"), tol = temp_dir("sreg_bad_tol");
  run_study(base, " --threads 2 --no-figures --set monte_carlo.runs=4");
  const CliResult not_study =
      run_hale("regress --baseline " + base + " --run data/baselines/takeoff-nominal");
  EXPECT_EQ(not_study.exit_code, 2) << not_study.output;
  EXPECT_NE(not_study.output.find("study.json"), std::string::npos) << not_study.output;
  std::filesystem::create_directories(tol);
  std::ofstream(tol + "/t.yaml") << "study:\n  bound_relativ: 0.01\n";
  const CliResult typo =
      run_hale("regress --baseline " + base + " --run " + base + " --tolerance " + tol + "/t.yaml");
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_NE(typo.output.find("bound_relativ"), std::string::npos) << typo.output;
}

}  // namespace
}  // namespace hale::testing
