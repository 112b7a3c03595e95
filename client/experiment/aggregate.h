// The paper's normalisation and the experiment report's numbers, from runs.jsonl lines.
//
// For each problem (robot, map, problem index) over every planner and seed:
//   best cost      = the smallest cost_s any solved run reached;
//   time scale     = the largest first_solution_s of any solved run;
//   iteration scale = the largest first_solution_iteration of any solved run.
// A run's normalised cost is cost_s / best cost (1 is the best anything found), its normalised
// time and iterations are divided by the time / iteration scale (so every solved run's first
// solution lies in (0, 1]). Curves sample, on a grid of normalised time (or iterations), each
// run's best cost so far over the problem's best cost (infinite before its first solution) and
// take the median and quartiles over the group's runs (stats::QuantileOfSorted; infinite while
// more than that share of runs has no solution), and the share of runs solved by then.
//
// A group is one planner with one blossom size (PlannerLabel: "dirt_ma_b8", "sst").
// Thread-safety: pure functions.
#ifndef LCPLAN_CLIENT_EXPERIMENT_AGGREGATE_H_
#define LCPLAN_CLIENT_EXPERIMENT_AGGREGATE_H_

#include <array>
#include <map>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"

namespace lcplan::client::experiment {

// Problems whose bottleneck clearance is below this are "narrow", metres (as the benchmark).
inline constexpr double kNarrowClearanceM = 0.4;
inline constexpr int kCurvePoints = 60;

struct RunRecord {
  std::string robot, map, group, planner;
  uint32_t blossom = 0;
  int problem = 0;
  uint64_t seed = 0;
  bool solved = false;
  double cost_s = 0, first_solution_s = 0, first_solution_iteration = 0, first_solution_cost_s = 0;
  double iterations = 0, elapsed_s = 0, lower_bound_s = 0, bottleneck_clearance_m = -1;
  std::vector<std::array<double, 3>> cost_trace;  // time_s, iteration, cost_s
  // Filled by Normalise (solved runs; else +infinity):
  double norm_cost = 0, norm_first_cost = 0, norm_first_time = 0, norm_first_iteration = 0;
};

struct ProblemScale {
  double best_cost_s = 0, time_scale_s = 0, iteration_scale = 0;  // 0: nothing solved it
};

// Parses runs.jsonl lines (fields as `lcplan experiment run` writes them).
std::vector<RunRecord> RecordsFromJson(const std::vector<nlohmann::json>& lines);

// "robot/map/problem" -> its scale, and each record's norm_* fields set.
std::map<std::string, ProblemScale> Normalise(std::vector<RunRecord>* records);

struct GroupSummary {
  std::string group;
  int runs = 0, solved = 0;
  double median_norm_cost = 0;        // over solved runs, at the end of the budget
  double median_norm_first_cost = 0;  // first solution's cost / best
  double median_first_solution_s = 0, median_first_solution_iteration = 0;
  double median_cost_over_lower_bound = 0;
  int narrow_runs = 0, narrow_solved = 0, open_runs = 0, open_solved = 0;
  double narrow_median_cost_over_lb = 0, open_median_cost_over_lb = 0;
};

// One summary per group of `robot`, ordered dirt_rand, dirt_lc, dirt_ma, sst, rrt, rrt_lc (others
// after, by name), each by blossom size. NaN where no run counts.
std::vector<GroupSummary> Summarise(const std::vector<RunRecord>& records,
                                    const std::string& robot);

struct Curve {
  std::vector<double> median, q1, q3;  // normalised cost per grid point (+inf: not yet)
  std::vector<double> solved_share;    // share of the group's runs solved by then, 0..1
};
struct Curves {
  std::vector<double> time_grid, iteration_grid;  // normalised, log-spaced
  std::map<std::string, Curve> vs_time, vs_iterations;
};
Curves ComputeCurves(const std::vector<RunRecord>& records, const std::string& robot,
                     const std::map<std::string, ProblemScale>& scales);
// The curves as the report's curves_<robot>.json (and `lcplan web`'s results view) have them:
// {"time_grid", "iteration_grid", "vs_time": {group: {"median", "q1", "q3", "solved_share"}},
// "vs_iterations": {...}}, infinite values (not yet solved) as null.
nlohmann::json CurvesJson(const Curves& curves);

// Paired median ratio a / b of `field` over (map, problem, seed) where both groups solved.
struct Paired {
  int pairs = 0;
  double cost = 0, first_cost = 0, first_time = 0, first_iteration = 0;
};
Paired PairedRatio(const std::vector<RunRecord>& records, const std::string& robot,
                   const std::string& group_a, const std::string& group_b);

// The report's markdown for one robot: the summary table, the narrow/open split and the paired
// learned-vs-random ratios for every blossom size present.
std::string MarkdownTables(const std::vector<RunRecord>& records, const std::string& robot);

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_AGGREGATE_H_
