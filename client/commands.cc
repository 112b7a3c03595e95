#include "client/commands.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "client/channel.h"
#include "client/draw.h"
#include "client/json.h"
#include "client/plan_check.h"
#include "client/scene.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "lcplan/v1/planner.grpc.pb.h"

namespace lcplan::client {

double DeadlineMs(const CommonFlags& common, double fallback_ms) {
  return common.deadline_ms > 0 ? common.deadline_ms : fallback_ms;
}

std::string FindMapFileInDir(const std::string& map_dir, const std::string& map,
                             std::string* tried) {
  // The formats mapfile reads, in this order.
  static constexpr const char* kExtensions[] = {".map", ".yaml", ".yml", ".png", ".pgm"};
  for (const char* ext : kExtensions) {
    const std::string path = (std::filesystem::path(map_dir) / (map + ext)).string();
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec) &&
        std::ifstream(path, std::ios::binary).is_open()) {
      return path;
    }
    *tried += (tried->empty() ? "" : ", ") + path;
  }
  return "";
}

namespace {

constexpr double kDefaultDeadlineMs = 10000.0;
// Plans: the deadline is the budget plus this, unless --deadline-ms is given.
constexpr double kPlanDeadlineSlackMs = 10000.0;

int Usage(const std::string& message) {
  std::cerr << "usage: " << message << "\n";
  return 2;
}

// The status line, and on the next line a hint when the failure looks like a TLS mismatch
// (channel.h ConnectionHint).
int RpcFailed(const grpc::Status& status, const ChannelOptions& channel) {
  std::cerr << StatusLine(status) << "\n";
  const std::string hint = ConnectionHint(status, channel);
  if (!hint.empty()) std::cerr << hint << "\n";
  return 1;
}

std::unique_ptr<v1::Planner::Stub> Stub(const CommonFlags& common, std::string* error) {
  std::shared_ptr<grpc::Channel> channel = MakeChannel(common.server, common.channel, error);
  return channel ? v1::Planner::NewStub(channel) : nullptr;
}

void PrintLine(const std::string& line) { std::cout << line << "\n" << std::flush; }

// A unary method of the Planner stub.
template <typename Request, typename Response>
using StubMethod = grpc::Status (v1::Planner::Stub::*)(grpc::ClientContext*, const Request&,
                                                       Response*);

// One unary Planner call under the command's deadline (--deadline-ms, else fallback_deadline_ms).
template <typename Request, typename Response>
grpc::Status Call(v1::Planner::Stub* stub, StubMethod<Request, Response> method,
                  const CommonFlags& common, double fallback_deadline_ms, const Request& request,
                  Response* response) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, DeadlineMs(common, fallback_deadline_ms));
  return (stub->*method)(&ctx, request, response);
}

// The entry called `name` of a listing (ListMaps: the map's resolution and radius, for drawing;
// ListModels: the model's step, wheel speeds and state names, for samples and drawing).
// `entries(response)` is the listing's repeated field and `noun` its entries' name ("map").
// False with *status the call's error, or NOT_FOUND when no entry has that name.
template <typename Request, typename Response, typename Entries, typename Info>
bool FindInfo(v1::Planner::Stub* stub, const CommonFlags& common,
              StubMethod<Request, Response> method, Entries entries, const char* noun,
              const std::string& name, Info* info, grpc::Status* status) {
  Response response;
  *status = Call(stub, method, common, kDefaultDeadlineMs, Request(), &response);
  if (!status->ok()) return false;
  for (const Info& entry : entries(response)) {
    if (entry.name() == name) {
      *info = entry;
      return true;
    }
  }
  *status = grpc::Status(grpc::StatusCode::NOT_FOUND,
                         std::string(noun) + " \"" + name + "\" is not loaded");
  return false;
}

// The listings' entries, for FindInfo.
const auto& MapEntries(const v1::ListMapsResponse& response) { return response.maps(); }
const auto& ModelEntries(const v1::ListModelsResponse& response) { return response.models(); }

// The model's state names with units, the samples' columns.
std::vector<std::string> StateNames(const v1::ModelInfo& model) {
  return {model.state_names().begin(), model.state_names().end()};
}

