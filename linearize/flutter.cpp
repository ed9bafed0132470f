#include "linearize/flutter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>
#include <variant>

#include "common/error.hpp"
#include "models/aircraft.hpp"
#include "models/beam_fe.hpp"
#include "models/unsteady_aero.hpp"

namespace hale::linearize {
namespace {

using std::numbers::pi;
using Complex = std::complex<double>;

// Inputs of models::unsteady_strip_state_space, in its order.
constexpr Eigen::Index kWashInput = 0;
constexpr Eigen::Index kGustInput = 1;
constexpr Eigen::Index kPlungeAccelInput = 2;
constexpr Eigen::Index kPitchRateInput = 3;
constexpr Eigen::Index kPitchAccelInput = 4;
static_assert(models::kUnsteadyStripInputNames[kWashInput] == "wash_34_mps");
static_assert(models::kUnsteadyStripInputNames[kGustInput] == "gust_mps");
static_assert(models::kUnsteadyStripInputNames[kPlungeAccelInput] == "plunge_accel_mps2");
static_assert(models::kUnsteadyStripInputNames[kPitchRateInput] == "pitch_rate_radps");
static_assert(models::kUnsteadyStripInputNames[kPitchAccelInput] == "pitch_accel_radps2");
// Only the Wagner lags are driven by the motion; the Kuessner (gust) lags stay at rest and are
// left out (uncontrollable from the structure, they would only add real roots).
constexpr int kLagsPerStrip = static_cast<int>(models::kWagnerLags);
static_assert(models::kUnsteadyStripStateNames[0] == "wagner_lag_1_mps");

std::string num(double v) {
  std::ostringstream s;
  s << v + 0.0;
  return s.str();
}

void require(bool ok, const std::string& key, double value, const std::string& expected) {
  if (!ok) throw InputError("", key, num(value), expected);
}

double damping_ratio_of(Complex lambda) {
  const double magnitude = std::abs(lambda);
  return magnitude > 0.0 ? -lambda.real() / magnitude : 0.0;
}

// ---- structural model -------------------------------------------------------------------------

// Modes dominated by flap bending and torsion: strip lift does no work on in-plane or axial
// motion of a flat, unswept wing, so those modes would sit unchanged in every sweep.
bool bends_or_twists(const models::BeamFeModel& fe, const Eigen::VectorXd& shape) {
  const auto f = models::strain_energy_fractions(fe, shape);
  return f[static_cast<std::size_t>(models::StrainKind::flap)] +
             f[static_cast<std::size_t>(models::StrainKind::torsion)] >
         0.5;
}

models::BeamModes bending_torsion_modes(const models::BeamFeModel& fe, int mode_count,
                                        const std::string& file, const std::string& modes_key) {
  const auto dofs = static_cast<int>(fe.mass.rows());
  const models::BeamModes all =
      models::solve_modes(fe, dofs - 6);  // every mode of the clamped mesh
  models::BeamModes kept;
  std::vector<Eigen::Index> columns;
  for (Eigen::Index j = 0; j < all.shapes.cols() && static_cast<int>(columns.size()) < mode_count;
       ++j)
    if (bends_or_twists(fe, all.shapes.col(j))) columns.push_back(j);
  if (static_cast<int>(columns.size()) < mode_count)
    throw InputError(file, modes_key, std::to_string(mode_count),
                     "at most " + std::to_string(columns.size()) +
                         " bending and torsion modes (those of this mesh)");
  const auto n = static_cast<Eigen::Index>(columns.size());
  kept.omega_rad_s.resize(n);
  kept.shapes.resize(all.shapes.rows(), n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index j = columns[static_cast<std::size_t>(k)];
    kept.omega_rad_s(k) = all.omega_rad_s(j);
    kept.shapes.col(k) = all.shapes.col(j);
    kept.labels.push_back(all.labels[static_cast<std::size_t>(j)]);
  }
  return kept;
}

// ---- state-space model --------------------------------------------------------------------------

// Per strip: motion inputs u = U_q q + U_qd q_dot + U_qdd q_ddot of the strip model, and the
// generalised-force map G = width [-h; alpha] (lift is up, h down: its virtual work is -L dh).
struct StripKinematics {
  Eigen::MatrixXd u_q, u_qd, u_qdd;  // 5 x n
  Eigen::MatrixXd force_map;         // 2 x n
};

StripKinematics strip_kinematics(const FlutterStrip& s, const models::UnsteadyStripSection& section,
                                 double airspeed_mps) {
  const auto n = s.plunge_m_per_mode.size();
  StripKinematics k{Eigen::MatrixXd::Zero(models::kUnsteadyStripInputs, n),
                    Eigen::MatrixXd::Zero(models::kUnsteadyStripInputs, n),
                    Eigen::MatrixXd::Zero(models::kUnsteadyStripInputs, n),
                    Eigen::MatrixXd::Zero(models::kUnsteadyStripOutputs, n)};
  // w_34 = V alpha + h_dot + b (1/2 - a) alpha_dot, coefficients from the strip model's own
  // definition.
  const double per_alpha =
      models::three_quarter_chord_wash_mps(section, airspeed_mps, 1.0, 0.0, 0.0);
  const double per_plunge_rate =
      models::three_quarter_chord_wash_mps(section, airspeed_mps, 0.0, 1.0, 0.0);
  const double per_pitch_rate =
      models::three_quarter_chord_wash_mps(section, airspeed_mps, 0.0, 0.0, 1.0);
  k.u_q.row(kWashInput) = per_alpha * s.pitch_rad_per_mode;
  k.u_qd.row(kWashInput) =
      per_plunge_rate * s.plunge_m_per_mode + per_pitch_rate * s.pitch_rad_per_mode;
  k.u_qdd.row(kPlungeAccelInput) = s.plunge_m_per_mode;
  k.u_qd.row(kPitchRateInput) = s.pitch_rad_per_mode;
  k.u_qdd.row(kPitchAccelInput) = s.pitch_rad_per_mode;
  k.force_map.row(0) = -s.width_m * s.plunge_m_per_mode;
  k.force_map.row(1) = s.width_m * s.pitch_rad_per_mode;
  return k;
}

models::UnsteadyStripSection section_of(const FlutterStrip& s) {
  models::UnsteadyStripSection section;
  section.semi_chord_m = s.semi_chord_m;
  section.elastic_axis_a = s.elastic_axis_a;
  return section;
}

// ---- mode tracking ------------------------------------------------------------------------------

struct Root {
  Complex eigenvalue;
  Eigen::VectorXcd shape;  // modal-coordinate part, unit norm
};
using Roots = std::vector<Root>;  // one per tracked mode
using RootSolver = std::function<Roots(double airspeed_mps, const Roots& previous)>;

Eigen::VectorXcd unit(const Eigen::VectorXcd& v) {
  const double norm = v.norm();
  return norm > 0.0 ? Eigen::VectorXcd(v / norm) : v;
}

// Modal assurance criterion of two complex shapes (1: the same shape up to a complex factor).
double correlation(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const double den = a.squaredNorm() * b.squaredNorm();
  return den > 0.0 ? std::norm(a.dot(b)) / den : 0.0;
}

// Distance of a candidate root from a tracked one: shape decorrelation plus the relative shift of
// the eigenvalue. Both are small for the continuation of a mode over a small airspeed step.
double tracking_cost(const Root& tracked, const Root& candidate) {
  const double scale = std::max(std::abs(tracked.eigenvalue), 1e-9);
  return (1.0 - correlation(tracked.shape, candidate.shape)) +
         std::abs(candidate.eigenvalue - tracked.eigenvalue) / scale;
}

// Greedy assignment of candidates to tracked modes by increasing cost, each candidate used once.
Roots assign(const Roots& previous, const Roots& candidates) {
  struct Pair {
    double cost;
    std::size_t mode, candidate;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < previous.size(); ++i)
    for (std::size_t c = 0; c < candidates.size(); ++c)
      pairs.push_back({tracking_cost(previous[i], candidates[c]), i, c});
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& x, const Pair& y) { return x.cost < y.cost; });
  Roots out(previous.size());
  std::vector<bool> mode_done(previous.size(), false), used(candidates.size(), false);
  for (const Pair& p : pairs) {
    if (mode_done[p.mode] || used[p.candidate]) continue;
    out[p.mode] = candidates[p.candidate];
    mode_done[p.mode] = used[p.candidate] = true;
  }
  HALE_DEMAND(std::all_of(mode_done.begin(), mode_done.end(), [](bool d) { return d; }),
              "a candidate root for every tracked mode");
  return out;
}

