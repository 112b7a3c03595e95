// Refinement of an incumbent trajectory (DIRT's refinement attempts, DirtParams::refine_every):
// a few consecutive edges are made faster and re-shot so that they still end exactly where they
// ended before, and the rest of the path follows unchanged, only earlier.
//
// A path is a start state and its edges (constant controls, whole steps). One attempt:
//   1. picks a window of `window_edges` consecutive edges (drawn in proportion to its slack: its
//      duration less its chord's at top speed, plus one step) and takes d steps
//      off it, d uniform in [1, max(1, max_cut_share * the window's steps)], each from the
//      window's longest edge;
//   2. shooting: Gauss-Newton on the window's controls (finite-difference Jacobian, a minimum-norm
//      step; a control it would push beyond its bound is held there) until the window ends where
//      it ended before (every state component within tolerance: metres, radians, m/s), or gives
//      up when an iteration does not halve the error or `newton_iterations` pass;
//   3. the path's later edges, unchanged, follow from there d steps earlier; every step of every
//      edge from the window on is checked by the edge validator at its own time, and the path is
//      cut at the first step that satisfies the goal.
// The new path replaces the old one iff the shooting converged, every edge is valid and it ends in
// the goal: it is then at least d steps shorter. A refined path is valid by the same rule as
// DIRT's edges, and (being propagated) re-propagates bit for bit like any other.
//
// Thread-safety: one Refiner per planner instance, used from its thread. Deterministic for the
// same RNG state and inputs.
#ifndef LCPLAN_CORE_PLAN_REFINE_H_
#define LCPLAN_CORE_PLAN_REFINE_H_

#include <cstddef>
#include <functional>
#include <vector>

#include "core/plan/expanders/expander.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

struct RefineOptions {
  // Edges re-shot together: 8 controls for the 3 (first order) or 5 (second order) state
  // components of the window's end. (Berlin_1_512, blocking scenes, 50,000 iterations: 2-3
  // edges converged in under 5 % of the attempts, 4 in about half.)
  int window_edges = 4;
  double max_cut_share = 0.02;  // the largest share of a window's steps one attempt takes off
  int newton_iterations = 12;
  double tolerance = 1e-6;  // per state component at the window's end
};

class Refiner {
 public:
  // Validity of an edge's step states starting `start_steps` steps after the root (as DIRT's).
  using EdgeValidFn =
      std::function<bool(const std::vector<dynamics::State>& states, long start_steps)>;

  explicit Refiner(const dynamics::Robot& robot, const RefineOptions& options = {});

  // One attempt (file comment) on the path from `start` along *edges; true when it replaced
  // *edges with a valid, shorter path into `goal`. REQUIRES: *edges is such a path.
  bool Attempt(const dynamics::State& start, const GoalSpec& goal, const EdgeValidFn& valid,
               Rng& rng, std::vector<Edge>* edges);

 private:
  // A window's first edge, drawn in proportion to the time the window could save (nodes_ set).
  std::size_t PickWindow(const std::vector<Edge>& edges, std::size_t w, Rng& rng);
  // Where `window` ends when its edges from `first` on start at starts[first].
  dynamics::State End(const std::vector<dynamics::State>& starts, const std::vector<Edge>& window,
                      std::size_t first) const;
  // Gauss-Newton on window's controls towards `target`; true when it converged.
  bool Shoot(const dynamics::State& from, const dynamics::State& target, std::vector<Edge>* window);
  // Appends `edge` from *at to *out (cut where it first satisfies the goal), moving *at and
  // *steps; false when a step is invalid. *at_goal says whether it ended in the goal.
  bool Follow(Edge edge, const GoalSpec& goal, const EdgeValidFn& valid, std::vector<Edge>* out,
              dynamics::State* at, long* steps, bool* at_goal);

  dynamics::Robot robot_;
  RefineOptions options_;
  int window_edges_;
  std::vector<dynamics::State> nodes_;   // scratch: the path's node states
  std::vector<dynamics::State> traj_;    // scratch: one edge's step states
  std::vector<double> slack_;            // scratch: each window's slack, seconds
  std::vector<dynamics::State> starts_;  // scratch: the window's edge start states
};

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_REFINE_H_
