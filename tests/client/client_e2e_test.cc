// The lcplan binary against in-process servers on 127.0.0.1: every subcommand, --json output,
// the one-line error format, load testing and round_robin over a server list.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/metrics.h"
#include "tests/support/loopback_server.h"

namespace lcplan::client {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs build/bin/lcplan with `args` (already shell-quoted where needed).
CliResult RunCli(const std::string& args) {
  server::TempDir dir;
  const auto out = dir.path() / "out";
  const auto err = dir.path() / "err";
  const std::string cmd = absl::StrFormat("%s/bin/lcplan %s >%s 2>%s", LCPLAN_BINARY_DIR, args,
                                          out.string(), err.string());
  const int rc = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// The plans whose result matters: dirt_ma, seed 4, ended by an iteration cap (never by the wall
// clock); the fixture's problem is chosen with exactly this choice.
const server::PlanChoice kChoice{"dirt_ma", 4, 1500};

class ClientTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server::ServerOptions options;
    options.max_inflight = 2;
    options.log_requests = false;
    auto s = server::LoopbackServer::Start(
        server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = s->release();
    const std::vector<plan::Problem> solvable = server_->SolvableProblems(1, 17, 8.0, kChoice);
    ASSERT_EQ(solvable.size(), 1u) << "no solvable problem on " << server_->map();
    problem_ = new plan::Problem(solvable[0]);
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    delete problem_;
    problem_ = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    ASSERT_NE(problem_, nullptr);
  }

  std::string Server() const { return "--server " + server_->address(); }
  // Plan flags for a problem of the map.
  // `start_x` replaces the start's x (e.g. "nan").
  std::string PlanArgs(double budget_ms, const std::string& planner = "dirt_ma",
                       const std::string& start_x = "") const {
    const plan::Problem p = *problem_;
    std::string start = absl::StrFormat(
        "%s,%.6f,%.6f", start_x.empty() ? absl::StrFormat("%.6f", p.start.x) : start_x, p.start.y,
        p.start.theta);
    if (server_->World().robot.state_dim() == 5) start += ",0,0";
    return absl::StrFormat(
        "--map %s --model %s --planner %s --start %s --goal %.6f,%.6f "
        "--budget-ms %g --seed %d",
        server_->map(), server_->model(), planner, start, p.goal.x_m, p.goal.y_m, budget_ms,
        kChoice.seed);
  }
  // Plan flags of kChoice: its planner, seed and iteration cap, under a long budget.
  std::string CappedPlanArgs() const {
    return PlanArgs(server::kLongBudgetMs, kChoice.planner) +
           absl::StrFormat(" --max-iterations %d", kChoice.max_iterations);
  }

  static server::LoopbackServer* server_;
  static plan::Problem* problem_;  // solvable by kChoice
};
server::LoopbackServer* ClientTest::server_ = nullptr;
plan::Problem* ClientTest::problem_ = nullptr;

TEST_F(ClientTest, HealthExitsZeroWhenServing) {
  CliResult r = RunCli("health " + Server());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("lcplan.v1.Planner: SERVING"));
  r = RunCli("health --json " + Server());
  EXPECT_EQ(r.out, "{\"service\":\"lcplan.v1.Planner\",\"status\":\"SERVING\"}\n");
  r = RunCli("health --service no.such.Service " + Server());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, StartsWith("NOT_FOUND"));
}

TEST_F(ClientTest, MapsAndModels) {
  CliResult r = RunCli("maps --json " + Server());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(Lines(r.out).size(), 1u);
  EXPECT_THAT(r.out, HasSubstr("\"name\":\"" + server_->map() + "\""));
  EXPECT_THAT(r.out, HasSubstr("\"resolution_m\":"));
  r = RunCli("models --json " + Server());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"name\":\"" + server_->model() + "\""));
  EXPECT_THAT(r.out, HasSubstr("\"track_width_m\":0.6"));
  r = RunCli("models " + Server());
  EXPECT_THAT(r.out, HasSubstr(server_->model()));
}

