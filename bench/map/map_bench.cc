// Map preparation and query speed (Google Benchmark). Targets: bundle of
// Berlin_0_1024 <= 2 s; per-goal attractive field on 1024^2 <= 50 ms; U_int query <= 20 us;
// collision check of a 5 s trajectory <= 5 us.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "lcplan/bundle/bundle.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/map/cost_to_go.h"

namespace lcplan::map {
namespace {

using bundle::Bundle;

GridMap LoadMap(const std::string& name) {
  absl::StatusOr<GridMap> m =
      LoadMovingAiMap(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + name + ".map");
  if (!m.ok()) std::abort();
  return *std::move(m);
}

const std::shared_ptr<const Bundle>& Berlin1024() {
  static const std::shared_ptr<const Bundle> b = *Bundle::Build(LoadMap("Berlin_0_1024"), {});
  return b;
}

std::vector<std::pair<double, double>> FreePoints(const Bundle& b, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, b.map().width_m()), uy(0, b.map().height_m());
  const auto& sizes = b.free_space().component_sizes();
  const int32_t largest =
      static_cast<int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  std::vector<std::pair<double, double>> out;
  while (static_cast<int>(out.size()) < n) {
    const double x = ux(rng), y = uy(rng);
    if (b.free_space().LabelAt(x, y) == largest) out.push_back({x, y});
  }
  return out;
}

void BM_ParseMap1024(benchmark::State& state) {
  const std::string text =
      *ReadFileToString(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/Berlin_0_1024.map");
  for (auto _ : state) benchmark::DoNotOptimize(ParseMovingAiMap(text, "Berlin_0_1024.map"));
}
BENCHMARK(BM_ParseMap1024)->Unit(benchmark::kMillisecond);

void BM_DistanceField1024(benchmark::State& state) {
  const GridMap m = LoadMap("Berlin_0_1024");
  for (auto _ : state) benchmark::DoNotOptimize(DistanceField::Compute(m));
}
BENCHMARK(BM_DistanceField1024)->Unit(benchmark::kMillisecond);

// The whole offline build (EDT + medial axis + U_rep + free space + indices), no I/O.
void BM_BuildBundle1024(benchmark::State& state) {
  const GridMap m = LoadMap("Berlin_0_1024");
  for (auto _ : state) benchmark::DoNotOptimize(Bundle::Build(m, {}));
}
BENCHMARK(BM_BuildBundle1024)->Unit(benchmark::kMillisecond);

void BM_SaveLoadBundle1024(benchmark::State& state) {
  const std::string path = "/tmp/lcplan_bench_berlin_1024.lcmap";
  for (auto _ : state) {
    if (!Berlin1024()->Save(path).ok()) std::abort();
    benchmark::DoNotOptimize(bundle::LoadBundle(path));
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_SaveLoadBundle1024)->Unit(benchmark::kMillisecond);

// Per-goal preparation: every call misses the LRU (more goals than cache entries).
void BM_AttractivePrep1024(benchmark::State& state) {
  const Bundle& b = *Berlin1024();
  const auto goals = FreePoints(b, 64, 1);
  size_t i = 0;
  for (auto _ : state) {
    const auto& g = goals[i++ % goals.size()];
    benchmark::DoNotOptimize(b.fields().ForGoal(g.first, g.second));
  }
}
BENCHMARK(BM_AttractivePrep1024)->Unit(benchmark::kMillisecond);

void BM_IntegratedQuery1024(benchmark::State& state) {
  const Bundle& b = *Berlin1024();
  const auto g = FreePoints(b, 1, 2)[0];
  auto att = *b.fields().ForGoal(g.first, g.second);
  const auto points = FreePoints(b, 1024, 3);
  size_t i = 0;
  for (auto _ : state) {
    const auto& p = points[i++ % points.size()];
    benchmark::DoNotOptimize(att->Integrated(p.first, p.second, 0.3));
  }
}
BENCHMARK(BM_IntegratedQuery1024)->Unit(benchmark::kMicrosecond);

// The lc_ma expansion's whole query: U_int at s, the march, U_int at s'.
void BM_WaypointQuery1024(benchmark::State& state) {
  const Bundle& b = *Berlin1024();
  const auto g = FreePoints(b, 1, 2)[0];
  auto att = *b.fields().ForGoal(g.first, g.second);
  const auto points = FreePoints(b, 1024, 4);
  size_t i = 0;
  for (auto _ : state) {
    const auto& p = points[i++ % points.size()];
    benchmark::DoNotOptimize(att->Waypoint(dynamics::State{p.first, p.second, 0.0}, 3.5));
  }
}
BENCHMARK(BM_WaypointQuery1024)->Unit(benchmark::kMicrosecond);

// 5 s first-order trajectories (51 states) from random valid starts with random controls;
// about half of them collide somewhere.
void BM_TrajectoryCheck5s(benchmark::State& state) {
  const Bundle& b = *Berlin1024();
  const dynamics::Robot robot{dynamics::FirstOrderParams{}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uv(-0.7, 0.7), ut(-3.14159, 3.14159);
  std::vector<std::vector<dynamics::State>> trajectories;
  int valid = 0;
  for (const auto& p : FreePoints(b, 512, 6)) {
    std::vector<dynamics::State> states;
    robot.Propagate(dynamics::State{p.first, p.second, ut(rng)}, {uv(rng), uv(rng)}, 50, &states);
    valid += b.collision().IsTrajectoryValid(states);
    trajectories.push_back(std::move(states));
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.collision().IsTrajectoryValid(trajectories[i++ % 512]));
  }
  state.counters["valid_share"] = valid / 512.0;
}
BENCHMARK(BM_TrajectoryCheck5s)->Unit(benchmark::kMicrosecond);

void BM_ShortestPath1024(benchmark::State& state) {
  const Bundle& b = *Berlin1024();
  const auto points = FreePoints(b, 16, 7);
  size_t i = 0;
  for (auto _ : state) {
    const auto& a = points[i % 16];
    const auto& c = points[(i + 7) % 16];
    ++i;
    benchmark::DoNotOptimize(
        b.free_space().ShortestPathLengthM(a.first, a.second, c.first, c.second));
  }
}
BENCHMARK(BM_ShortestPath1024)->Unit(benchmark::kMillisecond);

// `search(field, goal x, goal y, tolerance, radius, start x, start y)` over random start / goal
// pairs of Berlin_0_1024 (the same pairs for every search).
template <typename Search>
void OverRandomPairs(benchmark::State& state, Search search) {
  const Bundle& b = *Berlin1024();
  const auto points = FreePoints(b, 16, 9);
  size_t i = 0;
  for (auto _ : state) {
    const auto& a = points[i % 16];
    const auto& c = points[(i + 5) % 16];
    ++i;
    benchmark::DoNotOptimize(search(b.distance_field(), c.first, c.second, 0.5,
                                    b.options().radius_m, a.first, a.second));
  }
}

// The per-plan cost-to-go field of DIRT's map heuristic.
void BM_CostToGo1024(benchmark::State& state) {
  OverRandomPairs(state, [](auto&&... args) { return CostToGo::Compute(args...); });
}
BENCHMARK(BM_CostToGo1024)->Unit(benchmark::kMillisecond);

// The answer's lower bound alone (every plan computes it): the same search, ending at the start.
void BM_CostToGoStartBound1024(benchmark::State& state) {
  OverRandomPairs(state, [](auto&&... args) { return CostToGo::StartLowerBoundM(args...); });
}
BENCHMARK(BM_CostToGoStartBound1024)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lcplan::map

BENCHMARK_MAIN();
