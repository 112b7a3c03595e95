// `lcplan drive` and `lcplan drive-scenarios`: the subcommands (exit codes as client/commands.h:
// 0 done, 1 an RPC failed before the run could start, 2 bad usage or a bad scenario file).
#ifndef LCPLAN_CLIENT_DRIVE_COMMAND_H_
#define LCPLAN_CLIENT_DRIVE_COMMAND_H_

#include <cstdint>
#include <optional>
#include <string>

#include "client/commands.h"
#include "client/drive/drive.h"
#include "lcplan/map/map_dir.h"

namespace lcplan::client::drive {

struct DriveFlags {
  std::string scenario;                  // the scenario file (scenario.h)
  std::string svg;                       // write the animation here ("" none)
  std::optional<double> svg_still_at_s;  // write a still frame at this time instead
  // Where <map>.map is when the scenario has no map_file.
  std::string map_dir = map::kDefaultMapDir;
  std::string prediction;               // "" the scenario's
  std::optional<double> switch_margin;  // the scenario's unless given
  std::optional<double> noise;          // the scenario's actuation_noise unless given
  uint64_t noise_seed = 1;
  bool realtime = false;
};

// Runs the scenario (drive.h) and prints its report: with --json one JSON object
// (DriveReportJson), else a few lines of text. The run's own outcome (arrived, collisions) does not
// change the exit code.
int RunDrive(const CommonFlags& common, const DriveFlags& flags);

struct GenerateFlags {
  std::string map;
  std::string model = "second_order";
  int count = 30;
  uint64_t seed = 1;
  std::string out_dir;
  std::string map_dir = map::kDefaultMapDir;
  int people_min = 4;
  int people_max = 10;
  double turn_share = 0.3;       // people who walk beside the route first, then turn to cross it
  double min_distance_m = 15.0;  // start-goal straight-line distance range
  double max_distance_m = 35.0;
  double route_budget_ms = 2000.0;  // the obstacle-free plan's budget
  double replan_period_s = 0.5;
  double budget_ms = 200.0;
};

// Writes flags.count scenarios to out_dir/<map>_<model>_<k>.yaml: start and goal drawn (seeded)
// from free cells with clearance, an obstacle-free Plan through the server gives the route (and
// reference_duration_s; pairs without an exact plan are drawn again), and people (radius 0.3 m,
// 1 to 1.5 m/s) walk across the route, each reaching it when the route's robot would be there,
// a share of them walking along the street first and turning to cross it. People start and end in
// free space. Prints one line per file (JSON with --json: {"file", "reference_duration_s",
// "people"}).
int RunDriveScenarios(const CommonFlags& common, const GenerateFlags& flags);

}  // namespace lcplan::client::drive

#endif  // LCPLAN_CLIENT_DRIVE_COMMAND_H_
