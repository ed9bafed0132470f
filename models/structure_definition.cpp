#include "models/structure_definition.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "models/beam_fe.hpp"

namespace hale::models {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Axial stiffness when a station gives none: 1000 m^-2 times the larger bending stiffness, the
// EA/EI ratio of a thin-walled tube of 4.5 cm radius, so axial modes lie far above bending ones.
constexpr double kDefaultAxialPerBending_m2 = 1000.0;

// Ranges of structure.yaml, wide enough for any flexible wing: the shipped 27 m HALE wing has
// EI_flap 1.2e4-1.8e5 N m^2 and 1.4-2.5 kg/m, the Goland wing 9.8e6 N m^2 and 36 kg/m, a transport
// wing root 1e10-1e11 N m^2 and a few t/m.
constexpr double kMaxStiffness = 1e12;  // EI, GJ in N m^2, EA in N
constexpr double kMaxMassPerLengthKgpm = 1e5;
constexpr double kMaxTorsionalInertiaKgm2pm = 1e6;
constexpr double kMaxCgOffsetM = 10.0;  // |offset|: a fraction of a chord
constexpr double kMaxMassKg = 1e6;
constexpr double kMaxInertiaKgm2 = 1e10;
constexpr int kMaxModes = 1000;

BeamStation read_station(const YamlMap& s) {
  s.allow_only({"y_m", "elastic_axis_x_m", "elastic_axis_z_m", "ei_flap_nm2", "ei_lag_nm2",
                "gj_nm2", "ea_n", "mass_per_length_kgpm", "torsional_inertia_kgm2pm",
                "cg_offset_m"});
  BeamStation st;
  st.y_m = s.number("y_m");
  st.elastic_axis_x_m = s.number("elastic_axis_x_m", 0.0);
  st.elastic_axis_z_m = s.number("elastic_axis_z_m", 0.0);
  st.ei_flap_nm2 = s.positive_at_most("ei_flap_nm2", kMaxStiffness);
  st.ei_lag_nm2 = s.positive_at_most("ei_lag_nm2", kMaxStiffness);
  st.gj_nm2 = s.positive_at_most("gj_nm2", kMaxStiffness);
  st.ea_n = s.positive_at_most(
      "ea_n", kMaxStiffness, kDefaultAxialPerBending_m2 * std::max(st.ei_flap_nm2, st.ei_lag_nm2));
  st.mass_per_length_kgpm = s.positive_at_most("mass_per_length_kgpm", kMaxMassPerLengthKgpm);
  st.torsional_inertia_kgm2pm =
      s.positive_at_most("torsional_inertia_kgm2pm", kMaxTorsionalInertiaKgm2pm);
  st.cg_offset_m = s.number_in("cg_offset_m", -kMaxCgOffsetM, kMaxCgOffsetM, 0.0);
  const double offset_inertia = st.mass_per_length_kgpm * st.cg_offset_m * st.cg_offset_m;
  if (st.torsional_inertia_kgm2pm < offset_inertia)
    s.fail("torsional_inertia_kgm2pm", num(st.torsional_inertia_kgm2pm),
           "at least mass_per_length_kgpm * cg_offset_m^2 = " + num(offset_inertia) +
               " (the inertia of the offset section CG alone)");
  return st;
}

LumpedMass read_lumped_mass(const YamlMap& s, double y_lo, double y_hi) {
  s.allow_only({"name", "mass_kg", "position_b_m", "ixx_kgm2", "iyy_kgm2", "izz_kgm2", "ixz_kgm2",
                "attach_y_m"});
  LumpedMass m;
  m.name = s.text("name");
  m.mass_kg = s.positive_at_most("mass_kg", kMaxMassKg);
  const auto p = s.numbers("position_b_m");
  if (p.size() != 3) s.fail("position_b_m", std::to_string(p.size()) + " values", "[x, y, z]");
  m.position_b_m = Eigen::Vector3d(p[0], p[1], p[2]);
  const double ixx = s.number_in("ixx_kgm2", 0.0, kMaxInertiaKgm2, 0.0);
  const double iyy = s.number_in("iyy_kgm2", 0.0, kMaxInertiaKgm2, 0.0);
  const double izz = s.number_in("izz_kgm2", 0.0, kMaxInertiaKgm2, 0.0);
  const double ixz = s.number("ixz_kgm2", 0.0);
  m.inertia_cg_kgm2 << ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.inertia_cg_kgm2,
                                                           Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff()))
    s.fail("ixz_kgm2", num(ixz), "|ixz| <= sqrt(ixx * izz) (a positive semi-definite inertia)");
  m.attach_y_m = s.number("attach_y_m", m.position_b_m.y());
  if (m.attach_y_m < y_lo - 1e-9 || m.attach_y_m > y_hi + 1e-9)
    s.fail("attach_y_m", num(m.attach_y_m),
           "a station on the beam, in [" + num(y_lo) + ", " + num(y_hi) + "] m");
  return m;
}

