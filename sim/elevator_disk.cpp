#include "sim/elevator_disk.hpp"

#include <sstream>

#include "common/error.hpp"

namespace hale::sim {
namespace {
constexpr const char* kNormExpectation =
    "a number in (-1, 1): a disk perturbation needs ||Delta|| = |value| < 1";
// Above the FCS sample rate's order a pole is a static gain in effect; 1e4 rad/s bounds it.
constexpr double kMaxPoleRadps = 1e4;
constexpr const char* kPoleExpectation =
    "a number in (0, 10000]: a stable Delta needs pole_radps > 0";

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check(const ElevatorDisk& disk) {
  if (!(std::abs(disk.value) < 1.0))
    throw InputError("", "elevator_disk.value", number_text(disk.value), kNormExpectation);
  if (disk.kind == DiskDeltaKind::kAllPass &&
      !(disk.pole_radps > 0.0 && std::isfinite(disk.pole_radps)))
    throw InputError("", "elevator_disk.pole_radps", number_text(disk.pole_radps),
                     kPoleExpectation);
}
}  // namespace

DiskElementRealisation realisation(const ElevatorDisk& disk) {
  check(disk);
  const double g = disk.value;
  if (disk.kind == DiskDeltaKind::kStatic) return {0, 0.0, 0.0, 0.0, (1.0 + g) / (1.0 - g)};
  // K (s + z) / (s + p) = K + K (z - p) / (s + p), and K (z - p) = -4 g a / (1 - g)^2 (written
  // so to avoid the cancellation of z - p for small g).
  const double a = disk.pole_radps;
  const double p = a * (1.0 + g) / (1.0 - g);
  return {1, -p, 1.0, -4.0 * g * a / ((1.0 - g) * (1.0 - g)), (1.0 + g) / (1.0 - g)};
}

std::string describe(const ElevatorDisk& disk) {
  std::ostringstream s;
  if (disk.kind == DiskDeltaKind::kStatic) {
    s << "static Delta = " << disk.value;
  } else {
    s << "all-pass Delta = " << disk.value << " (s - " << disk.pole_radps << ")/(s + "
      << disk.pole_radps << ")";
  }
  s << " on the elevator command's deviation from the nominal run";
  return s.str();
}

ElevatorDisk load_elevator_disk(const YamlMap& m) {
  ElevatorDisk disk;
  const bool all_pass = m.choice("kind", {"static", "all_pass"}) == "all_pass";
  if (!all_pass && m.has("pole_radps"))
    m.fail("pole_radps", m.text("pole_radps"),
           "no pole_radps for kind static (kind: all_pass has a pole)");
  if (all_pass)
    m.allow_only({"kind", "value", "pole_radps"});
  else
    m.allow_only({"kind", "value"});
  disk.kind = all_pass ? DiskDeltaKind::kAllPass : DiskDeltaKind::kStatic;
  disk.value = m.number("value");
  if (!(std::abs(disk.value) < 1.0)) m.fail("value", m.text("value"), kNormExpectation);
  if (all_pass) {
    disk.pole_radps = m.number("pole_radps");
    if (!(disk.pole_radps > 0.0 && disk.pole_radps <= kMaxPoleRadps))
      m.fail("pole_radps", m.text("pole_radps"), kPoleExpectation);
  }
  return disk;
}

}  // namespace hale::sim
