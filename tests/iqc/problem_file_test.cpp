// Problem and system files: MATLAB v5 round trip with channel names, and bad input rejected with
// messages that name the file, the key and the expectation (library and `hale iqc` exit code 2).
#include "iqc/problem_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "common/error.hpp"
#include "common/mat_io.hpp"

namespace hale::iqc {
namespace {

// One folder per test: ctest runs the tests of this file concurrently, and several write the
// same file names.
std::string temp_dir() {
  const std::string d = std::string(HALE_BINARY_DIR) + "/iqc_test_files/" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(d);
  return d + "/";
}

LtvSystem small_system() {
  std::vector<double> t = {0.0, 1.0, 2.0};
  std::vector<StateSpaceSample> s;
  for (double tk : t)
    s.push_back({(Eigen::MatrixXd(2, 2) << 0, 1, -4 - tk, -0.5).finished(),
                 (Eigen::MatrixXd(2, 2) << 0, 0, 1, 1).finished(),
                 (Eigen::MatrixXd(2, 2) << 0, 1, 1, 0).finished(), Eigen::MatrixXd::Zero(2, 2)});
  LtvSystem sys(t, s);
  sys.input_names = {"w_elevator", "d_wind_mps"};
  sys.output_names = {"v_elevator", "e_altitude_m"};
  return sys;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string good_yaml() {
  return "system: small.mat\nchannels: {nw: 1, nv: 1}\nhorizon_s: [0.0, 2.0]\n"
         "uncertainty:\n  - {class: dynamic_lti, bound: 0.3, nu: 1, rho: -1.0}\n";
}

std::string error_of(const std::string& yaml) {
  const std::string dir = temp_dir();
  write(dir + "p.yaml", yaml);
  try {
    load_problem(dir + "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProblemFile, MatRoundTripKeepsValuesAndNames) {
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  const LtvSystem r = read_system_file(dir + "small.mat");
  ASSERT_EQ(r.time_s().size(), 3u);
  EXPECT_EQ(r.samples()[2].A, small_system().samples()[2].A);
  EXPECT_EQ(r.input_names, small_system().input_names);
  EXPECT_EQ(r.output_names, small_system().output_names);
  write(dir + "p_ok.yaml", good_yaml());
  const LoadedProblem p = load_problem(dir + "p_ok.yaml");
  EXPECT_EQ(p.problem.nw, 1);
  EXPECT_EQ(p.problem.uncertainty.num_parameters(), 3);
}

TEST(ProblemFile, BadInputsNameKeyAndExpectation) {
  write_system_file(temp_dir() + "small.mat", small_system());
  EXPECT_NE(error_of(good_yaml() + "typo_key: 1\n").find("typo_key"), std::string::npos);
  EXPECT_NE(error_of("system: small.mat\nchannels: {nw: 2, nv: 1}\nhorizon_s: [0, 2]\n")
                .find("channels.nw"),
            std::string::npos);
  EXPECT_NE(error_of("system: small.mat\nchannels: {nw: 1, nv: 1}\nhorizon_s: [0, 3]\n"
                     "uncertainty:\n  - {class: dynamic_lti, bound: 0.3}\n")
                .find("inside the system grid"),
            std::string::npos);
  EXPECT_NE(error_of("system: missing.mat\nchannels: {nw: 1, nv: 1}\nhorizon_s: [0, 2]\n")
                .find("cannot open"),
            std::string::npos);
  EXPECT_NE(error_of("system: small.mat\nchannels: {nw: 1, nv: 1}\nhorizon_s: [0, 2]\n"
                     "uncertainty:\n  - {class: dynamic_lti, bound: 0.3, rho: 1.0}\n")
                .find("rho"),
            std::string::npos);
  EXPECT_NE(error_of(good_yaml() + "optimizer: {threads: -1}\n").find("optimizer.threads"),
            std::string::npos);
  EXPECT_NE(error_of(good_yaml() + "optimizer: {restarts: 11}\n").find("optimizer.restarts"),
            std::string::npos);
  EXPECT_NE(error_of("system: small.mat\nchannels: {nw: 1, nv: 1}\nhorizon_s: [0, 2]\n"
                     "uncertainty:\n  - {class: wobbly, bound: 0.3}\n")
                .find("one of: dynamic_lti"),
            std::string::npos);
}

TEST(ProblemFile, BadSystemFiles) {
  const std::string dir = temp_dir();
  MatContents m;
  m.arrays["t"] = MatArray::from_matrix(Eigen::RowVector2d(0.0, 1.0));
  m.arrays["A"] = MatArray::from_matrix(Eigen::MatrixXd::Identity(2, 2));
  m.arrays["B"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(3, 1));  // wrong rows
  m.arrays["C"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(1, 2));
  m.arrays["D"] = MatArray::from_matrix(Eigen::MatrixXd::Zero(1, 1));
  write_mat_file(dir + "bad_dims.mat", m);
  try {
    read_system_file(dir + "bad_dims.mat");
    FAIL() << "dimension mismatch accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("variable 'B'"), std::string::npos) << e.what();
  }
  m.arrays["B"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(2, 1));
  m.arrays["A"].values[3] = std::nan("");
  write_mat_file(dir + "nan.mat", m);
  try {
    read_system_file(dir + "nan.mat");
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("A entry 4"), std::string::npos) << e.what();
  }
}

TEST(ProblemFile, CliExitCodes) {
  const char* exe = std::getenv("HALE_EXE");
  if (exe == nullptr) GTEST_SKIP() << "HALE_EXE not set (run through ctest)";
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  write(dir + "cli_bad.yaml", good_yaml() + "metric: l2_to_nowhere\n");
  write(dir + "cli_ok.yaml", good_yaml() + "optimizer: {max_evaluations: 60}\n");
  const std::string quiet = " > " + dir + "out.json 2> " + dir + "err.txt";
  EXPECT_EQ(WEXITSTATUS(std::system(
                (std::string(exe) + " iqc --problem " + dir + "cli_bad.yaml" + quiet).c_str())),
            2);
  EXPECT_EQ(
      WEXITSTATUS(std::system((std::string(exe) + " iqc --problem " + dir +
                               "cli_ok.yaml --json --worst-case-out " + dir + "wc.csv" + quiet)
                                  .c_str())),
      0);
  std::ifstream in(dir + "out.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"gamma\"", "\"bound\"", "\"feasible\"", "\"multiplier\"",
                          "\"riccati_solves\"", "\"seconds\"", "\"bisection_iterations\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  std::ifstream wc(dir + "wc.csv");
  std::string header;
  std::getline(wc, header);
  EXPECT_EQ(header, "time_s,d_wind_mps");
}

// --sweep-horizon gives horizon lengths T - t0: from t0 = 0.5 s, lengths 0.5 and 1.5 s end at
// 1.0 and 2.0 s; a length of 2.5 s ends past the grid (2.0 s): bad input.
TEST(ProblemFile, CliHorizonSweepIsMeasuredFromT0) {
  const char* exe = std::getenv("HALE_EXE");
  if (exe == nullptr) GTEST_SKIP() << "HALE_EXE not set (run through ctest)";
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  std::string yaml = good_yaml();
  yaml.replace(yaml.find("[0.0, 2.0]"), 10, "[0.5, 2.0]");
  write(dir + "cli_h.yaml", yaml + "optimizer: {max_evaluations: 40}\n");
  const std::string quiet = " > " + dir + "sweep.json 2> " + dir + "err.txt";
  const std::string cmd = std::string(exe) + " iqc --problem " + dir + "cli_h.yaml --json";
  EXPECT_EQ(WEXITSTATUS(std::system((cmd + " --sweep-horizon 0.5:1.0:1.5" + quiet).c_str())), 0);
  std::ifstream in(dir + "sweep.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"final_time_s\": 1.0", "\"final_time_s\": 2.0",
                          "\"horizon_length_s\": 0.5", "\"horizon_length_s\": 1.5"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " in " << text.substr(0, 300);
  EXPECT_EQ(WEXITSTATUS(std::system((cmd + " --sweep-horizon 0.5:1.0:2.5" + quiet).c_str())), 2);
}

}  // namespace
}  // namespace hale::iqc
