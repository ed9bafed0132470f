#pragma once
// A linear time-varying system sampled on a time grid:
//   x' = A(t) x + B(t) u,   y = C(t) x + D(t) u.
// Between grid points every matrix is interpolated linearly in t (so products such as C'MC are
// quadratic in t there); before the first and after the last grid point the end values hold.
// A system with one grid point is time-invariant.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace hale::iqc {

struct StateSpaceSample {
  Eigen::MatrixXd A, B, C, D;
};

class LtvSystem {
 public:
  LtvSystem() = default;
  // time_s strictly increasing; one sample per grid point (a single sample: LTI).
  LtvSystem(std::vector<double> time_s, std::vector<StateSpaceSample> samples);
  static LtvSystem lti(const StateSpaceSample& sample);

  [[nodiscard]] int nx() const { return nx_; }
  [[nodiscard]] int nu() const { return nu_; }
  [[nodiscard]] int ny() const { return ny_; }
  [[nodiscard]] bool is_lti() const { return samples_.size() == 1; }
  [[nodiscard]] const std::vector<double>& time_s() const { return time_s_; }
  [[nodiscard]] const std::vector<StateSpaceSample>& samples() const { return samples_; }

  // The interpolated matrices at t (writes into `out` to avoid allocation in hot loops).
  void at(double t, StateSpaceSample& out) const;
  [[nodiscard]] StateSpaceSample at(double t) const;

  // Grid interval containing t and the weight of its right end (0 <= w <= 1).
  void locate(double t, std::size_t& k, double& w) const;

  // Optional channel names (empty, or one per input/output/state).
  std::vector<std::string> input_names, output_names, state_names;

 private:
  std::vector<double> time_s_;
  std::vector<StateSpaceSample> samples_;
  int nx_ = 0, nu_ = 0, ny_ = 0;
};

// The samples' matrices as four page lists in grid order: the layout of a system file's 3-D A, B,
// C, D arrays and of the Python module's (samples, rows, cols) arrays.
struct SystemPages {
  std::vector<Eigen::MatrixXd> a, b, c, d;
};
SystemPages system_pages(const LtvSystem& system);

// Interpolates one matrix series linearly (the same rule as LtvSystem::at).
void interpolate(const std::vector<Eigen::MatrixXd>& series, std::size_t k, double w,
                 Eigen::MatrixXd& out);

}  // namespace hale::iqc
