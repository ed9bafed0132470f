// Control-law regression: an unchanged law passes against its gold standard, a changed gain is
// reported as a regression (exit 1), and a different time grid is bad input (exit 2); a run that
// ends early exits 4.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "changed_gain.hpp"
#include "cli_runner.hpp"
#include "common/yaml_access.hpp"

namespace hale::testing {
namespace {

const std::string kTakeoff =
    "--scenario data/scenarios/takeoff.yaml --set scenario.timeline.end_s=10";
const std::string kTolerance = "--tolerance data/baselines/takeoff-nominal/tolerance.yaml";

TEST(Regress, UnchangedLawPassesAndChangedGainIsReported) {
  const std::string base = temp_dir("regress_base"), same = temp_dir("regress_same"),
                    changed = temp_dir("regress_changed"), shorter = temp_dir("regress_short");
  ASSERT_EQ(run_hale("sim " + kTakeoff + " --out " + base).exit_code, 0);
  ASSERT_EQ(run_hale("sim " + kTakeoff + " --out " + same).exit_code, 0);
  ASSERT_EQ(run_hale("sim " + kTakeoff + " --set fcs.pitch.k_theta=" + changed_gain() + " --out " +
                     changed)
                .exit_code,
            0);
  const CliResult ok = run_hale("regress --baseline " + base + " --run " + same + " " + kTolerance);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("REGRESSION"), std::string::npos) << ok.output;
  const CliResult bad =
      run_hale("regress --baseline " + base + " --run " + changed + " " + kTolerance);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("REGRESSION"), std::string::npos) << bad.output;
  ASSERT_EQ(
      run_hale("sim " + kTakeoff + " --set scenario.timeline.end_s=8 --out " + shorter).exit_code,
      0);
  const CliResult grid =
      run_hale("regress --baseline " + base + " --run " + shorter + " " + kTolerance);
  EXPECT_EQ(grid.exit_code, 2) << grid.output;
  EXPECT_NE(grid.output.find("time grid"), std::string::npos) << grid.output;
}

// A run that does not reach its end time (here the airframe touches the ground) exits 4 with the
// status and reason on stderr, and still writes its outputs up to there.
TEST(Sim, RunThatEndsEarlyExitsNonZeroAndWritesItsOutputs) {
  const std::string out = temp_dir("sim_ground_contact");
  const CliResult r = run_hale(
      "sim --scenario data/scenarios/takeoff.yaml --set fcs.pitch.k_theta=40 --out " + out);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("ended with ground_contact"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out + "/timeseries.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.json"));
}

// The committed gold standard (data/baselines/takeoff-nominal, regenerated and reviewed after an
// intended change of the laws or the model) still describes the shipped takeoff.
TEST(Regress, ShippedTakeoffMatchesTheGoldStandard) {
  const std::string run = temp_dir("regress_shipped");
  ASSERT_EQ(run_hale("sim --scenario data/scenarios/takeoff.yaml --out " + run).exit_code, 0);
  const CliResult r =
      run_hale("regress --baseline data/baselines/takeoff-nominal --run " + run + " " + kTolerance);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace hale::testing
