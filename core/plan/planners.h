// The planner factory: a planner by name + parameters over a SpaceInformation of the world's robot
// (used by Plan(), the bench program and the experiments).
//
// Names and parameters as ListPlanners() (plan.h). Parameters are applied through OMPL's
// ParamSet (declareParam), so they can be listed and set like any OMPL planner's.
//
// Ownership: the returned planner keeps a shared_ptr to `si` and to the world's controller /
// bundle pieces it needs; the SpaceInformation's DirectedControlSampler allocator is set for rrt
// (k = blossom) and rrt_lc (learned), so use one SpaceInformation per planner.
// Thread-safety: planners are independent objects; build one per thread / query.
#ifndef LCPLAN_CORE_PLAN_PLANNERS_H_
#define LCPLAN_CORE_PLAN_PLANNERS_H_

#include <memory>
#include <string>

#include <ompl/base/Planner.h>
#include <ompl/control/SpaceInformation.h>

#include "absl/status/statusor.h"
#include "core/plan/expanders/expander.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

// The expansion function `name` ("random", "lc_sample", "lc_ma") for `world` and `goal`.
// FAILED_PRECONDITION when it needs a controller (or medial axis) the world lacks;
// INVALID_ARGUMENT for an unknown name.
absl::StatusOr<std::unique_ptr<Expander>> MakeExpander(const std::string& name,
                                                       const PlanWorld& world, const GoalSpec& goal,
                                                       const PlanQuery& query);

// The planner of query.planner with query.blossom, query.params (and the seed /
// stop_at_first_solution for DIRT). REQUIRES: ValidateQuery(world, query).ok(); errors as
// ValidateQuery otherwise.
absl::StatusOr<ompl::base::PlannerPtr> MakePlanner(const PlanWorld& world, const PlanQuery& query,
                                                   const ompl::control::SpaceInformationPtr& si);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_PLANNERS_H_
