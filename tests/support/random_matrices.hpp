#pragma once
// Seeded Gaussian matrices, for the tests of the Lyapunov solve and of the model reductions.
#include <Eigen/Core>

#include "common/random.hpp"

namespace hale::testing {

inline Eigen::MatrixXd gaussian(RandomEngine& rng, Eigen::Index rows, Eigen::Index cols) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = standard_normal(rng);
  return m;
}

}  // namespace hale::testing
