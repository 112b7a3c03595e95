// Model health on a real server over loopback (issue 30, item 3): the learned edges' reach (how
// many were measured, how many ended within the paper's epsilon, the miss histogram) per model,
// queries outside the model's training range (from Predict, and from plans with a model whose
// training range is narrower than the speeds the robot drives at), and the deadline lateness
// the server keeps back (lcplan_deadline_lateness_seconds). Each metric is read before and after
// the calls that must move it.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/plan/expanders/learned_expanders.h"
#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/learn/controller.h"
#include "tests/support/loopback_server.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::unique_ptr<LoopbackServer> StartServer() {
  ServerOptions options;
  options.log_requests = false;
  options.metrics_listen = "127.0.0.1:0";
  auto s = LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *std::move(s) : nullptr;
}

grpc::Status Plan(LoopbackServer& s, const v1::PlanRequest& request, v1::PlanResponse* response) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  return s.NewStub()->Plan(&ctx, request, response);
}

v1::PredictQuery Query(const std::vector<double>& state, const std::vector<double>& waypoint) {
  v1::PredictQuery q;
  for (double v : state) q.mutable_state()->add_values(v);
  for (double v : waypoint) q.mutable_waypoint()->add_values(v);
  return q;
}

// The sum of lcplan_model_inputs_out_of_range_total{model} over every input (MetricValue sums
// the series whose labels include the ones given).
double InputsOutOfRange(const LoopbackServer& s, const std::string& model) {
  return s.MetricValue("lcplan_model_inputs_out_of_range_total", {{"model", model}});
}

TEST(ModelHealthTest, LearnedEdgesAreMeasuredPerModelAndAHealthyModelReachesItsWaypoints) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  const std::vector<plan::Problem> problems = s->Problems(1, 5, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  const std::map<std::string, std::string> model = {{"model", s->model()}};
  EXPECT_EQ(s->MetricValue("lcplan_learned_edges_measured_total", model), 0.0);

  PlanChoice choice;
  choice.planner = "dirt_lc";
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(*s, s->Request(problems[0], choice), &response).ok());
  const double queries =
      s->MetricValue("lcplan_model_queries_total", {{"model", s->model()}, {"source", "plan"}});
  const double measured = s->MetricValue("lcplan_learned_edges_measured_total", model);
  const double within = s->MetricValue("lcplan_learned_edges_within_epsilon_total", model);
  // 2000 iterations of blossom 8, seven in eight edges learned (random_fraction 1/8).
  EXPECT_GT(queries, 1000.0);
  EXPECT_EQ(measured, std::ceil(queries / plan::kModelHealthMeasureEvery))
      << "the 1st, 33rd, ... learned edge";
  EXPECT_EQ(s->MetricValue("lcplan_learned_edge_miss_meters", model), measured);
  // lcplan-bench-edges: the shipped second-order model's lc_sample edges reach 79 % within the
  // paper's epsilon; a model far below that is broken.
  EXPECT_GT(within / measured, 0.6) << within << " of " << measured;
  // Inside its training data on the map it was trained for.
  EXPECT_EQ(s->MetricValue("lcplan_model_queries_out_of_range_total",
                           {{"model", s->model()}, {"source", "plan"}}),
            0.0);

  // Random controls ask no model.
  ASSERT_TRUE(Plan(*s, s->Request(problems[0], {.planner = "dirt_rand"}), &response).ok());
  EXPECT_EQ(s->MetricValue("lcplan_learned_edges_measured_total", model), measured);

  const std::string page = HttpGet(s->server().metrics_port(), "/metrics");
  EXPECT_THAT(page, HasSubstr("lcplan_learned_edge_miss_meters_bucket{"));
  EXPECT_THAT(page,
              HasSubstr("lcplan_learned_edges_within_epsilon_total{model=\"" + s->model() + "\"}"));
}

