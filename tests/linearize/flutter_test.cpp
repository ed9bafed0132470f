// Aeroelastic stability sweep against classical results: the Goland wing's natural frequencies
// and flutter point (Goland 1945; Patil, Hodges & Cesnik 2001), beam theory for the uncoupled
// frequencies, the in-vacuo and apparent-mass limits, and the state-space model (Wagner lags)
// against the p-k method with Theodorsen's exact function.
#include "linearize/flutter.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "tests/support/scratch.hpp"

namespace hale::linearize {
namespace {

using std::numbers::pi;

const std::string kGolandFile = "data/goland/goland-wing.yaml";

// Published results for the Goland wing (strip theory, Theodorsen aerodynamics, sea-level air
// 1.225 kg/m^3, the density of the shipped file). Goland, "The flutter of a uniform cantilever
// wing", J. Appl. Mech. 12(4), 1945, A197-A208:
constexpr double kGolandFlutterSpeedMps = 137.2;  // 450 ft/s
constexpr double kGolandFlutterFrequencyRadps = 70.7;
// Patil, Hodges & Cesnik, J. Aircraft 38(1), 2001 (intrinsic beam, finite-state aerodynamics):
constexpr double kPatilFlutterSpeedMps = 135.6;
constexpr double kPatilFlutterFrequencyRadps = 70.2;
constexpr double kFlutterTolerance = 0.05;  // the acceptance band
// Coupled natural frequencies of the Goland wing as tabulated by Patil, Hodges & Cesnik (2001):
// first bending, first torsion, second bending. They lie 1-3 % above the exact solution of the
// beam equations with the data above (computed below: 48.2, 95.7, 243.8 rad/s); the first even
// lies above the uncoupled bending frequency, 49.5 rad/s, which the inertial coupling can only
// lower (Rayleigh's principle), so the table rests on slightly different data.
constexpr double kPublishedBending1Radps = 49.6;
constexpr double kPublishedTorsion1Radps = 97.0;
constexpr double kPublishedBending2Radps = 248.5;
constexpr double kPublishedTolerance = 0.035;
constexpr double kExactTolerance = 0.005;     // FE with 24 elements against the exact solution
constexpr double kFrequencyTolerance = 0.01;  // against uncoupled beam theory

// Goland's wing data, SI.
constexpr double kSpanM = 6.096;
constexpr double kChordM = 1.8288;
constexpr double kEiNm2 = 9.77e6;
constexpr double kGjNm2 = 0.988e6;
constexpr double kMassKgpm = 35.71;
constexpr double kInertiaKgm = 8.64;
constexpr double kStaticMomentKg = kMassKgpm * 0.10 * kChordM;  // CG 0.1 chord aft of the axis

// Exact free vibration of the uniform cantilever with bending-torsion inertial coupling (Goland's
// structural problem): EI w'''' = omega^2 (m w + S theta), -GJ theta'' = omega^2 (I theta + S w).
// theta = sum c f(y) with f'' = s f, s a root of
//   EI GJ s^3 + EI I omega^2 s^2 - m GJ omega^2 s - omega^4 (m I - S^2) = 0,
// and w = kappa f with kappa = -(GJ s + I omega^2) / (S omega^2). The clamped root (w, w', theta)
// and the free tip (w'', w''', theta') give a 6 x 6 determinant in the coefficients, zero at a
// natural frequency.
double coupled_beam_determinant(double omega) {
  const double w2 = omega * omega;
  const double a3 = kEiNm2 * kGjNm2;
  Eigen::Matrix3d companion = Eigen::Matrix3d::Zero();
  companion(0, 0) = -kEiNm2 * kInertiaKgm * w2 / a3;
  companion(0, 1) = kMassKgpm * kGjNm2 * w2 / a3;
  companion(0, 2) = w2 * w2 * (kMassKgpm * kInertiaKgm - kStaticMomentKg * kStaticMomentKg) / a3;
  companion(1, 0) = 1.0;
  companion(2, 1) = 1.0;
  const Eigen::EigenSolver<Eigen::Matrix3d> roots(companion, false);
  Eigen::Matrix<double, 6, 6> conditions;
  for (int k = 0; k < 3; ++k) {
    const double s = roots.eigenvalues()(k).real();
    const double r = std::sqrt(std::abs(s));
    const double sg = s > 0.0 ? 1.0 : -1.0;
    const double kappa = -(kGjNm2 * s + kInertiaKgm * w2) / (kStaticMomentKg * w2);
    for (int j = 0; j < 2; ++j) {
      // d-th derivative of cosh/sinh (s > 0) or cos/sin (s < 0) of r y.
      const auto f = [&](double y, int d) {
        const double even = s > 0.0 ? std::cosh(r * y) : std::cos(r * y);
        const double odd = s > 0.0 ? std::sinh(r * y) : std::sin(r * y);
        const double of_even[4] = {even, sg * r * odd, sg * r * r * even, r * r * r * odd};
        const double of_odd[4] = {odd, r * even, sg * r * r * odd, sg * r * r * r * even};
        return j == 0 ? of_even[d] : of_odd[d];
      };
      Eigen::Matrix<double, 6, 1> col;
      col << f(0.0, 0), kappa * f(0.0, 0), kappa * f(0.0, 1), f(kSpanM, 1), kappa * f(kSpanM, 2),
          kappa * f(kSpanM, 3);
      conditions.col(2 * k + j) = col / col.cwiseAbs().maxCoeff();
    }
  }
  return conditions.determinant();
}

// The lowest `count` natural frequencies: sign changes of the determinant, bisected.
std::vector<double> exact_coupled_frequencies_radps(std::size_t count) {
  std::vector<double> found;
  constexpr double kStep = 0.25;
  for (double lo = 5.0; found.size() < count && lo < 1000.0; lo += kStep) {
    double a = lo;
    double b = lo + kStep;
    const bool a_positive = coupled_beam_determinant(a) > 0.0;
    if (a_positive == (coupled_beam_determinant(b) > 0.0)) continue;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (a + b);
      (((coupled_beam_determinant(mid) > 0.0) == a_positive) ? a : b) = mid;
    }
    found.push_back(0.5 * (a + b));
  }
  return found;
}

double in_vacuo_radps(const FlutterModel& m, int j) {
  return std::sqrt(m.stiffness_ff(j, j) / m.mass_ff(j, j));
}

FlutterSweepOptions goland_sweep(const WingDataFile& wing, FlutterMethod method) {
  FlutterSweepOptions o;
  o.density_kgpm3 = wing.density_kgpm3;
  o.airspeed_min_mps = wing.airspeed_min_mps;
  o.airspeed_max_mps = wing.airspeed_max_mps;
  o.airspeed_points = wing.airspeed_points;
  o.method = method;
  return o;
}

const WingDataFile& goland() {
  static const WingDataFile wing = load_wing_data_file(kGolandFile);
  return wing;
}

const FlutterSweep& goland_state_space_sweep() {
  static const FlutterSweep sweep =
      flutter_sweep(goland().model, goland_sweep(goland(), FlutterMethod::state_space));
  return sweep;
}

TEST(FlutterGoland, CoupledNaturalFrequenciesMatchTheExactSolutionAndPublished) {
  const FlutterModel& m = goland().model;
  ASSERT_GE(m.mode_count(), 4);
  const std::vector<double> exact = exact_coupled_frequencies_radps(4);
  ASSERT_EQ(exact.size(), 4u);
  for (std::size_t j = 0; j < 4; ++j)
    EXPECT_NEAR(in_vacuo_radps(m, static_cast<int>(j)), exact[j], kExactTolerance * exact[j])
        << m.mode_labels[j];
  EXPECT_NEAR(in_vacuo_radps(m, 0), kPublishedBending1Radps,
              kPublishedTolerance * kPublishedBending1Radps);
  EXPECT_NEAR(in_vacuo_radps(m, 1), kPublishedTorsion1Radps,
              kPublishedTolerance * kPublishedTorsion1Radps);
  EXPECT_NEAR(in_vacuo_radps(m, 2), kPublishedBending2Radps,
              kPublishedTolerance * kPublishedBending2Radps);
  EXPECT_EQ(m.mode_labels[0], "bending 1");
  EXPECT_EQ(m.mode_labels[1], "torsion 1");
}

TEST(FlutterGoland, UncoupledFrequenciesMatchBeamTheory) {
  // Centre of mass on the elastic axis: Euler-Bernoulli bending, (beta L)^2 sqrt(EI / (m L^4))
  // with beta L = 1.8751, and St-Venant torsion, pi / (2 L) sqrt(GJ / I).
  const WingDataFile wing = load_wing_data_file(kGolandFile, {{"wing.cg_chord_fraction", "0.33"}});
  const double bending = 1.8751 * 1.8751 * std::sqrt(kEiNm2 / (kMassKgpm * std::pow(kSpanM, 4)));
  const double torsion = pi / (2.0 * kSpanM) * std::sqrt(kGjNm2 / kInertiaKgm);
  EXPECT_NEAR(in_vacuo_radps(wing.model, 0), bending, kFrequencyTolerance * bending);  // 49.5
  EXPECT_NEAR(in_vacuo_radps(wing.model, 1), torsion, kFrequencyTolerance * torsion);  // 87.1
}

TEST(FlutterGoland, StateSpaceFlutterPointWithinFivePercentOfPublished) {
  const Instability* f = goland_state_space_sweep().flutter();
  ASSERT_NE(f, nullptr) << "no flutter up to 200 m/s";
  EXPECT_EQ(f->label, "torsion 1") << "the torsion branch goes unstable";
  EXPECT_NEAR(f->airspeed_mps, kGolandFlutterSpeedMps, kFlutterTolerance * kGolandFlutterSpeedMps);
  EXPECT_NEAR(f->frequency_radps, kGolandFlutterFrequencyRadps,
              kFlutterTolerance * kGolandFlutterFrequencyRadps);
  EXPECT_NEAR(f->airspeed_mps, kPatilFlutterSpeedMps, kFlutterTolerance * kPatilFlutterSpeedMps);
  EXPECT_NEAR(f->frequency_radps, kPatilFlutterFrequencyRadps,
              kFlutterTolerance * kPatilFlutterFrequencyRadps);
}

TEST(FlutterGoland, PkWithExactTheodorsenAgreesWithStateSpaceAndPublished) {
  const FlutterSweep pk = flutter_sweep(goland().model, goland_sweep(goland(), FlutterMethod::pk));
  const Instability* f = pk.flutter();
  const Instability* g = goland_state_space_sweep().flutter();
  ASSERT_NE(f, nullptr);
  ASSERT_NE(g, nullptr);
  // The Wagner fit's C(k) is within about 1 % of the exact function near k = 0.1 - 0.5.
  constexpr double kMethodsAgree = 0.02;
  EXPECT_NEAR(f->airspeed_mps, g->airspeed_mps, kMethodsAgree * f->airspeed_mps);
  EXPECT_NEAR(f->frequency_radps, g->frequency_radps, kMethodsAgree * f->frequency_radps);
  EXPECT_NEAR(f->airspeed_mps, kGolandFlutterSpeedMps, kFlutterTolerance * kGolandFlutterSpeedMps);
  EXPECT_NEAR(f->frequency_radps, kGolandFlutterFrequencyRadps,
              kFlutterTolerance * kGolandFlutterFrequencyRadps);
  // At flutter the p-k root is a true eigenvalue (Re p = 0), so both methods see the same
  // damping trend below it: every mode damped halfway to flutter.
  const std::size_t half = pk.airspeed_mps.size() / 3;
  for (const auto& m : pk.modes) EXPECT_GT(m.damping_ratio[half], 0.0) << m.label;
}

TEST(FlutterGoland, VacuumEigenvaluesAreTheStructuralOnes) {
  const FlutterModel& m = goland().model;
  const double v = 50.0;
  const AeroelasticStateSpace ss = aeroelastic_state_space(m, v, 0.0);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(ss.a, false);
  constexpr double kEigenTol = 1e-8;
  for (int j = 0; j < m.mode_count(); ++j) {
    const double omega = in_vacuo_radps(m, j);
    double nearest = 1e300;
    for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i)
      nearest =
          std::min(nearest, std::abs(eig.eigenvalues()(i) - std::complex<double>(0.0, omega)));
    EXPECT_LT(nearest, kEigenTol * omega) << m.mode_labels[static_cast<std::size_t>(j)];
  }
  // The lags decouple: R. T. Jones's rates 0.0455 and 0.3 per semi-chord travelled.
  const double b = 0.5 * kChordM;
  for (const double rate : {0.0455, 0.3}) {
    int count = 0;
    for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i)
      if (std::abs(eig.eigenvalues()(i) + rate * v / b) < 1e-8 * rate * v / b) ++count;
    EXPECT_EQ(count, static_cast<int>(m.strips.size())) << rate;
  }
}

