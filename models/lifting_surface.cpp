#include "models/lifting_surface.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.hpp"

namespace hale::models {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxChordM = 100.0;  // a chord, in m

Control control_from_name(const YamlMap& node, const std::string& key) {
  const std::string name = node.choice(key, {"elevator", "aileron", "rudder"});
  if (name == "elevator") return Control::kElevator;
  if (name == "aileron") return Control::kAileron;
  return Control::kRudder;
}

// Span length of the station polyline measured in the y-z plane (sweep does not add span).
std::vector<double> span_positions(const std::vector<SurfaceStation>& stations) {
  std::vector<double> s(stations.size(), 0.0);
  for (std::size_t i = 1; i < stations.size(); ++i) {
    const Eigen::Vector3d d = stations[i].leading_edge_m - stations[i - 1].leading_edge_m;
    s[i] = s[i - 1] + std::hypot(d.y(), d.z());
  }
  return s;
}
}  // namespace

SurfaceDefinition load_surface(const YamlMap& node) {
  node.allow_only({"name", "airfoil", "symmetric", "strips_per_side", "oswald_efficiency",
                   "attachment", "stations", "control"});
  SurfaceDefinition s;
  s.name = node.text("name");
  s.airfoil_file = node.file_path("airfoil");
  s.symmetric = node.flag("symmetric", true);
  s.strips_per_side = node.integer("strips_per_side");
  if (s.strips_per_side < 1 || s.strips_per_side > 200)
    node.fail("strips_per_side", std::to_string(s.strips_per_side), "an integer in [1, 200]");
  s.oswald_efficiency = node.number_in("oswald_efficiency", 0.3, 1.0, 0.9);
  s.attachment = node.choice("attachment", {"beam", "rigid"}, "rigid") == "beam"
                     ? Attachment::kBeam
                     : Attachment::kRigid;
  const YamlList stations = node.list("stations");
  if (stations.size() < 2)
    throw InputError(node.file(), stations.path(), std::to_string(stations.size()) + " stations",
                     "at least 2 stations", node.line());
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const YamlMap st = stations.map(i);
    st.allow_only({"x_le_m", "y_m", "z_m", "chord_m", "twist_deg"});
    SurfaceStation station;
    station.leading_edge_m = {st.number("x_le_m"), st.number("y_m"), st.number("z_m")};
    station.chord_m = st.positive_at_most("chord_m", kMaxChordM);
    station.twist_rad = st.number_in("twist_deg", -30.0, 30.0, 0.0) * kDeg;
    if (s.symmetric && station.leading_edge_m.y() < 0.0)
      st.fail("y_m", std::to_string(station.leading_edge_m.y()),
              "y >= 0 on a symmetric surface (the right side is given, the left is mirrored)");
    s.stations.push_back(station);
  }
  const auto span = span_positions(s.stations);
  for (std::size_t i = 1; i < span.size(); ++i)
    if (!(span[i] > span[i - 1]))
      stations.map(i).fail("y_m", "", "stations that advance along the span (root to tip)");
  if (node.has("control")) {
    const YamlMap c = node.map("control");
    c.allow_only({"name", "span_start_m", "span_end_m", "chord_fraction", "antisymmetric",
                  "effectiveness_factor"});
    s.control.control = control_from_name(c, "name");
    s.control.span_start_m = c.number_in("span_start_m", 0.0, span.back());
    s.control.span_end_m = c.number_in("span_end_m", s.control.span_start_m, span.back());
    s.control.chord_fraction = c.number_in("chord_fraction", 0.05, 0.6);
    s.control.antisymmetric = c.flag("antisymmetric", false);
    s.control.effectiveness_factor = c.number_in("effectiveness_factor", 0.1, 1.0, 0.8);
  }
  return s;
}

std::vector<StripGeometry> discretise_surface(const SurfaceDefinition& surface) {
  const auto& st = surface.stations;
  const auto span = span_positions(st);
  const double half_span = span.back();
  const int n = surface.strips_per_side;
  const double width = half_span / n;
  std::vector<StripGeometry> right;
  right.reserve(static_cast<std::size_t>(n));
  std::size_t seg = 0;
  for (int j = 0; j < n; ++j) {
    const double s_mid = (j + 0.5) * width;
    while (seg + 2 < st.size() && s_mid > span[seg + 1]) ++seg;
    const double f = (s_mid - span[seg]) / (span[seg + 1] - span[seg]);
    const SurfaceStation& a = st[seg];
    const SurfaceStation& b = st[seg + 1];
    const Eigen::Vector3d le = a.leading_edge_m + f * (b.leading_edge_m - a.leading_edge_m);
    const double chord = a.chord_m + f * (b.chord_m - a.chord_m);
    const double twist = a.twist_rad + f * (b.twist_rad - a.twist_rad);
    Eigen::Vector3d span_axis(0.0, b.leading_edge_m.y() - a.leading_edge_m.y(),
                              b.leading_edge_m.z() - a.leading_edge_m.z());
    span_axis.normalize();
    const Eigen::Vector3d untwisted_normal = Eigen::Vector3d::UnitX().cross(span_axis);
    // Twist turns the chord nose-up about the span axis (towards minus the normal).
    const Eigen::Vector3d chord_axis =
        std::cos(twist) * Eigen::Vector3d::UnitX() - std::sin(twist) * untwisted_normal;
    StripGeometry g;
    g.side = +1;
    g.span_position_m = s_mid;
    g.chord_axis = chord_axis;
    g.span_axis = span_axis;
    g.normal_axis = chord_axis.cross(span_axis);
    g.chord_m = chord;
    g.width_m = width;
    g.quarter_chord_m = le - surface.quarter_chord_fraction * chord * chord_axis;
    const auto& c = surface.control;
    if (c.control != Control::kNone && s_mid >= c.span_start_m && s_mid <= c.span_end_m)
      g.control_chord_fraction = c.chord_fraction;
    right.push_back(g);
  }
  if (!surface.symmetric) return right;

  std::vector<StripGeometry> all;
  all.reserve(2 * right.size());
  for (auto it = right.rbegin(); it != right.rend(); ++it) {
    StripGeometry m = *it;
    const auto mirror = [](Eigen::Vector3d v) {
      v.y() = -v.y();
      return v;
    };
    m.side = -1;
    m.quarter_chord_m = mirror(it->quarter_chord_m);
    m.chord_axis = mirror(it->chord_axis);
    // The mirrored outboard direction, reversed so the span axis still runs left to right.
    m.span_axis = -mirror(it->span_axis);
    m.normal_axis = m.chord_axis.cross(m.span_axis);
    all.push_back(m);
  }
  all.insert(all.end(), right.begin(), right.end());
  return all;
}

double surface_area_m2(const SurfaceDefinition& surface) {
  double area = 0.0;
  for (const auto& g : discretise_surface(surface)) area += g.chord_m * g.width_m;
  return area;
}

double surface_span_m(const SurfaceDefinition& surface) {
  const auto span = span_positions(surface.stations);
  return surface.symmetric ? 2.0 * span.back() : span.back();
}

}  // namespace hale::models