// In-vacuo roots i omega_j with their shapes: the start of the tracking.
Roots structural_roots(const FlutterModel& model) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(model.stiffness_ff,
                                                                      model.mass_ff);
  HALE_DEMAND(eig.info() == Eigen::Success, "structural eigen-solution (validated model)");
  Roots roots;
  for (Eigen::Index j = 0; j < eig.eigenvalues().size(); ++j)
    roots.push_back({Complex(0.0, std::sqrt(std::max(0.0, eig.eigenvalues()(j)))),
                     unit(eig.eigenvectors().col(j).cast<Complex>())});
  return roots;
}

Roots state_space_roots(const FlutterModel& model, double airspeed_mps, double density_kgpm3,
                        const Roots& previous) {
  const AeroelasticStateSpace ss = aeroelastic_state_space(model, airspeed_mps, density_kgpm3);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(ss.a, true);
  if (eig.info() != Eigen::Success)
    throw InputError("", "airspeed_mps", num(airspeed_mps),
                     "an airspeed where the aeroelastic eigenvalues converge");
  Roots candidates;
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) {
    const Complex lambda = eig.eigenvalues()(i);
    if (lambda.imag() < 0.0) continue;  // one of each conjugate pair
    candidates.push_back({lambda, unit(eig.eigenvectors().col(i).head(ss.mode_count))});
  }
  return assign(previous, candidates);
}

