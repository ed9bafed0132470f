#pragma once
// The assembled aircraft: one immutable object loaded once from the data files and shared
// read-only by every simulation (and every Monte-Carlo thread). Everything a run changes lives in
// the simulator's run state. Positions are in the body frame with its origin at the centre of
// gravity (x forward, y right, z down); the data files use a datum frame that is shifted here.
#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/yaml_access.hpp"
#include "models/actuator.hpp"
#include "models/airfoil_polar.hpp"
#include "models/lifting_surface.hpp"
#include "models/modal_model.hpp"
#include "models/propulsion.hpp"
#include "models/sensor.hpp"
#include "models/structure_definition.hpp"

namespace hale::models {

inline constexpr std::size_t kMaxSurfaces = 8;

struct ReferenceGeometry {
  double area_m2 = 0.0;
  double span_m = 0.0;
  double chord_m = 0.0;  // mean aerodynamic chord
};

// Rigid-body mass of Eq. 13: the whole aircraft (structure and lumped masses).
struct RigidBodyMass {
  MassProperties properties;  // cg_b_m in the datum frame; inertia about the CG, body axes
  Eigen::Matrix3d inertia_inverse = Eigen::Matrix3d::Identity();
};

// Dispersion handles (1 = nominal). The pitching-moment factors act as increments about the trim
// point: a factor k adds (k - 1) times the identified aircraft derivative, so the linearised
// derivative becomes k times the nominal one (see docs/physics.md).
struct UncertaintyFactors {
  double cm_alpha = 1.0;
  double cm_q = 1.0;
  double cl_alpha = 1.0;
  double cd0 = 1.0;  // profile drag of every strip
  double stiffness = 1.0;
  double damping = 1.0;
  double actuator_bandwidth = 1.0;
};

// One aerodynamic strip, ready for the right-hand side.
struct Strip {
  int surface = 0;
  Eigen::Vector3d r_b;      // quarter-chord point relative to the CG [m]
  Eigen::Vector3d chord_b;  // unit vectors of the undeformed strip
  Eigen::Vector3d span_b;
  Eigen::Vector3d normal_b;
  double chord_m = 0.0;
  double area_m2 = 0.0;
  Control control = Control::kNone;
  double control_sign = 1.0;           // -1 on the left side of an antisymmetric control
  double dcl_dcontrol = 0.0;           // [1/rad]
  double dcm_dcontrol = 0.0;           // [1/rad], about the quarter chord
  Eigen::Matrix3Xd shape_translation;  // 3 x n_modes [m per unit modal coordinate]
  Eigen::Matrix3Xd shape_rotation;     // 3 x n_modes [rad per unit modal coordinate]
  double span_position_m = 0.0;        // signed: negative on the left side
};

struct SurfaceInfo {
  std::string name;
  int polar = 0;
  int first_strip = 0;
  int strip_count = 0;
  double area_m2 = 0.0;
  double span_m = 0.0;
  double aspect_ratio = 0.0;
  double induced_factor = 0.0;  // 1 / (pi e AR): induced angle = factor * c_l
  bool vertical = false;
  int downwash_source = -1;  // surface whose lift sets this surface's downwash
  double downwash_factor = 1.0;
  // Distance along x from the source's mean quarter chord to this surface's: the wake travels it
  // in l / V (the downwash lag of the unsteady model).
  double downwash_lag_distance_m = 0.0;
};

struct AeroOptions {
  bool ground_effect = true;
  // Unsteady strip aerodynamics (Wagner and Kuessner lags, apparent mass, downwash lag; see
  // docs/physics.md); false: the quasi-steady model.
  bool unsteady = false;
  double fuselage_drag_area_m2 = 0.0;  // C_D * S of fuselage, booms and pods
  Eigen::Vector3d fuselage_drag_point_b = Eigen::Vector3d::Zero();
};

// Wing cut stations for load recovery by force summation.
struct LoadStation {
  double y_m = 0.0;         // right wing, distance from the centre line
  Eigen::Vector3d point_b;  // elastic axis point at the cut
};

// A structural mass point for the inertial part of load recovery.
struct MassPoint {
  double mass_kg = 0.0;
  Eigen::Vector3d r_b;
  Eigen::Matrix3Xd shape_translation;
  double y_m = 0.0;
};

struct PropellerInstallation {
  Propeller propeller;
  Eigen::Vector3d r_b;
  Eigen::Matrix3Xd shape_translation;
};

struct Aircraft {
  Aircraft(ModalModel structure_model, PropulsionParams propulsion_params)
      : structure(std::move(structure_model)), propulsion(std::move(propulsion_params)) {}

  std::string name;
  std::string file;
  ReferenceGeometry reference;
  RigidBodyMass mass;
  std::vector<AirfoilPolar> polars;
  std::vector<SurfaceInfo> surfaces;
  std::vector<Strip> strips;
  // Every strip's mode shapes stacked, 6 rows per strip (translation, then rotation) by n_modes:
  // the right-hand side moves all strips with one matrix-vector product instead of four small
  // ones per strip (filled from Strip::shape_* by stack_strip_shapes).
  Eigen::MatrixXd strip_shapes;
  ModalModel structure;
  int n_modes = 0;
  PropulsionParams propulsion;
  std::vector<PropellerInstallation> propellers;
  std::array<ActuatorParams, kNumControls> actuators{};  // indexed by Control
  SensorSuite sensors;
  UncertaintyFactors uncertainty;
  AeroOptions aero;
  std::vector<LoadStation> load_stations;
  std::vector<MassPoint> wing_masses;  // right and left wing structural masses
  Eigen::Vector3d imu_r_b = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd imu_shape_rotation;  // elastic rotation at the inertial sensors
  Eigen::Matrix3Xd imu_shape_translation;
  double ground_clearance_m = 0.3;  // CG height at which the airframe touches the ground
};

// Loads aircraft.yaml and the files it names; `overrides` are paths inside aircraft.yaml
// ("mass.mass_kg") or inside a referenced file prefixed by its key ("structure.modes",
// "propulsion.motor.time_constant_s"). Throws InputError on any bad input.
// Fills Aircraft::strip_shapes from the strips' own shapes; call it after editing `strips`.
void stack_strip_shapes(Aircraft& aircraft);

// The factors `base` with overrides of "uncertainty.<key>_factor" applied and validated as the
// loader validates them (errors name `file`).
UncertaintyFactors apply_uncertainty_overrides(const UncertaintyFactors& base,
                                               const Overrides& overrides, const std::string& file);

std::shared_ptr<const Aircraft> load_aircraft(const std::string& path,
                                              const Overrides& overrides = {});

}  // namespace hale::models
