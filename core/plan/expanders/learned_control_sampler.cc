#include "core/plan/expanders/learned_control_sampler.h"

#include <utility>

#include "lcplan/dynamics/ompl_space.h"
#include "lcplan/learn/random.h"

namespace lcplan::plan {

using learn::UniformIn;
using learn::UniformUnit;

LearnedDirectedControlSampler::LearnedDirectedControlSampler(
    const ompl::control::SpaceInformation* si, std::shared_ptr<const learn::Controller> controller,
    const Options& options)
    : ompl::control::DirectedControlSampler(si),
      controller_(std::move(controller)),
      options_(options),
      rng_(options.seed) {}

unsigned int LearnedDirectedControlSampler::sampleTo(ompl::control::Control* control,
                                                     const ompl::base::State* source,
                                                     ompl::base::State* dest) {
  const dynamics::Robot& robot = controller_->robot();
  learn::Prediction p;
  if (options_.random_fraction > 0.0 && UniformUnit(rng_) < options_.random_fraction) {
    const double m = robot.control_max();
    p.control = {UniformIn(rng_, -m, m), UniformIn(rng_, -m, m)};
    const int span = controller_->max_steps() - controller_->min_steps() + 1;
    p.steps = controller_->min_steps() + static_cast<int>(UniformUnit(rng_) * span);
    ++random_calls_;
  } else {
    p = controller_->Predict(dynamics::FromOmpl(robot, source), dynamics::FromOmpl(robot, dest));
    ++learned_calls_;
  }
  dynamics::ToOmpl(p.control, control);
  const unsigned int steps = si_->propagateWhileValid(source, control, p.steps, dest);
  if (steps == 0) si_->copyState(dest, source);
  return steps;
}

unsigned int LearnedDirectedControlSampler::sampleTo(ompl::control::Control* control,
                                                     const ompl::control::Control* /*previous*/,
                                                     const ompl::base::State* source,
                                                     ompl::base::State* dest) {
  return sampleTo(control, source, dest);
}

ompl::control::DirectedControlSamplerAllocator MakeLearnedSamplerAllocator(
    std::shared_ptr<const learn::Controller> controller,
    const LearnedDirectedControlSampler::Options& options) {
  auto counter = std::make_shared<std::atomic<uint64_t>>(0);
  return [controller = std::move(controller), options,
          counter](const ompl::control::SpaceInformation* si) {
    LearnedDirectedControlSampler::Options o = options;
    o.seed = options.seed + counter->fetch_add(1);
    return std::make_shared<LearnedDirectedControlSampler>(si, controller, o);
  };
}

}  // namespace lcplan::plan
