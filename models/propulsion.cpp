#include "models/propulsion.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <string_view>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::models {
namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Linear in the table, held below it, extrapolated above it and limited at the windmilling value.
double table_value(std::span<const double> j, std::span<const double> y, double limit,
                   double advance_ratio) noexcept {
  Segment s = locate(j, advance_ratio);
  if (s.weight < 0.0) s.weight = 0.0;
  return std::max(interpolate(y, s), limit);
}

// Ranges of propulsion.yaml: room for any propeller aircraft, from a hand-launched drone to a
// turboprop, while a unit slip (rpm for rev/s, mm for m) is refused.
constexpr double kMaxCoefficient = 1.0;  // |C_T|, |C_P| of the windmilling limits
constexpr double kMaxTimeConstantS = 100.0;
constexpr double kMaxSpeedRps = 1000.0;  // 60000 rpm
constexpr double kMaxDiameterM = 20.0;
constexpr std::size_t kMaxPropellers = 100;

// A required number in (lo, hi]; `lo_text` names the lower bound for the message.
double above_at_most(const YamlMap& m, const std::string& key, double lo, double hi,
                     const std::string& lo_text) {
  const double v = m.number(key);
  if (!(v > lo && v <= hi)) {
    std::ostringstream e;
    e << "a number in (" << lo_text << ", " << hi << "] (> " << lo_text << " and at most " << hi
      << ")";
    m.fail(key, m.text(key), e.str());
  }
  return v;
}

Eigen::Vector3d vector3(const YamlMap& map, const std::string& key) {
  const auto v = map.numbers(key);
  if (v.size() != 3) map.fail(key, std::to_string(v.size()) + " numbers", "a list of 3 numbers");
  return {v[0], v[1], v[2]};
}

}  // namespace

PropellerTable::PropellerTable(std::vector<double> advance_ratio,
                               std::vector<double> thrust_coefficient,
                               std::vector<double> power_coefficient,
                               double windmill_thrust_coefficient,
                               double windmill_power_coefficient, const std::string& source)
    : j_(std::move(advance_ratio)),
      ct_(std::move(thrust_coefficient)),
      cp_(std::move(power_coefficient)),
      ct_windmill_(windmill_thrust_coefficient),
      cp_windmill_(windmill_power_coefficient) {
  require_strictly_increasing(j_, source, "advance_ratio", kMinRows);
  if (ct_.size() != j_.size() || cp_.size() != j_.size()) {
    throw InputError(source, "thrust_coefficient", std::to_string(ct_.size()) + " rows",
                     std::to_string(j_.size()) + " rows as advance_ratio");
  }
  for (const auto* column : {&ct_, &cp_}) {
    for (std::size_t i = 0; i < column->size(); ++i) {
      if (!std::isfinite((*column)[i])) {
        throw InputError(source, (column == &ct_ ? "thrust_coefficient" : "power_coefficient"),
                         number_text((*column)[i]), "a finite number");
      }
    }
  }
  const std::size_t last = j_.size() - 1;
  if (ct_[last] > ct_[last - 1]) {
    throw InputError(source, "thrust_coefficient", number_text(ct_[last]),
                     "a last row not above the one before (C_T must fall towards windmilling)");
  }
  if (cp_[last] > cp_[last - 1]) {
    throw InputError(source, "power_coefficient", number_text(cp_[last]),
                     "a last row not above the one before (C_P must fall towards windmilling)");
  }
  if (!std::isfinite(ct_windmill_) || ct_windmill_ > ct_[last]) {
    throw InputError(source, "windmill_thrust_coefficient", number_text(ct_windmill_),
                     "a value not above the last C_T of the table, " + number_text(ct_[last]));
  }
  if (!std::isfinite(cp_windmill_) || cp_windmill_ > cp_[last]) {
    throw InputError(source, "windmill_power_coefficient", number_text(cp_windmill_),
                     "a value not above the last C_P of the table, " + number_text(cp_[last]));
  }
}

double PropellerTable::ct(double advance_ratio) const noexcept {
  return table_value(j_, ct_, ct_windmill_, advance_ratio);
}

double PropellerTable::cp(double advance_ratio) const noexcept {
  return table_value(j_, cp_, cp_windmill_, advance_ratio);
}

PropellerTable load_propeller_table(const std::string& csv_path, double windmill_thrust_coefficient,
                                    double windmill_power_coefficient) {
  const CsvTable csv = read_csv(csv_path);
  csv.allow_only(csv_path, {"advance_ratio", "thrust_coefficient", "power_coefficient"});
  // J = V / (n D) of a propeller table stays below a few units; C_T and C_P below one.
  const auto column = [&](const char* name) {
    const bool j = std::string_view(name) == "advance_ratio";
    const Eigen::VectorXd c = csv.col_in(name, csv_path, j ? 0.0 : -1.0, j ? 10.0 : 1.0);
    return std::vector<double>(c.data(), c.data() + c.size());
  };
  return {column("advance_ratio"),     column("thrust_coefficient"), column("power_coefficient"),
          windmill_thrust_coefficient, windmill_power_coefficient,   csv_path};
}

