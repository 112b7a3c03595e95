// PlanRequest.obstacles / safety_margin_m / occupancy end to end through a real server on
// 127.0.0.1: every bad input is INVALID_ARGUMENT naming the field; a plan among moving people is
// exact and clear of them at every instant (re-checked here from the wire, in the request's own
// world); Plan and PlanStream see the same world; the metrics count obstacles and patches; and a
// request without obstacles is answered byte for byte as before.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "lcplan/scene/scene.h"
#include "server/convert.h"
#include "tests/support/check_trajectory.h"
#include "tests/support/loopback_server.h"
#include "tests/support/scene_clearance.h"

namespace lcplan::server {
namespace {

using ::testing::HasSubstr;

class ObstaclesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ServerOptions options;
    options.log_requests = false;
    options.max_inflight = 2;
    options.max_obstacles = 8;
    auto s = LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s).release();
    problems_ = new std::vector<plan::Problem>(server_->SolvableProblems(2, 11, 15.0));
    ASSERT_FALSE(problems_->empty());
  }
  static void TearDownTestSuite() {
    delete problems_;
    delete server_;
  }

  static grpc::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return server_->NewStub()->Plan(&ctx, request, response);
  }

  // The request for problem i, ended by an iteration cap.
  static v1::PlanRequest Request(int i, std::uint64_t iterations = 3000) {
    PlanChoice choice;
    choice.max_iterations = iterations;
    return server_->Request((*problems_)[static_cast<size_t>(i)], choice);
  }

  // The error message of `request`, which must be refused with INVALID_ARGUMENT.
  static std::string Refusal(const v1::PlanRequest& request) {
    v1::PlanResponse response;
    const grpc::Status s = Plan(request, &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    return s.error_message();
  }

  static LoopbackServer* server_;
  static std::vector<plan::Problem>* problems_;
};
LoopbackServer* ObstaclesTest::server_ = nullptr;
std::vector<plan::Problem>* ObstaclesTest::problems_ = nullptr;

v1::Obstacle* AddDisc(v1::PlanRequest* r, double x, double y, double radius) {
  v1::Obstacle* o = r->add_obstacles();
  o->mutable_disc()->set_x_m(x);
  o->mutable_disc()->set_y_m(y);
  o->mutable_disc()->set_radius_m(radius);
  return o;
}

TEST_F(ObstaclesTest, EveryBadInputIsInvalidArgumentNamingTheField) {
  v1::PlanRequest r = Request(0);
  AddDisc(&r, 1, 1, 0.3);
  AddDisc(&r, NAN, 1, 0.3);
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[1].disc.x_m: is not finite"));
  r = Request(0);
  AddDisc(&r, 1, 1, 0.0);
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[0].disc.radius_m"));
  r = Request(0);
  v1::Obstacle* tri = r.add_obstacles();
  tri->mutable_polygon()->add_vertices()->set_x_m(1);
  tri->mutable_polygon()->add_vertices()->set_y_m(1);
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[0].polygon.vertices: 2 vertices"));
  r = Request(0);
  v1::Obstacle* bowtie = r.add_obstacles();
  for (auto [x, y] : {std::pair{0.0, 0.0}, {4.0, 0.0}, {0.0, 2.0}, {5.0, 3.0}}) {
    v1::Point2* p = bowtie->mutable_polygon()->add_vertices();
    p->set_x_m(x + 5);
    p->set_y_m(y + 5);
  }
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[0].polygon: the polygon is not simple"));
  r = Request(0);
  v1::Obstacle* walker = AddDisc(&r, 5, 5, 0.3);
  for (double t : {0.0, 1.0, 1.0}) {
    v1::TimedPoint* p = walker->mutable_path()->add_points();
    p->set_t_s(t);
    p->set_x_m(5 + t);
    p->set_y_m(5);
  }
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[0].path.points[2].t_s"));
  r = Request(0);
  walker = AddDisc(&r, 5, 5, 0.3);
  walker->mutable_velocity()->set_vx_mps(INFINITY);
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[0].velocity.vx_mps"));
  r = Request(0);
  r.add_obstacles()->set_id("no_shape");
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles[0]: no shape"));
  r = Request(0);
  for (int i = 0; i < 9; ++i) AddDisc(&r, 1 + i, 1, 0.2);
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles: 9 obstacles, more than the server's limit of 8"));
  r = Request(0);
  r.set_safety_margin_m(NAN);
  EXPECT_THAT(Refusal(r), HasSubstr("safety_margin_m"));
  r = Request(0);
  AddDisc(&r, 1, 1, 0.3)->mutable_velocity()->set_vx_mps(1.0);
  r.set_planner("sst");
  EXPECT_THAT(Refusal(r), HasSubstr("obstacles: moving obstacles need a planner"));

  auto patch = [](v1::PlanRequest* q) {
    v1::OccupancyGrid* g = q->mutable_occupancy();
    g->set_origin_x_m(2);
    g->set_origin_y_m(2);
    g->set_resolution_m(0.05);
    g->set_width(10);
    g->set_height(10);
    g->set_data(std::string(100, '\0'));
    return g;
  };
  r = Request(0);
  patch(&r)->set_data(std::string(99, '\0'));
  EXPECT_THAT(Refusal(r), HasSubstr("occupancy.data: 99 values, width * height is 100"));
  r = Request(0);
  patch(&r)->set_resolution_m(0);
  EXPECT_THAT(Refusal(r), HasSubstr("occupancy.resolution_m"));
  r = Request(0);
  patch(&r)->set_origin_x_m(-1000);
  EXPECT_THAT(Refusal(r), HasSubstr("wholly outside the map"));
  r = Request(0);
  std::string bad(100, '\0');
  bad[42] = static_cast<char>(-5);
  patch(&r)->set_data(bad);
  EXPECT_THAT(Refusal(r), HasSubstr("occupancy.data: cell 42"));
}

