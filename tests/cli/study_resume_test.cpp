// hale study --resume must not keep steps computed with other data: the study's fingerprint covers
// the study file, the campaign file and every file the scenario and the campaign's runs read, so
// after a change of any of them --resume exits with 2 naming the file. The study runs on a copy of
// the shipped data; a throttle closed by an override makes its nominal takeoff glide to the ground
// (at 13 s; the run is lengthened to 30 s so that it does whatever the data), so the study stops
// after its first step: the cheapest study with a step record, under a second.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"

namespace hale::testing {
namespace {
namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// `text` with its only occurrence of `from` replaced by `to` (empty if `from` is not there once).
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) return "";
  return text.substr(0, at) + to + text.substr(at + from.size());
}

struct DataEdit {
  std::string file;  // relative to the data folder
  std::string from, to;
};

TEST(StudyResume, ADataFileChangedAfterAStepIsRefusedNamingIt) {
  const std::string dir = temp_dir("study_resume");
  fs::create_directories(dir);
  fs::copy(std::string(HALE_SOURCE_DIR) + "/data", dir + "/data", fs::copy_options::recursive);
  const std::string study =
      "study --config " + dir + "/data/studies/takeoff.yaml --out " + dir +
      "/out --no-figures --quiet --threads 1" +
      " --set scenario.timeline.throttle.target=0.0 --set scenario.timeline.end_s=30";
  const CliResult first = run_hale(study);
  ASSERT_EQ(first.exit_code, 1) << first.output;
  ASSERT_NE(first.output.find("study stopped: 1-nominal failed: ground contact"), std::string::npos)
      << first.output;
  ASSERT_TRUE(fs::exists(dir + "/out/1-nominal/step.json"));

  // study.json lists the data files, relative to the study file's folder.
  const std::string marker = read_text(dir + "/out/study.json");
  for (const char* listed :
       {"takeoff.yaml", "../campaigns/takeoff.yaml", "../scenarios/takeoff.yaml",
        "../hale/fcs.yaml", "../hale/aircraft.yaml", "../hale/propeller.csv",
        "../hale/airfoils/hale-wing.csv", "../hale/structure.yaml"})
    EXPECT_NE(marker.find(std::string("\"") + listed + "\""), std::string::npos)
        << listed << " is not listed in study.json";

  const std::vector<DataEdit> edits = {
      {"hale/fcs.yaml", "k_theta: 1.15 ", "k_theta: 1.2 "},
      {"hale/aircraft.yaml", "stiffness_factor: 1.0", "stiffness_factor: 1.1"},
      {"hale/airfoils/hale-wing.csv", "-180.000,0.000000,0.011000,", "-180.000,0.000000,0.011001,"},
      {"campaigns/takeoff.yaml", "master_seed: 20250611", "master_seed: 20250612"},
      {"studies/takeoff.yaml", "replay_tolerance: 0.15", "replay_tolerance: 0.2"},
  };
  for (const DataEdit& edit : edits) {
    const std::string path = dir + "/data/" + edit.file;
    const std::string original = read_text(path);
    const std::string edited = replaced(original, edit.from, edit.to);
    ASSERT_FALSE(edited.empty()) << edit.file << " has no single '" << edit.from << "'";
    write_text(path, edited);
    const CliResult r = run_hale(study + " --resume");
    write_text(path, original);
    EXPECT_EQ(r.exit_code, 2) << edit.file << ": " << r.output;
    EXPECT_NE(r.output.find(path + " changed since the study was started"), std::string::npos)
        << edit.file << ": " << r.output;
    EXPECT_EQ(r.output.find("[1/7]"), std::string::npos) << edit.file << ": " << r.output;
  }

  // Other settings without a changed file: still refused, as another fingerprint.
  const CliResult settings = run_hale(study + " --resume --set claims.replay_tolerance=0.2");
  EXPECT_EQ(settings.exit_code, 2) << settings.output;
  EXPECT_NE(settings.output.find("same study file and settings"), std::string::npos)
      << settings.output;

  // The data as they were: the step's record is accepted, but a failed step is not finished
  // work, so it runs again and stops the study again; the steps after it never run on it.
  const CliResult again = run_hale(study + " --resume");
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("[1/7] nominal takeoff: failed before, run again"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("study stopped: 1-nominal failed: ground contact"), std::string::npos)
      << again.output;
  EXPECT_EQ(again.output.find("[2/7]"), std::string::npos) << again.output;
}

}  // namespace
}  // namespace hale::testing
