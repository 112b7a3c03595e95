// End-to-end tests of lcplan-server, in-process on 127.0.0.1:0, one test per RPC behaviour and
// one per row of the status-code table. Uses the shipped model and a bundled map
// (tests/support/loopback_server.h). Tests that need a solution end the search with an iteration
// cap (PlanChoice), never with a wall-clock budget, so their results do not depend on the
// machine's speed.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "gtest/gtest.h"
#include "lcplan/bundle/bundle.h"
#include "server/convert.h"
#include "tests/support/check_trajectory.h"
#include "tests/support/loopback_server.h"
#include "tests/support/timing.h"

namespace lcplan::server {
namespace {

using Clock = std::chrono::steady_clock;
using lcplan::testing::MeasureWithRetryMs;
using lcplan::testing::MsSince;
using lcplan::testing::ThresholdMs;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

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

// The fixture's plans: dirt_ma with seed 11 and a 1500-iteration cap; its problems are chosen
// with exactly this choice.
const PlanChoice kChoice{"dirt_ma", 11, 1500};

// The value of a server metric series (tests/support/loopback_server.h).
double Metric(const LoopbackServer& s, const std::string& family,
              const std::map<std::string, std::string>& labels = {}) {
  return s.MetricValue(family, labels);
}
double HandledPlans(const LoopbackServer& s, const char* go_code) {
  return Metric(s, "grpc_server_handled_total", {{"grpc_method", "Plan"}, {"grpc_code", go_code}});
}
double Outcomes(const LoopbackServer& s, const char* outcome = nullptr) {
  if (outcome == nullptr) return Metric(s, "lcplan_plan_outcomes_total");
  return Metric(s, "lcplan_plan_outcomes_total", {{"outcome", outcome}});
}

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ServerOptions options;
    options.max_inflight = 2;
    server_ = StartServer(options).release();
    if (server_ != nullptr)
      problems_ = new std::vector<plan::Problem>(server_->SolvableProblems(4, 7, 8.0, kChoice));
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
  static std::vector<plan::Problem>* problems_;  // solvable by kChoice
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
  const v1::PlanRequest request = server_->Request((*problems_)[0], kChoice);
  v1::PlanResponse response;
  const grpc::Status status = Plan(request, &response, 120000);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.seed(), kChoice.seed);
  EXPECT_EQ(response.statistics().iterations(), kChoice.max_iterations);
  EXPECT_FALSE(response.request_id().empty());
  ASSERT_EQ(response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << response.message();
  const v1::Trajectory& t = response.trajectory();
  ASSERT_GT(t.controls_size(), 0);
  ASSERT_EQ(t.states_size(), t.controls_size() + 1);
  ASSERT_EQ(t.durations_s_size(), t.controls_size());
  double cost = 0;
  for (double d : t.durations_s()) cost += d;
  EXPECT_NEAR(response.statistics().cost_s(), cost, 1e-6);
  EXPECT_DOUBLE_EQ(response.statistics().effective_budget_ms(), kLongBudgetMs);
  EXPECT_TRUE(response.statistics().has_first_solution_s());
  EXPECT_GE(response.statistics().cost_s(), response.statistics().straight_line_bound_s());
  EXPECT_GE(response.statistics().lower_bound_s(), response.statistics().straight_line_bound_s());
  EXPECT_GE(response.statistics().cost_s(), response.statistics().lower_bound_s());
  // Re-check the trajectory from the wire format with the independent checker (client/check: its
  // own map reader and integrator), not the core validator the server already ran, and its end
  // against the requested goal.
  check::Grid grid;
  std::string error;
  ASSERT_TRUE(lcplan::testing::ShippedCheckGrid(server_->map(), &grid, &error)) << error;
  const bool second = server_->World().robot.state_dim() == 5;
  EXPECT_EQ(lcplan::testing::IndependentCheckFailure(
                grid, lcplan::testing::ShippedCheckRobot(second), t, request),
            "");
  const auto& trace = response.statistics().cost_trace();
  for (int i = 1; i < trace.size(); ++i) EXPECT_LT(trace[i].cost_s(), trace[i - 1].cost_s());
}

// planner.proto: an unset seed is chosen by the server and reported; the same seed and iteration
// cap give the same trajectory. Promised for the DIRT planners (plan.h: OMPL's sst, rrt and rrt_lc
// draw from OMPL's process-wide seed sequence and are not repeatable).
TEST_F(ServerTest, ReplayingTheServerChosenSeedGivesTheSameTrajectory) {
  for (const char* planner : {"dirt_rand", "dirt_lc", "dirt_ma"}) {
    SCOPED_TRACE(planner);
    v1::PlanRequest request = server_->Request((*problems_)[2], PlanChoice{planner, 0, 600});
    request.clear_seed();
    v1::PlanResponse first, second, replay, other;
    ASSERT_TRUE(Plan(request, &first, 120000).ok());
    ASSERT_TRUE(Plan(request, &second, 120000).ok());
    EXPECT_NE(first.seed(), second.seed()) << "the server picks a new seed per call";
    request.set_seed(first.seed());
    ASSERT_TRUE(Plan(request, &replay, 120000).ok());
    EXPECT_EQ(replay.seed(), first.seed());
    EXPECT_EQ(replay.outcome(), first.outcome());
    EXPECT_EQ(replay.statistics().iterations(), 600u);
    EXPECT_EQ(replay.statistics().iterations(), first.statistics().iterations());
    EXPECT_EQ(replay.statistics().tree_size(), first.statistics().tree_size());
    EXPECT_EQ(replay.statistics().cost_s(), first.statistics().cost_s());
    EXPECT_EQ(replay.statistics().cost_trace_size(), first.statistics().cost_trace_size());
    EXPECT_TRUE(
        google::protobuf::util::MessageDifferencer::Equals(replay.trajectory(), first.trajectory()))
        << "first: " << first.trajectory().ShortDebugString()
        << "\nreplay: " << replay.trajectory().ShortDebugString();
    // The seed matters: another one gives another search.
    request.set_seed(first.seed() + 1);
    ASSERT_TRUE(Plan(request, &other, 120000).ok());
    EXPECT_NE(other.statistics().tree_size() * 1e6 + other.statistics().cost_s(),
              first.statistics().tree_size() * 1e6 + first.statistics().cost_s());
  }
}

// A goal heading and (second order) a wheel-speed tolerance are met by the end state of every
// exact solution, checked here from the wire format.
TEST_F(ServerTest, GoalHeadingAndWheelSpeedTolerancesAreMet) {
  const dynamics::Robot robot = server_->World().robot;
  const bool second = robot.state_dim() == 5;
  constexpr double kHeadingTolRad = 0.5, kWheelTolMps = 0.35;
  int exact = 0;
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(::testing::Message() << "problem " << k);
    const plan::Problem& p = (*problems_)[k];
    // The heading of the straight line from start to goal: reachable, and not the start's.
    const double theta = std::atan2(p.goal.y_m - p.start.y, p.goal.x_m - p.start.x);
    v1::PlanRequest request = server_->Request(p, PlanChoice{"dirt_ma", 5, 20000});
    request.mutable_goal()->set_theta_rad(theta);
    request.mutable_goal()->set_heading_tolerance_rad(kHeadingTolRad);
    if (second) request.mutable_goal()->set_wheel_speed_tolerance_mps(kWheelTolMps);
    request.set_stop_at_first_solution(true);
    v1::PlanResponse response;
    ASSERT_TRUE(Plan(request, &response, 120000).ok());
    if (response.outcome() != v1::OUTCOME_EXACT_SOLUTION) continue;
    ++exact;
    const v1::State& end = response.trajectory().states(response.trajectory().states_size() - 1);
    EXPECT_LE(std::hypot(end.values(0) - p.goal.x_m, end.values(1) - p.goal.y_m),
              request.goal().tolerance_m() + 1e-9);
    EXPECT_LE(std::abs(std::remainder(end.values(2) - theta, 2 * M_PI)), kHeadingTolRad + 1e-9)
        << "end heading " << end.values(2) << ", goal " << theta;
    if (second) {
      EXPECT_LE(std::abs(end.values(3)), kWheelTolMps + 1e-9) << "end v_left";
      EXPECT_LE(std::abs(end.values(4)), kWheelTolMps + 1e-9) << "end v_right";
    }
  }
  EXPECT_GE(exact, 1) << "no problem solved with the goal tolerances";
}

