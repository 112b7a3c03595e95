// `lcplan experiment report --in DIR [--out DIR]`: the tables (DIR/results.md, markdown, one
// section per robot), the aggregated curves (curves_<robot>.json) and, through the plot script
// (/usr/bin/python3 with matplotlib), the figures <robot>_results.{png,svg} (normalised cost vs
// normalised time and iterations, median and interquartile band; share solved vs normalised time
// and iterations) and <robot>_paths.{png,svg} (every planner's path on the example problem).
#ifndef LCPLAN_CLIENT_EXPERIMENT_REPORT_H_
#define LCPLAN_CLIENT_EXPERIMENT_REPORT_H_

#include <filesystem>
#include <string>

#include "lcplan/map/map_dir.h"

namespace lcplan::client::experiment {

struct ReportFlags {
  std::string in_dir;
  std::string out_dir;  // "": in_dir
  std::string map_dir = map::kDefaultMapDir;
  std::string python = "/usr/bin/python3";
  std::string plot_script;  // "": FindPlotScript's search
  bool figures = true;
};

// The exit code: 0 written, 1 no runs, a robot name that is not a plain file name component
// (nothing is written then), or an I/O / plotting failure (named on stderr).
int RunReport(const ReportFlags& flags);

// Installed next to the client (build/bin/, /opt/lcplan/bin/ in the image).
inline constexpr char kPlotScriptName[] = "plot_experiment.py";
// The plot script: `flag` (--plot-script) when given; else kPlotScriptName next to the program
// `exe`, else in exe's ../share/lcplan/; else the source tree's bench/experiments/ (a build).
std::string FindPlotScript(const std::string& flag, const std::filesystem::path& exe);
// A robot name usable in an output path: [A-Za-z0-9._-], 1..128 bytes, not "." or "..".
bool IsPlainFileNameComponent(const std::string& name);

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_REPORT_H_
