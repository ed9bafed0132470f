#pragma once
// Load recovery by force summation (Bisplinghoff, Ashley and Halfman): the shear, bending moment
// and torsion at a wing cut are the sum of the aerodynamic, propulsive, gravity and inertial
// forces outboard of it, taken about the elastic-axis point of the cut.
#include <Eigen/Core>

#include <vector>

#include "sim/dynamics.hpp"

namespace hale::sim {

struct CutLoads {
  double shear_n = 0.0;            // upward positive
  double bending_moment_nm = 0.0;  // positive when the wing bends up
  double torsion_nm = 0.0;         // nose-up positive
};

// Needs the state, its derivative and the context of the evaluation that produced xdot.
std::vector<CutLoads> recover_wing_loads(const Dynamics& dynamics,
                                         const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& xdot,
                                         const DynamicsContext& ctx);

}  // namespace hale::sim
