// lcplan-bench-deadline: the deadline contract. Plans whose budget (60 s, the server maximum) is
// longer than the client's deadline must be answered OK before that deadline, at every deadline
// length. For each deadline in --deadlines-ms it sends max(2, min(--max-calls (default 40),
// --seconds-per-deadline / deadline)) plans to an in-process server on 127.0.0.1, --concurrency at
// a time, once with the machine otherwise idle and once with --busy-threads threads spinning (both
// cores busy). Prints one JSON line: per condition and deadline the calls, OK answers, misses (not
// OK, or the answer after the deadline), p50/p99/max of (answer time - deadline) (negative: early),
// the largest amount by which the server's view of the deadline exceeded the client's (derived from
// the effective budget; TimeoutRoundingMs in server/budget.h is what the server allows for it;
// the server also keeps back its recent lateness, which this derivation cannot see, so on a busy
// machine it reads low by up to that much) and p99 of the time from the planner's stop to the
// answer.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <ompl/util/Console.h>

#include "CLI/CLI.hpp"
#include "bench/server/bench_server.h"
#include "client/json.h"
#include "client/requests.h"
#include "client/stats.h"
#include "server/budget.h"
#include "tests/support/loopback_server.h"

namespace lcplan {
namespace {

using Clock = std::chrono::steady_clock;

struct Flags : bench::BenchTarget {
  std::vector<double> deadlines_ms = {50, 100, 300, 1005, 2000, 2345, 5000, 10050, 30000, 60000};
  double seconds_per_deadline = 20.0;  // calls per deadline ~ this / deadline, in [2, max_calls]
  int max_calls = 40;                  // most calls per deadline
  int concurrency = 2;
  int busy_threads = 2;
  std::vector<std::string> conditions = {"idle", "busy"};
};

struct Call {
  double deadline_ms = 0;
  v1::PlanRequest request;
  bool ok = false;
  std::string status;  // "OK" or "CODE: message"
  double answer_minus_deadline_ms = 0;
  double server_view_late_ms = 0;  // server's time left on arrival - the client's
  double after_plan_ms = 0;        // answer time - planner elapsed time
};

int CallsFor(double deadline_ms, double seconds_per_deadline, int max_calls) {
  return std::clamp(static_cast<int>(seconds_per_deadline * 1e3 / deadline_ms), 2,
                    std::max(2, max_calls));
}

void RunCall(v1::Planner::Stub* stub, const server::ServerOptions& options, Call* c) {
  grpc::ClientContext ctx;
  const auto sent_wall = std::chrono::system_clock::now();
  const Clock::time_point sent = Clock::now();
  ctx.set_deadline(sent_wall +
                   std::chrono::microseconds(static_cast<int64_t>(c->deadline_ms * 1e3)));
  v1::PlanResponse response;
  const grpc::Status status = stub->Plan(&ctx, c->request, &response);
  const double answer_ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
  c->answer_minus_deadline_ms = answer_ms - c->deadline_ms;
  c->ok = status.ok() && answer_ms < c->deadline_ms;
  c->status = status.ok() ? "OK" : client::StatusLine(status);
  if (!status.ok()) return;
  // effective = left - margin - TimeoutRoundingMs(left): recover `left`, the server's view.
  const double effective = response.statistics().effective_budget_ms();
  const double kept = effective + options.deadline_margin_ms;
  double left = kept / (1.0 - options.deadline_margin_fraction);
  left += server::TimeoutRoundingMs(left + server::TimeoutRoundingMs(left));
  c->server_view_late_ms = left - c->deadline_ms;
  c->after_plan_ms = answer_ms - response.statistics().elapsed_s() * 1e3;
}

// Runs `calls` (longest first, so the long ones overlap) on `concurrency` threads.
void RunAll(server::LoopbackServer& s, const server::ServerOptions& options,
            std::vector<Call>* calls, int concurrency) {
  std::sort(calls->begin(), calls->end(),
            [](const Call& a, const Call& b) { return a.deadline_ms > b.deadline_ms; });
  std::atomic<size_t> next{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < concurrency; ++t) {
    threads.emplace_back([&] {
      auto stub = s.NewStub();
      for (size_t i = next++; i < calls->size(); i = next++)
        RunCall(stub.get(), options, &(*calls)[i]);
    });
  }
  for (std::thread& t : threads) t.join();
}

client::Json Report(const std::vector<Call>& calls) {
  std::map<double, std::vector<const Call*>> by_deadline;
  for (const Call& c : calls) by_deadline[c.deadline_ms].push_back(&c);
  std::vector<double> all;
  uint64_t misses = 0;
  client::Json groups = client::Json::array();
  for (const auto& [deadline, group] : by_deadline) {
    std::vector<double> over, after;
    std::map<std::string, uint64_t> statuses;
    uint64_t ok = 0;
    double late_max = -1e9;
    for (const Call* c : group) {
      over.push_back(c->answer_minus_deadline_ms);
      ++statuses[c->status];
      all.push_back(c->answer_minus_deadline_ms);
      if (c->ok) {
        ++ok;
        after.push_back(c->after_plan_ms);
        late_max = std::max(late_max, c->server_view_late_ms);
      }
    }
    misses += group.size() - ok;
    const client::Summary o = client::Summarize(over), a = client::Summarize(after);
    client::Json g;
    g["deadline_ms"] = deadline;
    g["calls"] = group.size();
    g["ok"] = ok;
    g["misses"] = group.size() - ok;
    g["answer_minus_deadline_p50_ms"] = o.p50;
    g["answer_minus_deadline_p99_ms"] = o.p99;
    g["answer_minus_deadline_max_ms"] = o.max;
    g["server_view_late_max_ms"] = ok > 0 ? late_max : 0;
    g["after_plan_p99_ms"] = a.p99;
    g["statuses"] = statuses;
    groups.push_back(std::move(g));
  }
  client::Json out;
  out["by_deadline"] = std::move(groups);
  const client::Summary s = client::Summarize(all);
  out["calls"] = calls.size();
  out["misses"] = misses;
  out["ok_share"] = calls.empty() ? 0 : 1.0 - double(misses) / calls.size();
  out["answer_minus_deadline_p50_ms"] = s.p50;
  out["answer_minus_deadline_p99_ms"] = s.p99;
  out["target_ok_share"] = 0.99;
  return out;
}

// Spins `threads` threads until destroyed: keeps every core busy.
class BusyCores {
 public:
  explicit BusyCores(int threads) {
    for (int i = 0; i < threads; ++i) {
      threads_.emplace_back([this] {
        volatile double x = 1.0;
        while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
      });
    }
  }
  ~BusyCores() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

int Run(const Flags& f) {
  // The server runs with the default deadline margins and budget cap; the report states them.
  const server::ServerOptions options;
  const std::unique_ptr<server::LoopbackServer> started =
      bench::StartBenchServer("lcplan-bench-deadline", f, f.concurrency);
  if (started == nullptr) return 1;
  server::LoopbackServer& s = *started;
  const std::vector<plan::Problem> problems = s.Problems(8, 42, 20.0);
  if (problems.empty()) {
    std::fprintf(stderr, "lcplan-bench-deadline: no problems on %s\n", f.map.c_str());
    return 1;
  }
  client::Json json;
  json["map"] = f.map;
  json["model"] = f.model;
  json["planner"] = f.planner;
  json["hardware_threads"] = std::thread::hardware_concurrency();
  json["concurrency"] = f.concurrency;
  json["budget_ms"] = options.max_budget_ms;
  json["deadline_margin_ms"] = options.deadline_margin_ms;
  json["deadline_margin_fraction"] = options.deadline_margin_fraction;
  for (const std::string& condition : f.conditions) {
    std::vector<Call> calls;
    for (double d : f.deadlines_ms) {
      for (int i = 0; i < CallsFor(d, f.seconds_per_deadline, f.max_calls); ++i) {
        Call c;
        c.deadline_ms = d;
        c.request = s.Request(problems[calls.size() % problems.size()], f.planner,
                              options.max_budget_ms, 1000 + calls.size());
        calls.push_back(std::move(c));
      }
    }
    {
      BusyCores busy(condition == "busy" ? f.busy_threads : 0);
      RunAll(s, options, &calls, f.concurrency);
    }
    json[condition] = Report(calls);
  }
  std::printf("%s\n", client::JsonLine(json).c_str());
  return 0;
}

}  // namespace
}  // namespace lcplan

int main(int argc, char** argv) {
  CLI::App app{"lcplan-bench-deadline: plans answered before client deadlines of 50 ms to 60 s"};
  lcplan::Flags f;
  lcplan::bench::AddTargetFlags(app, &f);
  app.add_option("--deadlines-ms", f.deadlines_ms)->delimiter(',')->capture_default_str();
  app.add_option("--seconds-per-deadline", f.seconds_per_deadline,
                 "calls per deadline = this / deadline, clamped to [2, --max-calls]")
      ->capture_default_str();
  app.add_option("--max-calls", f.max_calls, "most calls per deadline")->capture_default_str();
  app.add_option("--concurrency", f.concurrency)->capture_default_str();
  app.add_option("--busy-threads", f.busy_threads)->capture_default_str();
  app.add_option("--conditions", f.conditions, "idle and/or busy")
      ->delimiter(',')
      ->capture_default_str();
  bool json = true;
  app.add_flag("--json", json, "accepted for symmetry: the output is always one JSON line");
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return lcplan::Run(f);
}