TEST_F(ServerTest, PredictAnswersExactlyTheLargestBatch) {
  const dynamics::Robot robot = server_->World().robot;
  v1::PredictRequest request;
  request.set_model(server_->model());
  for (int i = 0; i < 4096; ++i) {
    v1::PredictQuery* q = request.add_queries();
    dynamics::State from = (*problems_)[i % 4].start;
    StateToProto(from, robot, q->mutable_state());
    from.x += 0.5 + 0.001 * i;
    StateToProto(from, robot, q->mutable_waypoint());
  }
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 30000);
  v1::PredictResponse response;
  const grpc::Status status = stub_->Predict(&ctx, request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(response.predictions_size(), 4096);
  // Each answer belongs to its own query: the reached state is its control from its start.
  for (int i : {0, 1, 2047, 4095}) {
    const v1::Prediction& p = response.predictions(i);
    const int steps = static_cast<int>(std::lround(p.duration_s() / robot.step_s()));
    const dynamics::State reached = robot.Propagate(
        (*problems_)[i % 4].start, {p.control().values(0), p.control().values(1)}, steps);
    EXPECT_DOUBLE_EQ(p.reached().values(0), reached.x) << i;
    EXPECT_DOUBLE_EQ(p.reached().values(1), reached.y) << i;
  }
}

// A stream whose search ends (one iteration) before any solution: no improvement, one final
// message with the outcome, status OK.
TEST_F(ServerTest, StreamWithoutASolutionSendsOnlyTheFinal) {
  const v1::PlanRequest request = server_->Request((*problems_)[0], PlanChoice{"dirt_ma", 3, 1});
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 30000);
  auto reader = stub_->PlanStream(&ctx, request);
  int improvements = 0, finals = 0;
  v1::PlanResponse final_response;
  v1::PlanProgress progress;
  while (reader->Read(&progress)) {
    improvements += progress.has_improvement();
    if (progress.has_final()) {
      final_response = progress.final();
      ++finals;
    }
  }
  const grpc::Status status = reader->Finish();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(improvements, 0);
  ASSERT_EQ(finals, 1);
  EXPECT_EQ(final_response.statistics().iterations(), 1u);
  EXPECT_NE(final_response.outcome(), v1::OUTCOME_EXACT_SOLUTION);
  EXPECT_NE(final_response.outcome(), v1::OUTCOME_UNSPECIFIED);
  EXPECT_FALSE(final_response.statistics().has_first_solution_s());
}

// TrajectoryFromProto inverts TrajectoryToProto exactly, for both robots, and names what is wrong
// in a malformed trajectory.
TEST(ConvertTest, TrajectoryFromProtoInvertsTrajectoryToProto) {
  for (const dynamics::Robot& robot : {dynamics::Robot(dynamics::FirstOrderParams{}),
                                       dynamics::Robot(dynamics::SecondOrderParams{})}) {
    SCOPED_TRACE(dynamics::SystemName(robot.system()));
    plan::Trajectory t;
    t.step_s = robot.step_s();
    t.states.push_back({1.0, 2.0, 0.5, 0.0, 0.0});
    const dynamics::Control controls[] = {{0.1, -0.2}, {0.2, 0.2}};
    for (const dynamics::Control& u : controls) {
      t.controls.push_back(u);
      t.steps.push_back(7 + static_cast<int>(t.steps.size()));
      t.states.push_back(robot.Propagate(t.states.back(), u, t.steps.back()));
    }
    v1::Trajectory wire;
    TrajectoryToProto(t, robot, &wire);
    const absl::StatusOr<plan::Trajectory> back = TrajectoryFromProto(wire, robot, "trajectory");
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->step_s, t.step_s);
    EXPECT_EQ(back->steps, t.steps);
    ASSERT_EQ(back->states.size(), t.states.size());
    for (std::size_t i = 0; i < t.states.size(); ++i) {
      const bool second = robot.state_dim() == 5;
      EXPECT_EQ(back->states[i].x, t.states[i].x);
      EXPECT_EQ(back->states[i].theta, t.states[i].theta);
      EXPECT_EQ(back->states[i].v_left, second ? t.states[i].v_left : 0.0);
      EXPECT_EQ(back->states[i].v_right, second ? t.states[i].v_right : 0.0);
    }
    for (std::size_t i = 0; i < t.controls.size(); ++i) {
      EXPECT_EQ(back->controls[i].left, t.controls[i].left);
      EXPECT_EQ(back->controls[i].right, t.controls[i].right);
    }
    v1::Trajectory bad = wire;
    bad.set_durations_s(1, bad.durations_s(1) + 0.5 * robot.step_s());
    EXPECT_THAT(std::string(TrajectoryFromProto(bad, robot, "t").status().message()),
                HasSubstr("t.durations_s[1]"));
    bad = wire;
    bad.mutable_states(2)->add_values(0);
    EXPECT_THAT(std::string(TrajectoryFromProto(bad, robot, "t").status().message()),
                HasSubstr("t.states[2]"));
    bad = wire;
    bad.mutable_controls(0)->set_values(1, kNaN);
    EXPECT_THAT(std::string(TrajectoryFromProto(bad, robot, "t").status().message()),
                HasSubstr("t.controls[0]"));
    bad = wire;
    bad.add_durations_s(1.0);
    EXPECT_EQ(TrajectoryFromProto(bad, robot, "t").status().code(),
              absl::StatusCode::kInvalidArgument);
  }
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
  grpc::Status status;
  const double limit_ms = ThresholdMs(150);
  const double ms = MeasureWithRetryMs(
      [&] {
        const Clock::time_point t0 = Clock::now();
        status = Plan(request, &response);
        return MsSince(t0);
      },
      limit_ms);
  EXPECT_EQ(status.error_code(), GetParam().code) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr(GetParam().message_part));
  EXPECT_LT(ms, limit_ms) << "refused without planning";
  ExpectStillServes();
}

