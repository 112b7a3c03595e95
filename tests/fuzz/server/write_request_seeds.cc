// Writes the request-path fuzzer's seed corpus: one valid Plan request per planner and robot on
// the small bundled map, one PlanStream request and one Predict request per robot.
//   build/tests/fuzz-write-request-seeds tests/fuzz/corpus/lcplan-fuzz-request-path
// (run from the repository root after `make build`; the files are committed).
#include <cstdio>
#include <fstream>
#include <string>

#include "server/convert.h"
#include "tests/fuzz/server/request_path.h"
#include "tests/support/loopback_server.h"

namespace lcplan::fuzz {
namespace {

void Write(const std::string& dir, const std::string& name, const std::string& bytes) {
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out << bytes;
}

int Main(const std::string& dir) {
  for (const char* model : {"first_order", "second_order"}) {
    server::ArtifactChoice a = server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR);
    a.model = model;
    server::ServerOptions options;
    options.log_requests = false;
    auto s = server::LoopbackServer::Start(a, options);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", std::string(s.status().message()).c_str());
      return 1;
    }
    const std::vector<plan::Problem> problems = (*s)->Problems(1, 3, 6.0);
    if (problems.empty()) return 1;
    for (const char* planner : {"dirt_rand", "dirt_lc", "dirt_ma", "rrt_lc", "sst", "rrt"}) {
      v1::PlanRequest r = (*s)->Request(problems[0], planner, kMaxBudgetMs, 1);
      r.set_request_id(std::string("seed-") + model + "-" + planner);
      r.set_max_iterations(kMaxIterations);
      Write(dir, std::string("plan-") + model + "-" + planner, EncodeInput(Rpc::kPlan, r));
      if (std::string(planner) == "dirt_ma") {
        r.set_blossom(4);
        (*r.mutable_planner_params())["add_random_control"] = "1";
        Write(dir, std::string("stream-") + model, EncodeInput(Rpc::kPlanStream, r));
      }
    }
    v1::PredictRequest p;
    p.set_model(model);
    const dynamics::Robot& robot = (*s)->World().robot;
    dynamics::State w = problems[0].start;
    w.x += 1.0;
    w.y += 0.5;
    v1::PredictQuery* q = p.add_queries();
    server::StateToProto(problems[0].start, robot, q->mutable_state());
    server::StateToProto(w, robot, q->mutable_waypoint());
    Write(dir, std::string("predict-") + model, EncodeInput(Rpc::kPredict, p));
  }
  return 0;
}

}  // namespace
}  // namespace lcplan::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  return lcplan::fuzz::Main(argv[1]);
}
