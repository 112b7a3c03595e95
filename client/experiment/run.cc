#include "client/experiment/run.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "client/channel.h"
#include "client/check/trajectory_check.h"
#include "client/experiment/config.h"
#include "client/experiment/ompl_log.h"
#include "client/experiment/progress.h"
#include "client/experiment/results.h"
#include "client/plan_check.h"
#include "client/requests.h"
#include "google/protobuf/util/json_util.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/sync/mutex.h"
#include "lcplan/v1/planner.grpc.pb.h"

namespace lcplan::client::experiment {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kListDeadlineMs = 10000.0;

// What the independent check needs to know about the maps and robots (from the servers).
struct CheckContext {
  std::map<std::string, check::Grid> grids;         // map name -> grid
  std::map<std::string, check::RobotModel> robots;  // model name -> robot
  std::map<std::string, double> radius_m;           // map name -> disc radius
};

bool Retryable(grpc::StatusCode code) {
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::RESOURCE_EXHAUSTED ||
         code == grpc::StatusCode::DEADLINE_EXCEEDED;
}

template <typename Request, typename Response, typename Method>
grpc::Status CallWithRetry(v1::Planner::Stub* stub, Method method, const Request& request,
                           Response* response) {
  grpc::Status status;
  for (int attempt = 0; attempt < 10; ++attempt) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, kListDeadlineMs);
    status = (stub->*method)(&ctx, request, response);
    if (status.ok() || !Retryable(status.error_code())) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(200 << std::min(attempt, 3)));
  }
  return status;
}

