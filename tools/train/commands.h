// The sub-commands of lcplan-train (private to the tool).
#ifndef LCPLAN_TOOLS_TRAIN_COMMANDS_H_
#define LCPLAN_TOOLS_TRAIN_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/train/datagen.h"
#include "lcplan/train/eval.h"
#include "lcplan/train/robot_file.h"
#include "lcplan/train/train.h"
#include "progress.h"

namespace lcplan::train {

using jsonl::Json;
using jsonl::PrintJsonLine;

// Prints "lcplan-train COMMAND: <status message>" on stderr and returns `exit_code`: the one
// error report of every sub-command.
int Fail(const char* command, const absl::Status& status, int exit_code = 1);

// The exclusive --system / --robot pair of a sub-command that needs a robot.
void AddRobotChoice(CLI::App* cmd, std::string* system, std::string* robot_file);
// The robot of `robot_file` when given, else the shipped robot of `system`; the error names what
// is wrong (the file's key or line, or what to give).
absl::StatusOr<RobotDescription> ChooseRobot(const std::string& system,
                                             const std::string& robot_file);

struct DatagenArgs {
  std::string system;
  std::string robot_file;
  std::string output;
  bool json = false;
  train::DatagenOptions options;
};
void AddDatagenCommand(CLI::App& app, DatagenArgs& args);
int RunDatagen(DatagenArgs& args);

struct TrainArgs {
  std::string data;
  std::string robot_file;
  std::string output;
  std::string hidden;
  std::string curve_csv;
  std::string curve_png;
  bool json = false;
  // Plain progress lines (stderr not a terminal) at most this often; 0: every epoch.
  double progress_interval_s = kPlainProgressIntervalS;
  train::TrainOptions options;
};
void AddTrainCommand(CLI::App& app, TrainArgs& args);
// command_line is recorded in the model's TrainingInfo.
int RunTrain(TrainArgs& args, const std::string& command_line);

struct EvalArgs {
  std::string model;
  std::string data;
  std::string png_dir;
  bool json = false;
  // Targets the reach metrics are checked against (a summary and, when one is missed, a WARNING
  // on stderr; the exit status stays 0). Unset: no check.
  std::optional<double> max_median_position_error_m;
  std::optional<double> min_within_epsilon_share;
  train::EvalOptions options;
};
void AddEvalCommand(CLI::App& app, EvalArgs& args);
int RunEval(EvalArgs& args);

struct RobotArgs {
  std::string system;
  std::string robot_file;
  bool json = false;
};
void AddRobotCommand(CLI::App& app, RobotArgs& args);
int RunRobot(RobotArgs& args);

}  // namespace lcplan::train

#endif  // LCPLAN_TOOLS_TRAIN_COMMANDS_H_
