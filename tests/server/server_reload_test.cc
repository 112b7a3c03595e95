// Reloading artifacts without a restart, in-process on 127.0.0.1:0: a bundle added to --maps is
// served after a reload, a model replaced by a corrupt file keeps its old version serving, removed
// artifacts disappear, plans in flight during a reload finish with the artifacts they started
// with, health stays SERVING, and the metrics count reloads and failures. (The SIGHUP path of
// the program itself: reload_sighup_test.py.)
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "server/convert.h"
#include "tests/support/check_trajectory.h"
#include "tests/support/loopback_server.h"

namespace lcplan::server {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;

// A second shipped map, added while the server runs.
constexpr char kAddedMapSource[] = "Boston_0_256";
constexpr char kAddedMap[] = "added_city";

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

bool WaitFor(const std::function<bool()>& pred, double timeout_ms) {
  const Clock::time_point t0 = Clock::now();
  while (!pred()) {
    if (MsSince(t0) > timeout_ms) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::unique_ptr<LoopbackServer> StartServer(ServerOptions options = {}) {
  options.log_requests = false;
  options.max_inflight = 2;
  auto s = LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *std::move(s) : nullptr;
}

fs::path ModelFile(LoopbackServer& s) {
  return fs::path(s.server().options().models_dir) / (s.model() + ".lcm");
}
fs::path MapFile(LoopbackServer& s, const std::string& name) {
  return fs::path(s.server().options().maps_dir) / (name + ".lcmap");
}

void AddMap(LoopbackServer& s) {
  const fs::path source =
      fs::path(LCPLAN_BINARY_DIR) / "maps" / (std::string(kAddedMapSource) + ".lcmap");
  ASSERT_TRUE(fs::exists(source)) << source << " (make build bundles the maps)";
  fs::copy_file(source, MapFile(s, kAddedMap));
}

std::vector<std::string> MapNames(LoopbackServer& s) {
  auto stub = s.NewStub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::ListMapsResponse response;
  std::vector<std::string> names;
  if (!stub->ListMaps(&ctx, {}, &response).ok()) return names;
  for (const v1::MapInfo& m : response.maps()) names.push_back(m.name());
  return names;
}

std::vector<std::string> ModelNames(LoopbackServer& s) {
  auto stub = s.NewStub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::ListModelsResponse response;
  std::vector<std::string> names;
  if (!stub->ListModels(&ctx, {}, &response).ok()) return names;
  for (const v1::ModelInfo& m : response.models()) names.push_back(m.name());
  return names;
}

bool Serving(LoopbackServer& s) {
  auto health = grpc::health::v1::Health::NewStub(s.channel());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(kServiceName);
  grpc::health::v1::HealthCheckResponse response;
  return health->Check(&ctx, request, &response).ok() &&
         response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

// What is wrong with a served trajectory on the shipped map `map_source` (data/maps/<name>.map),
// checked independently (tests/support/check_trajectory.h); empty when nothing is.
std::string CheckOnShippedMap(LoopbackServer& s, const std::string& map_source,
                              const v1::Trajectory& t, const v1::PlanRequest& request) {
  check::Grid grid;
  std::string error;
  if (!lcplan::testing::ShippedCheckGrid(map_source, &grid, &error)) return error;
  const bool second = s.World().robot.state_dim() == 5;
  return lcplan::testing::IndependentCheckFailure(grid, lcplan::testing::ShippedCheckRobot(second),
                                                  t, request);
}

// Plans `request` and checks the answer is an exact solution, independently valid on the shipped
// map `map_source`.
void ExpectValidExactPlan(LoopbackServer& s, const v1::PlanRequest& request,
                          const std::string& map_source) {
  auto stub = s.NewStub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::PlanResponse response;
  const grpc::Status status = stub->Plan(&ctx, request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(response.outcome(), v1::OUTCOME_EXACT_SOLUTION) << response.message();
  EXPECT_EQ(CheckOnShippedMap(s, map_source, response.trajectory(), request), "");
}

TEST(ServerReloadTest, AddedBundleIsServedAfterARequestedReload) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  EXPECT_THAT(MapNames(*s), ::testing::ElementsAre(s->map()));
  AddMap(*s);
  s->server().RequestReload();  // what SIGHUP does: returns at once, the reload thread loads
  ASSERT_TRUE(WaitFor([&] { return MapNames(*s).size() == 2; }, 30000));
  EXPECT_THAT(MapNames(*s), ::testing::UnorderedElementsAre(s->map(), kAddedMap));
  EXPECT_TRUE(Serving(*s));
  EXPECT_EQ(s->server().metrics().reload_count(), 1);

  const plan::PlanWorld world = s->World(kAddedMap, s->model());
  ASSERT_NE(world.bundle, nullptr);
  plan::ProblemOptions options;
  options.min_separation_m = 8.0;
  absl::StatusOr<std::vector<plan::Problem>> problems =
      plan::GenerateProblems(world, 1, 5, options);
  ASSERT_TRUE(problems.ok()) << problems.status();
  // An iteration cap, not the wall clock, ends the search: the same answer on a loaded machine.
  v1::PlanRequest request = s->Request((*problems)[0], "dirt_ma", 60000, 3);
  request.set_max_iterations(100000);
  request.set_map(kAddedMap);
  request.set_stop_at_first_solution(true);
  ExpectValidExactPlan(*s, request, kAddedMapSource);
}

TEST(ServerReloadTest, CorruptReplacementIsSkippedAndTheOldModelKeepsServing) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  const std::shared_ptr<const learn::Controller> before =
      s->server().catalog()->FindModel(s->model())->controller;
  fs::remove(ModelFile(*s));  // the symlink; the shipped model stays
  {
    std::ofstream out(ModelFile(*s), std::ios::binary);
    out << "LCPLAN but not really an artifact";
  }
  const RescanResult result = s->server().Reload();
  ASSERT_EQ(result.model_failures.size(), 1u);
  EXPECT_THAT(std::string(result.model_failures[0].message()), HasSubstr(s->model() + ".lcm"));
  EXPECT_EQ(result.unchanged, 1);  // the map
  const ModelEntry* after = s->server().catalog()->FindModel(s->model());
  ASSERT_NE(after, nullptr) << "the old version must keep serving";
  EXPECT_EQ(after->controller, before);
  EXPECT_THAT(ModelNames(*s), ::testing::ElementsAre(s->model()));
  EXPECT_TRUE(Serving(*s));
  EXPECT_EQ(s->server().metrics().reload_failure_count("model"), 1);
  EXPECT_EQ(s->server().metrics().reload_count(), 1);

  // A problem the old model solves with this planner, seed and iteration cap (so on any machine).
  const PlanChoice choice{"dirt_ma", 1, 3000, true};
  const std::vector<plan::Problem> problems = s->SolvableProblems(1, 3, 8.0, choice);
  ASSERT_EQ(problems.size(), 1u);
  ExpectValidExactPlan(*s, s->Request(problems[0], choice), s->map());
}

// A plan in flight during the reload keeps planning on the map it started with: a stream with no
// iteration cap and a 60 s budget, which only the test's cancel ends, so it is in flight across
// the reload on any machine. Its problem is one that this planner and seed solve within an
// iteration cap, so the stream finds its first solution after that many iterations whatever the
// clock; that solution, and every one after it, is checked independently on the removed map.
TEST(ServerReloadTest, RemovedArtifactsDisappearWhilePlansInFlightFinish) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  const PlanChoice choice{"dirt_ma", 1, 3000, true};
  const std::vector<plan::Problem> problems = s->SolvableProblems(1, 3, 8.0, choice);
  ASSERT_EQ(problems.size(), 1u);
  v1::PlanRequest request = s->Request(problems[0], choice);
  request.set_max_iterations(0);
  request.set_stop_at_first_solution(false);
  auto stub = s->NewStub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = stub->PlanStream(&ctx, request);
  ASSERT_TRUE(WaitFor([&] { return s->server().metrics().inflight_plans().Value() >= 1; }, 10000));

  fs::remove(MapFile(*s, s->map()));
  AddMap(*s);  // the server keeps at least one map, as an operator's swap would
  const RescanResult result = s->server().Reload();
  EXPECT_EQ(result.removed, 1);
  EXPECT_EQ(result.loaded, 1);
  EXPECT_EQ(s->server().metrics().inflight_plans().Value(), 1)
      << "the plan is in flight during the reload";
  EXPECT_THAT(MapNames(*s), ::testing::ElementsAre(kAddedMap));
  EXPECT_TRUE(Serving(*s));

  // A new plan on the removed map is refused; the one in flight goes on.
  grpc::ClientContext late_ctx;
  late_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::PlanResponse late;
  EXPECT_EQ(stub->Plan(&late_ctx, s->Request(problems[0], choice), &late).error_code(),
            grpc::StatusCode::NOT_FOUND);

  // Its first improvement, found on the old map (the first message of a stream that solves).
  v1::PlanProgress progress;
  ASSERT_TRUE(reader->Read(&progress)) << reader->Finish().error_message();
  ASSERT_TRUE(progress.has_improvement()) << "the stream in flight found no solution on its map";
  EXPECT_EQ(CheckOnShippedMap(*s, s->map(), progress.improvement().trajectory(), request),
            "");
  EXPECT_EQ(s->server().metrics().inflight_plans().Value(), 1) << "still planning";
  ctx.TryCancel();
  for (int reads = 0; reads < 100000 && reader->Read(&progress); ++reads) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST(ServerReloadTest, IntervalReloadPicksUpANewBundle) {
  ServerOptions options;
  options.reload_interval_s = 0.2;
  auto s = StartServer(options);
  ASSERT_NE(s, nullptr);
  AddMap(*s);
  EXPECT_TRUE(WaitFor([&] { return MapNames(*s).size() == 2; }, 30000));
  EXPECT_GE(s->server().metrics().reload_count(), 1);
  EXPECT_EQ(s->server().metrics().reload_failure_count("map"), 0);
}

TEST(ServerReloadTest, UnreadableDirectoryKeepsEverythingServing) {
  auto s = StartServer();
  ASSERT_NE(s, nullptr);
  const fs::path maps = s->server().options().maps_dir;
  const fs::path moved = maps.string() + ".away";
  fs::rename(maps, moved);
  const RescanResult result = s->server().Reload();
  fs::rename(moved, maps);
  EXPECT_EQ(result.catalog, nullptr);
  ASSERT_EQ(result.directory_failures.size(), 1u);
  EXPECT_THAT(std::string(result.directory_failures[0].message()), HasSubstr("--maps"));
  EXPECT_EQ(s->server().metrics().reload_failure_count("directory"), 1);
  EXPECT_THAT(MapNames(*s), ::testing::ElementsAre(s->map()));
  EXPECT_THAT(ModelNames(*s), ::testing::ElementsAre(s->model()));
}

}  // namespace
}  // namespace lcplan::server
