// lcplan-bench-server: the three service benchmarks, on an in-process server on
// 127.0.0.1 driven by the client's load generator (client/load.h). Prints one JSON line.
//
//  1. predict_vs_noop: Predict RPC throughput vs a no-op RPC (ListModels) on the same server in
//     the same run, closed loop; target ratio >= 0.8; p50/p99 of both.
//  2. plan_scaling: aggregate iterations/s of 2 concurrent 1 s plans vs one 1 s plan; target
//     >= 1.8x.
//  3. budget_overshoot: N plans with budgets uniform in [50, 1000] ms; p99 of (response time -
//     budget); target <= 20 ms.
#include <algorithm>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include <ompl/util/Console.h>

#include "CLI/CLI.hpp"
#include "bench/server/bench_server.h"
#include "client/json.h"
#include "client/load.h"
#include "client/stats.h"
#include "lcplan/stats/quantile.h"
#include "server/convert.h"
#include "tests/support/loopback_server.h"

namespace lcplan {
namespace {

struct Flags : bench::BenchTarget {
  double phase_s = 3.0;  // each throughput round
  int rounds = 3;        // alternating ListModels / Predict rounds
  int concurrency = 4;   // closed-loop calls in flight for benchmark 1
  int scaling_reps = 3;  // repetitions of benchmark 2 (median)
  int plans = 200;       // benchmark 3
  int plan_concurrency = 2;
};

// Adds the calls of `round` to `total` (rps over the summed time, latencies over all calls).
void Merge(const client::LoadReport& round, client::LoadReport* total) {
  total->records.insert(total->records.end(), round.records.begin(), round.records.end());
  total->count += round.count;
  total->elapsed_s += round.elapsed_s;
  total->rps = total->elapsed_s > 0 ? total->count / total->elapsed_s : 0.0;
  for (const auto& [code, n] : round.codes) total->codes[code] += n;
  std::vector<double> latency;
  for (const client::CallRecord& r : total->records) latency.push_back(r.latency_ms);
  total->latency_ms = client::Summarize(latency);
}

void AddSummaryFields(const std::string& prefix, const client::LoadReport& r, client::Json* json) {
  (*json)[prefix + "_rps"] = r.rps;
  (*json)[prefix + "_p50_ms"] = r.latency_ms.p50;
  (*json)[prefix + "_p99_ms"] = r.latency_ms.p99;
  (*json)[prefix + "_count"] = r.count;
  (*json)[prefix + "_errors"] = r.count - (r.codes.count("OK") ? r.codes.at("OK") : 0);
}

client::LoadReport Closed(v1::Planner::Stub* stub, client::LoadRpc rpc,
                          const v1::PredictRequest& predict, double seconds, int concurrency) {
  client::LoadOptions o;
  o.rpc = rpc;
  o.predict = predict;
  o.concurrency = concurrency;
  o.duration_s = seconds;
  return client::RunLoad(stub, o);
}

// Iterations per second of `parallel` simultaneous plans of `budget_ms`, summed.
double IterationsPerSecond(server::LoopbackServer& s,
                           const std::vector<v1::PlanRequest>& requests) {
  std::vector<v1::PlanResponse> responses(requests.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < requests.size(); ++i) {
    threads.emplace_back([&, i] {
      auto stub = s.NewStub();
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
      stub->Plan(&ctx, requests[i], &responses[i]);
    });
  }
  for (std::thread& t : threads) t.join();
  double total = 0;
  for (const v1::PlanResponse& r : responses) {
    if (r.statistics().elapsed_s() > 0)
      total += r.statistics().iterations() / r.statistics().elapsed_s();
  }
  return total;
}

int Run(const Flags& f) {
  const std::unique_ptr<server::LoopbackServer> started =
      bench::StartBenchServer("lcplan-bench-server", f, f.plan_concurrency);
  if (started == nullptr) return 1;
  server::LoopbackServer& s = *started;
  auto stub = s.NewStub();
  const std::vector<plan::Problem> problems = s.Problems(8, 42, 20.0);
  if (problems.size() < 8) {
    std::fprintf(stderr, "lcplan-bench-server: could not generate problems on %s\n", f.map.c_str());
    return 1;
  }
  const plan::PlanWorld world = s.World();

  // 1. Predict vs no-op.
  v1::PredictRequest predict;
  predict.set_model(f.model);
  v1::PredictQuery* q = predict.add_queries();
  server::StateToProto(problems[0].start, world.robot, q->mutable_state());
  dynamics::State w = problems[0].start;
  w.x += 1.0;
  w.y += 0.5;
  server::StateToProto(w, world.robot, q->mutable_waypoint());
  Closed(stub.get(), client::LoadRpc::kListModels, predict, 1.0, f.concurrency);  // warm-up
  // Alternating rounds, so that load from other processes hits both RPCs alike.
  client::LoadReport noop, pred;
  for (int round = 0; round < f.rounds; ++round) {
    Merge(Closed(stub.get(), client::LoadRpc::kListModels, predict, f.phase_s, f.concurrency),
          &noop);
    Merge(Closed(stub.get(), client::LoadRpc::kPredict, predict, f.phase_s, f.concurrency), &pred);
  }
  // In-process cost of one query (PredictBatch of 1 + propagation), for reading the ratio.
  const auto t_inference = std::chrono::steady_clock::now();
  constexpr int kInferenceReps = 20000;
  double sink = 0;
  for (int i = 0; i < kInferenceReps; ++i) {
    learn::Prediction p;
    world.controller->PredictBatch({&problems[0].start, 1}, {&w, 1}, {&p, 1});
    sink += world.robot.Propagate(problems[0].start, p.control, p.steps).x;
  }
  const double inference_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_inference)
          .count() /
      kInferenceReps;

