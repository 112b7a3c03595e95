#include <cstdio>
#include <string>

#include "absl/strings/str_format.h"
#include "commands.h"

namespace lcplan::train {

int Fail(const char* command, const absl::Status& status, int exit_code) {
  std::fprintf(stderr, "lcplan-train %s: %s\n", command, std::string(status.message()).c_str());
  return exit_code;
}

void AddRobotChoice(CLI::App* cmd, std::string* system, std::string* robot_file) {
  CLI::Option* by_system = cmd->add_option(
      "--system", *system, "first_order | second_order: a shipped robot (robots/<system>.yaml)");
  CLI::Option* by_file =
      cmd->add_option("--robot", *robot_file, "robot file (YAML or JSON, see robots/)");
  by_system->excludes(by_file);
  by_file->excludes(by_system);
}

absl::StatusOr<RobotDescription> ChooseRobot(const std::string& system,
                                             const std::string& robot_file) {
  if (!robot_file.empty()) return LoadRobotFile(robot_file);
  dynamics::System s;
  if (!dynamics::ParseSystem(system, &s)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "give --robot FILE, or --system first_order or second_order (not '%s')", system));
  }
  return DefaultRobotDescription(s);
}

void AddRobotCommand(CLI::App& app, RobotArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "robot", "Check a robot file and print the robot it describes, with its longest edge");
  AddRobotChoice(cmd, &a.system, &a.robot_file);
  cmd->add_flag("--json", a.json, "print one JSON line");
}

int RunRobot(RobotArgs& a) {
  absl::StatusOr<RobotDescription> chosen = ChooseRobot(a.system, a.robot_file);
  if (!chosen.ok()) {
    return Fail("robot", chosen.status(), a.robot_file.empty() ? 2 : 1);  // usage, or a bad file
  }
  const RobotDescription d = *std::move(chosen);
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