INSTANTIATE_TEST_SUITE_P(
    StatusTable, BadPlanTest,
    ::testing::Values(
        BadPlanRow{"StartNaN", [](v1::PlanRequest* r) { r->mutable_start()->set_values(0, kNaN); },
                   grpc::StatusCode::INVALID_ARGUMENT, "start.x_m is NaN"},
        BadPlanRow{"TargetCostRatioBelowOne",
                   [](v1::PlanRequest* r) { r->set_target_cost_ratio(0.9); },
                   grpc::StatusCode::INVALID_ARGUMENT, "target_cost_ratio"},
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
                   grpc::StatusCode::NOT_FOUND, "third_order"},
        // Field bounds (server/convert.h RequestLimits), checked before any lookup.
        BadPlanRow{"RequestIdOneMegabyte",
                   [](v1::PlanRequest* r) { r->set_request_id(std::string(1 << 20, 'a')); },
                   grpc::StatusCode::INVALID_ARGUMENT, "request_id is 1048576 bytes long"},
        BadPlanRow{"RequestIdNewline", [](v1::PlanRequest* r) { r->set_request_id("a\nb"); },
                   grpc::StatusCode::INVALID_ARGUMENT, "request_id contains byte 0x0a"},
        BadPlanRow{"MapNameTooLong", [](v1::PlanRequest* r) { r->set_map(std::string(129, 'm')); },
                   grpc::StatusCode::INVALID_ARGUMENT, "map is 129 bytes long; at most 128"},
        BadPlanRow{"ModelNameTooLong",
                   [](v1::PlanRequest* r) { r->set_model(std::string(100000, 'x')); },
                   grpc::StatusCode::INVALID_ARGUMENT, "model is 100000 bytes long"},
        BadPlanRow{"PlannerNameTooLong",
                   [](v1::PlanRequest* r) { r->set_planner(std::string(200, 'p')); },
                   grpc::StatusCode::INVALID_ARGUMENT, "planner is 200 bytes long"},
        BadPlanRow{"TooManyPlannerParams",
                   [](v1::PlanRequest* r) {
                     for (int i = 0; i < 33; ++i)
                       (*r->mutable_planner_params())[absl::StrCat("p", i)] = "1";
                   },
                   grpc::StatusCode::INVALID_ARGUMENT, "planner_params has 33 entries; at most 32"},
        BadPlanRow{
            "PlannerParamKeyTooLong",
            [](v1::PlanRequest* r) { (*r->mutable_planner_params())[std::string(65, 'k')] = "1"; },
            grpc::StatusCode::INVALID_ARGUMENT, "planner_params key is 65 bytes long"},
        BadPlanRow{
            "PlannerParamValueTooLong",
            [](v1::PlanRequest*
                   r) { (*r->mutable_planner_params())["use_pruning"] = std::string(257, '1'); },
            grpc::StatusCode::INVALID_ARGUMENT,
            "planner_params[use_pruning] is 257 bytes long; at most 256"}),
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
  r = good;
  r.set_model(std::string(1 << 20, 'm'));
  s = call(r);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("model is 1048576 bytes long; at most 128"));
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

// Wall-clock checks (tests/support/timing.h: slack factor, one retry); longer budgets are the
// benchmarks' (bench/).
TEST_F(ServerTest, ResponseArrivesWithinBudgetPlus20Ms) {
  for (double budget : {50.0, 200.0}) {
    v1::PlanRequest request = Request("dirt_ma", budget);
    v1::PlanResponse response;
    const double limit_ms = budget + ThresholdMs(20);
    const double latency = MeasureWithRetryMs(
        [&] {
          const Clock::time_point t0 = Clock::now();
          EXPECT_TRUE(Plan(request, &response).ok());
          return MsSince(t0);
        },
        limit_ms);
    EXPECT_LE(latency, limit_ms) << "budget " << budget;
    EXPECT_DOUBLE_EQ(response.statistics().effective_budget_ms(), budget);
    EXPECT_LE(response.statistics().elapsed_s() * 1e3, limit_ms);
  }
}

TEST_F(ServerTest, DeadlineShorterThanBudgetCutsTheBudget) {
  v1::PlanRequest request = Request("dirt_ma", 5000);
  v1::PlanResponse response;
  const double limit_ms = 300 + ThresholdMs(20);
  const double latency = MeasureWithRetryMs(
      [&] {
        const Clock::time_point t0 = Clock::now();
        const grpc::Status status = Plan(request, &response, /*deadline_ms=*/300);
        EXPECT_TRUE(status.ok()) << status.error_message();
        return MsSince(t0);
      },
      limit_ms);
  EXPECT_LE(latency, limit_ms);
  // 300 ms less the 10 ms margin and 2 % (6 ms).
  EXPECT_LE(response.statistics().effective_budget_ms(), 300 - 10 - 6);
  EXPECT_GT(response.statistics().effective_budget_ms(), 200);
}

// Deadlines over a second arrive coarsened (the grpc-timeout header keeps three significant
// figures, rounded up: a 2 s call is announced as 2010 ms); the server still answers before the
// client's deadline. 2000 ms is the worst case of its decade (the whole 10 ms step is lost).
TEST_F(ServerTest, DeadlinesOverASecondAreAnsweredInTime) {
  for (double deadline_ms : {1005.0, 2000.0, 2345.0}) {
    v1::PlanRequest request = Request("dirt_ma", 60000);
    v1::PlanResponse response;
    grpc::Status status;
    for (int attempt = 0; attempt < 2; ++attempt) {  // one retry: the machine may be loaded
      status = Plan(request, &response, deadline_ms);
      if (status.ok()) break;
    }
    ASSERT_TRUE(status.ok()) << "deadline " << deadline_ms << " ms: " << status.error_message();
    EXPECT_LT(response.statistics().effective_budget_ms(), deadline_ms * 0.98 - 10) << deadline_ms;
    EXPECT_GT(response.statistics().effective_budget_ms(), deadline_ms * 0.98 - 60) << deadline_ms;
  }
}

