// DIRT (Dominance-Informed Region Trees) with blossom expansion, as an OMPL planner over a
// control::SpaceInformation made by dynamics::MakeSpaceInformation. It follows the authors'
// public ML4KP implementation of DIRT, with the branch-and-bound test on the NEW
// edge end's heuristic (ML4KP-devel's fix of the public release):
//   - selection: greedy continuation from the last child if it improved on its parent's h (or
//     came from an exploit edge, see below);
//     otherwise a uniform (x, y) sample, the active nodes whose dominance-informed region (a disc
//     of radius r around the node's position) contains it, else those containing the sample's
//     nearest node, else the nearest node; uniform among them.
//   - expansion: a node's first selection generates `blossom` candidate edges (Expander, first =
//     true); later selections generate one (first = false). Candidates stay stored with the node
//     and are tried best-heuristic-first until one survives branch-and-bound (f = g + c + h(end) >
//     best cost), pruning (its region inside a better node's) and the validity check of every step.
//     Edges marked exploit (lc_ma's medial-axis edge) are tried before the others: the
//     exploitative first propagation of the blossom follows the medial axis's cost-to-go around
//     obstacles, where the Euclidean h would send the tree into dead ends.
//   - cost g = sum(steps) * step_s; h = SpecGoal::HeuristicS (admissible; with map_heuristic=1 also
//     bounded by the map's cost-to-go around obstacles; for the second-order
//     robot it counts the time to speed up, so a slow node does not dominate a fast one at the
//     same place on distance alone); f = g + h.
//   - a new best solution prunes (branch and bound) every leaf with f > best, except the best path.
//   - with retire_after_failures and world_moves (the registry's factory sets it when the world
//     has moving obstacles), a node whose expansions failed the validity check that many times in
//     a row is retired (deactivated, kept in the tree): a node that someone will walk into is
//     doomed for ever, and its region would keep being selected and keep later arrivals out.
//   - with refine_every and a refiner (core/plan/refine.h), once an exact solution exists every
//     refine_every-th iteration is a refinement attempt on it instead of an expansion: a few of
//     its edges made faster and re-shot onto their old end, the rest following earlier. An
//     accepted attempt's nodes (after the part it shares with the old path) join the tree, and it
//     is the new incumbent (branch and bound as for any).
// The problem's goal must be a SpecGoal. Solutions go to the ProblemDefinition as PathControl
// (approximate: the node closest to the goal).
//
// Parameters: DirtParams, each tunable declared once in DirtFields() (name, type, OMPL range,
// description; its default is DirtParams{}'s) and declared to OMPL from there by the constructor.
// Progress properties: "iterations INTEGER", "best cost REAL", "tree size INTEGER".
//
// Thread-safety: one solve() at a time per instance; instances are independent. Deterministic:
// the random source is seeded by the constructor's seed, and ptc is evaluated exactly once per
// iteration, so the same seed and iteration cap give the same tree and solution.
#ifndef LCPLAN_CORE_PLAN_DIRT_H_
#define LCPLAN_CORE_PLAN_DIRT_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>

#include "core/plan/expanders/expander.h"
#include "core/plan/params.h"
#include "core/plan/refine.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

