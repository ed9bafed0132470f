// The journal's reading rules: a torn last line is dropped, damage elsewhere is an error, and a
// record survives the JSON round trip bit for bit.
#include "montecarlo/journal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "montecarlo/record.hpp"

namespace hale::mc {
namespace {
namespace fs = std::filesystem;

std::string file_with(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(HALE_BINARY_DIR) / "tests" / "montecarlo" / "journal";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

const std::string kHeader = R"({"hale_mc_journal":1,"fingerprint":"abc"})"
                            "\n";

TEST(Journal, TornLastLineIsDroppedAndCutBeforeAppending) {
  const std::string good = R"({"index":0})"
                           "\n";
  const std::string path = file_with("torn.jsonl", kHeader + good + R"({"index":1,"sta)");
  const JournalContents c = read_journal(path);
  EXPECT_EQ(c.fingerprint, "abc");
  ASSERT_EQ(c.records.size(), 1u);
  EXPECT_TRUE(c.torn_tail);
  EXPECT_EQ(c.valid_bytes, kHeader.size() + good.size());
  {
    JournalWriter writer(path, "abc", c.valid_bytes);
    writer.append(R"({"index":1})"
                  "\n");
    writer.flush();
  }
  const JournalContents after = read_journal(path);
  EXPECT_FALSE(after.torn_tail);
  ASSERT_EQ(after.records.size(), 2u);
  EXPECT_EQ(after.records[1]["index"], 1);
}

TEST(Journal, DamageBeforeTheLastLineIsAnError) {
  const std::string path = file_with("damaged.jsonl", kHeader + "{\"index\":0,\n{\"index\":1}\n");
  EXPECT_THROW((void)read_journal(path), InputError);
}

TEST(Journal, SecondWriterOnTheSameFileIsRefused) {
  const std::string path = file_with("locked.jsonl", "");
  const JournalWriter first(path, "abc", 0);
  EXPECT_THROW(JournalWriter(path, "abc", 0), InputError);
}

// A journal path that is a symbolic link (dangling: its target would be created elsewhere; on
// resume, an existing target would be truncated) or a folder is refused; nothing is created.
TEST(Journal, LinkOrFolderAtTheJournalPathIsRefused) {
  const std::filesystem::path dir =
      std::filesystem::path(file_with("links.jsonl", "")).parent_path() / "links";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "folder.jsonl");
  std::filesystem::create_symlink(dir / "elsewhere.jsonl", dir / "records.jsonl");
  EXPECT_THROW(JournalWriter((dir / "records.jsonl").string(), "abc", 0), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "elsewhere.jsonl"));
  EXPECT_THROW(JournalWriter((dir / "folder.jsonl").string(), "abc", 0), InputError);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "folder.jsonl"));
}

TEST(Record, JsonRoundTripIsBitExactAndStatusWordsAreInverse) {
  Campaign c;
  c.dispersions.resize(1);
  c.dispersions[0].key = "scenario.initial.veas_mps";
  RunRecord r;
  r.index = 417;
  r.samples = {std::nextafter(10.0, 11.0)};  // one ulp above 10
  r.metrics = {{"peak_alpha_rad", 0.1 + 0.2}, {"broken", std::nan("")}};
  r.status = RunStatus::kGroundContact;
  r.reason = "h < 0";
  const RunRecord back = record_from_json(c, nlohmann::json::parse(to_json_line(c, r)));
  EXPECT_EQ(back.samples[0], r.samples[0]);
  EXPECT_EQ(back.metrics.at("peak_alpha_rad"), 0.1 + 0.2);
  EXPECT_TRUE(std::isnan(back.metrics.at("broken")));  // written as null, read as NaN
  EXPECT_EQ(to_json_line(c, back), to_json_line(c, r));
  for (const RunStatus s :
       {RunStatus::kOk, RunStatus::kGroundContact, RunStatus::kDiverged, RunStatus::kSolverError,
        RunStatus::kTrimFailed, RunStatus::kInvalidResult, RunStatus::kError,
        RunStatus::kInterrupted}) {
    RunStatus parsed = RunStatus::kOk;
    ASSERT_TRUE(parse_status(to_string(s), parsed)) << to_string(s);
    EXPECT_EQ(parsed, s);
  }
}

}  // namespace
}  // namespace hale::mc