// The client sees DEADLINE_EXCEEDED whatever the server does; the server's counters show that it
// refused the call itself (handled with DeadlineExceeded, rejected for the deadline) and that no
// plan ran.
TEST_F(ServerTest, DeadlineInsideTheMarginIsDeadlineExceededAtOnce) {
  const double before = server_->server().metrics().rejected_count(RejectReason::kDeadline);
  const double handled_before = HandledPlans(*server_, "DeadlineExceeded");
  const double outcomes_before = Outcomes(*server_);
  v1::PlanRequest request = Request("dirt_ma", 5000);
  v1::PlanResponse response;
  int calls = 0;
  const double limit_ms = 8 + ThresholdMs(20);
  const double ms = MeasureWithRetryMs(
      [&] {
        ++calls;
        const Clock::time_point t0 = Clock::now();
        const grpc::Status status = Plan(request, &response, /*deadline_ms=*/8);
        EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
        return MsSince(t0);
      },
      limit_ms);
  EXPECT_LE(ms, limit_ms);
  WaitFor(
      [&] {
        return server_->server().metrics().rejected_count(RejectReason::kDeadline) >=
                   before + calls &&
               HandledPlans(*server_, "DeadlineExceeded") >= handled_before + calls;
      },
      1000);
  EXPECT_EQ(server_->server().metrics().rejected_count(RejectReason::kDeadline), before + calls);
  EXPECT_EQ(HandledPlans(*server_, "DeadlineExceeded"), handled_before + calls);
  EXPECT_EQ(Outcomes(*server_), outcomes_before) << "no plan ran";
  EXPECT_EQ(server_->server().metrics().inflight_plans().Value(), 0);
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

// The client sees CANCELLED after TryCancel whatever the server does; the server's counters show
// that the plan stopped as cancelled (outcome and handled code) and freed its slot. Every planner:
// the goal tolerance is 1 mm, so none ends on its own before the cancel (rrt and rrt_lc would stop
// at their first solution).
TEST_F(ServerTest, CancellationFreesTheWorkerWithin20Ms) {
  prometheus::Gauge& inflight = server_->server().metrics().inflight_plans();
  for (const char* planner : {"dirt_ma", "dirt_lc", "dirt_rand", "sst", "rrt", "rrt_lc"}) {
    v1::PlanRequest request = Request(planner, 10000);
    request.mutable_goal()->set_tolerance_m(1e-3);
    const double limit_ms = ThresholdMs(20);
    const double freed_ms = MeasureWithRetryMs(
        [&] {
          const double cancelled_before = Outcomes(*server_, "cancelled");
          const double handled_before = HandledPlans(*server_, "Canceled");
          grpc::Status status;
          const double ms = CancelMidPlan(stub_.get(), request, inflight, &status);
          EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << planner;
          WaitFor([&] { return HandledPlans(*server_, "Canceled") > handled_before; }, 2000);
          EXPECT_EQ(Outcomes(*server_, "cancelled"), cancelled_before + 1) << planner;
          EXPECT_EQ(HandledPlans(*server_, "Canceled"), handled_before + 1) << planner;
          EXPECT_EQ(inflight.Value(), 0) << planner;
          return ms;
        },
        limit_ms);
    EXPECT_LE(freed_ms, limit_ms) << planner;
  }
  ExpectStillServes();
}

// ---- Admission: a slot is free once its answer is out. ----

// Plans that waited for a slot, whatever the wait's end (lcplan_admission_waits_total).
double AdmissionWaits(const LoopbackServer& s) { return Metric(s, "lcplan_admission_waits_total"); }

// With --max-inflight 2 and no admission wait (so a slot still held after the answer is refused
// at once, not waited for), one client planning in a loop and a second one sending plan after plan
// (each cut short by its deadline) never find both slots taken after an answer: the second
// client's previous plan has released its slot before its answer reached the client.
TEST(ServerLifecycleTest, AnsweredPlanHasFreedItsSlot) {
  ServerOptions options;
  options.max_inflight = 2;
  options.admission_wait_ms = 0;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  const auto problems = s->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  auto stub = s->NewStub();
  std::atomic<bool> stop{false};
  std::atomic<int> loop_calls{0};
  std::thread looper([&] {
    auto loop_stub = s->NewStub();
    const v1::PlanRequest r = s->Request(problems[0], "dirt_ma", 100, 11);
    for (int i = 0; i < 1000 && !stop.load(); ++i) {
      grpc::ClientContext ctx;
      SetDeadlineMs(&ctx, 30000);
      v1::PlanResponse response;
      const grpc::StatusCode code = loop_stub->Plan(&ctx, r, &response).error_code();
      // Refused only while the other client's late (DEADLINE_EXCEEDED) plan is finishing.
      EXPECT_TRUE(code == grpc::StatusCode::OK || code == grpc::StatusCode::RESOURCE_EXHAUSTED);
      ++loop_calls;
    }
  });
  WaitFor([&] { return s->server().metrics().inflight_plans().Value() >= 1; }, 5000);
  std::map<grpc::StatusCode, int> codes_after_ok;
  int ok = 0;
  bool previous_ok = false;
  const v1::PlanRequest r = s->Request(problems[0], "dirt_ma", 5000, 11);
  for (int i = 0; i < 24; ++i) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 120);
    v1::PlanResponse response;
    const grpc::Status st = stub->Plan(&ctx, r, &response);
    // The contract is about answered calls: after an OK answer the next call is admitted. (After
    // a late answer, DEADLINE_EXCEEDED at the client, the server may still be finishing that
    // plan.)
    if (previous_ok) codes_after_ok[st.error_code()]++;
    previous_ok = st.ok();
    ok += st.ok() ? 1 : 0;
  }
  stop = true;
  looper.join();
  EXPECT_EQ(codes_after_ok[grpc::StatusCode::RESOURCE_EXHAUSTED], 0)
      << "of " << ok << " calls after an OK answer";
  EXPECT_GE(ok, 12) << "most answers in time";
  EXPECT_GT(loop_calls.load(), 2);
  EXPECT_EQ(AdmissionWaits(*s), 0) << "no call waited for a slot";
  EXPECT_EQ(s->server().metrics().waiting_plans().Value(), 0);
}

// ---- Streaming. ----

TEST_F(ServerTest, StreamCostsDecreaseAndTheLastEqualsTheFinal) {
  const v1::PlanRequest request = server_->Request((*problems_)[1], kChoice);
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 120000);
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

// Refused once the admission wait (ServerOptions::admission_wait_ms, 50 ms by default) is over.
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

  int calls = 0;
  const double limit_ms = ThresholdMs(100 + options.admission_wait_ms);
  const double ms = MeasureWithRetryMs(
      [&] {
        ++calls;
        grpc::ClientContext ctx;
        SetDeadlineMs(&ctx, 30000);
        v1::PlanResponse response;
        const Clock::time_point t0 = Clock::now();
        const grpc::Status status = stub->Plan(&ctx, request, &response);
        EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
        return MsSince(t0);
      },
      limit_ms);
  EXPECT_LT(ms, limit_ms);
  EXPECT_EQ(s->server().metrics().rejected_count(RejectReason::kCapacity), calls);
  slow_ctx.TryCancel();
  WaitFor([&] { return slow_done.load(); }, 5000);
  EXPECT_TRUE(slow_done.load());
}

// --deadline-lateness-max-ms end to end: a plan that answers late (a 1 ms budget on the 1024-cell
// map, whose goal fields take longer than that to set up, so the answer comes at least its
// elapsed time less 1 ms after its planned end) makes the server keep that lateness back from the
// next deadline-limited budget, up to the maximum; with the maximum at 0 nothing is kept back.
TEST(ServerLifecycleTest, RecentLatenessIsKeptBackFromDeadlineLimitedBudgets) {
  ArtifactChoice artifacts = DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR);
  artifacts.map = "Berlin_0_1024";
  // Budgets limited by an 800 ms deadline, after one late plan, on a server keeping back at most
  // `lateness_max_ms`; also the late plan's elapsed time, ms.
  const auto deadline_budget_after_a_late_plan = [&](double lateness_max_ms, double* late_ms) {
    ServerOptions options;
    options.log_requests = false;
    options.max_inflight = 1;
    options.deadline_lateness_max_ms = lateness_max_ms;
    auto s = LoopbackServer::Start(artifacts, options);
    EXPECT_TRUE(s.ok()) << s.status();
    if (!s.ok()) return 0.0;
    const auto problems = (*s)->Problems(1, 3, 40.0);
    EXPECT_EQ(problems.size(), 1u);
    if (problems.size() != 1) return 0.0;
    auto stub = (*s)->NewStub();
    v1::PlanResponse late;
    {
      grpc::ClientContext ctx;
      SetDeadlineMs(&ctx, 30000);
      v1::PlanRequest r = (*s)->Request(problems[0], "dirt_ma", 1, 1);
      (*r.mutable_planner_params())["map_heuristic"] = "1";  // a cost-to-go over 1M cells too
      EXPECT_TRUE(stub->Plan(&ctx, r, &late).ok());
    }
    *late_ms = late.statistics().elapsed_s() * 1e3;
    v1::PlanResponse limited;
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 800);
    v1::PlanRequest request = (*s)->Request(problems[0], "dirt_rand", 60000, 1);
    request.set_max_iterations(1);
    EXPECT_TRUE(stub->Plan(&ctx, request, &limited).ok());
    return limited.statistics().effective_budget_ms();
  };
  double late_kept = 0, late_off = 0;
  const double kept = deadline_budget_after_a_late_plan(100, &late_kept);
  const double off = deadline_budget_after_a_late_plan(0, &late_off);
  std::printf(
      "late plans %.1f / %.1f ms; deadline-limited budgets %.1f (lateness kept back) / %.1f "
      "(off) ms\n",
      late_kept, late_off, kept, off);
  // 800 ms less the 10 ms margin, 2 % and the timeout's rounding (2 ms), less transit.
  EXPECT_GT(off, 800 - 10 - 16 - 2 - ThresholdMs(20));
  EXPECT_LE(off, 800 - 10 - 16);
  ASSERT_GT(late_kept, 3.0) << "the late plan was not late enough to see its lateness kept back";
  EXPECT_LE(kept, off - 0.5 * (late_kept - 1.0)) << "the lateness was not kept back";
  EXPECT_GE(kept, off - 100 - ThresholdMs(10)) << "more than --deadline-lateness-max-ms kept back";
}

