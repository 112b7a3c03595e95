#include "core/plan/world_checker.h"

#include <algorithm>
#include <cmath>

#include "lcplan/bundle/bundle.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {

// The design default footprint when neither the world nor a bundle gives one, metres.
constexpr double kDefaultRadiusM = 0.3;

double StepMarginM(const dynamics::Robot& robot) {
  return 0.5 * robot.max_speed_mps() * robot.step_s();
}

std::function<bool(double, double)> StaticSceneBlockedFn(const PlanWorld& world, double margin_m) {
  if (world.bundle == nullptr || world.scene == nullptr || !world.scene->has_static()) return {};
  const map::GridFrame frame = world.bundle->map().frame();
  auto mask = std::make_shared<const std::vector<std::uint8_t>>(
      world.scene->StaticMask(frame.min_x_m(), frame.min_y_m(), frame.resolution_m(), frame.width(),
                              frame.height(), margin_m));
  return [frame, mask](double x_m, double y_m) {
    int c = 0, r = 0;
    return frame.WorldToCell(x_m, y_m, &c, &r) &&
           (*mask)[static_cast<std::size_t>(r) * frame.width() + c] != 0;
  };
}

WorldChecker::WorldChecker(const PlanWorld& world) : bundle_(world.bundle), scene_(world.scene) {
  if (bundle_ != nullptr) {
    radius_m_ = bundle_->radius_m();
    const map::GridFrame& f = bundle_->map().frame();
    extent_ = {f.min_x_m(), f.max_x_m(), f.min_y_m(), f.max_y_m()};
  } else {
    radius_m_ = world.radius_m > 0.0 ? world.radius_m : kDefaultRadiusM;
    extent_ = {0.0, world.free_width_m, 0.0, world.free_height_m};
  }
}

bool WorldChecker::InMap(double x_m, double y_m) const {
  return x_m >= extent_.x_min_m && x_m < extent_.x_max_m && y_m >= extent_.y_min_m &&
         y_m < extent_.y_max_m;
}

double WorldChecker::ClearanceM(double x_m, double y_m) const {
  if (!InMap(x_m, y_m)) return 0.0;
  if (bundle_ != nullptr) {
    return std::max(0.0, bundle_->collision().ClearanceLowerBound(x_m, y_m));
  }
  return std::min(
      {x_m - extent_.x_min_m, extent_.x_max_m - x_m, y_m - extent_.y_min_m, extent_.y_max_m - y_m});
}

bool WorldChecker::DiscFree(double x_m, double y_m, double margin_m) const {
  if (!InMap(x_m, y_m)) return false;
  if (bundle_ != nullptr) {
    return bundle_->collision().ClearanceLowerBound(x_m, y_m) >= radius_m_ + margin_m;
  }
  return ClearanceM(x_m, y_m) >= radius_m_ + margin_m;
}

bool WorldChecker::StateFree(const dynamics::Robot& robot, const dynamics::State& s,
                             double margin_m) const {
  return robot.IsValidState(s) && DiscFree(s.x, s.y, margin_m);
}

bool WorldChecker::PathFree(const std::vector<dynamics::State>& states) const {
  if (bundle_ != nullptr) return bundle_->collision().IsTrajectoryValid(states);
  // Obstacle-free world: the border is convex, so the polyline's vertices decide.
  return std::all_of(states.begin(), states.end(),
                     [this](const dynamics::State& s) { return DiscFree(s.x, s.y); });
}

bool WorldChecker::SceneStepsFree(std::span<const dynamics::State> states, long start_steps) const {
  return scene_ == nullptr || scene_->PathFree(states, start_steps);
}

bool WorldChecker::SceneStaticFree(double x_m, double y_m, double margin_m) const {
  return scene_ == nullptr || scene_->StaticallyFree(x_m, y_m, margin_m);
}

bool WorldChecker::EdgeFree(const dynamics::Robot& robot, std::span<const dynamics::State> states,
                            long start_steps) const {
  const double margin_m = StepMarginM(robot);
  // Leaving: the edge starts closer to the map than the margin (the start, or a node reached
  // while leaving it); its steps are checked exactly until a state keeps the margin again.
  bool leaving = !states.empty() && !DiscFree(states[0].x, states[0].y, margin_m);
  std::vector<dynamics::State> step;  // allocated only while leaving (the hot path stays free)
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (!leaving) {
      if (!StateFree(robot, states[i], margin_m)) return false;
      continue;
    }
    step.assign({states[i - 1], states[i]});
    if (!robot.IsValidState(states[i]) || !PathFree(step)) return false;
    leaving = !DiscFree(states[i].x, states[i].y, margin_m);
  }
  return SceneStepsFree(states, start_steps);
}

bool WorldChecker::SameComponent(double ax_m, double ay_m, double bx_m, double by_m) const {
  if (bundle_ != nullptr) return bundle_->free_space().SameComponent(ax_m, ay_m, bx_m, by_m);
  return DiscFree(ax_m, ay_m) && DiscFree(bx_m, by_m);
}

double WorldChecker::ShortestPathM(double ax_m, double ay_m, double bx_m, double by_m) const {
  if (bundle_ != nullptr) {
    absl::StatusOr<double> len = bundle_->free_space().ShortestPathLengthM(ax_m, ay_m, bx_m, by_m);
    return len.ok() ? *len : -1.0;
  }
  if (!SameComponent(ax_m, ay_m, bx_m, by_m)) return -1.0;
  return std::hypot(bx_m - ax_m, by_m - ay_m);
}

}  // namespace lcplan::plan
