// Every value of the shipped takeoff's documents, replaced by a wrong one, is refused with an
// InputError naming its file and key; no replacement reaches any other exception (which the CLI
// would report as an internal error). The documents are copied to a temporary folder and each
// value is replaced in turn: a number by a word and by 1e300, a flag or word by a word.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/yaml_access.hpp"
#include "sim/scenario.hpp"
#include "test_aircraft.hpp"
#include "tests/support/scratch.hpp"

namespace hale::sim {
namespace {

namespace fs = std::filesystem;

struct Leaf {
  std::string path;
  std::string value;
};

void leaves(const YAML::Node& node, const std::string& path, std::vector<Leaf>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node)
      leaves(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(), out);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      leaves(node[i], path + "." + std::to_string(i), out);
  } else if (node.IsScalar()) {
    out.push_back({path, node.Scalar()});
  }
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

// The last segment of a key path that is a name, not a list index.
std::string named_key(const std::string& path) {
  std::string rest = path;
  while (true) {
    const auto dot = rest.rfind('.');
    const std::string last = rest.substr(dot == std::string::npos ? 0 : dot + 1);
    if (last.find_first_not_of("0123456789") != std::string::npos || dot == std::string::npos)
      return last;
    rest.resize(dot);
  }
}

// The shipped data folders copied, so that a file can be changed without touching the source.
fs::path copy_of_shipped_data() {
  const fs::path root = hale::testing::scratch_root() / "hale_input_mutation";
  fs::remove_all(root);
  fs::create_directories(root);
  for (const char* folder : {"hale", "scenarios"})
    fs::copy(testing::source_path(std::string("data/") + folder), root / folder,
             fs::copy_options::recursive);
  return root;
}

void write_document(const fs::path& file, const YAML::Node& root) {
  YAML::Emitter out;
  out << root;
  std::ofstream(file) << out.c_str() << "\n";
}

// Loads the copied takeoff; returns "" if it loaded, the InputError's message otherwise, and
// records any other exception as a failure.
std::string load_outcome(const fs::path& scenario, const std::string& what) {
  try {
    (void)load_scenario(scenario.string());
    return "";
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not an InputError but: " << e.what();
    return "<other exception>";
  }
}

TEST(InputMutation, EveryShippedValueReplacedByAWrongOneIsRefusedAtItsKey) {
  const fs::path root = copy_of_shipped_data();
  const fs::path scenario = root / "scenarios" / "takeoff.yaml";
  std::vector<fs::path> documents;
  {
    InputRecorder read;
    ASSERT_EQ(load_outcome(scenario, "the unchanged copy"), "");
    for (const auto& f : read.files())
      if (fs::path(f.path).extension() == ".yaml") documents.emplace_back(f.path);
  }
  ASSERT_GE(documents.size(), 5U);
  int refused = 0;
  for (const auto& file : documents) {
    const YAML::Node original = load_yaml_file(file.string());
    std::vector<Leaf> all;
    leaves(original, "", all);
    for (const auto& leaf : all) {
      const bool number = is_number(leaf.value);
      std::vector<std::string> replacements = {"not_a_value"};
      if (number) replacements.push_back("1e300");
      for (const auto& replacement : replacements) {
        YAML::Node changed = YAML::Clone(original);
        apply_override(changed, {leaf.path, replacement}, file.string());
        write_document(file, changed);
        const std::string what = file.filename().string() + ": " + leaf.path + " = " + replacement;
        const std::string message = load_outcome(scenario, what);
        const bool must_refuse = number || leaf.value == "true" || leaf.value == "false";
        if (must_refuse) {
          EXPECT_FALSE(message.empty()) << what << " was accepted";
          const std::string key = named_key(leaf.path);
          if (!message.empty()) {
            EXPECT_NE(message.find(file.filename().string()), std::string::npos)
                << what << ": the message does not name the file: " << message;
            EXPECT_NE(message.find(key), std::string::npos)
                << what << ": the message does not name the key: " << message;
          }
        }
        refused += message.empty() ? 0 : 1;
      }
    }
    write_document(file, original);
  }
  EXPECT_GT(refused, 100);
  fs::remove_all(root);
}

}  // namespace
}  // namespace hale::sim