struct DirtParams {
  // Edges generated at a node's first expansion, kMinBlossom..kMaxBlossom (plan.h).
  int blossom = kDefaultBlossom;
  bool use_pruning = true;          // drop/prune nodes whose region lies in a better node's
  bool add_random_control = false;  // one extra random edge per expansion batch
  // Share of a batch's edges drawn as uniform random edges instead of from the expander, each edge
  // independently, 0..1 (lc_ma's exploit edge is kept unless the whole batch turns out random).
  double random_fraction = 0.0;
  // The share once an exact solution exists (refining it); negative: random_fraction throughout.
  double refine_random_fraction = -1.0;
  bool stop_at_first_solution = false;
  // Nodes the tree may hold, 0 = no cap: at the cap solve() stops and returns its best solution
  // (hit_node_cap() then says so). The memory bound of a plan (PlanQuery::max_tree_nodes).
  std::uint64_t max_tree_nodes = 0;
  // With world_moves, a node whose expansions failed the validity check this many times in a row
  // (every edge tried in each) is retired: no longer selected, and its region no longer dominates
  // others there. Among moving obstacles a node they will run into is doomed for ever, and its
  // region keeps later arrivals there out; 0 = never.
  // 4: among people crossing (the obstacles bench, second order, 19 problems a map at 2 s),
  // dirt_ma solved 19/19 on Berlin_1_512 and Boston_1_512 instead of 15/19 and 14/19 (2 and 8: the
  // same problems, at a paired cost 1-3 % apart); it costs a static world nothing, where it is off.
  int retire_after_failures = 4;
  // The edge validator depends on the edge's time (moving obstacles): retire_after_failures
  // applies. Off in a static world, where a node's failures say nothing of its future ones.
  bool world_moves = false;
  // Once an exact solution exists, every refine_every-th iteration is a refinement attempt on it
  // (Refiner::Attempt: a few edges made faster and re-shot onto their old end) instead of an
  // expansion: at 16, one iteration in sixteen. 0 = never; needs a refiner (SetRefiner). An
  // accepted attempt adds the new path's nodes after the part it shares with the old one and
  // becomes the incumbent. 16: the obstacles bench's blocking and crossing scenes on the three
  // _1_512 maps at 2 s (bench/plan/README.md), paired cost refined / unrefined: first order dirt_ma
  // 0.94-0.98, dirt_rand 0.79-0.96; second order about even (0.95-1.01, dirt_rand 0.90-1.07), the
  // attempts taking about half of the budget (before refine_backoff); 8 was worse (dirt_rand
  // 1.36), 32 about as 16.
  int refine_every = 16;
  // 0 = off. After this many failed refinement attempts in a row the gap to the next attempt
  // doubles (up to kMaxRefineGapFactor * refine_every); an improved incumbent (refined or grown)
  // brings it back to refine_every. Time goes back to expansion while the incumbent resists: 8
  // cut refinement's share of a plan from about half to 9-15 % and, dirt_ma on the three _1_512
  // maps, 30 problems x 2 seeds (bench/plan/README.md), took the median cost over the lower bound
  // at 2 s from 1.152 to 1.135 (second order) and 1.082 to 1.076 (first order); 32 was between.
  int refine_backoff = 8;
};
// The widest gap refine_backoff opens between attempts, in units of refine_every.
inline constexpr int kMaxRefineGapFactor = 16;

// DIRT's parameters, each declared once: name, type, OMPL range and description, with the field
// of DirtParams it sets (ParamField, params.h; default DirtParams{}'s). The constructor of Dirt
// declares all() to OMPL; the registry (planners.h) lists and sets the tunable ones (blossom and
// stop_at_first_solution are the query's own fields, PlanQuery). Immutable, thread-safe.
struct DirtParamFields {
  ParamField<DirtParams> blossom;
  ParamField<DirtParams> use_pruning;
  ParamField<DirtParams> add_random_control;
  ParamField<DirtParams> random_fraction;
  ParamField<DirtParams> refine_random_fraction;
  ParamField<DirtParams> stop_at_first_solution;
  ParamField<DirtParams> retire_after_failures;
  ParamField<DirtParams> refine_every;
  ParamField<DirtParams> refine_backoff;
  std::vector<const ParamField<DirtParams>*> all() const {
    return {&blossom,
            &use_pruning,
            &add_random_control,
            &random_fraction,
            &refine_random_fraction,
            &stop_at_first_solution,
            &retire_after_failures,
            &refine_every,
            &refine_backoff};
  }
};
const DirtParamFields& DirtFields();

class Dirt : public ompl::base::Planner {
 public:
  // Called for every improved exact solution: the path, its cost (s) and the iteration.
  using ImprovementFn =
      std::function<void(const ompl::control::PathControl& path, double cost_s, std::uint64_t it)>;
  // Validity of an edge given its step states (the first is the edge's start, already valid)
  // and the number of steps from the root to that start (its time: start_steps * step_s). The
  // default checks every later state with the SpaceInformation's validity checker, and then the
  // start must pass that checker too. With a validator set, the problem's first start state is
  // taken as given (the caller checked it; the validator sees the edges from it, start_steps 0),
  // so a start closer to an obstacle than the per-state rule asks can still be left.
  using EdgeValidFn = Refiner::EdgeValidFn;

