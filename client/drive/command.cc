#include "client/drive/command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "client/channel.h"
#include "client/drive/animation.h"
#include "client/plan_check.h"
#include "client/requests.h"
#include "grpcpp/client_context.h"

namespace lcplan::client::drive {
namespace {

constexpr double kListDeadlineMs = 10000.0;

// The server's entries for `map` and `model`. False with *error (the RPC's status line, or which
// one the server does not have).
bool FindArtifacts(v1::Planner::Stub* stub, const std::string& map, const std::string& model,
                   v1::MapInfo* map_info, v1::ModelInfo* model_info, std::string* error) {
  v1::ListMapsResponse maps;
  v1::ListModelsResponse models;
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, kListDeadlineMs);
    const grpc::Status s = stub->ListMaps(&ctx, {}, &maps);
    if (!s.ok()) return *error = StatusLine(s), false;
  }
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, kListDeadlineMs);
    const grpc::Status s = stub->ListModels(&ctx, {}, &models);
    if (!s.ok()) return *error = StatusLine(s), false;
  }
  bool found_map = false, found_model = false;
  for (const v1::MapInfo& m : maps.maps()) {
    if (m.name() == map) *map_info = m, found_map = true;
  }
  for (const v1::ModelInfo& m : models.models()) {
    if (m.name() == model) *model_info = m, found_model = true;
  }
  if (!found_map) *error = "NOT_FOUND: the server has no map '" + map + "'";
  if (!found_model) *error = "NOT_FOUND: the server has no model '" + model + "'";
  return found_map && found_model;
}

std::unique_ptr<v1::Planner::Stub> StubOf(const CommonFlags& common, std::string* error) {
  std::shared_ptr<grpc::Channel> channel = MakeChannel(common.server, common.channel, error);
  return channel ? v1::Planner::NewStub(channel) : nullptr;
}

std::string MapFileOf(const std::string& map_file, const std::string& map_dir,
                      const std::string& map) {
  return map_file.empty() ? map_dir + "/" + map + ".map" : map_file;
}

// A number of the report, or "-" when it is null (e.g. no obstacles: no separation).
double Number(const Json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

void PrintText(const Json& j) {
  char separation[32] = "-";
  if (j["smallest_separation_m"].is_number()) {
    std::snprintf(separation, sizeof(separation), "%.2f m", Number(j["smallest_separation_m"]));
  }
  std::cout << j["scenario"].get<std::string>() << ": "
            << (j["arrived"].get<bool>() ? "arrived" : "did NOT arrive");
  if (j["arrived"].get<bool>()) std::cout << " in " << FormatSeconds(Number(j["time_to_goal_s"]));
  std::cout << "\ncollisions " << j["collisions"] << ", smallest separation " << separation
            << "\nreplans " << j["replans"] << " (failed " << j["replans_failed"]
            << ", within deadline " << j["replans_within_deadline"] << "), plan switches "
            << j["plan_switches"] << "\nreplan latency p50 "
            << FormatSeconds(Number(j["replan_latency_ms"]["p50"]) / 1e3) << " p99 "
            << FormatSeconds(Number(j["replan_latency_ms"]["p99"]) / 1e3) << "\nwarm start "
            << j["warm_start_outcomes"].dump() << ", failures " << j["failures"].dump() << "\n";
}

}  // namespace

int RunDrive(const CommonFlags& common, const DriveFlags& flags) {
  Scenario scenario;
  std::string error;
  DriveOptions options;
  if (!LoadScenario(flags.scenario, &scenario, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  if (!flags.prediction.empty()) {
    Prediction p;
    if (!ParsePrediction(flags.prediction, &p)) {
      std::cerr << "--prediction: '" << flags.prediction
                << "' is not perfect or constant_velocity\n";
      return 2;
    }
    options.prediction = p;
  }
  options.switch_margin = flags.switch_margin;
  options.noise = flags.noise;
  options.noise_seed = flags.noise_seed;
  options.realtime = flags.realtime;
  std::unique_ptr<v1::Planner::Stub> stub = StubOf(common, &error);
  v1::MapInfo map;
  v1::ModelInfo model;
  if (!stub) {
    std::cerr << error << "\n";
    return 2;
  }
  if (!FindArtifacts(stub.get(), scenario.map, scenario.model, &map, &model, &error)) {
    std::cerr << error << "\n";
    return 1;
  }
  check::Grid grid;
  if (!LoadCheckGrid(MapFileOf(scenario.map_file, flags.map_dir, scenario.map), map, &grid,
                     &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  DriveLog log;
  DriveReport report;
  if (!Drive(stub.get(), scenario, model, map, grid, options, &log, &report, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  Scenario shown = scenario;
  shown.prediction = options.prediction.value_or(scenario.prediction);
  const Json j = DriveReportJson(scenario, options, report, log);
  if (!flags.svg.empty() &&
      !WriteDriveSvg(flags.svg, grid, shown, log, report,
                     map.radius_m() > 0 ? map.radius_m() : model.footprint_radius_m(),
                     flags.svg_still_at_s, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  if (common.json) {
    PrintJsonLine(j);
  } else {
    PrintText(j);
  }
  return 0;
}

}  // namespace lcplan::client::drive
