// The planner registry: every planner of ListPlanners() (plan.h) once, with its typed parameters
// (name, type, default, OMPL range string, description; OMPL declareParam style) and the factory
// that builds it over a SpaceInformation of the world's robot. ListPlanners() and FindPlanner()
// are views of this table; ValidQuery::Create (plan.h) parses a query's parameters against it
// (ParseParams) and the factories read the parsed, typed values, so no parameter is parsed or
// range-checked twice.
//
// Ownership: a built planner keeps a shared_ptr to `si` and to the world's controller / bundle
// pieces it needs; the SpaceInformation's DirectedControlSampler allocator is set for rrt
// (k = blossom) and rrt_lc (learned), so use one SpaceInformation per planner.
// Thread-safety: the registry is immutable (built on first use, thread-safe); planners are
// independent objects, build one per thread / query.
#ifndef LCPLAN_CORE_PLAN_PLANNERS_H_
#define LCPLAN_CORE_PLAN_PLANNERS_H_

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/control/SpaceInformation.h>

#include "absl/status/statusor.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

// One declared planner parameter.
struct ParamSpec {
  enum class Type { kBool, kInt, kDouble };
  std::string name;
  Type type = Type::kDouble;
  double default_value = 0.0;  // bool: 0 or 1
  // OMPL range string: "0,1" for bool, "lo:hi" or "lo:step:hi" otherwise; values outside
  // [lo, hi] are refused.
  std::string range;
  std::string description;
  // [lo, hi] of `range` (bool: [0, 1]).
  double lo = 0.0;
  double hi = 1.0;
};

// The DIRT parameter that bounds SpecGoal's heuristic by map::CostToGo (Plan() builds the field
// for the goal when it is set; it is a goal property, so DirtParams does not carry it).
inline constexpr std::string_view kMapHeuristicParam = "map_heuristic";

// Builds the planner of an entry. REQUIRES: `query` validated against `world`, `params` parsed
// for that entry. FAILED_PRECONDITION when the world lacks a piece the planner needs.
using PlannerFactory = std::function<absl::StatusOr<ompl::base::PlannerPtr>(
    const PlanWorld& world, const PlanQuery& query, const ParamValues& params,
    const ompl::control::SpaceInformationPtr& si)>;

struct PlannerEntry {
  PlannerInfo info;  // the listing (info.params rendered from `params`)
  std::vector<ParamSpec> params;
  PlannerFactory make;
};

// The registry, in ListPlanners() order.
const std::vector<PlannerEntry>& PlannerRegistry();
// The entry named `name`, or nullptr.
const PlannerEntry* FindPlannerEntry(std::string_view name);

// Checks `given` (name -> value as text) against the entry's parameters and fills in defaults.
// INVALID_ARGUMENT naming params[<name>] for an unknown name, a value that is not of the
// parameter's type (bool: 0, 1, true, false; int: a whole number; double: a finite number) or one
// outside its range.
absl::StatusOr<ParamValues> ParseParams(const PlannerEntry& entry,
                                        const std::map<std::string, std::string>& given);

// The planner of query.planner with query.blossom, the parsed parameters (and the seed /
// stop_at_first_solution for DIRT). FAILED_PRECONDITION when the world lacks a piece the planner
// needs (not possible for a query validated against `world`).
absl::StatusOr<ompl::base::PlannerPtr> MakePlanner(const PlanWorld& world, const ValidQuery& query,
                                                   const ompl::control::SpaceInformationPtr& si);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_PLANNERS_H_
