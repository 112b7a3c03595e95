#include "core/plan/goal.h"

#include <climits>
#include <cmath>

#include "lcplan/dynamics/ompl_space.h"

namespace lcplan::plan {
namespace ob = ompl::base;

namespace {
// Distance from s to the goal position, metres (called for every candidate edge: no std::hypot).
double GoalDistanceM(const GoalSpec& goal, const dynamics::State& s) {
  const double dx = s.x - goal.x_m, dy = s.y - goal.y_m;
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

bool GoalSatisfied(const GoalSpec& goal, const dynamics::State& s, double* distance_m) {
  const double d = GoalDistanceM(goal, s);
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
  const double d = GoalDistanceM(goal, s);
  return std::max(0.0, d - goal.tolerance_m) / robot.max_speed_mps();
}

double SpeedAwareBoundS(const dynamics::Robot& robot, const GoalSpec& goal,
                        const dynamics::State& s, double path_lower_bound_m) {
  const double d = std::max({0.0, GoalDistanceM(goal, s) - goal.tolerance_m, path_lower_bound_m});
  if (std::isinf(d)) return d;
  const double v_max = robot.max_speed_mps();
  const double a = robot.wheel_accel_max_mps2();
  if (robot.system() != dynamics::System::kSecondOrder || !(a > 0.0)) return d / v_max;
  // The body speed u = |v_l + v_r| / 2 changes at most at a and never exceeds v_max; it starts at
  // u0 and, with a wheel-speed tolerance, ends at most at u_end. The fastest such profile covering
  // d speeds up to a peak and then slows down to u_end (bang-bang).
  const double u0 = std::min(v_max, std::abs(0.5 * (s.v_left + s.v_right)));
  const double u_end = std::clamp(goal.wheel_speed_tolerance_mps.value_or(v_max), 0.0, v_max);
  if (u0 > u_end && d * 2.0 * a < u0 * u0 - u_end * u_end) {
    return (u0 - u_end) / a;  // it cannot slow down within d: slowing down alone takes this long
  }
  if (u0 <= u_end && d * 2.0 * a <= u_end * u_end - u0 * u0) {
    return (std::sqrt(u0 * u0 + 2.0 * a * d) - u0) / a;  // speeding up all the way
  }
  const double peak = std::sqrt(a * d + 0.5 * (u0 * u0 + u_end * u_end));
  if (peak <= v_max) return (2.0 * peak - u0 - u_end) / a;
  const double ramps_m = (2.0 * v_max * v_max - u0 * u0 - u_end * u_end) / (2.0 * a);
  return (2.0 * v_max - u0 - u_end) / a + (d - ramps_m) / v_max;
}

SpecGoal::SpecGoal(const ompl::control::SpaceInformationPtr& si, const dynamics::Robot& robot,
                   const GoalSpec& spec, std::shared_ptr<const map::CostToGo> cost_to_go)
    : ob::GoalSampleableRegion(si), robot_(robot), spec_(spec), cost_to_go_(std::move(cost_to_go)) {
  setThreshold(spec.tolerance_m);
}

double SpecGoal::HeuristicS(const dynamics::State& s) const {
  const double path_m = cost_to_go_ ? cost_to_go_->LowerBoundM(s.x, s.y) : 0.0;
  return SpeedAwareBoundS(robot_, spec_, s, path_m);
}

bool SpecGoal::isSatisfied(const ob::State* st, double* distance) const {
  ++tests_;
  const bool ok = GoalSatisfied(spec_, dynamics::FromOmpl(robot_, st), distance);
  if (ok && observer_) observer_();
  return ok;
}

double SpecGoal::distanceGoal(const ob::State* st) const {
  const dynamics::State s = dynamics::FromOmpl(robot_, st);
  return GoalDistanceM(spec_, s);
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
