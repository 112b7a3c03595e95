// The planner registry: every planner of ListPlanners() (plan.h) once, with its typed parameters
// (ParamField, params.h: name, type, default, OMPL range string, description, the option it sets)
// and the factory that builds it over a SpaceInformation of the world's robot, together with its
// PlannerAdapter: what Plan() needs of the planner where planners differ. ListPlanners() and
// FindPlanner() are views of this table; ValidQuery::Create (plan.h) parses a query's parameters
// against it (ParseParams) and the factories set the parsed, typed values through the fields, so
// no parameter is parsed, range-checked or named twice.
//
// Ownership: a built planner keeps a shared_ptr to `si` and to the world's controller / bundle
// pieces it needs; the SpaceInformation's DirectedControlSampler allocator is set for rrt
// (k = blossom) and rrt_lc (learned), so use one SpaceInformation per planner.
// Thread-safety: the registry is immutable (built on first use, thread-safe); planners and their
// adapters are independent objects, build one per thread / query.
#ifndef LCPLAN_CORE_PLAN_PLANNERS_H_
#define LCPLAN_CORE_PLAN_PLANNERS_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>

#include "absl/status/statusor.h"
#include "core/plan/expanders/expander.h"
#include "core/plan/params.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

class SpecGoal;

// What Plan() hands a planner for one run: the world's edge rule and where its progress goes.
// Each is called on the planning thread.
struct RunHooks {
  // Validity of an edge given its step states (the first is its start) and the steps from the
  // root to that start (Dirt::EdgeValidFn); for planners that check their edges themselves.
  std::function<bool(const std::vector<dynamics::State>& states, long start_steps)> edge_valid;
  // Every improved exact solution, as a planner that reports improvements finds it.
  std::function<void(const ompl::control::PathControl& path)> improved;
  // Every goal hit of a planner that reports no improvements (the first marks its first
  // solution).
  std::function<void()> goal_reached;
};

// One built planner and the seams where planners differ, so that Plan() treats every planner
// alike: the registry's factory makes one per plan. The adapter owns the planner (shared with
// OMPL's pointers to it).
class PlannerAdapter {
 public:
  virtual ~PlannerAdapter() = default;
  PlannerAdapter(const PlannerAdapter&) = delete;
  PlannerAdapter& operator=(const PlannerAdapter&) = delete;

  // The planner as OMPL sees it.
  const ompl::base::PlannerPtr& planner() const { return planner_; }
  // True when the goal's heuristic is to be bounded by the map's cost-to-go (dirt's
  // map_heuristic); Plan() then computes the field for the goal.
  virtual bool map_heuristic() const { return false; }
  // Connects the planner to one run on `goal`, the problem's goal (borrowed; it outlives the
  // run). Called once, before the planner's setup().
  virtual void Attach(SpecGoal* goal, RunHooks hooks) = 0;
  // Edges to grow from the start before the first iteration (a warm start's valid prefix, see
  // Dirt::SetWarmStart). REQUIRES: a timed planner (PlannerInfo::timed; ValidQuery::Create
  // refuses a warm start for the others).
  virtual void SetWarmStart(std::vector<Edge> edges);
  // Polled by the termination condition before every iteration: true (and hit_node_cap() from
  // then on) when the tree holds the query's max_tree_nodes, for a planner that does not stop at
  // the cap itself; false otherwise, without side effects.
  virtual bool AtNodeCap() { return false; }
  // Nodes in the tree at the end (REQUIRES: Attach called).
  virtual std::uint64_t tree_size() const = 0;
  // True when the last solve() stopped because the tree reached max_tree_nodes.
  virtual bool hit_node_cap() const = 0;
  // True when the planner reports every improvement through RunHooks::improved; false: it
  // reports none, and its one solution is the cost trace (Plan() adds it).
  virtual bool reports_improvements() const = 0;
  // Adds what is the planner's own to the run's statistics (DIRT: its refinement attempts).
  virtual void AddStats(PlanStats* /*stats*/) const {}

 protected:
  explicit PlannerAdapter(ompl::base::PlannerPtr planner) : planner_(std::move(planner)) {}

 private:
  const ompl::base::PlannerPtr planner_;
};

// Builds the planner of an entry with its adapter. REQUIRES: `query` validated against `world`,
// `params` parsed for that entry. FAILED_PRECONDITION when the world lacks a piece the planner
// needs.
using PlannerFactory = std::function<absl::StatusOr<std::unique_ptr<PlannerAdapter>>(
    const PlanWorld& world, const PlanQuery& query, const ParamValues& params,
    const ompl::control::SpaceInformationPtr& si)>;

struct PlannerEntry {
  PlannerInfo info;  // the listing (info.params rendered from `params`)
  // The planner's parameters, defaults filled in (each once per entry: a name declared twice
  // aborts the registry's construction).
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
// stop_at_first_solution / max_tree_nodes), with its adapter. FAILED_PRECONDITION when the world
// lacks a piece the planner needs (not possible for a query validated against `world`).
absl::StatusOr<std::unique_ptr<PlannerAdapter>> MakePlanner(
    const PlanWorld& world, const ValidQuery& query, const ompl::control::SpaceInformationPtr& si);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_PLANNERS_H_