bool ReadText(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

bool BuildCheckContext(v1::Planner::Stub* stub, const ExperimentConfig& config, CheckContext* ctx,
                       std::string* error) {
  v1::ListMapsResponse maps;
  v1::ListModelsResponse models;
  grpc::Status s = CallWithRetry(stub, &v1::Planner::Stub::ListMaps, v1::ListMapsRequest(), &maps);
  if (s.ok()) {
    s = CallWithRetry(stub, &v1::Planner::Stub::ListModels, v1::ListModelsRequest(), &models);
  }
  if (!s.ok()) {
    *error = "listing the servers' maps and models: " + StatusLine(s);
    return false;
  }
  for (const std::string& name : config.maps) {
    const v1::MapInfo* info = nullptr;
    for (const v1::MapInfo& m : maps.maps()) info = m.name() == name ? &m : info;
    if (!info) {
      *error = "map " + name + " is not loaded on the server";
      return false;
    }
    const std::string path = (std::filesystem::path(config.map_dir) / (name + ".map")).string();
    std::string text;
    if (!ReadText(path, &text)) {
      *error = "cannot read " + path + " (map_dir) for the trajectory check";
      return false;
    }
    check::Grid grid;
    if (!check::ParseMovingAiGrid(text, info->resolution_m(), &grid, error)) {
      *error = path + ": " + *error;
      return false;
    }
    if (grid.width != static_cast<int>(info->width_cells()) ||
        grid.height != static_cast<int>(info->height_cells())) {
      *error = path + " is not the server's " + name + " (size differs)";
      return false;
    }
    ctx->grids[name] = std::move(grid);
    ctx->radius_m[name] = info->radius_m();
  }
  for (const std::string& name : config.robots) {
    const v1::ModelInfo* info = nullptr;
    for (const v1::ModelInfo& m : models.models()) info = m.name() == name ? &m : info;
    if (!info) {
      *error = "model " + name + " is not loaded on the server";
      return false;
    }
    check::RobotModel robot;
    robot.system =
        info->system() == "second_order" ? check::System::kSecondOrder : check::System::kFirstOrder;
    robot.track_m = info->track_width_m();
    robot.wheel_speed_max_mps = info->wheel_speed_max_mps();
    if (robot.system == check::System::kSecondOrder && info->control_max_size() > 0) {
      robot.accel_max_mps2 = info->control_max(0);
    }
    ctx->robots[name] = robot;
  }
  return true;
}

// `second_order`: the start gets zero wheel speeds (state x, y, theta, v_l, v_r).
v1::PlanRequest MakeRequest(const ExperimentConfig& config, const RunSpec& run, bool second_order) {
  const ProblemSpec& p = config.problems.at(run.map)[run.problem];
  v1::PlanRequest r;
  r.set_request_id("exp-" + run.key());
  r.set_map(run.map);
  r.set_model(run.robot);
  r.set_planner(run.planner);
  r.set_blossom(run.blossom);
  for (const auto& [name, value] : run.params) (*r.mutable_planner_params())[name] = value;
  for (double v : p.start) r.mutable_start()->add_values(v);
  if (second_order) {
    r.mutable_start()->add_values(0.0);
    r.mutable_start()->add_values(0.0);
  }
  r.mutable_goal()->set_x_m(p.goal[0]);
  r.mutable_goal()->set_y_m(p.goal[1]);
  r.mutable_goal()->set_tolerance_m(p.tolerance_m);
  r.set_budget_ms(config.budget_ms);
  r.set_max_iterations(config.max_iterations);
  r.set_seed(run.seed);
  return r;
}

std::string Fnv1a64Hex(const std::string& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Json ProtoJson(const google::protobuf::Message& m) {
  std::string text;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &text, options);
  return Json::parse(text, nullptr, false);
}

Json OptionalNumber(bool has, double v) { return has ? Json(v) : Json(nullptr); }

// The result line of one run.
Json ResultLine(const ExperimentConfig& config, const RunSpec& run, const v1::PlanRequest& request,
                const v1::PlanResponse& response, const check::CheckResult& check, int attempts,
                bool keep_path) {
  const ProblemSpec& p = config.problems.at(run.map)[run.problem];
  const v1::PlanStatistics& st = response.statistics();
  const bool solved = response.outcome() == v1::OUTCOME_EXACT_SOLUTION;
  Json j;
  j["key"] = run.key();
  j["robot"] = run.robot;
  j["map"] = run.map;
  j["problem"] = run.problem;
  j["planner"] = run.planner;
  j["blossom"] = run.blossom;
  j["params"] = run.params;  // the planner parameters the run was asked for (defaults otherwise)
  j["seed"] = run.seed;
  j["budget_ms"] = config.budget_ms;
  j["lower_bound_s"] = p.lower_bound_s;
  j["bottleneck_clearance_m"] =
      std::isfinite(p.bottleneck_clearance_m) ? Json(p.bottleneck_clearance_m) : Json("inf");
  j["outcome"] = OutcomeShortName(response.outcome());
  j["solved"] = solved;
  j["cost_s"] = OptionalNumber(solved, st.cost_s());
  j["first_solution_s"] = OptionalNumber(st.has_first_solution_s(), st.first_solution_s());
  j["first_solution_iteration"] =
      st.has_first_solution_iteration() ? Json(st.first_solution_iteration()) : Json(nullptr);
  j["first_solution_cost_s"] = OptionalNumber(
      st.cost_trace_size() > 0, st.cost_trace_size() > 0 ? st.cost_trace(0).cost_s() : 0);
  j["iterations"] = st.iterations();
  j["elapsed_s"] = st.elapsed_s();
  Json trace = Json::array();
  for (const v1::CostSample& c : st.cost_trace()) {
    trace.push_back({c.time_s(), c.iteration(), c.cost_s()});
  }
  j["cost_trace"] = trace;
  j["trajectory_fnv1a64"] = Fnv1a64Hex(response.trajectory().SerializeAsString());
  j["check"] = {{"verdict", check::VerdictName(check.verdict)},
                {"detail", check.detail},
                {"max_state_error", check.max_state_error},
                {"min_clearance_m", check.min_clearance_m},
                {"samples", check.samples}};
  j["attempts"] = attempts;
  j["request"] = ProtoJson(request);
  v1::PlanStatistics stats = st;
  stats.clear_cost_trace();  // above, as [time_s, iteration, cost_s]
  j["statistics"] = ProtoJson(stats);
  if (keep_path) {
    Json path = Json::array();
    for (const auto& [x, y] : check.polyline) path.push_back({x, y});
    j["path_xy"] = path;
  }
  return j;
}

struct Shared {
  const ExperimentConfig* config = nullptr;
  const CheckContext* check = nullptr;
  v1::Planner::Stub* stub = nullptr;
  ResultWriter* writer = nullptr;
  Progress* progress = nullptr;
  const std::vector<RunSpec>* pending = nullptr;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> retries{0};
  std::atomic<uint64_t> check_failures{0};
  sync::Mutex mu;
  std::string error GUARDED_BY(mu);  // the first error that stopped the experiment
};

void Fail(Shared* s, const std::string& error) {
  sync::MutexLock lock(&s->mu);
  if (s->error.empty()) s->error = error;
  s->stop = true;
}

// The error that stopped the experiment; "" when none did.
std::string FirstError(Shared* s) {
  sync::MutexLock lock(&s->mu);
  return s->error;
}

// One run to its final answer; false when it could not be made (the experiment stops).
bool MakeRun(Shared* s, const RunSpec& run, std::mt19937_64* rng) {
  const bool second_order = s->check->robots.at(run.robot).system == check::System::kSecondOrder;
  const v1::PlanRequest request = MakeRequest(*s->config, run, second_order);
  v1::PlanResponse response;
  grpc::Status status;
  int attempt = 0;
  for (; attempt < kMaxAttemptsPerRun && !s->stop; ++attempt) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, s->config->budget_ms + kPlanDeadlineSlackMs);
    response.Clear();
    status = s->stub->Plan(&ctx, request, &response);
    if (status.ok() || !Retryable(status.error_code())) break;
    ++s->retries;
    const double backoff =
        std::min(kMaxBackoffMs, kFirstBackoffMs * std::pow(2.0, std::min(attempt, 10)));
    std::uniform_real_distribution<double> jitter(0.5, 1.0);
    std::this_thread::sleep_for(
        std::chrono::microseconds(static_cast<int64_t>(backoff * jitter(*rng) * 1e3)));
  }
  if (s->stop) return false;
  if (!status.ok()) {
    Fail(s, "run " + run.key() + " failed after " + std::to_string(attempt + 1) +
                " attempt(s): " + StatusLine(status));
    return false;
  }
  check::CheckOptions options;
  const bool keep_path = run.map == s->config->maps.front() && run.problem == 0 &&
                         run.seed == s->config->seeds.front();
  options.polyline_every = keep_path ? 100 : 0;
  check::RobotModel robot = s->check->robots.at(run.robot);
  robot.radius_m = s->check->radius_m.at(run.map);
  // The requested start, and the goal for exact solutions, are checked too.
  const bool exact = response.outcome() == v1::OUTCOME_EXACT_SOLUTION;
  const check::CheckResult c =
      check::CheckPlan(s->check->grids.at(run.map), robot, CheckRequestOf(request, exact),
                       CheckTrajectoryOf(response.trajectory()), options);
  if (c.verdict != check::Verdict::kValid) {
    ++s->check_failures;
    std::cerr << "check: " << run.key() << ": " << check::VerdictName(c.verdict) << ": " << c.detail
              << "\n";
  }
  if (!s->writer->Append(
          ResultLine(*s->config, run, request, response, c, attempt + 1, keep_path))) {
    Fail(s, "cannot append to runs.jsonl");
    return false;
  }
  s->progress->Done(s->retries);
  return true;
}