bool Readable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  return std::ifstream(path, std::ios::binary).is_open();
}

// The map file --png and --check read: --map-file, else the first of <map-dir>/<map>.map, .yaml,
// .yml, .png, .pgm that can be read. Empty with *error naming what was tried and what to pass.
std::string FindMapFile(const PlanCommandFlags& flags, const std::string& map, std::string* error) {
  const std::string what = flags.png.empty() ? "--check" : "--png";
  if (!flags.map_file.empty()) {
    if (Readable(flags.map_file)) return flags.map_file;
    *error = what + " reads the map from --map-file " + flags.map_file +
             ", which is not a readable file";
    return "";
  }
  std::string tried;
  if (std::string path = FindMapFileInDir(flags.map_dir, map, &tried); !path.empty()) return path;
  *error = what + " needs the map file of \"" + map + "\" and none was found (tried " + tried +
           "); pass --map-file FILE (the .map, ROS map .yaml or image its bundle was made from) "
           "or --map-dir DIR (the directory that holds it)";
  return "";
}

// What --png, --csv and --check read besides the answer, gathered before the plan is sent.
struct Outputs {
  v1::ModelInfo model;
  v1::MapInfo map;
  std::string map_file;              // --png, --check
  std::optional<DrawnMap> drawn;     // --png
  std::optional<check::Grid> check;  // --check
};

// The local half of the outputs' checks, before any call: --csv needs samples; the map file for
// --png and --check can be read; --png's directory exists. Returns an exit code (0: go on).
int CheckOutputFlags(const PlanCommandFlags& flags, const std::string& map, Outputs* outputs) {
  if (!flags.csv.empty() && !(flags.plan.sample_period_s > 0)) {
    return Usage("--csv writes the answer's samples: give --sample-period-s too");
  }
  if (flags.png.empty() && !flags.check) return 0;
  std::string error;
  outputs->map_file = FindMapFile(flags, map, &error);
  if (outputs->map_file.empty()) return Usage(error);
  if (!flags.png.empty()) {
    std::filesystem::path dir = std::filesystem::path(flags.png).parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec) || access(dir.c_str(), W_OK) != 0) {
      return Usage("--png " + flags.png + ": cannot write into " + dir.string() +
                   " (no such directory, or not writable)");
    }
  }
  return 0;
}

// What the answer's outputs need from the server before the plan call: the model's info when
// samples, --csv, --png or --check are asked for; for --png and --check the map's info and the
// map file read and matched to it; and for --png without --sample-period-s samples every model
// step (the true path). Returns an exit code (0: go on).
int PrepareOutputs(v1::Planner::Stub* stub, const CommonFlags& common,
                   const PlanCommandFlags& flags, v1::PlanRequest* request, Outputs* outputs) {
  if (flags.png.empty() && flags.csv.empty() && !flags.check && !(flags.plan.sample_period_s > 0)) {
    return 0;
  }
  grpc::Status status;
  if (!FindInfo(stub, common, &v1::Planner::Stub::ListModels, ModelEntries, "model",
                request->model(), &outputs->model, &status)) {
    return RpcFailed(status, common.channel);
  }
  if (!flags.png.empty() && request->sample_period_s() == 0.0) {
    request->set_sample_period_s(outputs->model.step_s());
  }
  if (flags.png.empty() && !flags.check) return 0;
  if (!FindInfo(stub, common, &v1::Planner::Stub::ListMaps, MapEntries, "map", request->map(),
                &outputs->map, &status)) {
    return RpcFailed(status, common.channel);
  }
  const std::string pass = "; pass --map-file FILE (the map its bundle was made from)";
  if (!flags.png.empty()) {
    absl::StatusOr<DrawnMap> drawn = LoadDrawnMap(outputs->map_file, outputs->map);
    if (!drawn.ok()) return Usage("--png: " + std::string(drawn.status().message()) + pass);
    outputs->drawn = *std::move(drawn);
  }
  if (flags.check) {
    check::Grid grid;
    std::string error;
    if (!LoadCheckGrid(outputs->map_file, outputs->map, &grid, &error)) {
      return Usage("--check: " + error + pass);
    }
    outputs->check = std::move(grid);
  }
  return 0;
}

