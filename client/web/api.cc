#include "client/web/api.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "client/experiment/aggregate.h"
#include "client/experiment/ompl_log.h"
#include "client/experiment/report.h"
#include "client/experiment/results.h"
#include "client/requests.h"
#include "google/protobuf/util/json_util.h"

namespace lcplan::client::web {
namespace {

namespace fs = std::filesystem;

bool HasRuns(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / experiment::kRunsFile, ec);
}

// Whether `name` is one of ListExperiments(root), without listing the directory.
bool IsExperiment(const std::string& root, const std::string& name) {
  if (root.empty()) return false;
  if (name == ".") return HasRuns(root);
  std::error_code ec;
  const fs::path dir = fs::path(root) / name;
  return IsSafeName(name) && !fs::is_symlink(dir, ec) && fs::is_directory(dir, ec) && HasRuns(dir);
}

// The group label of a runs.jsonl line ("dirt_ma_b8", "sst"), as the report's.
std::string GroupOf(const Json& line) {
  return experiment::PlannerLabel(line.value("planner", ""), line.value("blossom", 0u));
}

// The sorted distinct values of `key` (strings) over `lines`, or of GroupOf with key "group".
Json Distinct(const std::vector<Json>& lines, const std::string& key) {
  std::set<std::string> values;
  for (const Json& l : lines) values.insert(key == "group" ? GroupOf(l) : l.value(key, ""));
  return Json(std::vector<std::string>(values.begin(), values.end()));
}

// The runs of `lines` for `robot` (and `map`, unless empty).
std::vector<Json> Select(const std::vector<Json>& lines, const std::string& robot,
                         const std::string& map) {
  std::vector<Json> out;
  for (const Json& l : lines) {
    if (l.value("robot", "") != robot) continue;
    if (!map.empty() && l.value("map", "") != map) continue;
    out.push_back(l);
  }
  return out;
}

Json NumberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json SummaryJson(const std::vector<experiment::RunRecord>& records, const std::string& robot) {
  Json out = Json::array();
  for (const experiment::GroupSummary& g : experiment::Summarise(records, robot)) {
    out.push_back({{"group", g.group},
                   {"runs", g.runs},
                   {"solved", g.solved},
                   {"median_norm_cost", NumberOrNull(g.median_norm_cost)},
                   {"median_first_solution_s", NumberOrNull(g.median_first_solution_s)}});
  }
  return out;
}

}  // namespace

Json PlannersJson() {
  const std::pair<const char*, const char*> planners[] = {
      {"dirt_ma", "DIRT, learned controls, medial-axis waypoints first in each blossom"},
      {"dirt_lc", "DIRT, learned controls towards reachable-set waypoints"},
      {"dirt_rand", "DIRT, random controls"},
      {"rrt_lc", "OMPL RRT with the learned controller as its directed control sampler"},
      {"sst", "OMPL SST (random controls; optimises path length)"},
      {"rrt", "OMPL control RRT (random controls)"},
  };
  Json out = Json::array();
  for (const auto& [name, description] : planners) {
    out.push_back({{"name", name}, {"description", description}, {"default_blossom", 8}});
  }
  return {{"planners", out}};
}

Json ErrorJson(int code, const std::string& code_name, const std::string& message,
               const std::string& source) {
  return {{"error",
           {{"code", code}, {"code_name", code_name}, {"message", message}, {"source", source}}}};
}

Json StatusErrorJson(const grpc::Status& status) {
  return ErrorJson(static_cast<int>(status.error_code()), StatusCodeName(status.error_code()),
                   status.error_message(), "server");
}

std::string SseEvent(const std::string& name, const std::string& data) {
  std::string one_line = data;
  std::replace(one_line.begin(), one_line.end(), '\n', ' ');
  std::replace(one_line.begin(), one_line.end(), '\r', ' ');
  return "event: " + name + "\ndata: " + one_line + "\n\n";
}

