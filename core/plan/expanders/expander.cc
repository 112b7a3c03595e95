#include "core/plan/expanders/expander.h"

namespace lcplan::plan {

Edge RandomExpander::Sample(Rng& rng) const {
  const double c = robot_.control_max();
  std::uniform_real_distribution<double> u(-c, c);
  std::uniform_int_distribution<int> steps(robot_.timing().min_steps, robot_.timing().max_steps);
  Edge e;
  e.control.left = u(rng);
  e.control.right = u(rng);
  e.steps = steps(rng);
  return e;
}

void RandomExpander::Expand(const dynamics::State& /*from*/, int count, bool /*first*/, Rng& rng,
                            std::vector<Edge>* out) {
  for (int i = 0; i < count; ++i) out->push_back(Sample(rng));
}

}  // namespace lcplan::plan
