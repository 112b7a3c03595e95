// Your map: a building floor plan in the ROS map_server format (generated here: PGM and PNG, 0.05
// m per pixel, origin (-12.5, -7.3) m) is bundled by the real lcplan-prep program, served by a
// real server on loopback and planned on with each shipped model, start and goal given in the
// map's frame. Every returned trajectory re-propagates (the core's validator) and is collision-free
// by the independent checker (client/check), which reads the PGM and YAML itself.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "client/check/trajectory_check.h"
#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "lcplan/bundle/bundle.h"
#include "server/convert.h"
#include "tests/support/building_map.h"
#include "tests/support/check_trajectory.h"
#include "tests/support/loopback_server.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Room to room through 1 m doors takes DIRT up to ~10^4 iterations; the cap, not the clock, ends
// a search.
constexpr std::uint64_t kMaxIterations = 20000;

// Runs lcplan-prep bundle on `map_file` into `out`; its exit status.
int Bundle(const fs::path& map_file, const fs::path& out) {
  const std::string cmd = std::string(LCPLAN_BINARY_DIR) + "/bin/lcplan-prep bundle '" +
                          map_file.string() + "' -o '" + out.string() + "' --radius-m 0.3 --json";
  return std::system(cmd.c_str());
}

class RosMapE2e : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    map_ = new testing::BuildingMap(testing::MakeBuildingMap());
    fs::create_directories(dir_->path() / "maps");
    testing::WriteBuildingMapFiles(*map_, dir_->path(), "building");
    ASSERT_EQ(Bundle(dir_->path() / "building.yaml", dir_->path() / "maps/building.lcmap"), 0);
    ASSERT_EQ(Bundle(dir_->path() / "building_png.yaml", dir_->path() / "maps/building_png.lcmap"),
              0);
  }
  static void TearDownTestSuite() {
    delete map_;
    delete dir_;
  }
  static TempDir* dir_;
  static testing::BuildingMap* map_;
};
TempDir* RosMapE2e::dir_ = nullptr;
testing::BuildingMap* RosMapE2e::map_ = nullptr;

TEST_F(RosMapE2e, PgmAndPngGiveTheSameBundleInTheMapFrame) {
  auto pgm = bundle::LoadBundle((dir_->path() / "maps/building.lcmap").string());
  auto png = bundle::LoadBundle((dir_->path() / "maps/building_png.lcmap").string());
  ASSERT_TRUE(pgm.ok()) << pgm.status();
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ((*pgm)->map().occupancy(), (*png)->map().occupancy());
  EXPECT_EQ((*pgm)->map().origin(), (map::MapOrigin{-12.5, -7.3}));
  EXPECT_EQ((*pgm)->map().width(), 480);
  EXPECT_EQ((*pgm)->resolution_m(), 0.05);
  // The unknown ring outside the building is blocked, the corridor free, in map coordinates.
  EXPECT_FALSE((*pgm)->collision().IsPositionValid(-12.3, 0.0));
  for (const testing::BuildingMap::Point& p : map_->places) {
    EXPECT_TRUE((*pgm)->collision().IsPositionValid(p.x_m, p.y_m)) << p.x_m << ", " << p.y_m;
  }
  EXPECT_EQ((*pgm)->free_space().LabelAt(map_->places[0].x_m, map_->places[0].y_m),
            (*pgm)->free_space().LabelAt(map_->places[1].x_m, map_->places[1].y_m));
}