// The request from the flags and the files they name, all checked before anything is sent.
// Returns an exit code (0: go on).
int BuildRequest(const PlanCommandFlags& flags, v1::PlanRequest* request) {
  absl::StatusOr<v1::PlanRequest> built = BuildPlanRequest(flags.plan);
  if (!built.ok()) return Usage(std::string(built.status().message()));
  *request = *std::move(built);
  std::string error;
  if (!AddSceneFiles(flags.obstacles, flags.occupancy, request, &error)) return Usage(error);
  return 0;
}

// --check after the answer arrived: the independent checker's verdict on stdout (--json: a
// CheckJson line) or stderr. Returns an exit code (3: rejected).
int CheckOutputs(const CommonFlags& common, const PlanCommandFlags& flags,
                 const v1::PlanRequest& request, const v1::PlanResponse& response,
                 const Outputs& outputs) {
  if (!flags.check) return 0;
  const check::CheckResult r =
      CheckAnswer(*outputs.check, outputs.map, outputs.model, request, response);
  if (common.json) {
    PrintLine(CheckJson(r));
  } else {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "check: %s (%llu samples, map clearance %.3f m, obstacle clearance %.3f m)",
                  check::VerdictName(r.verdict), static_cast<unsigned long long>(r.samples),
                  r.min_clearance_m, r.min_obstacle_clearance_m);
    std::cerr << line << (r.detail.empty() ? "" : ": " + r.detail) << "\n";
  }
  return r.verdict == check::Verdict::kValid ? 0 : 3;
}

// --csv and --png after the answer arrived. Returns an exit code.
int WriteOutputs(const CommonFlags& common, const PlanCommandFlags& flags,
                 const v1::PlanRequest& request, const v1::PlanResponse& response,
                 const Outputs& outputs) {
  if (!flags.csv.empty()) {
    std::ofstream out(flags.csv, std::ios::binary);
    out << SamplesTable(response.trajectory(), StateNames(outputs.model), SamplesFormat::kCsv);
    out.close();
    if (!out) {
      std::cerr << "csv: " << flags.csv << ": cannot write\n";
      return 1;
    }
    if (!common.json) std::cerr << "wrote " << flags.csv << "\n";
  }
  if (flags.png.empty()) return 0;
  std::string error;
  if (!WritePlanPicture(*outputs.drawn, outputs.map, outputs.model, request, response, flags.png,
                        &error)) {
    // An older picture left at that path would pass for this answer's.
    std::error_code ec;
    const bool removed = std::filesystem::remove(flags.png, ec);
    std::cerr << "png: " << error << (removed ? " (the older " + flags.png + " is removed)" : "")
              << "\n";
    return 1;
  }
  if (!common.json) std::cerr << "wrote " << flags.png << "\n";
  return 0;
}

// `lcplan maps` and `lcplan models`: one listing call, printed as one JSON line (--json: `json`)
// or as `print_text` prints it. Returns an exit code.
template <typename Request, typename Response, typename PrintText>
int RunListing(const CommonFlags& common, StubMethod<Request, Response> method,
               std::string (*json)(const Response&), PrintText print_text) {
  std::string error;
  auto stub = Stub(common, &error);
  if (!stub) return Usage(error);
  Response response;
  const grpc::Status status =
      Call(stub.get(), method, common, kDefaultDeadlineMs, Request(), &response);
  if (!status.ok()) return RpcFailed(status, common.channel);
  if (common.json) {
    PrintLine(json(response));
  } else {
    print_text(response);
  }
  return 0;
}

// One line of `lcplan maps`.
std::string MapLine(const v1::MapInfo& m) {
  char line[256];
  std::snprintf(line, sizeof(line),
                "%-16s %5ux%-5u cells  %.2f m/cell  %.1f x %.1f m  radius %.2f m  %llu free  "
                "medial axis %u nodes / %u edges",
                m.name().c_str(), m.width_cells(), m.height_cells(), m.resolution_m(), m.width_m(),
                m.height_m(), m.radius_m(), static_cast<unsigned long long>(m.free_cells()),
                m.medial_axis_nodes(), m.medial_axis_edges());
  std::string text = line;
  if (m.origin_x_m() != 0.0 || m.origin_y_m() != 0.0) {
    std::snprintf(line, sizeof(line), "  origin (%g, %g) m", m.origin_x_m(), m.origin_y_m());
    text += line;
  }
  return text;
}