// ---- Admission: a plan that finds every slot taken waits a little for one. ----

// A Plan call made asynchronously, for a test that has several in flight.
struct AsyncPlan {
  v1::PlanRequest request;
  grpc::ClientContext ctx;
  v1::PlanResponse response;
  grpc::Status status;
  std::atomic<bool> done{false};

  AsyncPlan(v1::Planner::Stub* stub, v1::PlanRequest r, double deadline_ms)
      : request(std::move(r)) {
    SetDeadlineMs(&ctx, deadline_ms);
    stub->async()->Plan(&ctx, &request, &response, [this](grpc::Status st) {
      status = std::move(st);
      done = true;
    });
  }
  // A call must not outlive its context: a test that stops early cancels it.
  ~AsyncPlan() {
    ctx.TryCancel();
    for (int i = 0; i < 30000 && !done.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
};

// One plan holding the only slot (30 s budget, no iteration cap: it ends when cancelled) and a
// server whose plans may wait up to `admission_wait_ms` for a slot.
class AdmissionTest : public ::testing::Test {
 protected:
  void StartWith(double admission_wait_ms) {
    ServerOptions options;
    options.max_inflight = 1;
    options.admission_wait_ms = admission_wait_ms;
    options.metrics_listen = "127.0.0.1:0";
    s_ = StartServer(options);
    ASSERT_NE(s_, nullptr);
    stub_ = s_->NewStub();
    problems_ = s_->Problems(1, 3, 8.0);
    ASSERT_EQ(problems_.size(), 1u);
    holder_ = std::make_unique<AsyncPlan>(stub_.get(),
                                          s_->Request(problems_[0], "dirt_ma", 30000, 1), 60000);
    WaitFor([&] { return inflight() >= 1; }, ThresholdMs(5000));
    ASSERT_EQ(inflight(), 1);
  }
  void TearDown() override {
    if (holder_ == nullptr) return;
    holder_->ctx.TryCancel();
    WaitFor([&] { return holder_->done.load(); }, ThresholdMs(10000));
    EXPECT_TRUE(holder_->done.load());
  }
  double inflight() { return s_->server().metrics().inflight_plans().Value(); }
  double waiting() { return s_->server().metrics().waiting_plans().Value(); }
  double waits(WaitResult r) { return s_->server().metrics().admission_wait_count(r); }
  // A short plan: 20 iterations.
  v1::PlanRequest Short() { return s_->Request(problems_[0], PlanChoice{"dirt_rand", 1, 20}); }

  std::unique_ptr<LoopbackServer> s_;
  std::unique_ptr<v1::Planner::Stub> stub_;
  std::vector<plan::Problem> problems_;
  std::unique_ptr<AsyncPlan> holder_;
};

// A plan that arrives while the only slot is still taken (the holder's client gives up on it, as
// a client whose deadline passed does) is served when the slot frees, not refused.
TEST_F(AdmissionTest, APlanArrivingWhileTheSlotIsTakenIsServedWhenItFrees) {
  StartWith(60000);
  AsyncPlan next(stub_.get(), Short(), 60000);
  WaitFor([&] { return waiting() >= 1; }, ThresholdMs(5000));
  ASSERT_EQ(waiting(), 1);
  ASSERT_FALSE(next.done.load());
  holder_->ctx.TryCancel();
  WaitFor([&] { return next.done.load(); }, ThresholdMs(30000));
  ASSERT_TRUE(next.done.load());
  EXPECT_TRUE(next.status.ok()) << next.status.error_code() << " " << next.status.error_message();
  EXPECT_EQ(next.response.statistics().iterations(), 20u);
  EXPECT_EQ(waits(WaitResult::kAdmitted), 1);
  EXPECT_EQ(waiting(), 0);
  EXPECT_EQ(s_->server().metrics().rejected_count(RejectReason::kCapacity), 0);
}

// Overload is still refused: with the slot taken and one plan waiting (at most --max-inflight
// wait), every further plan is refused with RESOURCE_EXHAUSTED at once, while the holder and the
// waiting plan are both still unanswered; the waiting one is served afterwards.
TEST_F(AdmissionTest, AFloodBeyondTheSlotsAndTheWaitingRoomIsRefusedAtOnce) {
  StartWith(60000);
  AsyncPlan waiter(stub_.get(), Short(), 60000);
  WaitFor([&] { return waiting() >= 1; }, ThresholdMs(5000));
  ASSERT_EQ(waiting(), 1);
  constexpr int kFlood = 6;
  std::vector<std::unique_ptr<AsyncPlan>> flood;
  for (int i = 0; i < kFlood; ++i) {
    flood.push_back(std::make_unique<AsyncPlan>(stub_.get(), Short(), 60000));
  }
  auto all_done = [&] {
    for (const auto& f : flood) {
      if (!f->done.load()) return false;
    }
    return true;
  };
  WaitFor(all_done, ThresholdMs(5000));  // long before any wait (60 s) could end
  ASSERT_TRUE(all_done());
  for (const auto& f : flood) {
    EXPECT_EQ(f->status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_THAT(f->status.error_message(), HasSubstr("busy"));
  }
  EXPECT_FALSE(holder_->done.load());
  EXPECT_FALSE(waiter.done.load());
  EXPECT_EQ(s_->server().metrics().rejected_count(RejectReason::kCapacity), kFlood);
  holder_->ctx.TryCancel();
  WaitFor([&] { return waiter.done.load(); }, ThresholdMs(30000));
  EXPECT_TRUE(waiter.status.ok()) << waiter.status.error_message();
}

// A wait is bounded: with the slot held throughout, the plan is refused once its wait is over,
// not before.
TEST_F(AdmissionTest, AWaitEndsAtItsLimit) {
  constexpr double kWaitMs = 200;
  StartWith(kWaitMs);
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 60000);
  v1::PlanResponse response;
  const Clock::time_point t0 = Clock::now();
  const grpc::Status st = stub_->Plan(&ctx, Short(), &response);
  const double ms = MsSince(t0);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  EXPECT_GE(ms, kWaitMs - 1) << "refused before its wait was over";
  EXPECT_LT(ms, ThresholdMs(kWaitMs + 2000));
  EXPECT_EQ(waits(WaitResult::kRefused), 1);
  EXPECT_EQ(s_->server().metrics().rejected_count(RejectReason::kCapacity), 1);
  EXPECT_FALSE(holder_->done.load()) << "the slot was held throughout";
}

// A waiting plan whose client cancels leaves the queue at once, not when its wait (60 s) ends.
TEST_F(AdmissionTest, AWaitingPlanWhoseClientCancelsLeavesTheQueue) {
  StartWith(60000);
  AsyncPlan cancelled(stub_.get(), Short(), 60000);
  WaitFor([&] { return waiting() >= 1; }, ThresholdMs(5000));
  ASSERT_EQ(waiting(), 1);
  cancelled.ctx.TryCancel();
  WaitFor([&] { return waits(WaitResult::kCancelled) >= 1; }, ThresholdMs(5000));
  EXPECT_EQ(waits(WaitResult::kCancelled), 1)
      << "admitted " << waits(WaitResult::kAdmitted) << " refused " << waits(WaitResult::kRefused)
      << " rejected " << s_->server().metrics().rejected_count(RejectReason::kCapacity) << " done "
      << cancelled.done.load() << " code " << cancelled.status.error_code() << " inflight "
      << inflight();
  EXPECT_EQ(waiting(), 0);
  WaitFor([&] { return cancelled.done.load(); }, ThresholdMs(5000));
  EXPECT_EQ(cancelled.status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_FALSE(holder_->done.load()) << "the slot was held throughout";
}

// A plan that waited plans only for what its client's deadline still leaves: with a 3 s deadline
// and a wait of about 0.5 s it is answered OK before the deadline, its effective budget lowered
// by the wait.
TEST_F(AdmissionTest, APlanThatWaitedKeepsItsClientsDeadline) {
  StartWith(60000);
  constexpr double kDeadlineMs = 3000;
  AsyncPlan waiter(stub_.get(), s_->Request(problems_[0], "dirt_ma", 60000, 2), kDeadlineMs);
  const Clock::time_point sent = Clock::now();
  WaitFor([&] { return waiting() >= 1; }, ThresholdMs(1000));
  ASSERT_EQ(waiting(), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  holder_->ctx.TryCancel();
  WaitFor([&] { return waiter.done.load(); }, kDeadlineMs + ThresholdMs(5000));
  ASSERT_TRUE(waiter.done.load());
  const double answered_ms = MsSince(sent);
  ASSERT_TRUE(waiter.status.ok()) << waiter.status.error_code() << " "
                                  << waiter.status.error_message() << " after " << answered_ms
                                  << " ms";
  EXPECT_LT(answered_ms, kDeadlineMs);
  const double effective_ms = waiter.response.statistics().effective_budget_ms();
  EXPECT_LT(effective_ms, kDeadlineMs - 500) << "the budget did not shrink by the wait";
  EXPECT_GT(effective_ms, 0.0);
}

// The value of the series `series` (name and labels exactly as the exposition writes them) on a
// Prometheus text page, or -1 when the page has no such line.
double SeriesOnPage(const std::string& page, const std::string& series) {
  for (std::size_t at = page.find(series + " "); at != std::string::npos;
       at = page.find(series + " ", at + 1)) {
    if (at != 0 && page[at - 1] != '\n') continue;
    return std::strtod(page.c_str() + at + series.size() + 1, nullptr);
  }
  return -1;
}

// The admission metrics as /metrics serves them over HTTP: one plan waiting (the gauge at 1 while
// it waits), then admitted when the slot frees (the admitted counter and the wait histogram count
// it, the gauge is back at 0), then one refused when its wait ends.
TEST_F(AdmissionTest, TheAdmissionMetricsAreServedOnMetrics) {
  StartWith(300);
  const int port = s_->server().metrics_port();
  ASSERT_GT(port, 0);
  const auto page = [&] { return HttpGet(port, "/metrics"); };
  EXPECT_EQ(SeriesOnPage(page(), "lcplan_admission_waiting"), 0);
  {
    AsyncPlan waiter(stub_.get(), Short(), 60000);
    WaitFor([&] { return waiting() >= 1; }, ThresholdMs(5000));
    ASSERT_EQ(waiting(), 1);
    EXPECT_EQ(SeriesOnPage(page(), "lcplan_admission_waiting"), 1);
    holder_->ctx.TryCancel();
    WaitFor([&] { return waiter.done.load(); }, ThresholdMs(30000));
    ASSERT_TRUE(waiter.done.load());
    EXPECT_TRUE(waiter.status.ok()) << waiter.status.error_message();
  }
  std::string text = page();
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_waits_total{result=\"admitted\"}"), 1) << text;
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_waits_total{result=\"refused\"}"), 0);
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_wait_seconds_count"), 1);
  EXPECT_GT(SeriesOnPage(text, "lcplan_admission_wait_seconds_sum"), 0);
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_waiting"), 0);

  // The slot taken again for good: a plan that waits its 300 ms out is refused.
  holder_ = std::make_unique<AsyncPlan>(stub_.get(), s_->Request(problems_[0], "dirt_ma", 30000, 1),
                                        60000);
  WaitFor([&] { return inflight() >= 1; }, ThresholdMs(5000));
  ASSERT_EQ(inflight(), 1);
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 60000);
  v1::PlanResponse response;
  EXPECT_EQ(stub_->Plan(&ctx, Short(), &response).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  text = page();
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_waits_total{result=\"refused\"}"), 1) << text;
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_wait_seconds_count"), 2);
  EXPECT_EQ(SeriesOnPage(text, "lcplan_admission_waiting"), 0);
}

TEST(ServerLifecycleTest, ShutdownDrainsThenCancels) {
  ServerOptions options;
  options.shutdown_grace_ms = 600;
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
  EXPECT_LT(MsSince(t0), ThresholdMs(200)) << "NOT_SERVING at once";
  grpc::ClientContext late;
  SetDeadlineMs(&late, 5000);
  v1::PlanResponse late_response;
  const grpc::Status late_status = stub->Plan(&late, request, &late_response);
  EXPECT_EQ(late_status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(late_status.error_message(), HasSubstr("draining"));
  // Streams and Predict are refused too while the server drains (by the server, not for want of
  // a connection: the message says why).
  {
    grpc::ClientContext sctx;
    SetDeadlineMs(&sctx, 5000);
    auto reader = stub->PlanStream(&sctx, request);
    v1::PlanProgress progress;
    EXPECT_FALSE(reader->Read(&progress));
    const grpc::Status st = reader->Finish();
    EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE);
    EXPECT_THAT(st.error_message(), HasSubstr("draining"));
  }
  {
    grpc::ClientContext pctx;
    SetDeadlineMs(&pctx, 5000);
    v1::PredictRequest predict;
    predict.set_model(s->model());
    v1::PredictQuery* q = predict.add_queries();
    StateToProto(problems[0].start, s->World().robot, q->mutable_state());
    StateToProto(problems[0].start, s->World().robot, q->mutable_waypoint());
    v1::PredictResponse predicted;
    const grpc::Status st = stub->Predict(&pctx, predict, &predicted);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE);
    EXPECT_THAT(st.error_message(), HasSubstr("draining"));
  }
  stopper.join();
  const double stop_ms = MsSince(t0);
  EXPECT_GE(stop_ms, 550) << "in-flight plans get the grace period";
  EXPECT_LT(stop_ms, ThresholdMs(3000));
  WaitFor([&] { return done.load(); }, 5000);
  ASSERT_TRUE(done.load());
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.outcome(), v1::OUTCOME_CANCELLED) << "cancelled after the grace period";
}