TEST_F(ClientTest, PlanJsonHasTheDocumentedFields) {
  const std::string args = CappedPlanArgs();
  const CliResult r = RunCli("plan --json " + Server() + " " + args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  SCOPED_TRACE(args);
  ASSERT_EQ(Lines(r.out).size(), 1u);
  for (const char* key :
       {"\"outcome\":\"exact_solution\"", "\"cost_s\":", "\"iterations\":", "\"tree_size\":",
        "\"first_solution_s\":", "\"first_solution_iteration\":", "\"cost_trace\":[[",
        "\"trajectory\":{\"states\":[[", "\"controls\":[[", "\"durations_s\":[", "\"seed\":4"}) {
    EXPECT_THAT(r.out, HasSubstr(key));
  }
}

TEST_F(ClientTest, PlanPngIsWritten) {
  server::TempDir dir;
  const auto png = dir.path() / "plan.png";
  const CliResult r = RunCli("plan " + Server() + " " + CappedPlanArgs() + " --map-dir " +
                             LCPLAN_SOURCE_DIR + "/data/maps --png " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = ReadAll(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

// The map file as a ROS map (YAML + PGM) in `dir`, named like the map: what a user with a
// map_server map has. Free cells 254, blocked 0.
void WriteRosCopy(const std::string& map, const std::filesystem::path& dir) {
  std::stringstream in(ReadAll(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + map + ".map"));
  std::string line;
  int width = 0, height = 0;
  while (std::getline(in, line) && line != "map") {
    std::sscanf(line.c_str(), "width %d", &width);
    std::sscanf(line.c_str(), "height %d", &height);
  }
  std::string pixels;
  while (std::getline(in, line)) {
    for (char c : line.substr(0, width)) {
      pixels += static_cast<char>(c == '.' || c == 'G' || c == 'S' ? 254 : 0);
    }
  }
  std::ofstream(dir / (map + ".pgm"), std::ios::binary) << "P5\n"
                                                        << width << " " << height << "\n255\n"
                                                        << pixels;
  std::ofstream(dir / (map + ".yaml")) << "image: " << map << ".pgm\nresolution: 0.1\n"
                                       << "origin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                       << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

// --png's inputs are checked before the plan is sent: a missing map file is named with what was
// tried and what to pass before any call (port 1 has no server: a call would fail UNAVAILABLE,
// exit 1); so is a directory that cannot take the picture; a map file of another size than the
// server's map is refused before the Plan call, and an older picture stays as it was. A ROS map
// named like the map in --map-dir is found.
TEST_F(ClientTest, PngInputsAreCheckedBeforeThePlanIsSent) {
  server::TempDir dir;
  const std::string png = (dir.path() / "path.png").string();
  std::ofstream(png) << "older picture";
  const std::string dead = "--server 127.0.0.1:1 --deadline-ms 3000 ";
  const std::string empty = (dir.path() / "empty").string();
  std::filesystem::create_directory(empty);
  CliResult r = RunCli("plan " + dead + PlanArgs(300) + " --map-dir " + empty + " --png " + png);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err,
              HasSubstr("--png needs the map file of \"" + server_->map() +
                        "\" and none was found (tried " + empty + "/" + server_->map() + ".map, "));
  EXPECT_THAT(r.err, HasSubstr(".pgm); pass --map-file FILE"));
  r = RunCli("stream " + dead + PlanArgs(300) + " --map-file " + empty + "/none.yaml --check");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--check reads the map from --map-file " + empty + "/none.yaml"));
  r = RunCli("plan " + dead + PlanArgs(300) + " --map-dir " LCPLAN_SOURCE_DIR "/data/maps --png " +
             empty + "/no/such/dir/p.png");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write into " + empty + "/no/such/dir"));

  // Another map's file: refused after ListMaps, before the plan.
  const std::string other =
      server_->map().find("256") != std::string::npos ? "Berlin_1_512.map" : "Berlin_0_256.map";
  const double plans_before =
      server_->server().metrics().handled_count(server::Method::kPlan, grpc::StatusCode::OK);
  r = RunCli("plan " + Server() + " " + PlanArgs(300) +
             " --map-file " LCPLAN_SOURCE_DIR "/data/maps/" + other + " --png " + png);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("not the file its bundle was made from"));
  EXPECT_THAT(r.err, HasSubstr("pass --map-file FILE"));
  EXPECT_EQ(server_->server().metrics().handled_count(server::Method::kPlan, grpc::StatusCode::OK),
            plans_before)
      << "the plan was sent";
  EXPECT_EQ(ReadAll(png), "older picture");

  // <map>.yaml in --map-dir: found, drawn.
  WriteRosCopy(server_->map(), dir.path());
  r = RunCli("plan " + Server() + " " + PlanArgs(300) + " --stop-at-first-solution --map-dir " +
             dir.path().string() + " --png " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadAll(png).substr(1, 3), "PNG");
}

// The request's world from files (--obstacles, --occupancy): read and checked before anything is
// sent. Port 1 has no server: a request sent there would fail UNAVAILABLE (exit 1), not exit 2.
TEST_F(ClientTest, BadObstacleOrPatchFileIsRefusedBeforeAnythingIsSent) {
  server::TempDir dir;
  const std::string bad = (dir.path() / "bad.yaml").string();
  std::ofstream(bad) << "obstacles: [{disc: {x_m: 1, y_m: 1, radius_m: -1}}]\n";
  const std::string dead = "--server 127.0.0.1:1 --deadline-ms 3000 ";
  CliResult r = RunCli("plan " + dead + PlanArgs(300) + " --obstacles " + bad);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(bad + ": obstacles[0].disc.radius_m: -1 is not a finite number"));
  const std::string none = (dir.path() / "none.yaml").string();
  r = RunCli("stream " + dead + PlanArgs(300) + " --occupancy " + none);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(none + ": cannot read"));
  // The control: good files go on to the (dead) server.
  std::ofstream(bad) << "obstacles: [{disc: {x_m: 1, y_m: 1, radius_m: 1}}]\n";
  r = RunCli("plan " + dead + PlanArgs(300) + " --obstacles " + bad);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("UNAVAILABLE"));
}

