// A resume must never mix two models: the campaign's fingerprint covers every data file its runs
// read (mc::record_data_files: each document after the overrides, each polar, propeller table,
// wind series and structure file), the journal's header lists them with their digests, and a
// --resume after any of them changed is refused with exit 2 naming the file. First the mechanism
// with the synthetic takeoff and one recorded file; then `hale mc` (and `hale-mpi`, whose
// fingerprint must be the same) on a copy of the shipped data.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "common/error.hpp"
#include "common/input_file.hpp"
#include "montecarlo/campaign.hpp"
#include "montecarlo/command.hpp"
#include "montecarlo/journal.hpp"
#include "tests/cli/cli_runner.hpp"
#include "tests/montecarlo/synthetic_takeoff.hpp"
#include "tests/support/scratch.hpp"

namespace hale::mc {
namespace {
namespace fs = std::filesystem;

const std::string kShippedData = std::string(HALE_SOURCE_DIR) + "/data";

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

std::string fresh_dir(const std::string& name) {
  const fs::path dir = hale::testing::scratch_root() / ("hale_resume_fingerprint_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// A shell command's exit code and its stdout and stderr together.
hale::testing::CliResult run_command(const std::string& cmd) {
  hale::testing::CliResult r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(DataFiles, RelativeToTheCampaignFolderSortedAndEachOnce) {
  const std::string root = "/nonexistent-hale-root";
  const std::vector<InputFileRead> reads = {{root + "/hale/fcs.yaml", "b"},
                                            {root + "/campaigns/wind.csv", "a"},
                                            {root + "/hale/fcs.yaml", "b"},
                                            {"relative/as-is.csv", "c"}};
  const std::vector<InputFileRead> files = relative_data_files(reads, root + "/campaigns");
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].path, "../hale/fcs.yaml");
  EXPECT_EQ(files[0].digest, "b");
  EXPECT_EQ(files[1].path, "relative/as-is.csv");
  EXPECT_EQ(files[2].path, "wind.csv");
  EXPECT_EQ(data_files_from_json(data_files_json(files), "test").size(), 3u);
  EXPECT_THROW((void)data_files_from_json(nlohmann::json::object(), "test"), InputError);
}

TEST(DataFiles, EveryDifferenceIsNamed) {
  const std::vector<InputFileRead> before = {{"a.yaml", "1"}, {"b.csv", "2"}, {"c.csv", "3"}};
  const std::vector<InputFileRead> now = {{"a.yaml", "1"}, {"b.csv", "9"}, {"d.csv", "4"}};
  const std::vector<std::string> changes = data_file_changes(before, now, "/base", "the journal");
  ASSERT_EQ(changes.size(), 3u);
  EXPECT_EQ(changes[0], "/base/b.csv changed since the journal was started (digest 2, now 9)");
  EXPECT_EQ(changes[1], "/base/d.csv is read now but was not when the journal was started");
  EXPECT_EQ(changes[2], "/base/c.csv was read when the journal was started but is not now");
  EXPECT_TRUE(data_file_changes(before, before, "/base", "the journal").empty());
}

TEST(DataFiles, FingerprintCoversEveryDigest) {
  Campaign c;
  c.file = "campaign.yaml";
  c.master_seed = 7;
  const std::string without = fingerprint(c);
  c.data_files = {{"../hale/fcs.yaml", "0000000000000001"}};
  const std::string with = fingerprint(c);
  c.data_files[0].digest = "0000000000000002";
  EXPECT_NE(with, without);
  EXPECT_NE(fingerprint(c), with);
  c.data_files[0].digest = "0000000000000001";
  EXPECT_EQ(fingerprint(c), with);
}

// The synthetic takeoff with one data file that its binding "loads": a change of the file
// between the start and the resume is refused; restored, the resume completes the campaign to
// the files of an uninterrupted one.
TEST(ResumeFingerprint, SyntheticCampaignRefusesAResumeAfterItsDataFileChanged) {
  const std::string dir = fresh_dir("synthetic");
  const std::string campaign = dir + "/campaign.yaml";
  const std::string model = dir + "/model.yaml";
  write_text(campaign, read_text(kShippedData + "/campaigns/takeoff.yaml"));
  write_text(model, "gain: 1\n");
  const BindFunction bind = [&model](const std::string&) {
    CampaignBinding b;
    b.nominal = testing::synthetic_nominal;
    b.run = [](const RunCase& c) { return testing::synthetic_takeoff(c); };
    b.load_data = [&model](const RunCase&) { (void)read_input_file(model); };
    return b;
  };
  CampaignOptions o;
  o.campaign_file = campaign;
  o.runs = 3;
  o.threads = 1;
  o.quiet = true;
  o.out_dir = dir + "/out";
  std::ostringstream sink;
  ASSERT_EQ(run_campaign_command(o, bind, sink), 0);
  const JournalContents started = read_journal(o.out_dir + "/journal.jsonl");
  ASSERT_EQ(started.records.size(), 3u);
  const std::vector<InputFileRead> listed = data_files_from_json(started.data_files, "journal");
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0].path, "model.yaml");
  EXPECT_EQ(listed[0].digest, content_digest("gain: 1\n"));

