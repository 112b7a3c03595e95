// Benchmarks of the learned controller: datagen (second order, >= 2,000,000 controls compared),
// inference batch 1 and batch 256 on the shipped models (models/*.lcm).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "lcplan/learn/controller.h"
#include "lcplan/train/datagen.h"

namespace lcplan::learn {
namespace {

std::shared_ptr<const Controller> Model(bool second) {
  const std::string path = std::string(LCPLAN_SOURCE_DIR) +
                           (second ? "/models/second_order.lcm" : "/models/first_order.lcm");
  auto c = Controller::Load(path);
  return c.ok() ? *c : nullptr;
}

void BM_DatagenSecondOrder(benchmark::State& state) {
  const dynamics::Robot robot{dynamics::SecondOrderParams{}};
  train::DatagenOptions o;
  o.controls = 2400000;
  o.threads = static_cast<int>(state.range(0));
  train::DatagenStats stats;
  for (auto _ : state) {
    auto d = train::GenerateDataset(robot, o, &stats);
    benchmark::DoNotOptimize(d);
  }
  state.counters["controls_compared"] = static_cast<double>(stats.controls_compared);
  state.counters["kept"] = static_cast<double>(stats.kept);
  state.counters["kept_fraction"] = stats.kept_fraction;
}
BENCHMARK(BM_DatagenSecondOrder)
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

void Inputs(const Controller& c, int n, std::vector<dynamics::State>* from,
            std::vector<dynamics::State>* to) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    dynamics::State f{10 * u(rng), 10 * u(rng), 3 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
    from->push_back(f);
    to->push_back(c.SampleWaypoint(f, rng));
  }
}

void BM_PredictBatch1(benchmark::State& state) {
  auto c = Model(state.range(0) == 2);
  if (!c) {
    state.SkipWithError("models/*.lcm missing: run `make models`");
    return;
  }
  std::vector<dynamics::State> from, to;
  Inputs(*c, 1024, &from, &to);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->Predict(from[i], to[i]));
    i = (i + 1) & 1023;
  }
}
BENCHMARK(BM_PredictBatch1)->Arg(1)->Arg(2)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_PredictBatch256(benchmark::State& state) {
  auto c = Model(state.range(0) == 2);
  if (!c) {
    state.SkipWithError("models/*.lcm missing: run `make models`");
    return;
  }
  std::vector<dynamics::State> from, to;
  Inputs(*c, 256, &from, &to);
  std::vector<Prediction> out(256);
  for (auto _ : state) {
    c->PredictBatch(from, to, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 256);
}
BENCHMARK(BM_PredictBatch256)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace lcplan::learn

BENCHMARK_MAIN();
