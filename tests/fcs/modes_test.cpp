// Mode logic of the flight-control computer on the linear plant: bumpless transfer, hold on the
// trailer, anti-windup, command limits, rejected inputs, determinism and no allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <thread>

#include "fcs_test_support.hpp"
#include "test_plant.hpp"

// Counts every allocation of the test program, to prove that step() makes none.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// GCC 12 inlines these into gtest's `new TestClass` and, not seeing the replacement operator new
// above, warns of a malloc/delete mismatch (-Wmismatched-new-delete; seen in the sanitizer build):
// the pair is matched by construction here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace hale::fcs::testing {
namespace {

namespace ps = plant_state;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxTransitionStepRad = 0.5 * kDeg;  // issue requirement for a mode change

// Closed-loop simulation of the discrete computer on the linear plant, sample by sample.
class LoopSim {
 public:
  explicit LoopSim(const ControlLaws& laws, const PilotInput& start)
      : laws_(laws),
        plant_(hale_plant()),
        fcc_(laws),
        prop_(zoh(plant_.a, plant_.b, laws.sample_period_s)),
        x_(Eigen::VectorXd::Zero(plant_.a.rows())) {
    fcc_.initialize(measure(plant_, x_), start, trim_commands());
  }
  // `elevator_disturbance_rad` adds to the command at the actuator input (a moment disturbance).
  SurfaceCommands step(const PilotInput& p, double elevator_disturbance_rad = 0.0) {
    const SurfaceCommands c = fcc_.step(measure(plant_, x_), p);
    const SurfaceCommands t = trim_commands();
    Eigen::Vector4d u;
    u << c.elevator_rad - t.elevator_rad + elevator_disturbance_rad, c.aileron_rad - t.aileron_rad,
        c.rudder_rad - t.rudder_rad, c.throttle - t.throttle;
    x_ = prop_.phi * x_ + prop_.gamma * u;
    return c;
  }
  [[nodiscard]] const Eigen::VectorXd& x() const { return x_; }
  [[nodiscard]] const FlightControlComputer& fcc() const { return fcc_; }
  [[nodiscard]] double theta() const { return trim_measurements().pitch_rad + x_(ps::kTheta); }

