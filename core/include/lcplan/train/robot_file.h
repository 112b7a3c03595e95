// Robot description files: a robot's dynamics and footprint in one small YAML file (JSON, being
// YAML, works too), the input of `lcplan-train datagen --robot FILE`. Keys (every one required
// unless marked; unknown keys are errors, so a misspelt key never falls back to a default):
//   name                  string, [A-Za-z0-9_.-]+ (recorded in dataset and model files)
//   system                first_order | second_order
//   track_width_m         > 0, distance between the wheels
//   wheel_speed_max_mps   > 0, |v_l|, |v_r| bound (first order: the control bound)
//   wheel_accel_max_mps2  > 0, second order only (the control bound); absent for first order
//   step_s                > 0, propagation step
//   min_steps, max_steps  control durations in whole steps, 1 <= min_steps <= max_steps <= 100000
//   footprint_radius_m    > 0, the disc footprint (bundles must be prepared for it)
// robots/first_order.yaml and robots/second_order.yaml describe the shipped robots exactly
// (core/dynamics' defaults).
//
// Thread-safety: plain functions, no shared state.
#ifndef LCPLAN_TRAIN_ROBOT_FILE_H_
#define LCPLAN_TRAIN_ROBOT_FILE_H_

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::train {

struct RobotDescription {
  std::string name;
  dynamics::Robot robot{dynamics::FirstOrderParams{}};
  double footprint_radius_m = 0.3;
};

// Parses a robot file's text; `source` (the file name) starts every error message. Errors:
// kInvalidArgument naming the source and the key (missing, unknown, wrong type, out of range) or
// the YAML syntax error's line and column.
absl::StatusOr<RobotDescription> ParseRobotFile(std::string_view text, std::string_view source);
// Reads and parses `path`; kNotFound when it cannot be read.
absl::StatusOr<RobotDescription> LoadRobotFile(const std::string& path);

// The robot the shipped models were trained for: core/dynamics' defaults, 0.3 m footprint, named
// after the system.
RobotDescription DefaultRobotDescription(dynamics::System system);

// The parameters as dataset and model files store them (robot, footprint and name).
v1::RobotParameters ToProto(const RobotDescription& robot);

// Checks that `data` was generated for `robot`: same system and dynamics parameters (exactly),
// and the same footprint radius and name when the dataset records them; a dataset written before
// it recorded them gets them from `robot`. kFailedPrecondition naming `source` (the dataset file)
// and the first field that differs.
absl::Status AdoptDatasetRobot(const RobotDescription& robot, std::string_view source,
                               v1::ControlDataset* data);

}  // namespace lcplan::train

#endif  // LCPLAN_TRAIN_ROBOT_FILE_H_
