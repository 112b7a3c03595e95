#include "client/experiment/report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "client/experiment/aggregate.h"
#include "client/experiment/results.h"

#ifndef LCPLAN_PLOT_SCRIPT
#define LCPLAN_PLOT_SCRIPT "bench/experiments/plot_experiment.py"
#endif

namespace lcplan::client::experiment {
namespace {

using Json = nlohmann::json;

// The runs that carry a path (the example problem), with the start and goal from the request.
Json PathsJson(const std::vector<Json>& lines, const std::string& robot,
               const std::string& map_dir) {
  Json paths = Json::array();
  std::string map;
  for (const Json& l : lines) {
    if (l.value("robot", "") != robot || !l.contains("path_xy")) continue;
    map = l.value("map", "");
    const Json& req = l["request"];
    paths.push_back({{"group", l["blossom"].get<uint32_t>() == 0
                                   ? l["planner"].get<std::string>()
                                   : l["planner"].get<std::string>() + "_b" +
                                         std::to_string(l["blossom"].get<uint32_t>())},
                     {"cost_s", l["cost_s"]},
                     {"solved", l["solved"]},
                     {"path_xy", l["path_xy"]},
                     {"start", req["start"]["values"]},
                     {"goal", {req["goal"].value("x_m", 0.0), req["goal"].value("y_m", 0.0)}},
                     {"tolerance_m", req["goal"].value("tolerance_m", 0.5)}});
  }
  return {{"map", map},
          {"map_file", (std::filesystem::path(map_dir) / (map + ".map")).string()},
          {"paths", paths}};
}

bool WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

int RunPlot(const ReportFlags& flags, const std::string& out_dir, const std::string& robot) {
  std::error_code ec;
  const std::string script =
      FindPlotScript(flags.plot_script, std::filesystem::read_symlink("/proc/self/exe", ec));
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execl(flags.python.c_str(), flags.python.c_str(), script.c_str(), "--dir", out_dir.c_str(),
          "--robot", robot.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool IsPlainFileNameComponent(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.size() > 128) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

std::string FindPlotScript(const std::string& flag, const std::filesystem::path& exe) {
  if (!flag.empty()) return flag;
  std::error_code ec;
  if (!exe.empty()) {
    for (const std::filesystem::path& p :
         {exe.parent_path() / kPlotScriptName,
          exe.parent_path().parent_path() / "share" / "lcplan" / kPlotScriptName}) {
      if (std::filesystem::is_regular_file(p, ec)) return p.string();
    }
  }
  return LCPLAN_PLOT_SCRIPT;
}

int RunReport(const ReportFlags& flags) {
  std::string error;
  const std::vector<Json> lines = ReadResults(flags.in_dir, &error);
  if (lines.empty()) {
    std::cerr << "error: no runs in " << flags.in_dir << "/" << kRunsFile << "\n";
    return 1;
  }
  // Robot names become parts of output paths (and the plot script's arguments): only plain file
  // name components, refused before anything is written.
  for (const Json& l : lines) {
    const std::string robot = l.value("robot", "");
    if (!IsPlainFileNameComponent(robot)) {
      std::cerr << "error: " << flags.in_dir << "/" << kRunsFile << ": robot " << Json(robot).dump()
                << " is not a plain file name ([A-Za-z0-9._-], not . or ..)"
                << "; nothing written\n";
      return 1;
    }
  }
  const std::string out_dir = flags.out_dir.empty() ? flags.in_dir : flags.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  std::vector<RunRecord> records = RecordsFromJson(lines);
  const auto scales = Normalise(&records);
  std::vector<std::string> robots;
  for (const RunRecord& r : records) {
    if (std::find(robots.begin(), robots.end(), r.robot) == robots.end()) robots.push_back(r.robot);
  }
  std::string md;
  for (const std::string& robot : robots) {
    md += "### " + robot + "\n\n" + MarkdownTables(records, robot) + "\n";
    const std::string curves =
        (std::filesystem::path(out_dir) / ("curves_" + robot + ".json")).string();
    const std::string paths =
        (std::filesystem::path(out_dir) / ("paths_" + robot + ".json")).string();
    if (!WriteFile(curves, CurvesJson(ComputeCurves(records, robot, scales)).dump()) ||
        !WriteFile(paths, PathsJson(lines, robot, flags.map_dir).dump())) {
      std::cerr << "error: cannot write into " << out_dir << "\n";
      return 1;
    }
    if (flags.figures) {
      const int rc = RunPlot(flags, out_dir, robot);
      if (rc != 0) {
        std::cerr << "error: the plot script failed for " << robot << " (exit " << rc << ")\n";
        return 1;
      }
    }
  }
  const std::string md_path = (std::filesystem::path(out_dir) / "results.md").string();
  if (!WriteFile(md_path, md)) {
    std::cerr << "error: cannot write " << md_path << "\n";
    return 1;
  }
  std::cout << md;
  return 0;
}

}  // namespace lcplan::client::experiment
