#pragma once
// Lifting surfaces as spanwise stations and their discretisation into aerodynamic strips.
// Positions here are in the datum frame of the data files (origin at the wing root leading edge,
// x forward, y right, z down); the aircraft assembly shifts them to the centre of gravity.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "common/yaml_access.hpp"

namespace hale::models {

// Control surfaces the flight-control system commands.
enum class Control : int { kNone = -1, kElevator = 0, kAileron = 1, kRudder = 2 };
inline constexpr int kNumControls = 3;

struct SurfaceStation {
  Eigen::Vector3d leading_edge_m;  // datum frame
  double chord_m = 0.0;
  double twist_rad = 0.0;  // nose up positive, about the spanwise axis
};

struct ControlSurfaceDefinition {
  Control control = Control::kNone;
  double span_start_m = 0.0;  // distance along the half span (from the first station)
  double span_end_m = 0.0;
  double chord_fraction = 0.0;
  bool antisymmetric = false;         // ailerons: the left side deflects opposite to the right
  double effectiveness_factor = 0.8;  // viscous reduction of thin-airfoil flap theory
};

enum class Attachment { kBeam, kRigid };

struct SurfaceDefinition {
  std::string name;
  std::string airfoil_file;
  bool symmetric = true;  // mirrored about the x-z plane
  int strips_per_side = 8;
  double oswald_efficiency = 0.9;
  double quarter_chord_fraction = 0.25;
  Attachment attachment = Attachment::kRigid;
  std::vector<SurfaceStation> stations;  // from root to tip, one side
  ControlSurfaceDefinition control;
};

// One strip before aircraft assembly: geometry only.
struct StripGeometry {
  int side = +1;                    // +1 right (or a non-symmetric surface), -1 mirrored left
  double span_position_m = 0.0;     // distance from the root along the surface's half span
  Eigen::Vector3d quarter_chord_m;  // datum frame
  Eigen::Vector3d chord_axis;       // unit, forward along the chord (twist included)
  Eigen::Vector3d span_axis;        // unit, left-to-right on horizontal surfaces, upward on a fin
  Eigen::Vector3d normal_axis;      // unit, chord x span: "down" for horizontal surfaces
  double chord_m = 0.0;
  double width_m = 0.0;                 // strip width along the span
  double control_chord_fraction = 0.0;  // 0 where the strip has no control surface
};

SurfaceDefinition load_surface(const YamlMap& node);

// Strips of equal width along the station polyline; the left side (if symmetric) first, from tip
// to root, then the right from root to tip, so that span axes all point the same way.
std::vector<StripGeometry> discretise_surface(const SurfaceDefinition& surface);

// Planform area and span of the whole surface (both sides if symmetric).
double surface_area_m2(const SurfaceDefinition& surface);
double surface_span_m(const SurfaceDefinition& surface);

}  // namespace hale::models
