// Every value has a range, checked at load: for a key of each loader and each kind of check (an
// open or closed lower bound, an upper bound, an integer range), the value just outside the range
// is refused with an InputError naming the file, the key and the range, and the value just inside
// is accepted. The keys are reached through the overrides of the shipped documents
// (docs/aircraft-format*.md, docs/fcs-format.md); the flight-control laws and the scenario are
// read by the hale executable, so their cases run it (and skip when it is not built).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "common/error.hpp"
#include "common/yaml_access.hpp"
#include "models/aircraft.hpp"
#include "models/gust.hpp"
#include "models/structure_definition.hpp"
#include "models/turbulence.hpp"
#include "tests/support/scratch.hpp"

namespace hale::models {
namespace {

std::string source_path(const std::string& relative) {
  return std::string(HALE_SOURCE_DIR) + "/" + relative;
}

// One key: the override path, a value just outside its range and one just inside, the file and
// key path the message must name, and the range it must state.
struct RangeCase {
  std::string path;
  std::string outside;
  std::string inside;
  std::string file;
  std::string key;
  std::string range;
  Overrides extra = {};  // further overrides the case needs (both values)
};

// The InputError's message of a load, or "" when it loads; any other exception fails the test.
template <typename Load>
std::string outcome(const Load& load) {
  try {
    load();
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

template <typename Load>
void check_case(const RangeCase& c, const Load& load_with) {
  SCOPED_TRACE(c.path);
  Overrides out = c.extra;
  out.push_back({c.path, c.outside});
  const std::string refused = outcome([&] { load_with(out); });
  ASSERT_FALSE(refused.empty()) << c.path << " = " << c.outside << " was accepted";
  EXPECT_NE(refused.find(c.file), std::string::npos) << refused;
  EXPECT_NE(refused.find("key '" + c.key + "'"), std::string::npos) << refused;
  EXPECT_NE(refused.find("got '" + c.outside + "'"), std::string::npos) << refused;
  EXPECT_NE(refused.find(c.range), std::string::npos) << refused;
  Overrides in = c.extra;
  in.push_back({c.path, c.inside});
  EXPECT_EQ(outcome([&] { load_with(in); }), "") << c.path << " = " << c.inside;
}

void check_aircraft(const RangeCase& c) {
  check_case(c, [](const Overrides& o) {
    (void)load_aircraft(source_path("data/hale/aircraft.yaml"), o);
  });
}

TEST(InputRanges, AircraftFile) {
  const std::vector<RangeCase> cases = {
      {"reference.span_m", "500.001", "500", "aircraft.yaml", "reference.span_m", "(0, 500]"},
      {"reference.area_m2", "0", "1e-06", "aircraft.yaml", "reference.area_m2", "(0, 10000]"},
      {"reference.chord_m", "100.001", "100", "aircraft.yaml", "reference.chord_m", "(0, 100]"},
      {"mass.mass_kg",
       "1000001",
       "1000000",
       "aircraft.yaml",
       "mass.mass_kg",
       "(0, 1e+06]",
       {{"mass",
         "{mass_kg: 136, cg_m: [-0.3, 0, 0.1], inertia_kgm2: {ixx: 2800, iyy: 230, "
         "izz: 3030, ixz: 15}}"}}},
      {"mass.inertia_kgm2.iyy",
       "10000000001",
       "10000000000",
       "aircraft.yaml",
       "mass.inertia_kgm2.iyy",
       "(0, 1e+10]",
       {{"mass",
         "{mass_kg: 136, cg_m: [-0.3, 0, 0.1], inertia_kgm2: {ixx: 2800, iyy: 230, "
         "izz: 3030, ixz: 15}}"}}},
      {"surfaces.0.stations.1.chord_m", "100.001", "100", "aircraft.yaml",
       "surfaces.0.stations.1.chord_m", "(0, 100]"},
      {"surfaces.0.stations.1.chord_m", "0", "1e-06", "aircraft.yaml",
       "surfaces.0.stations.1.chord_m", "(0, 100]"},
      {"surfaces.1.strips_per_side", "201", "200", "aircraft.yaml", "surfaces.1.strips_per_side",
       "[1, 200]"},
      {"surfaces.1.strips_per_side", "0", "1", "aircraft.yaml", "surfaces.1.strips_per_side",
       "[1, 200]"},
      {"ground_clearance_m", "10.001", "10", "aircraft.yaml", "ground_clearance_m", "[0, 10]"},
  };
  for (const auto& c : cases) check_aircraft(c);
}

// The shipped wing's stations replaced by a uniform one at the limits of stiffness (1e12) and of
// the given section mass, inertia and CG offset: a value at its limit among the shipped ones would
// leave stiffness and mass ratios no finite-element model resolves (the modes' own check).
Overrides heavy_wing(double mass_kgpm, double inertia_kgm2pm, double cg_offset_m) {
  const std::string station =
      "ei_flap_nm2: 1e12, ei_lag_nm2: 1e12, gj_nm2: 1e12, ea_n: 1e12, mass_per_length_kgpm: " +
      std::to_string(mass_kgpm) + ", torsional_inertia_kgm2pm: " + std::to_string(inertia_kgm2pm) +
      ", cg_offset_m: " + std::to_string(cg_offset_m);
  return {{"structure.beam.stations", "[{y_m: 0, " + station + "}, {y_m: 13.5, " + station + "}]"}};
}

TEST(InputRanges, StructureFile) {
  const std::vector<RangeCase> cases = {
      {"structure.beam.stations.1.ei_flap_nm2", "0", "1e-06", "structure.yaml",
       "beam.stations.1.ei_flap_nm2", "(0, 1e+12]"},
      {"structure.beam.stations.1.mass_per_length_kgpm", "100001", "100000", "structure.yaml",
       "beam.stations.1.mass_per_length_kgpm", "(0, 100000]", heavy_wing(100000, 1000000, 0)},
      {"structure.beam.stations.1.torsional_inertia_kgm2pm", "1000001", "1000000", "structure.yaml",
       "beam.stations.1.torsional_inertia_kgm2pm", "(0, 1e+06]", heavy_wing(100000, 1000000, 0)},
      {"structure.beam.stations.1.cg_offset_m", "-10.001", "-10", "structure.yaml",
       "beam.stations.1.cg_offset_m", "[-10, 10]", heavy_wing(10000, 1000000, -10)},
      {"structure.lumped_masses.0.mass_kg", "1000001", "1000000", "structure.yaml",
       "lumped_masses.0.mass_kg", "(0, 1e+06]"},
      {"structure.lumped_masses.0.ixx_kgm2", "10000000001", "10000000000", "structure.yaml",
       "lumped_masses.0.ixx_kgm2", "[0, 1e+10]"},
      {"structure.beam.elements_per_half_wing",
       "0",
       "1",
       "structure.yaml",
       "beam.elements_per_half_wing",
       "[1, 400]",
       {{"structure.modes.count", "1"}}},
      {"structure.modes.count", "0", "1", "structure.yaml", "modes.count", "[1, 1000]"},
      {"structure.modes.damping_ratio", "1", "0.999", "structure.yaml", "modes.damping_ratio",
       "[0, 1)"},
      {"structure.modes.damping_ratio", "-0.001", "0", "structure.yaml", "modes.damping_ratio",
       "[0, 1)"},
  };
  for (const auto& c : cases) check_aircraft(c);
  // Above the range, and inside it but beyond the mesh: the mesh's own limit is named then.
  const auto with_modes = [](const char* count) {
    return outcome([count] {
      (void)load_aircraft(source_path("data/hale/aircraft.yaml"),
                          {{"structure.modes.count", count}});
    });
  };
  const std::string above = with_modes("1001");
  EXPECT_NE(above.find("key 'modes.count'"), std::string::npos) << above;
  EXPECT_NE(above.find("[1, 1000]"), std::string::npos) << above;
  const std::string mesh = with_modes("1000");
  EXPECT_NE(mesh.find("the elastic modes of this mesh"), std::string::npos) << mesh;
}

TEST(InputRanges, ModalImportStructure) {
  const std::vector<RangeCase> cases = {
      {"modal.mass_properties.mass_kg", "1000001", "1000000", "structure.yaml",
       "modal.mass_properties.mass_kg", "(0, 1e+06]"},
      {"modal.mass_properties.mass_kg", "0", "1e-06", "structure.yaml",
       "modal.mass_properties.mass_kg", "(0, 1e+06]"},
      {"modal.mass_properties.iyy_kgm2", "-0.001", "0", "structure.yaml",
       "modal.mass_properties.iyy_kgm2", "[0, 1e+10]"},
  };
  for (const auto& c : cases)
    check_case(c, [](const Overrides& o) {
      (void)load_structure_file(source_path("data/examples/modal-import/structure.yaml"), o);
    });
}

TEST(InputRanges, PropulsionActuatorsAndSensorsFiles) {
  const std::vector<RangeCase> cases = {
      {"propulsion.windmill_thrust_coefficient", "-1.001", "-1", "propulsion.yaml",
       "windmill_thrust_coefficient", "[-1, 1]"},
      {"propulsion.motor.time_constant_s", "100.001", "100", "propulsion.yaml",
       "motor.time_constant_s", "(0, 100]"},
      {"propulsion.motor.speed_min_rps", "-0.001", "0", "propulsion.yaml", "motor.speed_min_rps",
       "[0, 1000]"},
      {"propulsion.motor.speed_max_rps", "1000.001", "1000", "propulsion.yaml",
       "motor.speed_max_rps", "(speed_min_rps = 0, 1000]"},
      {"propulsion.propellers.0.diameter_m", "20.001", "20", "propulsion.yaml",
       "propellers.0.diameter_m", "(0, 20]"},
      {"actuators.elevator.natural_frequency_radps", "10000.001", "10000", "actuators.yaml",
       "elevator.natural_frequency_radps", "(0, 10000]"},
      {"actuators.aileron.rate_limit_dps", "0", "0.001", "actuators.yaml", "aileron.rate_limit_dps",
       "(0, 10000]"},
      {"actuators.rudder.damping_ratio", "0.049", "0.05", "actuators.yaml", "rudder.damping_ratio",
       "[0.05, 5]"},
      {"sensors.pitch_rate.filter_natural_frequency_radps", "10000.001", "10000", "sensors.yaml",
       "pitch_rate.filter_natural_frequency_radps", "[0, 10000]"},
      {"sensors.veas.bias_mps", "-1000.001", "-1000", "sensors.yaml", "veas.bias_mps",
       "[-1000, 1000]"},
      {"sensors.altitude.noise_m_per_sqrt_hz", "1000.001", "1000", "sensors.yaml",
       "altitude.noise_m_per_sqrt_hz", "[0, 1000]"},
      {"sensors.roll.delay_s", "1.001", "1", "sensors.yaml", "roll.delay_s", "[0, 1]"},
  };
  for (const auto& c : cases) check_aircraft(c);
}

void check_turbulence(const RangeCase& c, const std::string& base) {
  check_case(c, [&](const Overrides& o) {
    YAML::Node node = YAML::Load(base);
    apply_overrides(node, o, "scenario.yaml");
    (void)load_turbulence(YamlMap(node, "scenario.yaml", "wind.turbulence"));
  });
}

TEST(InputRanges, GustMap) {
  const std::string base = "{gradient_m: 20, energy_m3ps2: 1.2, start_s: 8, direction: up}";
  const std::vector<RangeCase> cases = {
      {"gradient_m", "0.999", "1", "scenario.yaml", "wind.gust.gradient_m", "[1, 500]"},
      {"gradient_m", "500.001", "500", "scenario.yaml", "wind.gust.gradient_m", "[1, 500]"},
      {"energy_m3ps2", "10000001", "10000000", "scenario.yaml", "wind.gust.energy_m3ps2",
       "[0, 1e+07]"},
      {"start_s", "-0.001", "0", "scenario.yaml", "wind.gust.start_s", "[0, 10000]"},
      {"start_s", "10000.001", "10000", "scenario.yaml", "wind.gust.start_s", "[0, 10000]"},
  };
  const auto load = [](const std::string& document) {
    return [document](const Overrides& o) {
      YAML::Node node = YAML::Load(document);
      apply_overrides(node, o, "scenario.yaml");
      (void)load_gust(YamlMap(node, "scenario.yaml", "wind.gust"));
    };
  };
  for (const auto& c : cases) check_case(c, load(base));
  check_case({"amplitude_mps", "-100.001", "-100", "scenario.yaml", "wind.gust.amplitude_mps",
              "[-100, 100]"},
             load("{gradient_m: 20, amplitude_mps: 1, start_s: 8, direction: up}"));
}

TEST(InputRanges, TurbulenceMap) {
  const std::string base =
      "{airspeed_mps: 10, start_s: 8, duration_s: 7, sample_period_s: 0.01, sigma_u_mps: 1,"
      " sigma_v_mps: 1, sigma_w_mps: 1, length_u_m: 200, length_v_m: 200, length_w_m: 50}";
  const std::vector<RangeCase> cases = {
      {"airspeed_mps", "1000.001", "1000", "scenario.yaml", "wind.turbulence.airspeed_mps",
       "(0, 1000]"},
      {"duration_s", "10000.001", "10000", "scenario.yaml", "wind.turbulence.duration_s",
       "(0, 10000]"},
      {"sample_period_s", "10.001", "10", "scenario.yaml", "wind.turbulence.sample_period_s",
       "(0, 10]"},
      {"start_s", "-0.001", "0", "scenario.yaml", "wind.turbulence.start_s", "[0, 10000]"},
      {"length_w_m", "0", "0.001", "scenario.yaml", "wind.turbulence.length_w_m", "(0, 10000]"},
      {"length_u_m", "10000.001", "10000", "scenario.yaml", "wind.turbulence.length_u_m",
       "(0, 10000]"},
      {"sigma_v_mps", "100.001", "100", "scenario.yaml", "wind.turbulence.sigma_v_mps", "[0, 100]"},
  };
  for (const auto& c : cases) check_turbulence(c, base);
}

// ---- The flight-control laws and the scenario, read by the hale executable -----------------

struct CliRun {
  int exit_code = -1;
  std::string output;
};

std::string hale_exe() { return std::string(HALE_BINARY_DIR) + "/bin/hale"; }

CliRun run_hale(const std::string& args) {
  CliRun r;
  FILE* pipe = popen((hale_exe() + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A 0.1 s run of the trim-hold scenario flown with the shipped laws, with the overrides.
CliRun short_run(const Overrides& overrides) {
  const auto out = hale::testing::scratch_root() / "hale_input_ranges_test";
  std::filesystem::remove_all(out);
  std::string args = "sim --scenario " + source_path("data/scenarios/trim-hold.yaml") + " --out " +
                     out.string() +
                     " --set scenario.fcs=../hale/fcs.yaml --set scenario.timeline.end_s=0.1";
  for (const auto& o : overrides) args += " --set '" + o.path + "=" + o.value + "'";
  const CliRun r = run_hale(args);
  std::filesystem::remove_all(out);
  return r;
}

TEST(InputRanges, FlightControlLawsAndScenarioFiles) {
  if (!std::filesystem::is_regular_file(hale_exe()))
    GTEST_SKIP() << "the hale executable is not built: " << hale_exe();
  const std::vector<RangeCase> cases = {
      {"fcs.pitch.k_theta", "1000.001", "1000", "fcs.yaml", "pitch.k_theta", "[0, 1000]"},
      {"fcs.roll.k_p_s", "-0.001", "0", "fcs.yaml", "roll.k_p_s", "[0, 1000]"},
      {"fcs.transition.fade_time_constant_s", "100.001", "100", "fcs.yaml",
       "transition.fade_time_constant_s", "(0, 100]"},
      {"fcs.speed.integrator_limit_deg", "90.001", "90", "fcs.yaml", "speed.integrator_limit_deg",
       "(0, 90]"},
      {"fcs.pitch.theta_cmd.rate_max_degps", "0", "0.001", "fcs.yaml",
       "pitch.theta_cmd.rate_max_degps", "(0, 100]"},
      {"fcs.surfaces.throttle.rate_max_per_s", "100.001", "100", "fcs.yaml",
       "surfaces.throttle.rate_max_per_s", "(0, 100]"},
      {"fcs.sample_rate_hz", "19", "20", "fcs.yaml", "sample_rate_hz", "[20, 10000]"},
      {"scenario.sensors.seed",
       "-1",
       "0",
       "trim-hold.yaml",
       "sensors.seed",
       "[0, 2147483647]",
       {{"scenario.sensors", "{noise: false, seed: 1}"}}},
      {"scenario.sensors.run_index",
       "-1",
       "0",
       "trim-hold.yaml",
       "sensors.run_index",
       "[0, 2147483647]",
       {{"scenario.sensors", "{noise: false, run_index: 1}"}}},
      {"scenario.output.decimation", "100001", "100000", "trim-hold.yaml", "output.decimation",
       "[1, 100000]"},
      {"scenario.output.decimation", "0", "1", "trim-hold.yaml", "output.decimation",
       "[1, 100000]"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.path);
    Overrides out = c.extra;
    out.push_back({c.path, c.outside});
    const CliRun refused = short_run(out);
    EXPECT_EQ(refused.exit_code, 2) << refused.output;
    EXPECT_NE(refused.output.find(c.file), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find("key '" + c.key + "'"), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find("got '" + c.outside + "'"), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find(c.range), std::string::npos) << refused.output;
    // Accepted: the run is flown (0 done; 4 would be a run that ended early, not bad input).
    Overrides in = c.extra;
    in.push_back({c.path, c.inside});
    const CliRun accepted = short_run(in);
    EXPECT_TRUE(accepted.exit_code == 0 || accepted.exit_code == 4) << accepted.output;
  }
}

}  // namespace
}  // namespace hale::models
