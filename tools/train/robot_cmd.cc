#include <cstdio>
#include <string>

#include "absl/strings/str_format.h"
#include "commands.h"

namespace lcplan::train {

void AddRobotCommand(CLI::App& app, RobotArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "robot", "Check a robot file and print the robot it describes, with its longest edge");
  CLI::Option* system = cmd->add_option(
      "--system", a.system, "first_order | second_order: a shipped robot (robots/<system>.yaml)");
  CLI::Option* robot =
      cmd->add_option("--robot", a.robot_file, "robot file (YAML or JSON, see robots/)");
  system->excludes(robot);
  robot->excludes(system);
  cmd->add_flag("--json", a.json, "print one JSON line");
}

int RunRobot(RobotArgs& a) {
  RobotDescription d;
  if (!a.robot_file.empty()) {
    absl::StatusOr<RobotDescription> loaded = LoadRobotFile(a.robot_file);
    if (!loaded.ok()) {
      std::fprintf(stderr, "lcplan-train robot: %s\n",
                   std::string(loaded.status().message()).c_str());
      return 1;
    }
    d = *std::move(loaded);
  } else {
    dynamics::System s;
    if (!dynamics::ParseSystem(a.system, &s)) {
      std::fprintf(stderr,
                   "lcplan-train robot: give --robot FILE, or --system first_order or "
                   "second_order (not '%s')\n",
                   a.system.c_str());
      return 2;
    }
    d = DefaultRobotDescription(s);
  }
  const dynamics::Robot& r = d.robot;
  const bool second = r.system() == dynamics::System::kSecondOrder;
  const std::string system(dynamics::SystemName(r.system()));
  // The longest edge: full wheel speed for the longest control duration.
  const double duration_max_s = r.timing().max_steps * r.step_s();
  const double reach_m = r.wheel_speed_max_mps() * duration_max_s;
  if (a.json) {
    Json j;
    j["robot_file"] = a.robot_file;
    j["name"] = d.name;
    j["system"] = system;
    j["track_width_m"] = r.track_width_m();
    j["wheel_speed_max_mps"] = r.wheel_speed_max_mps();
    if (second) j["wheel_accel_max_mps2"] = r.wheel_accel_max_mps2();
    j["step_s"] = r.step_s();
    j["min_steps"] = r.timing().min_steps;
    j["max_steps"] = r.timing().max_steps;
    j["footprint_radius_m"] = d.footprint_radius_m;
    j["duration_max_s"] = duration_max_s;
    j["reach_m"] = reach_m;
    PrintJsonLine(j);
  } else {
    std::string controls =
        second ? absl::StrFormat("wheel accelerations +-%g m/s^2, speeds clamped to +-%g m/s",
                                 r.wheel_accel_max_mps2(), r.wheel_speed_max_mps())
               : absl::StrFormat("wheel speeds +-%g m/s", r.wheel_speed_max_mps());
    absl::PrintF(
        "robot %s: %s, track %g m, %s, controls last %d..%d steps of %g s, footprint radius %g m; "
        "longest edge %g m\n",
        d.name, system, r.track_width_m(), controls, r.timing().min_steps, r.timing().max_steps,
        r.step_s(), d.footprint_radius_m, reach_m);
  }
  return 0;
}

}  // namespace lcplan::train