// --check: the independent checker's verdict on the answer, against the map file, the request's
// obstacles and patch (here all outside the robot's reach, so that the answer is the same with or
// without them), the requested start and the goal.
TEST_F(ClientTest, CheckGivesTheIndependentVerdictWithTheRequestsWorld) {
  server::TempDir dir;
  const std::string obstacles = (dir.path() / "o.json").string();
  std::ofstream(obstacles) << R"({"safety_margin_m": 0.1, "obstacles": [
      {"id": "far", "disc": {"x_m": -5, "y_m": -5, "radius_m": 0.5}},
      {"id": "leaving", "disc": {"x_m": -3, "y_m": -3, "radius_m": 0.3},
       "velocity": {"vx_mps": -1, "vy_mps": 0}}]})";
  std::ofstream(dir.path() / "p.pgm", std::ios::binary) << "P5\n2 2\n255\n"
                                                        << std::string(4, static_cast<char>(254));
  const std::string patch = (dir.path() / "p.yaml").string();
  std::ofstream(patch) << "image: p.pgm\nresolution: 0.1\norigin: [0.2, 0.2, 0.0]\nnegate: 0\n"
                          "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string world = " --map-dir " LCPLAN_SOURCE_DIR "/data/maps --obstacles " + obstacles +
                            " --occupancy " + patch + " --check";
  CliResult r = RunCli("plan --json " + Server() + " " + CappedPlanArgs() + world);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_THAT(lines[0], HasSubstr("\"outcome\":\"exact_solution\""));
  const nlohmann::json check = nlohmann::json::parse(lines[1]);
  EXPECT_EQ(check["type"], "check");
  EXPECT_EQ(check["verdict"], "valid") << lines[1];
  EXPECT_TRUE(check["obstacle_index"].is_null());
  EXPECT_GT(check["samples"].get<int>(), 100);
  EXPECT_GT(check["min_obstacle_clearance_m"].get<double>(), 1.0);
  r = RunCli("stream " + Server() + " " + CappedPlanArgs() + world);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("check: valid ("));
}

TEST_F(ClientTest, PlanSamplesInJsonTextAndCsv) {
  const std::string args = PlanArgs(300) + " --stop-at-first-solution --sample-period-s 0.5";
  CliResult r = RunCli("plan --json " + Server() + " " + args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"samples\":[[0.0,"));
  EXPECT_THAT(r.out, HasSubstr("],[0.5,"));
  // Without the option there is no samples key at all.
  r = RunCli("plan --json " + Server() + " " + PlanArgs(300) + " --stop-at-first-solution");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("samples")));
  // Text: a header naming the columns, then one line per sample.
  r = RunCli("plan " + Server() + " " + args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("samples: time_s x_m y_m theta_rad"));
  EXPECT_THAT(r.out, HasSubstr("\n  0.500 "));
  // CSV: the header names the units; rows at 0, 0.5, 1, ...
  server::TempDir dir;
  const auto csv = dir.path() / "samples.csv";
  r = RunCli("plan " + Server() + " " + args + " --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = Lines(ReadAll(csv));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0], server_->World().robot.state_dim() == 5
                         ? "time_s,x_m,y_m,theta_rad,v_left_mps,v_right_mps"
                         : "time_s,x_m,y_m,theta_rad");
  EXPECT_EQ(rows[1].substr(0, 2), "0,");
  EXPECT_EQ(rows[2].substr(0, 4), "0.5,");
  // --csv needs samples to write.
  r = RunCli("plan " + Server() + " " + PlanArgs(300) + " --csv " + csv.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--sample-period-s"));
}