void Worker(Shared* s, uint64_t rng_seed) {
  std::mt19937_64 rng(rng_seed);
  while (!s->stop) {
    const size_t i = s->next++;
    if (i >= s->pending->size()) return;
    if (!MakeRun(s, (*s->pending)[i], &rng)) return;
  }
}

int CountServers(const std::string& servers) {
  if (servers.find("///") != std::string::npos) return 1;
  int n = 1;
  for (char c : servers) n += c == ',';
  return n;
}

}  // namespace

int RunExperiment(const RunFlags& flags) {
  absl::StatusOr<ExperimentConfig> loaded = LoadConfig(flags.config);
  if (!loaded.ok()) {
    std::cerr << "error: " << loaded.status().message() << "\n";
    return 2;
  }
  const ExperimentConfig config = *std::move(loaded);
  std::string error;
  if (!PrepareOutputDir(flags.out_dir, CanonicalJson(config), &error)) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  std::set<std::string> done;
  for (const Json& j : ReadResults(flags.out_dir, &error)) done.insert(j["key"].get<std::string>());
  const std::vector<RunSpec> all = ExpandRuns(config);
  std::vector<RunSpec> pending;
  for (const RunSpec& r : all) {
    if (!done.count(r.key())) pending.push_back(r);
  }
  std::shared_ptr<grpc::Channel> channel = MakeChannel(flags.server, flags.channel, &error);
  if (!channel) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  auto stub = v1::Planner::NewStub(channel);
  CheckContext check;
  if (!BuildCheckContext(stub.get(), config, &check, &error)) {
    std::cerr << "error: " << error << "\n";
    return 1;
  }
  ResultWriter writer;
  if (!writer.Open(flags.out_dir, &error)) {
    std::cerr << "error: " << error << "\n";
    return 1;
  }
  const int inflight = flags.inflight > 0    ? flags.inflight
                       : config.inflight > 0 ? config.inflight
                                             : CountServers(flags.server);
  Progress progress(pending.size(), all.size() - pending.size(), flags.progress);
  Shared shared;
  shared.config = &config;
  shared.check = &check;
  shared.stub = stub.get();
  shared.writer = &writer;
  shared.progress = &progress;
  shared.pending = &pending;
  const auto start = Clock::now();
  {
    std::vector<std::jthread> workers;
    for (int i = 0; i < inflight; ++i) {
      workers.emplace_back(Worker, &shared, static_cast<uint64_t>(getpid()) * 1000 + i);
    }
  }
  progress.Finish();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  const std::vector<Json> results = ReadResults(flags.out_dir, &error);
  if (!flags.ompl_log.empty() && !WriteOmplLogs(flags.ompl_log, config, results, &error)) {
    std::cerr << "error: " << error << "\n";
    return 1;
  }
  if (flags.json) {
    Json summary = {{"runs_total", all.size()},
                    {"runs_already_done", all.size() - pending.size()},
                    {"runs_made", progress.done()},
                    {"runs_in_file", results.size()},
                    {"retries", shared.retries.load()},
                    {"check_failures", shared.check_failures.load()},
                    {"inflight", inflight},
                    {"elapsed_s", elapsed_s},
                    {"error", FirstError(&shared)}};
    jsonl::PrintJsonLine(jsonl::Json(summary));
  } else {
    std::cout << progress.done() << " runs made, " << all.size() - pending.size()
              << " already done, " << results.size() << "/" << all.size() << " in " << flags.out_dir
              << "/" << kRunsFile << ", " << shared.retries << " retries, " << shared.check_failures
              << " trajectory check failures, " << FormatSeconds(elapsed_s) << "\n";
  }
  if (const std::string stopped_by = FirstError(&shared); !stopped_by.empty()) {
    std::cerr << "error: " << stopped_by << "\n";
    return 1;
  }
  return shared.check_failures > 0 ? 3 : 0;
}

}  // namespace lcplan::client::experiment
