#pragma once
// Order reduction of the analysis model by residualisation (singular perturbation) of its fast
// state groups: with slow states s and fast states f, x_f' = 0 gives at every grid time
//   A_r = A_ss - A_sf A_ff^-1 A_fs,   B_r = B_s - A_sf A_ff^-1 B_f,
//   C_r = C_s - C_f A_ff^-1 A_fs,     D_r = D - C_f A_ff^-1 B_f,
// which keeps the slow states in their physical coordinates (so the LTV model needs no
// time-varying state transformation) and keeps the steady-state gain exact. Groups are the
// physical blocks (one flexible mode, one actuator, one sensor filter, one Pade delay, one law
// filter); they are residualised fastest first (largest |eigenvalue| of their own block) until the
// order is reached. Integrators and the rigid-body states are never residualised.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "linearize/ltv_model.hpp"

namespace hale::linearize {

struct StateGroup {
  std::string name;
  std::vector<int> states;
  double speed_radps = 0.0;     // largest |eigenvalue| of the group's diagonal block (max over t)
  bool residualisable = false;  // its block is stable and invertible at every grid time
};

// The groups of an analysis model, from its state names ("plant.eta3", "delay.pade_veas", ...).
std::vector<StateGroup> state_groups(const LtvModel& model);

struct ReductionPlan {
  int requested_order = 0;
  int achieved_order = 0;
  std::vector<int> slow;  // kept states (ascending)
  std::vector<int> fast;  // residualised states
  std::vector<std::string> residualised_groups;
};

// Residualises groups, fastest first, while the order exceeds `order`.
ReductionPlan plan_reduction(const LtvModel& model, int order);

// Spanwise shapes of the unsteady lag groups. The lags of one group (one surface, symmetry and
// lag over the strips) follow the strips' washes, which are combinations of a few motions (heave,
// pitch, the first bending modes, the gust): the group's states stay close to a few spanwise
// shapes. A group's shapes are the eigenvectors of its block of a Gramian of the model (the
// energy of the states' responses to unit-energy inputs), most energetic first; x_g = V_g z_g
// with V_g constant and orthogonal is a state transformation valid at every grid time of an LTV
// model (no dV/dt term). The shapes past the kept ones are residualised, which keeps the
// steady-state gain exact, as residualise() does.
struct LagShapes {
  std::string group;
  std::vector<int> states;  // the group's states in the model
  Eigen::MatrixXd shapes;   // columns: orthonormal shapes, most energetic first
  Eigen::VectorXd energy;   // the Gramian's eigenvalue of each shape
  int kept = 0;             // the leading shapes kept as states
};

// A shape is kept while its energy is at least `relative_energy` times the group's largest.
// Groups whose residualised shapes would not be stable at every grid time keep every shape.
// None for a model without lag states.
std::vector<LagShapes> lag_shapes(const LtvModel& model, const Eigen::MatrixXd& gramian,
                                  double relative_energy);

// The model with each group's lags replaced by its kept shapes (the others residualised), states
// named "plant.wingsym_shape01_wagner_lag_1_mps" (one group per surface, symmetry and lag, as the
// strips' lags). The model itself without shapes.
LtvModel project_lag_shapes(const LtvModel& model, const std::vector<LagShapes>& shapes);

// Balanced coordinates of an LTV model over a horizon, from two time-integrated Gramians: the
// controllability one of the inputs (GainEnvelope::gramian_integral) and the observability one
// of the outputs (observability_integral). Square-root balancing: with P = Lc Lc', Q = Lo Lo' and
// Lo' Lc = U S V', the kept coordinates are x = T1 z1, z1 = W1' x with T1 = Lc V1 S1^-1/2 and
// W1 = Lo U1 S1^-1/2 (W1'T1 = I), those of the largest S. The others complete T to an
// invertible constant transformation, T2 spanning the null space of W1' and W2' = T2'(I - T1 W1'),
// which is all residualisation and truncation need (their result depends only on the spaces).
// A constant T is a state transformation of an LTV model at every grid time (no dT/dt term):
// the question is only whether one T suits the whole horizon, which the reduction error answers.
struct BalancedCoordinates {
  Eigen::MatrixXd to_model;         // T: x = T z (n x n), the first `kept` columns balanced
  Eigen::MatrixXd from_model;       // T^-1
  Eigen::VectorXd singular_values;  // of the Gramians' product, descending (sqrt of eig(PQ))
  int kept = 0;
};
BalancedCoordinates balanced_coordinates(const Eigen::MatrixXd& controllability,
                                         const Eigen::MatrixXd& observability, int kept);

enum class BalancedElimination {
  kResidualise,  // z2' = 0: the frozen models' steady-state gains are kept
  kTruncate,     // z2 = 0
};

// The model with the states listed (all of them, or a subset such as the lag states, the
// Gramians then being the blocks of those states) replaced by their balanced coordinates, the
// coordinates past `kept` eliminated; the other states stay as they are. The kept coordinates
// are states "balanced.z01", ...
LtvModel reduce_in_balanced_coordinates(const LtvModel& model, const std::vector<int>& states,
                                        const BalancedCoordinates& coordinates,
                                        BalancedElimination elimination);

// The model reduced to `order` by one constant balanced projection over the horizon [t0, T]:
// the Gramians are the time integrals of the controllability Gramian of `inputs` (each column
// with weight 1: the model's own units) and of the observability Gramian of `final_outputs` at T
// plus `running_outputs` over the horizon (weight `running_weight`), balanced, the weakest
// coordinates eliminated. Residualising would give a final output feedthrough from the inputs
// through every eliminated coordinate it reads; the states the final outputs read (the altitude for
// e) are therefore kept as they are and only the others balanced, so that e stays without
// feedthrough (an IQC requirement at T). Fails with a reason if residualisation's fast block is
// singular at a grid time (reciprocal condition below 1e-12).
struct BalancedReductionRequest {
  std::vector<int> inputs, final_outputs, running_outputs;
  double t0_s = 0.0, tf_s = 0.0;
  int order = 0;
  BalancedElimination elimination = BalancedElimination::kResidualise;
  // Weight of the running outputs against the final ones in the observability Gramian: it trades
  // the error of the final outputs against that of the running ones (docs/linearize.md).
  double running_weight = 1.0;
};
struct BalancedReduction {
  bool ok = true;
  std::string reason;
  LtvModel model;
  BalancedCoordinates coordinates;           // of the balanced states
  std::vector<std::string> physical_states;  // kept in their own coordinates
  int grid_times_unstable = 0;  // grid times where the full model is stable and the reduced not
};
BalancedReduction balanced_reduction(const LtvModel& model,
                                     const BalancedReductionRequest& request);

StateSpace residualise(const StateSpace& model, const std::vector<int>& slow,
                       const std::vector<int>& fast);
LtvModel residualise(const LtvModel& model, const ReductionPlan& plan);

// The error over the horizon of a reduced model against the full one, for the inputs and the
// outputs without feedthrough given (for the analysis model: [w; d] to e): the largest |e(t)|
// the error system (error_system below) can show for a unit-energy input at any t in [t0, T],
// and its final-time value, next to the full model's own envelope: from the gain_envelope of
// each, for the same inputs, outputs and horizon.
struct ReductionError {
  bool ok = true;
  std::string reason;
  double error_envelope = 0.0;  // max_t sup |y_full(t) - y_red(t)| / ||u||
  double error_final = 0.0;     // the same at T
  double full_envelope = 0.0;   // max_t sup |y_full(t)| / ||u||
  double full_final = 0.0;
  double relative_final = 0.0;  // error_final / full_final
};
ReductionError reduction_error(const GainEnvelope& full, const GainEnvelope& error);

// sup_w |G_f(jw) - G_r(jw)| / sup_w |G_f(jw)| for one channel of two frozen models, on a
// logarithmic grid from 1e-2 to 1e3 rad/s (100 points per decade) and the models' modal
// frequencies: the error of a channel with feedthrough (the loop through Delta, w -> v), which
// the time-domain envelope above cannot measure.
double frozen_relative_error(const StateSpace& full, const StateSpace& reduced, int input,
                             int output);

// The difference system [full; reduced] with output y_full - y_red.
LtvModel error_system(const LtvModel& full, const LtvModel& reduced);

}  // namespace hale::linearize
