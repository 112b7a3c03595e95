// The learned expansion functions of DIRT (see expander.h): lc_sample and lc_ma.
//
// Ownership / thread-safety: as Expander; they share the immutable Controller (and medial data)
// of the world and hold only scratch buffers.
#ifndef LCPLAN_CORE_PLAN_EXPANDERS_LEARNED_EXPANDERS_H_
#define LCPLAN_CORE_PLAN_EXPANDERS_LEARNED_EXPANDERS_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/plan/expanders/expander.h"
#include "lcplan/learn/controller.h"
#include "lcplan/plan/plan.h"

namespace lcplan::plan {

// Every this many learned edges one is propagated to measure how close it ends to its waypoint
// (ModelHealthStats::measured): an extra propagation for 1/32 of the learned edges, a small
// share of what DIRT spends propagating and checking all of them.
inline constexpr int kModelHealthMeasureEvery = 32;

// lc_sample: each edge is the controller's control and duration towards a waypoint sampled in
// the reachable set of `from` (Controller::SampleWaypoint).
class LcSampleExpander : public Expander {
 public:
  explicit LcSampleExpander(std::shared_ptr<const learn::Controller> controller);
  ~LcSampleExpander() override;
  void Expand(const dynamics::State& from, int count, bool first, Rng& rng,
              std::vector<Edge>* out) override;
  const ModelHealthStats* health() const override { return &health_; }
  // Counts one learned edge, `p` the controller's answer for (from, waypoint), in health():
  // always its query and range check, every kModelHealthMeasureEvery-th its miss. Uses no
  // randomness, so the edges (and the plan) are those of an expander that counts nothing.
  void Count(const dynamics::State& from, const dynamics::State& waypoint,
             const learn::Prediction& p);

 private:
  std::shared_ptr<const learn::Controller> controller_;
  dynamics::Epsilon eps_;
  ModelHealthStats health_;
};

// lc_ma for `goal`: the first blossom edge (first = true) goes towards the integrated medial-axis
// waypoint of `from` with weight `medial_weight` (w of U_int, in [0, 1]; reach: the controller's
// reach_m; second order: goal wheel speeds at the top forward speed when `forward_speed`, else a
// sample of the dataset's velocity histogram; then, when `reachable` and the model has waypoint
// groups, projected onto the nearest state the robot reaches from its current wheel speeds,
// Controller::NearestReachable) and is marked exploit (DIRT tries it first and follows it
// greedily); the others and later single expansions are lc_sample; when U_int vanishes the medial
// edge is an lc_sample one. With `avoid_obstacles` and a world scene that has static obstacles or
// a patch, the medial field is computed around them (medial::PointBlockedFn); else the bundle's.
// FAILED_PRECONDITION when the world has no controller or no bundle.
absl::StatusOr<std::unique_ptr<Expander>> MakeMedialExpander(const PlanWorld& world,
                                                             const GoalSpec& goal,
                                                             double medial_weight,
                                                             bool forward_speed, bool reachable,
                                                             bool avoid_obstacles);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_EXPANDERS_LEARNED_EXPANDERS_H_
