// The elevator disk element (sim/elevator_disk.hpp): the element against the analytic step and
// frequency responses of G = (1 + Delta) / (1 - Delta) built from the Fig. 6 interconnection
// formulas, the scenario keys and their errors, and the simulator hook against the definition
// "the actuator receives ref + G (u - ref)" and against the nominal run (no wind: bit for bit).
#include "sim/elevator_disk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "fcs/control_laws.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "test_aircraft.hpp"
#include "tests/support/scratch.hpp"

namespace hale::sim {
namespace {
constexpr double kRoundOff = 1e-12;  // relative, exact formulas evaluated two ways
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
using Complex = std::complex<double>;

ElevatorDisk static_disk(double delta) {
  ElevatorDisk d;
  d.value = delta;
  return d;
}

ElevatorDisk all_pass(double g, double a) {
  ElevatorDisk d;
  d.kind = DiskDeltaKind::kAllPass;
  d.value = g;
  d.pole_radps = a;
  return d;
}

// u_p / u of Fig. 6 with Delta(s): v = 2 u + w, u_p = u + w, w = Delta v, solved for u = 1.
Complex fig6_gain(Complex delta) {
  const Complex w = 2.0 * delta / (1.0 - delta);  // w = Delta (2 + w)
  return 1.0 + w;
}

Complex element_response(const DiskElementRealisation& r, double w_radps) {
  const Complex s(0.0, w_radps);
  return r.states == 0 ? Complex(r.d) : r.c * r.b / (s - r.a) + r.d;
}

TEST(ElevatorDiskElement, StaticDeltaIsTheGainOfTheDiskAndHasNoState) {
  for (double delta : {0.3, -0.45, 0.0}) {
    ElevatorDiskElement e(static_disk(delta));
    const double gain = (1.0 + delta) / (1.0 - delta);
    for (double input : {0.01, -0.2}) {
      e.begin_sample(input);
      for (double tau : {0.0, 0.007, 0.02})
        EXPECT_NEAR(e.output(tau), gain * input, kRoundOff * std::abs(gain * input));
      e.end_sample(0.02);
      EXPECT_EQ(e.state(), 0.0);
    }
  }
}

TEST(ElevatorDiskElement, AllPassFollowsTheAnalyticStepResponse) {
  // Held steps e1 from 0, e2 from t1: by superposition y = s(t) e1 + s(t - t1) (e2 - e1) with
  // the step response of K (s + z) / (s + p): s(t) = K [1 + (z - p) / p (1 - e^{-p t})].
  const double dt = 0.02, e1 = 0.01, e2 = -0.004;
  const long k1 = 40;  // t1 = 0.8 s
  for (double g : {0.4, -0.4, 0.8}) {
    const double a = 2.0;
    const double big_k = (1 + g) / (1 - g), p = a * (1 + g) / (1 - g), z = a * (1 - g) / (1 + g);
    const auto step = [&](double t) {
      return t < 0.0 ? 0.0 : big_k * (1.0 + (z - p) / p * (1.0 - std::exp(-p * t)));
    };
    ElevatorDiskElement e(all_pass(g, a));
    for (long k = 0; k < 150; ++k) {
      const double tk = static_cast<double>(k) * dt;
      e.begin_sample(k < k1 ? e1 : e2);
      for (double tau : {0.0, 0.3 * dt, dt}) {
        const double t = tk + tau;
        const double y =
            step(t) * e1 + (k < k1 ? 0.0 : step(t - static_cast<double>(k1) * dt) * (e2 - e1));
        EXPECT_NEAR(e.output(tau), y, kRoundOff * big_k * std::abs(e1)) << "g " << g << " t " << t;
      }
      e.end_sample(dt);
    }
  }
}

TEST(ElevatorDiskElement, FrequencyResponseIsTheFig6GainOfAnAllPassDelta) {
  for (double g : {0.51, -0.51, 0.9, -0.2}) {
    const double a = 1.7;
    const DiskElementRealisation r = realisation(all_pass(g, a));
    ASSERT_EQ(r.states, 1);
    EXPECT_LT(r.a, 0.0) << "a stable element";
    for (double w : {0.0, 0.05, 0.8, 1.7, 6.0, 300.0}) {
      const Complex delta = g * Complex(-a, w) / Complex(a, w);
      const Complex expected = fig6_gain(delta);
      const Complex gw = element_response(r, w);
      EXPECT_LT(std::abs(gw - expected), kRoundOff * std::abs(expected)) << g << " at " << w;
      // G(jw) on the image of the circle |Delta| = |g|: Delta = (G - 1) / (G + 1).
      const Complex recovered = (gw - 1.0) / (gw + 1.0);
      EXPECT_NEAR(std::abs(recovered), std::abs(g), kRoundOff) << g << " at " << w;
      EXPECT_LT(std::abs(recovered - delta), kRoundOff) << g << " at " << w;
    }
  }
  const DiskElementRealisation s = realisation(static_disk(-0.3));
  EXPECT_EQ(s.states, 0);
  EXPECT_NEAR(element_response(s, 2.0).real(), fig6_gain(-0.3).real(), kRoundOff);
}

TEST(ElevatorDiskElement, NotADiskPerturbationIsAnInputError) {
  EXPECT_THROW((void)realisation(static_disk(1.0)), InputError);
  EXPECT_THROW((void)realisation(all_pass(-1.2, 1.0)), InputError);
  EXPECT_THROW((void)realisation(all_pass(0.3, 0.0)), InputError);
  EXPECT_THROW((void)realisation(all_pass(0.3, std::nan(""))), InputError);
}

// ---- scenario keys ------------------------------------------------------------------------------

const fcs::ControlLaws& shipped_laws() {
  static const fcs::ControlLaws laws =
      fcs::load_control_laws_file(testing::source_path("data/hale/fcs.yaml"));
  return laws;
}

// The shipped takeoff with `extra` appended, written where the aircraft and laws are found.
std::string takeoff_with(const std::string& name, const std::string& extra) {
  std::ifstream in(testing::source_path("data/scenarios/takeoff.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  for (std::size_t at = yaml.find("../hale/"); at != std::string::npos;
       at = yaml.find("../hale/", at))
    yaml.replace(at, 8, testing::source_path("data/hale/"));
  const auto dir = hale::testing::scratch_root() / "hale_elevator_disk";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << yaml << "\n" << extra << "\n";
  return path;
}

Scenario load(const std::string& extra, const Overrides& o = {}) {
  return load_scenario_with(takeoff_with("takeoff_disk.yaml", extra), o,
                            testing::shipped_aircraft(),
                            std::make_shared<const fcs::ControlLaws>(shipped_laws()));
}

std::string input_error(const std::string& extra, const Overrides& o = {}) {
  try {
    (void)load(extra, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ElevatorDiskScenario, KeysAreReadAndOverridable) {
  const Scenario s = load("elevator_disk: {kind: all_pass, value: -0.4, pole_radps: 2.5}");
  ASSERT_TRUE(s.elevator_disk);
  EXPECT_EQ(s.elevator_disk->kind, DiskDeltaKind::kAllPass);
  EXPECT_EQ(s.elevator_disk->value, -0.4);
  EXPECT_EQ(s.elevator_disk->pole_radps, 2.5);
  const Scenario o =
      load("elevator_disk: {kind: static, value: 0.1}", {{"elevator_disk.value", "0.3"}});
  ASSERT_TRUE(o.elevator_disk);
  EXPECT_EQ(o.elevator_disk->kind, DiskDeltaKind::kStatic);
  EXPECT_EQ(o.elevator_disk->value, 0.3);
  // A null entry is no element, and a whole map can replace it.
  EXPECT_FALSE(load("elevator_disk: ~").elevator_disk);
  const Scenario m = load("elevator_disk: ~", {{"elevator_disk", "{kind: static, value: -0.2}"}});
  ASSERT_TRUE(m.elevator_disk);
  EXPECT_EQ(m.elevator_disk->value, -0.2);
  EXPECT_FALSE(load("").elevator_disk);
}

TEST(ElevatorDiskScenario, BadValuesAreInputErrorsNamingTheKey) {
  const std::string base = "elevator_disk: {kind: all_pass, value: 0.3, pole_radps: 2}";
  const auto expect_error = [&](const Overrides& o, std::initializer_list<const char*> fragments) {
    const std::string msg = input_error(base, o);
    for (const char* f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' in: " << msg;
  };
  expect_error({{"elevator_disk.value", "1.0"}},
               {"elevator_disk.value", "||Delta|| = |value| < 1"});
  expect_error({{"elevator_disk.value", "-1.5"}}, {"elevator_disk.value", "-1.5"});
  expect_error({{"elevator_disk.pole_radps", "-1"}},
               {"elevator_disk.pole_radps", "pole_radps > 0"});
  expect_error({{"elevator_disk.kind", "dynamic"}}, {"elevator_disk.kind", "static, all_pass"});
  expect_error({{"elevator_disk.kind", "static"}}, {"elevator_disk.pole_radps", "kind static"});
  EXPECT_NE(
      input_error("elevator_disk: {kind: static, value: 0.3, gain: 2}").find("elevator_disk.gain"),
      std::string::npos);
  EXPECT_NE(
      input_error("elevator_disk: {kind: all_pass, value: 0.3}").find("elevator_disk.pole_radps"),
      std::string::npos);
  // Overrides never create keys: the map must be in the file (or `elevator_disk: ~`).
  EXPECT_NE(input_error("", {{"elevator_disk.value", "0.3"}}).find("elevator_disk"),
            std::string::npos);
}

TEST(ElevatorDiskScenario, WithoutFlightControlLawsItIsAnInputError) {
  Scenario s = load_scenario(testing::source_path("data/scenarios/trim-hold.yaml"));
  s.elevator_disk = static_disk(0.3);
  EXPECT_THROW((void)simulate(s), InputError);
}

// ---- the simulator hook -------------------------------------------------------------------------

Scenario takeoff(const Overrides& o) {
  return load_scenario(testing::source_path("data/scenarios/takeoff.yaml"), o);
}

TEST(ElevatorDiskSim, StaticDeltaScalesTheDeviationFromTheNominalCommand) {
  Scenario sc = takeoff({{"scenario.wind.enabled", "true"},
                         {"scenario.sensors.noise", "false"},
                         {"scenario.timeline.end_s", "11"}});
  const double delta = 0.3, gain = (1.0 + delta) / (1.0 - delta);
  const std::vector<double> reference = nominal_elevator_commands(sc);
  sc.elevator_disk = static_disk(delta);
  const SimulationResult r = simulate(sc);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().name, "elevator_disk");
  const auto time = r.column("time_s"), cmd = r.column("elevator_cmd_deg");
  const auto input = r.column("elevator_disk_input_deg");
  ASSERT_EQ(input.size(), cmd.size());
  ASSERT_EQ(static_cast<std::size_t>(cmd.size()), reference.size());
  double largest_deviation = 0.0;
  for (Eigen::Index i = 0; i < cmd.size(); ++i) {
    const auto k = static_cast<std::size_t>(std::lround(time(i) / sc.sample_period_s));
    const double ref_deg = reference[k] * kRadToDeg;
    const double scale = std::abs(ref_deg) + std::abs(cmd(i));  // round-off of the differences
    EXPECT_NEAR(input(i) - ref_deg, gain * (cmd(i) - ref_deg), kRoundOff * scale)
        << "t " << time(i);
    largest_deviation = std::max(largest_deviation, std::abs(cmd(i) - ref_deg));
  }
  EXPECT_GT(largest_deviation, 0.05) << "the gust must move the command for the check to bite";
}

// Every channel of the run without the element, bit for bit.
void expect_same_run(const SimulationResult& with, const SimulationResult& without) {
  ASSERT_EQ(with.status, without.status);
  ASSERT_EQ(with.history.rows(), without.history.rows());
  ASSERT_EQ(with.channels.size(), without.channels.size() + 1);
  for (std::size_t c = 0; c < without.channels.size(); ++c) {
    ASSERT_EQ(with.channels[c], without.channels[c]);
    const auto col = static_cast<Eigen::Index>(c);
    EXPECT_TRUE((with.history.col(col).array() == without.history.col(col).array()).all())
        << without.channels[c];
  }
  EXPECT_TRUE(
      (with.column("elevator_disk_input_deg").array() == with.column("elevator_cmd_deg").array())
          .all());
}

TEST(ElevatorDiskSim, WithoutWindTheRunIsTheNominalRunBitForBit) {
  // Sensor noise on: the nominal command sees the same noise, so e = 0 exactly.
  Scenario sc = takeoff({{"scenario.timeline.end_s", "9"}});
  const SimulationResult nominal = simulate(sc);
  ASSERT_EQ(nominal.status, RunStatus::kOk) << nominal.reason;
  for (const ElevatorDisk& disk : {static_disk(-0.5), all_pass(0.6, 2.0), all_pass(-0.6, 0.5)}) {
    sc.elevator_disk = disk;
    expect_same_run(simulate(sc), nominal);
  }
}

TEST(ElevatorDiskSim, SharedReferenceGivesTheSameRunAsComputingIt) {
  Scenario sc = takeoff({{"scenario.wind.enabled", "true"},
                         {"scenario.sensors.noise", "false"},
                         {"scenario.timeline.end_s", "10"}});
  sc.elevator_disk = all_pass(-0.4, 2.0);
  const SimulationResult computed = simulate(sc);
  sc.elevator_disk->reference_command_rad =
      std::make_shared<const std::vector<double>>(nominal_elevator_commands(sc));
  const SimulationResult shared = simulate(sc);
  ASSERT_EQ(computed.status, RunStatus::kOk) << computed.reason;
  EXPECT_TRUE((computed.history.array() == shared.history.array()).all());
  EXPECT_NE(computed.events.front().detail.find("all-pass Delta = -0.4 (s - 2)/(s + 2)"),
            std::string::npos)
      << computed.events.front().detail;
  // The element perturbs the response to the gust.
  sc.elevator_disk.reset();
  const SimulationResult plain = simulate(sc);
  EXPECT_GT((plain.column("elevator_deg") - computed.column("elevator_deg")).cwiseAbs().maxCoeff(),
            1e-3);
}

}  // namespace
}  // namespace hale::sim
