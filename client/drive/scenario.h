// `lcplan drive` scenarios: a robot's task (map, model, start, goal) and the world's TRUE motion
// (request obstacles in planner.proto's field names, each optionally appearing at a time), and
// how the robot replans (period, budget, deadline). YAML:
//
//   map: Berlin_1_512            # a map the server has (lcplan maps)
//   model: second_order          # a model the server has (lcplan models)
//   planner: dirt_ma             # optional (dirt_ma); blossom: 8 optional (0: server default)
//   map_file: data/maps/Berlin_1_512.map   # optional: what the checker and the animation read
//   start: [28.35, 48.65, -1.75, 0, 0]     # the model's state layout
//   goal: {x_m: 21.45, y_m: 11.15, tolerance_m: 0.5}
//   replan_period_s: 0.5         # a whole number of model steps
//   budget_ms: 200               # each replan's budget
//   deadline_ms: 400             # each replan's RPC deadline (0 or absent: budget_ms + 200)
//   duration_limit_s: 150        # the run ends here if the robot has not arrived
//   prediction: perfect          # perfect | constant_velocity (--prediction overrides)
//   switch_margin: 0.0           # PlanRequest.switch_margin (--switch-margin overrides)
//   safety_margin_m: 0.1         # PlanRequest.safety_margin_m of every replan
//   actuation_noise: 0.0         # std-dev of the control noise, a fraction of the control bound
//   seed: 1                      # replan k uses seed + k
//   reference_duration_s: 41.2   # optional: the obstacle-free plan's duration (benchmarks)
//   obstacles:                   # TRUE motion, clock t = 0 at the run's start
//     - id: walker
//       disc: {x_m: 30, y_m: 20, radius_m: 0.3}
//       path: {points: [{t_s: 0, x_m: 30, y_m: 20}, {t_s: 10, x_m: 30, y_m: 32}]}
//       appears_at_s: 4          # optional: exists (and is seen) only from then on
//
// Thread-safety: pure functions.
#ifndef LCPLAN_CLIENT_DRIVE_SCENARIO_H_
#define LCPLAN_CLIENT_DRIVE_SCENARIO_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lcplan/v1/planner.pb.h"

namespace lcplan::client::drive {

enum class Prediction { kPerfect, kConstantVelocity };

// "perfect" / "constant_velocity"; false on anything else.
bool ParsePrediction(const std::string& text, Prediction* out);
const char* PredictionName(Prediction p);

// One obstacle of the world: its true shape and motion on the run's clock, and from when it exists.
struct WorldObstacle {
  v1::Obstacle obstacle;
  double appears_at_s = 0.0;
};

struct Scenario {
  std::string name;  // the file's stem
  std::string map;
  std::string model;
  std::string planner = "dirt_ma";
  uint32_t blossom = 0;
  std::string map_file;  // "" -> data/maps/<map>.map (or --map-dir)
  std::vector<double> start;
  double goal_x_m = 0.0;
  double goal_y_m = 0.0;
  double goal_tolerance_m = 0.5;
  double replan_period_s = 0.5;
  double budget_ms = 200.0;
  double deadline_ms = 0.0;  // 0: budget_ms + 200
  double duration_limit_s = 150.0;
  Prediction prediction = Prediction::kPerfect;
  double switch_margin = 0.0;
  double safety_margin_m = 0.0;
  double actuation_noise = 0.0;
  uint64_t seed = 1;
  double reference_duration_s = 0.0;  // 0: unknown
  std::vector<WorldObstacle> obstacles;
};

// Parses scenario YAML text. False with *error starting with `source` and naming the key or the
// field ("s.yaml: obstacles[2].appears_at_s: ..."); unknown keys and missing required ones (map,
// model, start, goal) are errors; the obstacles are checked as `--obstacles` files are
// (client/scene.h ValidateObstacles).
bool ParseScenario(std::string_view text, const std::string& source, Scenario* out,
                   std::string* error);
// Reads the file and ParseScenario; name = the file's stem.
bool LoadScenario(const std::string& path, Scenario* out, std::string* error);

// The scenario as YAML that ParseScenario reads back to the same values (the generator's output).
std::string ScenarioYaml(const Scenario& scenario);

// The obstacles as a robot sees them at run time now_s, on a request clock whose t = 0 is now_s:
// only those that exist (appears_at_s <= now_s); kPerfect: the true motion, shifted in time;
// kConstantVelocity: the shape where it is now, moving at the velocity estimated by the finite
// difference over the last period_s (static when it did not move, or appeared since).
std::vector<v1::Obstacle> SeenObstacles(const Scenario& scenario, double now_s, double period_s,
                                        Prediction prediction);

// True when obstacle exists at run time t_s.
inline bool Exists(const WorldObstacle& o, double t_s) { return t_s >= o.appears_at_s; }

}  // namespace lcplan::client::drive

#endif  // LCPLAN_CLIENT_DRIVE_SCENARIO_H_