// ---- p-k method with Theodorsen's exact function
// -------------------------------------------------

// Generalised aerodynamic forces Q = Q2 p^2 + Q1 p + Q0 (times q) of harmonic motion at the
// frequency omega, from Theodorsen's lift and moment (NACA Report 496) written out per strip:
//   L = pi rho b^2 (h'' + V alpha' - b a alpha'') + a0 rho V b C(k) (V alpha + h' + b (1/2 - a)
//   alpha') M = pi rho b^2 (b a h'' - V b (1/2 - a) alpha' - b^2 (1/8 + a^2) alpha'') + b (1/2 + a)
//   L_c
// with k = omega b / V: an independent derivation of what the state-space model assembles.
struct PkForces {
  Eigen::MatrixXcd q2, q1, q0;
};

PkForces pk_forces(const FlutterModel& model, double airspeed_mps, double density_kgpm3,
                   double omega_radps) {
  const int n = model.mode_count();
  PkForces f{Eigen::MatrixXcd::Zero(n, n), Eigen::MatrixXcd::Zero(n, n),
             Eigen::MatrixXcd::Zero(n, n)};
  const double v = airspeed_mps;
  const double rho = density_kgpm3;
  for (const FlutterStrip& s : model.strips) {
    const double b = s.semi_chord_m;
    const double a = s.elastic_axis_a;
    const Eigen::RowVectorXd& h = s.plunge_m_per_mode;
    const Eigen::RowVectorXd& al = s.pitch_rad_per_mode;
    const Complex c = models::theodorsen_exact(std::abs(omega_radps) * b / v);
    const Complex circulation = s.lift_curve_slope_per_rad * rho * v * b * c;
    const double apparent = pi * rho * b * b;
    // Work-conjugate rows: Q = width (-h^T L + alpha^T M).
    const Eigen::RowVectorXd lift_row_h = -h;
    const Eigen::RowVectorXd moment_row = al;
    const Eigen::RowVectorXd circ_arm = -h + b * (0.5 + a) * al;  // -h^T L_c + alpha^T b(1/2+a) L_c
    const Eigen::MatrixXd l2 = apparent * (h - b * a * al);
    const Eigen::MatrixXd m2 = apparent * (b * a * h - b * b * (0.125 + a * a) * al);
    f.q2 += s.width_m * (lift_row_h.transpose() * l2 + moment_row.transpose() * m2).cast<Complex>();
    const Eigen::MatrixXd l1 = apparent * v * al;
    const Eigen::MatrixXd m1 = -apparent * v * b * (0.5 - a) * al;
    f.q1 += s.width_m * (lift_row_h.transpose() * l1 + moment_row.transpose() * m1).cast<Complex>();
    f.q1 +=
        s.width_m * circulation * (circ_arm.transpose() * (h + b * (0.5 - a) * al)).cast<Complex>();
    f.q0 += s.width_m * circulation * (circ_arm.transpose() * (v * al)).cast<Complex>();
  }
  return f;
}

