// Bad input to `hale iqc` is rejected, never crashed on, run on for hours or silently accepted:
// every key of the problem file outside its documented range (docs/iqc-problem-format.md), a .mat
// system file that is truncated, corrupt, inflated or holds entries no model has, and command-line
// values outside their ranges. Each error is an InputError naming the file, the key and the
// expected range (the CLI's exit code 2). A Riccati solve that exceeds its step limit is a
// reported result with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>
#include <zlib.h>

#include "common/error.hpp"
#include "common/input_file.hpp"
#include "common/mat_io.hpp"
#include "iqc/bisection.hpp"
#include "iqc/gramian.hpp"
#include "iqc/lshade.hpp"
#include "iqc/problem_file.hpp"
#include "iqc/riccati.hpp"

namespace hale::iqc {
namespace {

namespace fs = std::filesystem;

// One folder per test (ctest runs the tests of this file concurrently).
std::string temp_dir() {
  const std::string d = std::string(HALE_BINARY_DIR) + "/iqc_input_test_files/" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d + "/";
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// x'' + 0.5 x' + (4 + t) x = w + d on the grid {0, 1, 2} s; outputs v = x', e = x.
LtvSystem small_system() {
  std::vector<double> t = {0.0, 1.0, 2.0};
  std::vector<StateSpaceSample> s;
  for (double tk : t)
    s.push_back({(Eigen::MatrixXd(2, 2) << 0, 1, -4 - tk, -0.5).finished(),
                 (Eigen::MatrixXd(2, 2) << 0, 0, 1, 1).finished(),
                 (Eigen::MatrixXd(2, 2) << 0, 1, 1, 0).finished(), Eigen::MatrixXd::Zero(2, 2)});
  return {t, s};
}

// The same with the matrices of t = 0, time-invariant.
LtvSystem small_lti_system() { return LtvSystem::lti(small_system().samples().front()); }

// A problem file on small.mat, built from parts (a YAML map cannot repeat a key).
struct ProblemText {
  std::string channels = "{nw: 1, nv: 1}";
  std::string horizon = "[0.0, 2.0]";
  std::string blocks = "  - {class: dynamic_lti, bound: 0.3, nu: 1, rho: -1.0}\n";
  std::string extra;  // more top-level lines
  [[nodiscard]] std::string text() const {
    return "system: small.mat\nchannels: " + channels + "\nhorizon_s: " + horizon +
           "\nuncertainty:\n" + blocks + extra;
  }
};

// The message of the InputError of loading `yaml` as dir/p.yaml, or "" if it loads.
std::string load_error(const std::string& dir, const std::string& yaml,
                       const Overrides& overrides = {}) {
  write_text(dir + "p.yaml", yaml);
  try {
    (void)load_problem(dir + "p.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The message of the InputError of reading a system file, or "" if it reads.
std::string read_error(const std::string& path) {
  try {
    (void)read_system_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- Every key of the problem file has a range ----------------------------------------------

struct RangeCase {
  std::string key;   // the key path the message must name
  ProblemText bad;   // a value outside the range
  ProblemText edge;  // the nearest value inside it, which must load
};

ProblemText with_extra(const std::string& extra) {
  ProblemText p;
  p.extra = extra;
  return p;
}

ProblemText with_block(const std::string& block) {
  ProblemText p;
  p.blocks = "  - " + block + "\n";
  return p;
}

TEST(ProblemInput, EveryKeyOutsideItsRangeIsRejectedNamingFileKeyAndRange) {
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  const std::string b = "{class: dynamic_lti, bound: 0.3, nu: 1, ";
  const std::vector<RangeCase> cases = {
      {"riccati.max_steps", with_extra("riccati: {max_steps: 0}\n"),
       with_extra("riccati: {max_steps: 1}\n")},
      {"riccati.max_steps", with_extra("riccati: {max_steps: 20000000}\n"),
       with_extra("riccati: {max_steps: 10000000}\n")},
      {"optimizer.seed", with_extra("optimizer: {seed: -1}\n"),
       with_extra("optimizer: {seed: 0}\n")},
      {"optimizer.max_evaluations", with_extra("optimizer: {max_evaluations: 0}\n"),
       with_extra("optimizer: {max_evaluations: 1}\n")},
      {"optimizer.max_evaluations", with_extra("optimizer: {max_evaluations: 2000000}\n"),
       with_extra("optimizer: {max_evaluations: 1000000}\n")},
      {"optimizer.threads", with_extra("optimizer: {threads: -1}\n"),
       with_extra("optimizer: {threads: 0}\n")},
      {"optimizer.threads", with_extra("optimizer: {threads: 100000}\n"),
       with_extra("optimizer: {threads: 1024}\n")},
      {"optimizer.p_best", with_extra("optimizer: {p_best: 0}\n"),
       with_extra("optimizer: {p_best: 1.0}\n")},
      {"optimizer.memory_size", with_extra("optimizer: {memory_size: 0}\n"),
       with_extra("optimizer: {memory_size: 1}\n")},
      {"optimizer.np_init_per_dim", with_extra("optimizer: {np_init_per_dim: 0}\n"),
       with_extra("optimizer: {np_init_per_dim: 1}\n")},
      {"optimizer.np_init_per_dim", with_extra("optimizer: {np_init_per_dim: 1001}\n"),
       with_extra("optimizer: {np_init_per_dim: 1000}\n")},
      {"optimizer.np_min", with_extra("optimizer: {np_min: 3}\n"),
       with_extra("optimizer: {np_min: 4}\n")},
      {"optimizer.init_batch", with_extra("optimizer: {init_batch: 0}\n"),
       with_extra("optimizer: {init_batch: 1}\n")},
      {"optimizer.stall_generations", with_extra("optimizer: {stall_generations: 100001}\n"),
       with_extra("optimizer: {stall_generations: 100000}\n")},
      {"optimizer.seeded_stall_generations",
       with_extra("optimizer: {seeded_stall_generations: -1}\n"),
       with_extra("optimizer: {seeded_stall_generations: 0}\n")},
      {"optimizer.log10_range", with_extra("optimizer: {log10_range: [-400, 400]}\n"),
       with_extra("optimizer: {log10_range: [-12, 12]}\n")},
      {"optimizer.restarts", with_extra("optimizer: {restarts: 11}\n"),
       with_extra("optimizer: {restarts: 10}\n")},
      {"worst_case.samples", with_extra("worst_case: {samples: 1000000000}\n"),
       with_extra("worst_case: {samples: 100000}\n")},
      {"worst_case.samples", with_extra("worst_case: {samples: 1}\n"),
       with_extra("worst_case: {samples: 2}\n")},
      {"disturbance_norm", with_extra("disturbance_norm: 1.0e300\n"),
       with_extra("disturbance_norm: 1.0e12\n")},
      {"disturbance_norm", with_extra("disturbance_norm: 0\n"),
       with_extra("disturbance_norm: 1.0e-300\n")},
      {"uncertainty.0.rho", with_block(b + "rho: -1.0e308}"), with_block(b + "rho: -1.0e4}")},
      {"uncertainty.0.rho", with_block(b + "rho: -1.0e-9}"), with_block(b + "rho: -1.0e-4}")},
      {"uncertainty.0.bound", with_block("{class: dynamic_lti, bound: 1.0e7}"),
       with_block("{class: dynamic_lti, bound: 1.0e6}")},
      {"uncertainty.0.nu", with_block("{class: dynamic_lti, bound: 0.3, nu: 7}"),
       with_block("{class: dynamic_lti, bound: 0.3, nu: 6}")},
      {"uncertainty.0.g_max", with_block("{class: static_real, bound: 0.3, g_max: 1.0e9}"),
       with_block("{class: static_real, bound: 0.3, g_max: 100}")},
      // g_max means nothing for a dynamic block: it is not silently ignored.
      {"uncertainty.0.g_max", with_block("{class: dynamic_lti, bound: 0.3, g_max: 3}"),
       with_block("{class: dynamic_lti, bound: 0.3}")},
      {"uncertainty.0.sector", with_block("{class: sector, sector: [-1.0e7, 1.0e7]}"),
       with_block("{class: sector, sector: [-1.0e6, 1.0e6]}")},
      {"uncertainty.0.size", with_block("{class: dynamic_lti, bound: 0.3, size: [1.5, 1]}"),
       with_block("{class: dynamic_lti, bound: 0.3, size: [1, 1]}")},
  };
  for (const RangeCase& c : cases) {
    const std::string msg = load_error(dir, c.bad.text());
    EXPECT_NE(msg.find(dir + "p.yaml"), std::string::npos) << c.key << ": " << msg;
    EXPECT_NE(msg.find("key '" + c.key + "'"), std::string::npos) << c.key << ": " << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << c.key << ": " << msg;
    EXPECT_EQ(load_error(dir, c.edge.text()), "") << c.key << " at the edge of its range";
  }
}

// A block must have at least one input and one output of Delta: with channels.nv = 0 a dynamic
// block passed as a block on no channels, and a second block after one that took every channel
// as well.
TEST(ProblemInput, EveryBlockNeedsChannelsOfItsOwn) {
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  ProblemText no_v;
  no_v.channels = "{nw: 1, nv: 0}";
  std::string msg = load_error(dir, no_v.text());
  EXPECT_NE(msg.find("key 'uncertainty.0'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("channels.nv = 0"), std::string::npos) << msg;
  ProblemText two;
  two.blocks += "  - {class: dynamic_lti, bound: 0.1}\n";
  msg = load_error(dir, two.text());
  EXPECT_NE(msg.find("key 'uncertainty.1'"), std::string::npos) << msg;
  ProblemText sized;
  sized.blocks = "  - {class: dynamic_lti, bound: 0.3, size: [2, 1]}\n";
  msg = load_error(dir, sized.text());
  EXPECT_NE(msg.find("key 'uncertainty.0.size'"), std::string::npos) << msg;
}

// --set values go through the same checks as the file's.
TEST(ProblemInput, OverridesAreCheckedLikeTheFile) {
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  const ProblemText p = with_extra("optimizer: {seed: 1}\nriccati: {max_steps: 100}\n");
  EXPECT_NE(load_error(dir, p.text(), {{"optimizer.seed", "-1"}}).find("key 'optimizer.seed'"),
            std::string::npos);
  EXPECT_NE(load_error(dir, p.text(), {{"riccati.max_steps", "0"}}).find("riccati.max_steps"),
            std::string::npos);
  EXPECT_NE(load_error(dir, p.text(), {{"uncertainty.0.rho", "-1e308"}}).find("uncertainty.0.rho"),
            std::string::npos);
}

// Keys with documented defaults can be set although the file leaves out their section (the docs'
// own `--set optimizer.seed=2`); a key no section has is still refused naming it, and keys
// outside those sections are never created.
TEST(ProblemInput, OverridesSetDocumentedKeysTheFileLeavesOut) {
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  write_text(dir + "p.yaml", ProblemText().text());
  const AnalysisProblem p = load_problem(dir + "p.yaml", {{"optimizer.seed", "2"},
                                                          {"riccati.max_steps", "1234"},
                                                          {"metric", "l2_to_l2"},
                                                          {"worst_case.samples", "11"}})
                                .problem;
  EXPECT_EQ(p.settings.optimizer.seed, 2u);
  EXPECT_EQ(p.settings.rde.ode.max_steps, 1234);
  EXPECT_EQ(p.metric, Metric::kL2ToL2);
  EXPECT_EQ(p.settings.worst_case_samples, 11);
  const ProblemText plain;
  std::string msg = load_error(dir, plain.text(), {{"optimizer.sed", "2"}});
  EXPECT_NE(msg.find("key 'optimizer.sed'"), std::string::npos) << msg;
  msg = load_error(dir, plain.text(), {{"channels.nx", "2"}});
  EXPECT_NE(msg.find("key 'channels.nx'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("an existing key"), std::string::npos) << msg;
  msg = load_error(dir, plain.text(), {{"optimizer.seed", "-1"}});
  EXPECT_NE(msg.find("key 'optimizer.seed'"), std::string::npos) << msg;
}

// The horizon of an LTI system is not bounded by a grid: its times and length are.
TEST(ProblemInput, HorizonTimesAndLengthAreBounded) {
  const std::string dir = temp_dir();
  // x' = -x + w + d, v = e = x: its Gramian settles within seconds of a long horizon.
  write_system_file(dir + "small.mat",
                    LtvSystem::lti({-Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 2),
                                    Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Zero(2, 2)}));
  for (const char* bad : {"[0.0, 2.0e6]", "[-2.0e9, 0.0]", "[1.0, 1.0]"}) {
    ProblemText p;
    p.horizon = bad;
    const std::string msg = load_error(dir, p.text());
    EXPECT_NE(msg.find("key 'horizon_s'"), std::string::npos) << bad << ": " << msg;
  }
  ProblemText ok;
  ok.horizon = "[0.0, 1.0e6]";
  EXPECT_EQ(load_error(dir, ok.text()), "");
}

// The defaults of keys the file leaves out are the documented ones, whether or not their section
// is present: `bisection: {final_rel_tol: ...}` left the members' tolerance at 1e-4, not 1e-3.
TEST(ProblemInput, DefaultsAreTheDocumentedOnes) {
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  write_text(dir + "p.yaml",
             with_extra("bisection: {final_rel_tol: 1.0e-5}\noptimizer: {seed: 7}\n").text());
  const AnalysisSettings s = load_problem(dir + "p.yaml").problem.settings;
  EXPECT_EQ(s.bisection.rel_tol, 1e-3);
  EXPECT_EQ(s.final_rel_tol, 1e-5);
  EXPECT_EQ(s.optimizer.seed, 7u);
  EXPECT_EQ(s.optimizer.np_init_per_dim, 18);
  EXPECT_EQ(s.optimizer.np_min, 4);
  EXPECT_EQ(s.optimizer.p_best, 0.11);
  EXPECT_EQ(s.optimizer.memory_size, 5);
  EXPECT_EQ(s.optimizer.archive_rate, 1.4);
  EXPECT_EQ(s.optimizer.max_evaluations, 0);  // 5 NP_init
  EXPECT_EQ(s.rde.ode.max_steps, 100000);
  EXPECT_EQ(s.worst_case_samples, 1001);
  write_text(dir + "q.yaml", ProblemText().text());
  EXPECT_EQ(load_problem(dir + "q.yaml").problem.settings.bisection.rel_tol, 1e-3);
}

// The dense solver's Newton matrix has n^4 entries: 60 states would be 100 MB per solve.
TEST(ProblemInput, DenseSolverIsLimitedToSmallSystems) {
  const std::string dir = temp_dir();
  const int n = 60;
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(n, n);
  LtvSystem sys = LtvSystem::lti(
      {A, Eigen::MatrixXd::Ones(n, 2), Eigen::MatrixXd::Ones(2, n), Eigen::MatrixXd::Zero(2, 2)});
  write_system_file(dir + "small.mat", sys);
  ProblemText p;
  p.extra = "riccati: {linear_solver: dense}\n";
  const std::string msg = load_error(dir, p.text());
  EXPECT_NE(msg.find("key 'riccati.linear_solver'"), std::string::npos) << msg;
  p.extra = "riccati: {linear_solver: newton_lyapunov}\n";
  EXPECT_EQ(load_error(dir, p.text()), "");
}

// ---- The .mat system file ---------------------------------------------------------------------

// The first variable's element: offset of its tag in the file, and the file's bytes.
struct MatElement {
  std::size_t at = 0;
  std::uint32_t type = 0;
  std::uint32_t size = 0;
};

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // files written here are little-endian, as is the host
  return v;
}

void put_u32(std::string& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

std::vector<MatElement> elements(const std::string& b) {
  std::vector<MatElement> out;
  for (std::size_t at = 128; at + 8 <= b.size();) {
    const MatElement e{at, u32(b, at), u32(b, at + 4)};
    out.push_back(e);
    at += 8 + e.size;
  }
  return out;
}

// The name of an uncompressed variable (flags at +8, dims at +24, name after them).
std::string element_name(const std::string& b, const MatElement& e) {
  const std::size_t dims = e.at + 24;
  const std::size_t name = dims + 8 + (u32(b, dims + 4) + 7) / 8 * 8;
  const std::uint32_t tag = u32(b, name);
  if ((tag >> 16) != 0) return b.substr(name + 4, tag >> 16);
  return b.substr(name + 8, u32(b, name + 4));
}

MatElement element_named(const std::string& b, const std::string& name) {
  for (const MatElement& e : elements(b))
    if (element_name(b, e) == name) return e;
  ADD_FAILURE() << "no variable " << name;
  return {};
}

// The file with every variable stored compressed (miCOMPRESSED), as MATLAB's -v7 writes it.
std::string compressed(const std::string& b) {
  std::string out = b.substr(0, 128);
  for (const MatElement& e : elements(b)) {
    const std::string raw = b.substr(e.at, 8 + e.size);
    uLongf n = compressBound(raw.size());
    std::string z(n, '\0');
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(z.data()), &n,
                        reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6),
              Z_OK);
    z.resize(n);
    std::string tag(8, '\0');
    put_u32(tag, 0, 15);
    put_u32(tag, 4, static_cast<std::uint32_t>(n));
    out += tag + z;
  }
  return out;
}

TEST(SystemFile, TruncatedFilesAreRejected) {
  const std::string dir = temp_dir();
  const std::string bytes =
      read_bytes(std::string(HALE_SOURCE_DIR) + "/data/iqc/example_ltv20.mat");
  ASSERT_GT(bytes.size(), 1000u);
  write_text(dir + "whole.mat", bytes);
  EXPECT_EQ(read_error(dir + "whole.mat"), "");
  for (std::size_t keep : {bytes.size() - 1, bytes.size() - 8, bytes.size() / 2, std::size_t{136},
                           std::size_t{128}, std::size_t{100}, std::size_t{0}}) {
    const std::string path = dir + "cut_" + std::to_string(keep) + ".mat";
    write_text(path, bytes.substr(0, keep));
    const std::string msg = read_error(path);
    EXPECT_NE(msg.find(path), std::string::npos) << keep << " bytes: " << msg;
  }
  write_text(dir + "cut_last.mat", bytes.substr(0, bytes.size() - 1));
  EXPECT_NE(read_error(dir + "cut_last.mat").find("truncated"), std::string::npos);
  // Bytes after the last variable are not a variable either.
  write_text(dir + "tail.mat", bytes + std::string(5, '\0'));
  EXPECT_NE(read_error(dir + "tail.mat").find("truncated"), std::string::npos);
}

// A header's dimensions must agree with its data: A of 2x2x3 claiming 2x2x100000000 pages (3.2 GB
// of doubles) is a corrupt file, caught before anything is allocated for it.
TEST(SystemFile, InflatedDimensionsAreRejectedBeforeAllocating) {
  const std::string dir = temp_dir();
  write_system_file(dir + "ok.mat", small_system());
  const std::string bytes = read_bytes(dir + "ok.mat");
  const MatElement a = element_named(bytes, "A");
  ASSERT_EQ(u32(bytes, a.at + 28), 12u);  // rank 3: dims 2, 2, 3
  std::string inflated = bytes;
  put_u32(inflated, a.at + 40, 100000000);
  write_text(dir + "inflated.mat", inflated);
  std::string msg = read_error(dir + "inflated.mat");
  EXPECT_NE(msg.find("variable 'A'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2x2x100000000"), std::string::npos) << msg;
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;

  // The same compressed (MATLAB's -v7): the header is checked against the inflated data.
  const std::string z_bytes = compressed(bytes);
  write_text(dir + "ok_z.mat", z_bytes);
  const LtvSystem z = read_system_file(dir + "ok_z.mat");
  EXPECT_EQ(z.samples()[2].A, small_system().samples()[2].A);
  write_text(dir + "inflated_z.mat", compressed(inflated));
  msg = read_error(dir + "inflated_z.mat");
  EXPECT_NE(msg.find("variable 'A'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;
  write_text(dir + "cut_z.mat", z_bytes.substr(0, z_bytes.size() - 3));
  EXPECT_NE(read_error(dir + "cut_z.mat").find("truncated"), std::string::npos);
}

// A variable "A" of class double, 1 x n, whose data is stored as n bytes (MATLAB stores
// integer-valued doubles so): its element with the tag.
std::string byte_stored_doubles(std::uint32_t n) {
  std::string e;
  auto word = [&](std::uint32_t v) {
    std::string w(4, '\0');
    put_u32(w, 0, v);
    e += w;
  };
  auto pad = [&] { e.resize((e.size() + 7) / 8 * 8, '\0'); };
  for (std::uint32_t w : {6u, 8u, 6u, 0u}) word(w);  // array flags: class double
  for (std::uint32_t w : {5u, 8u, 1u, n}) word(w);   // dimensions 1 x n
  word(1);                                           // name "A"
  word(1);
  e += "A";
  pad();
  word(2);  // data: n bytes (miUINT8)
  word(n);
  e.append(n, '\0');
  pad();
  std::string tag(8, '\0');
  put_u32(tag, 0, 14);
  put_u32(tag, 4, static_cast<std::uint32_t>(e.size()));
  return tag + e;
}

// Consistent but beyond kMaxMatEntries: 2^25 + 1 doubles stored as bytes and compressed are a
// 33 kB file that would be 256 MB once read.
TEST(SystemFile, EntriesBeyondTheLimitAreRejected) {
  const std::string dir = temp_dir();
  write_system_file(dir + "ok.mat", small_system());
  const std::string header = read_bytes(dir + "ok.mat").substr(0, 128);
  write_text(dir + "bytes.mat", header + byte_stored_doubles(1000));
  const MatContents small = read_mat_file(dir + "bytes.mat");
  EXPECT_EQ(small.array("A", "").values, std::vector<double>(1000, 0.0));
  const std::string big = compressed(header + byte_stored_doubles(kMaxMatEntries + 1));
  ASSERT_LT(big.size(), 100000u);
  write_text(dir + "big.mat", big);
  try {
    (void)read_mat_file(dir + "big.mat");
    FAIL() << "2^25 + 1 entries accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("variable 'A'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at most " + std::to_string(kMaxMatEntries)), std::string::npos) << msg;
  }
}

// A second variable of the same name is not silently dropped or preferred.
TEST(SystemFile, RepeatedVariablesAreRejected) {
  const std::string dir = temp_dir();
  write_system_file(dir + "ok.mat", small_system());
  const std::string bytes = read_bytes(dir + "ok.mat");
  const MatElement a = element_named(bytes, "A");
  write_text(dir + "twice.mat", bytes + bytes.substr(a.at, 8 + a.size));
  const std::string msg = read_error(dir + "twice.mat");
  EXPECT_NE(msg.find("variable 'A'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a second variable"), std::string::npos) << msg;
}

// Entries beyond kMaxSystemEntry overflow the Riccati setup (A scaled by 1e300 crashed it, one
// flipped exponent byte leaving 1e200 hung it): the message names the variable, the entry and
// its value.
TEST(SystemFile, HugeFiniteEntriesAreRejected) {
  const std::string dir = temp_dir();
  LtvSystem scaled = small_system();
  std::vector<StateSpaceSample> s = scaled.samples();
  for (auto& k : s) k.A *= 1e300;
  write_system_file(dir + "scaled.mat", LtvSystem(scaled.time_s(), s));
  std::string msg = read_error(dir + "scaled.mat");
  EXPECT_NE(msg.find("variable 'A entry 2 = A(2,1,1)'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-4e+300"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at most 1e+12"), std::string::npos) << msg;

  // One entry of B patched to 1e200 in the file's bytes.
  write_system_file(dir + "ok.mat", small_system());
  std::string bytes = read_bytes(dir + "ok.mat");
  const std::size_t one =
      bytes.find(std::string("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8), element_named(bytes, "B").at);
  ASSERT_NE(one, std::string::npos);
  const double huge = 1e200;
  std::memcpy(bytes.data() + one, &huge, 8);
  write_text(dir + "flipped.mat", bytes);
  msg = read_error(dir + "flipped.mat");
  EXPECT_NE(msg.find("variable 'B entry"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1e+200"), std::string::npos) << msg;

  // The limit itself is a valid entry; the grid times have a limit of their own.
  std::vector<StateSpaceSample> edge = small_system().samples();
  edge[0].B(1, 1) = kMaxSystemEntry;
  write_system_file(dir + "edge.mat", LtvSystem(small_system().time_s(), edge));
  EXPECT_EQ(read_error(dir + "edge.mat"), "");
  edge[0].B(1, 1) = 1.0000001 * kMaxSystemEntry;
  write_system_file(dir + "over.mat", LtvSystem(small_system().time_s(), edge));
  EXPECT_NE(read_error(dir + "over.mat").find("B entry 4 = B(2,2,1)"), std::string::npos);
  write_system_file(dir + "late.mat", LtvSystem({0.0, 1.0, 1e300}, small_system().samples()));
  EXPECT_NE(read_error(dir + "late.mat").find("variable 't(3)'"), std::string::npos);
}

// 2-D matrices are repeated at every grid time: a long grid with one 3-D matrix could ask for far
// more memory than the file holds (here 100000 samples of a 20x20 D, 320 MB).
TEST(SystemFile, SampleMemoryIsBounded) {
  const std::string dir = temp_dir();
  const std::size_t nt = 100000;
  MatContents m;
  Eigen::RowVectorXd t(static_cast<Eigen::Index>(nt));
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = 0.01 * static_cast<double>(k);
  m.arrays["t"] = MatArray::from_matrix(t);
  MatArray A;
  A.dims = {1, 1, nt};
  A.values.assign(nt, -1.0);
  m.arrays["A"] = A;
  m.arrays["B"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(1, 20));
  m.arrays["C"] = MatArray::from_matrix(Eigen::MatrixXd::Ones(20, 1));
  m.arrays["D"] = MatArray::from_matrix(Eigen::MatrixXd::Zero(20, 20));
  write_mat_file(dir + "long.mat", m);
  const std::string msg = read_error(dir + "long.mat");
  EXPECT_NE(msg.find("variable 't'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("100000 grid times"), std::string::npos) << msg;
}

// The Riccati equation factors an (nw + nd)-square matrix at every step, and the worst-case
// signal holds a value per sample and disturbance: both counts are bounded.
TEST(SystemFile, ChannelCountsAreBounded) {
  const std::string dir = temp_dir();
  auto system = [](int inputs) {
    return LtvSystem::lti({-Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, inputs),
                           Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Zero(2, inputs)});
  };
  write_system_file(dir + "wide.mat", system(kMaxChannels + 1));
  EXPECT_NE(read_error(dir + "wide.mat").find("variable 'B'"), std::string::npos);
  write_system_file(dir + "small.mat", system(kMaxChannels));
  ProblemText p;
  p.extra = "worst_case: {samples: 100000}\n";  // x 999 disturbances: 1e8 values
  std::string msg = load_error(dir, p.text());
  EXPECT_NE(msg.find("key 'worst_case.samples'"), std::string::npos) << msg;
  p.extra = "worst_case: {samples: 30000}\n";
  EXPECT_EQ(load_error(dir, p.text()), "");
}

// The system file is an input file like any other: checked as one and recorded for resumes.
TEST(SystemFile, IsCheckedAndRecordedAsAnInputFile) {
  const std::string dir = temp_dir();
  fs::create_directories(dir + "folder.mat");
  EXPECT_NE(read_error(dir + "folder.mat").find("a regular file"), std::string::npos);
  write_system_file(dir + "ok.mat", small_system());
  InputRecorder recorder;
  (void)read_system_file(dir + "ok.mat");
  ASSERT_EQ(recorder.files().size(), 1u);
  EXPECT_EQ(recorder.files()[0].path, fs::weakly_canonical(dir + "ok.mat").string());
  EXPECT_EQ(recorder.files()[0].digest, content_digest(read_bytes(dir + "ok.mat")));
  // MATLAB v7.3 files are HDF5, which this reader does not take.
  std::string v73 = read_bytes(dir + "ok.mat");
  v73[124] = 0x00;
  v73[125] = 0x02;
  write_text(dir + "v73.mat", v73);
  EXPECT_NE(read_error(dir + "v73.mat").find("v7.3"), std::string::npos);
}

// ---- Bounded work -----------------------------------------------------------------------------

// riccati.max_steps bounds every solve (CVODE's own limit counts the steps of one call, and the
// integration makes one step per call, so it never applied); the failure is a result with the
// reason, and an analysis whose solves all fail ends infeasible with that reason.
TEST(RiccatiLimits, StepLimitIsAppliedAndReported) {
  const LtvSystem G = small_lti_system();
  const ExtendedSizes sz{0, 2, 0, 2};
  const Eigen::MatrixXd M(0, 0);
  RdeOptions opt;
  const RdeResult free_run = solve_rde(G, sz, M, 100.0, Metric::kL2ToL2, {0.0, 2.0}, opt);
  ASSERT_TRUE(free_run.feasible()) << free_run.reason;
  ASSERT_GT(free_run.stats.steps, 5);
  opt.ode.max_steps = 5;
  const RdeResult limited = solve_rde(G, sz, M, 100.0, Metric::kL2ToL2, {0.0, 2.0}, opt);
  EXPECT_EQ(limited.status, RdeStatus::kStepLimit);
  EXPECT_LE(limited.stats.steps, 6);
  EXPECT_NE(limited.reason.find("riccati.max_steps"), std::string::npos) << limited.reason;

  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  write_text(dir + "p.yaml", with_extra("riccati: {max_steps: 5}\n"
                                        "optimizer: {max_evaluations: 20, restarts: 0}\n")
                                 .text());
  const AnalysisResult r = analyse(load_problem(dir + "p.yaml").problem);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("riccati.max_steps"), std::string::npos) << r.reason;
  // The first member's search ends at the limit; the other 53 of the population (18 x 3
  // variables) are not solved for the same outcome.
  EXPECT_LT(r.riccati_solves, 54) << r.riccati_solves;
}

// A solve stopped by its step limit decides nothing about gamma: the search does not grow gamma
// past it (each try would cost the whole limit) nor count it as infeasible.
TEST(RiccatiLimits, SearchStopsAtTheStepLimit) {
  auto result = [](RdeStatus status) {
    RdeResult r;
    r.status = status;
    r.margin = 1.0;
    return r;
  };
  int solves = 0;
  const BisectionResult none = bisect_gamma(
      [&](double) {
        ++solves;
        return result(RdeStatus::kStepLimit);
      },
      0.5, 1.0, BisectionOptions{});
  EXPECT_FALSE(none.feasible);
  EXPECT_EQ(solves, 1);
  EXPECT_EQ(none.gamma_lower, 0.5);
  EXPECT_EQ(none.last_infeasible.status, RdeStatus::kStepLimit);
  // Feasible from 2 up, undecided below: the verified 2 is kept, the bracket ends there.
  const BisectionResult some = bisect_gamma(
      [&](double g) { return result(g >= 2.0 ? RdeStatus::kFeasible : RdeStatus::kStepLimit); },
      0.5, 4.0, BisectionOptions{});
  EXPECT_TRUE(some.feasible);
  EXPECT_GE(some.gamma, 2.0);
  EXPECT_EQ(some.gamma_lower, 0.5);
}

// The Gramian integration has the same bound: a lightly damped oscillation at 1e6 rad/s over 10 s
// (within every input limit) needs about 1e7 steps; with the limit it ends at once, with the
// reason, where it ran for hours before.
TEST(RiccatiLimits, GramianIntegrationIsBoundedToo) {
  Eigen::MatrixXd A(2, 2);
  A << -0.01, 1e6, -1e6, -0.01;
  const LtvSystem G = LtvSystem::lti(
      {A, Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1)});
  MatrixOdeOptions opt;
  opt.max_steps = 2000;
  const GramianResult r = controllability_gramian(G, {0, 1, 0, 1}, {0.0, 10.0}, opt);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("step limit of 2000"), std::string::npos) << r.reason;
  EXPECT_LE(r.stats.steps, 2 * 2000) << "two passes at most, each within the limit";
}

// The dense solver refuses a system beyond its limit as a result, whoever calls it.
TEST(RiccatiLimits, DenseSolverRefusesLargeSystems) {
  const int n = static_cast<int>(kMaxDenseStates) + 1;
  const LtvSystem G = LtvSystem::lti({-Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Ones(n, 1),
                                      Eigen::MatrixXd::Ones(1, n), Eigen::MatrixXd::Zero(1, 1)});
  RdeOptions opt;
  opt.ode.linear_solver = LinearSolverKind::kDense;
  const RdeResult r =
      solve_rde(G, {0, 1, 0, 1}, Eigen::MatrixXd(0, 0), 10.0, Metric::kL2ToL2, {0.0, 1.0}, opt);
  EXPECT_EQ(r.status, RdeStatus::kSolverFailure);
  EXPECT_NE(r.reason.find("dense"), std::string::npos) << r.reason;
}

// Two members leave no third one for the mutation's second difference vector: the draw for it
// never ended. The search now stops at the initial population.
TEST(LshadeLimits, PopulationOfTwoEnds) {
  LshadeOptions o;
  o.np_init_per_dim = 1;
  o.np_min = 2;
  o.max_evaluations = 50;
  const std::vector<ParameterSpec> box = {{"x", ParameterScale::kLinear, -1.0, 1.0}};
  const LshadeResult r = lshade_minimize(
      [](const std::vector<double>& x, const LazyValue&) {
        return LazyValue{x[0] * x[0] + 1.0, true, std::numeric_limits<double>::quiet_NaN()};
      },
      box, o);
  EXPECT_EQ(r.evaluations, 2);
  EXPECT_TRUE(std::isfinite(r.best_value));
}

// ---- Command-line values ----------------------------------------------------------------------

TEST(CliValues, BoundsThreadsAndRangesAreChecked) {
  auto rejects = [](auto&& call, const std::string& name) {
    try {
      call();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  // b is the norm bound of Delta, ||Delta|| <= b: never negative, and the file's range.
  EXPECT_TRUE(rejects([] { check_uncertainty_bound(-0.1, "--bound"); }, "--bound"));
  EXPECT_TRUE(rejects([] { check_uncertainty_bound(2e6, "--bound"); }, "--bound"));
  EXPECT_TRUE(rejects([] { check_uncertainty_bound(std::nan(""), "--bound"); }, "--bound"));
  EXPECT_FALSE(rejects([] { check_uncertainty_bound(0.0, "--bound"); }, ""));
  EXPECT_FALSE(rejects([] { check_uncertainty_bound(kMaxUncertaintyBound, "--bound"); }, ""));
  EXPECT_TRUE(rejects([] { check_threads_option(0, "--threads"); }, "--threads"));
  EXPECT_TRUE(rejects([] { check_threads_option(-1, "--threads"); }, "--threads"));
  EXPECT_TRUE(rejects([] { check_threads_option(100000, "--threads"); }, "--threads"));
  EXPECT_FALSE(rejects([] { check_threads_option(1, "--threads"); }, ""));
  EXPECT_TRUE(rejects([] { (void)parse_range("nan:1:2", "--sweep-bound"); }, "--sweep-bound"));
  EXPECT_TRUE(rejects([] { (void)parse_range("0:1:inf", "--sweep-bound"); }, "--sweep-bound"));
  EXPECT_TRUE(rejects([] { (void)parse_range("0:1e-6:1", "--sweep-bound"); }, "--sweep-bound"));
  EXPECT_EQ(parse_range("0.1:0.1:0.3", "--sweep-bound").size(), 3u);
}

// The hale executable: HALE_EXE under ctest, else the one of this build.
std::string hale_exe() {
  if (const char* exe = std::getenv("HALE_EXE")) return exe;
  const std::string built = std::string(HALE_BINARY_DIR) + "/bin/hale";
  return fs::exists(built) ? built : "";
}

TEST(CliValues, HaleIqcExitsWithTwoNamingTheOption) {
  const std::string exe = hale_exe();
  if (exe.empty()) GTEST_SKIP() << "no hale executable (HALE_EXE not set)";
  const std::string dir = temp_dir();
  write_system_file(dir + "small.mat", small_system());
  write_text(dir + "p.yaml",
             with_extra("optimizer: {seed: 1}\nriccati: {max_steps: 100000}\n").text());
  const std::string problem = " iqc --problem " + dir + "p.yaml ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {problem + "--bound -0.1", "--bound"},
      {problem + "--bound 2e6", "--bound"},
      {problem + "--bound inf", "--bound"},
      {problem + "--threads 0", "--threads"},
      {problem + "--threads -1", "--threads"},
      {problem + "--sweep-bound -0.2:0.1:0.1", "--sweep-bound"},
      {problem + "--sweep-bound nan:1:2", "--sweep-bound"},
      {problem + "--sweep-bound 1.5e6:1:1.5e6", "--sweep-bound"},
      {problem + "--bound 0.1 --sweep-bound 0.1:0.1:0.2", "--bound or --sweep-bound"},
      {problem + "--set optimizer.seed=-1", "optimizer.seed"},
      {problem + "--set riccati.max_steps=0", "riccati.max_steps"},
      {problem + "--set uncertainty.0.rho=-1e308", "uncertainty.0.rho"},
      {" iqc --write-example " + dir + "ex --problem " + dir + "p.yaml", "--write-example"},
  };
  for (const auto& [args, name] : cases) {
    const std::string err = dir + "err.txt";
    const int rc = std::system((exe + args + " > " + dir + "out.txt 2> " + err).c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 2) << args;
    const std::string text = read_bytes(err);
    EXPECT_NE(text.find(name), std::string::npos) << args << ": " << text;
  }
}

}  // namespace
}  // namespace hale::iqc
