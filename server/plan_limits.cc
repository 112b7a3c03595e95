#include "server/plan_limits.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace lcplan::server {

std::uint64_t MaxTreeNodes(double max_plan_memory_mb, std::string_view planner, int blossom,
                           const TreeNodeBytes& bytes) {
  if (!(max_plan_memory_mb > 0.0)) return 0;
  const bool dirt = planner.rfind("dirt_", 0) == 0 || planner.empty();  // empty: dirt_ma
  const double per_node =
      dirt ? bytes.dirt_node_bytes + bytes.dirt_bytes_per_blossom_edge *
                                         static_cast<double>(std::clamp(blossom, 1, 64) + 1)
           : bytes.ompl_node_bytes;
  const double nodes = std::floor(max_plan_memory_mb * 1024.0 * 1024.0 / per_node);
  return static_cast<std::uint64_t>(std::max(1000.0, std::min(nodes, 1e12)));
}

absl::Status CheckSamplesCanFit(const plan::PlanQuery& query, const dynamics::Robot& robot,
                                const SamplePeriod& period, const SampleLimits& limits) {
  if (!period.on()) return absl::OkStatus();
  const double distance_m =
      std::hypot(query.start.x - query.goal.x_m, query.start.y - query.goal.y_m);
  const double bound_s = std::max(0.0, distance_m - query.goal.tolerance_m) / robot.max_speed_mps();
  // Whole steps of the shortest trajectory, and SampleCount's count for it (plan.h): one sample
  // every period_steps steps from the start, plus the last state.
  const double steps = std::floor(bound_s / robot.step_s() * (1.0 - 1e-9));
  const double count = std::floor(steps / period.period_steps) + 1.0;
  if (count <= static_cast<double>(limits.max_samples)) return absl::OkStatus();
  const double shortest_s = std::ceil(steps / std::max(1, limits.max_samples - 1)) * robot.step_s();
  return absl::InvalidArgumentError(absl::StrFormat(
      "sample_period_s %g s: any trajectory to this goal lasts at least %.1f s (the straight line "
      "at top speed), which gives more than the %d samples an answer may carry; ask with "
      "sample_period_s >= %g s",
      period.period_s, bound_s, limits.max_samples, shortest_s));
}

}  // namespace lcplan::server
