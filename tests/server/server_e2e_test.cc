// End-to-end tests of lcplan-server, in-process on 127.0.0.1:0, one test per RPC behaviour and
// one per row of the status-code table. Uses the shipped model and a bundled map
// (tests/server/test_support.h).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "lcplan/bundle/bundle.h"
#include "server/convert.h"
#include "tests/support/loopback_server.h"

namespace lcplan::server {
namespace {

using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

void SetDeadlineMs(grpc::ClientContext* ctx, double ms) {
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::microseconds(static_cast<int64_t>(ms * 1e3)));
}

std::unique_ptr<LoopbackServer> StartServer(ServerOptions options = {}) {
  options.log_requests = false;
  auto s = LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *std::move(s) : nullptr;
}

// Waits until `pred` holds or `timeout_ms` passed; returns the time waited, ms.
double WaitFor(const std::function<bool()>& pred, double timeout_ms) {
  const Clock::time_point t0 = Clock::now();
  while (!pred() && MsSince(t0) < timeout_ms)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  return MsSince(t0);
}

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ServerOptions options;
    options.max_inflight = 2;
    server_ = StartServer(options).release();
    if (server_ != nullptr)
      problems_ = new std::vector<plan::Problem>(server_->SolvableProblems(4, 7, 8.0));
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    delete problems_;
    problems_ = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    ASSERT_EQ(problems_->size(), 4u) << "solvable problems on " << server_->map();
    stub_ = server_->NewStub();
  }

  grpc::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response,
                    double deadline_ms = 30000) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, deadline_ms);
    return stub_->Plan(&ctx, request, response);
  }
  v1::PlanRequest Request(const std::string& planner = "dirt_ma", double budget_ms = 300) {
    return server_->Request((*problems_)[0], planner, budget_ms, 11);
  }
  // The server still answers a good plan.
  void ExpectStillServes() {
    v1::PlanResponse response;
    v1::PlanRequest r = Request("dirt_ma", 100);
    r.set_stop_at_first_solution(true);
    const grpc::Status s = Plan(r, &response);
    EXPECT_TRUE(s.ok()) << s.error_message();
  }

  static LoopbackServer* server_;
  static std::vector<plan::Problem>* problems_;  // solvable by dirt_ma
  std::unique_ptr<v1::Planner::Stub> stub_;
};
LoopbackServer* ServerTest::server_ = nullptr;
std::vector<plan::Problem>* ServerTest::problems_ = nullptr;

TEST_F(ServerTest, HealthReportsServingAndLiveness) {
  auto health = grpc::health::v1::Health::NewStub(server_->channel());
  for (const char* name : {"", kServiceName}) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 5000);
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(name);
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&ctx, request, &response).ok()) << name;
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING) << name;
  }
}

TEST_F(ServerTest, ListMapsReportsTheBundle) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 5000);
  v1::ListMapsResponse response;
  ASSERT_TRUE(stub_->ListMaps(&ctx, {}, &response).ok());
  ASSERT_EQ(response.maps_size(), 1);
  const v1::MapInfo& m = response.maps(0);
  const bundle::Bundle& bundle = *server_->World().bundle;
  EXPECT_EQ(m.name(), server_->map());
  EXPECT_EQ(m.width_cells(), static_cast<uint32_t>(bundle.map().width()));
  EXPECT_EQ(m.height_cells(), static_cast<uint32_t>(bundle.map().height()));
  EXPECT_DOUBLE_EQ(m.width_m(), m.width_cells() * m.resolution_m());
  EXPECT_DOUBLE_EQ(m.radius_m(), bundle.radius_m());
  EXPECT_GT(m.free_cells(), 0u);
  EXPECT_GT(m.medial_axis_nodes(), 0u);
  EXPECT_GT(m.medial_axis_edges(), 0u);
}

TEST_F(ServerTest, ListModelsReportsTheRobot) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 5000);
  v1::ListModelsResponse response;
  ASSERT_TRUE(stub_->ListModels(&ctx, {}, &response).ok());
  ASSERT_EQ(response.models_size(), 1);
  const v1::ModelInfo& m = response.models(0);
  const dynamics::Robot robot = server_->World().robot;
  EXPECT_EQ(m.name(), server_->model());
  EXPECT_EQ(m.system(), dynamics::SystemName(robot.system()));
  EXPECT_EQ(m.state_names_size(), robot.state_dim());
  EXPECT_EQ(m.control_names_size(), 2);
  EXPECT_DOUBLE_EQ(m.track_width_m(), robot.track_width_m());
  EXPECT_DOUBLE_EQ(m.step_s(), robot.step_s());
  EXPECT_LT(m.t_min_s(), m.t_max_s());
  EXPECT_GT(m.parameters(), 0u);
}

