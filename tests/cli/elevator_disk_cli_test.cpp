// hale sim with an elevator disk that is not a stable disk perturbation: exit code 2 and a message
// naming the key and the expectation, before anything is simulated or written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"

namespace hale::testing {
namespace {

// The shipped takeoff with an elevator disk, written where its aircraft and laws are found
// (overrides never create keys, so the map must be in the file).
std::string takeoff_with_disk(const std::string& dir) {
  std::ifstream in(std::string(HALE_SOURCE_DIR) + "/data/scenarios/takeoff.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string data = std::string(HALE_SOURCE_DIR) + "/data/hale/";
  for (auto at = yaml.find("../hale/"); at != std::string::npos; at = yaml.find("../hale/", at))
    yaml.replace(at, 8, data);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/takeoff_disk.yaml";
  std::ofstream(path) << yaml << "\nelevator_disk: {kind: all_pass, value: 0.3, pole_radps: 2.0}\n";
  return path;
}

void expect_bad_disk(const std::string& set, std::initializer_list<const char*> fragments) {
  const std::string dir = temp_dir("elevator_disk");
  const std::string out = dir + "/out";
  const CliResult r =
      run_hale("sim --scenario " + takeoff_with_disk(dir) + " --set " + set + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << set << "\n" << r.output;
  for (const char* f : fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in: " << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/timeseries.csv")) << "nothing written";
}

TEST(ElevatorDiskCli, NormAtOrAboveOneExitsTwo) {
  expect_bad_disk("scenario.elevator_disk.value=1.0",
                  {"elevator_disk.value", "'1.0'", "|value| < 1"});
}

TEST(ElevatorDiskCli, UnstableDeltaExitsTwo) {
  expect_bad_disk("scenario.elevator_disk.pole_radps=-1",
                  {"elevator_disk.pole_radps", "pole_radps > 0"});
}

}  // namespace
}  // namespace hale::testing
