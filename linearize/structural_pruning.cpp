#include "linearize/structural_pruning.hpp"

#include <cmath>
#include <deque>

#include "common/error.hpp"

namespace hale::linearize {

RoundOffReport remove_round_off(PlantLinearization& lin, double ratio) {
  StateSpace& s = lin.model;
  const Eigen::VectorXd& xs = lin.state_magnitude;
  const Eigen::VectorXd& us = lin.input_magnitude;
  RoundOffReport rep;
  const auto clean = [&](Eigen::MatrixXd& m, const Eigen::VectorXd& col_scale, Eigen::MatrixXd& m2,
                         const Eigen::VectorXd& col_scale2) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double row =
          std::max((m.row(i).cwiseAbs().array() * col_scale.transpose().array()).maxCoeff(),
                   (m2.row(i).cwiseAbs().array() * col_scale2.transpose().array()).maxCoeff());
      if (row == 0.0) continue;
      const auto sweep = [&](Eigen::MatrixXd& mm, const Eigen::VectorXd& sc) {
        for (Eigen::Index j = 0; j < mm.cols(); ++j) {
          const double rel = std::abs(mm(i, j)) * sc(j) / row;
          if (mm(i, j) == 0.0) continue;
          if (rel < ratio) {
            mm(i, j) = 0.0;
            ++rep.entries_cleared;
            rep.largest_cleared = std::max(rep.largest_cleared, rel);
          } else {
            rep.smallest_kept = std::min(rep.smallest_kept, rel);
          }
        }
      };
      sweep(m, col_scale);
      sweep(m2, col_scale2);
    }
  };
  clean(s.a, xs, s.b, us);
  clean(s.c, xs, s.d, us);
  return rep;
}

std::vector<int> structurally_needed_states(const std::vector<const StateSpace*>& models) {
  HALE_DEMAND(!models.empty(), "at least one model");
  const int n = models.front()->nx();
  Eigen::MatrixXd a_pat = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd driven = Eigen::VectorXd::Zero(n), seen = Eigen::VectorXd::Zero(n);
  for (const StateSpace* m : models) {
    HALE_DEMAND(m->nx() == n, "every model of the grid has the same states");
    a_pat += m->a.cwiseAbs();
    if (m->nu() > 0) driven += m->b.cwiseAbs().rowwise().sum();
    if (m->ny() > 0) seen += m->c.cwiseAbs().colwise().sum().transpose();
  }
  // Forward search from the driven states along x_j -> x_i (a_ij != 0).
  std::vector<bool> reach(static_cast<std::size_t>(n), false),
      obs(static_cast<std::size_t>(n), false);
  std::deque<int> queue;
  for (int i = 0; i < n; ++i)
    if (driven(i) > 0.0) {
      reach[static_cast<std::size_t>(i)] = true;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const int j = queue.front();
    queue.pop_front();
    for (int i = 0; i < n; ++i)
      if (!reach[static_cast<std::size_t>(i)] && a_pat(i, j) > 0.0) {
        reach[static_cast<std::size_t>(i)] = true;
        queue.push_back(i);
      }
  }
  // Backward search from the observed states.
  for (int j = 0; j < n; ++j)
    if (seen(j) > 0.0) {
      obs[static_cast<std::size_t>(j)] = true;
      queue.push_back(j);
    }
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    for (int j = 0; j < n; ++j)
      if (!obs[static_cast<std::size_t>(j)] && a_pat(i, j) > 0.0) {
        obs[static_cast<std::size_t>(j)] = true;
        queue.push_back(j);
      }
  }
  std::vector<int> kept;
  for (int i = 0; i < n; ++i)
    if (reach[static_cast<std::size_t>(i)] && obs[static_cast<std::size_t>(i)]) kept.push_back(i);
  return kept;
}

}  // namespace hale::linearize