  // 2. Plan scaling: one 1 s plan vs two copies of the same plan at once. Iterations/s depend on
  // the problem and seed (the tree's shape: 88k vs 115k it/s between two seeds of one problem),
  // so the concurrent pair repeats the very same request to compare like with like.
  std::vector<double> one, two;
  for (int rep = 0; rep < f.scaling_reps; ++rep) {
    const v1::PlanRequest a = s.Request(problems[1 + rep % 3], f.planner, 1000, 7 + rep);
    one.push_back(IterationsPerSecond(s, {a}));
    two.push_back(IterationsPerSecond(s, {a, a}));
  }
  const double one_ips = stats::Median(one), two_ips = stats::Median(two);

  // 3. Budget overshoot.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> budget(50.0, 1000.0);
  std::vector<v1::PlanRequest> requests;
  for (int i = 0; i < f.plans; ++i) {
    requests.push_back(
        s.Request(problems[i % problems.size()], f.planner, std::round(budget(rng)), 100 + i));
  }
  client::LoadOptions o;
  o.rpc = client::LoadRpc::kPlan;
  o.concurrency = f.plan_concurrency;
  o.count = requests.size();
  o.plan_request = [&requests](uint64_t i) { return requests[i]; };
  const client::LoadReport plans = client::RunLoad(stub.get(), o);
  std::vector<double> overshoot;
  uint64_t plan_errors = 0;
  for (const client::CallRecord& r : plans.records) {
    if (r.code != grpc::StatusCode::OK) ++plan_errors;
    overshoot.push_back(r.latency_ms - r.budget_ms);
  }
  const client::Summary over = client::Summarize(overshoot);

  client::Json predict_vs_noop;
  AddSummaryFields("predict", pred, &predict_vs_noop);
  AddSummaryFields("noop", noop, &predict_vs_noop);
  predict_vs_noop["ratio"] = noop.rps > 0 ? pred.rps / noop.rps : 0.0;
  predict_vs_noop["target"] = 0.8;
  predict_vs_noop["inference_us_per_query"] = inference_us;
  predict_vs_noop["checksum"] = sink;
  client::Json plan_scaling;
  plan_scaling["one_plan_iterations_per_s"] = one_ips;
  plan_scaling["two_plans_iterations_per_s"] = two_ips;
  plan_scaling["ratio"] = one_ips > 0 ? two_ips / one_ips : 0.0;
  plan_scaling["target"] = 1.8;
  client::Json budget_overshoot;
  budget_overshoot["plans"] = plans.count;
  budget_overshoot["errors"] = plan_errors;
  budget_overshoot["p50_ms"] = over.p50;
  budget_overshoot["p99_ms"] = over.p99;
  budget_overshoot["max_ms"] = over.max;
  budget_overshoot["target_p99_ms"] = 20;
  budget_overshoot["solved_share"] = plans.solved_share;
  client::Json json;
  json["map"] = f.map;
  json["model"] = f.model;
  json["planner"] = f.planner;
  json["hardware_threads"] = std::thread::hardware_concurrency();
  json["predict_vs_noop"] = std::move(predict_vs_noop);
  json["plan_scaling"] = std::move(plan_scaling);
  json["budget_overshoot"] = std::move(budget_overshoot);
  std::printf("%s\n", client::JsonLine(json).c_str());
  return 0;
}

}  // namespace
}  // namespace lcplan

int main(int argc, char** argv) {
  CLI::App app{
      "lcplan-bench-server: Predict vs no-op throughput, 2-plan scaling, budget overshoot"};
  lcplan::Flags f;
  lcplan::bench::AddTargetFlags(app, &f);
  app.add_option("--phase-s", f.phase_s, "seconds per throughput round")->capture_default_str();
  app.add_option("--rounds", f.rounds, "alternating no-op / Predict rounds")->capture_default_str();
  app.add_option("--concurrency", f.concurrency, "benchmark 1: calls in flight")
      ->capture_default_str();
  app.add_option("--scaling-reps", f.scaling_reps)->capture_default_str();
  app.add_option("--plans", f.plans, "benchmark 3: number of plans")->capture_default_str();
  app.add_option("--plan-concurrency", f.plan_concurrency)->capture_default_str();
  bool json = true;
  app.add_flag("--json", json, "accepted for symmetry: the output is always one JSON line");
  CLI11_PARSE(app, argc, argv);
  // stdout carries the one JSON line only: no OMPL info lines in between.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return lcplan::Run(f);
}
