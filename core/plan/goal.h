// The goal region of a GoalSpec as an OMPL goal, for our planners and OMPL's.
//
// isSatisfied() is GoalSatisfied() on the converted state; distanceGoal() is the distance to the
// goal position, metres. sampleGoal() draws a state uniformly in the position disc (heading as set
// or uniform, wheel speeds zero), valid under the SpaceInformation's checker: OMPL RRT's goal bias
// uses it. An optional observer sees every satisfied test (the first one marks the first solution
// of OMPL planners, which report no progress otherwise).
//
// Thread-safety: as OMPL goals; the observer is called on the planning thread.
#ifndef LCPLAN_CORE_PLAN_GOAL_H_
#define LCPLAN_CORE_PLAN_GOAL_H_

#include <cstdint>
#include <functional>
#include <memory>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/control/SpaceInformation.h>

#include "lcplan/dynamics/dynamics.h"
#include "lcplan/map/cost_to_go.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

class SpecGoal : public ompl::base::GoalSampleableRegion {
 public:
  // With `cost_to_go` (the map's per-goal path-length bound for this goal and the robot's
  // radius), the heuristic counts the way around obstacles too.
  SpecGoal(const ompl::control::SpaceInformationPtr& si, const dynamics::Robot& robot,
           const GoalSpec& spec, std::shared_ptr<const map::CostToGo> cost_to_go = nullptr);

  const GoalSpec& spec() const { return spec_; }
  // Lower bound on the time to reach the goal from s, seconds: SpeedAwareBoundS over the larger of
  // the straight-line distance less tolerance_m and the cost-to-go field's path bound (+inf where
  // the field says the goal cannot be reached).
  double HeuristicS(const dynamics::State& s) const;

  // Called with every state that satisfies the goal in isSatisfied().
  void SetObserver(std::function<void()> observer) { observer_ = std::move(observer); }
  // Number of isSatisfied() calls so far (OMPL's control RRT and SST make one per added node).
  std::uint64_t tests() const { return tests_; }

  bool isSatisfied(const ompl::base::State* st, double* distance) const override;
  bool isSatisfied(const ompl::base::State* st) const override { return isSatisfied(st, nullptr); }
  double distanceGoal(const ompl::base::State* st) const override;
  void sampleGoal(ompl::base::State* st) const override;
  unsigned int maxSampleCount() const override;

 private:
  dynamics::Robot robot_;
  GoalSpec spec_;
  std::shared_ptr<const map::CostToGo> cost_to_go_;
  std::function<void()> observer_;
  mutable ompl::RNG rng_;
  mutable std::uint64_t tests_ = 0;
};

// max(0, distance - tolerance) / max speed, seconds.
double StraightLineBoundS(const dynamics::Robot& robot, const GoalSpec& goal,
                          const dynamics::State& s);
// A lower bound on the time to reach the goal that also counts the speed changes a second-order
// robot needs: the shortest time to cover max(0, distance - tolerance_m) when the body speed
// |v_l + v_r| / 2 starts at its current value, changes at most at wheel_accel_max_mps2, stays
// within max_speed_mps and, when the goal has a wheel-speed tolerance, ends within it. Equals
// StraightLineBoundS for the first-order robot and, without that tolerance, at top speed; never
// larger than the true time.
// `path_lower_bound_m` (optional) is a known lower bound on the length still to drive (e.g.
// map::CostToGo); the distance covered is the larger of it and the straight line less tolerance_m.
double SpeedAwareBoundS(const dynamics::Robot& robot, const GoalSpec& goal,
                        const dynamics::State& s, double path_lower_bound_m = 0.0);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_GOAL_H_
