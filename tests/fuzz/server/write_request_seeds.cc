// Writes the request-path fuzzer's seed corpus: one valid Plan request per planner and robot on
// the small bundled map, one PlanStream request and one Predict request per robot, and one Plan
// request per robot with request obstacles of every kind (disc, polygon; static, velocity, timed
// path) and an occupancy patch.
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

// Obstacles of every kind near the problem's straight line, and a small occupancy patch.
void AddObstacles(const plan::Problem& p, v1::PlanRequest* r) {
  const double mx = 0.5 * (p.start.x + p.goal.x_m), my = 0.5 * (p.start.y + p.goal.y_m);
  v1::Obstacle* disc = r->add_obstacles();
  disc->set_id("parked_car");
  disc->mutable_disc()->set_x_m(mx + 2.0);
  disc->mutable_disc()->set_y_m(my + 2.0);
  disc->mutable_disc()->set_radius_m(0.8);
  v1::Obstacle* box = r->add_obstacles();
  box->set_id("road_works");
  for (auto [dx, dy] : {std::pair{-3.0, -3.0}, {-2.0, -3.0}, {-2.0, -2.0}, {-3.0, -2.0}}) {
    v1::Point2* v = box->mutable_polygon()->add_vertices();
    v->set_x_m(mx + dx);
    v->set_y_m(my + dy);
  }
  v1::Obstacle* walker = r->add_obstacles();
  walker->set_id("walker");
  walker->mutable_disc()->set_x_m(mx);
  walker->mutable_disc()->set_y_m(my - 4.0);
  walker->mutable_disc()->set_radius_m(0.3);
  walker->mutable_velocity()->set_vy_mps(1.2);
  v1::Obstacle* runner = r->add_obstacles();
  runner->set_id("runner");
  runner->mutable_disc()->set_x_m(mx - 4.0);
  runner->mutable_disc()->set_y_m(my);
  runner->mutable_disc()->set_radius_m(0.3);
  for (int k = 0; k < 3; ++k) {
    v1::TimedPoint* q = runner->mutable_path()->add_points();
    q->set_t_s(2.0 * k);
    q->set_x_m(mx - 4.0 + 3.0 * k);
    q->set_y_m(my + (k == 1 ? 1.0 : 0.0));
  }
  r->set_safety_margin_m(0.1);
  v1::OccupancyGrid* g = r->mutable_occupancy();
  g->set_origin_x_m(mx + 3.0);
  g->set_origin_y_m(my - 3.0);
  g->set_resolution_m(0.1);
  g->set_width(8);
  g->set_height(8);
  std::string cells(64, '\0');
  for (int i = 0; i < 8; ++i) cells[static_cast<size_t>(i) * 8 + i] = static_cast<char>(100);
  cells[7] = static_cast<char>(-1);
  g->set_data(cells);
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
        v1::PlanRequest o = r;
        o.set_request_id(std::string("seed-") + model + "-obstacles");
        AddObstacles(problems[0], &o);
        Write(dir, std::string("plan-") + model + "-obstacles", EncodeInput(Rpc::kPlan, o));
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
