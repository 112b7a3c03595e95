// OMPL's benchmark log format (OMPL 1.5 doc/markdown/benchmark.md, "The benchmark logfile
// format"), as ompl_benchmark_statistics reads it into a Planner Arena database: one experiment,
// its planners, each planner's runs (one value per run property) and each run's progress (best
// cost over time). Plain data in, text out, no planning code: lcplan-plan-bench (runs made in
// process) and `lcplan experiment` (runs made through the service) both write their logs here.
//
// Numbers are written in their shortest form that reads back exactly (Number()).
// Thread-safety: pure functions, except HostName() / UtcNow(), which read the machine.
#ifndef LCPLAN_OMPL_LOG_OMPL_LOG_H_
#define LCPLAN_OMPL_LOG_OMPL_LOG_H_

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"

namespace lcplan::ompl_log {

// OMPL 1.5.2's ompl::base::PlannerStatus::StatusType, in enum order, as asString() spells them:
// the log's "status" enum.
inline constexpr std::array<std::string_view, 9> kStatusNames = {
    "Unknown status",         "Invalid start", "Invalid goal",
    "Unrecognized goal type", "Timeout",       "Approximate solution",
    "Exact solution",         "Crash",         "Abort"};

// The status (index into kStatusNames) of a planning outcome by its name (plan::OutcomeName,
// the client's short names): exact_solution 6, approximate_solution 5, no_solution 4 (timeout),
// start_invalid 1, goal_invalid 2, cancelled 8 (abort); 0 (unknown) for any other name.
int StatusOf(std::string_view outcome);

// `value` in its shortest text that reads back to the same double ("0.2", "200", "1e-07").
std::string Number(double value);

// "1" / "0".
inline std::string Bool(bool value) { return value ? "1" : "0"; }

struct Planner {
  std::string name;                            // e.g. "dirt_ma_b8", "sst"
  std::vector<std::string> common_properties;  // "name = value" lines
  // One entry per run: one value per Log::run_properties entry, "" where unknown.
  std::vector<std::vector<std::string>> runs;
  // One entry per run (same order): its progress, (best cost, time_s) in time order.
  std::vector<std::vector<std::pair<double, double>>> progress;
};

struct Log {
  std::string experiment;                          // the experiment's name
  std::vector<std::string> experiment_properties;  // "name TYPE = value" lines
  std::string host;                                // "Running on"
  std::string start_date;                          // "Starting at" (UtcNow())
  std::string setup;                               // the first <<<| ... |>>> block
  std::string machine;                             // the second <<<| ... |>>> block
  std::uint64_t random_seed = 0;
  double time_limit_s = 0.0;  // per run
  double memory_limit_mb = 4096.0;
  std::uint64_t runs_per_planner = 0;
  double total_s = 0.0;  // spent collecting the data
  // "name TYPE" (TYPE one of BOOLEAN, INTEGER, REAL, ENUM), the same for every planner.
  std::vector<std::string> run_properties;
  std::vector<Planner> planners;
};

// This machine's host name ("unknown" when it has none).
std::string HostName();
// The current UTC time as "YYYY-MM-DDTHH:MM:SS".
std::string UtcNow();

// The log's text. REQUIRES: every run has run_properties.size() values and every planner as many
// progress entries as runs.
std::string Format(const Log& log);

// Writes Format(log) to `path`. INTERNAL naming the path when it cannot be written.
absl::Status Write(const std::string& path, const Log& log);

// `path` itself when `single`, else <stem>_<suffix><extension> beside it (one log per experiment
// when a run covers several maps or robots).
std::string PathFor(const std::string& path, bool single, const std::string& suffix);

}  // namespace lcplan::ompl_log

#endif  // LCPLAN_OMPL_LOG_OMPL_LOG_H_
