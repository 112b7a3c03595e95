#include "core/plan/warm_start.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_format.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {
namespace {

bool SameState(const dynamics::State& a, const dynamics::State& b) {
  return a.x == b.x && a.y == b.y && a.theta == b.theta && a.v_left == b.v_left &&
         a.v_right == b.v_right;
}

absl::Status Invalid(const std::string& text) { return absl::InvalidArgumentError(text); }

// The trajectory's own consistency for this world's robot (WarmStartFrom's contract).
absl::Status CheckOwnDynamics(const dynamics::Robot& robot, const Trajectory& t) {
  if (t.controls.empty() || t.states.size() != t.controls.size() + 1 ||
      t.steps.size() != t.controls.size()) {
    return Invalid(absl::StrFormat(
        "warm_start: %d states, %d controls, %d durations (need at least one control and states "
        "= controls + 1 = durations + 1)",
        t.states.size(), t.controls.size(), t.steps.size()));
  }
  if (t.step_s != robot.step_s()) {
    return Invalid(absl::StrFormat("warm_start.step_s: %g, the model's step is %g s", t.step_s,
                                   robot.step_s()));
  }
  for (std::size_t i = 0; i < t.controls.size(); ++i) {
    const dynamics::Control& u = t.controls[i];
    const dynamics::Control c = robot.ClampControl(u);
    if (!std::isfinite(u.left) || !std::isfinite(u.right) || c.left != u.left ||
        c.right != u.right) {
      return Invalid(
          absl::StrFormat("warm_start.controls[%d]: (%g, %g) is outside the model's control bounds",
                          i, u.left, u.right));
    }
    if (t.steps[i] < 1) {
      return Invalid(
          absl::StrFormat("warm_start.durations_s[%d]: %d steps, need >= 1", i, t.steps[i]));
    }
    if (!SameState(robot.Propagate(t.states[i], u, t.steps[i]), t.states[i + 1])) {
      return Invalid(absl::StrFormat(
          "warm_start.states[%d]: does not re-propagate from states[%d] with this model's "
          "dynamics (a trajectory of another model?)",
          i + 1, i));
    }
  }
  return absl::OkStatus();
}

// Where a step from `a` to `b` at step `k` (from t = 0) fails, in words.
std::string WhyStepFails(const WorldChecker& checker, const dynamics::Robot& robot,
                         const dynamics::State& b, long k) {
  const double t_s = static_cast<double>(k + 1) * robot.step_s();
  if (!checker.StateFree(robot, b, StepMarginM(robot))) {
    return absl::StrFormat("collides with the map at %.1f s", t_s);
  }
  if (checker.scene() == nullptr) return absl::StrFormat("is invalid at %.1f s", t_s);
  scene::Contact c;
  checker.scene()->ClearanceM(b.x, b.y, t_s, &c);
  return absl::StrFormat("comes too close to %s at %.1f s", scene::ContactName(c), t_s);
}

}  // namespace

const char* WarmOutcomeName(WarmOutcome outcome) {
  switch (outcome) {
    case WarmOutcome::kNone:
      return "none";
    case WarmOutcome::kKept:
      return "kept";
    case WarmOutcome::kReplacedCheaper:
      return "replaced_cheaper";
    case WarmOutcome::kReplacedInvalid:
      return "replaced_invalid";
  }
  return "unknown";
}