// One line of `lcplan models`.
std::string ModelLine(const v1::ModelInfo& m) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "%-14s %-12s track %.2f m  |v| <= %.2f m/s  control in [%g, %g]  step %.2f s  "
                "t in [%.1f, %.1f] s  footprint r %.2f m  %u parameters  validation loss %.4g",
                m.name().c_str(), m.system().c_str(), m.track_width_m(), m.wheel_speed_max_mps(),
                m.control_min_size() ? m.control_min(0) : 0.0,
                m.control_max_size() ? m.control_max(0) : 0.0, m.step_s(), m.t_min_s(), m.t_max_s(),
                m.footprint_radius_m(), m.parameters(), m.validation_loss());
  return line;
}

}  // namespace

int RunHealth(const CommonFlags& common, const HealthFlags& flags) {
  std::string error;
  // Health asks the server itself: no service config, so client-side health checking cannot
  // turn a NOT_SERVING answer into an unroutable call.
  ChannelOptions direct = common.channel;
  direct.service_config = "none";
  std::shared_ptr<grpc::Channel> channel = MakeChannel(common.server, direct, &error);
  if (!channel) return Usage(error);
  auto stub = grpc::health::v1::Health::NewStub(channel);
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::microseconds(static_cast<int64_t>(flags.wait_ms * 1e3));
  for (;;) {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, DeadlineMs(common, 2000.0));
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(flags.service);
    grpc::health::v1::HealthCheckResponse response;
    const grpc::Status status = stub->Check(&ctx, request, &response);
    const bool serving =
        status.ok() && response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
    if (serving || std::chrono::steady_clock::now() >= give_up) {
      if (!status.ok()) return RpcFailed(status, direct);
      const std::string name =
          grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
      if (common.json) {
        PrintLine(HealthJson(flags.service, name));
      } else {
        PrintLine(flags.service + ": " + name);
      }
      return serving ? 0 : 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

int RunMaps(const CommonFlags& common) {
  return RunListing(common, &v1::Planner::Stub::ListMaps, MapsJson,
                    [](const v1::ListMapsResponse& response) {
                      for (const v1::MapInfo& m : response.maps()) PrintLine(MapLine(m));
                    });
}

int RunModels(const CommonFlags& common) {
  return RunListing(common, &v1::Planner::Stub::ListModels, ModelsJson,
                    [](const v1::ListModelsResponse& response) {
                      for (const v1::ModelInfo& m : response.models()) PrintLine(ModelLine(m));
                    });
}

int RunPlan(const CommonFlags& common, const PlanCommandFlags& flags) {
  v1::PlanRequest request;
  if (int code = BuildRequest(flags, &request); code != 0) return code;
  Outputs outputs;
  if (int code = CheckOutputFlags(flags, request.map(), &outputs); code != 0) return code;
  std::string error;
  auto stub = Stub(common, &error);
  if (!stub) return Usage(error);
  if (int code = PrepareOutputs(stub.get(), common, flags, &request, &outputs); code != 0) {
    return code;
  }
  v1::PlanResponse response;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status status = Call(stub.get(), &v1::Planner::Stub::Plan, common,
                                   flags.plan.budget_ms + kPlanDeadlineSlackMs, request, &response);
  const double latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!status.ok()) return RpcFailed(status, common.channel);
  if (common.json) {
    PrintLine(PlanJson(response, latency_ms));
  } else {
    PrintLine(PlanSummary(response));
    if (flags.plan.sample_period_s > 0) {
      PrintLine(
          SamplesTable(response.trajectory(), StateNames(outputs.model), SamplesFormat::kText));
    }
  }
  if (int code = WriteOutputs(common, flags, request, response, outputs); code != 0) return code;
  return CheckOutputs(common, flags, request, response, outputs);
}

int RunStream(const CommonFlags& common, const PlanCommandFlags& flags) {
  v1::PlanRequest request;
  if (int code = BuildRequest(flags, &request); code != 0) return code;
  Outputs outputs;
  if (int code = CheckOutputFlags(flags, request.map(), &outputs); code != 0) return code;
  std::string error;
  auto stub = Stub(common, &error);
  if (!stub) return Usage(error);
  if (int code = PrepareOutputs(stub.get(), common, flags, &request, &outputs); code != 0) {
    return code;
  }
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, DeadlineMs(common, flags.plan.budget_ms + kPlanDeadlineSlackMs));
  const auto t0 = std::chrono::steady_clock::now();
  auto reader = stub->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  v1::PlanResponse final_response;
  bool have_final = false;
  while (reader->Read(&progress)) {
    const double at_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (progress.has_improvement()) {
      const v1::Improvement& imp = progress.improvement();
      if (common.json) {
        PrintLine(ImprovementJson(imp, at_ms));
      } else {
        char line[160];
        std::snprintf(
            line, sizeof(line), "improvement: %.3f s, iteration %llu, cost %.1f s (%d controls)",
            imp.sample().time_s(), static_cast<unsigned long long>(imp.sample().iteration()),
            imp.sample().cost_s(), imp.trajectory().controls_size());
        PrintLine(line);
      }
    } else if (progress.has_final()) {
      final_response = progress.final();
      have_final = true;
      if (common.json) {
        PrintLine(FinalJson(final_response, at_ms));
      } else {
        PrintLine("final: " + PlanSummary(final_response));
        if (flags.plan.sample_period_s > 0) {
          PrintLine(SamplesTable(final_response.trajectory(), StateNames(outputs.model),
                                 SamplesFormat::kText));
        }
      }
    }
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) return RpcFailed(status, common.channel);
  if (!have_final) {
    return RpcFailed(
        grpc::Status(grpc::StatusCode::INTERNAL, "stream ended without a final message"),
        common.channel);
  }
  if (int code = WriteOutputs(common, flags, request, final_response, outputs); code != 0) {
    return code;
  }
  return CheckOutputs(common, flags, request, final_response, outputs);
}