PropulsionParams load_propulsion(const YamlMap& root) {
  root.allow_only({"propeller_table", "windmill_thrust_coefficient", "windmill_power_coefficient",
                   "motor", "propellers"});
  const double ct_windmill =
      root.number_in("windmill_thrust_coefficient", -kMaxCoefficient, kMaxCoefficient);
  const double cp_windmill =
      root.number_in("windmill_power_coefficient", -kMaxCoefficient, kMaxCoefficient);
  const std::string csv_path = root.file_path("propeller_table");
  PropellerTable table = [&] {
    try {
      return load_propeller_table(csv_path, ct_windmill, cp_windmill);
    } catch (const InputError& e) {
      // The windmilling limits live in the YAML file: report them there.
      if (e.key() == "windmill_thrust_coefficient" || e.key() == "windmill_power_coefficient") {
        root.fail(e.key(), number_text(root.number(e.key())),
                  "a value not above the last row of " + csv_path);
      }
      throw;
    }
  }();

  const YamlMap motor_map = root.map("motor");
  motor_map.allow_only({"time_constant_s", "speed_min_rps", "speed_max_rps"});
  MotorParams motor;
  motor.time_constant_s = above_at_most(motor_map, "time_constant_s", 0.0, kMaxTimeConstantS, "0");
  motor.speed_min_rps = motor_map.number_in("speed_min_rps", 0.0, kMaxSpeedRps);
  motor.speed_max_rps = above_at_most(motor_map, "speed_max_rps", motor.speed_min_rps, kMaxSpeedRps,
                                      "speed_min_rps = " + number_text(motor.speed_min_rps));

  const YamlList list = root.list("propellers");
  if (list.size() == 0 || list.size() > kMaxPropellers)
    root.fail("propellers",
              list.size() == 0 ? "<empty list>" : std::to_string(list.size()) + " propellers",
              "1 to " + std::to_string(kMaxPropellers) + " propellers");
  std::vector<Propeller> propellers;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap p = list.map(i);
    p.allow_only({"name", "position_b_m", "thrust_axis_b", "diameter_m", "spin"});
    Propeller prop;
    prop.name = p.text("name");
    if (!names.insert(prop.name).second)
      p.fail("name", prop.name, "a name unique among propellers");
    prop.position_b_m = vector3(p, "position_b_m");
    const Eigen::Vector3d axis = vector3(p, "thrust_axis_b");
    if (!(axis.norm() > 1e-9)) p.fail("thrust_axis_b", "[0, 0, 0]", "a non-zero vector");
    prop.thrust_axis_b = axis.normalized();
    prop.diameter_m = above_at_most(p, "diameter_m", 0.0, kMaxDiameterM, "0");
    prop.spin_direction = p.choice("spin", {"cw", "ccw"}) == "cw"
                              ? SpinDirection::kClockwise
                              : SpinDirection::kCounterClockwise;
    propellers.push_back(std::move(prop));
  }
  return {std::move(table), std::move(propellers), motor};
}

PropellerLoads propeller_loads(const PropellerTable& table, double diameter_m, double speed_rps,
                               double axial_airspeed_mps, double density_kgpm3) noexcept {
  const double n = std::max(speed_rps, 0.0);
  PropellerLoads out;
  out.advance_ratio = axial_airspeed_mps / (std::max(n, kMinSpeedForAdvanceRatioRps) * diameter_m);
  const double d2 = diameter_m * diameter_m;
  const double rho_n2_d4 = density_kgpm3 * n * n * d2 * d2;
  const double cp = table.cp(out.advance_ratio);
  out.thrust_n = rho_n2_d4 * table.ct(out.advance_ratio);
  out.torque_nm = rho_n2_d4 * diameter_m * cp / (2.0 * std::numbers::pi);
  out.power_w = rho_n2_d4 * diameter_m * n * cp;
  return out;
}

double propeller_axial_airspeed_mps(const Propeller& propeller, const Eigen::Vector3d& v_air_b,
                                    const Eigen::Vector3d& omega_b) noexcept {
  return (v_air_b + omega_b.cross(propeller.position_b_m)).dot(propeller.thrust_axis_b);
}

Wrench propeller_wrench_b(const Propeller& propeller, const PropellerLoads& loads) noexcept {
  Wrench w;
  w.force_b_n = loads.thrust_n * propeller.thrust_axis_b;
  const double spin = propeller.spin_direction == SpinDirection::kClockwise ? 1.0 : -1.0;
  w.moment_b_nm =
      propeller.position_b_m.cross(w.force_b_n) - spin * loads.torque_nm * propeller.thrust_axis_b;
  return w;
}

double motor_speed_command(const MotorParams& motor, double throttle_0_to_1) noexcept {
  return motor.speed_min_rps +
         std::clamp(throttle_0_to_1, 0.0, 1.0) * (motor.speed_max_rps - motor.speed_min_rps);
}

double motor_speed_derivative(const MotorParams& motor, double command_rps,
                              double speed_rps) noexcept {
  const double target = std::clamp(command_rps, motor.speed_min_rps, motor.speed_max_rps);
  return (target - speed_rps) / motor.time_constant_s;
}

}  // namespace hale::models