// Roots of (M - Q2) p^2 + (D - Q1) p + (K - Q0) = 0 with the aerodynamics frozen at omega.
Roots pk_candidates(const FlutterModel& model, const PkForces& f) {
  const int n = model.mode_count();
  const Eigen::MatrixXcd mass = model.mass_ff.cast<Complex>() - f.q2;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(mass);
  Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -lu.solve(model.stiffness_ff.cast<Complex>() - f.q0);
  a.bottomRightCorner(n, n) = -lu.solve(model.damping_ff.cast<Complex>() - f.q1);
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(a, true);
  Roots out;
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (eig.eigenvalues()(i).imag() >= 0.0)
      out.push_back({eig.eigenvalues()(i), unit(eig.eigenvectors().col(i).head(n))});
  return out;
}

// Matched-point iteration per mode: the aerodynamics at the root's own frequency.
Roots pk_roots(const FlutterModel& model, double airspeed_mps, double density_kgpm3,
               const Roots& previous) {
  constexpr int kMaxIterations = 100;
  constexpr double kFrequencyTolerance = 1e-10;
  Roots out;
  for (const Root& start : previous) {
    Root root = start;
    for (int it = 0; it < kMaxIterations; ++it) {
      const Roots candidates = pk_candidates(
          model, pk_forces(model, airspeed_mps, density_kgpm3, root.eigenvalue.imag()));
      const Root next = assign({root}, candidates).front();
      const double change = std::abs(next.eigenvalue - root.eigenvalue);
      root = next;
      if (change <= kFrequencyTolerance * std::max(1.0, std::abs(root.eigenvalue))) break;
    }
    out.push_back(root);
  }
  return out;
}

// ---- sweep
// ----------------------------------------------------------------------------------------

void validate_options(const FlutterSweepOptions& o) {
  require(std::isfinite(o.density_kgpm3) && o.density_kgpm3 >= 0.0, "density_kgpm3",
          o.density_kgpm3, "a finite density >= 0 kg/m^3");
  require(std::isfinite(o.airspeed_min_mps) && o.airspeed_min_mps > 0.0, "airspeed_min_mps",
          o.airspeed_min_mps, "a finite airspeed > 0 m/s");
  require(std::isfinite(o.airspeed_max_mps) && o.airspeed_max_mps > o.airspeed_min_mps,
          "airspeed_max_mps", o.airspeed_max_mps,
          "a finite airspeed above airspeed_min_mps = " + num(o.airspeed_min_mps) + " m/s");
  require(o.airspeed_points >= 2 && o.airspeed_points <= 100000, "airspeed_points",
          o.airspeed_points, "an integer in [2, 100000]");
  require(o.relative_tolerance > 0.0 && o.relative_tolerance <= 0.01, "relative_tolerance",
          o.relative_tolerance, "a tolerance in (0, 0.01]");
}

// Bisection of the speed where mode i's damping crosses zero between lo (stable) and hi.
Instability bisect(const RootSolver& solve, int mode, double lo_mps, Roots lo_roots, double hi_mps,
                   Root hi_root, double relative_tolerance) {
  const auto i = static_cast<std::size_t>(mode);
  while (hi_mps - lo_mps > relative_tolerance * lo_mps) {
    const double mid = 0.5 * (lo_mps + hi_mps);
    Roots mid_roots = solve(mid, lo_roots);
    if (damping_ratio_of(mid_roots[i].eigenvalue) > 0.0) {
      lo_mps = mid;
      lo_roots = std::move(mid_roots);
    } else {
      hi_mps = mid;
      hi_root = mid_roots[i];
    }
  }
  // Linear interpolation of the damping to zero inside the final bracket.
  const double z_lo = damping_ratio_of(lo_roots[i].eigenvalue);
  const double z_hi = damping_ratio_of(hi_root.eigenvalue);
  const double t = z_lo > z_hi ? z_lo / (z_lo - z_hi) : 0.5;
  Instability out;
  out.mode = mode;
  out.airspeed_mps = lo_mps + t * (hi_mps - lo_mps);
  out.frequency_radps =
      std::abs(lo_roots[i].eigenvalue.imag()) +
      t * (std::abs(hi_root.eigenvalue.imag()) - std::abs(lo_roots[i].eigenvalue.imag()));
  return out;
}

}  // namespace

// ---- model building
// -------------------------------------------------------------------------------

