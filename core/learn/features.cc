#include "lcplan/learn/features.h"

#include <array>
#include <cmath>

namespace lcplan::learn {
namespace {

constexpr std::array<std::string_view, kMaxFeatures> kNames = {
    "delta_r_m",        "delta_phi_rad",   "delta_theta_rad", "v_goal_left_mps",
    "v_goal_right_mps", "v_init_left_mps", "v_init_right_mps"};

}  // namespace

int FeatureCount(dynamics::System system) {
  return system == dynamics::System::kFirstOrder ? 3 : kMaxFeatures;
}

std::span<const std::string_view> FeatureNames(dynamics::System system) {
  return std::span<const std::string_view>(kNames).first(FeatureCount(system));
}

void MoveFeatures(dynamics::System system, const BodyFrameMove& move, std::span<double> f) {
  f[0] = std::hypot(move.dx_m, move.dy_m);
  f[1] = std::atan2(move.dy_m, move.dx_m);
  f[2] = dynamics::WrapAngle(move.dtheta_rad);
  if (system == dynamics::System::kFirstOrder) return;
  f[3] = move.goal_v_left_mps;
  f[4] = move.goal_v_right_mps;
  f[5] = move.init_v_left_mps;
  f[6] = move.init_v_right_mps;
}

}  // namespace lcplan::learn
