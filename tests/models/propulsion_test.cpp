#include "models/propulsion.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "models/atmosphere.hpp"
#include "rk4.hpp"
#include "tests/support/scratch.hpp"

namespace hale::models {
namespace {

const std::string kDataDir = std::string(HALE_SOURCE_DIR) + "/data/hale/";

PropulsionParams shipped() {
  const std::string file = kDataDir + "propulsion.yaml";
  return load_propulsion(YamlMap(load_yaml_file(file), file));
}

// A scratch folder for malformed input files, removed after each test.
class PropulsionInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = hale::testing::scratch_root() /
           ("hale_propulsion_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const auto path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string table(int rows, bool increasing = true) const {
    std::string csv = "advance_ratio,thrust_coefficient,power_coefficient\n";
    for (int i = 0; i < rows; ++i) {
      const double j = increasing ? 0.1 * i : (i == 5 ? 0.3 : 0.1 * i);
      csv += std::to_string(j) + "," + std::to_string(0.1 - 0.05 * j) + "," +
             std::to_string(0.05 - 0.02 * j) + "\n";
    }
    return write("prop.csv", csv);
  }
  YamlMap yaml(const std::string& text) const {
    const std::string file = write("propulsion.yaml", text);
    return {load_yaml_file(file), file};
  }
  std::filesystem::path dir_;
};

constexpr const char* kValidYaml =
    "propeller_table: prop.csv\nwindmill_thrust_coefficient: -0.2\n"
    "windmill_power_coefficient: -0.2\nmotor: {time_constant_s: 0.3, speed_min_rps: 0,"
    " speed_max_rps: 12}\npropellers:\n  - {name: a, position_b_m: [0, 1, 0],"
    " thrust_axis_b: [2, 0, 0], diameter_m: 1.6, spin: cw}\n";

TEST(Propulsion, ThrustAndPowerEqualTheCoefficientFormulaAtTablePoints) {
  const PropulsionParams p = shipped();
  // The table read back independently of the loader.
  const CsvTable csv = read_csv(kDataDir + "propeller.csv");
  const Eigen::VectorXd j = csv.col("advance_ratio", "");
  const Eigen::VectorXd ct = csv.col("thrust_coefficient", "");
  const Eigen::VectorXd cp = csv.col("power_coefficient", "");
  ASSERT_GE(j.size(), 10);
  const double d = 1.6;
  const double rho = isa_atmosphere(0.0).density_kgpm3;
  constexpr double kRelTol = 1e-12;
  for (double n : {4.0, 9.0, 13.0}) {
    for (Eigen::Index i = 0; i < j.size(); ++i) {
      const double v = j(i) * n * d;  // airspeed that puts the propeller at this row
      const PropellerLoads l = propeller_loads(p.table, d, n, v, rho);
      const double scale_t = rho * n * n * std::pow(d, 4);
      const double scale_p = rho * n * n * n * std::pow(d, 5);
      EXPECT_NEAR(l.advance_ratio, j(i), 1e-12);
      EXPECT_NEAR(l.thrust_n, scale_t * ct(i), kRelTol * scale_t) << "J=" << j(i);
      EXPECT_NEAR(l.power_w, scale_p * cp(i), kRelTol * scale_p) << "J=" << j(i);
      // Power is torque times shaft angular speed.
      EXPECT_NEAR(l.power_w, 2.0 * std::numbers::pi * n * l.torque_nm, kRelTol * scale_p);
    }
  }
}

TEST(Propulsion, CoefficientsInterpolateLinearlyBetweenRows) {
  const PropulsionParams p = shipped();
  const auto& j = p.table.advance_ratio();
  const auto& ct = p.table.thrust_coefficient();
  const auto& cp = p.table.power_coefficient();
  constexpr double kTol = 1e-14;
  for (std::size_t i = 0; i + 1 < j.size(); ++i) {
    for (double w : {0.25, 0.5, 0.9}) {
      const double jq = j[i] + w * (j[i + 1] - j[i]);
      EXPECT_NEAR(p.table.ct(jq), (1 - w) * ct[i] + w * ct[i + 1], kTol);
      EXPECT_NEAR(p.table.cp(jq), (1 - w) * cp[i] + w * cp[i + 1], kTol);
    }
  }
}

TEST(Propulsion, OutsideTheTableHoldsBelowAndExtrapolatesToTheWindmillLimitAbove) {
  const PropulsionParams p = shipped();
  const auto& j = p.table.advance_ratio();
  const auto& ct = p.table.thrust_coefficient();
  const std::size_t last = j.size() - 1;
  EXPECT_EQ(p.table.ct(j.front() - 0.4), ct.front());
  EXPECT_EQ(p.table.cp(-3.0), p.table.power_coefficient().front());
  // Just above J_max: the last segment continued.
  const double slope = (ct[last] - ct[last - 1]) / (j[last] - j[last - 1]);
  const double dj = 0.02;
  EXPECT_NEAR(p.table.ct(j[last] + dj), ct[last] + slope * dj, 1e-14);
  EXPECT_LT(p.table.ct(j[last] + dj), ct[last]);
  // Far above: the windmilling limit.
  EXPECT_EQ(p.table.ct(50.0), p.table.windmill_thrust_coefficient());
  EXPECT_EQ(p.table.cp(50.0), p.table.windmill_power_coefficient());
}

TEST(Propulsion, LoadsVanishContinuouslyAsTheMotorStops) {
  const PropulsionParams p = shipped();
  const double rho = 1.225;
  const PropellerLoads stopped = propeller_loads(p.table, 1.6, 0.0, 10.0, rho);
  EXPECT_EQ(stopped.thrust_n, 0.0);
  EXPECT_EQ(stopped.power_w, 0.0);
  EXPECT_TRUE(std::isfinite(stopped.advance_ratio));
  const PropellerLoads reverse = propeller_loads(p.table, 1.6, -1.0, 10.0, rho);
  EXPECT_EQ(reverse.thrust_n, 0.0);
  // At a slow windmilling speed the thrust is rho n^2 D^4 C_T,windmill: small and negative.
  const double n = 0.01;
  const PropellerLoads slow = propeller_loads(p.table, 1.6, n, 10.0, rho);
  EXPECT_NEAR(slow.thrust_n, rho * n * n * std::pow(1.6, 4) * p.table.windmill_thrust_coefficient(),
              1e-15);
  EXPECT_LT(slow.thrust_n, 0.0);
}

TEST(Propulsion, ShippedPropulsionMeetsTheTakeoffSizing) {
  // DESIGN targets: 55 N drag in level flight at 10 m/s, 120 N total for a 0.5-1 m/s climb,
  // peak efficiency about 0.8.
  const PropulsionParams p = shipped();
  ASSERT_EQ(p.propellers.size(), 2u);
  const double rho = isa_atmosphere(0.0).density_kgpm3;
  double total_max = 0.0;
  for (const auto& prop : p.propellers)
    total_max +=
        propeller_loads(p.table, prop.diameter_m, p.motor.speed_max_rps, 10.0, rho).thrust_n;
  constexpr double kClimbThrustN = 120.0;
  constexpr double kMargin = 1.3;
  EXPECT_GT(total_max, kMargin * kClimbThrustN);
  double peak_eta = 0.0;
  double peak_j = 0.0;
  for (double j = 0.05; j < 1.0; j += 0.01) {
    const double eta = j * p.table.ct(j) / p.table.cp(j);
    if (p.table.cp(j) > 0.0 && eta > peak_eta) {
      peak_eta = eta;
      peak_j = j;
    }
  }
  EXPECT_NEAR(peak_eta, 0.8, 0.05);
  EXPECT_GT(peak_j, 0.5);
  EXPECT_LT(peak_j, 0.9);
}

TEST(Propulsion, MotorReachesSixtyThreePercentOfAStepAtItsTimeConstant) {
  const MotorParams motor = shipped().motor;
  const double n0 = 5.0;
  const double command = motor_speed_command(motor, 0.8);
  EXPECT_NEAR(command, motor.speed_min_rps + 0.8 * (motor.speed_max_rps - motor.speed_min_rps),
              1e-12);
  const auto rhs = [&](double, const std::array<double, 1>& x) {
    return std::array<double, 1>{motor_speed_derivative(motor, command, x[0])};
  };
  std::array<double, 1> x{n0};
  const int steps = 3000;
  const double dt = motor.time_constant_s / steps;
  for (int k = 0; k < steps; ++k) x = test::rk4_step(rhs, k * dt, x, dt);
  const double fraction = (x[0] - n0) / (command - n0);
  EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 1e-10);  // 0.632...
  // Commands beyond the speed range are clamped.
  EXPECT_NEAR(motor_speed_derivative(motor, 1e3, motor.speed_max_rps), 0.0, 1e-15);
  EXPECT_EQ(motor_speed_command(motor, 1.5), motor.speed_max_rps);
  EXPECT_EQ(motor_speed_command(motor, -0.5), motor.speed_min_rps);
}