namespace {

// One query from --state and --waypoint text; kInvalidArgument naming the flag (ParseNumbers).
absl::Status AddPredictQuery(const std::string& state, const std::string& waypoint,
                             v1::PredictRequest* request) {
  absl::StatusOr<std::vector<double>> s = ParseNumbers(state, "--state");
  if (!s.ok()) return s.status();
  absl::StatusOr<std::vector<double>> w = ParseNumbers(waypoint, "--waypoint");
  if (!w.ok()) return w.status();
  v1::PredictQuery* q = request->add_queries();
  for (double v : *s) q->mutable_state()->add_values(v);
  for (double v : *w) q->mutable_waypoint()->add_values(v);
  return absl::OkStatus();
}

}  // namespace

// A prediction that ends further than this from its waypoint (or turned further off) is noted as
// likely outside what one control of the robot reaches (the model's data): the shipped models'
// median position errors are 0.04-0.05 m, their p90 0.11-0.12 m and 0.38-0.40 rad
// (models/eval/*.eval.json).
constexpr double kPredictNotePositionM = 0.25;
constexpr double kPredictNoteHeadingRad = 0.5;

int RunPredict(const CommonFlags& common, const PredictFlags& flags) {
  if (flags.states.size() != flags.waypoints.size() || flags.states.empty()) {
    return Usage("give --state and --waypoint equally often (once per query)");
  }
  std::string error;
  auto stub = Stub(common, &error);
  if (!stub) return Usage(error);
  v1::PredictRequest request;
  request.set_model(flags.model);
  for (size_t i = 0; i < flags.states.size(); ++i) {
    absl::Status s = AddPredictQuery(flags.states[i], flags.waypoints[i], &request);
    if (!s.ok()) return Usage(std::string(s.message()));
  }
  v1::PredictResponse response;
  const grpc::Status status =
      Call(stub.get(), &v1::Planner::Stub::Predict, common, kDefaultDeadlineMs, request, &response);
  if (!status.ok()) return RpcFailed(status, common.channel);
  if (common.json) {
    PrintLine(PredictJson(response));
    return 0;
  }
  for (const v1::Prediction& p : response.predictions()) {
    std::string reached;
    for (double v : p.reached().values())
      reached += (reached.empty() ? "" : ", ") + std::to_string(v);
    char line[512];
    std::snprintf(line, sizeof(line),
                  "control (%.4f, %.4f) for %.1f s -> reached (%s); position error %.3f m, "
                  "heading error %.3f rad",
                  p.control().values_size() > 0 ? p.control().values(0) : 0.0,
                  p.control().values_size() > 1 ? p.control().values(1) : 0.0, p.duration_s(),
                  reached.c_str(), p.position_error_m(), p.heading_error_rad());
    PrintLine(line);
    if (p.position_error_m() > kPredictNotePositionM ||
        p.heading_error_rad() > kPredictNoteHeadingRad) {
      PrintLine(absl::StrFormat(
          "  note: the control ends %.2f m / %.2f rad from the waypoint: one control of this robot "
          "probably does not reach it from this state (outside the model's data: nearer, less "
          "turned, or speeds the robot can reach within one control)",
          p.position_error_m(), p.heading_error_rad()));
    }
  }
  return 0;
}

