// `lcplan drive`: a closed loop through the server. The simulated robot (client/drive/robot.h)
// drives its current plan; the scenario's obstacles move along their TRUE tracks; every
// replan_period_s the client asks the server for a new plan from the robot's current state with
// the obstacles as the robot sees them (scenario.h SeenObstacles), the current plan as warm start
// (offset: the time driven along it), the scenario's budget and deadline. Simulated time stands
// still while a replan is in flight (the answer applies at the time it was asked for); --realtime
// paces the loop to the wall clock. A replan that fails (an RPC error, or no exact solution)
// leaves the current plan in place, unless its remainder, or braking to rest after it, would
// touch the map or an obstacle as the robot now sees it (then it is dropped); with no plan left
// the robot brakes (zero control, second order: decelerates) and asks again at the next period.
// With no plan left, an approximate answer is driven only if the robot can brake to rest after
// it without touching anything it sees. Stable answers are the server's (switch_margin, warm
// start); the client adds no rule of its own.
//
// The driven path is checked against the TRUE world continuously (every fine step, 1 ms) with
// client/check's geometry (ObstacleDistanceM, ExactClearanceM): a collision is an episode in which
// the footprint touches an existing obstacle or the map.
#ifndef LCPLAN_CLIENT_DRIVE_DRIVE_H_
#define LCPLAN_CLIENT_DRIVE_DRIVE_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "client/check/trajectory_check.h"
#include "client/drive/robot.h"
#include "client/drive/scenario.h"
#include "client/json.h"
#include "lcplan/v1/planner.grpc.pb.h"

namespace lcplan::client::drive {

struct DriveOptions {
  std::optional<Prediction> prediction;  // overrides the scenario's
  std::optional<double> switch_margin;   // overrides the scenario's
  std::optional<double> noise;           // overrides the scenario's actuation_noise
  uint64_t noise_seed = 1;
  bool realtime = false;
};

// One replan as the log keeps it.
struct ReplanRecord {
  double time_s = 0.0;     // run time it was asked at
  bool adopted = false;    // the answer became the current plan
  bool switched = false;   // it changed the route (see DriveReport::plan_switches)
  std::string result;      // "exact_solution", "no_solution", "DEADLINE_EXCEEDED", ...
  std::string warm_start;  // WarmStartOutcome name ("" without a warm start)
  double latency_ms = 0.0;
  std::vector<RobotState> plan;  // the current plan's remainder after this replan (every step)
};

// Everything the run did, for the report and the animation.
struct DriveLog {
  std::vector<double> times_s;  // every step, from 0
  std::vector<RobotState> states;
  std::vector<ReplanRecord> replans;
  double end_s = 0.0;
};

struct DriveReport {
  bool arrived = false;
  double time_to_goal_s = 0.0;  // valid when arrived
  int collisions = 0;           // obstacle contact episodes + map contact episodes
  int map_collisions = 0;
  double smallest_separation_m = 0.0;  // footprint to nearest existing obstacle, metres
  int replans = 0;
  int replans_adopted = 0;
  int replans_failed = 0;  // kept the previous plan (or had none)
  int plans_dropped = 0;   // failed replans whose kept plan would touch a seen obstacle: braked
  int replans_within_deadline = 0;  // answered OK within the RPC deadline
  int plan_switches = 0;
  int stopped_steps = 0;  // steps driven with no plan (braking)
  std::vector<double> latencies_ms;
  std::vector<double> iterations;
  int first_solution_at_iteration_0 = 0;
  std::map<std::string, int> warm_start_outcomes;
  std::map<std::string, int> failures;  // result -> count
  double path_length_m = 0.0;
};

// The robot's collision monitor against the true world (see above).
class ContactMonitor {
 public:
  ContactMonitor(const check::Grid& grid, const Scenario& scenario, double radius_m);
  void Sample(double t_s, const RobotState& s);
  int obstacle_collisions() const { return obstacle_collisions_; }
  int map_collisions() const { return map_collisions_; }
  double smallest_separation_m() const { return smallest_separation_m_; }

 private:
  const check::Grid& grid_;
  std::vector<check::Obstacle> obstacles_;
  std::vector<double> appears_at_s_;
  std::vector<bool> in_contact_;
  bool in_map_contact_ = false;
  double radius_m_;
  int obstacle_collisions_ = 0;
  int map_collisions_ = 0;
  double smallest_separation_m_ = 1e9;
};

// Runs the loop (see above) against `stub`. `model` and `map` are the server's entries for the
// scenario's model and map. Returns false with *error only when the run could not start (the
// scenario's start or dimensions wrong); replans that fail are part of the run.
bool Drive(v1::Planner::Stub* stub, const Scenario& scenario, const v1::ModelInfo& model,
           const v1::MapInfo& map, const check::Grid& grid, const DriveOptions& options,
           DriveLog* log, DriveReport* report, std::string* error);

// The report as one JSON object: scenario, map, model, prediction, switch_margin, arrived,
// time_to_goal_s (null unless arrived), reference_duration_s and time_ratio (null when unknown),
// simulated_s, collisions, obstacle_collisions, map_collisions, smallest_separation_m, replans,
// replans_adopted, replans_failed, plans_dropped, replans_within_deadline,
// plan_switches, stopped_steps, replan_latency_ms {p50, p99, max}, iterations {total, p50},
// first_solution_at_iteration_0, warm_start_outcomes {name: count}, failures {result: count},
// path_length_m.
Json DriveReportJson(const Scenario& scenario, const DriveOptions& options,
                     const DriveReport& report, const DriveLog& log);

}  // namespace lcplan::client::drive

#endif  // LCPLAN_CLIENT_DRIVE_DRIVE_H_