TEST(FlutterGoland, NearZeroAirspeedOnlyTheApparentMassRemains) {
  // As V -> 0 the circulatory loads vanish and the air adds the mass of Theodorsen's
  // non-circulatory terms, per strip pi rho b^2 [[1, -b a], [-b a, b^2 (1/8 + a^2)]] on (h, alpha)
  // (the lift is up and h down, so the plunge row changes sign twice).
  const FlutterModel& m = goland().model;
  const double rho = goland().density_kgpm3;
  Eigen::MatrixXd added = Eigen::MatrixXd::Zero(m.mode_count(), m.mode_count());
  for (const FlutterStrip& s : m.strips) {
    const double b = s.semi_chord_m;
    const double a = s.elastic_axis_a;
    Eigen::MatrixXd shapes(2, m.mode_count());
    shapes << s.plunge_m_per_mode, s.pitch_rad_per_mode;
    Eigen::Matrix2d section;
    section << 1.0, -b * a, -b * a, b * b * (0.125 + a * a);
    added += s.width_m * pi * rho * b * b * shapes.transpose() * section * shapes;
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> wet(m.stiffness_ff,
                                                                      m.mass_ff + added);
  const AeroelasticStateSpace ss = aeroelastic_state_space(m, 1e-6, rho);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(ss.a, false);
  for (Eigen::Index j = 0; j < wet.eigenvalues().size(); ++j) {
    const double omega = std::sqrt(wet.eigenvalues()(j));
    double nearest = 1e300;
    for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i)
      nearest =
          std::min(nearest, std::abs(eig.eigenvalues()(i) - std::complex<double>(0.0, omega)));
    EXPECT_LT(nearest, 1e-6 * omega) << "mode " << j;
  }
  EXPECT_LT(std::sqrt(wet.eigenvalues()(0)), in_vacuo_radps(m, 0)) << "the air adds mass";
}

