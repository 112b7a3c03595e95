// `lcplan web` (client/web/): its translation helpers, and the web server against a real loopback
// lcplan-server, reached over HTTP on 127.0.0.1: the page's files, the JSON API, a streamed plan
// relayed as server-sent events, a refused plan's status, the experiment view, and what it
// refuses (other hosts and origins, paths out of its files and directories).
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "client/web/api.h"
#include "client/web/web.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "httplib.h"
#include "lcplan/map/grid_map.h"
#include "tests/support/loopback_server.h"

namespace lcplan::client::web {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// --- the helpers, without a network ---

// The request as the page sends it: PlanRequest in protobuf's JSON mapping.
std::string RequestJson(const v1::PlanRequest& request) {
  std::string json;
  EXPECT_TRUE(google::protobuf::util::MessageToJsonString(request, &json).ok());
  return json;
}

TEST(WebApi, SseEventIsOneEventWhateverTheData) {
  EXPECT_EQ(SseEvent("final", "{\"a\":1}"), "event: final\ndata: {\"a\":1}\n\n");
  EXPECT_EQ(SseEvent("x", "a\nb\r\nc"), "event: x\ndata: a b  c\n\n");
}

TEST(WebApi, ParsePlanRequestAcceptsProtoJsonAndRefusesAnythingElse) {
  absl::StatusOr<v1::PlanRequest> ok = ParsePlanRequest(
      R"({"map": "M", "start": {"values": [1, 2, 0]}, "obstacles": [{"disc": {"x_m": 3,
          "y_m": 4, "radius_m": 1}}], "budget_ms": 500, "seed": "7"})");
  ASSERT_TRUE(ok.ok()) << ok.status();
  EXPECT_EQ(ok->map(), "M");
  ASSERT_EQ(ok->obstacles_size(), 1);
  EXPECT_DOUBLE_EQ(ok->obstacles(0).disc().radius_m(), 1.0);
  EXPECT_EQ(ok->seed(), 7u);
  for (const char* bad : {"", "{", "[]", R"({"no_such_field": 1})", R"({"budget_ms": "x"})"}) {
    absl::StatusOr<v1::PlanRequest> r = ParsePlanRequest(bad);
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
}

TEST(WebApi, MapCellBytesAreTopRowFirstWithUnknownCells) {
  // 3 x 2: row 0 (bottom) "..@", row 1 (top) "@..".
  absl::StatusOr<map::GridMap> grid =
      map::ParseMovingAiMap("type octile\nheight 2\nwidth 3\nmap\n@..\n..@\n", "t.map");
  ASSERT_TRUE(grid.ok()) << grid.status();
  DrawnMap drawn{*std::move(grid), {0, 0, 0, 0, 1, 0}, 1};  // unknown: cell (1, 1)
  const std::string bytes = MapCellBytes(drawn);
  ASSERT_EQ(bytes.size(), 6u);
  EXPECT_EQ(std::vector<int>(bytes.begin(), bytes.end()),
            (std::vector<int>{kCellBlocked, kCellUnknown, kCellFree,  // top row
                              kCellFree, kCellFree, kCellBlocked}));
}