absl::StatusOr<WarmStart> WarmStartFrom(const PlanWorld& world, const Trajectory& trajectory,
                                        double offset_s, double switch_margin) {
  const dynamics::Robot& robot = world.robot;
  if (absl::Status s = CheckOwnDynamics(robot, trajectory); !s.ok()) return s;
  long total = 0;
  for (int n : trajectory.steps) total += n;
  if (!std::isfinite(offset_s) || offset_s < 0.0 ||
      offset_s > (static_cast<double>(total) + 0.5) * robot.step_s()) {
    return Invalid(absl::StrFormat("warm_start_offset_s: %g is outside [0, %g] s (its duration)",
                                   offset_s, static_cast<double>(total) * robot.step_s()));
  }
  if (!std::isfinite(switch_margin) || switch_margin < 0.0 || switch_margin >= 1.0) {
    return Invalid(absl::StrFormat("switch_margin: %g is outside [0, 1)", switch_margin));
  }
  long skip = std::min(total, static_cast<long>(std::lround(offset_s / robot.step_s())));
  WarmStart warm;
  warm.switch_margin = switch_margin;
  for (std::size_t i = 0; i < trajectory.controls.size(); ++i) {
    const long left = trajectory.steps[i] - skip;
    skip = std::max(0L, skip - trajectory.steps[i]);
    if (left <= 0) continue;
    warm.controls.push_back(trajectory.controls[i]);
    warm.steps.push_back(static_cast<int>(left));
  }
  return warm;
}

WarmPrefix ValidWarmPrefix(const PlanWorld& world, const WorldChecker& checker,
                           const dynamics::State& start, const GoalSpec& goal,
                           const WarmStart& warm) {
  const dynamics::Robot& robot = world.robot;
  WarmPrefix p;
  p.trajectory.step_s = robot.step_s();
  p.trajectory.states = {start};
  dynamics::State at = start;
  for (std::size_t i = 0; i < warm.controls.size() && p.why_not.empty(); ++i) {
    int kept = 0;
    for (int k = 0; k < warm.steps[i]; ++k) {
      const dynamics::State next = robot.Propagate(at, warm.controls[i], 1);
      const dynamics::State pair[2] = {at, next};
      if (!checker.EdgeFree(robot, pair, p.steps)) {
        p.why_not = WhyStepFails(checker, robot, next, p.steps);
        break;
      }
      at = next;
      ++kept;
      ++p.steps;
    }
    if (kept == 0) break;
    // Re-propagating the kept steps at once gives the same state (Propagate is step by step).
    p.trajectory.controls.push_back(warm.controls[i]);
    p.trajectory.steps.push_back(kept);
    p.trajectory.states.push_back(at);
  }
  double distance_m = 0.0;
  p.reaches_goal = GoalSatisfied(goal, at, &distance_m);
  if (!p.reaches_goal && p.why_not.empty()) {
    p.why_not = absl::StrFormat("ends %.2f m from the goal", distance_m);
  }
  return p;
}

void ChooseAnswer(const WarmPrefix& prefix, const GoalSpec& goal, double switch_margin,
                  PlanResult* result) {
  WarmStartReport& report = result->warm_start;
  report.valid_steps = prefix.steps;
  report.cost_s = prefix.trajectory.cost_s();
  if (!prefix.reaches_goal) {
    report.outcome = WarmOutcome::kReplacedInvalid;
    report.reason = absl::StrFormat("invalid: the warm start %s", prefix.why_not);
    return;
  }
  const double warm_cost = prefix.trajectory.cost_s();
  const bool exact = result->outcome == Outcome::kExactSolution;
  if (exact && result->stats.cost_s < (1.0 - switch_margin) * warm_cost) {
    report.outcome = WarmOutcome::kReplacedCheaper;
    report.reason = absl::StrFormat("replaced: %.1f s is cheaper than %.1f s by more than %g%%",
                                    result->stats.cost_s, warm_cost, 100.0 * switch_margin);
    return;
  }
  report.outcome = WarmOutcome::kKept;
  report.reason = exact && result->stats.cost_s < warm_cost
                      ? absl::StrFormat(
                            "kept: the best new trajectory (%.1f s) is not %g%% "
                            "cheaper than %.1f s",
                            result->stats.cost_s, 100.0 * switch_margin, warm_cost)
                      : absl::StrFormat("kept: nothing cheaper than %.1f s was found", warm_cost);
  result->trajectory = prefix.trajectory;
  result->stats.cost_s = warm_cost;
  const dynamics::State& end = prefix.trajectory.states.back();
  result->stats.goal_distance_m = std::hypot(end.x - goal.x_m, end.y - goal.y_m);
  if (result->outcome != Outcome::kCancelled) result->outcome = Outcome::kExactSolution;
}

}  // namespace lcplan::plan
