// A brute-force space-time check of a trajectory against a world's request scene, for tests and
// benchmarks: the smallest clearance (scene::Scene::ClearanceM: every obstacle and the patch, no
// index) of the robot's centre along the trajectory, interpolated linearly between consecutive
// step states at 1/50 of a step, each point at its own time. The chord of a step leaves the
// robot's arc by at most (0.07 m)^2 * 2.3 rad/m / 8 < 2 mm, so compare with radius - 2 mm.
// REQUIRES: world.scene non-null; `t` made with world.robot. Header only; links lcplan_plan.
#ifndef LCPLAN_TESTS_SUPPORT_SCENE_CLEARANCE_H_
#define LCPLAN_TESTS_SUPPORT_SCENE_CLEARANCE_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "lcplan/plan/plan.h"
#include "lcplan/scene/scene.h"

namespace lcplan::testing {

inline double SmallestSceneClearanceM(const plan::PlanWorld& world, const plan::Trajectory& t) {
  double best = INFINITY;
  long before = 0;
  for (std::size_t i = 0; i < t.controls.size(); ++i) {
    std::vector<dynamics::State> s;
    world.robot.Propagate(t.states[i], t.controls[i], t.steps[i], &s);
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
      for (int f = 0; f <= 50; ++f) {
        const double u = f / 50.0;
        const double x = s[k].x + u * (s[k + 1].x - s[k].x);
        const double y = s[k].y + u * (s[k + 1].y - s[k].y);
        const double time_s = (before + static_cast<long>(k) + u) * t.step_s;
        best = std::min(best, world.scene->ClearanceM(x, y, time_s));
      }
    }
    before += t.steps[i];
  }
  return best;
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_SCENE_CLEARANCE_H_