FlutterModel clamped_wing_model(const models::BeamStructure& beam,
                                const std::vector<StripLayout>& strips, int mode_count,
                                double damping_ratio, const std::string& name,
                                const std::string& file, const std::string& modes_key) {
  // The project's frame FE fits: a non-mirrored half wing clamped at its first station carries the
  // section CG offset as the bending-torsion inertia coupling S = m e (docs/structure.md), and its
  // shape functions give the strip motion consistently with the FE loads. A dedicated
  // bending-torsion beam would duplicate it.
  models::BeamStructure half = beam;
  half.symmetric = false;
  half.support = models::BeamSupport::cantilever;
  const models::BeamFeModel fe = models::assemble_beam(half, file);
  const models::BeamModes modes = bending_torsion_modes(fe, mode_count, file, modes_key);
  const models::ModalModel modal = models::make_modal_model(
      fe, modes, std::vector<double>(static_cast<std::size_t>(mode_count), damping_ratio));

  FlutterModel model;
  model.name = name;
  model.mass_ff = modal.mass_ff();
  model.damping_ff = modal.damping_ff();
  model.stiffness_ff = modal.stiffness_ff();
  model.mode_labels = modal.labels();
  for (const StripLayout& layout : strips) {
    const Eigen::Vector3d axis = modal.axis_position_b_m(layout.y_m);
    const models::ModeShapeAtPoint shape = modal.shape_on_beam(layout.y_m, axis);
    FlutterStrip s;
    s.y_m = layout.y_m;
    s.width_m = layout.width_m;
    s.semi_chord_m = 0.5 * layout.chord_m;
    // Elastic axis aft of the quarter chord by d: a = d / b - 1/2.
    s.elastic_axis_a = (layout.quarter_chord_x_m - axis.x()) / s.semi_chord_m - 0.5;
    s.lift_curve_slope_per_rad = layout.lift_curve_slope_per_rad;
    s.plunge_m_per_mode = shape.translation.row(2);  // z down
    s.pitch_rad_per_mode = shape.rotation.row(1);    // about y (right): nose up
    model.strips.push_back(std::move(s));
  }
  validate_flutter_model(model);
  return model;
}

FlutterModel aircraft_clamped_wing_model(const std::string& aircraft_file,
                                         const Overrides& overrides,
                                         const std::string& surface_name, int mode_count) {
  const auto aircraft = models::load_aircraft(aircraft_file, overrides);
  const YamlMap top(load_yaml_file(aircraft_file), aircraft_file);
  const std::string structure_file = top.file_path("structure");
  const models::StructureDefinition structure =
      models::load_structure_file(structure_file, overrides_with_prefix(overrides, "structure"));
  const auto* beam = std::get_if<models::BeamStructure>(&structure.source);
  if (beam == nullptr)
    throw InputError(structure_file, "type", "modal",
                     "type: beam (the clamped wing is rebuilt from the beam stations)");
  // The right half wing: masses attached inboard of it (fuselage, tail, the left wing's pods)
  // would sit on the clamped root or off the half wing, so only those on it stay.
  models::BeamStructure right = *beam;
  right.lumped_masses.clear();
  for (const models::LumpedMass& m : beam->lumped_masses)
    if (m.attach_y_m > beam->stations.front().y_m) right.lumped_masses.push_back(m);

  const auto surface = std::find_if(aircraft->surfaces.begin(), aircraft->surfaces.end(),
                                    [&](const auto& s) { return s.name == surface_name; });
  if (surface == aircraft->surfaces.end())
    throw InputError(aircraft_file, "surfaces", surface_name, "the name of a lifting surface");
  const double slope =
      aircraft->polars[static_cast<std::size_t>(surface->polar)].lift_slope_per_rad();
  std::vector<StripLayout> layouts;
  for (int i = surface->first_strip; i < surface->first_strip + surface->strip_count; ++i) {
    const models::Strip& strip = aircraft->strips[static_cast<std::size_t>(i)];
    if (strip.span_position_m <= 0.0) continue;  // right side only
    const Eigen::Vector3d datum = strip.r_b + aircraft->mass.properties.cg_b_m;
    layouts.push_back({datum.y(), strip.area_m2 / strip.chord_m, strip.chord_m, datum.x(), slope});
  }
  if (layouts.empty())
    throw InputError(aircraft_file, "surfaces", surface_name, "a surface with right-side strips");
  const double zeta = beam->damping_ratios.empty() ? 0.0 : beam->damping_ratios.front();
  return clamped_wing_model(right, layouts, mode_count, zeta,
                            aircraft->name + " clamped " + surface_name, structure_file,
                            "modes.count");
}