// A plan that ends (its iteration cap) inside the grace period finishes normally: OK with its
// own outcome, not cancelled, and the shutdown returns when it is done, long before the grace.
TEST(ServerLifecycleTest, ShutdownLetsAPlanFinishInsideTheGrace) {
  ServerOptions options;
  options.shutdown_grace_ms = 60000;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  auto stub = s->NewStub();
  const auto problems = s->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  const v1::PlanRequest request = s->Request(problems[0], PlanChoice{"dirt_ma", 1, 20000});
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 120000);
  v1::PlanResponse response;
  std::atomic<bool> done{false};
  grpc::Status status;
  stub->async()->Plan(&ctx, &request, &response, [&](grpc::Status st) {
    status = st;
    done = true;
  });
  WaitFor([&] { return s->server().metrics().inflight_plans().Value() >= 1; }, 5000);
  ASSERT_FALSE(done.load()) << "the plan must still run when the shutdown starts";
  const Clock::time_point t0 = Clock::now();
  s->server().Shutdown();
  EXPECT_LT(MsSince(t0), 30000) << "the shutdown waits for the plan, not for the grace";
  WaitFor([&] { return done.load(); }, 5000);
  ASSERT_TRUE(done.load());
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_NE(response.outcome(), v1::OUTCOME_CANCELLED);
  EXPECT_EQ(response.statistics().iterations(), 20000u) << "the plan ran to its cap";
}

