// hale worst-case as a user runs it: bad input exits 2 naming the option, before any compute;
// the linear search alone on the shipped 20-state example gives a lower bound between the best
// static member and the IQC bound, with the gap computed from them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"

namespace hale::testing {
namespace {

TEST(WorstCaseCli, BadInputExits2NamingTheOption) {
  const std::string out = temp_dir("wc_bad");
  const std::string base = "worst-case --problem data/iqc/example_ltv20.yaml --out " + out;
  const std::pair<std::string, std::string> cases[] = {
      {" --bound 1.5", "--bound"},
      {" --objective fastest", "--objective"},
      {" --objective envelope", "--envelope"},
      {" --vary-parameters", "--vary-parameters"},
      {" --nodes 1", "--nodes"},
      {" --threads -2", "--threads"},
  };
  for (const auto& [args, option] : cases) {
    const CliResult r = run_hale(base + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out + "/summary.json")) << args;
  }
  // A problem whose disturbance is not a wind cannot drive the simulation.
  const CliResult w = run_hale(base + " --scenario data/scenarios/takeoff.yaml");
  EXPECT_EQ(w.exit_code, 2) << w.output;
  EXPECT_NE(w.output.find("wind"), std::string::npos) << w.output;
}

TEST(WorstCaseCli, LinearSearchLiesBelowTheIqcBound) {
  const std::string out = temp_dir("wc_linear");
  const CliResult r =
      run_hale("worst-case --problem data/iqc/example_ltv20.yaml --bound 0.3 --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const double upper = j["upper_m"], lower = j["linear_lower_m"],
               best_static = j["linear_best_static_m"];
  EXPECT_LE(lower, upper * (1.0 + 1e-6));
  EXPECT_GE(lower, best_static);
  EXPECT_GT(lower, 0.5 * upper);  // the example's bound is within a few per cent of its members
  EXPECT_NEAR(j["gap"].get<double>(), (upper - lower) / upper, 1e-12);
  EXPECT_TRUE(j["nonlinear_lower_m"].is_null());
}

}  // namespace
}  // namespace hale::testing
