// Each class of bad input gives a message naming the file, the key and the expectation, exit
// code 2, and leaves no output behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "cli_runner.hpp"

namespace hale::testing {
namespace {

const std::string kScenario = "--scenario data/scenarios/trim-hold.yaml";

void expect_bad_input(const std::string& args, std::initializer_list<const char*> fragments) {
  const std::string out = temp_dir("bad");
  const CliResult r = run_hale(args + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const char* f : fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in: " << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/timeseries.csv")) << "nothing half-written";
}

// An output that cannot be written is bad input found before the computation: no verb loads,
// simulates or analyses first (each prints its progress line or result only after that).
TEST(BadInput, OutputPathsAreCheckedBeforeComputing) {
  const std::string dir = temp_dir("outputs");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/a-file";
  std::ofstream(file) << "x\n";
  const std::pair<std::string, std::string> cases[] = {
      {"sim " + kScenario + " --out ''", "hale sim: data"},
      {"sim " + kScenario + " --out " + file, "hale sim: data"},
      {"linearize --scenario data/scenarios/takeoff.yaml --out " + file, "states:"},
      {"iqc --problem data/iqc/example_ltv20.yaml --worst-case-out " + dir + "/missing/w.csv",
       "bound "},
      {"iqc --problem data/iqc/example_ltv20.yaml --worst-case-out " + dir, "bound "},
      {"mc --campaign data/campaigns/takeoff.yaml --dry-run --out " + file, "sampled table"},
      {"study --out " + file, "[1/"},
      {"worst-case --problem data/iqc/example_ltv20.yaml --out " + file, "IQC upper"},
  };
  for (const auto& [args, progress] : cases) {
    const CliResult r = run_hale(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find(progress), std::string::npos)
        << "computed before failing: " << args << "\n"
        << r.output;
    EXPECT_TRUE(r.output.find("--out") != std::string::npos ||
                r.output.find("--worst-case-out") != std::string::npos)
        << args << "\n"
        << r.output;
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(file));
}

TEST(BadInput, UnreadableScenarioFile) {
  expect_bad_input("sim --scenario data/scenarios/no-such-file.yaml",
                   {"no-such-file.yaml", "cannot open"});
}

TEST(BadInput, UnknownOverrideKeyIsNamed) {
  expect_bad_input("sim " + kScenario + " --set aircraft.mass.weight_kg=1",
                   {"aircraft.yaml", "mass.weight_kg"});
  expect_bad_input("sim " + kScenario + " --set wing.chord=1", {"wing.chord", "scenario."});
}

TEST(BadInput, NonPositiveMassAndChord) {
  expect_bad_input("sim " + kScenario +
                       " --set 'aircraft.mass={mass_kg: -5, cg_m: [0, 0, 0], inertia_kgm2: {ixx: "
                       "1, iyy: 1, izz: 1}}'",
                   {"mass.mass_kg", "-5", "> 0"});
  expect_bad_input("sim " + kScenario + " --set aircraft.surfaces.0.stations.1.chord_m=0",
                   {"surfaces.0.stations.1.chord_m", "> 0"});
}

TEST(BadInput, InertiaNotPositiveDefinite) {
  expect_bad_input("sim " + kScenario +
                       " --set 'aircraft.mass={mass_kg: 136, cg_m: [0, 0, 0], inertia_kgm2: {ixx: "
                       "1, iyy: 1, izz: 1, ixz: 5}}'",
                   {"inertia", "positive definite"});
}

TEST(BadInput, MistypedValue) {
  expect_bad_input("sim " + kScenario + " --set scenario.initial.veas_mps=fast",
                   {"initial.veas_mps", "fast", "number"});
}

TEST(BadInput, NonMonotonicPolarTable) {
  const std::string dir = temp_dir("polar");
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/bad.csv");
    f << "alpha_deg,cl,cd,cm\n-180,0,1,0\n0,0.5,0.01,0\n-10,0.3,0.01,0\n180,0,1,0\n";
  }
  expect_bad_input("sim " + kScenario + " --set aircraft.surfaces.0.airfoil=" + dir + "/bad.csv",
                   {"bad.csv", "alpha_deg", "increasing"});
}