 private:
  const ControlLaws& laws_;
  LinearSystem plant_;
  FlightControlComputer fcc_;
  Propagator prop_;
  Eigen::VectorXd x_;
};

PilotInput flight_path_pilot() {
  PilotInput p;
  p.mode = Mode::kFlightPath;
  p.throttle = trim_commands().throttle;
  p.veas_ref_mps = kV0;
  p.pitch_attitude_cmd_rad = trim_measurements().pitch_rad;
  return p;
}

TEST(Modes, EveryModeChangeIsBumpless) {
  const ControlLaws laws = shipped_laws();
  PilotInput p = flight_path_pilot();
  LoopSim sim(laws, p);
  const int per_s = laws.sample_rate_hz;
  double previous = trim_commands().elevator_rad;
  struct Switch {
    double t_s;
    Mode mode;
    double naive_step_rad;  // what the new law alone would have jumped by
    double step_rad = 0.0;
  };
  std::vector<Switch> switches;
  for (int k = 0; k < 25 * per_s; ++k) {
    const double t = static_cast<double>(k) / per_s;
    PilotInput q = p;
    // A manoeuvre so that every switch happens away from trim.
    q.pitch_attitude_cmd_rad = p.pitch_attitude_cmd_rad + (t > 1.0 ? 3.0 * kDeg : 0.0);
    Mode mode = Mode::kFlightPath;
    if (t >= 5.0) mode = Mode::kAugmented;
    if (t >= 10.0) mode = Mode::kManual;
    if (t >= 15.0) mode = Mode::kFlightPath;
    if (t >= 20.0) mode = Mode::kAugmented;
    q.mode = mode;
    q.pitch_rate_cmd_radps = 3.0 * kDeg;  // the AUGMENTED pilot pulls
    q.elevator_rad = -8.0 * kDeg;         // the MANUAL stick differs from the law's elevator
    q.veas_ref_mps = t >= 15.0 ? kV0 + 1.0 : kV0;
    q.climb_rate_given = t >= 15.0;
    q.climb_rate_ref_mps = 0.5;
    const bool switching = k > 0 && mode != sim.fcc().mode();
    double naive = 0.0;
    if (switching) {
      // The jump a switch without synchronisation would produce, from the law of docs/fcs.md.
      if (mode == Mode::kManual) naive = q.elevator_rad - previous;
      if (mode == Mode::kAugmented) naive = -laws.pitch.k_q_s * q.pitch_rate_cmd_radps;
    }
    const double e = sim.step(q).elevator_rad;
    if (switching) switches.push_back({t, mode, naive, e - previous});
    previous = e;
  }
  ASSERT_EQ(switches.size(), 4u);
  for (const auto& s : switches) {
    std::printf("switch to %-11s at %4.1f s: elevator step %.4f deg (unsynchronised %.2f deg)\n",
                std::string(to_string(s.mode)).c_str(), s.t_s, s.step_rad / kDeg,
                s.naive_step_rad / kDeg);
    EXPECT_LT(std::abs(s.step_rad), kMaxTransitionStepRad) << to_string(s.mode) << " at " << s.t_s;
  }
  // The scenario is demanding: without synchronisation these switches would exceed the bound.
  EXPECT_GT(std::abs(switches[0].naive_step_rad), kMaxTransitionStepRad);
  EXPECT_GT(std::abs(switches[1].naive_step_rad), kMaxTransitionStepRad);
  // After the last switch the attitude-hold law has taken over: theta_cmd is followed.
  EXPECT_NEAR(sim.theta(), sim.fcc().signal(Signal::kThetaCmd), 0.5 * kDeg);
}

TEST(Modes, HeldOnTheTrailerOutputsTrimAndReleasesBumplessly) {
  const ControlLaws laws = shipped_laws();
  PilotInput p = flight_path_pilot();
  p.held = true;
  p.pitch_attitude_cmd_rad = 8.0 * kDeg;  // the rotation command waits for the release
  FlightControlComputer fcc(laws);
  Measurements m = trim_measurements();
  const SurfaceCommands trim = trim_commands();
  fcc.initialize(m, p, trim);
  for (int k = 0; k < 100; ++k) {
    m.veas_mps = kV0 + 0.02 * k;  // the trailer accelerates, the attitude is fixed
    m.pitch_rate_radps = 0.01 * std::sin(0.3 * k);
    const SurfaceCommands c = fcc.step(m, p);
    ASSERT_EQ(c.elevator_rad, trim.elevator_rad);
    ASSERT_EQ(c.throttle, trim.throttle);
    ASSERT_EQ(c.aileron_rad, trim.aileron_rad);
    ASSERT_EQ(c.rudder_rad, trim.rudder_rad);
    ASSERT_EQ(fcc.signal(Signal::kPitchIntegrator), 0.0);  // held: nothing integrates
    ASSERT_EQ(fcc.signal(Signal::kSpeedIntegrator), 0.0);
  }
  p.held = false;
  double previous = trim.elevator_rad;
  double max_step = 0.0;
  for (int k = 0; k < 50; ++k) {
    const SurfaceCommands c = fcc.step(m, p);
    max_step = std::max(max_step, std::abs(c.elevator_rad - previous));
    previous = c.elevator_rad;
  }
  EXPECT_LT(max_step, kMaxTransitionStepRad);
  // The rotation starts at the attitude-command rate limit, from the measured attitude.
  EXPECT_NEAR(fcc.signal(Signal::kThetaCmd),
              m.pitch_rad + 50 * laws.pitch.theta_cmd.rate_max_per_s * laws.sample_period_s, 1e-12);
}

// A nose-down pitching-moment disturbance beyond the elevator's authority (expressed as an
// equivalent elevator deflection at the actuator input) holds the elevator at its stop for 6 s
// while the attitude error persists; then it vanishes. Returns the attitude overshoot above the
// held attitude after the disturbance, and the attitude error at the end.
struct WindupResult {
  double overshoot_rad = 0.0;
  double final_error_rad = 0.0;
  double saturated_s = 0.0;
};

WindupResult disturbance_recovery(bool anti_windup) {
  const ControlLaws laws =
      shipped_laws({std::string("anti_windup=") + (anti_windup ? "true" : "false"),
                    "surfaces.elevator.min_deg=-5", "surfaces.elevator.max_deg=5",
                    "speed.k_v_rad_per_mps=0", "speed.k_v_i_rad_per_m=0"});
  constexpr double kDisturbanceRad = 7.0 * kDeg;
  constexpr double kOnS = 1.0, kOffS = 7.0, kEndS = 40.0;
  PilotInput p = flight_path_pilot();
  LoopSim sim(laws, p);
  const double theta_ref = p.pitch_attitude_cmd_rad;
  WindupResult r;
  for (int k = 0; k < static_cast<int>(kEndS * laws.sample_rate_hz); ++k) {
    const double t = k * laws.sample_period_s;
    sim.step(p, t >= kOnS && t < kOffS ? kDisturbanceRad : 0.0);
    if (sim.fcc().signal(Signal::kElevatorSaturation) != 0.0) r.saturated_s += laws.sample_period_s;
    if (t >= kOffS) r.overshoot_rad = std::max(r.overshoot_rad, sim.theta() - theta_ref);
  }
  r.final_error_rad = std::abs(sim.theta() - theta_ref);
  return r;
}

TEST(Modes, AntiWindupRecoversWithoutTheOvershootOfAnUnprotectedIntegrator) {
  const WindupResult prot = disturbance_recovery(true);
  const WindupResult unprot = disturbance_recovery(false);
  std::printf(
      "elevator saturated %.2f s; overshoot after release %.2f deg with anti-windup, "
      "%.2f deg without\n",
      prot.saturated_s, prot.overshoot_rad / kDeg, unprot.overshoot_rad / kDeg);
  ASSERT_GT(prot.saturated_s, 4.0) << "the scenario must hold the elevator at its stop";
  ASSERT_GT(unprot.saturated_s, 4.0);
  EXPECT_GT(unprot.overshoot_rad, 2.0 * prot.overshoot_rad);
  EXPECT_LT(prot.final_error_rad, 0.05 * kDeg);  // and the protected loop still converges
}

TEST(Modes, AttitudeCommandIsLimitedInValueAndRate) {
  // Speed loop open, so that the attitude command is the pilot's alone.
  const ControlLaws laws = shipped_laws({"speed.k_v_rad_per_mps=0", "speed.k_v_i_rad_per_m=0"});
  PilotInput p = flight_path_pilot();
  p.pitch_attitude_cmd_rad = 40.0 * kDeg;  // beyond the 20 deg limit
  LoopSim sim(laws, p);
  double previous = sim.fcc().signal(Signal::kThetaCmd);
  const double max_step = laws.pitch.theta_cmd.rate_max_per_s * laws.sample_period_s;
  for (int k = 0; k < 20 * laws.sample_rate_hz; ++k) {
    sim.step(p);
    const double tc = sim.fcc().signal(Signal::kThetaCmd);
    ASSERT_LE(tc, laws.pitch.theta_cmd.max + 1e-15);
    if (k > 0) {
      ASSERT_LE(std::abs(tc - previous), max_step * (1.0 + 1e-12));
    }
    previous = tc;
  }
  EXPECT_DOUBLE_EQ(previous, laws.pitch.theta_cmd.max);
  EXPECT_EQ(sim.fcc().signal(Signal::kThetaCmdSaturation), 1.0);
}

TEST(Modes, ManualSurfaceCommandsAreRateAndPositionLimited) {
  const ControlLaws laws = shipped_laws();
  PilotInput p;
  p.mode = Mode::kManual;
  p.throttle = 0.4;
  FlightControlComputer fcc(laws);
  SurfaceCommands trim;
  trim.throttle = 0.4;
  fcc.initialize(trim_measurements(), p, trim);
  fcc.step(trim_measurements(), p);
  p.elevator_rad = 40.0 * kDeg;  // beyond the 25 deg stop
  const double per_sample = laws.elevator.rate_max_per_s * laws.sample_period_s;
  double e = 0.0;
  int samples = 0;
  while (e < laws.elevator.max && samples < 1000) {
    e = fcc.step(trim_measurements(), p).elevator_rad;
    ++samples;
  }
  EXPECT_DOUBLE_EQ(e, laws.elevator.max);
  // 25 deg at 60 deg/s: ceil(25 / 1.2) samples, not fewer.
  EXPECT_EQ(samples, static_cast<int>(std::ceil(laws.elevator.max / per_sample - 1e-9)));
}

TEST(Modes, NonFiniteMeasurementIsRejectedAndReported) {
  const ControlLaws laws = shipped_laws();
  PilotInput p = flight_path_pilot();
  FlightControlComputer fcc(laws);
  fcc.initialize(trim_measurements(), p, trim_commands());
  const SurfaceCommands before = fcc.step(trim_measurements(), p);
  Measurements bad = trim_measurements();
  bad.pitch_rate_radps = std::numeric_limits<double>::quiet_NaN();
  const SurfaceCommands held = fcc.step(bad, p);
  EXPECT_TRUE(fcc.input_fault());
  EXPECT_EQ(fcc.signal(Signal::kInputFault), 1.0);
  EXPECT_EQ(held.elevator_rad, before.elevator_rad);
  const SurfaceCommands after = fcc.step(trim_measurements(), p);
  EXPECT_FALSE(fcc.input_fault());
  EXPECT_TRUE(std::isfinite(after.elevator_rad));
}

TEST(Modes, ManagedModeFollowsTheExternalFlightPathVector) {
  const ControlLaws laws = shipped_laws();
  PilotInput p = flight_path_pilot();
  p.mode = Mode::kManaged;
  p.managed = {kV0, 0.3, true};  // climb at 0.3 m/s: the thrust loop engages
  p.climb_rate_given = false;    // the operator's own references are ignored in MANAGED
  p.veas_ref_mps = kV0 + 5.0;
  LoopSim sim(laws, p);
  for (int k = 0; k < 120 * laws.sample_rate_hz; ++k) sim.step(p);
  const Eigen::VectorXd& x = sim.x();
  const double hdot = kV0 * (x(ps::kTheta) - x(ps::kAlpha));
  EXPECT_NEAR(hdot, 0.3, 0.01);
  EXPECT_NEAR(x(ps::kU), 0.0, 0.02);
  EXPECT_EQ(sim.fcc().signal(Signal::kMode), 3.0);
}

// Runs a fixed manoeuvre and returns the elevator history.
std::vector<double> manoeuvre(const ControlLaws& laws) {
  PilotInput p = flight_path_pilot();
  LoopSim sim(laws, p);
  std::vector<double> out;
  for (int k = 0; k < 500; ++k) {
    p.veas_ref_mps = kV0 + (k > 100 ? 0.5 : 0.0);
    p.roll_cmd_rad = k > 200 ? 5.0 * kDeg : 0.0;
    out.push_back(sim.step(p).elevator_rad);
  }
  return out;
}

TEST(Modes, ResultsAreBitIdenticalAcrossCopiesAndThreads) {
  const ControlLaws laws = shipped_laws();  // shared read-only by both threads
  const std::vector<double> serial = manoeuvre(laws);
  std::vector<double> a, b;
  std::thread ta([&] { a = manoeuvre(laws); });
  std::thread tb([&] { b = manoeuvre(laws); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

TEST(Modes, StepAllocatesNothing) {
  const ControlLaws laws = shipped_laws();
  PilotInput p = flight_path_pilot();
  p.climb_rate_given = true;
  FlightControlComputer fcc(laws);
  fcc.initialize(trim_measurements(), p, trim_commands());
  Measurements m = trim_measurements();
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 1000; ++k) {
    m.pitch_rate_radps = 0.01 * std::sin(0.01 * k);
    p.mode = (k / 100) % 2 ? Mode::kAugmented : Mode::kFlightPath;
    sink += fcc.step(m, p).elevator_rad;
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hale::fcs::testing