// PlanStream takes a planner slot like Plan: at --max-inflight 1 a running stream refuses both;
// Predict, ListMaps and ListModels do not need a slot and are answered at capacity.
TEST(ServerLifecycleTest, StreamsTakeASlotAndPredictAndListsAreAnsweredAtCapacity) {
  ServerOptions options;
  options.max_inflight = 1;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  auto stub = s->NewStub();
  const auto problems = s->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  const v1::PlanRequest request = s->Request(problems[0], "dirt_ma", 30000, 1);
  grpc::ClientContext stream_ctx;
  SetDeadlineMs(&stream_ctx, 60000);
  std::atomic<bool> stream_done{false};
  std::thread streamer([&] {
    auto reader = stub->PlanStream(&stream_ctx, request);
    v1::PlanProgress progress;
    while (reader->Read(&progress)) {
    }
    reader->Finish();
    stream_done = true;
  });
  WaitFor([&] { return s->server().metrics().inflight_plans().Value() >= 1; }, 5000);
  ASSERT_EQ(s->server().metrics().inflight_plans().Value(), 1);

  v1::PlanResponse response;
  grpc::ClientContext plan_ctx;
  SetDeadlineMs(&plan_ctx, 5000);
  EXPECT_EQ(stub->Plan(&plan_ctx, request, &response).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 5000);
    auto reader = stub->PlanStream(&ctx, request);
    v1::PlanProgress progress;
    EXPECT_FALSE(reader->Read(&progress));
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  EXPECT_EQ(s->server().metrics().rejected_count(RejectReason::kCapacity), 2);
  {
    v1::PredictRequest predict;
    predict.set_model(s->model());
    v1::PredictQuery* q = predict.add_queries();
    StateToProto(problems[0].start, s->World().robot, q->mutable_state());
    StateToProto(problems[0].start, s->World().robot, q->mutable_waypoint());
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 5000);
    v1::PredictResponse predicted;
    const grpc::Status st = stub->Predict(&ctx, predict, &predicted);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_EQ(predicted.predictions_size(), 1);
  }
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 5000);
    v1::ListMapsResponse maps;
    EXPECT_TRUE(stub->ListMaps(&ctx, {}, &maps).ok());
    EXPECT_EQ(maps.maps_size(), 1);
  }
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 5000);
    v1::ListModelsResponse models;
    EXPECT_TRUE(stub->ListModels(&ctx, {}, &models).ok());
    EXPECT_EQ(models.models_size(), 1);
  }
  EXPECT_FALSE(stream_done.load()) << "the stream held the slot throughout";
  stream_ctx.TryCancel();
  streamer.join();
}

// The slot is free before the reply: a client planning back to back at --max-inflight 1 with no
// admission wait is never refused, with Plan or PlanStream.
TEST(ServerLifecycleTest, BackToBackPlansAtMaxInflightOneAreNeverRefused) {
  ServerOptions options;
  options.max_inflight = 1;
  options.admission_wait_ms = 0;  // a slot freed late is refused, not waited for
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  auto stub = s->NewStub();
  const auto problems = s->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  const v1::PlanRequest request = s->Request(problems[0], PlanChoice{"dirt_rand", 1, 20});
  for (int i = 0; i < 30; ++i) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 30000);
    grpc::Status status;
    if (i % 2 == 0) {
      v1::PlanResponse response;
      status = stub->Plan(&ctx, request, &response);
    } else {
      auto reader = stub->PlanStream(&ctx, request);
      v1::PlanProgress progress;
      while (reader->Read(&progress)) {
      }
      status = reader->Finish();
    }
    EXPECT_TRUE(status.ok()) << "call " << i << ": " << status.error_code() << " "
                             << status.error_message();
  }
  EXPECT_EQ(s->server().metrics().rejected_count(RejectReason::kCapacity), 0);
  EXPECT_EQ(AdmissionWaits(*s), 0) << "no call waited for a slot";
}

// A PlanStream client that never reads. Its channel buffers little (HTTP/2 lookahead 16 kB, no
// window growth by BDP probing), so the server's writes stall once the stream's window is full,
// as they would for any client after its buffers fill. The server then holds the message being
// written and the latest improvement only (each newer one replaces the one waiting), and the
// plan's slot is free when the plan ends (its iteration cap) although the stream is still open.
// When the client reads at last it gets the improvements sent before the stall, the latest one and
// the final: fewer than were found.
TEST(ServerLifecycleTest, UnreadStreamKeepsOnlyTheLatestImprovementAndFreesItsSlotAtItsEnd) {
  constexpr std::uint64_t kStreamIterations = 20000;
  ServerOptions options;
  options.max_inflight = 1;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 16 * 1024);
  auto stub = v1::Planner::NewStub(
      grpc::CreateCustomChannel(s->address(), grpc::InsecureChannelCredentials(), args));
  const auto problems = s->SolvableProblems(1, 3, 8.0, PlanChoice{"dirt_ma", 5, 3000});
  ASSERT_EQ(problems.size(), 1u);
  // An iteration cap ends the plan (the same improvements on any machine; the budget never ends
  // it), long after the client has stopped reading.
  v1::PlanRequest request = s->Request(problems[0], PlanChoice{"dirt_ma", 5, kStreamIterations});
  request.set_sample_period_s(0.1);
  grpc::ClientContext stream_ctx;
  SetDeadlineMs(&stream_ctx, 120000);
  auto reader = stub->PlanStream(&stream_ctx, request);
  const auto inflight = [&] { return s->server().metrics().inflight_plans().Value(); };
  WaitFor([&] { return inflight() >= 1; }, ThresholdMs(5000));
  if (inflight() != 1) {
    const grpc::Status st = reader->Finish();
    FAIL() << "the stream is not planning: " << st.error_code() << " " << st.error_message();
  }

  // Freed when the plan ends: the next plan at --max-inflight 1 is admitted while nothing is read.
  WaitFor([&] { return inflight() == 0; }, ThresholdMs(60000));
  EXPECT_EQ(inflight(), 0) << "the unread stream still holds the slot after its plan ended";
  {
    v1::PlanResponse response;
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 30000);
    const grpc::Status st =
        stub->Plan(&ctx, s->Request(problems[0], PlanChoice{"dirt_rand", 1, 20}), &response);
    EXPECT_TRUE(st.ok()) << st.error_code() << " " << st.error_message();
  }
  EXPECT_EQ(s->server().metrics().rejected_count(RejectReason::kCapacity), 0);

  std::vector<v1::Improvement> improvements;
  v1::PlanResponse final_response;
  v1::PlanProgress progress;
  for (int messages = 0; messages < 10000 && reader->Read(&progress); ++messages) {
    if (progress.has_improvement()) improvements.push_back(progress.improvement());
    if (progress.has_final()) final_response = progress.final();
  }
  const grpc::Status finished = reader->Finish();
  ASSERT_TRUE(finished.ok()) << finished.error_code() << " " << finished.error_message();
  ASSERT_EQ(final_response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << final_response.message();
  const int found = final_response.statistics().cost_trace_size();
  EXPECT_EQ(final_response.statistics().iterations(), kStreamIterations);
  ASSERT_GE(found, 5) << "too few improvements within the cap to see them replaced";
  // Seen: 2 of 18 (the one in flight at the stall and the latest); 3 allows one more small one
  // before the stall.
  EXPECT_LE(improvements.size(), 3u) << "of " << found << " improvements found";
  ASSERT_FALSE(improvements.empty());
  EXPECT_DOUBLE_EQ(improvements.back().sample().cost_s(), final_response.statistics().cost_s())
      << "the latest improvement is the one kept";
}

