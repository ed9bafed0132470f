#include "common/yaml_access.hpp"

#include <gtest/gtest.h>

#include "common/error.hpp"

namespace hale {
namespace {

YAML::Node doc() {
  return YAML::Load(
      "mass:\n  mass_kg: 136\n  cg_m: [0.1, 0, 0]\nwing:\n  stations:\n"
      "    - {y_m: 0, chord_m: 1.2}\n    - {y_m: 13.5, chord_m: 0.6}\nname: hale\n");
}

TEST(YamlAccess, OverrideReplacesExistingScalarAndListElement) {
  auto root = doc();
  apply_override(root, parse_override("mass.mass_kg=140.5"), "a.yaml");
  apply_override(root, parse_override("wing.stations.1.chord_m=0.7"), "a.yaml");
  EXPECT_DOUBLE_EQ(root["mass"]["mass_kg"].as<double>(), 140.5);
  EXPECT_DOUBLE_EQ(root["wing"]["stations"][1]["chord_m"].as<double>(), 0.7);
  EXPECT_DOUBLE_EQ(number_at_path(root, "wing.stations.1.chord_m", "a.yaml"), 0.7);
}

TEST(YamlAccess, OverrideOfUnknownKeyNamesThePath) {
  auto root = doc();
  try {
    apply_override(root, parse_override("mass.mas_kg=1"), "a.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mass.mas_kg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(apply_override(root, parse_override("wing.stations.5.chord_m=1"), "a.yaml"),
               InputError);
  EXPECT_THROW(parse_override("nokey"), InputError);
}

TEST(YamlAccess, TypedReadsReportFileKeyValueAndExpectation) {
  const YamlMap top(YAML::Load("mass:\n  mass_kg: -3\n  name: x\n"), "air.yaml");
  const auto mass = top.map("mass");
  try {
    (void)mass.positive("mass_kg");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("air.yaml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("mass.mass_kg"), std::string::npos) << m;
    EXPECT_NE(m.find("-3"), std::string::npos) << m;
    EXPECT_NE(m.find("> 0"), std::string::npos) << m;
  }
  EXPECT_THROW((void)mass.number("name"), InputError);
  EXPECT_THROW((void)mass.number("missing"), InputError);
  EXPECT_DOUBLE_EQ(mass.number("missing", 4.0), 4.0);
  EXPECT_THROW(mass.allow_only({"mass_kg"}), InputError);
  EXPECT_NO_THROW(mass.allow_only({"mass_kg", "name"}));
}

TEST(YamlAccess, PrefixSelectsOverridesForOneDocument) {
  const Overrides all = {{"aircraft.mass.mass_kg", "1"}, {"fcs.pitch.kp", "2"}};
  const auto air = overrides_with_prefix(all, "aircraft");
  ASSERT_EQ(air.size(), 1u);
  EXPECT_EQ(air[0].path, "mass.mass_kg");
}

}  // namespace
}  // namespace hale