  Dirt(const ompl::control::SpaceInformationPtr& si, const dynamics::Robot& robot,
       std::unique_ptr<Expander> expander, std::uint64_t seed, const DirtParams& params = {});
  ~Dirt() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void SetImprovementCallback(ImprovementFn fn) { on_improvement_ = std::move(fn); }
  // Edges to grow from the root, in order, before the first iteration (a warm start's valid
  // prefix): each is propagated, checked with the edge validator (the chain stops at the first
  // that fails) and added as a node; a node that reaches the goal becomes the incumbent (reported
  // through the improvement callback at iteration 0), so branch and bound starts from its cost.
  // Used by the next solve() that starts a tree.
  void SetWarmStart(std::vector<Edge> edges) { warm_start_ = std::move(edges); }
  void SetEdgeValidator(EdgeValidFn fn) { edge_valid_ = std::move(fn); }
  // The expansion function this planner owns.
  const Expander& expander() const { return *expander_; }
  // The refinement attempts' steering (DirtParams::refine_every); null: none.
  void SetRefiner(std::unique_ptr<Refiner> refiner) { refiner_ = std::move(refiner); }
  // Refinement attempts made and accepted since clear(), and the cost they took off the
  // incumbents, seconds (the sum over accepted attempts of old cost - new cost), and the wall
  // time they took, seconds.
  std::uint64_t refine_attempts() const { return refine_attempts_; }
  std::uint64_t refine_accepted() const { return refine_accepted_; }
  double refine_saved_s() const { return refine_saved_s_; }
  double refine_time_s() const { return refine_time_s_; }

  const DirtParams& dirt_params() const { return params_; }
  std::uint64_t iterations() const { return iterations_; }
  std::size_t tree_size() const;
  // True when the last solve() stopped because the tree held dirt_params().max_tree_nodes nodes.
  bool hit_node_cap() const { return hit_node_cap_; }
  // Cost of the best exact solution, seconds; +inf when none.
  double best_cost_s() const;

  // Invariant checks for tests: every node's g equals its parent's g plus the edge's duration,
  // h is the heuristic of its state, the best path (if any) is intact from the root, and every
  // active node is in the neighbour structure. Returns false on the first violation.
  bool CheckInvariants() const;
  // The solution path's nodes as (g, h) pairs from the root, for admissibility checks.
  std::vector<std::pair<double, double>> BestPathCosts() const;

  // The tree (opaque; defined in dirt.cc).
  struct Impl;

 private:
  // Declares `field` of params_ as the OMPL parameter of its name, type and range.
  void DeclareToOmpl(const ParamField<DirtParams>& field);
  // Checks every step state after the first with the SpaceInformation's validity checker.
  EdgeValidFn DefaultEdgeValidator() const;
  // Adds the best exact solution (else the approximate one nearest the goal) to the problem
  // definition; the status says which (TIMEOUT: neither).
  ompl::base::PlannerStatus AddSolution(const ompl::control::SpaceInformationPtr& siC);

  std::unique_ptr<Impl> impl_;
  const ompl::control::SpaceInformation* siC_;
  dynamics::Robot robot_;
  std::unique_ptr<Expander> expander_;
  std::unique_ptr<Refiner> refiner_;
  std::uint64_t seed_;
  DirtParams params_;
  ImprovementFn on_improvement_;
  EdgeValidFn edge_valid_;
  std::vector<Edge> warm_start_;
  std::uint64_t iterations_ = 0;
  bool hit_node_cap_ = false;
  std::uint64_t refine_attempts_ = 0;
  std::uint64_t refine_accepted_ = 0;
  double refine_saved_s_ = 0.0;
  double refine_time_s_ = 0.0;
};

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_DIRT_H_
