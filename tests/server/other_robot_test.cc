// Bring your own robot: a small model trained here for a robot that is not a shipped one (0.4 m
// track, wheel speeds up to 1.0 m/s, from a robot file) plans through a real server on a shipped
// map; every trajectory obeys that robot's limits when re-propagated with its parameters (and
// would not pass as the shipped robot's). A model for another footprint than the bundle's is
// refused with FAILED_PRECONDITION naming both radii.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/learn/controller.h"
#include "lcplan/train/datagen.h"
#include "lcplan/train/robot_file.h"
#include "lcplan/train/train.h"
#include "server/convert.h"
#include "tests/support/check_trajectory.h"
#include "tests/support/loopback_server.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kRobotFile[] = R"(
name: quick
system: first_order
track_width_m: 0.4
wheel_speed_max_mps: 1.0
step_s: 0.1
min_steps: 5
max_steps: 50
footprint_radius_m: 0.3   # the shipped bundles' radius
)";

constexpr char kMap[] = "Berlin_0_256";

// The robot file's model: few controls and epochs, so it trains in seconds.
v1::ControllerModel TrainQuickModel(const train::RobotDescription& robot) {
  train::DatagenOptions d;
  d.controls = 60000;
  d.probes = 500;
  d.seed = 3;
  absl::StatusOr<v1::ControlDataset> data = train::GenerateDataset(robot.robot, d);
  EXPECT_TRUE(data.ok()) << data.status();
  *data->mutable_robot() = train::ToProto(robot);
  train::TrainOptions t;
  t.max_epochs = 30;
  t.seed = 3;
  absl::StatusOr<train::TrainResult> trained = train::TrainController(*data, t);
  EXPECT_TRUE(trained.ok()) << trained.status();
  return trained->model;
}

class OtherRobotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<train::RobotDescription> robot = train::ParseRobotFile(kRobotFile, "quick.yaml");
    ASSERT_TRUE(robot.ok()) << robot.status();
    robot_ = new train::RobotDescription(*robot);
    models_ = new TempDir;
    model_ = new v1::ControllerModel(TrainQuickModel(*robot_));
    ASSERT_TRUE(artifact::WriteArtifact((models_->path() / "quick.lcm").string(), *model_).ok());
    ServerOptions options;
    options.log_requests = false;
    options.max_inflight = 2;
    absl::StatusOr<std::unique_ptr<LoopbackServer>> s = LoopbackServer::Start(
        {"quick", kMap, models_->path().string(), std::string(LCPLAN_BINARY_DIR) + "/maps"},
        options);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = s->release();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete model_;
    delete models_;
    delete robot_;
  }
  void SetUp() override { ASSERT_NE(server_, nullptr); }

  static train::RobotDescription* robot_;
  static TempDir* models_;
  static v1::ControllerModel* model_;
  static LoopbackServer* server_;
};
train::RobotDescription* OtherRobotTest::robot_ = nullptr;
TempDir* OtherRobotTest::models_ = nullptr;
v1::ControllerModel* OtherRobotTest::model_ = nullptr;
LoopbackServer* OtherRobotTest::server_ = nullptr;

TEST_F(OtherRobotTest, ListModelsReportsTheRobotFromTheFile) {
  auto stub = server_->NewStub();
  grpc::ClientContext ctx;
  v1::ListModelsResponse response;
  ASSERT_TRUE(stub->ListModels(&ctx, {}, &response).ok());
  ASSERT_EQ(response.models_size(), 1);
  const v1::ModelInfo& m = response.models(0);
  EXPECT_EQ(m.robot_name(), "quick");
  EXPECT_EQ(m.track_width_m(), 0.4);
  EXPECT_EQ(m.wheel_speed_max_mps(), 1.0);
  EXPECT_EQ(m.footprint_radius_m(), 0.3);
  EXPECT_THAT(m.control_max(), ::testing::ElementsAre(1.0, 1.0));
}