int RunLoad(const CommonFlags& common, const LoadFlags& flags) {
  std::string error;
  auto stub = Stub(common, &error);
  if (!stub) return Usage(error);
  LoadOptions o;
  o.concurrency = flags.concurrency;
  o.rate_rps = flags.rate_rps;
  o.duration_s = flags.duration_s;
  o.count = flags.count;
  o.max_attempts = flags.max_attempts;
  o.deadline_ms = DeadlineMs(common, kDefaultDeadlineMs);
  o.progress = isatty(STDERR_FILENO) != 0;
  if (flags.rpc == "predict") {
    o.rpc = LoadRpc::kPredict;
    if (flags.predict.states.size() != 1 || flags.predict.waypoints.size() != 1) {
      return Usage("load --rpc predict needs --model, one --state and one --waypoint");
    }
    absl::Status s =
        AddPredictQuery(flags.predict.states[0], flags.predict.waypoints[0], &o.predict);
    if (!s.ok()) return Usage(std::string(s.message()));
    o.predict.set_model(flags.predict.model);
    const v1::PredictQuery query = o.predict.queries(0);
    for (int i = 1; i < std::max(1, flags.batch); ++i) *o.predict.add_queries() = query;
  } else if (flags.rpc == "plan") {
    o.rpc = LoadRpc::kPlan;
    absl::StatusOr<v1::PlanRequest> built = BuildPlanRequest(flags.plan);
    if (!built.ok()) return Usage(std::string(built.status().message()));
    o.plan_request = [request = *std::move(built)](uint64_t) { return request; };
  } else if (flags.rpc == "list_models") {
    o.rpc = LoadRpc::kListModels;
  } else {
    return Usage("--rpc is predict, plan or list_models");
  }
  const std::string bad = CheckLoadOptions(o);
  if (!bad.empty()) return Usage(bad);
  LoadReport report = client::RunLoad(stub.get(), o);
  report.channel_max_attempts = ServiceConfigMaxAttempts(common.channel);
  if (common.json) {
    PrintLine(LoadReportJson(report));
  } else {
    std::cout << LoadReportText(report) << std::flush;
  }
  if (report.failed == 0) return 0;
  std::cerr << "load: " << report.failed << " calls failed (not OK, or not sent; see the errors)"
            << (flags.allow_failures ? "; --allow-failures: exit 0" : "; exit 1") << "\n";
  for (const CallRecord& r : report.records) {
    const std::string hint = ConnectionHint(grpc::Status(r.code, r.error), common.channel);
    if (!hint.empty()) {
      std::cerr << hint << "\n";
      break;
    }
  }
  return flags.allow_failures ? 0 : 1;
}

}  // namespace lcplan::client
