// The service benchmarks' common part: which artifacts and planner they use (the same five flags
// in every program) and their in-process server on loopback.
//
// Thread-safety: AddTargetFlags and StartBenchServer are called once, from main's thread.
#ifndef LCPLAN_BENCH_SERVER_BENCH_SERVER_H_
#define LCPLAN_BENCH_SERVER_BENCH_SERVER_H_

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "CLI/CLI.hpp"
#include "lcplan/bundle/bundle.h"
#include "server/options.h"
#include "tests/support/loopback_server.h"

namespace lcplan::bench {

// What a benchmark serves and plans with; a program's flags derive from it and may change the
// defaults in their constructor.
struct BenchTarget {
  std::string models_dir = "models";
  std::string maps_dir = bundle::kDefaultBundleDir;
  std::string model = "second_order";
  std::string map = "Berlin_1_512";
  std::string planner = "dirt_ma";
};

// --models, --maps, --model, --map, --planner, each showing its default in --help.
inline void AddTargetFlags(CLI::App& app, BenchTarget* t) {
  app.add_option("--models", t->models_dir)->capture_default_str();
  app.add_option("--maps", t->maps_dir)->capture_default_str();
  app.add_option("--model", t->model)->capture_default_str();
  app.add_option("--map", t->map)->capture_default_str();
  app.add_option("--planner", t->planner)->capture_default_str();
}

// A loopback server for `t` taking max(2, concurrency) plans at once, request log off. On failure
// prints "<program>: <why>" to stderr and returns nullptr.
inline std::unique_ptr<server::LoopbackServer> StartBenchServer(const char* program,
                                                                const BenchTarget& t,
                                                                int concurrency) {
  server::ServerOptions options;
  options.max_inflight = std::max(2, concurrency);
  options.log_requests = false;
  auto started = server::LoopbackServer::Start({t.model, t.map, t.models_dir, t.maps_dir}, options);
  if (!started.ok()) {
    std::fprintf(stderr, "%s: %s\n", program, std::string(started.status().message()).c_str());
    return nullptr;
  }
  return *std::move(started);
}

}  // namespace lcplan::bench

#endif  // LCPLAN_BENCH_SERVER_BENCH_SERVER_H_