TEST_F(ServerTest, PredictAnswersEveryQueryWithTheReachedState) {
  const plan::PlanWorld world = server_->World();
  v1::PredictRequest request;
  request.set_model(server_->model());
  for (int i = 0; i < 3; ++i) {
    dynamics::State from = (*problems_)[i].start;
    dynamics::State waypoint = from;
    waypoint.x += 0.8 + 0.3 * i;
    waypoint.y += 0.2 * i;
    v1::PredictQuery* q = request.add_queries();
    StateToProto(from, world.robot, q->mutable_state());
    StateToProto(waypoint, world.robot, q->mutable_waypoint());
  }
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 5000);
  v1::PredictResponse response;
  ASSERT_TRUE(stub_->Predict(&ctx, request, &response).ok());
  ASSERT_EQ(response.predictions_size(), 3);
  for (int i = 0; i < 3; ++i) {
    const v1::Prediction& p = response.predictions(i);
    const learn::Prediction expected = world.controller->Predict(
        (*problems_)[i].start, *StateFromProto(request.queries(i).waypoint(), world.robot, "w"));
    ASSERT_EQ(p.control().values_size(), 2);
    // The server answers with PredictBatch, whose float arithmetic may differ from Predict's in
    // the last bits.
    EXPECT_NEAR(p.control().values(0), expected.control.left, 1e-4);
    EXPECT_NEAR(p.control().values(1), expected.control.right, 1e-4);
    EXPECT_NEAR(p.duration_s(), expected.steps * world.robot.step_s(), world.robot.step_s() + 1e-9);
    EXPECT_GE(p.duration_s(), world.controller->t_min_s() - 1e-9);
    EXPECT_LE(p.duration_s(), world.controller->t_max_s() + 1e-9);
    // `reached` is exactly the reported control propagated for the reported duration.
    const int steps = static_cast<int>(std::lround(p.duration_s() / world.robot.step_s()));
    const dynamics::State reached = world.robot.Propagate(
        (*problems_)[i].start, {p.control().values(0), p.control().values(1)}, steps);
    ASSERT_EQ(p.reached().values_size(), world.robot.state_dim());
    EXPECT_DOUBLE_EQ(p.reached().values(0), reached.x);
    EXPECT_DOUBLE_EQ(p.reached().values(1), reached.y);
    EXPECT_DOUBLE_EQ(p.reached().values(2), reached.theta);
    EXPECT_NEAR(p.position_error_m(),
                std::hypot(reached.x - request.queries(i).waypoint().values(0),
                           reached.y - request.queries(i).waypoint().values(1)),
                1e-9);
  }
}

TEST_F(ServerTest, PlanReturnsAValidExactTrajectory) {
  v1::PlanRequest request = Request("dirt_ma", 1000);
  v1::PlanResponse response;
  const grpc::Status status = Plan(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.seed(), 11u);
  EXPECT_FALSE(response.request_id().empty());
  ASSERT_EQ(response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << response.message();
  const v1::Trajectory& t = response.trajectory();
  ASSERT_GT(t.controls_size(), 0);
  ASSERT_EQ(t.states_size(), t.controls_size() + 1);
  ASSERT_EQ(t.durations_s_size(), t.controls_size());
  double cost = 0;
  for (double d : t.durations_s()) cost += d;
  EXPECT_NEAR(response.statistics().cost_s(), cost, 1e-6);
  EXPECT_DOUBLE_EQ(response.statistics().effective_budget_ms(), 1000);
  EXPECT_TRUE(response.statistics().has_first_solution_s());
  EXPECT_GE(response.statistics().cost_s(), response.statistics().straight_line_bound_s());
  // Re-check the trajectory with the core validator, from the wire format.
  const plan::PlanWorld world = server_->World();
  plan::Trajectory back;
  back.step_s = t.step_s();
  for (const v1::State& s : t.states()) back.states.push_back(*StateFromProto(s, world.robot, "s"));
  for (int i = 0; i < t.controls_size(); ++i) {
    back.controls.push_back({t.controls(i).values(0), t.controls(i).values(1)});
    back.steps.push_back(static_cast<int>(std::lround(t.durations_s(i) / t.step_s())));
  }
  plan::GoalSpec goal = (*problems_)[0].goal;
  EXPECT_TRUE(plan::ValidateTrajectory(world, back, &goal).ok());
  const auto& trace = response.statistics().cost_trace();
  for (int i = 1; i < trace.size(); ++i) EXPECT_LT(trace[i].cost_s(), trace[i - 1].cost_s());
}

// ---- The status-code table: one row per bad input; the server still serves after each. ----

struct BadPlanRow {
  const char* name;
  std::function<void(v1::PlanRequest*)> mutate;
  grpc::StatusCode code;
  const char* message_part;
};

class BadPlanTest : public ServerTest, public ::testing::WithParamInterface<BadPlanRow> {};

TEST_P(BadPlanTest, IsRefusedWithItsCodeAndTheServerStillServes) {
  v1::PlanRequest request = Request("dirt_ma", 200);
  GetParam().mutate(&request);
  v1::PlanResponse response;
  const Clock::time_point t0 = Clock::now();
  const grpc::Status status = Plan(request, &response);
  EXPECT_EQ(status.error_code(), GetParam().code) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr(GetParam().message_part));
  EXPECT_LT(MsSince(t0), 150) << "refused without planning";
  ExpectStillServes();
}

