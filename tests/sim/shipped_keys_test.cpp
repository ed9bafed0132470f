// Every key of a shipped data document is read by its loader. A key that allow_only accepts but
// no code reads is a value the user can set and that silently changes nothing (the aircraft file's
// `loads.elastic_axis_chord_fraction` was such a key). The documents are loaded under two
// recorders: the files read (common/input_file.hpp) and the keys asked for (KeyReadRecorder).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "common/input_file.hpp"
#include "common/yaml_access.hpp"
#include "sim/scenario.hpp"
#include "test_aircraft.hpp"

namespace hale::sim {
namespace {

// Leaf key paths of a document ("wing.stations.3.chord_m"); list elements are indexed.
void leaves(const YAML::Node& node, const std::string& path, std::vector<std::string>& out) {
  if (node.IsMap() && node.size() > 0) {
    for (const auto& kv : node)
      leaves(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(), out);
  } else if (node.IsSequence() && node.size() > 0) {
    for (std::size_t i = 0; i < node.size(); ++i)
      leaves(node[i], path + "." + std::to_string(i), out);
  } else {
    out.push_back(path);
  }
}

// A leaf is read when its own path was asked for, or an ancestor was taken whole (a list of
// numbers, a raw node): asked for, with nothing below it asked for.
bool is_read(const std::string& leaf, const std::set<std::string>& reads) {
  if (reads.count(leaf) != 0) return true;
  std::string ancestor = leaf;
  for (auto dot = ancestor.rfind('.'); dot != std::string::npos; dot = ancestor.rfind('.')) {
    ancestor.resize(dot);
    if (reads.count(ancestor) == 0) continue;
    const auto below = reads.lower_bound(ancestor + ".");
    return below == reads.end() || below->rfind(ancestor + ".", 0) != 0;
  }
  return false;
}

std::vector<std::string> unread_keys(const std::string& scenario) {
  InputRecorder files;
  KeyReadRecorder keys;
  (void)load_scenario(testing::source_path(scenario));
  std::vector<std::string> unread;
  std::set<std::string> checked;
  for (const auto& f : files.files()) {
    const std::string& path = f.path;
    if (path.size() < 5 || path.substr(path.size() - 5) != ".yaml") continue;
    if (!checked.insert(path).second) continue;
    std::set<std::string> reads;
    for (const auto& r : keys.reads()) {
      const auto bar = r.find('|');
      std::error_code ec;
      const std::string file =
          std::filesystem::weakly_canonical(std::filesystem::absolute(r.substr(0, bar)), ec)
              .string();
      if (file == path) reads.insert(r.substr(bar + 1));
    }
    std::vector<std::string> all;
    leaves(load_yaml_file(path), "", all);
    for (const auto& leaf : all)
      if (!leaf.empty() && !is_read(leaf, reads)) unread.push_back(path + ": " + leaf);
  }
  EXPECT_GE(checked.size(), 5U) << "the scenario, aircraft, FCS and component files";
  return unread;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += "  " + i + "\n";
  return s;
}

TEST(ShippedKeys, EveryKeyOfTheTakeoffDataIsRead) {
  const auto unread = unread_keys("data/scenarios/takeoff.yaml");
  EXPECT_TRUE(unread.empty()) << "keys accepted but never read:\n" << joined(unread);
}

TEST(ShippedKeys, EveryKeyOfTheTrimHoldDataIsRead) {
  const auto unread = unread_keys("data/scenarios/trim-hold.yaml");
  EXPECT_TRUE(unread.empty()) << "keys accepted but never read:\n" << joined(unread);
}

TEST(ShippedKeys, TheRuleFindsAKeyThatIsNotRead) {
  const std::set<std::string> reads = {"a", "a.b", "c", "d.e"};
  EXPECT_TRUE(is_read("a.b", reads));
  EXPECT_FALSE(is_read("a.x", reads)) << "a's children were read one by one, a.x was not";
  EXPECT_TRUE(is_read("c.0", reads)) << "c was taken whole";
  EXPECT_FALSE(is_read("d.f", reads));
}

}  // namespace
}  // namespace hale::sim
