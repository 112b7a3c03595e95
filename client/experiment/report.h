// `lcplan experiment report --in DIR [--out DIR]`: the tables (DIR/results.md, markdown, one
// section per robot), the aggregated curves (curves_<robot>.json) and, through the plot script
// (/usr/bin/python3 with matplotlib), the figures <robot>_results.{png,svg} (normalised cost vs
// normalised time and iterations, median and interquartile band; share solved vs normalised time
// and iterations) and <robot>_paths.{png,svg} (every planner's path on the example problem).
#ifndef LCPLAN_CLIENT_EXPERIMENT_REPORT_H_
#define LCPLAN_CLIENT_EXPERIMENT_REPORT_H_

#include <string>

namespace lcplan::client::experiment {

struct ReportFlags {
  std::string in_dir;
  std::string out_dir;  // "": in_dir
  std::string map_dir = "data/maps";
  std::string python = "/usr/bin/python3";
  std::string
      plot_script;  // "": the script in the source tree (bench/experiments/plot_experiment.py)
  bool figures = true;
};

// The exit code: 0 written, 1 no runs or an I/O / plotting failure (named on stderr).
int RunReport(const ReportFlags& flags);

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_REPORT_H_
