// Expansion functions of DIRT: where a node's candidate edges come from. One small interface, one
// implementation per strategy, chosen by name (MakeExpander in planners.h) — never a copied
// planner.
//
//   random     uniform control in the robot's bounds, uniform whole-step duration in
//              [min_steps, max_steps]                                          -> dirt_rand
//   lc_sample  a waypoint sampled in the current state's reachable set, the learned controller's
//              control and duration towards it                                 -> dirt_lc
//   lc_ma      the first blossom edge towards the integrated medial-axis waypoint (U_int), marked
//              exploit (tried first, followed greedily), the rest as lc_sample; later single
//              expansions as lc_sample                                          -> dirt_ma
//
// Ownership / thread-safety: an Expander belongs to one planner instance (one Plan() call) and is
// used from one thread; it may keep scratch buffers. Everything it reads from the world (map,
// controller, fields) is shared and immutable. Given the same RNG state it produces the same edges.
#ifndef LCPLAN_CORE_PLAN_EXPANDERS_EXPANDER_H_
#define LCPLAN_CORE_PLAN_EXPANDERS_EXPANDER_H_

#include <random>
#include <vector>

#include "lcplan/dynamics/dynamics.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

// The planners' random source (seeded per query).
using Rng = std::mt19937_64;

// One candidate edge: a constant control applied for a whole number of steps (>= 1).
struct Edge {
  dynamics::Control control;
  int steps = 1;
  // The exploitative edge of a blossom (lc_ma's medial-axis edge): DIRT tries it before the
  // others (which it tries best heuristic first) and continues from its child greedily, so the
  // tree follows the medial axis towards the goal while the other edges explore.
  bool exploit = false;
};

class Expander {
 public:
  virtual ~Expander() = default;
  // Appends candidate edges leaving `from` to *out: `count` of them (count >= 1). `first` is true
  // for a node's first expansion (its blossom) and false for its later single expansions. Edges
  // are not collision-checked here.
  virtual void Expand(const dynamics::State& from, int count, bool first, Rng& rng,
                      std::vector<Edge>* out) = 0;
  // The health of the learned controller's edges this expander proposed since it was made
  // (lcplan/plan/plan.h ModelHealthStats); null for an expander without a learned controller.
  virtual const ModelHealthStats* health() const { return nullptr; }
};

// Uniform control within the robot's bounds and uniform whole-step duration in
// [robot.timing().min_steps, robot.timing().max_steps].
class RandomExpander : public Expander {
 public:
  explicit RandomExpander(const dynamics::Robot& robot) : robot_(robot) {}
  void Expand(const dynamics::State& from, int count, bool first, Rng& rng,
              std::vector<Edge>* out) override;
  // One random edge.
  Edge Sample(Rng& rng) const;

 private:
  dynamics::Robot robot_;
};

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_EXPANDERS_EXPANDER_H_
