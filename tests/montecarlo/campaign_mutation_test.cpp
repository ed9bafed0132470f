// Every value of the shipped campaign replaced by a wrong one: the campaign loader refuses it
// with an InputError naming the key, or (for the data overrides under `set` and `reference`,
// which are checked when the scenario loads them) passes it on; no replacement reaches any other
// exception. The nominal values are read from the shipped scenario and aircraft files.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/yaml_access.hpp"
#include "montecarlo/campaign.hpp"

namespace hale::mc {
namespace {

// A scalar's place: the keys and list indices from the root (map keys may contain dots, as the
// data paths under `set` do).
struct Leaf {
  std::vector<std::string> segments;
  std::string value;
  [[nodiscard]] std::string path() const {
    std::string p;
    for (const auto& s : segments) p += (p.empty() ? "" : ".") + s;
    return p;
  }
};

void leaves(const YAML::Node& node, std::vector<std::string> at, std::vector<Leaf>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      at.push_back(kv.first.Scalar());
      leaves(kv.second, at, out);
      at.pop_back();
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      at.push_back(std::to_string(i));
      leaves(node[i], at, out);
      at.pop_back();
    }
  } else if (node.IsScalar()) {
    out.push_back({at, node.Scalar()});
  }
}

YAML::Node with_value(const YAML::Node& root, const Leaf& leaf, const std::string& value) {
  YAML::Node changed = YAML::Clone(root);
  YAML::Node cur = changed;
  for (const auto& s : leaf.segments) {
    if (cur.IsSequence())
      cur.reset(cur[std::stoul(s)]);
    else
      cur.reset(cur[s]);
  }
  cur = value;
  return changed;
}

bool is_number(const std::string& text) {
  try {
    std::size_t used = 0;
    (void)std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

// Keys of a campaign's data-override maps: dotted data paths, whose values the scenario checks.
bool is_data_override(const std::string& path) {
  return path.rfind("set.", 0) == 0 || path.rfind("reference.", 0) == 0;
}

TEST(CampaignMutation, EveryShippedValueReplacedByAWrongOneIsRefusedOrPassedOn) {
  const std::string file = std::string(HALE_SOURCE_DIR) + "/data/campaigns/takeoff.yaml";
  const std::string data = std::string(HALE_SOURCE_DIR) + "/data/";
  const YAML::Node scenario = load_yaml_file(data + "scenarios/takeoff.yaml");
  const YAML::Node aircraft = load_yaml_file(data + "hale/aircraft.yaml");
  const auto nominal = [&](const std::string& path) {
    const auto dot = path.find('.');
    const std::string head = path.substr(0, dot), rest = path.substr(dot + 1);
    return number_at_path(head == "scenario" ? scenario : aircraft, rest, head + ".yaml");
  };
  const YAML::Node original = load_yaml_file(file);
  ASSERT_NO_THROW((void)parse_campaign(YAML::Clone(original), file, nominal));
  std::vector<Leaf> all;
  leaves(original, {}, all);
  int refused = 0;
  for (const auto& leaf : all) {
    const std::string path = leaf.path();
    const std::string& value = leaf.value;
    std::vector<std::string> replacements = {"not_a_value"};
    if (is_number(value)) replacements.insert(replacements.end(), {"1e300", "-1e11"});
    for (const auto& replacement : replacements) {
      const YAML::Node changed = with_value(original, leaf, replacement);
      const std::string what = path + " = " + replacement;
      std::string message;
      try {
        (void)parse_campaign(changed, file, nominal);
      } catch (const InputError& e) {
        message = e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": not an InputError but: " << e.what();
        continue;
      }
      const bool must_refuse =
          is_number(value) && replacement != "-1e11" && !is_data_override(path);
      if (must_refuse) {
        EXPECT_FALSE(message.empty()) << what << " was accepted";
      }
      if (!message.empty()) {
        ++refused;
        const std::string parent =
            path.substr(0, path.rfind('.') == std::string::npos ? path.size() : path.rfind('.'));
        EXPECT_TRUE(message.find(path) != std::string::npos ||
                    message.find(parent) != std::string::npos)
            << what << ": the message names neither the key nor its entry: " << message;
      }
    }
  }
  EXPECT_GT(refused, 20);
}

}  // namespace
}  // namespace hale::mc
