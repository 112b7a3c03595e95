#include "lcplan/plan/problems.h"

#include <cmath>
#include <limits>
#include <random>

#include "absl/strings/str_format.h"
#include "core/plan/world_checker.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/map/free_space.h"

namespace lcplan::plan {

namespace {

// Completes a candidate problem with its bottleneck clearance and lower bound; false when start
// and goal are not connected at the effective clearance.
bool Complete(const PlanWorld& world, const WorldChecker& checker, const ProblemOptions& options,
              Problem* p) {
  p->bottleneck_clearance_m = std::numeric_limits<double>::infinity();
  if (world.bundle != nullptr) {
    const absl::StatusOr<double> b = map::BottleneckClearanceM(
        world.bundle->distance_field(), p->start.x, p->start.y, p->goal.x_m, p->goal.y_m);
    const double needed =
        checker.radius_m() + options.clearance_margin_cells * world.bundle->resolution_m();
    if (!b.ok() || *b < needed) return false;
    p->bottleneck_clearance_m = *b;
  }
  const dynamics::Robot& robot = world.robot;
  const double len = checker.ShortestPathM(p->start.x, p->start.y, p->goal.x_m, p->goal.y_m);
  if (len < 0.0) return false;
  p->shortest_path_m = len;
  p->lower_bound_s =
      std::max(0.0, map::FreeSpace::kGridPathLowerBoundFactor * len - p->goal.tolerance_m) /
      robot.max_speed_mps();
  return true;
}

}  // namespace

absl::StatusOr<std::vector<Problem>> GenerateProblems(const PlanWorld& world, int count,
                                                      std::uint64_t seed,
                                                      const ProblemOptions& options) {
  const WorldChecker checker(world);
  const dynamics::Extent& e = checker.extent();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(e.x_min_m, e.x_max_m);
  std::uniform_real_distribution<double> uy(e.y_min_m, e.y_max_m);
  std::uniform_real_distribution<double> ua(-M_PI, M_PI);
  const double margin = StepMarginM(world.robot);
  std::vector<Problem> out;
  for (int tries = 0; tries < options.max_tries && static_cast<int>(out.size()) < count; ++tries) {
    Problem p;
    p.start.x = ux(rng);
    p.start.y = uy(rng);
    p.start.theta = ua(rng);
    p.goal.x_m = ux(rng);
    p.goal.y_m = uy(rng);
    p.goal.tolerance_m = options.goal_tolerance_m;
    if (std::hypot(p.goal.x_m - p.start.x, p.goal.y_m - p.start.y) < options.min_separation_m) {
      continue;
    }
    if (!checker.DiscFree(p.start.x, p.start.y, margin) ||
        !checker.DiscFree(p.goal.x_m, p.goal.y_m)) {
      continue;
    }
    if (!checker.SameComponent(p.start.x, p.start.y, p.goal.x_m, p.goal.y_m)) continue;
    if (!Complete(world, checker, options, &p)) continue;
    p.index = static_cast<int>(out.size());
    out.push_back(p);
  }
  if (static_cast<int>(out.size()) < count) {
    return absl::NotFoundError(absl::StrFormat(
        "GenerateProblems: only %d of %d problems with min_separation_m %g after %d tries",
        out.size(), count, options.min_separation_m, options.max_tries));
  }
  return out;
}

absl::StatusOr<std::vector<Problem>> ProblemsFromScenarios(
    const PlanWorld& world, const std::vector<map::ScenarioEntry>& entries, int count,
    const ProblemOptions& options) {
  const WorldChecker checker(world);
  const double margin = StepMarginM(world.robot);
  std::vector<Problem> out;
  for (const map::ScenarioEntry& s : entries) {
    if (static_cast<int>(out.size()) >= count) break;
    Problem p;
    p.start.x = s.start_x_m;
    p.start.y = s.start_y_m;
    p.start.theta = std::atan2(s.goal_y_m - s.start_y_m, s.goal_x_m - s.start_x_m);
    p.goal.x_m = s.goal_x_m;
    p.goal.y_m = s.goal_y_m;
    p.goal.tolerance_m = options.goal_tolerance_m;
    if (std::hypot(p.goal.x_m - p.start.x, p.goal.y_m - p.start.y) < options.min_separation_m) {
      continue;
    }
    if (!checker.DiscFree(p.start.x, p.start.y, margin) ||
        !checker.DiscFree(p.goal.x_m, p.goal.y_m) ||
        !checker.SameComponent(p.start.x, p.start.y, p.goal.x_m, p.goal.y_m) ||
        !Complete(world, checker, options, &p)) {
      continue;
    }
    p.index = static_cast<int>(out.size());
    out.push_back(p);
  }
  if (out.empty()) {
    return absl::NotFoundError(
        absl::StrFormat("ProblemsFromScenarios: none of %d entries is valid and >= %g m apart",
                        entries.size(), options.min_separation_m));
  }
  return out;
}

}  // namespace lcplan::plan