INSTANTIATE_TEST_SUITE_P(
    StatusTable, BadPlanTest,
    ::testing::Values(
        BadPlanRow{"StartNaN", [](v1::PlanRequest* r) { r->mutable_start()->set_values(0, kNaN); },
                   grpc::StatusCode::INVALID_ARGUMENT, "start.x_m is NaN"},
        BadPlanRow{"GoalInf", [](v1::PlanRequest* r) { r->mutable_goal()->set_y_m(kInf); },
                   grpc::StatusCode::INVALID_ARGUMENT, "goal.y_m is inf"},
        BadPlanRow{"WrongStateSize", [](v1::PlanRequest* r) { r->mutable_start()->add_values(0); },
                   grpc::StatusCode::INVALID_ARGUMENT, "start has"},
        BadPlanRow{"StartOutsideMap",
                   [](v1::PlanRequest* r) { r->mutable_start()->set_values(0, -5.0); },
                   grpc::StatusCode::INVALID_ARGUMENT, "start"},
        BadPlanRow{"GoalOutsideMap", [](v1::PlanRequest* r) { r->mutable_goal()->set_x_m(1e6); },
                   grpc::StatusCode::INVALID_ARGUMENT, "goal"},
        BadPlanRow{"BudgetZero", [](v1::PlanRequest* r) { r->set_budget_ms(0); },
                   grpc::StatusCode::INVALID_ARGUMENT, "budget_ms"},
        BadPlanRow{"BudgetNegative", [](v1::PlanRequest* r) { r->set_budget_ms(-5); },
                   grpc::StatusCode::INVALID_ARGUMENT, "budget_ms"},
        BadPlanRow{"BlossomOutOfRange", [](v1::PlanRequest* r) { r->set_blossom(65); },
                   grpc::StatusCode::INVALID_ARGUMENT, "blossom"},
        BadPlanRow{"UnknownPlannerParameter",
                   [](v1::PlanRequest* r) { (*r->mutable_planner_params())["no_such"] = "1"; },
                   grpc::StatusCode::INVALID_ARGUMENT, "no_such"},
        BadPlanRow{"UnknownPlanner", [](v1::PlanRequest* r) { r->set_planner("astar"); },
                   grpc::StatusCode::INVALID_ARGUMENT, "astar"},
        BadPlanRow{"UnknownMap", [](v1::PlanRequest* r) { r->set_map("Atlantis"); },
                   grpc::StatusCode::NOT_FOUND, "Atlantis"},
        BadPlanRow{"UnknownModel", [](v1::PlanRequest* r) { r->set_model("third_order"); },
                   grpc::StatusCode::NOT_FOUND, "third_order"}),
    [](const ::testing::TestParamInfo<BadPlanRow>& info) { return info.param.name; });