  write_text(model, "gain: 2\n");
  o.runs = 6;
  o.resume = true;
  try {
    (void)run_campaign_command(o, bind, sink);
    ADD_FAILURE() << "a resume with a changed data file was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir + "/model.yaml changed since the journal was started (digest " +
                        content_digest("gain: 1\n") + ", now " + content_digest("gain: 2\n") + ")"),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(read_journal(o.out_dir + "/journal.jsonl").records.size(), 3u);  // nothing appended

  write_text(model, "gain: 1\n");
  ASSERT_EQ(run_campaign_command(o, bind, sink), 0);
  CampaignOptions full = o;
  full.resume = false;
  full.out_dir = dir + "/full";
  ASSERT_EQ(run_campaign_command(full, bind, sink), 0);
  for (const char* f : {"records.jsonl", "summary.json"})
    EXPECT_TRUE(read_text(o.out_dir + "/" + f) == read_text(full.out_dir + "/" + f))
        << f << " differs";
}

// One edit of a data file of the shipped takeoff, and the name the refusal must give.
struct DataEdit {
  std::string file;  // relative to the data folder
  std::string from, to;
  std::string named;  // what the message names
};

const std::vector<DataEdit>& data_edits() {
  static const std::vector<DataEdit> edits = {
      {"hale/fcs.yaml", "k_theta: 1.15 ", "k_theta: 1.2 ", "hale/fcs.yaml"},
      {"scenarios/takeoff.yaml", "target: 0.9}", "target: 0.85}", "scenarios/takeoff.yaml"},
      {"hale/aircraft.yaml", "stiffness_factor: 1.0", "stiffness_factor: 1.1",
       "hale/aircraft.yaml"},
      {"hale/airfoils/hale-wing.csv", "-180.000,0.000000,0.011000,", "-180.000,0.000000,0.011001,",
       "hale/airfoils/hale-wing.csv"},
      {"hale/propeller.csv", "\n0.05,0.05889,", "\n0.05,0.05890,", "hale/propeller.csv"},
      {"scenarios/wind.csv", "15,0\n", "15,0.01\n", "scenarios/wind.csv"},
  };
  return edits;
}

const char* const kResultFiles[] = {"records.jsonl", "records.csv", "summary.json",  "cdf.csv",
                                    "envelope.csv",  "metrics.csv", "reference.json"};

// `hale mc` on a copy of the shipped data (with a wind series added): 2 of 4 runs, then every
// edit above (one at a time, undone after) makes `--resume --runs 4` exit with 2 naming the file,
// without touching the journal; the unchanged data resumes to the files of an uninterrupted
// 4-run campaign, also from a copy of the data tree in another place (the identity is the
// content, not the location).
TEST(ResumeFingerprint, HaleMcRefusesAResumeAfterADataFileChangedAndNamesIt) {
  const std::string dir = fresh_dir("hale_mc");
  fs::copy(kShippedData, dir + "/data", fs::copy_options::recursive);
  // A (calm) wind series beside the gust, so that a series file is among the data too.
  const std::string scenario = dir + "/data/scenarios/takeoff.yaml";
  const std::string with_series = replaced(read_text(scenario), "wind:\n  enabled: false\n",
                                           "wind:\n  enabled: false\n  series: wind.csv\n");
  ASSERT_FALSE(with_series.empty()) << scenario << " has no single wind map to extend";
  write_text(scenario, with_series);
  write_text(dir + "/data/scenarios/wind.csv", "time_s,wind_down_mps\n0,0\n15,0\n");
  const std::string campaign = dir + "/data/campaigns/takeoff.yaml";
  const std::string common = "mc --campaign " + campaign + " --threads 2 --quiet";
  const std::string out = dir + "/resumed";
  const hale::testing::CliResult first = hale::testing::run_hale(common + " --runs 2 --out " + out);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string journal = read_text(out + "/journal.jsonl");
  for (const char* listed : {"../hale/fcs.yaml", "../hale/aircraft.yaml", "../hale/structure.yaml",
                             "../hale/airfoils/hale-wing.csv", "../hale/propeller.csv",
                             "../scenarios/takeoff.yaml", "../scenarios/wind.csv"})
    EXPECT_NE(journal.find(std::string("\"") + listed + "\""), std::string::npos)
        << listed << " is not listed in the journal's header";

  for (const DataEdit& edit : data_edits()) {
    const std::string path = dir + "/data/" + edit.file;
    const std::string original = read_text(path);
    const std::string edited = replaced(original, edit.from, edit.to);
    ASSERT_FALSE(edited.empty()) << edit.file << " has no single '" << edit.from << "'";
    write_text(path, edited);
    const hale::testing::CliResult r =
        hale::testing::run_hale(common + " --runs 4 --resume --out " + out);
    write_text(path, original);
    EXPECT_EQ(r.exit_code, 2) << edit.file << ": " << r.output;
    EXPECT_NE(r.output.find(dir + "/data/" + edit.named + " changed since the journal was started"),
              std::string::npos)
        << edit.file << ": " << r.output;
    EXPECT_TRUE(read_text(out + "/journal.jsonl") == journal)
        << edit.file << ": the journal changed";
  }

  const hale::testing::CliResult resumed =
      hale::testing::run_hale(common + " --runs 4 --resume --out " + out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(2 resumed)"), std::string::npos) << resumed.output;
  const std::string whole = dir + "/whole";
  const hale::testing::CliResult uninterrupted =
      hale::testing::run_hale(common + " --runs 4 --out " + whole);
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.output;
  for (const char* f : kResultFiles)
    EXPECT_TRUE(read_text(out + "/" + f) == read_text(whole + "/" + f)) << f << " differs";

  fs::copy(dir + "/data", dir + "/moved", fs::copy_options::recursive);
  const hale::testing::CliResult moved = hale::testing::run_hale(
      "mc --campaign " + dir +
      "/moved/campaigns/takeoff.yaml --threads 2 --quiet --runs 5 --resume --out " + out);
  EXPECT_EQ(moved.exit_code, 0) << moved.output;
  EXPECT_NE(moved.output.find("(4 resumed)"), std::string::npos) << moved.output;
}

// hale-mpi prepares the campaign as hale mc does: it resumes a journal of hale mc (the same
// fingerprint) to the same files, and refuses it with exit 2 naming the file after a change.
TEST(ResumeFingerprint, HaleMpiUsesTheSameFingerprintAndRefusesChangedData) {
#if !defined(HALE_MPI_EXE) || !defined(HALE_MPIEXEC)
  GTEST_SKIP() << "hale-mpi is not built (HALE_WITH_MPI=OFF)";
#else
  const std::string dir = fresh_dir("hale_mpi");
  fs::copy(kShippedData, dir + "/data", fs::copy_options::recursive);
  const std::string args =
      " --campaign " + dir + "/data/campaigns/takeoff.yaml --threads 1 --quiet";
  const std::string mpi = std::string(
                              "ASAN_OPTIONS=detect_leaks=0 OMPI_ALLOW_RUN_AS_ROOT=1 "
                              "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") +
                          HALE_MPIEXEC + " --allow-run-as-root --oversubscribe -np 2 " +
                          HALE_MPI_EXE + args;
  const std::string out = dir + "/resumed";
  const hale::testing::CliResult first =
      hale::testing::run_hale("mc" + args + " --runs 2 --out " + out);
  ASSERT_EQ(first.exit_code, 0) << first.output;

  const std::string fcs = dir + "/data/hale/fcs.yaml";
  const std::string original = read_text(fcs);
  write_text(fcs, replaced(original, "k_theta: 1.15 ", "k_theta: 1.2 "));
  const hale::testing::CliResult refused = run_command(mpi + " --runs 4 --resume --out " + out);
  write_text(fcs, original);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find(fcs + " changed since the journal was started"), std::string::npos)
      << refused.output;

  const hale::testing::CliResult resumed = run_command(mpi + " --runs 4 --resume --out " + out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(2 resumed)"), std::string::npos) << resumed.output;
  const std::string whole = dir + "/whole";
  const hale::testing::CliResult uninterrupted =
      hale::testing::run_hale("mc" + args + " --runs 4 --out " + whole);
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.output;
  for (const char* f : kResultFiles)
    EXPECT_TRUE(read_text(out + "/" + f) == read_text(whole + "/" + f)) << f << " differs";
#endif
}

}  // namespace
}  // namespace hale::mc