WingDataFile load_wing_data(const YamlMap& root) {
  root.allow_only({"name", "wing", "structure", "aerodynamics", "sweep"});
  const YamlMap w = root.map("wing");
  w.allow_only({"semi_span_m", "chord_m", "elastic_axis_chord_fraction", "cg_chord_fraction",
                "ei_flap_nm2", "ei_lag_nm2", "gj_nm2", "mass_per_length_kgpm",
                "torsional_inertia_kgm2pm"});
  constexpr double kMaxLengthM = 1e3;
  constexpr double kMaxStiffness = 1e12;
  const double span = w.positive_at_most("semi_span_m", kMaxLengthM);
  const double chord = w.positive_at_most("chord_m", kMaxLengthM);
  const double ea_fraction = w.number_in("elastic_axis_chord_fraction", 0.0, 1.0);
  const double cg_fraction = w.number_in("cg_chord_fraction", 0.0, 1.0);
  models::BeamStation st;
  st.elastic_axis_x_m = -ea_fraction * chord;  // datum origin at the root leading edge
  st.ei_flap_nm2 = w.positive_at_most("ei_flap_nm2", kMaxStiffness);
  // In-plane bending is not part of the classical problem; stiff by default, its modes dropped.
  st.ei_lag_nm2 = w.positive_at_most("ei_lag_nm2", kMaxStiffness, 100.0 * st.ei_flap_nm2);
  st.gj_nm2 = w.positive_at_most("gj_nm2", kMaxStiffness);
  st.ea_n = 1000.0 * std::max(st.ei_flap_nm2, st.ei_lag_nm2);  // m^-2: axial modes far above
  st.mass_per_length_kgpm = w.positive_at_most("mass_per_length_kgpm", 1e5);
  st.torsional_inertia_kgm2pm = w.positive_at_most("torsional_inertia_kgm2pm", 1e6);
  st.cg_offset_m = (cg_fraction - ea_fraction) * chord;
  const double offset_inertia = st.mass_per_length_kgpm * st.cg_offset_m * st.cg_offset_m;
  if (st.torsional_inertia_kgm2pm < offset_inertia)
    w.fail("torsional_inertia_kgm2pm", num(st.torsional_inertia_kgm2pm),
           "at least mass_per_length_kgpm * ((cg - elastic axis) * chord)^2 = " +
               num(offset_inertia) + " (it is about the elastic axis)");

  const YamlMap s = root.map("structure");
  s.allow_only({"elements", "modes", "damping_ratio"});
  models::BeamStructure beam;
  beam.elements_per_half_wing = s.integer_in("elements", 1, 400);
  beam.symmetric = false;
  beam.support = models::BeamSupport::cantilever;
  models::BeamStation tip = st;
  tip.y_m = span;
  beam.stations = {st, tip};
  const int modes = s.integer_in("modes", 1, 100);
  const double zeta = s.number_in("damping_ratio", 0.0, 0.99, 0.0);

  const YamlMap a = root.map("aerodynamics");
  a.allow_only({"strips", "lift_curve_slope_per_rad"});
  const int strip_count = a.integer_in("strips", 1, 1000);
  const double slope = a.positive_at_most("lift_curve_slope_per_rad", 20.0, 2.0 * pi);
  std::vector<StripLayout> layouts;
  const double width = span / strip_count;
  for (int i = 0; i < strip_count; ++i)
    layouts.push_back({(i + 0.5) * width, width, chord, -0.25 * chord, slope});

  const YamlMap sw = root.map("sweep");
  sw.allow_only({"density_kgpm3", "airspeed_min_mps", "airspeed_max_mps", "points"});
  WingDataFile out;
  out.density_kgpm3 = sw.number_in("density_kgpm3", 0.0, 100.0);
  out.airspeed_min_mps = sw.positive_at_most("airspeed_min_mps", 1e4);
  out.airspeed_max_mps = sw.positive_at_most("airspeed_max_mps", 1e4);
  if (out.airspeed_max_mps <= out.airspeed_min_mps)
    sw.fail("airspeed_max_mps", num(out.airspeed_max_mps),
            "an airspeed above airspeed_min_mps = " + num(out.airspeed_min_mps));
  out.airspeed_points = sw.integer_in("points", 2, 100000);
  out.model = clamped_wing_model(beam, layouts, modes, zeta, root.text("name"), root.file(),
                                 s.key_path("modes"));
  return out;
}