TEST_F(ServerTest, PredictStatusRows) {
  const dynamics::Robot robot = server_->World().robot;
  auto call = [&](const v1::PredictRequest& r) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 5000);
    v1::PredictResponse response;
    return stub_->Predict(&ctx, r, &response);
  };
  v1::PredictRequest good;
  good.set_model(server_->model());
  v1::PredictQuery* q = good.add_queries();
  StateToProto((*problems_)[0].start, robot, q->mutable_state());
  StateToProto((*problems_)[0].start, robot, q->mutable_waypoint());
  ASSERT_TRUE(call(good).ok());

  v1::PredictRequest r = good;
  r.set_model("nope");
  EXPECT_EQ(call(r).error_code(), grpc::StatusCode::NOT_FOUND);
  r = good;
  r.mutable_queries(0)->mutable_waypoint()->add_values(1);
  grpc::Status s = call(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("queries[0].waypoint"));
  r = good;
  r.mutable_queries(0)->mutable_state()->set_values(2, kNaN);
  s = call(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("queries[0].state.theta_rad is NaN"));
  r = good;
  for (int i = 0; i < 4096; ++i) *r.add_queries() = good.queries(0);
  s = call(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("at most 4096"));
  EXPECT_TRUE(call(good).ok());
}

// A start or goal in collision is a planning outcome, not an error.
TEST_F(ServerTest, StartOrGoalInCollisionIsAnOutcome) {
  const map::GridMap& grid = server_->World().bundle->map();
  int col = -1, row = -1;
  for (int r = grid.height() / 4; r < grid.height() && col < 0; ++r) {
    for (int c = grid.width() / 4; c < grid.width(); ++c) {
      if (grid.IsBlocked(c, r)) {
        col = c;
        row = r;
        break;
      }
    }
  }
  ASSERT_GE(col, 0);
  v1::PlanRequest request = Request("dirt_ma", 100);
  request.mutable_start()->set_values(0, grid.CellCenterX(col));
  request.mutable_start()->set_values(1, grid.CellCenterY(row));
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_EQ(response.outcome(), v1::OUTCOME_START_INVALID);
  EXPECT_EQ(response.trajectory().controls_size(), 0);

  request = Request("dirt_ma", 100);
  request.mutable_goal()->set_x_m(grid.CellCenterX(col));
  request.mutable_goal()->set_y_m(grid.CellCenterY(row));
  request.mutable_goal()->set_tolerance_m(0.05);
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_EQ(response.outcome(), v1::OUTCOME_GOAL_INVALID);
}

// ---- Budgets and deadlines. ----

TEST_F(ServerTest, ResponseArrivesWithinBudgetPlus20Ms) {
  for (double budget : {50.0, 200.0, 1000.0}) {
    v1::PlanRequest request = Request("dirt_ma", budget);
    v1::PlanResponse response;
    double latency = 0;
    // One retry: the machine is shared, a single descheduling must not fail the suite.
    for (int attempt = 0; attempt < 2; ++attempt) {
      const Clock::time_point t0 = Clock::now();
      ASSERT_TRUE(Plan(request, &response).ok());
      latency = MsSince(t0);
      if (latency <= budget + 20) break;
    }
    EXPECT_LE(latency, budget + 20) << "budget " << budget;
    EXPECT_DOUBLE_EQ(response.statistics().effective_budget_ms(), budget);
    EXPECT_LE(response.statistics().elapsed_s() * 1e3, budget + 20);
  }
}

TEST_F(ServerTest, DeadlineShorterThanBudgetCutsTheBudget) {
  v1::PlanRequest request = Request("dirt_ma", 5000);
  v1::PlanResponse response;
  double latency = 0;
  for (int attempt = 0; attempt < 2; ++attempt) {  // one retry, as above
    const Clock::time_point t0 = Clock::now();
    const grpc::Status status = Plan(request, &response, /*deadline_ms=*/300);
    latency = MsSince(t0);
    ASSERT_TRUE(status.ok()) << status.error_message();
    if (latency <= 300 + 20) break;
  }
  EXPECT_LE(latency, 300 + 20);
  // gRPC sends the deadline as a timeout rounded up to whole units, hence the 2 ms slack.
  EXPECT_LE(response.statistics().effective_budget_ms(), 300 - 10 + 2);
  EXPECT_GT(response.statistics().effective_budget_ms(), 200);
}

