// The network's input features: the one layout the trainer (core/train, on the dataset's moves)
// and the controller (inference, on a start state and a waypoint) both compute, so the two cannot
// drift apart. A move is described in its start's body frame (start at the origin, heading 0: the
// frame the control dataset is generated in):
//   first order  (delta_r_m, delta_phi_rad, delta_theta_rad)
//   second order (delta_r_m, delta_phi_rad, delta_theta_rad, v_goal_left_mps, v_goal_right_mps,
//                 v_init_left_mps, v_init_right_mps)
// with delta_r = hypot(dx, dy), delta_phi = atan2(dy, dx) and delta_theta = wrap(dtheta) to
// [-pi, pi). A model records the layout's names in ControllerModel.input_names; the controller
// refuses a model whose names differ.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_LEARN_FEATURES_H_
#define LCPLAN_LEARN_FEATURES_H_

#include <span>
#include <string_view>

#include "lcplan/dynamics/dynamics.h"

namespace lcplan::learn {

// Most features of any robot (second order).
inline constexpr int kMaxFeatures = 7;

// A move in its start's body frame, physical units.
struct BodyFrameMove {
  double dx_m = 0.0;        // displacement, along the start's heading
  double dy_m = 0.0;        // displacement, to the start's left
  double dtheta_rad = 0.0;  // heading change (any value; wrapped)
  // Second order only: the wheel speeds at the end of the move and at its start, m/s.
  double goal_v_left_mps = 0.0, goal_v_right_mps = 0.0;
  double init_v_left_mps = 0.0, init_v_right_mps = 0.0;
};

// The number of features of `system`'s network: 3 (first order) or 7 (second order).
int FeatureCount(dynamics::System system);

// The names of those features, in order (what ControllerModel.input_names holds).
std::span<const std::string_view> FeatureNames(dynamics::System system);

// Writes FeatureCount(system) features of `move` to `features` (physical units, unclipped).
// REQUIRES: features.size() >= FeatureCount(system).
void MoveFeatures(dynamics::System system, const BodyFrameMove& move, std::span<double> features);

}  // namespace lcplan::learn

#endif  // LCPLAN_LEARN_FEATURES_H_