// The counters add up: every started RPC is handled with exactly one code, and every plan that
// ran (not refused) has exactly one outcome.
TEST(ServerLifecycleTest, MetricsAddUp) {
  ServerOptions options;
  options.max_inflight = 1;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  auto stub = s->NewStub();
  const auto problems = s->Problems(2, 3, 8.0);
  ASSERT_EQ(problems.size(), 2u);
  int plans_run = 0;
  auto plan = [&](const v1::PlanRequest& r, bool runs) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 30000);
    v1::PlanResponse response;
    stub->Plan(&ctx, r, &response);
    plans_run += runs;
  };
  plan(s->Request(problems[0], PlanChoice{"dirt_ma", 1, 200}), true);
  plan(s->Request(problems[1], PlanChoice{"dirt_rand", 2, 1}), true);
  v1::PlanRequest bad = s->Request(problems[0], PlanChoice{});
  bad.set_map("Atlantis");
  plan(bad, false);
  bad = s->Request(problems[0], PlanChoice{});
  bad.set_budget_ms(-1);
  plan(bad, false);
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 30000);
    auto reader = stub->PlanStream(&ctx, s->Request(problems[1], PlanChoice{"dirt_lc", 3, 100}));
    v1::PlanProgress progress;
    while (reader->Read(&progress)) {
    }
    reader->Finish();
    ++plans_run;
  }
  for (int i = 0; i < 3; ++i) {
    grpc::ClientContext ctx;
    v1::ListMapsResponse maps;
    stub->ListMaps(&ctx, {}, &maps);
  }
  {
    grpc::ClientContext ctx;
    v1::PredictRequest predict;
    predict.set_model("nope");
    v1::PredictResponse predicted;
    stub->Predict(&ctx, predict, &predicted);
  }
  // Handled is counted just before the reply; wait until every call is.
  const double started = Metric(*s, "grpc_server_started_total");
  EXPECT_EQ(started, 9);
  WaitFor([&] { return Metric(*s, "grpc_server_handled_total") >= started; }, 2000);
  EXPECT_EQ(Metric(*s, "grpc_server_handled_total"), started);
  for (const char* method : {"Plan", "PlanStream", "Predict", "ListMaps", "ListModels"}) {
    EXPECT_EQ(Metric(*s, "grpc_server_handled_total", {{"grpc_method", method}}),
              Metric(*s, "grpc_server_started_total", {{"grpc_method", method}}))
        << method;
    EXPECT_EQ(Metric(*s, "grpc_server_handling_seconds", {{"grpc_method", method}}),
              Metric(*s, "grpc_server_started_total", {{"grpc_method", method}}))
        << method;
  }
  EXPECT_EQ(Outcomes(*s), plans_run);
  EXPECT_EQ(Metric(*s, "lcplan_plan_iterations"), plans_run);
  EXPECT_EQ(Metric(*s, "lcplan_rejected_total"), 2);
  EXPECT_EQ(Metric(*s, "lcplan_inflight_plans"), 0);
}

// Start-up refuses what it cannot serve, naming the file or directory: an empty models or maps
// directory, a map bundle with a flipped byte, a model with a flipped byte (its checksum).
TEST(ServerLifecycleTest, StartUpRefusesEmptyDirectoriesAndCorruptArtifacts) {
  const ArtifactChoice artifacts = DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR);
  const std::filesystem::path model =
      std::filesystem::path(artifacts.models_dir) / (artifacts.model + ".lcm");
  const std::filesystem::path bundle =
      std::filesystem::path(artifacts.maps_dir) / (artifacts.map + ".lcmap");
  ASSERT_TRUE(std::filesystem::exists(model)) << model;
  ASSERT_TRUE(std::filesystem::exists(bundle)) << bundle;
  struct Case {
    const char* name;
    bool with_model, with_map, corrupt_model, corrupt_map;
    const char* message_part;
  };
  const Case cases[] = {
      {"no models", false, true, false, false, "no *.lcm files"},
      {"no maps", true, false, false, false, "no *.lcmap files"},
      {"corrupt model", true, true, true, false, "broken.lcm"},
      {"corrupt map", true, true, false, true, "broken.lcmap"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    const std::filesystem::path models = dir.path() / "models", maps = dir.path() / "maps";
    std::filesystem::create_directories(models);
    std::filesystem::create_directories(maps);
    if (c.with_model) {
      if (c.corrupt_model) {
        WriteCorruptCopy(model, models / "broken.lcm", -5);
      } else {
        std::filesystem::copy_file(model, models / "m.lcm");
      }
    }
    if (c.with_map) {
      if (c.corrupt_map) {
        WriteCorruptCopy(bundle, maps / "broken.lcmap", -5);
      } else {
        std::filesystem::copy_file(bundle, maps / "b.lcmap");
      }
    }
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.log_requests = false;
    options.models_dir = models.string();
    options.maps_dir = maps.string();
    options.strict_artifacts = true;  // the default skips bad files (server_hardening_test)
    auto started = LcplanServer::Start(options);
    ASSERT_FALSE(started.ok());
    EXPECT_THAT(std::string(started.status().message()), HasSubstr(c.message_part));
  }
}

TEST(ServerLifecycleTest, BadArtifactStopsStartUpNamingTheFile) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "models");
  std::filesystem::create_directories(dir.path() / "maps");
  WriteFile(dir.path() / "models" / "broken.lcm", "not an artifact");
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.models_dir = (dir.path() / "models").string();
  options.maps_dir = (dir.path() / "maps").string();
  options.strict_artifacts = true;  // the default skips bad files (server_hardening_test)
  auto s = LcplanServer::Start(options);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(std::string(s.status().message()), HasSubstr("broken.lcm"));
}

}  // namespace
}  // namespace lcplan::server
