// Propagation speed of both robots: 50 steps (5 s) per iteration; ns/step = time / 50.
#include <benchmark/benchmark.h>

#include "lcplan/dynamics/dynamics.h"

namespace lcplan::dynamics {
namespace {

void Propagate50(benchmark::State& state, const Robot& robot) {
  State s{1.0, 2.0, 0.3, 0.2, 0.4};
  const Control u{0.13, -0.07};
  for (auto _ : state) {
    State end = robot.Propagate(s, u, 50);
    benchmark::DoNotOptimize(end);
    s.theta = end.theta * 1e-9;  // depend on the result so nothing is hoisted
  }
  state.SetItemsProcessed(state.iterations() * 50);  // items = steps
}

void BM_PropagateFirstOrder50Steps(benchmark::State& state) {
  Propagate50(state, Robot{FirstOrderParams{}});
}
void BM_PropagateSecondOrder50Steps(benchmark::State& state) {
  Propagate50(state, Robot{SecondOrderParams{}});
}
BENCHMARK(BM_PropagateFirstOrder50Steps);
BENCHMARK(BM_PropagateSecondOrder50Steps);

}  // namespace
}  // namespace lcplan::dynamics

BENCHMARK_MAIN();
