// The learned controller as an OMPL control sampler: a DirectedControlSampler (used by OMPL's
// control RRT, our `rrt_lc`) that asks the Controller for the control towards the target and
// propagates it while the motion stays valid.
//
// Ownership: the sampler keeps a shared_ptr to the (immutable) Controller and a raw pointer to the
// SpaceInformation (as every OMPL sampler does), which must outlive it. Thread-safety: like OMPL's
// samplers, one sampler instance belongs to one planner / thread (it owns its RNG); any number of
// samplers may share one Controller and one SpaceInformation.
#ifndef LCPLAN_CORE_PLAN_EXPANDERS_LEARNED_CONTROL_SAMPLER_H_
#define LCPLAN_CORE_PLAN_EXPANDERS_LEARNED_CONTROL_SAMPLER_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>

#include <ompl/control/DirectedControlSampler.h>
#include <ompl/control/SpaceInformation.h>

#include "lcplan/dynamics/dynamics.h"
#include "lcplan/learn/controller.h"

namespace lcplan::plan {

// A DirectedControlSampler on a learned Controller, for spaces made by
// dynamics::MakeSpaceInformation for controller->robot().
//
// sampleTo(control, source, dest): predicts (u, steps) = controller->Predict(source, dest) (dest's
// wheel speeds are the goal wheel speeds for second order), propagates u from source for up to
// `steps` steps with si->propagateWhileValid, writes u to `control` and the last valid state to
// `dest`, and returns the number of valid steps (0 if the first step is invalid; dest is then
// left equal to source). The `previous` control is ignored. With `random_fraction` > 0, that share
// of calls (decided by the sampler's own seeded RNG) uses a uniformly random control and duration
// instead, to keep probabilistic completeness.
class LearnedDirectedControlSampler : public ompl::control::DirectedControlSampler {
 public:
  struct Options {
    // Share of sampleTo calls that use a random control instead of the learned one, in [0, 1].
    double random_fraction = 0.0;
    // Seed of the sampler's RNG (used only when random_fraction > 0).
    uint64_t seed = 1;
  };

  // REQUIRES: si and controller non-null; controller->robot() is the robot of si's spaces.
  LearnedDirectedControlSampler(const ompl::control::SpaceInformation* si,
                                std::shared_ptr<const learn::Controller> controller,
                                const Options& options);

  unsigned int sampleTo(ompl::control::Control* control, const ompl::base::State* source,
                        ompl::base::State* dest) override;
  unsigned int sampleTo(ompl::control::Control* control, const ompl::control::Control* previous,
                        const ompl::base::State* source, ompl::base::State* dest) override;

  // Calls that used the learned control / a random control (for statistics).
  uint64_t learned_calls() const { return learned_calls_; }
  uint64_t random_calls() const { return random_calls_; }

 private:
  std::shared_ptr<const learn::Controller> controller_;
  Options options_;
  std::mt19937_64 rng_;
  uint64_t learned_calls_ = 0;
  uint64_t random_calls_ = 0;
};

// An allocator to pass to SpaceInformation::setDirectedControlSamplerAllocator. Each sampler it
// creates gets seed options.seed + k for the k-th allocation (k = 0, 1, ...; counted per
// allocator, thread-safe), so a seeded planner is deterministic.
ompl::control::DirectedControlSamplerAllocator MakeLearnedSamplerAllocator(
    std::shared_ptr<const learn::Controller> controller,
    const LearnedDirectedControlSampler::Options& options);

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_EXPANDERS_LEARNED_CONTROL_SAMPLER_H_