WingDataFile load_wing_data_file(const std::string& path, const Overrides& overrides) {
  YAML::Node node = load_yaml_file(path);
  apply_overrides(node, overrides, path);
  return load_wing_data(YamlMap(node, path));
}

void validate_flutter_model(const FlutterModel& m) {
  const int n = m.mode_count();
  if (n < 1 || m.mass_ff.cols() != n || m.damping_ff.rows() != n || m.damping_ff.cols() != n ||
      m.stiffness_ff.rows() != n || m.stiffness_ff.cols() != n ||
      static_cast<int>(m.mode_labels.size()) != n)
    throw InputError("", "flutter_model", std::to_string(n) + " modes",
                     "square modal matrices and one label per mode");
  if (!m.mass_ff.allFinite() || !m.damping_ff.allFinite() || !m.stiffness_ff.allFinite() ||
      Eigen::LLT<Eigen::MatrixXd>(m.mass_ff).info() != Eigen::Success)
    throw InputError("", "flutter_model.mass_ff", "",
                     "finite matrices, M symmetric positive definite");
  for (std::size_t i = 0; i < m.strips.size(); ++i) {
    const FlutterStrip& s = m.strips[i];
    const std::string key = "strips." + std::to_string(i);
    require(std::isfinite(s.width_m) && s.width_m > 0.0, key + ".width_m", s.width_m, "> 0 m");
    require(std::isfinite(s.semi_chord_m) && s.semi_chord_m > 0.0, key + ".semi_chord_m",
            s.semi_chord_m, "> 0 m");
    require(std::isfinite(s.elastic_axis_a), key + ".elastic_axis_a", s.elastic_axis_a,
            "a finite number");
    require(std::isfinite(s.lift_curve_slope_per_rad) && s.lift_curve_slope_per_rad > 0.0,
            key + ".lift_curve_slope_per_rad", s.lift_curve_slope_per_rad, "> 0 per rad");
    if (s.plunge_m_per_mode.size() != n || s.pitch_rad_per_mode.size() != n ||
        !s.plunge_m_per_mode.allFinite() || !s.pitch_rad_per_mode.allFinite())
      throw InputError("", key + ".plunge_m_per_mode", "",
                       std::to_string(n) + " finite values per shape (one per mode)");
  }
}

// ---- state space
// ----------------------------------------------------------------------------------

AeroelasticStateSpace aeroelastic_state_space(const FlutterModel& model, double airspeed_mps,
                                              double density_kgpm3) {
  require(std::isfinite(density_kgpm3) && density_kgpm3 >= 0.0, "density_kgpm3", density_kgpm3,
          "a finite density >= 0 kg/m^3");
  const int n = model.mode_count();
  const auto strip_count = static_cast<int>(model.strips.size());
  const int lags = kLagsPerStrip * strip_count;
  Eigen::MatrixXd q_q = Eigen::MatrixXd::Zero(n, n);    // generalised aero force per q
  Eigen::MatrixXd q_qd = Eigen::MatrixXd::Zero(n, n);   // per q_dot
  Eigen::MatrixXd q_qdd = Eigen::MatrixXd::Zero(n, n);  // per q_ddot: apparent mass
  Eigen::MatrixXd q_x = Eigen::MatrixXd::Zero(n, lags);
  Eigen::MatrixXd lag_rows = Eigen::MatrixXd::Zero(lags, 2 * n + lags);
  for (int k = 0; k < strip_count; ++k) {
    const FlutterStrip& s = model.strips[static_cast<std::size_t>(k)];
    const models::UnsteadyStripSection section = section_of(s);
    // All loads are linear in rho: built at rho = 1 and scaled, so rho = 0 (vacuum) is allowed.
    const models::UnsteadyStripStateSpace strip =
        models::unsteady_strip_state_space(section, airspeed_mps, 1.0);
    const double lift_slope_factor = s.lift_curve_slope_per_rad / (2.0 * pi);
    Eigen::Matrix<double, 2, models::kUnsteadyStripInputs> d = density_kgpm3 * strip.d;
    d.col(kWashInput) *= lift_slope_factor;  // circulatory feed-through
    d.col(kGustInput) *= lift_slope_factor;
    const Eigen::Matrix<double, 2, kLagsPerStrip> c =
        density_kgpm3 * lift_slope_factor * strip.c.leftCols<kLagsPerStrip>();
    const StripKinematics kin = strip_kinematics(s, section, airspeed_mps);
    q_q += kin.force_map.transpose() * d * kin.u_q;
    q_qd += kin.force_map.transpose() * d * kin.u_qd;
    q_qdd += kin.force_map.transpose() * d * kin.u_qdd;
    const int first = kLagsPerStrip * k;
    q_x.middleCols(first, kLagsPerStrip) = kin.force_map.transpose() * c;
    const Eigen::Matrix<double, kLagsPerStrip, models::kUnsteadyStripInputs> b =
        strip.b.topRows<kLagsPerStrip>();
    HALE_DEMAND((b * kin.u_qdd).isZero(0.0), "the Wagner lags are not driven by accelerations");
    lag_rows.block(first, 0, kLagsPerStrip, n) = b * kin.u_q;
    lag_rows.block(first, n, kLagsPerStrip, n) = b * kin.u_qd;
    lag_rows.block<kLagsPerStrip, kLagsPerStrip>(first, 2 * n + first) =
        strip.a.topLeftCorner<kLagsPerStrip, kLagsPerStrip>();
  }
  // (M - Q_qdd) q'' = -(K - Q_q) q - (D - Q_qd) q' + Q_x x.
  const Eigen::PartialPivLU<Eigen::MatrixXd> mass(model.mass_ff - q_qdd);
  AeroelasticStateSpace out;
  out.mode_count = n;
  out.lag_states = lags;
  out.a = Eigen::MatrixXd::Zero(2 * n + lags, 2 * n + lags);
  out.a.block(0, n, n, n).setIdentity();
  out.a.block(n, 0, n, n) = -mass.solve(model.stiffness_ff - q_q);
  out.a.block(n, n, n, n) = -mass.solve(model.damping_ff - q_qd);
  out.a.block(n, 2 * n, n, lags) = mass.solve(q_x);
  out.a.bottomRows(lags) = lag_rows;
  return out;
}

