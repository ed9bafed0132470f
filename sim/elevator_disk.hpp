#pragma once
// The elevator disk uncertainty of the linear analysis (linearize/analysis_loop.hpp, paper Fig. 6)
// as an element of the nonlinear simulation: between the flight-control command and the elevator
// actuator, u_p = G u with G = (1 + Delta) / (1 - Delta), Delta a stable LTI SISO perturbation of
// H-infinity norm |value| < 1. The simulator applies it to the deviation of the command from the
// nominal run's command (sim/simulation.hpp), as the analysis perturbs about the nominal
// trajectory.
//
//   static:   Delta = delta                  G = (1 + delta) / (1 - delta)
//   all-pass: Delta(s) = g (s - a) / (s + a)  G(s) = K (s + z) / (s + p),
//             K = (1 + g) / (1 - g), p = a (1 + g) / (1 - g), z = a (1 - g) / (1 + g)
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/yaml_access.hpp"

namespace hale::sim {

enum class DiskDeltaKind { kStatic, kAllPass };

struct ElevatorDisk {
  DiskDeltaKind kind = DiskDeltaKind::kStatic;
  double value = 0.0;       // static: delta; all-pass: g. |value| < 1
  double pole_radps = 1.0;  // all-pass: a > 0
  // Elevator command of the nominal run at every FCS tick (index = tick) [rad], shared read-only;
  // null: simulate() computes it with nominal_elevator_commands().
  std::shared_ptr<const std::vector<double>> reference_command_rad;
  [[nodiscard]] double norm() const { return std::abs(value); }  // ||Delta||_inf
};

// The element's state-space realisation of G = (1 + Delta) / (1 - Delta): x' = a x + b e,
// y = c x + d e with one state (all-pass) or none (static; a = b = c = 0).
struct DiskElementRealisation {
  int states = 0;
  double a = 0.0;  // [1/s]
  double b = 0.0;
  double c = 0.0;  // [1/s]
  double d = 0.0;
};

// Throws InputError unless |value| < 1 (and, all-pass, pole_radps > 0), both finite.
DiskElementRealisation realisation(const ElevatorDisk& disk);

// "static Delta = 0.3 ..." or "all-pass Delta = -0.4 (s - 2)/(s + 2) ...", for events and logs.
std::string describe(const ElevatorDisk& disk);

// The element in sampled time: its input e is held over each sample (the FCS's zero-order hold),
// so the state is propagated exactly, x(tau) = e^{a tau} x_k + b e_k (e^{a tau} - 1) / a. The
// state starts at 0.
class ElevatorDiskElement {
 public:
  explicit ElevatorDiskElement(const ElevatorDisk& disk) : r_(sim::realisation(disk)) {}

  // The input held from the start of this sample [rad].
  void begin_sample(double e_rad) noexcept { e_rad_ = e_rad; }
  // y at tau_s into the sample [rad].
  [[nodiscard]] double output(double tau_s) const noexcept {
    return r_.c * state_at(tau_s) + r_.d * e_rad_;
  }
  // Moves the state to the end of a sample of length dt_s.
  void end_sample(double dt_s) noexcept { x_ = state_at(dt_s); }

  [[nodiscard]] double state() const noexcept { return x_; }
  [[nodiscard]] const DiskElementRealisation& realisation() const noexcept { return r_; }

 private:
  [[nodiscard]] double state_at(double tau_s) const noexcept {
    if (r_.states == 0) return 0.0;
    // expm1 keeps (e^{a tau} - 1) / a accurate for a tau << 1.
    return std::exp(r_.a * tau_s) * x_ + r_.b * e_rad_ * std::expm1(r_.a * tau_s) / r_.a;
  }

  DiskElementRealisation r_;
  double x_ = 0.0;      // [rad s]
  double e_rad_ = 0.0;  // input held over the current sample
};

// Keys: kind (static | all_pass), value (in (-1, 1)), pole_radps (> 0, all_pass only). Throws
// InputError naming file, key, value and expectation.
ElevatorDisk load_elevator_disk(const YamlMap& map);

}  // namespace hale::sim