// ---- bad input -------------------------------------------------------------------------------

// Loads the Goland file with one override (or extra text appended) and returns the message of
// the InputError it must raise, which names the file.
std::string expect_input_error(const Overrides& overrides, const std::string& appended = "") {
  std::string path = kGolandFile;
  if (!appended.empty()) {
    const std::filesystem::path dir = hale::testing::scratch_root() / "hale-flutter-test";
    std::filesystem::create_directories(dir);
    path = (dir / "bad-wing.yaml").string();
    std::ifstream in(kGolandFile);
    std::ofstream(path) << in.rdbuf() << appended;
  }
  try {
    (void)load_wing_data_file(path, overrides);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

TEST(FlutterInput, BadWingFileNamesFileKeyValueAndExpectation) {
  const std::string chord = expect_input_error({{"wing.chord_m", "-1.8"}});
  EXPECT_NE(chord.find("wing.chord_m"), std::string::npos) << chord;
  EXPECT_NE(chord.find("-1.8"), std::string::npos) << chord;
  const std::string inertia = expect_input_error({{"wing.torsional_inertia_kgm2pm", "0.5"}});
  EXPECT_NE(inertia.find("wing.torsional_inertia_kgm2pm"), std::string::npos) << inertia;
  const std::string strips = expect_input_error({{"aerodynamics.strips", "0"}});
  EXPECT_NE(strips.find("aerodynamics.strips"), std::string::npos) << strips;
  const std::string modes = expect_input_error({{"structure.modes", "90"}});
  EXPECT_NE(modes.find("modes"), std::string::npos) << modes;
  const std::string typo = expect_input_error({}, "\nflutter_speed_mps: 137\n");
  EXPECT_NE(typo.find("flutter_speed_mps"), std::string::npos) << typo;
}

TEST(FlutterInput, BadSweepOptionsNameTheOption) {
  FlutterSweepOptions o = goland_sweep(goland(), FlutterMethod::state_space);
  o.airspeed_max_mps = o.airspeed_min_mps;
  try {
    (void)flutter_sweep(goland().model, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("airspeed_max_mps"), std::string::npos) << e.what();
  }
  o = goland_sweep(goland(), FlutterMethod::state_space);
  o.density_kgpm3 = -1.0;
  EXPECT_THROW((void)flutter_sweep(goland().model, o), InputError);
}

}  // namespace
}  // namespace hale::linearize