TEST(WebApi, OnlyLoopbackHostsOfTheRightPort) {
  EXPECT_TRUE(IsLoopbackHost("127.0.0.1:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(IsLoopbackHost("localhost:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(IsLoopbackHost("[::1]:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(IsLoopbackHost("localhost", "127.0.0.1", 80));
  // The address it is bound to (any of 127/8, or ::1).
  EXPECT_TRUE(IsLoopbackHost("127.0.0.2:8080", "127.0.0.2", 8080));
  EXPECT_TRUE(IsLoopbackHost("[::1]:8080", "::1", 8080));
  for (const char* bad : {"127.0.0.1:8081", "evil.example:8080", "127.0.0.1", "", "localhost:80800",
                          "127.0.0.1.evil.example:8080"}) {
    EXPECT_FALSE(IsLoopbackHost(bad, "127.0.0.1", 8080)) << bad;
  }
}

TEST(WebApi, ListenIsLoopbackUnlessAllowedRemote) {
  absl::StatusOr<ListenAddress> a = ParseListen("127.0.0.1:0", false);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_TRUE(a->loopback);
  EXPECT_EQ(a->port, 0);
  a = ParseListen("[::1]:8080", false);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->host, "::1");
  a = ParseListen("0.0.0.0:8080", false);
  EXPECT_EQ(a.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(a.status().message().find("--allow-remote"), std::string_view::npos);
  EXPECT_TRUE(ParseListen("0.0.0.0:8080", true).ok());
  for (const char* bad : {"8080", "127.0.0.1:", ":80", "127.0.0.1:70000", "127.0.0.1:x"}) {
    EXPECT_FALSE(ParseListen(bad, false).ok()) << bad;
  }
}

// Hand-made runs: two planners on one problem, dirt_ma_b8 cost 10 and dirt_rand_b8 cost 20.
void WriteRuns(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream out(dir / "runs.jsonl");
  for (const auto& [planner, cost] : {std::pair{"dirt_rand", 20.0}, std::pair{"dirt_ma", 10.0}}) {
    const Json line = {{"key", planner},
                       {"robot", "first_order"},
                       {"map", "M"},
                       {"planner", planner},
                       {"blossom", 8},
                       {"problem", 0},
                       {"seed", 1},
                       {"solved", true},
                       {"cost_s", cost},
                       {"first_solution_s", 1.0},
                       {"first_solution_iteration", 100},
                       {"first_solution_cost_s", cost},
                       {"iterations", 1000},
                       {"elapsed_s", 2.0},
                       {"lower_bound_s", 5.0},
                       {"bottleneck_clearance_m", 1.0},
                       {"cost_trace", Json{{1.0, 100, cost}}}};
    out << line.dump() << "\n";
  }
}

TEST(WebApi, ExperimentsAreOnlyTheDirectoriesWithRunsInTheRoot) {
  TempDir root, outside;
  WriteRuns(root.path() / "exp_a");
  fs::create_directories(root.path() / "empty");
  WriteRuns(outside.path() / "e");
  fs::create_directory_symlink(outside.path() / "e", root.path() / "exp_link");  // not followed
  WriteRuns(root.path() / "bad name");  // not a plain file name component
  EXPECT_EQ(ListExperiments(root.path().string()), (std::vector<std::string>{"exp_a"}));
  WriteRuns(root.path());  // the root itself is an experiment too
  EXPECT_EQ(ListExperiments(root.path().string()), (std::vector<std::string>{".", "exp_a"}));
  EXPECT_TRUE(ListExperiments("").empty());
}

TEST(WebApi, ExperimentCurvesNormaliseAndRefuseUnlistedNames) {
  TempDir tmp;
  WriteRuns(tmp.path() / "exp");
  absl::StatusOr<Json> j = ExperimentCurvesJson(tmp.path().string(), "exp", "first_order", "");
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_EQ((*j)["runs"], 2);
  EXPECT_EQ((*j)["groups"], Json({"dirt_ma_b8", "dirt_rand_b8"}));
  const Json& ma = (*j)["curves"]["vs_time"]["dirt_ma_b8"]["median"];
  const Json& rand = (*j)["curves"]["vs_time"]["dirt_rand_b8"]["median"];
  EXPECT_DOUBLE_EQ(ma.back().get<double>(), 1.0);    // the best cost
  EXPECT_DOUBLE_EQ(rand.back().get<double>(), 2.0);  // twice the best
  for (const char* bad : {"..", "../exp", "exp/..", "/etc", "nope", ""}) {
    EXPECT_EQ(ExperimentCurvesJson(tmp.path().string(), bad, "first_order", "").status().code(),
              absl::StatusCode::kNotFound)
        << bad;
  }
  EXPECT_EQ(ExperimentCurvesJson(tmp.path().string(), "exp", "second_order", "").status().code(),
            absl::StatusCode::kNotFound);
}

// --- the web server against a loopback lcplan-server ---

// A WebServer serving on 127.0.0.1 (a port the kernel picks) in its own thread.
class RunningWeb {
 public:
  RunningWeb(const std::string& server, const std::string& experiments) {
    CommonFlags common;
    common.server = server;
    WebFlags flags;
    flags.listen = "127.0.0.1:0";
    flags.map_dir = std::string(LCPLAN_SOURCE_DIR) + "/data/maps";
    flags.experiments = experiments;
    auto web = WebServer::Create(common, flags);
    EXPECT_TRUE(web.ok()) << web.status();
    if (!web.ok()) return;
    web_ = *std::move(web);
    absl::StatusOr<int> port = web_->Bind();
    EXPECT_TRUE(port.ok()) << port.status();
    port_ = port.value_or(0);
    thread_ = std::thread([this] { web_->Serve(); });
  }
  ~RunningWeb() {
    if (!web_) return;
    web_->Stop();
    thread_.join();
  }
  int port() const { return port_; }
  httplib::Client Client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(std::chrono::seconds(120));
    return c;
  }

 private:
  std::unique_ptr<WebServer> web_;
  int port_ = 0;
  std::thread thread_;
};

// The events of a server-sent event stream, as (name, data JSON).
std::vector<std::pair<std::string, Json>> Events(const std::string& body) {
  std::vector<std::pair<std::string, Json>> out;
  size_t at = 0;
  for (size_t end; (end = body.find("\n\n", at)) != std::string::npos; at = end + 2) {
    const std::string block = body.substr(at, end - at);
    const size_t data = block.find("\ndata: ");
    EXPECT_EQ(block.rfind("event: ", 0), 0u) << block;
    if (data == std::string::npos) continue;
    out.emplace_back(block.substr(7, data - 7), Json::parse(block.substr(data + 7)));
  }
  EXPECT_EQ(at, body.size()) << "a partial event at the end";
  return out;
}

class WebTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server::ServerOptions options;
    options.log_requests = false;
    auto s = server::LoopbackServer::Start(
        server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = s->release();
    const auto solvable = server_->SolvableProblems(1, 17, 8.0, kChoice);
    ASSERT_EQ(solvable.size(), 1u);
    problem_ = new plan::Problem(solvable[0]);
    experiments_ = new TempDir();
    WriteRuns(experiments_->path() / "exp");
    WriteRuns(experiments_->path().parent_path() /
              (experiments_->path().filename().string() + "_x"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(experiments_->path().parent_path() /
                   (experiments_->path().filename().string() + "_x"));
    delete experiments_;
    delete problem_;
    delete server_;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    web_ = std::make_unique<RunningWeb>(server_->address(), experiments_->path().string());
    ASSERT_GT(web_->port(), 0);
  }
  std::string PlanBody(double sample_period_s) const {
    v1::PlanRequest request = server_->Request(*problem_, kChoice);
    request.set_sample_period_s(sample_period_s);
    return RequestJson(request);
  }

  static inline const server::PlanChoice kChoice{"dirt_ma", 4, 1500};
  static server::LoopbackServer* server_;
  static plan::Problem* problem_;
  static TempDir* experiments_;
  std::unique_ptr<RunningWeb> web_;
};
server::LoopbackServer* WebTest::server_ = nullptr;
plan::Problem* WebTest::problem_ = nullptr;
TempDir* WebTest::experiments_ = nullptr;

TEST_F(WebTest, ServesItsPageFilesAndNothingElse) {
  httplib::Client c = web_->Client();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<canvas id=\"map-canvas\""), std::string::npos);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  auto js = c.Get("/plan.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_NE(js->body.find("PlanStream"), std::string::npos);
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  for (const char* file : {"/index.html", "/common.js", "/results.js", "/style.css"}) {
    auto r = c.Get(file);
    ASSERT_TRUE(r) << file;
    EXPECT_EQ(r->status, 200) << file;
    EXPECT_GT(r->body.size(), 1000u) << file;
  }
  const char* outside[] = {"/../../../../etc/passwd",
                           "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
                           "/..%2f..%2f..%2fetc%2fpasswd",
                           "/etc/passwd",
                           "/CMakeLists.txt",
                           "/client/web/page/plan.js",
                           "/page/plan.js",
                           "//etc/passwd"};
  for (const char* path : outside) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
    EXPECT_NE(r->body.find("NOT_FOUND"), std::string::npos) << path << ": " << r->body;
  }
}

TEST_F(WebTest, RefusesOtherHostsAndCrossOriginPosts) {
  httplib::Client c = web_->Client();
  auto r = c.Get("/api/health", {{"Host", "evil.example:" + std::to_string(web_->port())}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("PERMISSION_DENIED"), std::string::npos);
  r = c.Post("/api/plan", {{"Origin", "http://evil.example"}}, PlanBody(0), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("Origin"), std::string::npos);
}

TEST_F(WebTest, HealthMapsModelsPlannersAndTheMapCells) {
  httplib::Client c = web_->Client();
  auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(Json::parse(health->body)["status"], "SERVING");
  auto maps = c.Get("/api/maps");
  ASSERT_TRUE(maps);
  const Json m = Json::parse(maps->body)["maps"];
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0]["name"], server_->map());
  EXPECT_NE(m[0]["map_file"].get<std::string>().find(server_->map() + ".map"), std::string::npos);
  auto models = c.Get("/api/models");
  ASSERT_TRUE(models);
  EXPECT_EQ(Json::parse(models->body)["models"][0]["name"], server_->model());
  auto planners = c.Get("/api/planners");
  ASSERT_TRUE(planners);
  EXPECT_EQ(Json::parse(planners->body)["planners"].size(), 6u);

  auto cells = c.Get("/api/map-cells?name=" + server_->map());
  ASSERT_TRUE(cells);
  ASSERT_EQ(cells->status, 200);
  const size_t w = m[0]["width_cells"], h = m[0]["height_cells"];
  ASSERT_EQ(cells->body.size(), w * h);
  const auto blocked = std::count(cells->body.begin(), cells->body.end(), kCellBlocked);
  const auto free = std::count(cells->body.begin(), cells->body.end(), kCellFree);
  EXPECT_GT(blocked, 0);
  EXPECT_GT(free, blocked);
  EXPECT_EQ(static_cast<uint64_t>(free), m[0]["free_cells"].get<uint64_t>());
  for (const char* bad : {"../Berlin_0_256", "..", "/etc/passwd", "Nope"}) {
    auto r = c.Get(std::string("/api/map-cells?name=") + bad);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << bad;
  }
}

TEST_F(WebTest, PlanIsRelayedAsEventsImprovementsThenTheFinalWithSamples) {
  httplib::Client c = web_->Client();
  auto r = c.Post("/api/plan", PlanBody(0.1), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
  const auto events = Events(r->body);
  ASSERT_GE(events.size(), 2u);
  for (size_t i = 0; i + 1 < events.size(); ++i) {
    EXPECT_EQ(events[i].first, "improvement");
    EXPECT_GT(events[i].second["trajectory"]["samples"].size(), 1u);
    if (i > 0) {
      EXPECT_LT(events[i].second["cost_s"], events[i - 1].second["cost_s"]);
    }
  }
  const Json& final = events.back().second;
  ASSERT_EQ(events.back().first, "final");
  EXPECT_EQ(final["outcome"], "exact_solution");
  // Improvements are coalesced by the server (a newer one replaces one not yet written): the
  // final's cost trace has every one of them, and ends at the final cost.
  EXPECT_LE(final["cost_s"].get<double>(), events[events.size() - 2].second["cost_s"]);
  EXPECT_GE(final["cost_trace"].size(), events.size() - 1);
  EXPECT_DOUBLE_EQ(final["cost_trace"].back()[2].get<double>(), final["cost_s"].get<double>());
  const Json& samples = final["trajectory"]["samples"];
  EXPECT_DOUBLE_EQ(samples.back()[0].get<double>(), final["cost_s"].get<double>());
}

TEST_F(WebTest, ARefusedPlanIsAnErrorEventWithTheStatusAndMessage) {
  httplib::Client c = web_->Client();
  v1::PlanRequest request = server_->Request(*problem_, kChoice);
  (*request.mutable_planner_params())["no_such_parameter"] = "1";
  auto r = c.Post("/api/plan", RequestJson(request), "application/json");
  ASSERT_TRUE(r);
  const auto events = Events(r->body);
  ASSERT_EQ(events.size(), 1u) << r->body;
  EXPECT_EQ(events[0].first, "error");
  EXPECT_EQ(events[0].second["error"]["code_name"], "INVALID_ARGUMENT");
  EXPECT_NE(events[0].second["error"]["message"].get<std::string>().find("no_such_parameter"),
            std::string::npos);
  r = c.Post("/api/plan", "{not json", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(Json::parse(r->body)["error"]["source"], "web");
}

TEST_F(WebTest, ExperimentsOnlyFromTheConfiguredDirectory) {
  httplib::Client c = web_->Client();
  auto list = c.Get("/api/experiments");
  ASSERT_TRUE(list);
  const Json l = Json::parse(list->body);
  EXPECT_EQ(l["configured"], true);
  ASSERT_EQ(l["experiments"].size(), 1u);
  EXPECT_EQ(l["experiments"][0]["name"], "exp");
  EXPECT_EQ(l["experiments"][0]["runs"], 2);
  auto curves = c.Get("/api/experiment?name=exp&robot=first_order");
  ASSERT_TRUE(curves);
  ASSERT_EQ(curves->status, 200);
  EXPECT_EQ(Json::parse(curves->body)["summary"].size(), 2u);
  // The sibling directory with runs (name_x) is outside --experiments: not reachable.
  const std::string sibling = "../" + experiments_->path().filename().string() + "_x";
  for (const std::string& bad : {sibling, std::string(".."), std::string("%2e%2e"),
                                 experiments_->path().string() + "/exp"}) {
    auto r = c.Get("/api/experiment?name=" + bad + "&robot=first_order");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << bad;
    EXPECT_EQ(r->body.find("\"curves\""), std::string::npos) << bad;
  }
}

TEST_F(WebTest, APortInUseIsRefusedNotShared) {
  CommonFlags common;
  common.server = server_->address();
  WebFlags flags;
  flags.listen = "127.0.0.1:" + std::to_string(web_->port());
  auto second = WebServer::Create(common, flags);
  ASSERT_TRUE(second.ok()) << second.status();
  const absl::StatusOr<int> port = (*second)->Bind();
  EXPECT_EQ(port.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(port.status().message().find(flags.listen), std::string_view::npos);
}

TEST(WebUnreachable, HealthSaysUnreachableAndListsGiveTheStatus) {
  // A port nobody listens on: bind one, then close it.
  int port = 0;
  {
    httplib::Server probe;
    port = probe.bind_to_any_port("127.0.0.1");
  }
  ASSERT_GT(port, 0);
  RunningWeb web("127.0.0.1:" + std::to_string(port), "");
  httplib::Client c = web.Client();
  auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  const Json h = Json::parse(health->body);
  // Refused connections: UNAVAILABLE, or DEADLINE_EXCEEDED while the channel is still trying.
  const std::set<std::string> down = {"UNAVAILABLE", "DEADLINE_EXCEEDED"};
  EXPECT_EQ(h["status"], "UNREACHABLE");
  EXPECT_TRUE(down.count(h["error"]["code_name"])) << h;
  EXPECT_FALSE(h["error"]["message"].get<std::string>().empty());
  auto maps = c.Get("/api/maps");
  ASSERT_TRUE(maps);
  EXPECT_EQ(maps->status, 502);
  EXPECT_TRUE(down.count(Json::parse(maps->body)["error"]["code_name"])) << maps->body;
  auto experiments = c.Get("/api/experiments");
  ASSERT_TRUE(experiments);
  EXPECT_EQ(Json::parse(experiments->body)["configured"], false);
}

TEST(WebNotServing, HealthSaysNotServingWhileTheServerDrainsAndPlansAreRefused) {
  server::ServerOptions options;
  options.log_requests = false;
  options.shutdown_grace_ms = 5000;
  auto s = server::LoopbackServer::Start(
      server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  ASSERT_TRUE(s.ok()) << s.status();
  const auto problems = (*s)->Problems(1, 3, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  // A plan that keeps the server draining (its whole 4 s budget) while the page asks.
  const v1::PlanRequest request = (*s)->Request(problems[0], "dirt_ma", 4000, 1);
  auto stub = (*s)->NewStub();
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  v1::PlanResponse response;
  std::thread planner([&] { stub->Plan(&ctx, request, &response); });
  for (int i = 0; i < 500 && (*s)->server().metrics().inflight_plans().Value() < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::thread stopper([&] { (*s)->server().Shutdown(); });
  RunningWeb web((*s)->address(), "");
  httplib::Client c = web.Client();
  std::string status;
  for (int i = 0; i < 100 && status != "NOT_SERVING"; ++i) {
    auto h = c.Get("/api/health");
    ASSERT_TRUE(h);
    status = Json::parse(h->body)["status"];
    if (status != "NOT_SERVING") std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(status, "NOT_SERVING");
  auto r = c.Post("/api/plan", RequestJson(request), "application/json");
  ASSERT_TRUE(r);
  const auto events = Events(r->body);
  ASSERT_EQ(events.size(), 1u) << r->body;
  EXPECT_EQ(events[0].second["error"]["code_name"], "UNAVAILABLE");
  planner.join();
  stopper.join();
}

}  // namespace
}  // namespace lcplan::client::web