TEST(Propulsion, CounterRotatingPairCancelsTheTorqueReaction) {
  const PropulsionParams p = shipped();
  const PropellerLoads l = propeller_loads(p.table, 1.6, 10.0, 10.0, 1.225);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (const auto& prop : p.propellers) {
    const Wrench w = propeller_wrench_b(prop, l);
    force += w.force_b_n;
    moment += w.moment_b_nm;
    // r x F plus the reaction along the axis, whose sign follows the spin.
    const Eigen::Vector3d reaction = w.moment_b_nm - prop.position_b_m.cross(w.force_b_n);
    EXPECT_NEAR(reaction.norm(), l.torque_nm, 1e-12);
    const double sign = prop.spin_direction == SpinDirection::kClockwise ? -1.0 : 1.0;
    EXPECT_NEAR(reaction.dot(prop.thrust_axis_b), sign * l.torque_nm, 1e-12);
  }
  EXPECT_NEAR(force.x(), 2.0 * l.thrust_n, 1e-12);
  EXPECT_NEAR(moment.x(), 0.0, 1e-12);  // roll: symmetric positions, opposite spins
  EXPECT_NEAR(moment.z(), 0.0, 1e-12);  // yaw: symmetric thrust
}

TEST(Propulsion, AxialAirspeedIncludesTheRotationOfTheBody) {
  Propeller prop;
  prop.position_b_m = {0.0, 3.5, 0.0};
  const Eigen::Vector3d v(10.0, 0.0, 0.0);
  const Eigen::Vector3d yaw_rate(0.0, 0.0, 0.2);  // right wing moves backwards
  EXPECT_NEAR(propeller_axial_airspeed_mps(prop, v, yaw_rate), 10.0 - 0.2 * 3.5, 1e-14);
}

