#include "models/aircraft.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/error.hpp"

namespace hale::models {
namespace {
constexpr double kPi = std::numbers::pi;

// Ranges of aircraft.yaml, wide enough for any flexible aircraft from a model glider to a
// Helios-class 75 m, 700 kg flying wing or a transport aircraft; a unit slip is still refused.
constexpr double kMaxAreaM2 = 1e4;
constexpr double kMaxSpanM = 500.0;
constexpr double kMaxChordM = 100.0;
constexpr double kMaxMassKg = 1e6;
constexpr double kMaxInertiaKgm2 = 1e10;

// Keys of aircraft.yaml that name another data file; overrides "structure.x.y" go to that file.
constexpr std::array<const char*, 4> kFileKeys = {"structure", "propulsion", "actuators",
                                                  "sensors"};

struct SplitOverrides {
  Overrides own;
  std::map<std::string, Overrides> by_file;
};

SplitOverrides split_overrides(const Overrides& all) {
  SplitOverrides out;
  for (const auto& o : all) {
    const auto dot = o.path.find('.');
    const std::string head = o.path.substr(0, dot);
    bool to_file = false;
    for (const char* k : kFileKeys) to_file = to_file || (head == k && dot != std::string::npos);
    if (to_file)
      out.by_file[head].push_back({o.path.substr(dot + 1), o.value});
    else
      out.own.push_back(o);
  }
  return out;
}

YAML::Node load_referenced(const std::string& file, const Overrides& overrides) {
  YAML::Node node = load_yaml_file(file);
  apply_overrides(node, overrides, file);
  return node;
}

Eigen::Vector3d vector3(const YamlMap& m, const std::string& key) {
  const auto v = m.numbers(key);
  if (v.size() != 3)
    m.fail(key, std::to_string(v.size()) + " values", "a list of 3 numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}

// Thin-airfoil flap theory (Abbott & von Doenhoff; Anderson, Fundamentals of Aerodynamics 4.8):
// hinge at x/c = 1 - cf, theta_h = acos(2 cf - 1), lift effectiveness tau = 1 - (theta_h - sin)/pi,
// quarter-chord moment dCm/ddelta = -sin(theta_h) (1 - cos(theta_h)) / 2.
void control_effectiveness(double chord_fraction, double lift_slope, double factor, double& dcl,
                           double& dcm) {
  const double th = std::acos(2.0 * chord_fraction - 1.0);
  const double tau = 1.0 - (th - std::sin(th)) / kPi;
  dcl = factor * lift_slope * tau;
  dcm = -factor * 0.5 * std::sin(th) * (1.0 - std::cos(th));
}

RigidBodyMass read_mass(const YamlMap& top, const ModalModel& structure) {
  const YamlMap m = top.map("mass");
  RigidBodyMass out;
  if (m.has("source")) {
    m.allow_only({"source"});
    (void)m.choice("source", {"structure"});
    out.properties = structure.mass_properties();
  } else {
    m.allow_only({"mass_kg", "cg_m", "inertia_kgm2"});
    out.properties.mass_kg = m.positive_at_most("mass_kg", kMaxMassKg);
    out.properties.cg_b_m = vector3(m, "cg_m");
    const YamlMap in = m.map("inertia_kgm2");
    in.allow_only({"ixx", "iyy", "izz", "ixz"});
    const double ixz = in.number("ixz", 0.0);
    Eigen::Matrix3d inertia;
    const double ixx = in.positive_at_most("ixx", kMaxInertiaKgm2);
    const double iyy = in.positive_at_most("iyy", kMaxInertiaKgm2);
    const double izz = in.positive_at_most("izz", kMaxInertiaKgm2);
    inertia << ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz;
    out.properties.inertia_cg_kgm2 = inertia;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(out.properties.inertia_cg_kgm2);
  if (llt.info() != Eigen::Success)
    throw InputError(top.file(), "mass.inertia_kgm2", "", "a positive definite inertia tensor");
  out.inertia_inverse = out.properties.inertia_cg_kgm2.inverse();
  return out;
}

// The uncertainty factors, in file order: key, member and the range a file may give.
struct FactorKey {
  const char* key;
  double UncertaintyFactors::*factor;
  double lo, hi;
};
constexpr std::array<FactorKey, 7> kFactorKeys = {{
    {"cm_alpha_factor", &UncertaintyFactors::cm_alpha, 0.0, 10.0},
    {"cm_q_factor", &UncertaintyFactors::cm_q, 0.0, 10.0},
    {"cl_alpha_factor", &UncertaintyFactors::cl_alpha, 0.1, 10.0},
    {"cd0_factor", &UncertaintyFactors::cd0, 0.1, 10.0},
    {"stiffness_factor", &UncertaintyFactors::stiffness, 0.05, 20.0},
    {"damping_factor", &UncertaintyFactors::damping, 0.0, 20.0},
    {"actuator_bandwidth_factor", &UncertaintyFactors::actuator_bandwidth, 0.05, 20.0},
}};

// YamlMap::allow_only takes a braced list: the table's keys as one.
template <std::size_t... I>
void allow_only_factor_keys(const YamlMap& m, std::index_sequence<I...>) {
  m.allow_only({kFactorKeys[I].key...});
}

UncertaintyFactors read_uncertainty(const YamlMap& top) {
  UncertaintyFactors u;
  if (!top.has("uncertainty")) return u;
  const YamlMap m = top.map("uncertainty");
  allow_only_factor_keys(m, std::make_index_sequence<kFactorKeys.size()>());
  for (const FactorKey& f : kFactorKeys) u.*f.factor = m.number_in(f.key, f.lo, f.hi, u.*f.factor);
  return u;
}

}  // namespace

void stack_strip_shapes(Aircraft& aircraft) {
  aircraft.strip_shapes.resize(6 * static_cast<Eigen::Index>(aircraft.strips.size()),
                               aircraft.n_modes);
  for (std::size_t i = 0; i < aircraft.strips.size(); ++i) {
    const auto row = 6 * static_cast<Eigen::Index>(i);
    aircraft.strip_shapes.middleRows<3>(row) = aircraft.strips[i].shape_translation;
    aircraft.strip_shapes.middleRows<3>(row + 3) = aircraft.strips[i].shape_rotation;
  }
}

UncertaintyFactors apply_uncertainty_overrides(const UncertaintyFactors& base,
                                               const Overrides& overrides,
                                               const std::string& file) {
  YAML::Node root;
  YAML::Node u = root["uncertainty"];
  for (const FactorKey& f : kFactorKeys) u[f.key] = base.*f.factor;
  apply_overrides(root, overrides, file);
  return read_uncertainty(YamlMap(root, file));
}

namespace {

ModeShapeAtPoint shape_for(const ModalModel& structure, Attachment attachment, double y_m,
                           const Eigen::Vector3d& point_datum, const std::string& file,
                           const std::string& what) {
  try {
    return attachment == Attachment::kBeam
               ? structure.shape_on_beam(y_m, point_datum)
               : structure.shape_at_node_rigid(structure.centre_node(), point_datum);
  } catch (const std::out_of_range&) {
    throw InputError(file, what, std::to_string(y_m) + " m",
                     "a spanwise position inside the structural beam grid");
  }
}

void build_surfaces(const YamlMap& top, Aircraft& ac) {
  const YamlList list = top.list("surfaces");
  if (list.size() == 0 || list.size() > kMaxSurfaces)
    throw InputError(top.file(), "surfaces", std::to_string(list.size()),
                     "1 to " + std::to_string(kMaxSurfaces) + " surfaces, the wing first");
  std::map<std::string, int> polar_index;
  const Eigen::Vector3d cg = ac.mass.properties.cg_b_m;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YamlMap node = list.map(k);
    const SurfaceDefinition def = load_surface(node);
    for (const auto& other : ac.surfaces)
      if (other.name == def.name) node.fail("name", def.name, "a name not used by another surface");
    if (!polar_index.count(def.airfoil_file)) {
      polar_index[def.airfoil_file] = static_cast<int>(ac.polars.size());
      ac.polars.push_back(load_airfoil_polar(def.airfoil_file));
    }
    SurfaceInfo info;
    info.name = def.name;
    info.polar = polar_index[def.airfoil_file];
    info.first_strip = static_cast<int>(ac.strips.size());
    info.area_m2 = surface_area_m2(def);
    info.span_m = surface_span_m(def);
    info.aspect_ratio = info.span_m * info.span_m / info.area_m2;
    info.induced_factor = 1.0 / (kPi * def.oswald_efficiency * info.aspect_ratio);
    const AirfoilPolar& polar = ac.polars[static_cast<std::size_t>(info.polar)];
    const auto strips = discretise_surface(def);
    info.vertical = std::abs(strips.front().span_axis.z()) > std::abs(strips.front().span_axis.y());
    for (const auto& g : strips) {
      Strip st;
      st.surface = static_cast<int>(k);
      st.r_b = g.quarter_chord_m - cg;
      st.chord_b = g.chord_axis;
      st.span_b = g.span_axis;
      st.normal_b = g.normal_axis;
      st.chord_m = g.chord_m;
      st.area_m2 = g.chord_m * g.width_m;
      st.span_position_m = g.side * g.span_position_m;
      if (g.control_chord_fraction > 0.0) {
        st.control = def.control.control;
        st.control_sign = (def.control.antisymmetric && g.side < 0) ? -1.0 : 1.0;
        control_effectiveness(g.control_chord_fraction, polar.lift_slope_per_rad(),
                              def.control.effectiveness_factor, st.dcl_dcontrol, st.dcm_dcontrol);
      }
      const auto shape = shape_for(ac.structure, def.attachment, g.quarter_chord_m.y(),
                                   g.quarter_chord_m, node.file(), node.key_path("stations"));
      st.shape_translation = shape.translation;
      st.shape_rotation = shape.rotation;
      ac.strips.push_back(std::move(st));
    }
    info.strip_count = static_cast<int>(strips.size());
    ac.surfaces.push_back(info);
  }
}

void read_aerodynamics(const YamlMap& top, Aircraft& ac) {
  const YamlMap a = top.map("aerodynamics");
  a.allow_only(
      {"ground_effect", "unsteady", "downwash", "fuselage_drag_area_m2", "fuselage_drag_point_m"});
  ac.aero.ground_effect = a.flag("ground_effect", true);
  ac.aero.unsteady = a.flag("unsteady", false);
  ac.aero.fuselage_drag_area_m2 = a.number_in("fuselage_drag_area_m2", 0.0, 100.0, 0.0);
  if (a.has("fuselage_drag_point_m"))
    ac.aero.fuselage_drag_point_b = vector3(a, "fuselage_drag_point_m") - ac.mass.properties.cg_b_m;
  if (!a.has("downwash")) return;
  const YamlMap d = a.map("downwash");
  d.allow_only({"surface", "source", "factor"});
  const auto find = [&](const std::string& key) {
    const std::string name = d.text(key);
    for (std::size_t k = 0; k < ac.surfaces.size(); ++k)
      if (ac.surfaces[k].name == name) return static_cast<int>(k);
    d.fail(key, name, "the name of a surface");
  };
  const int receiver = find("surface");
  const int source = find("source");
  if (source >= receiver)
    d.fail("source", d.text("source"), "a surface listed before the one it sets the downwash of");
  SurfaceInfo& info = ac.surfaces[static_cast<std::size_t>(receiver)];
  info.downwash_source = source;
  info.downwash_factor = d.number_in("factor", 0.0, 3.0, 1.0);
  // Area-weighted mean quarter chord of each surface along x.
  const auto mean_x = [&](int k) {
    const SurfaceInfo& sf = ac.surfaces[static_cast<std::size_t>(k)];
    double ax = 0.0, area = 0.0;
    for (int j = sf.first_strip; j < sf.first_strip + sf.strip_count; ++j) {
      const Strip& st = ac.strips[static_cast<std::size_t>(j)];
      ax += st.area_m2 * st.r_b.x();
      area += st.area_m2;
    }
    return ax / area;
  };
  info.downwash_lag_distance_m = mean_x(source) - mean_x(receiver);
  if (ac.aero.unsteady && !(info.downwash_lag_distance_m > 0.0))
    d.fail("surface", d.text("surface"),
           "a surface behind its downwash source (the unsteady model lags the wake over the "
           "distance)");
}

void read_loads(const YamlMap& top, Aircraft& ac) {
  if (!top.has("loads")) return;
  const YamlMap l = top.map("loads");
  l.allow_only({"stations_y_m"});
  const auto ys = l.numbers("stations_y_m");
  const double half_span = ac.reference.span_m / 2.0;
  for (std::size_t i = 0; i < ys.size(); ++i) {
    if (ys[i] < 0.0 || ys[i] >= half_span)
      throw InputError(top.file(), "loads.stations_y_m." + std::to_string(i), std::to_string(ys[i]),
                       "a right-wing station in [0, half span)");
    LoadStation s;
    s.y_m = ys[i];
    s.point_b = ac.structure.axis_position_b_m(ys[i]) - ac.mass.properties.cg_b_m;
    ac.load_stations.push_back(s);
  }
  // Structural masses outboard of the cuts: every beam node off the centre line.
  const auto& nodes = ac.structure.node_positions_b_m();
  const auto& masses = ac.structure.node_masses_kg();
  for (int i = 0; i < ac.structure.node_count(); ++i) {
    if (std::abs(nodes(1, i)) < 1e-9 || masses(i) <= 0.0) continue;
    MassPoint p;
    p.mass_kg = masses(i);
    p.r_b = nodes.col(i) - ac.mass.properties.cg_b_m;
    p.y_m = nodes(1, i);
    p.shape_translation = ac.structure.node_shape(i).translation;
    ac.wing_masses.push_back(std::move(p));
  }
}

void install_propellers(const std::string& file, Aircraft& ac) {
  for (const auto& p : ac.propulsion.propellers) {
    PropellerInstallation inst;
    inst.propeller = p;
    inst.r_b = p.position_b_m - ac.mass.properties.cg_b_m;
    const bool on_wing = std::abs(p.position_b_m.y()) > 0.5;
    inst.shape_translation =
        shape_for(ac.structure, on_wing ? Attachment::kBeam : Attachment::kRigid,
                  p.position_b_m.y(), p.position_b_m, file, "propellers." + p.name + ".position_m")
            .translation;
    ac.propellers.push_back(std::move(inst));
  }
}

}  // namespace

std::shared_ptr<const Aircraft> load_aircraft(const std::string& path, const Overrides& overrides) {
  const SplitOverrides split = split_overrides(overrides);
  YAML::Node root = load_yaml_file(path);
  apply_overrides(root, split.own, path);
  const YamlMap top(root, path);
  top.allow_only({"name", "reference", "mass", "surfaces", "aerodynamics", "structure",
                  "propulsion", "actuators", "sensors", "imu_position_m", "ground_clearance_m",
                  "uncertainty", "loads"});
  const auto file_overrides = [&](const char* key) {
    const auto it = split.by_file.find(key);
    return it == split.by_file.end() ? Overrides{} : it->second;
  };
  const UncertaintyFactors uncertainty = read_uncertainty(top);
  const StructureDefinition structure =
      load_structure_file(top.file_path("structure"), file_overrides("structure"));
  const std::string prop_file = top.file_path("propulsion");
  auto ac = std::make_shared<Aircraft>(
      build_modal_model(structure, {uncertainty.stiffness, uncertainty.damping}),
      load_propulsion(
          YamlMap(load_referenced(prop_file, file_overrides("propulsion")), prop_file)));
  ac->uncertainty = uncertainty;
  ac->file = path;
  ac->name = top.text("name");
  const YamlMap ref = top.map("reference");
  ref.allow_only({"area_m2", "span_m", "chord_m"});
  ac->reference = {ref.positive_at_most("area_m2", kMaxAreaM2),
                   ref.positive_at_most("span_m", kMaxSpanM),
                   ref.positive_at_most("chord_m", kMaxChordM)};
  ac->n_modes = ac->structure.mode_count();

  ac->mass = read_mass(top, ac->structure);
  build_surfaces(top, *ac);
  stack_strip_shapes(*ac);
  read_aerodynamics(top, *ac);
  read_loads(top, *ac);
  install_propellers(prop_file, *ac);

  const std::string act_file = top.file_path("actuators");
  const ActuatorSet act =
      load_actuators(YamlMap(load_referenced(act_file, file_overrides("actuators")), act_file));
  ac->actuators[static_cast<std::size_t>(Control::kElevator)] = act.elevator;
  ac->actuators[static_cast<std::size_t>(Control::kAileron)] = act.aileron;
  ac->actuators[static_cast<std::size_t>(Control::kRudder)] = act.rudder;

  const std::string sensor_file = top.file_path("sensors");
  ac->sensors =
      load_sensors(YamlMap(load_referenced(sensor_file, file_overrides("sensors")), sensor_file));

  const Eigen::Vector3d imu =
      top.has("imu_position_m") ? vector3(top, "imu_position_m") : ac->mass.properties.cg_b_m;
  ac->imu_r_b = imu - ac->mass.properties.cg_b_m;
  const auto imu_shape = ac->structure.shape_at_node_rigid(ac->structure.centre_node(), imu);
  ac->imu_shape_rotation = imu_shape.rotation;
  ac->imu_shape_translation = imu_shape.translation;
  ac->ground_clearance_m = top.number_in("ground_clearance_m", 0.0, 10.0, 0.3);
  return ac;
}

}  // namespace hale::models