TEST_F(ServerTest, DeadlineInsideTheMarginIsDeadlineExceededAtOnce) {
  const double before = server_->server().metrics().rejected_count(RejectReason::kDeadline);
  v1::PlanRequest request = Request("dirt_ma", 5000);
  v1::PlanResponse response;
  const Clock::time_point t0 = Clock::now();
  const grpc::Status status = Plan(request, &response, /*deadline_ms=*/8);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_LE(MsSince(t0), 8 + 20);
  WaitFor(
      [&] { return server_->server().metrics().rejected_count(RejectReason::kDeadline) > before; },
      1000);
  EXPECT_EQ(server_->server().metrics().rejected_count(RejectReason::kDeadline), before + 1);
  ExpectStillServes();
}

// ---- Cancellation: the worker is free again within 20 ms, for every planner. ----

// Cancels a plan of `planner` 100 ms in; returns the ms until the in-flight gauge dropped to 0.
double CancelMidPlan(v1::Planner::Stub* stub, const v1::PlanRequest& request,
                     prometheus::Gauge& inflight, grpc::Status* status) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 30000);
  v1::PlanResponse response;
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  stub->async()->Plan(&ctx, &request, &response, [&](grpc::Status s) {
    std::lock_guard lock(mu);
    *status = s;
    done = true;
    cv.notify_all();
  });
  WaitFor([&] { return inflight.Value() >= 1; }, 5000);
  EXPECT_EQ(inflight.Value(), 1) << request.planner();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // mid-plan
  ctx.TryCancel();
  const double freed_ms = WaitFor([&] { return inflight.Value() == 0; }, 2000);
  std::unique_lock lock(mu);
  cv.wait(lock, [&] { return done; });
  return freed_ms;
}

TEST_F(ServerTest, CancellationFreesTheWorkerWithin20Ms) {
  prometheus::Gauge& inflight = server_->server().metrics().inflight_plans();
  for (const char* planner : {"dirt_ma", "dirt_lc", "dirt_rand", "sst"}) {
    double freed_ms = 0;
    // One retry: the machine is shared, a single descheduling must not fail the suite.
    for (int attempt = 0; attempt < 2; ++attempt) {
      grpc::Status status;
      freed_ms = CancelMidPlan(stub_.get(), Request(planner, 10000), inflight, &status);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << planner;
      if (freed_ms <= 20) break;
    }
    EXPECT_LE(freed_ms, 20) << planner;
  }
  ExpectStillServes();
}

// ---- Streaming. ----

TEST_F(ServerTest, StreamCostsDecreaseAndTheLastEqualsTheFinal) {
  v1::PlanRequest request = server_->Request((*problems_)[1], "dirt_ma", 1500, 5);
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 30000);
  auto reader = stub_->PlanStream(&ctx, request);
  std::vector<v1::Improvement> improvements;
  v1::PlanResponse final_response;
  int finals = 0;
  v1::PlanProgress progress;
  while (reader->Read(&progress)) {
    ASSERT_EQ(finals, 0) << "the final message is the last";
    if (progress.has_improvement()) improvements.push_back(progress.improvement());
    if (progress.has_final()) {
      final_response = progress.final();
      ++finals;
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(finals, 1);
  ASSERT_EQ(final_response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << final_response.message();
  ASSERT_FALSE(improvements.empty());
  for (size_t i = 1; i < improvements.size(); ++i) {
    EXPECT_LT(improvements[i].sample().cost_s(), improvements[i - 1].sample().cost_s());
  }
  EXPECT_DOUBLE_EQ(improvements.back().sample().cost_s(), final_response.statistics().cost_s());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(improvements.back().trajectory(),
                                                                 final_response.trajectory()));
}

TEST_F(ServerTest, StreamValidationErrorsEndTheStream) {
  v1::PlanRequest request = Request("dirt_ma", 200);
  request.set_map("Atlantis");
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 5000);
  auto reader = stub_->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  EXPECT_FALSE(reader->Read(&progress));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
}

// ---- Metrics over HTTP. ----

std::string HttpGet(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string body;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
    const std::string request = "GET " + path + " HTTP/1.0\r\nHost: localhost\r\n\r\n";
    if (write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
      char buf[4096];
      ssize_t n;
      while ((n = read(fd, buf, sizeof(buf))) > 0) body.append(buf, n);
    }
  }
  close(fd);
  return body;
}