absl::StatusOr<v1::PlanRequest> ParsePlanRequest(const std::string& body) {
  v1::PlanRequest request;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(body, &request, options);
  if (!status.ok()) {
    return absl::InvalidArgumentError("the plan request is not a PlanRequest in JSON: " +
                                      std::string(status.message()));
  }
  return request;
}

std::string MapCellBytes(const DrawnMap& map) {
  const map::GridMap& grid = map.grid;
  const int w = grid.width(), h = grid.height();
  std::string out(static_cast<size_t>(w) * h, static_cast<char>(kCellFree));
  for (int row = 0; row < h; ++row) {
    const size_t out_row = static_cast<size_t>(h - 1 - row) * w;
    for (int col = 0; col < w; ++col) {
      const size_t cell = static_cast<size_t>(row) * w + col;
      uint8_t v = grid.IsBlocked(col, row) ? kCellBlocked : kCellFree;
      if (!map.unknown.empty() && map.unknown[cell]) v = kCellUnknown;
      out[out_row + col] = static_cast<char>(v);
    }
  }
  return out;
}

bool IsSafeName(const std::string& name) { return experiment::IsPlainFileNameComponent(name); }

bool IsLoopbackHost(const std::string& host_header, const std::string& bound_host, int port) {
  const std::string p = ":" + std::to_string(port);
  const std::string bound =
      bound_host.find(':') != std::string::npos ? "[" + bound_host + "]" : bound_host;
  for (const std::string& host :
       {std::string("127.0.0.1"), std::string("localhost"), std::string("[::1]"), bound}) {
    if (host_header == host + p) return true;
    if (port == 80 && host_header == host) return true;
  }
  return false;
}

std::vector<std::string> ListExperiments(const std::string& root) {
  std::vector<std::string> out;
  if (root.empty()) return out;
  if (HasRuns(root)) out.push_back(".");
  std::error_code ec;
  fs::directory_iterator it(root, ec), end;
  for (int seen = 0; !ec && it != end && seen < 100 * kMaxExperiments; it.increment(ec), ++seen) {
    const fs::directory_entry& entry = *it;
    const std::string name = entry.path().filename().string();
    if (entry.is_symlink(ec) || !entry.is_directory(ec) || !IsSafeName(name)) continue;
    if (HasRuns(entry.path())) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  if (out.size() > static_cast<size_t>(kMaxExperiments)) out.resize(kMaxExperiments);
  return out;
}

Json ExperimentsJson(const std::string& root) {
  Json list = Json::array();
  for (const std::string& name : ListExperiments(root)) {
    std::string error;
    const std::vector<Json> lines =
        experiment::ReadResults((fs::path(root) / name).string(), &error);
    list.push_back({{"name", name},
                    {"runs", lines.size()},
                    {"robots", Distinct(lines, "robot")},
                    {"maps", Distinct(lines, "map")},
                    {"groups", Distinct(lines, "group")},
                    {"error", error}});
  }
  return {{"experiments", list}};
}

absl::StatusOr<Json> ExperimentCurvesJson(const std::string& root, const std::string& name,
                                          const std::string& robot, const std::string& map) {
  if (!IsExperiment(root, name)) {
    return absl::NotFoundError("no experiment \"" + name + "\" in the --experiments directory");
  }
  std::string error;
  const std::vector<Json> selected =
      Select(experiment::ReadResults((fs::path(root) / name).string(), &error), robot, map);
  if (selected.empty()) {
    return absl::NotFoundError("experiment \"" + name + "\" has no runs of robot \"" + robot +
                               "\"" + (map.empty() ? "" : " on map \"" + map + "\""));
  }
  std::vector<experiment::RunRecord> records = experiment::RecordsFromJson(selected);
  const auto scales = experiment::Normalise(&records);
  return Json{
      {"name", name},
      {"robot", robot},
      {"map", map},
      {"runs", selected.size()},
      {"groups", Distinct(selected, "group")},
      {"summary", SummaryJson(records, robot)},
      {"curves", experiment::CurvesJson(experiment::ComputeCurves(records, robot, scales))}};
}

}  // namespace lcplan::client::web