TEST_F(ClientTest, PngAsksForSamplesAndSvgIsWritten) {
  server::TempDir dir;
  const auto svg = dir.path() / "plan.svg";
  const CliResult r = RunCli("plan --json " + Server() + " " + PlanArgs(300) +
                             " --stop-at-first-solution --map-dir " + LCPLAN_SOURCE_DIR +
                             "/data/maps --png " + svg.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"samples\":[[0.0,"));  // every model step, for the true path
  const std::string bytes = ReadAll(svg);
  EXPECT_THAT(bytes, HasSubstr("<svg"));
  EXPECT_THAT(bytes, HasSubstr("<image"));  // the map raster
}

TEST_F(ClientTest, StreamPrintsImprovementsThenTheFinal) {
  const CliResult r = RunCli("stream --json " + Server() + " " + CappedPlanArgs());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_GE(lines.size(), 2u);
  for (size_t i = 0; i + 1 < lines.size(); ++i)
    EXPECT_THAT(lines[i], HasSubstr("\"type\":\"improvement\""));
  EXPECT_THAT(lines.back(), HasSubstr("\"type\":\"final\""));
  EXPECT_THAT(lines.back(), HasSubstr("\"outcome\":\"exact_solution\""));
}

TEST_F(ClientTest, PredictBatch) {
  const plan::Problem p = *problem_;
  const bool second = server_->World().robot.state_dim() == 5;
  const std::string state =
      absl::StrFormat("%.4f,%.4f,0%s", p.start.x, p.start.y, second ? ",0,0" : "");
  const std::string wp =
      absl::StrFormat("%.4f,%.4f,0.3%s", p.start.x + 1, p.start.y + 0.2, second ? ",0.1,0.1" : "");
  const CliResult r = RunCli(absl::StrFormat(
      "predict --json %s --model %s --state %s --waypoint %s --state %s --waypoint %s", Server(),
      server_->model(), state, wp, state, wp));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"predictions\":[{\"control\":["));
  EXPECT_THAT(r.out, HasSubstr("\"position_error_m\":"));
  EXPECT_THAT(r.out, HasSubstr("\"reached\":["));
}

// The human output notes a prediction that misses its waypoint by far (one control does not get
// there), and not one that reaches it.
TEST_F(ClientTest, PredictNotesAWaypointOneControlDoesNotReach) {
  const plan::Problem p = *problem_;
  const bool second = server_->World().robot.state_dim() == 5;
  const std::string state =
      absl::StrFormat("%.4f,%.4f,0%s", p.start.x, p.start.y, second ? ",0,0" : "");
  // Reached by one control from rest (README's example, as an offset), and half a turn behind.
  const std::string near = absl::StrFormat("%.4f,%.4f,0.15%s", p.start.x + 0.8, p.start.y + 0.1,
                                           second ? ",0.4,0.45" : "");
  const std::string behind = absl::StrFormat("%.4f,%.4f,3.1%s", p.start.x - 1.0, p.start.y + 0.5,
                                             second ? ",0.5,0.5" : "");
  CliResult r = RunCli(absl::StrFormat("predict %s --model %s --state %s --waypoint %s", Server(),
                                       server_->model(), state, near));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("note:"))) << r.out;
  r = RunCli(absl::StrFormat("predict %s --model %s --state %s --waypoint %s", Server(),
                             server_->model(), state, behind));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("note: the control ends")) << r.out;
}

