// An experiment's configuration: which runs to make (maps x robots x planners x blossom sizes x
// problems x seeds) under which budget. Read from YAML (a JSON file is valid YAML too); see the
// commented bench/experiments/quick.yaml for every key.
//
// Problems are data: an explicit list per map (start x, y, theta; goal x, y; tolerance; the
// geometric lower bound and bottleneck clearance when known), inline under `problems:` or in the
// file `problems_file:` names (relative to the config). `lcplan-plan-bench --problems-yaml FILE`
// writes such a file with the seeded generator the in-process benchmark uses, so the client
// itself links no planning code.
//
// Thread-safety: plain values.
#ifndef LCPLAN_CLIENT_EXPERIMENT_CONFIG_H_
#define LCPLAN_CLIENT_EXPERIMENT_CONFIG_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lcplan/map/map_dir.h"

namespace lcplan::client::experiment {

struct ProblemSpec {
  double start[3] = {0, 0, 0};  // x_m, y_m, theta_rad (wheel speeds zero)
  double goal[2] = {0, 0};      // x_m, y_m
  double tolerance_m = 0.5;
  double lower_bound_s = 0.0;            // 0: unknown
  double bottleneck_clearance_m = -1.0;  // < 0: unknown
};

struct PlannerSpec {
  std::string name;               // dirt_rand, dirt_lc, dirt_ma, sst, rrt, rrt_lc
  std::vector<uint32_t> blossom;  // {0}: the planner's default
  // Planner parameters, name -> value as text (PlanRequest.planner_params), for every run of this
  // entry. The client knows no planner's parameters: the server refuses a name the planner does
  // not declare (INVALID_ARGUMENT naming it), which stops the experiment at its first run.
  std::map<std::string, std::string> params;
};

struct ExperimentConfig {
  std::string name = "experiment";
  std::string map_dir = map::kDefaultMapDir;  // NAME.map files for the client-side trajectory check
  std::vector<std::string> maps;
  std::vector<std::string> robots;  // controller model names (lcplan models)
  std::vector<PlannerSpec> planners;
  std::vector<uint64_t> seeds;  // `seeds: N` means 1..N
  double budget_ms = 1000.0;
  uint64_t max_iterations = 0;  // 0: none
  int problems_per_map = 0;     // 0: every listed problem; else the first N
  int inflight = 0;             // 0: one per listed server
  std::map<std::string, std::vector<ProblemSpec>> problems;  // map name -> problems
};

// One run of the experiment. key() identifies it across resumes.
struct RunSpec {
  std::string robot, map, planner;
  uint32_t blossom = 0;
  int problem = 0;
  uint64_t seed = 0;
  std::map<std::string, std::string> params;  // the planner entry's
  std::string key() const;
};

// Parses the file. kNotFound "cannot read PATH" when it cannot be opened; otherwise ParseConfig's
// error (same code) with its message after "PATH: ".
absl::StatusOr<ExperimentConfig> LoadConfig(const std::string& path);
// Same, from text; `base_dir` resolves problems_file. kInvalidArgument naming the key that is
// wrong (or yaml-cpp's message for text that is not YAML). A planner entry is a name or {name,
// blossom, params}; any other key in it is refused, and so are two entries with the same name and
// blossom size (their runs would share keys).
absl::StatusOr<ExperimentConfig> ParseConfig(const std::string& text, const std::string& base_dir);

// The config as canonical JSON (every key, problems expanded): two configs that make the same
// runs give the same text. Stored in the output directory to refuse resuming with another.
std::string CanonicalJson(const ExperimentConfig& config);

// Every run, in a fixed order (robot, map, problem, seed, planner, blossom).
std::vector<RunSpec> ExpandRuns(const ExperimentConfig& config);

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_CONFIG_H_
