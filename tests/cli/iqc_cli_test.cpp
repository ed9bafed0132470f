// hale iqc as a user meets it, on a system whose nominal gain is known in closed form:
// x' = -x + w + d, v = e = x on [0, T]. From x(0) = 0 the L2-to-Euclidean gain d -> e(T) is
// sqrt(integral_0^T e^{-2 s} ds) = sqrt((1 - e^{-2T}) / 2), the norm of the kernel e^{-(T - s)}.
// - --nominal analyses Delta = 0 exactly (the d -> e part; no fake uncertainty needed), and the
//   robust bound of the same file is above it;
// - --nominal with a bound is refused;
// - keys with documented defaults can be --set although the file leaves out their section;
// - a .mat file with extra variables of other classes (SciPy's struct for a dict) is read.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "common/mat_io.hpp"

namespace hale::testing {
namespace {

constexpr double kHorizonS = 2.0;

std::string write_problem(const std::string& name) {
  const std::string dir = temp_dir(name);
  std::filesystem::create_directories(dir);
  MatContents m;
  m.arrays["t"] = MatArray::from_matrix(Eigen::MatrixXd::Zero(1, 1));
  m.arrays["A"] = MatArray::from_matrix(-Eigen::MatrixXd::Ones(1, 1));
  m.arrays["B"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(1, 2));  // [w d]
  m.arrays["C"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(2, 1));  // [v; e]
  m.arrays["D"] = MatArray::from_matrix(Eigen::MatrixXd::Zero(2, 2));
  m.strings["input_names"] = {"w", "d"};
  m.strings["output_names"] = {"v", "e"};
  write_mat_file(dir + "/system.mat", m);
  std::ofstream(dir + "/problem.yaml")
      << "system: system.mat\nchannels: {nw: 1, nv: 1}\nhorizon_s: [0.0, " << kHorizonS
      << "]\nuncertainty:\n  - {class: dynamic_lti, bound: 0.5}\n";
  return dir;
}

double analytic_gain() { return std::sqrt((1.0 - std::exp(-2.0 * kHorizonS)) / 2.0); }

nlohmann::json run_json(const std::string& args) {
  const CliResult r = run_hale("iqc " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto brace = r.output.find('{');
  return brace == std::string::npos ? nlohmann::json()
                                    : nlohmann::json::parse(r.output.substr(brace));
}

TEST(IqcCli, NominalAnalysesTheDisturbancePartExactly) {
  const std::string dir = write_problem("iqc_nominal");
  const nlohmann::json nominal = run_json("--problem " + dir + "/problem.yaml --nominal");
  ASSERT_TRUE(nominal.value("feasible", false)) << nominal.dump();
  EXPECT_NEAR(nominal["gamma"].get<double>(), analytic_gain(), 1e-4 * analytic_gain());
  const nlohmann::json robust = run_json("--problem " + dir + "/problem.yaml");
  ASSERT_TRUE(robust.value("feasible", false)) << robust.dump();
  EXPECT_GT(robust["gamma"].get<double>(), nominal["gamma"].get<double>() * 1.01);

  const CliResult both = run_hale("iqc --problem " + dir + "/problem.yaml --nominal --bound 0.2");
  EXPECT_EQ(both.exit_code, 2) << both.output;
  EXPECT_NE(both.output.find("--nominal"), std::string::npos) << both.output;
}

TEST(IqcCli, DocumentedKeysCanBeSetWithoutTheirSection) {
  const std::string dir = write_problem("iqc_set");
  const nlohmann::json seeded =
      run_json("--problem " + dir +
               "/problem.yaml --nominal --set optimizer.seed=2 --set riccati.max_steps=50000");
  EXPECT_TRUE(seeded.value("feasible", false)) << seeded.dump();
  const CliResult typo = run_hale("iqc --problem " + dir + "/problem.yaml --set optimizer.sed=2");
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_NE(typo.output.find("key 'optimizer.sed'"), std::string::npos) << typo.output;
}

// SciPy's savemat of a dict with extra entries: a struct (a dict), an int32 array and a string
// beside the system. Refused as a whole before; the engine reads what it needs.
TEST(IqcCli, SystemFileWithExtraVariablesOfOtherClassesIsRead) {
  const std::string dir = temp_dir("iqc_extra");
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(
      std::string(HALE_SOURCE_DIR) + "/tests/common/data/scipy_extra_variables.mat",
      dir + "/scipy.mat");
  std::ofstream(dir + "/scipy.yaml")
      << "system: scipy.mat\nchannels: {nw: 0, nv: 0}\nhorizon_s: [0.0, 1.0]\n";
  // Read and analysed: the fixture's matrices are test data, not a model (its Riccati search ends
  // in an escape), and the exact nominal gain of its Gramian shows that the system was read.
  const nlohmann::json r = run_json("--problem " + dir + "/scipy.yaml");
  EXPECT_GT(r.value("nominal_gamma", 0.0), 0.0) << r.dump();
}

}  // namespace
}  // namespace hale::testing
