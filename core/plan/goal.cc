#include "core/plan/goal.h"

#include <climits>
#include <cmath>

#include "lcplan/dynamics/ompl_space.h"

namespace lcplan::plan {
namespace ob = ompl::base;

bool GoalSatisfied(const GoalSpec& goal, const dynamics::State& s, double* distance_m) {
  const double d = std::hypot(s.x - goal.x_m, s.y - goal.y_m);
  if (distance_m != nullptr) *distance_m = d;
  if (!(d < goal.tolerance_m)) return false;
  if (goal.theta_rad.has_value() &&
      !(std::abs(dynamics::WrapAngle(s.theta - *goal.theta_rad)) < goal.heading_tolerance_rad)) {
    return false;
  }
  if (goal.wheel_speed_tolerance_mps.has_value() &&
      !(std::abs(s.v_left) <= *goal.wheel_speed_tolerance_mps &&
        std::abs(s.v_right) <= *goal.wheel_speed_tolerance_mps)) {
    return false;
  }
  return true;
}

double StraightLineBoundS(const dynamics::Robot& robot, const GoalSpec& goal,
                          const dynamics::State& s) {
  const double d = std::hypot(s.x - goal.x_m, s.y - goal.y_m);
  return std::max(0.0, d - goal.tolerance_m) / robot.max_speed_mps();
}

double SpeedAwareBoundS(const dynamics::Robot& robot, const GoalSpec& goal,
                        const dynamics::State& s) {
  const double d = std::max(0.0, std::hypot(s.x - goal.x_m, s.y - goal.y_m) - goal.tolerance_m);
  const double v_max = robot.max_speed_mps();
  const double a = robot.wheel_accel_max_mps2();
  if (robot.system() != dynamics::System::kSecondOrder || !(a > 0.0)) return d / v_max;
  // The body's speed |v| = |v_l + v_r| / 2 changes at most at a, so after t it is at most
  // min(v_max, |v0| + a t); the distance covered is at most its integral.
  const double v0 = std::min(v_max, std::abs(0.5 * (s.v_left + s.v_right)));
  const double t_acc = (v_max - v0) / a;
  const double d_acc = 0.5 * (v0 + v_max) * t_acc;
  if (d >= d_acc) return t_acc + (d - d_acc) / v_max;
  return (std::sqrt(v0 * v0 + 2.0 * a * d) - v0) / a;
}

SpecGoal::SpecGoal(const ompl::control::SpaceInformationPtr& si, const dynamics::Robot& robot,
                   const GoalSpec& spec)
    : ob::GoalSampleableRegion(si), robot_(robot), spec_(spec) {
  setThreshold(spec.tolerance_m);
}

double SpecGoal::HeuristicS(const dynamics::State& s) const {
  return SpeedAwareBoundS(robot_, spec_, s);
}

bool SpecGoal::isSatisfied(const ob::State* st, double* distance) const {
  ++tests_;
  const bool ok = GoalSatisfied(spec_, dynamics::FromOmpl(robot_, st), distance);
  if (ok && observer_) observer_();
  return ok;
}

double SpecGoal::distanceGoal(const ob::State* st) const {
  const dynamics::State s = dynamics::FromOmpl(robot_, st);
  return std::hypot(s.x - spec_.x_m, s.y - spec_.y_m);
}

void SpecGoal::sampleGoal(ob::State* st) const {
  // Rejection sampling of a valid state in the goal disc; after a bounded number of tries the
  // centre is returned (the planner then steers towards it, which is still a useful bias).
  constexpr int kTries = 100;
  dynamics::State s;
  for (int i = 0; i < kTries; ++i) {
    const double r = spec_.tolerance_m * std::sqrt(rng_.uniform01());
    const double a = rng_.uniformReal(-M_PI, M_PI);
    s.x = spec_.x_m + r * std::cos(a);
    s.y = spec_.y_m + r * std::sin(a);
    s.theta = spec_.theta_rad.has_value() ? *spec_.theta_rad : rng_.uniformReal(-M_PI, M_PI);
    dynamics::ToOmpl(robot_, s, st);
    if (si_->isValid(st)) return;
  }
  s.x = spec_.x_m;
  s.y = spec_.y_m;
  dynamics::ToOmpl(robot_, s, st);
}

unsigned int SpecGoal::maxSampleCount() const { return UINT_MAX; }

}  // namespace lcplan::plan