TEST(ServerLifecycleTest, MetricsAreServedOverHttp) {
  ServerOptions options;
  options.metrics_listen = "127.0.0.1:0";
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  ASSERT_GT(s->server().metrics_port(), 0);
  auto stub = s->NewStub();
  grpc::ClientContext ctx;
  v1::ListModelsResponse models;
  ASSERT_TRUE(stub->ListModels(&ctx, {}, &models).ok());
  const std::string page = HttpGet(s->server().metrics_port(), "/metrics");
  EXPECT_THAT(page, HasSubstr("200 OK"));
  EXPECT_THAT(page,
              HasSubstr("grpc_server_handled_total{grpc_code=\"OK\",grpc_method=\"ListModels\""));
  EXPECT_THAT(page, HasSubstr("lcplan_inflight_plans"));
  EXPECT_THAT(page, HasSubstr("lcplan_rejected_total{reason=\"capacity\"}"));
}

TEST(ServerLifecycleTest, OverCapacityIsResourceExhaustedAtOnce) {
  ServerOptions options;
  options.max_inflight = 1;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  auto stub = s->NewStub();
  const auto problems = s->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  const v1::PlanRequest request = s->Request(problems[0], "dirt_ma", 3000, 1);
  grpc::ClientContext slow_ctx;
  SetDeadlineMs(&slow_ctx, 30000);
  v1::PlanResponse slow_response;
  std::atomic<bool> slow_done{false};
  stub->async()->Plan(&slow_ctx, &request, &slow_response, [&](grpc::Status) { slow_done = true; });
  WaitFor([&] { return s->server().metrics().inflight_plans().Value() >= 1; }, 5000);

  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 30000);
  v1::PlanResponse response;
  const Clock::time_point t0 = Clock::now();
  const grpc::Status status = stub->Plan(&ctx, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_LT(MsSince(t0), 100);
  EXPECT_EQ(s->server().metrics().rejected_count(RejectReason::kCapacity), 1);
  slow_ctx.TryCancel();
  WaitFor([&] { return slow_done.load(); }, 5000);
  EXPECT_TRUE(slow_done.load());
}

TEST(ServerLifecycleTest, ShutdownDrainsThenCancels) {
  ServerOptions options;
  options.shutdown_grace_ms = 300;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  auto stub = s->NewStub();
  auto health = grpc::health::v1::Health::NewStub(s->channel());
  const auto problems = s->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  const v1::PlanRequest request = s->Request(problems[0], "dirt_ma", 5000, 1);
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 30000);
  v1::PlanResponse response;
  std::atomic<bool> done{false};
  grpc::Status status;
  stub->async()->Plan(&ctx, &request, &response, [&](grpc::Status st) {
    status = st;
    done = true;
  });
  WaitFor([&] { return s->server().metrics().inflight_plans().Value() >= 1; }, 5000);

  const Clock::time_point t0 = Clock::now();
  std::thread stopper([&] { s->server().Shutdown(); });
  // NOT_SERVING at once, new plans refused.
  WaitFor(
      [&] {
        grpc::ClientContext hctx;
        SetDeadlineMs(&hctx, 1000);
        grpc::health::v1::HealthCheckRequest hr;
        hr.set_service(kServiceName);
        grpc::health::v1::HealthCheckResponse hresp;
        return health->Check(&hctx, hr, &hresp).ok() &&
               hresp.status() == grpc::health::v1::HealthCheckResponse::NOT_SERVING;
      },
      1000);
  EXPECT_LT(MsSince(t0), 200) << "NOT_SERVING at once";
  grpc::ClientContext late;
  SetDeadlineMs(&late, 5000);
  v1::PlanResponse late_response;
  EXPECT_EQ(stub->Plan(&late, request, &late_response).error_code(), grpc::StatusCode::UNAVAILABLE);
  stopper.join();
  const double stop_ms = MsSince(t0);
  EXPECT_GE(stop_ms, 250) << "in-flight plans get the grace period";
  EXPECT_LT(stop_ms, 3000);
  WaitFor([&] { return done.load(); }, 5000);
  ASSERT_TRUE(done.load());
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.outcome(), v1::OUTCOME_CANCELLED) << "cancelled after the grace period";
}

TEST(ServerLifecycleTest, BadArtifactStopsStartUpNamingTheFile) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "models");
  std::filesystem::create_directories(dir.path() / "maps");
  const std::string bad = (dir.path() / "models" / "broken.lcm").string();
  {
    std::ofstream out(bad);
    out << "not an artifact";
  }
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.models_dir = (dir.path() / "models").string();
  options.maps_dir = (dir.path() / "maps").string();
  auto s = LcplanServer::Start(options);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(std::string(s.status().message()), HasSubstr("broken.lcm"));
}

}  // namespace
}  // namespace lcplan::server