// Boost accepts "nan" and "inf" for a number; no option means either, and each has a range.
TEST(BadInput, NumericOptionsOutsideTheirRangesAreRefused) {
  const std::string trim = "trim --aircraft data/hale/aircraft.yaml ";
  const std::string iqc = "iqc --problem data/iqc/example_ltv20.yaml ";
  const std::pair<std::string, std::string> cases[] = {
      {trim + "--veas nan", "--veas"},
      {trim + "--veas 10 --altitude -100", "--altitude"},
      {trim + "--veas 10 --gamma-deg inf", "--gamma-deg"},
      {iqc + "--bound inf", "--bound"},
      {iqc + "--sweep-bound nan:1:2", "--sweep-bound"},
      {iqc + "--sweep-bound 0:inf:1", "--sweep-bound"},
      {iqc + "--sweep-bound 0:1e-12:1", "at most 1000 points"},
      {"mc --campaign data/campaigns/takeoff.yaml --runs 2 --bound inf --out " + temp_dir("b"),
       "--bound"},
      {"linearize --scenario data/scenarios/takeoff.yaml --grid-s 1e-9 --out " + temp_dir("g"),
       "--grid-s"},
      {"margins --scenario data/scenarios/takeoff.yaml --extra-delay-s 50", "--extra-delay-s"},
      {"margins --scenario data/scenarios/takeoff.yaml --at 1e6", "--at"},
      {"worst-case --problem data/iqc/example_ltv20.yaml --bound -0.5 --out " + temp_dir("w"),
       "--bound"},
  };
  for (const auto& [args, option] : cases) {
    const CliResult r = run_hale(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << "\n" << r.output;
  }
}

// The laws protect their integrators against their own envelope: wider than the servo's, an
// integrator would wind up against a stop the laws do not know of.
TEST(BadInput, AnFcsEnvelopeWiderThanTheActuatorIsRefused) {
  expect_bad_input(
      "sim --scenario data/scenarios/takeoff.yaml --set fcs.surfaces.elevator.max_deg=30",
      {"fcs.yaml", "surfaces.elevator.max_deg", "'30'", "actuator"});
  expect_bad_input(
      "sim --scenario data/scenarios/takeoff.yaml --set fcs.surfaces.rudder.rate_max_degps=61",
      {"surfaces.rudder.rate_max_degps", "at most 60"});
}

// The shipped campaign copied with one line replaced (the data folders beside it).
std::string campaign_with(const std::string& name, const std::string& from, const std::string& to) {
  namespace fs = std::filesystem;
  const std::string root = temp_dir("campaign_" + name);
  fs::create_directories(root);
  for (const char* folder : {"campaigns", "scenarios", "hale"})
    fs::copy(std::string(HALE_SOURCE_DIR) + "/data/" + folder, root + "/" + folder,
             fs::copy_options::recursive);
  const std::string file = root + "/campaigns/takeoff.yaml";
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  std::ofstream(file) << text;
  return file;
}

// Campaign and study inputs that used to fail late, unclearly or not at all are refused when
// they load, naming the file and the key.
TEST(BadInput, CampaignAndStudyInputsAreCheckedWhenTheyLoad) {
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {"mc --campaign " + campaign_with("no_scenario", "scenario: ../scenarios/takeoff.yaml", "") +
           " --runs 2",
       {"takeoff.yaml", "'scenario'", "<missing>"}},
      {"mc --campaign " + campaign_with("channel", "channel: altitude_m", "channel: altitude_mm") +
           " --runs 2",
       {"deviation.channel", "altitude_mm", "altitude_m"}},
      {"mc --campaign data/campaigns/takeoff.yaml --runs 2000000000", {"--runs", "10000000"}},
      {"study --set iqc.trajectory_cover.key=scenario.initial.altitude_m",
       {"iqc.trajectory_cover.key", "scenario.initial.veas_mps"}},
      {"study --set 'iqc.horizons_s=[5, 1e5]'", {"iqc.horizons_s", "1e4"}},
      {"study --set iqc.bound_sweep.step=1e-4 --set iqc.bound_sweep.resolution=1e-5",
       {"iqc.bound_sweep.step", "at most 1000 analyses"}},
      {"study --set monte_carlo.runs=20000000", {"monte_carlo.runs"}},
  };
  for (const auto& [args, fragments] : cases) {
    const CliResult r = run_hale(args + " --out " + temp_dir("load_checks"));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("reference run"), std::string::npos) << "refused before any run";
    for (const auto& f : fragments)
      EXPECT_NE(r.output.find(f), std::string::npos) << args << ": no '" << f << "' in\n"
                                                     << r.output;
  }
}

TEST(BadInput, ACorruptStudyRecordIsNamedOnResume) {
  const std::string dir = temp_dir("corrupt_study");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/study.json") << "{\"state\": \"run";
  const CliResult r = run_hale("study --resume --out " + dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/study.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("written by hale study"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
}

TEST(BadInput, UnknownVerbAndMissingOption) {
  EXPECT_EQ(run_hale("fly").exit_code, 2);
  const CliResult r = run_hale("sim --out /tmp/x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("scenario"), std::string::npos) << r.output;
}

TEST(Cli, EveryVerbHasHelp) {
  for (const char* verb : {"sim", "trim", "modes", "version"}) {
    const CliResult r = run_hale(std::string(verb) + " --help");
    EXPECT_EQ(r.exit_code, 0) << verb;
    EXPECT_NE(r.output.find("usage: hale"), std::string::npos) << verb;
  }
}

}  // namespace
}  // namespace hale::testing