BeamStructure read_beam(const YamlMap& root) {
  root.allow_only({"type", "beam", "lumped_masses", "modes"});
  BeamStructure b;
  const YamlMap beam = root.map("beam");
  beam.allow_only({"symmetric", "support", "elements_per_half_wing", "stations"});
  b.symmetric = beam.flag("symmetric", true);
  b.support = beam.choice("support", {"free", "cantilever"}, "free") == "free"
                  ? BeamSupport::free
                  : BeamSupport::cantilever;
  b.elements_per_half_wing = beam.integer("elements_per_half_wing");
  if (b.elements_per_half_wing < 1 || b.elements_per_half_wing > 400)
    beam.fail("elements_per_half_wing", std::to_string(b.elements_per_half_wing),
              "an integer in [1, 400]");

  const YamlList stations = beam.list("stations");
  if (stations.size() < 2)
    beam.fail("stations", std::to_string(stations.size()) + " stations", "at least 2 stations");
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const YamlMap s = stations.map(i);
    b.stations.push_back(read_station(s));
    if (i == 0 && b.symmetric && b.stations[0].y_m != 0.0)
      s.fail("y_m", num(b.stations[0].y_m), "0 (a mirrored half wing starts at the root)");
    if (i > 0 && !(b.stations[i].y_m > b.stations[i - 1].y_m))
      s.fail("y_m", num(b.stations[i].y_m),
             "a value above the previous station's " + num(b.stations[i - 1].y_m) +
                 " (stations strictly increasing in y)");
  }
  const double y_hi = b.stations.back().y_m;
  const double y_lo = b.symmetric ? -y_hi : b.stations.front().y_m;

  if (root.has("lumped_masses")) {
    const YamlList masses = root.list("lumped_masses");
    for (std::size_t i = 0; i < masses.size(); ++i)
      b.lumped_masses.push_back(read_lumped_mass(masses.map(i), y_lo, y_hi));
  }

  const YamlMap modes = root.map("modes");
  modes.allow_only({"count", "damping_ratio"});
  b.mode_count = modes.integer("count");
  if (b.mode_count < 1 || b.mode_count > kMaxModes)
    modes.fail("count", std::to_string(b.mode_count),
               "an integer in [1, " + std::to_string(kMaxModes) + "]");
  if (modes.node()["damping_ratio"].IsSequence()) {
    b.damping_ratios = modes.numbers("damping_ratio");
    if (static_cast<int>(b.damping_ratios.size()) != b.mode_count)
      modes.fail("damping_ratio", std::to_string(b.damping_ratios.size()) + " values",
                 "one value or " + std::to_string(b.mode_count) + " (modes.count)");
    for (std::size_t i = 0; i < b.damping_ratios.size(); ++i)
      if (!(b.damping_ratios[i] >= 0.0 && b.damping_ratios[i] < 1.0))
        modes.fail("damping_ratio." + std::to_string(i), num(b.damping_ratios[i]),
                   "a ratio in [0, 1)");
  } else {
    const double zeta = modes.number("damping_ratio");
    if (!(zeta >= 0.0 && zeta < 1.0))
      modes.fail("damping_ratio", modes.text("damping_ratio"), "a ratio in [0, 1)");
    b.damping_ratios.assign(static_cast<std::size_t>(b.mode_count), zeta);
  }
  return b;
}

}  // namespace

StructureDefinition load_structure(const YamlMap& root) {
  StructureDefinition def{root.file(), BeamStructure{}};
  if (root.choice("type", {"beam", "modal"}) == "modal") {
    root.allow_only({"type", "modal"});
    def.source = read_modal_import(root.map("modal"));
  } else {
    def.source = read_beam(root);
  }
  return def;
}

StructureDefinition load_structure_file(const std::string& path, const Overrides& overrides) {
  YAML::Node node = load_yaml_file(path);
  apply_overrides(node, overrides, path);
  return load_structure(YamlMap(node, path));
}

ModalModel build_modal_model(const StructureDefinition& definition,
                             const ModalUncertainty& uncertainty) {
  if (const auto* imported = std::get_if<ModalModel>(&definition.source))
    return imported->scaled(uncertainty.stiffness_factor, uncertainty.damping_factor);
  const auto& beam = std::get<BeamStructure>(definition.source);
  const BeamFeModel fe = assemble_beam(beam, definition.file);
  const BeamModes modes = solve_modes(fe, beam.mode_count);
  return make_modal_model(fe, modes, beam.damping_ratios)
      .scaled(uncertainty.stiffness_factor, uncertainty.damping_factor);
}

}  // namespace hale::models