// The request's world, as the server builds it, for checking answers here.
plan::PlanWorld RequestWorld(const LoopbackServer& server, const v1::PlanRequest& request) {
  plan::PlanWorld world = server.World();
  absl::StatusOr<scene::SceneSpec> spec = SceneSpecFromRequest(request);
  EXPECT_TRUE(spec.ok()) << spec.status();
  EXPECT_TRUE(plan::SetScene(&world, *spec, {}).ok());
  return world;
}

// The brute-force scene clearance (tests/support/scene_clearance.h) of a wire trajectory.
double SmallestClearanceM(const plan::PlanWorld& world, const v1::Trajectory& wire) {
  absl::StatusOr<plan::Trajectory> t = TrajectoryFromProto(wire, world.robot, "trajectory");
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? lcplan::testing::SmallestSceneClearanceM(world, *t) : -INFINITY;
}

// People crossing the straight line from start to goal, each there when a robot at half its top
// speed would be.
void AddPeople(const plan::Problem& p, v1::PlanRequest* r) {
  const double dx = p.goal.x_m - p.start.x, dy = p.goal.y_m - p.start.y;
  const double len = std::hypot(dx, dy);
  for (int k = 1; k <= 4; ++k) {
    const double u = k / 5.0, at_s = u * len / 0.35;
    const double vx = -dy / len * 1.2, vy = dx / len * 1.2;  // across the line at 1.2 m/s
    v1::Obstacle* o =
        AddDisc(r, p.start.x + u * dx - vx * at_s, p.start.y + u * dy - vy * at_s, 0.3);
    o->set_id("person_" + std::to_string(k));
    o->mutable_velocity()->set_vx_mps(vx);
    o->mutable_velocity()->set_vy_mps(vy);
  }
  r->set_safety_margin_m(0.1);
}