// Each plan is ended by an iteration cap (the same answers on any machine). Every exact solution is
// checked by the independent checker (client/check) with this robot's parameters, as the robot
// file states them, on the map's own file; and fails that check with the shipped robot's.
TEST_F(OtherRobotTest, EveryTrajectoryObeysThisRobotsLimits) {
  constexpr std::uint64_t kIterations = 20000;
  check::Grid grid;
  std::string error;
  ASSERT_TRUE(lcplan::testing::ShippedCheckGrid(kMap, &grid, &error)) << error;
  check::RobotModel quick;  // kRobotFile
  quick.system = check::System::kFirstOrder;
  quick.track_m = 0.4;
  quick.wheel_speed_max_mps = 1.0;
  quick.radius_m = 0.3;
  const check::RobotModel shipped = lcplan::testing::ShippedCheckRobot(false);
  const std::vector<plan::Problem> problems = server_->Problems(6, 11, 8.0);
  ASSERT_EQ(problems.size(), 6u);
  auto stub = server_->NewStub();
  int solved = 0, not_the_shipped_robots = 0;
  double fastest_wheel_mps = 0.0;
  for (const plan::Problem& p : problems) {
    for (const char* planner : {"dirt_ma", "dirt_lc"}) {
      const v1::PlanRequest request =
          server_->Request(p, PlanChoice{planner, 5, kIterations, /*stop_at_first_solution=*/true});
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
      v1::PlanResponse response;
      const grpc::Status status = stub->Plan(&ctx, request, &response);
      ASSERT_TRUE(status.ok()) << status.error_message();
      if (response.outcome() != v1::OUTCOME_EXACT_SOLUTION) continue;
      ++solved;
      const v1::Trajectory& t = response.trajectory();
      EXPECT_EQ(lcplan::testing::IndependentCheckFailure(grid, quick, t, request), "")
          << planner;
      for (int i = 0; i < t.controls_size(); ++i) {
        ASSERT_EQ(t.controls(i).values_size(), 2);
        const double left = t.controls(i).values(0), right = t.controls(i).values(1);
        EXPECT_LE(std::abs(left), 1.0);
        EXPECT_LE(std::abs(right), 1.0);
        EXPECT_GE(t.durations_s(i), 0.5 - 1e-9);
        EXPECT_LE(t.durations_s(i), 5.0 + 1e-9);
        fastest_wheel_mps = std::max({fastest_wheel_mps, std::abs(left), std::abs(right)});
      }
      if (!lcplan::testing::IndependentCheckFailure(grid, shipped, t, request).empty()) {
        ++not_the_shipped_robots;
      }
    }
  }
  std::printf("%d of 12 plans solved within %llu iterations\n", solved,
              static_cast<unsigned long long>(kIterations));
  EXPECT_GE(solved, 10) << "of 12 plans";
  EXPECT_GT(fastest_wheel_mps, 0.7) << "the robot's extra speed is used";
  EXPECT_EQ(not_the_shipped_robots, solved) << "no trajectory passes as the shipped robot's";
}

TEST_F(OtherRobotTest, ModelForAnotherFootprintIsRefusedNamingBothRadii) {
  v1::ControllerModel narrow = *model_;
  narrow.mutable_robot()->set_footprint_radius_m(0.2);
  const fs::path file = fs::path(server_->server().options().models_dir) / "narrow.lcm";
  ASSERT_TRUE(artifact::WriteArtifact(file.string(), narrow).ok());
  ASSERT_EQ(server_->server().Reload().loaded, 1);
  const std::vector<plan::Problem> problems = server_->Problems(1, 2, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  auto stub = server_->NewStub();
  for (const char* planner : {"dirt_ma", "dirt_rand"}) {
    v1::PlanRequest request = server_->Request(problems[0], planner, 500, 1);
    request.set_model("narrow");
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    v1::PlanResponse response;
    const grpc::Status status = stub->Plan(&ctx, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << planner;
    EXPECT_THAT(status.error_message(), HasSubstr("radius 0.2 m"));
    EXPECT_THAT(status.error_message(), HasSubstr("radius 0.3 m"));
  }
  fs::remove(file);
  server_->server().Reload();
}

}  // namespace
}  // namespace lcplan::server