TEST_P(RosMapE2e, PlansInTheMapFrameAreValidAndCollisionFree) {
  const std::string model = GetParam();
  const bool second = model == "second_order";
  ServerOptions options;
  options.log_requests = false;
  options.max_inflight = 2;
  auto started =
      LoopbackServer::Start({model, "building", std::string(LCPLAN_SOURCE_DIR) + "/models",
                             (dir_->path() / "maps").string()},
                            options);
  ASSERT_TRUE(started.ok()) << started.status();
  LoopbackServer& server = **started;
  auto stub = server.NewStub();
  {
    grpc::ClientContext ctx;
    v1::ListMapsResponse maps;
    ASSERT_TRUE(stub->ListMaps(&ctx, {}, &maps).ok());
    ASSERT_EQ(maps.maps_size(), 1);
    EXPECT_EQ(maps.maps(0).origin_x_m(), -12.5);
    EXPECT_EQ(maps.maps(0).origin_y_m(), -7.3);
  }
  check::Grid grid;
  std::string error;
  ASSERT_TRUE(check::LoadRosMapGrid((dir_->path() / "building.yaml").string(), &grid, &error))
      << error;
  check::RobotModel robot;
  robot.system = second ? check::System::kSecondOrder : check::System::kFirstOrder;

  // Room to room through the doors, named in the map frame, and seeded problems.
  std::vector<plan::Problem> problems;
  const auto& places = map_->places;
  for (size_t i = 0; i + 1 < places.size(); ++i) {
    plan::Problem p;
    p.start.x = places[i].x_m;
    p.start.y = places[i].y_m;
    p.goal.x_m = places[i + 1].x_m;
    p.goal.y_m = places[i + 1].y_m;
    p.goal.tolerance_m = 0.5;
    problems.push_back(p);
  }
  for (const plan::Problem& p : server.Problems(3, 5, 6.0)) problems.push_back(p);
  const plan::PlanWorld world = server.World();
  int with_trajectory = 0, exact = 0;
  for (const plan::Problem& p : problems) {
    EXPECT_LT(p.start.x, 11.5);
    EXPECT_GE(p.start.x, -12.5);
    for (const char* planner : {"dirt_ma", "dirt_lc"}) {
      PlanChoice choice;
      choice.planner = planner;
      choice.max_iterations = kMaxIterations;
      choice.seed = 3;
      choice.stop_at_first_solution = true;
      v1::PlanRequest request = server.Request(p, choice);
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
      v1::PlanResponse response;
      const grpc::Status status = stub->Plan(&ctx, request, &response);
      ASSERT_TRUE(status.ok()) << status.error_message();
      if (response.trajectory().states_size() == 0) continue;
      ++with_trajectory;
      exact += response.outcome() == v1::OUTCOME_EXACT_SOLUTION;
      const absl::StatusOr<plan::Trajectory> t =
          TrajectoryFromProto(response.trajectory(), world.robot, "trajectory");
      ASSERT_TRUE(t.ok()) << t.status();
      const plan::GoalSpec* goal =
          response.outcome() == v1::OUTCOME_EXACT_SOLUTION ? &p.goal : nullptr;
      const absl::Status valid = plan::ValidateTrajectory(world, *t, goal);
      EXPECT_TRUE(valid.ok()) << model << " " << planner << ": " << valid;
      const check::CheckResult c =
          check::CheckTrajectory(grid, robot, testing::ToCheckTrajectory(*t, second));
      EXPECT_EQ(c.verdict, check::Verdict::kValid) << model << " " << planner << ": " << c.detail;
      EXPECT_GE(c.min_clearance_m, robot.radius_m - 1e-4);
    }
  }
  EXPECT_GE(with_trajectory, 14) << "of 16 plans";
  EXPECT_GE(exact, 8) << "of 16 plans";
  std::printf("%s: %d trajectories checked, %d exact\n", model.c_str(), with_trajectory, exact);

  // Outside the map's frame: refused, naming the map's extent.
  plan::Problem outside = problems[0];
  outside.start.x = 0.5 * (11.5 + 20.0);
  grpc::ClientContext ctx;
  v1::PlanResponse response;
  const grpc::Status status =
      stub->Plan(&ctx, server.Request(outside, "dirt_ma", 100, 1), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("x -12.5..11.5 m, y -7.3..6.7 m"));
}

INSTANTIATE_TEST_SUITE_P(Models, RosMapE2e, ::testing::Values("first_order", "second_order"));

}  // namespace
}  // namespace lcplan::server
