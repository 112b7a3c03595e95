// Collision geometry of a PlanWorld for the planners: a disc robot of radius_m against the map
// bundle's obstacles (or an obstacle-free rectangle when the world has no bundle), and against the
// request's scene (lcplan/scene/scene.h) where the world has one: the map methods below see the
// map only, the Scene* ones the scene only.
//
// Thread-safety: immutable after construction; every method is const and thread-safe. The checker
// borrows the world's bundle (keeps a shared_ptr to it).
#ifndef LCPLAN_CORE_PLAN_WORLD_CHECKER_H_
#define LCPLAN_CORE_PLAN_WORLD_CHECKER_H_

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "lcplan/dynamics/dynamics.h"
#include "lcplan/dynamics/ompl_space.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

class WorldChecker {
 public:
  explicit WorldChecker(const PlanWorld& world);

  // The map's planar extent in the world frame, metres (from its origin, the bottom-left corner).
  const dynamics::Extent& extent() const { return extent_; }
  double radius_m() const { return radius_m_; }
  // True iff (x, y) lies inside the map's extent.
  bool InMap(double x_m, double y_m) const;
  // Distance from (x, y) to the nearest obstacle cell or the map border, metres (0 outside).
  double ClearanceM(double x_m, double y_m) const;
  // True iff a disc of radius_m + margin_m at (x, y) is free and inside the map.
  bool DiscFree(double x_m, double y_m, double margin_m = 0.0) const;
  // DiscFree(s.x, s.y, margin_m) and the state within the robot's bounds.
  bool StateFree(const dynamics::Robot& robot, const dynamics::State& s,
                 double margin_m = 0.0) const;
  // True iff the disc is free along the polyline through `states` (positions), segments included.
  bool PathFree(const std::vector<dynamics::State>& states) const;

  // The scene's step rule for step states starting at start_steps (Scene::PathFree); true
  // without a scene.
  bool SceneStepsFree(std::span<const dynamics::State> states, long start_steps) const;
  // The disc plus margin_m keeps off the scene's static obstacles and patch (true without a
  // scene). REQUIRES: margin_m <= StepMarginM-style bounds (Scene::StaticallyFree).
  bool SceneStaticFree(double x_m, double y_m, double margin_m = 0.0) const;
  const scene::Scene* scene() const { return scene_.get(); }

  // The planners' edge rule (DIRT's edge validator, the warm start's prefix): every step state
  // after the first free of the map with StepMarginM(robot) and within the robot's bounds, and
  // the steps free of the scene (SceneStepsFree) from start_steps on. An edge whose first state
  // does not keep the step margin (the request's start, which only has to be free, so that a
  // robot that braked next to a wall can leave; or a node reached while leaving) has its steps
  // checked exactly (PathFree, the trajectory validator's rule) until a state keeps the margin
  // again; for every other edge the rule is the per-state one, so answers are the same.
  bool EdgeFree(const dynamics::Robot& robot, std::span<const dynamics::State> states,
                long start_steps) const;
  // True iff (a) and (b) are in the same connected component of the free space for the disc
  // (always true in an obstacle-free world).
  bool SameComponent(double ax_m, double ay_m, double bx_m, double by_m) const;
  // Shortest collision-free path length for the disc centre from a to b, metres; negative when
  // none. The Euclidean distance in an obstacle-free world.
  double ShortestPathM(double ax_m, double ay_m, double bx_m, double by_m) const;

 private:
  std::shared_ptr<const bundle::Bundle> bundle_;
  std::shared_ptr<const scene::Scene> scene_;
  dynamics::Extent extent_;
  double radius_m_;
};

// A point test for the request's static obstacles and patch on the bundle's grid: true at a point
// whose cell's centre keeps less than radius + margin_m from them (Scene::StaticMask, rasterised
// once here and shared by the copies of the returned function; thread-safe). Points outside the
// grid: false (the map decides there). Empty without a bundle or a scene with static parts.
std::function<bool(double x_m, double y_m)> StaticSceneBlockedFn(const PlanWorld& world,
                                                                 double margin_m);

// The margin that makes step-endpoint checks safe: a step moves the robot at most
// robot.max_speed_mps() * step_s, so if both ends of a step have clearance radius + half of that,
// every point between them has clearance >= radius.
double StepMarginM(const dynamics::Robot& robot);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_WORLD_CHECKER_H_