TEST(ModelHealthTest, PredictQueriesOutsideTheTrainingRangeAreCountedByInput) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  const std::map<std::string, std::string> predict = {{"model", s->model()}, {"source", "predict"}};
  v1::PredictRequest request;
  request.set_model(s->model());
  // One edge's reach (the README's example) and a waypoint 40 m away: further than the dataset.
  *request.add_queries() = Query({10, 10, 0, 0, 0}, {10.8, 10.1, 0.15, 0.4, 0.45});
  *request.add_queries() = Query({10, 10, 0, 0, 0}, {50, 10, 0, 0.4, 0.4});
  grpc::ClientContext ctx;
  v1::PredictResponse response;
  ASSERT_TRUE(s->NewStub()->Predict(&ctx, request, &response).ok());
  EXPECT_EQ(s->MetricValue("lcplan_model_queries_total", predict), 2.0);
  EXPECT_EQ(s->MetricValue("lcplan_model_queries_out_of_range_total", predict), 1.0);
  EXPECT_EQ(s->MetricValue("lcplan_model_inputs_out_of_range_total",
                           {{"model", s->model()}, {"input", "delta_r_m"}}),
            1.0);
  EXPECT_EQ(InputsOutOfRange(*s, s->model()), 1.0);
  // Predict measures no edge (its waypoints are the client's, reachable or not).
  EXPECT_EQ(s->MetricValue("lcplan_learned_edges_measured_total", {{"model", s->model()}}), 0.0);
}

TEST(ModelHealthTest, PlansBeyondTheDatasetsWheelSpeedsAreCounted) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  // The shipped model as if its dataset had started only from wheel speeds within +-0.2 m/s:
  // a plan that speeds up leaves its training data.
  auto shipped = learn::Controller::Load(LCPLAN_SOURCE_DIR "/models/" + s->model() + ".lcm");
  ASSERT_TRUE(shipped.ok()) << shipped.status();
  v1::ControllerModel narrow = (*shipped)->model();
  for (int i = 0; i < narrow.input_names_size(); ++i) {
    if (narrow.input_names(i).rfind("v_init_", 0) != 0) continue;
    narrow.set_input_min(i, -0.2);
    narrow.set_input_max(i, 0.2);
  }
  const fs::path file = fs::path(s->server().options().models_dir) / "slow_data.lcm";
  ASSERT_TRUE(artifact::WriteArtifact(file.string(), narrow).ok());
  ASSERT_EQ(s->server().Reload().loaded, 1);

  const std::vector<plan::Problem> problems = s->Problems(1, 5, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  v1::PlanRequest request = s->Request(problems[0], {.planner = "dirt_ma"});
  request.set_model("slow_data");
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(*s, request, &response).ok());
  const std::map<std::string, std::string> plan = {{"model", "slow_data"}, {"source", "plan"}};
  const double queries = s->MetricValue("lcplan_model_queries_total", plan);
  const double outside = s->MetricValue("lcplan_model_queries_out_of_range_total", plan);
  EXPECT_GT(outside, 0.1 * queries) << outside << " of " << queries;
  EXPECT_LT(outside, queries) << "the tree starts at rest";
  EXPECT_EQ(InputsOutOfRange(*s, "slow_data"), outside) << "each query under one input";
  EXPECT_GT(s->MetricValue("lcplan_model_inputs_out_of_range_total",
                           {{"model", "slow_data"}, {"input", "v_init_left_mps"}}) +
                s->MetricValue("lcplan_model_inputs_out_of_range_total",
                               {{"model", "slow_data"}, {"input", "v_init_right_mps"}}),
            0.0);
  // The shipped model's series are its own.
  EXPECT_EQ(s->MetricValue("lcplan_model_queries_total", {{"model", s->model()}}), 0.0);
}

TEST(ModelHealthTest, DeadlineLatenessKeptBackIsExported) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->MetricValue("lcplan_deadline_lateness_seconds"), 0.0);
  const std::vector<plan::Problem> problems = s->Problems(1, 5, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  // No iteration cap: the plan runs until its 300 ms budget ends and answers a little after.
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(*s, s->Request(problems[0], "dirt_rand", 300, 1), &response).ok());
  const double lateness_s = s->MetricValue("lcplan_deadline_lateness_seconds");
  EXPECT_GT(lateness_s, 0.0);
  EXPECT_LE(lateness_s, s->server().options().deadline_lateness_max_ms / 1e3);
  EXPECT_THAT(HttpGet(s->server().metrics_port(), "/metrics"),
              HasSubstr("\nlcplan_deadline_lateness_seconds "));
}

}  // namespace
}  // namespace lcplan::server
