// The verbs as a user runs them: bad input exits 2 with a message naming the option and the
// expectation; `hale margins --json` reports a disk consistent with its own bound; the problem
// that `hale linearize` writes runs in `hale iqc` with the nominal gain of the Gramian.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "iqc/problem_file.hpp"
#include "linearize/analysis_loop.hpp"
#include "linearize/ltv_model.hpp"
#include "tests/support/scratch.hpp"

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;  // stdout only
  std::string all;  // stdout and stderr
};

std::string hale_exe() {
  const char* exe = std::getenv("HALE_EXE");
  return exe != nullptr ? exe : std::string(HALE_BINARY_DIR) + "/bin/hale";
}

CliRun run(const std::string& args) {
  CliRun r;
  // One file per test process: ctest runs the tests of this file concurrently.
  const std::string err_file =
      (hale::testing::scratch_root() / ("hale_linearize_cli." + std::to_string(getpid()) + ".err"))
          .string();
  FILE* pipe = popen((hale_exe() + " " + args + " 2>" + err_file).c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  while (fgets(buf, sizeof buf, pipe) != nullptr) r.out += buf;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  r.all = r.out + std::string(std::istreambuf_iterator<char>(e), {});
  return r;
}

std::string temp(const std::string& name) {
  const auto p = hale::testing::scratch_root() / ("hale_linearize_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

const std::string kTakeoff = "--scenario data/scenarios/takeoff.yaml";

void expect_bad(const std::string& args, std::initializer_list<const char*> fragments) {
  const CliRun r = run(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.all;
  for (const char* f : fragments)
    EXPECT_NE(r.all.find(f), std::string::npos) << f << " in: " << r.all;
}

TEST(LinearizeCli, BadInputNamesTheOptionAndExits2) {
  const std::string out = temp("bad");
  expect_bad("linearize " + kTakeoff + " --out " + out + " --order -1",
             {"order", "-1", "[0, 1000]"});
  expect_bad("linearize " + kTakeoff + " --out " + out + " --grid-s 0.03",
             {"0.03", "whole number"});
  expect_bad("linearize " + kTakeoff + " --out " + out + " --bound 1.5", {"bound", "0 < b < 1"});
  expect_bad("margins " + kTakeoff + " --at 2", {"--at", "release"});
  expect_bad("margins " + kTakeoff + " --at 40", {"--at", "40"});
  EXPECT_FALSE(std::filesystem::exists(out + "/problem.yaml"));
}

TEST(LinearizeCli, MarginsReportADiskConsistentWithItsBound) {
  const CliRun r = run("margins " + kTakeoff + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["closed_loop_stable"].get<bool>());
  const double b = j["disk"]["b"].get<double>();
  EXPECT_NEAR(j["disk"]["alpha"].get<double>(), 2.0 * b, 1e-12);
  EXPECT_NEAR(b, 1.0 / j["disk"]["s_minus_t_peak"].get<double>(), 1e-12);
  EXPECT_NEAR(j["disk"]["gain_high"].get<double>(), (1.0 + b) / (1.0 - b), 1e-12);
  EXPECT_NEAR(j["disk"]["phase_deg"].get<double>(), 2.0 * std::atan(b) * 180.0 / std::numbers::pi,
              1e-9);
  // The disk lies inside the classical margins (a disk is a subset of the stable gains and phases).
  EXPECT_LE(j["disk"]["gain_high"].get<double>(), j["classical"]["gain_margin_up"].get<double>());
  EXPECT_LE(j["disk"]["phase_deg"].get<double>(),
            std::abs(j["classical"]["phase_margin_deg"].get<double>()));
}

TEST(LinearizeCli, WrittenProblemRunsInTheIqcEngineWithTheGramianNominalGain) {
  const std::string out = temp("problem");
  // The disk alone (the covered problem has its own test below, and costs ten times more).
  const CliRun lin =
      run("linearize " + kTakeoff + " --out " + out + " --order 12 --no-parameter-channels --json");
  ASSERT_EQ(lin.exit_code, 0) << lin.all;
  const auto summary = nlohmann::json::parse(lin.out);
  const double gramian = summary["nominal_gain"]["analysis_model_m_per_unit_d"].get<double>();
  const CliRun iqc = run("iqc --problem " + out + "/problem.yaml --json");
  ASSERT_EQ(iqc.exit_code, 0) << iqc.all;
  const auto j = nlohmann::json::parse(iqc.out);
  ASSERT_FALSE(j["nominal_gamma"].is_null()) << iqc.out;
  const double nominal = j["nominal_gamma"].get<double>();
  EXPECT_TRUE(std::isfinite(nominal));
  EXPECT_NEAR(nominal, gramian, 1e-4 * gramian);
  // With the disk uncertainty the guaranteed gain can only be larger than the nominal one.
  if (j["feasible"].get<bool>()) {
    EXPECT_GE(j["gamma"].get<double>(), nominal * (1.0 - 1e-6));
  }
}

// Grid time k of a written system as a named state-space model.
hale::linearize::StateSpace sample_model(const hale::iqc::LtvSystem& system, std::size_t k) {
  const auto& smp = system.samples()[k];
  hale::linearize::StateSpace ss;
  ss.a = smp.A;
  ss.b = smp.B;
  ss.c = smp.C;
  ss.d = smp.D;
  ss.state_names = system.state_names;
  ss.input_names = system.input_names;
  ss.output_names = system.output_names;
  return ss;
}

// The problem `hale linearize` writes from the shipped campaign covers its derivative factors:
// the covered bound (the disk and a static real block per factor) is at least the disk-only bound
// (a larger set) and at least the exact Gramian gain of the analysis model closed at every corner
// of the factors' box (members of the set, Delta = 0).
TEST(LinearizeCli, CoveredBoundIsAboveTheDiskBoundAndEveryCornerOfTheParameterBox) {
  const std::string covered = temp("covered"), disk = temp("disk");
  ASSERT_EQ(run("linearize " + kTakeoff + " --out " + covered + " --order 12").exit_code, 0);
  ASSERT_EQ(run("linearize " + kTakeoff + " --out " + disk + " --order 12 --no-parameter-channels")
                .exit_code,
            0);
  const auto bound_of = [](const std::string& dir) {
    const CliRun r = run("iqc --problem " + dir + "/problem.yaml --json");
    EXPECT_EQ(r.exit_code, 0) << r.all;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["feasible"].get<bool>()) << r.out;
    return j["feasible"].get<bool>() ? j["bound"].get<double>() : 0.0;
  };
  const double b_covered = bound_of(covered), b_disk = bound_of(disk);
  EXPECT_GE(b_covered, b_disk * (1.0 - 1e-4));

  // The corners, closed on the written system (inputs [w_disk, w_cm_alpha, w_cm_q, d]).
  const auto loaded = hale::iqc::load_problem(covered + "/problem.yaml");
  const hale::iqc::AnalysisProblem& p = loaded.problem;
  ASSERT_EQ(p.nw, 3);
  using hale::linearize::DerivativeFactor;
  const std::vector<hale::linearize::ParameterChannel> channels = {{DerivativeFactor::kCmAlpha},
                                                                   {DerivativeFactor::kCmQ}};
  for (double da : {-1.0, 1.0})
    for (double dq : {-1.0, 1.0}) {
      hale::linearize::LtvModel model;
      model.time_s = p.plant.time_s();
      for (std::size_t k = 0; k < p.plant.samples().size(); ++k)
        model.models.push_back(hale::linearize::close_parameter_channels(sample_model(p.plant, k),
                                                                         channels, {da, dq}));
      const hale::iqc::LtvSystem closed = hale::linearize::to_ltv_system(model);
      const auto gain = hale::linearize::final_time_gain(
          closed, {closed.nu() - 1}, {closed.ny() - 1}, p.horizon.t0_s, p.horizon.tf_s);
      ASSERT_TRUE(gain.ok) << gain.reason;
      EXPECT_LE(gain.gain * p.disturbance_norm, b_covered) << "corner (" << da << ", " << dq << ")";
    }
}

// The same check as ParameterChannels.ClosedLft... through the files a user gets: analysis.mat of
// `hale linearize` (the campaign's channels), closed with C_m_alpha at the bottom of its range,
// equals analysis.mat of `hale linearize --set aircraft.uncertainty.cm_alpha_factor=0.85
// --reference-trajectory --no-parameter-channels` at every grid time.
TEST(LinearizeCli, ClosedChannelsOfTheWrittenSystemEqualTheLinearisationWithTheFactorSet) {
  const std::string lft = temp("lft"), set = temp("set");
  ASSERT_EQ(run("linearize " + kTakeoff + " --grid-s 0.5 --out " + lft).exit_code, 0);
  ASSERT_EQ(run("linearize " + kTakeoff + " --grid-s 0.5 --out " + set +
                " --set aircraft.uncertainty.cm_alpha_factor=0.85 --reference-trajectory "
                "--no-parameter-channels")
                .exit_code,
            0);
  const hale::iqc::LtvSystem a = hale::iqc::read_system_file(lft + "/analysis.mat");
  const hale::iqc::LtvSystem b = hale::iqc::read_system_file(set + "/analysis.mat");
  ASSERT_EQ(a.samples().size(), b.samples().size());
  ASSERT_EQ(a.state_names, b.state_names);
  using hale::linearize::DerivativeFactor;
  const std::vector<hale::linearize::ParameterChannel> channels = {{DerivativeFactor::kCmAlpha},
                                                                   {DerivativeFactor::kCmQ}};
  double worst = 0.0;
  for (std::size_t k = 0; k < a.samples().size(); ++k) {
    const hale::linearize::StateSpace closed =
        hale::linearize::close_parameter_channels(sample_model(a, k), channels, {-1.0, 0.0});
    ASSERT_EQ(closed.input_names, b.input_names);
    ASSERT_EQ(closed.output_names, b.output_names);
    const auto& want = b.samples()[k];
    for (const auto& [got, ref] : {std::pair{&closed.a, &want.A}, std::pair{&closed.b, &want.B},
                                   std::pair{&closed.c, &want.C}, std::pair{&closed.d, &want.D}})
      worst = std::max(worst, (*got - *ref).cwiseAbs().maxCoeff() /
                                  std::max(ref->cwiseAbs().maxCoeff(), 1e-300));
  }
  EXPECT_LE(worst, 1e-6);
}

}  // namespace
