#include "worstcase/disk_delta.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace hale::worstcase {

double DiskDelta::norm() const { return std::abs(value); }

std::string DiskDelta::describe() const {
  std::ostringstream s;
  s.precision(6);
  if (!all_pass) {
    s << "static " << value;
  } else {
    s << "all-pass " << value << " (s - " << pole_radps << ")/(s + " << pole_radps << ")";
  }
  return s.str();
}

iqc::StateSpaceSample delta_state_space(const DiskDelta& delta) {
  iqc::StateSpaceSample d;
  const int n = delta.all_pass ? 1 : 0;
  d.A = Eigen::MatrixXd::Constant(n, n, -delta.pole_radps);
  d.B = Eigen::MatrixXd::Ones(n, 1);
  d.C = Eigen::MatrixXd::Constant(1, n, -2.0 * delta.pole_radps * delta.value);
  d.D = Eigen::MatrixXd::Constant(1, 1, delta.value);
  return d;
}

bool close_with_delta(const iqc::AnalysisProblem& problem, const DiskDelta& delta,
                      iqc::LtvSystem& closed) {
  if (problem.nw != 1 || problem.nv != 1)
    throw InputError("worst-case search", "nw/nv",
                     std::to_string(problem.nw) + "/" + std::to_string(problem.nv),
                     "one disk channel (nw = nv = 1)");
  const iqc::StateSpaceSample dl = delta_state_space(delta);
  const int nx = problem.plant.nx();
  const int nq = static_cast<int>(dl.A.rows());
  const int nd = problem.nd();
  const int ne = problem.ne();
  std::vector<iqc::StateSpaceSample> out;
  for (const auto& s : problem.plant.samples()) {
    // v = Cv x + Dvw w + Dvd d, w = Cq q + Dq v  =>  v = (Cv x + Dvw Cq q + Dvd d) / (1 - Dvw Dq).
    const double dvw = s.D(0, 0);
    const double den = 1.0 - dvw * dl.D(0, 0);
    if (!(std::abs(den) > 1e-12)) return false;
    Eigen::MatrixXd v_x(1, nx + nq), v_d(1, nd);  // v in terms of [x; q] and d
    v_x << s.C.row(0) / den, dvw * dl.C / den;
    v_d = s.D.block(0, 1, 1, nd) / den;
    Eigen::MatrixXd w_x = dl.D(0, 0) * v_x;  // w = Cq q + Dq v
    w_x.rightCols(nq) += dl.C;
    const Eigen::MatrixXd w_d = dl.D(0, 0) * v_d;
    iqc::StateSpaceSample c;
    c.A = Eigen::MatrixXd::Zero(nx + nq, nx + nq);
    c.A.topLeftCorner(nx, nx) = s.A;
    c.A.topRows(nx) += s.B.col(0) * w_x;
    c.A.bottomRows(nq) = dl.B * v_x;
    c.A.bottomRightCorner(nq, nq) += dl.A;
    c.B = Eigen::MatrixXd::Zero(nx + nq, nd);
    c.B.topRows(nx) = s.B.rightCols(nd) + s.B.col(0) * w_d;
    c.B.bottomRows(nq) = dl.B * v_d;
    c.C = Eigen::MatrixXd::Zero(ne, nx + nq);
    c.C.leftCols(nx) = s.C.bottomRows(ne);
    c.C += s.D.block(1, 0, ne, 1) * w_x;
    c.D = s.D.block(1, 1, ne, nd) + s.D.block(1, 0, ne, 1) * w_d;
    out.push_back(std::move(c));
  }
  closed = iqc::LtvSystem(problem.plant.time_s(), std::move(out));
  return true;
}

}  // namespace hale::worstcase
