// What one plan may take: its memory, as a cap on its tree's nodes (PlanQuery::max_tree_nodes),
// and its answer's size (the samples of PlanRequest.sample_period_s), checked before planning.
//
// A planner's memory is its tree: DIRT keeps every node with the candidate edges of its blossom
// (stored until tried), OMPL's RRT and SST a motion (state, control, nearest-neighbour entry) per
// node and SST a witness per region. The bytes per node below are measured (README "Capacity":
// the server's peak resident size against the reported tree size, on the shipped maps), so a
// cap of max_plan_memory_mb gives at most about that much per plan, whatever the planner.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_SERVER_PLAN_LIMITS_H_
#define LCPLAN_SERVER_PLAN_LIMITS_H_

#include <cstdint>
#include <string_view>

#include "absl/status/status.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"
#include "server/convert.h"

namespace lcplan::server {

// Resident bytes a tree node costs, by planner family.
struct TreeNodeBytes {
  // DIRT (dirt_rand, dirt_lc, dirt_ma): a node, plus this much per blossom edge (the candidates a
  // node stores after its first expansion; add_random_control adds one).
  double dirt_node_bytes = 320.0;
  double dirt_bytes_per_blossom_edge = 80.0;
  // OMPL's sst, rrt and rrt_lc: a motion with its state, control and nearest-neighbour entry
  // (SST: and its witness).
  double ompl_node_bytes = 700.0;
};

// The node cap of a plan of `planner` with `blossom` (1..64, the query's) so that its tree holds
// at most max_plan_memory_mb MiB; 0 (no cap) when max_plan_memory_mb <= 0. At least 1000 nodes.
std::uint64_t MaxTreeNodes(double max_plan_memory_mb, std::string_view planner, int blossom,
                           const TreeNodeBytes& bytes = {});

// Whether any answer to `query` could carry its samples: every trajectory reaching the goal
// lasts at least the straight-line bound (the distance to the goal less its tolerance at the
// robot's top speed), so when even that many seconds give more than limits.max_samples samples
// at `period`, no answer can, and the plan would only waste its budget. INVALID_ARGUMENT naming
// sample_period_s (and the shortest period that could fit) then; OK otherwise, and when the
// period is off. A plan that passes may still find only longer trajectories: SamplesToProto
// refuses those after planning.
absl::Status CheckSamplesCanFit(const plan::PlanQuery& query, const dynamics::Robot& robot,
                                const SamplePeriod& period, const SampleLimits& limits);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_PLAN_LIMITS_H_