TEST_F(ClientTest, RpcErrorIsOneStderrLineWithTheCodeName) {
  CliResult r = RunCli("plan " + Server() + " " + PlanArgs(200, "dirt_ma", "nan"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_THAT(r.err, StartsWith("INVALID_ARGUMENT: start.x_m is NaN"));
  r = RunCli("plan " + Server() + " " + PlanArgs(200, "astar"));
  EXPECT_THAT(r.err, StartsWith("INVALID_ARGUMENT"));
  // The deadline outlasts the service config's retries (5 attempts, at most 1.5 s of backoff).
  r = RunCli("maps --server 127.0.0.1:1 --deadline-ms 3000");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, StartsWith("UNAVAILABLE"));
}

TEST_F(ClientTest, LoadPredictClosedLoop) {
  const plan::Problem p = *problem_;
  const bool second = server_->World().robot.state_dim() == 5;
  const std::string tail = second ? ",0,0" : "";
  const CliResult r = RunCli(absl::StrFormat(
      "load --json %s --rpc predict --model %s --state %.3f,%.3f,0%s --waypoint %.3f,%.3f,0%s "
      "--concurrency 4 --count 200",
      Server(), server_->model(), p.start.x, p.start.y, tail, p.start.x + 1, p.start.y, tail));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"\"count\":200", "\"rps\":", "\"min_ms\":", "\"mean_ms\":", "\"p50_ms\":",
                          "\"p90_ms\":", "\"p95_ms\":", "\"p99_ms\":", "\"p999_ms\":",
                          "\"max_ms\":", "\"codes\":{\"OK\":200}", "\"errors\":{}"}) {
    EXPECT_THAT(r.out, HasSubstr(key));
  }
}

// Six plans in flight against two slots, without the channel's retries: every call is refused
// at once by RESOURCE_EXHAUSTED at least once, yet with --max-attempts each is retried with
// backoff until a slot is free, so all 12 are answered OK, and the report counts the retries.
TEST_F(ClientTest, LoadRetriesRefusalsWithBackoffWithinTheDeadline) {
  const CliResult r = RunCli("load --json --service-config none " + Server() +
                             " --rpc plan --concurrency 6 --count 12 --max-attempts 30 " +
                             PlanArgs(200, "dirt_rand"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"codes\":{\"OK\":12}"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GE(j.at("retries").get<int>(), 4) << "four of the first six calls find no free slot";
}

// A load whose calls fail exits 1 (saying so on stderr) unless --allow-failures; the report says
// which retries it counts: its own (--max-attempts), not the service config's.
TEST_F(ClientTest, LoadExitsNonZeroWhenCallsFailAndSaysWhichRetriesItCounts) {
  const std::string dead =
      "load --server 127.0.0.1:1 --deadline-ms 300 --rpc list_models --count 3 ";
  CliResult r = RunCli(dead + "--json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("load: 3 calls failed"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("failed").get<int>(), 3);
  EXPECT_EQ(j.at("channel_max_attempts").get<int>(), 5);
  r = RunCli(dead + "--json --allow-failures");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--allow-failures: exit 0"));

  r = RunCli("load " + Server() + " --rpc list_models --count 5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Retries: 0 (calls sent again by lcplan load, --max-attempts)"));
  EXPECT_THAT(r.out, HasSubstr("not counted: the service config's own retries (up to 5 attempts"));
  r = RunCli("load --service-config none " + Server() + " --rpc list_models --count 5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("not counted")));
}

TEST_F(ClientTest, LoadPlanOpenLoopReportsPlanDistributions) {
  const CliResult r =
      RunCli("load --json " + Server() + " --rpc plan --rate 5 --count 4 " + PlanArgs(100));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"count\":4"));
  EXPECT_THAT(r.out, HasSubstr("\"solved_share\":"));
  EXPECT_THAT(r.out, HasSubstr("\"cost_s\":{\"count\":"));
  EXPECT_THAT(r.out, HasSubstr("\"iterations\":{\"count\":"));
  const CliResult text = RunCli("load " + Server() + " --rpc list_models --count 20");
  EXPECT_THAT(text.out, HasSubstr("Requests/sec"));
  EXPECT_THAT(text.out, HasSubstr("[OK] 20"));
}

TEST_F(ClientTest, ServerListBalancesRoundRobin) {
  server::ServerOptions options;
  options.log_requests = false;
  auto second = server::LoopbackServer::Start(
      server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  ASSERT_TRUE(second.ok()) << second.status();
  const CliResult r =
      RunCli(absl::StrFormat("load --json --server %s,%s --rpc list_models --count 200",
                             server_->address(), (*second)->address()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"codes\":{\"OK\":200}"));
  const double a =
      server_->server().metrics().handled_count(server::Method::kListModels, grpc::StatusCode::OK);
  const double b = (*second)->server().metrics().handled_count(server::Method::kListModels,
                                                               grpc::StatusCode::OK);
  // round_robin sends the first calls to whichever server connects first, then alternates: each
  // gets a fair share, well above a quarter of the calls.
  EXPECT_GE(b, 50) << "both servers get calls";
  EXPECT_GE(a, 50);
}

}  // namespace
}  // namespace lcplan::client
