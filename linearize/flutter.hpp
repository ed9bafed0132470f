#pragma once
// Aeroelastic stability of a clamped wing: structural modes plus unsteady thin-airfoil strips
// (models/unsteady_aero.hpp), linear about the undeformed wing at zero angle of attack, swept
// over airspeed at fixed density. Gives V-g / V-f data per structural mode and the flutter speed
// and frequency. Two methods:
//   state_space  eigenvalues of the time-domain model (modal states plus two Wagner lag states
//                per strip, R. T. Jones's fit of Theodorsen's function);
//   pk           the p-k method with Theodorsen's exact C(k), an independent second solution.
// docs/flutter.md gives the model, its assumptions and the Goland-wing check.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "common/yaml_access.hpp"
#include "models/structure_definition.hpp"

namespace hale::linearize {

// One aerodynamic strip on the wing's elastic axis, with the modal motion there. Plunge h is
// positive down, pitch alpha nose up (models/unsteady_aero.hpp).
struct FlutterStrip {
  double y_m = 0.0;                       // strip centre along the span
  double width_m = 0.0;                   // > 0
  double semi_chord_m = 0.0;              // b > 0
  double elastic_axis_a = 0.0;            // elastic axis a b aft of mid-chord
  double lift_curve_slope_per_rad = 0.0;  // a0; thin-airfoil theory: 2 pi
  Eigen::RowVectorXd plunge_m_per_mode;   // h per unit modal coordinate
  Eigen::RowVectorXd pitch_rad_per_mode;  // alpha per unit modal coordinate
};

// The linear aeroelastic model's data: mass-normalised (or any) modal matrices and the strips.
struct FlutterModel {
  std::string name;
  Eigen::MatrixXd mass_ff;               // n x n, symmetric positive definite
  Eigen::MatrixXd damping_ff;            // n x n, structural
  Eigen::MatrixXd stiffness_ff;          // n x n
  std::vector<std::string> mode_labels;  // one per mode
  std::vector<FlutterStrip> strips;
  [[nodiscard]] int mode_count() const { return static_cast<int>(mass_ff.rows()); }
};

// Geometry of the strips before the modes are known; the elastic axis comes from the beam.
struct StripLayout {
  double y_m = 0.0;  // strip centre along the span
  double width_m = 0.0;
  double chord_m = 0.0;
  double quarter_chord_x_m = 0.0;  // datum frame, x forward
  double lift_curve_slope_per_rad = 0.0;
};

// Clamped-wing model from a beam description: the beam is assembled by the project's frame FE
// (models/beam_fe.hpp) as one half wing clamped at its first station, and the `mode_count`
// lowest modes dominated by flap bending and torsion are kept (in-plane and axial modes feel no
// strip lift). Strip shapes use the FE's own interpolation. `file` and `modes_key` (where the
// mode count came from) name errors.
FlutterModel clamped_wing_model(const models::BeamStructure& beam,
                                const std::vector<StripLayout>& strips, int mode_count,
                                double damping_ratio, const std::string& name,
                                const std::string& file, const std::string& modes_key);

// The clamped right wing of an aircraft: its beam stations and the lumped masses on the right
// wing (models/structure_definition.hpp) clamped at the root, and the right-side strips of the
// named surface with the section polar's lift slope. Overrides as for models::load_aircraft.
FlutterModel aircraft_clamped_wing_model(const std::string& aircraft_file,
                                         const Overrides& overrides,
                                         const std::string& surface_name, int mode_count);

// A wing data file (data/goland/goland-wing.yaml): uniform cantilever wing, its strips and the
// default sweep. Errors name the file, key, value and expectation.
struct WingDataFile {
  FlutterModel model;
  double density_kgpm3 = 0.0;
  double airspeed_min_mps = 0.0;
  double airspeed_max_mps = 0.0;
  int airspeed_points = 0;
};
WingDataFile load_wing_data(const YamlMap& root);
WingDataFile load_wing_data_file(const std::string& path, const Overrides& overrides = {});

// Checks the model's dimensions and values (InputError naming the field, e.g. "strips.3.width_m").
void validate_flutter_model(const FlutterModel& model);

// Time-domain aeroelastic model x' = A x at airspeed V > 0 and density rho >= 0, states
// [q (n), q_dot (n), Wagner lags (2 per strip, m/s)]. The apparent-mass loads proportional to
// q_ddot are moved to the mass matrix; the circulatory lift is scaled by a0 / (2 pi).
struct AeroelasticStateSpace {
  Eigen::MatrixXd a;
  int mode_count = 0;
  int lag_states = 0;
};
AeroelasticStateSpace aeroelastic_state_space(const FlutterModel& model, double airspeed_mps,
                                              double density_kgpm3);

enum class FlutterMethod { state_space, pk };

struct FlutterSweepOptions {
  double density_kgpm3 = 0.0;        // >= 0
  double airspeed_min_mps = 0.0;     // > 0; low enough that every mode is still recognisable
  double airspeed_max_mps = 0.0;     // > airspeed_min_mps
  int airspeed_points = 0;           // >= 2, evenly spaced
  double relative_tolerance = 1e-4;  // of the bisected instability speed
  FlutterMethod method = FlutterMethod::state_space;
};

// A structural mode followed over the sweep: omega = |Im lambda|, zeta = -Re lambda / |lambda|.
struct TrackedMode {
  std::string label;
  std::vector<double> frequency_radps;
  std::vector<double> damping_ratio;
};

// First loss of stability of one tracked mode: its damping crosses zero between two sweep
// points and is bisected. Flutter if it oscillates there, divergence if its frequency is zero.
struct Instability {
  int mode = -1;
  std::string label;
  double airspeed_mps = 0.0;
  double frequency_radps = 0.0;
  bool divergence = false;
};

struct FlutterSweep {
  std::vector<double> airspeed_mps;
  std::vector<TrackedMode> modes;
  std::vector<Instability> instabilities;  // by airspeed, at most one per mode
  // The lowest flutter (oscillatory) instability, if any inside the sweep.
  [[nodiscard]] const Instability* flutter() const;
  [[nodiscard]] const Instability* divergence() const;
};

FlutterSweep flutter_sweep(const FlutterModel& model, const FlutterSweepOptions& options);

}  // namespace hale::linearize
