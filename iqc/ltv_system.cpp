#include "iqc/ltv_system.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "common/interpolation.hpp"

namespace hale::iqc {

LtvSystem::LtvSystem(std::vector<double> time_s, std::vector<StateSpaceSample> samples)
    : time_s_(std::move(time_s)), samples_(std::move(samples)) {
  HALE_DEMAND(!samples_.empty() && samples_.size() == time_s_.size(),
              "LtvSystem: one sample per grid point");
  nx_ = static_cast<int>(samples_.front().A.rows());
  nu_ = static_cast<int>(samples_.front().B.cols());
  ny_ = static_cast<int>(samples_.front().C.rows());
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const auto& s = samples_[k];
    HALE_DEMAND(s.A.rows() == nx_ && s.A.cols() == nx_ && s.B.rows() == nx_ && s.B.cols() == nu_ &&
                    s.C.rows() == ny_ && s.C.cols() == nx_ && s.D.rows() == ny_ &&
                    s.D.cols() == nu_,
                "LtvSystem: inconsistent sample dimensions");
    HALE_DEMAND(k == 0 || time_s_[k] > time_s_[k - 1], "LtvSystem: grid not increasing");
  }
}

LtvSystem LtvSystem::lti(const StateSpaceSample& sample) { return LtvSystem({0.0}, {sample}); }

void LtvSystem::locate(double t, std::size_t& k, double& w) const {
  if (samples_.size() == 1) {
    k = 0;
    w = 0.0;
    return;
  }
  // Outside the grid the end samples hold.
  const Segment s = hale::locate_clamped(time_s_, t);
  k = s.index;
  w = s.weight;
}

namespace {
void blend(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double w, Eigen::MatrixXd& out) {
  if (w == 0.0) {
    out = a;
  } else if (w == 1.0) {
    out = b;
  } else {
    lerp_into(a, b, w, out);
  }
}
}  // namespace

void interpolate(const std::vector<Eigen::MatrixXd>& series, std::size_t k, double w,
                 Eigen::MatrixXd& out) {
  if (series.size() == 1) {
    out = series.front();
    return;
  }
  blend(series[k], series[k + 1], w, out);
}

void LtvSystem::at(double t, StateSpaceSample& out) const {
  if (samples_.size() == 1) {
    out = samples_.front();
    return;
  }
  std::size_t k = 0;
  double w = 0.0;
  locate(t, k, w);
  const auto& a = samples_[k];
  const auto& b = samples_[k + 1];
  blend(a.A, b.A, w, out.A);
  blend(a.B, b.B, w, out.B);
  blend(a.C, b.C, w, out.C);
  blend(a.D, b.D, w, out.D);
}

StateSpaceSample LtvSystem::at(double t) const {
  StateSpaceSample s;
  at(t, s);
  return s;
}

SystemPages system_pages(const LtvSystem& system) {
  SystemPages p;
  for (const auto& s : system.samples()) {
    p.a.push_back(s.A);
    p.b.push_back(s.B);
    p.c.push_back(s.C);
    p.d.push_back(s.D);
  }
  return p;
}

}  // namespace hale::iqc