TEST_F(ObstaclesTest, APlanAmongPeopleIsClearOfThemAtEveryInstantInPlanAndStream) {
  v1::PlanRequest r = Request(0, 20000);
  AddPeople((*problems_)[0], &r);
  const plan::PlanWorld world = RequestWorld(*server_, r);
  ASSERT_NE(world.scene, nullptr);
  const double before = server_->MetricValue("lcplan_plan_request_obstacles");
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(r, &response).ok());
  ASSERT_EQ(response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << response.message();
  EXPECT_GE(SmallestClearanceM(world, response.trajectory()), world.scene->robot().radius_m - 2e-3);
  // And by the independent checker (client/check: its own integrator and geometry), with the
  // request's start, goal and every person at every millisecond.
  check::Grid grid;
  std::string error;
  ASSERT_TRUE(lcplan::testing::ShippedCheckGrid(server_->map(), &grid, &error)) << error;
  const check::RobotModel robot =
      lcplan::testing::ShippedCheckRobot(server_->World().robot.state_dim() == 5);
  EXPECT_EQ(lcplan::testing::IndependentCheckFailure(grid, robot, response.trajectory(), r), "");
  EXPECT_EQ(server_->MetricValue("lcplan_plan_request_obstacles"), before + 1);

  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto reader = server_->NewStub()->PlanStream(&ctx, r);
  v1::PlanProgress progress;
  int improvements = 0;
  v1::PlanResponse final_response;
  while (reader->Read(&progress)) {
    if (progress.has_improvement()) {
      ++improvements;
      EXPECT_EQ(lcplan::testing::IndependentCheckFailure(grid, robot,
                                                         progress.improvement().trajectory(), r),
                "");
    } else {
      final_response = progress.final();
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_GE(improvements, 1);
  EXPECT_EQ(final_response.statistics().cost_s(), response.statistics().cost_s());
}

TEST_F(ObstaclesTest, APatchIsCountedAndBlocksLikeTheMap) {
  v1::PlanRequest r = Request(0);
  const plan::Problem& p = (*problems_)[0];
  // A fully occupied 1 m patch over the goal: GOAL_INVALID, naming the patch.
  v1::OccupancyGrid* g = r.mutable_occupancy();
  g->set_origin_x_m(p.goal.x_m - 0.5);
  g->set_origin_y_m(p.goal.y_m - 0.5);
  g->set_resolution_m(0.05);
  g->set_width(20);
  g->set_height(20);
  g->set_data(std::string(400, static_cast<char>(100)));
  const double before = server_->MetricValue("lcplan_plans_with_occupancy_total");
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(r, &response).ok());
  EXPECT_EQ(response.outcome(), v1::OUTCOME_GOAL_INVALID);
  EXPECT_THAT(response.message(), HasSubstr("the occupancy patch"));
  EXPECT_EQ(server_->MetricValue("lcplan_plans_with_occupancy_total"), before + 1);
  // The same patch free (0) changes nothing about the goal.
  g->set_data(std::string(400, '\0'));
  ASSERT_TRUE(Plan(r, &response).ok());
  EXPECT_EQ(response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << response.message();
}

TEST_F(ObstaclesTest, WithoutObstaclesTheAnswerIsByteIdentical) {
  const v1::PlanRequest plain = Request(1);
  v1::PlanRequest empty = plain;
  empty.set_safety_margin_m(0.0);
  empty.mutable_obstacles()->Clear();
  v1::PlanResponse a, b;
  ASSERT_TRUE(Plan(plain, &a).ok());
  ASSERT_TRUE(Plan(empty, &b).ok());
  ASSERT_EQ(a.outcome(), v1::OUTCOME_EXACT_SOLUTION);
  EXPECT_EQ(a.trajectory().SerializeAsString(), b.trajectory().SerializeAsString());
  EXPECT_EQ(a.statistics().iterations(), b.statistics().iterations());
}

// Replanning through the server: the previous answer as warm start from where the robot is now
// (its state 2 s along, from the answer's samples) comes back kept under a large margin, with
// its first solution at iteration 0; malformed warm starts are INVALID_ARGUMENT naming the field.
TEST_F(ObstaclesTest, AWarmStartIsKeptUnderALargeMarginAndBadOnesAreNamed) {
  v1::PlanRequest first = Request(1, 3000);
  first.set_sample_period_s(0.1);
  v1::PlanResponse answer;
  ASSERT_TRUE(Plan(first, &answer).ok());
  ASSERT_EQ(answer.outcome(), v1::OUTCOME_EXACT_SOLUTION);
  ASSERT_GT(answer.trajectory().samples_size(), 20);
  v1::PlanRequest replan = Request(1, 3000);
  *replan.mutable_start() = answer.trajectory().samples(20).state();
  *replan.mutable_warm_start() = answer.trajectory();
  replan.mutable_warm_start()->clear_samples();
  replan.set_warm_start_offset_s(2.0);
  replan.set_switch_margin(0.9);
  replan.set_seed(7);
  v1::PlanResponse again;
  ASSERT_TRUE(Plan(replan, &again).ok());
  ASSERT_EQ(again.outcome(), v1::OUTCOME_EXACT_SOLUTION) << again.message();
  EXPECT_EQ(again.warm_start().outcome(), v1::WARM_START_KEPT) << again.warm_start().reason();
  EXPECT_EQ(again.statistics().first_solution_iteration(), 0u);
  EXPECT_NEAR(again.statistics().cost_s(), answer.statistics().cost_s() - 2.0, 1e-9);
  EXPECT_NEAR(again.warm_start().valid_duration_s(), again.statistics().cost_s(), 1e-9);

  v1::PlanRequest bad = replan;
  bad.mutable_warm_start()->mutable_states(1)->add_values(1.0);  // one value too many
  EXPECT_THAT(Refusal(bad), HasSubstr("warm_start.states[1]"));
  bad = replan;
  bad.mutable_warm_start()->mutable_controls(0)->set_values(0, NAN);
  EXPECT_THAT(Refusal(bad), HasSubstr("warm_start.controls[0]"));
  bad = replan;
  bad.mutable_warm_start()->mutable_controls(0)->set_values(0, 50.0);
  EXPECT_THAT(Refusal(bad), HasSubstr("warm_start.controls[0]"));
  bad = replan;
  bad.mutable_warm_start()->set_durations_s(0, 0.0);
  EXPECT_THAT(Refusal(bad), HasSubstr("warm_start.durations_s[0]"));
  bad = replan;
  bad.set_warm_start_offset_s(answer.statistics().cost_s() + 5.0);
  EXPECT_THAT(Refusal(bad), HasSubstr("warm_start_offset_s"));
  bad = replan;
  bad.mutable_warm_start()->mutable_states(2)->set_values(
      0, answer.trajectory().states(2).values(0) + 1e-6);
  EXPECT_THAT(Refusal(bad), HasSubstr("warm_start.states[2]: does not re-propagate"));
  bad = replan;
  bad.set_switch_margin(1.5);
  EXPECT_THAT(Refusal(bad), HasSubstr("switch_margin"));
}

}  // namespace
}  // namespace lcplan::server