// ---- sweep
// ----------------------------------------------------------------------------------------

const Instability* FlutterSweep::flutter() const {
  for (const Instability& i : instabilities)
    if (!i.divergence) return &i;
  return nullptr;
}

const Instability* FlutterSweep::divergence() const {
  for (const Instability& i : instabilities)
    if (i.divergence) return &i;
  return nullptr;
}

FlutterSweep flutter_sweep(const FlutterModel& model, const FlutterSweepOptions& options) {
  validate_flutter_model(model);
  validate_options(options);
  const double rho = options.density_kgpm3;
  const RootSolver solve = [&](double v, const Roots& previous) {
    return options.method == FlutterMethod::state_space ? state_space_roots(model, v, rho, previous)
                                                        : pk_roots(model, v, rho, previous);
  };
  const Roots in_vacuo = structural_roots(model);
  FlutterSweep out;
  const int n = model.mode_count();
  for (int j = 0; j < n; ++j)
    out.modes.push_back({model.mode_labels[static_cast<std::size_t>(j)], {}, {}});

  Roots previous = in_vacuo;
  std::vector<bool> lost(static_cast<std::size_t>(n), false);
  const int points = options.airspeed_points;
  for (int p = 0; p < points; ++p) {
    const double v = options.airspeed_min_mps +
                     (options.airspeed_max_mps - options.airspeed_min_mps) * p / (points - 1);
    const Roots roots = solve(v, previous);
    out.airspeed_mps.push_back(v);
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const double zeta = damping_ratio_of(roots[i].eigenvalue);
      out.modes[i].frequency_radps.push_back(std::abs(roots[i].eigenvalue.imag()));
      out.modes[i].damping_ratio.push_back(zeta);
      if (p == 0 || lost[i] || zeta > 0.0 || damping_ratio_of(previous[i].eigenvalue) <= 0.0)
        continue;
      Instability inst = bisect(solve, j, out.airspeed_mps[static_cast<std::size_t>(p - 1)],
                                previous, v, roots[i], options.relative_tolerance);
      inst.label = model.mode_labels[i];
      // A root that stops oscillating is a static (divergence) instability.
      inst.divergence = inst.frequency_radps < 1e-3 * std::abs(in_vacuo[i].eigenvalue);
      out.instabilities.push_back(inst);
      lost[i] = true;
    }
    previous = roots;
  }
  std::sort(
      out.instabilities.begin(), out.instabilities.end(),
      [](const Instability& a, const Instability& b) { return a.airspeed_mps < b.airspeed_mps; });
  return out;
}

}  // namespace hale::linearize
