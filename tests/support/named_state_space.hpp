#pragma once
// A state-space model with generic names (states x0, x1, ..., inputs u0, ..., outputs y0, ...),
// for the tests of the model reductions.
#include <Eigen/Core>

#include <string>
#include <utility>

#include "linearize/state_space.hpp"

namespace hale::testing {

inline linearize::StateSpace named(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c,
                                   Eigen::MatrixXd d) {
  linearize::StateSpace s;
  s.a = std::move(a);
  s.b = std::move(b);
  s.c = std::move(c);
  s.d = std::move(d);
  for (int i = 0; i < s.nx(); ++i) s.state_names.push_back("x" + std::to_string(i));
  for (int i = 0; i < s.nu(); ++i) s.input_names.push_back("u" + std::to_string(i));
  for (int i = 0; i < s.ny(); ++i) s.output_names.push_back("y" + std::to_string(i));
  s.validate();
  return s;
}

}  // namespace hale::testing
