// lcplan-bench-soak: memory and accounting over a long run on one in-process server on
// 127.0.0.1. --plans short plans (--plan-budget-ms, --plan-iterations cap) and then --predicts
// Predict batches of --batch queries, each phase in --chunks chunks, closed loop with
// --concurrency calls in flight. Prints one JSON line: the resident set size (VmRSS, MB) after
// every chunk, the same after glibc's malloc_trim (memory the allocator caches but the process no
// longer uses is returned, so growth that survives a trim is real), the RSS change after the
// warm-up chunk (target within 10 %), and whether the server's counters
// (grpc_server_handled_total per method and code) add up to the calls made.
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "CLI/CLI.hpp"
#include "bench/server/bench_server.h"
#include "client/json.h"
#include "client/load.h"
#include "server/convert.h"
#include "tests/support/loopback_server.h"

namespace lcplan {
namespace {

struct Flags : bench::BenchTarget {
  Flags() { map = "Berlin_0_256"; }
  int plans = 10000;
  double plan_budget_ms = 20;
  int plan_iterations = 2000;
  int predicts = 1000;
  int batch = 4096;
  int chunks = 10;
  int concurrency = 2;
};

// VmRSS of this process, MB.
double RssMb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

struct Sample {
  std::string phase;
  uint64_t calls = 0;  // of this phase so far
  double rss_mb = 0;
  double rss_trimmed_mb = 0;
};

Sample Measure(const std::string& phase, uint64_t calls) {
  Sample s{phase, calls, RssMb(), 0};
  malloc_trim(0);
  s.rss_trimmed_mb = RssMb();
  return s;
}

int Run(const Flags& f) {
  const std::unique_ptr<server::LoopbackServer> started =
      bench::StartBenchServer("lcplan-bench-soak", f, f.concurrency);
  if (started == nullptr) return 1;
  server::LoopbackServer& s = *started;
  auto stub = s.NewStub();
  const std::vector<plan::Problem> problems = s.Problems(16, 5, 6.0);
  if (problems.empty()) return 1;
  const plan::PlanWorld world = s.World();
  std::vector<Sample> samples = {Measure("start", 0)};
  std::map<std::string, uint64_t> plan_codes, predict_codes;

  client::LoadOptions plan_load;
  plan_load.rpc = client::LoadRpc::kPlan;
  plan_load.concurrency = f.concurrency;
  plan_load.count = std::max(1, f.plans / f.chunks);
  plan_load.plan_request = [&](uint64_t i) {
    v1::PlanRequest r = s.Request(problems[i % problems.size()], f.planner, f.plan_budget_ms, i);
    r.set_max_iterations(f.plan_iterations);
    return r;
  };
  for (int c = 0; c < f.chunks; ++c) {
    const client::LoadReport r = client::RunLoad(stub.get(), plan_load);
    for (const auto& [code, n] : r.codes) plan_codes[code] += n;
    samples.push_back(Measure("plan", (c + 1) * plan_load.count));
  }

  client::LoadOptions predict_load;
  predict_load.rpc = client::LoadRpc::kPredict;
  predict_load.concurrency = f.concurrency;
  predict_load.count = std::max(1, f.predicts / f.chunks);
  for (int i = 0; i < f.batch; ++i) {
    const plan::Problem& p = problems[i % problems.size()];
    v1::PredictQuery* q = predict_load.predict.add_queries();
    server::StateToProto(p.start, world.robot, q->mutable_state());
    dynamics::State w = p.start;
    w.x += 0.5 + 0.001 * i;
    w.y += 0.25;
    server::StateToProto(w, world.robot, q->mutable_waypoint());
  }
  predict_load.predict.set_model(f.model);
  for (int c = 0; c < f.chunks; ++c) {
    const client::LoadReport r = client::RunLoad(stub.get(), predict_load);
    for (const auto& [code, n] : r.codes) predict_codes[code] += n;
    samples.push_back(Measure("predict", (c + 1) * predict_load.count));
  }

  // Accounting: every call the client made is counted once by the server, under its code.
  const server::ServiceMetrics& m = s.server().metrics();
  uint64_t client_plans = 0, client_predicts = 0, server_plans = 0, server_predicts = 0;
  for (const auto& [code, n] : plan_codes) client_plans += n;
  for (const auto& [code, n] : predict_codes) client_predicts += n;
  for (int code = 0; code < server::kNumCodes; ++code) {
    const auto c = static_cast<grpc::StatusCode>(code);
    server_plans += static_cast<uint64_t>(m.handled_count(server::Method::kPlan, c));
    server_predicts += static_cast<uint64_t>(m.handled_count(server::Method::kPredict, c));
  }
  const uint64_t server_plans_ok =
      static_cast<uint64_t>(m.handled_count(server::Method::kPlan, grpc::StatusCode::OK));
  const uint64_t client_plans_ok = plan_codes.count("OK") ? plan_codes.at("OK") : 0;

  // Warm-up: the first plan chunk; growth is measured from there to the end of each phase.
  const double warm = samples[1].rss_trimmed_mb;
  const double plan_end = samples[f.chunks].rss_trimmed_mb;
  const double end = samples.back().rss_trimmed_mb;
  client::Json json;
  json["map"] = f.map;
  json["model"] = f.model;
  json["planner"] = f.planner;
  json["plans"] = client_plans;
  json["predicts"] = client_predicts;
  json["batch"] = f.batch;
  client::Json rss = client::Json::array();
  for (const Sample& x : samples) {
    rss.push_back({{"phase", x.phase},
                   {"calls", x.calls},
                   {"rss_mb", x.rss_mb},
                   {"rss_trimmed_mb", x.rss_trimmed_mb}});
  }
  json["rss"] = std::move(rss);
  json["warm_rss_trimmed_mb"] = warm;
  json["plan_growth_after_warmup"] = warm > 0 ? plan_end / warm - 1 : 0;
  json["total_growth_after_warmup"] = warm > 0 ? end / warm - 1 : 0;
  json["target_growth"] = 0.10;
  json["counters"] = {
      {"client_plans", client_plans},
      {"server_plans", server_plans},
      {"client_plans_ok", client_plans_ok},
      {"server_plans_ok", server_plans_ok},
      {"client_predicts", client_predicts},
      {"server_predicts", server_predicts},
      {"add_up", client_plans == server_plans && client_predicts == server_predicts &&
                     client_plans_ok == server_plans_ok}};
  std::printf("%s\n", client::JsonLine(json).c_str());
  return 0;
}

}  // namespace
}  // namespace lcplan

int main(int argc, char** argv) {
  CLI::App app{"lcplan-bench-soak: RSS and counters over 10,000 plans and 1,000 Predict batches"};
  lcplan::Flags f;
  lcplan::bench::AddTargetFlags(app, &f);
  app.add_option("--plans", f.plans)->capture_default_str();
  app.add_option("--plan-budget-ms", f.plan_budget_ms)->capture_default_str();
  app.add_option("--plan-iterations", f.plan_iterations)->capture_default_str();
  app.add_option("--predicts", f.predicts)->capture_default_str();
  app.add_option("--batch", f.batch, "queries per Predict call")->capture_default_str();
  app.add_option("--chunks", f.chunks, "RSS samples per phase")->capture_default_str();
  app.add_option("--concurrency", f.concurrency)->capture_default_str();
  bool json = true;
  app.add_flag("--json", json, "accepted for symmetry: the output is always one JSON line");
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return lcplan::Run(f);
}