TEST_F(PropulsionInput, ValidFileLoadsAndNormalisesTheAxis) {
  table(12);
  const PropulsionParams p = load_propulsion(yaml(kValidYaml));
  EXPECT_EQ(p.propellers.at(0).thrust_axis_b, Eigen::Vector3d::UnitX());
  EXPECT_EQ(p.table.advance_ratio().size(), 12u);
}

TEST_F(PropulsionInput, BadInputNamesTheKey) {
  const auto expect_key = [&](const std::string& text, const std::string& key) {
    try {
      (void)load_propulsion(yaml(text));
      ADD_FAILURE() << "expected InputError for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  table(12);
  std::string text = kValidYaml;
  expect_key(std::string(kValidYaml) + "extra: 1\n", "extra");
  expect_key(text.replace(text.find("0.3"), 3, "-1"), "motor.time_constant_s");
  text = kValidYaml;
  expect_key(text.replace(text.find("speed_max_rps: 12"), 17, "speed_max_rps: 0"),
             "motor.speed_max_rps");
  text = kValidYaml;
  expect_key(text.replace(text.find("spin: cw"), 8, "spin: left"), "propellers.0.spin");
  text = kValidYaml;
  expect_key(text.replace(text.find("[2, 0, 0]"), 9, "[0, 0, 0]"), "propellers.0.thrust_axis_b");
  text = kValidYaml;
  expect_key(text.replace(text.find("-0.2\nwindmill_power"), 4, "0.5"),
             "windmill_thrust_coefficient");
  table(6);  // too few rows
  expect_key(kValidYaml, "advance_ratio");
  table(12, false);  // J not increasing at row 6
  expect_key(kValidYaml, "advance_ratio row 6");
}

}  // namespace
}  // namespace hale::models
