// Time sampling of a trajectory (lcplan/plan/plan.h: SampleCount, SampleTrajectory).
#include <cstdint>
#include <vector>

#include "lcplan/plan/plan.h"

namespace lcplan::plan {
namespace {

std::int64_t TotalSteps(const Trajectory& trajectory) {
  std::int64_t total = 0;
  for (int s : trajectory.steps) total += s;
  return total;
}

}  // namespace

std::size_t SampleCount(const Trajectory& trajectory, int period_steps) {
  if (trajectory.empty() || period_steps < 1) return 0;
  const std::int64_t total = TotalSteps(trajectory);
  return static_cast<std::size_t>(total / period_steps + 1 + (total % period_steps != 0 ? 1 : 0));
}

std::vector<TimedState> SampleTrajectory(const Trajectory& trajectory, const dynamics::Robot& robot,
                                         double period_s, int period_steps) {
  std::vector<TimedState> samples;
  if (trajectory.empty() || period_steps < 1) return samples;
  samples.reserve(SampleCount(trajectory, period_steps));
  std::vector<dynamics::State> segment;  // the step states of one control, start included
  std::int64_t done = 0;                 // steps before the current segment
  std::int64_t k = 0;                    // index of the next sample
  for (std::size_t i = 0; i < trajectory.controls.size(); ++i) {
    const int steps = trajectory.steps[i];
    robot.Propagate(trajectory.states[i], trajectory.controls[i], steps, &segment);
    // Samples whose step falls in [done, done + steps); the segment's end is the next one's start.
    for (; k * period_steps < done + steps; ++k) {
      samples.push_back({static_cast<double>(k) * period_s, segment[k * period_steps - done]});
    }
    done += steps;
  }
  // The end: a regular sample when the total is a multiple of the period, else one more.
  const dynamics::State& last = trajectory.states.back();
  if (k * period_steps == done) {
    samples.push_back({static_cast<double>(k) * period_s, last});
  } else {
    samples.push_back({trajectory.cost_s(), last});
  }
  return samples;
}

}  // namespace lcplan::plan
