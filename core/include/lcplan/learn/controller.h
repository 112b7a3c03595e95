// The learned controller (inference side): given a start state and a waypoint, returns the
// constant control and the whole number of steps that drive the robot from the start towards the
// waypoint, as the network trained by `lcplan-train` predicts it. Also samples waypoints in the
// start state's reachable set (the paper's sample-based expansion).
//
// Geometry. A waypoint is a dynamics::State in the WORLD frame: (x, y, theta) and, for second
// order, the goal wheel speeds (v_left, v_right). Inputs are computed in the start state's body
// frame (translate the start to the origin, rotate it to heading 0; the symmetry the dataset uses):
//   first order  (delta_r_m, delta_phi_rad, delta_theta_rad)
//   second order (delta_r_m, delta_phi_rad, delta_theta_rad, v_goal_left_mps, v_goal_right_mps,
//                 v_init_left_mps, v_init_right_mps)
// with delta_r = |(dx, dy)|, delta_phi = atan2(dy, dx) of the body-frame offset, delta_theta =
// wrap(waypoint.theta - from.theta): the layout of lcplan/learn/features.h, which the trainer
// computes too (a model whose input_names differ is refused). Every input is clipped to the range
// the model was trained on (so a far target gives the saturated, "bang-bang" control towards it),
// scaled to [-1, 1].
//
// Ownership and thread-safety. A Controller is immutable after Load(); every const method may be
// called from any number of threads at once. Predict / PredictBatch / SampleWaypoint allocate no
// memory. Randomness only comes from the caller's generator: same generator state, same result.
#ifndef LCPLAN_LEARN_CONTROLLER_H_
#define LCPLAN_LEARN_CONTROLLER_H_

#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::learn {

// Widest layer (and input) inference supports; Load() rejects wider models.
inline constexpr int kMaxLayerWidth = 64;
// Most layers inference supports.
inline constexpr int kMaxLayers = 6;

// The footprint radius of a model or dataset file without one (footprint_radius_m == 0): the
// robots trained before files carried it had a 0.3 m disc.
inline constexpr double kLegacyFootprintRadiusM = 0.3;
// The footprint radius `params` record, metres (kLegacyFootprintRadiusM when unset).
double FootprintRadiusM(const v1::RobotParameters& params);

// One prediction.
struct Prediction {
  // The control, clamped to the robot's bounds: wheel speeds (m/s, first order) or wheel
  // accelerations (m/s^2, second order).
  dynamics::Control control;
  // Duration in whole steps of robot().step_s(), within [min_steps(), max_steps()].
  int steps = 0;
  // Controller::OutOfRangeInput of the query, found while normalising its inputs: the first input
  // outside the trained range, or -1.
  int out_of_range_input = -1;
};

// The trained network plus its metadata. Create with Load() / FromProto().
class Controller {
 public:
  // Reads a model file (*.lcm, an artifact holding a lcplan.v1.ControllerModel) and checks it:
  // envelope (magic, format version, payload type, size, CRC; see core/artifact), robot
  // parameters, input_names (the feature layout's, in order), layer chain shapes (first layer takes
  // 3 (first order) or 7 (second order) inputs, each layer takes the previous one's outputs, the
  // last has 3 outputs, at most kMaxLayers layers of at most kMaxLayerWidth), weight and bias
  // counts, every number finite, normalisation ranges (min < max), t_min/t_max (whole steps within
  // the robot's duration range), the velocity histogram (second order: bins^2 counts, non-zero
  // total) and the reachable region. Errors, each message starting with `path`: kNotFound (no
  // file), kDataLoss (truncated, bad checksum, not an artifact, or invalid content such as NaN
  // weights or wrong layer shapes, the message names the field), kFailedPrecondition (format
  // version or payload type mismatch).
  static absl::StatusOr<std::shared_ptr<const Controller>> Load(const std::string& path);

  // The same checks on an in-memory model; `name` stands for the path in messages.
  static absl::StatusOr<std::shared_ptr<const Controller>> FromProto(v1::ControllerModel model,
                                                                     std::string_view name);

  // The robot the model was trained for (from the file).
  const dynamics::Robot& robot() const { return robot_; }
  dynamics::System system() const { return robot_.system(); }
  // OK iff `robot` has the same system and parameters (track width, bounds, step, duration range;
  // 1e-9 relative tolerance) as the model's robot; else kFailedPrecondition naming the field.
  absl::Status CheckRobot(const dynamics::Robot& robot) const;
  // The robot's disc footprint radius, metres (FootprintRadiusM of the file's robot).
  double footprint_radius_m() const { return FootprintRadiusM(model_.robot()); }

  // Duration range of predictions: whole steps, and the same in seconds.
  int min_steps() const { return min_steps_; }
  int max_steps() const { return max_steps_; }
  double t_min_s() const { return min_steps_ * robot_.step_s(); }
  double t_max_s() const { return max_steps_ * robot_.step_s(); }

  // 3 (first order) or 7 (second order).
  int input_dim() const { return input_dim_; }
  // Number of network parameters (weights + biases of the folded layers).
  int parameter_count() const { return parameter_count_; }
  // Largest body-frame distance (delta_r_m) seen in training: the reach of one prediction.
  double reach_m() const { return model_.input_max(0); }

  // The whole model message: training() / datagen() metadata, velocity_histogram(), reachable(),
  // input/output names and ranges, layers.
  const v1::ControllerModel& model() const { return model_; }
  const v1::TrainingInfo& training() const { return model_.training(); }
  const v1::DatagenInfo& datagen() const { return model_.datagen(); }

  // The control and duration that drive `from` towards `waypoint` (see the file comment).
  // REQUIRES: finite states (non-finite inputs give an unspecified but in-bounds prediction).
  Prediction Predict(const dynamics::State& from, const dynamics::State& waypoint) const;

  // Predict() for each i: out[i] = Predict(from[i], waypoints[i]) up to float rounding (a
  // different summation order and, on CPUs with AVX2, fused multiply-adds: a control may differ
  // in the last bits and, right at a rounding boundary, the duration by one step; the batch result
  // itself does not depend on the batch size or position). Faster per item than single calls.
  // REQUIRES: the three spans have the same size (else nothing is written and the call returns
  // false).
  bool PredictBatch(std::span<const dynamics::State> from,
                    std::span<const dynamics::State> waypoints, std::span<Prediction> out) const;

  // The network inputs for (from, waypoint), physical units, unclipped; input_dim() entries are
  // written to `features` (REQUIRES: size >= input_dim()).
  void Features(const dynamics::State& from, const dynamics::State& waypoint,
                std::span<double> features) const;

  // The index (in input_names() order) of the first network input for (from, waypoint) that lies
  // outside the range the model was trained on (model().input_min/input_max: the dataset's
  // extremes), or -1 when every input is inside. Predict clips such an input to the range, so
  // its answer is the one for the nearest trained input: the query is outside the training data
  // (a waypoint further than the dataset reached, wheel speeds beyond the dataset's). NaN counts
  // as outside. Allocates nothing; thread-safe.
  int OutOfRangeInput(const dynamics::State& from, const dynamics::State& waypoint) const;

  // Samples a waypoint in the reachable set of `from` (sample-based expansion), mapped from the
  // body frame of `from` to the world frame. Thread-safe; uses only `rng`.
  //   Second order with waypoint groups (model().waypoint_groups()): the group whose initial
  //   wheel speeds are nearest to from's, then one of its end states uniformly (position,
  //   heading AND wheel speeds together): a state the dataset reached from (nearly) the current
  //   speeds with its fastest control, so the network is asked inside its training data.
  //   Otherwise: a body-frame (delta_r, delta_phi, delta_theta) uniform over the area of the
  //   dataset's reachable region (a cell of model().reachable(), chosen with probability
  //   proportional to its area, then a point uniform in it); second order without groups: goal
  //   wheel speeds from SampleGoalWheelSpeeds(). First order: v_left = v_right = 0.
  dynamics::State SampleWaypoint(const dynamics::State& from, std::mt19937_64& rng) const;

  // Second order with waypoint groups: of the end states of from's nearest speed group (see
  // SampleWaypoint), the one nearest to `target` by d_E / eps_E + d_R / eps_R (the dataset's
  // epsilon), in the world frame, with its wheel speeds: `target` projected onto what the robot
  // can reach from its current speeds. Otherwise `target` itself. Thread-safe.
  dynamics::State NearestReachable(const dynamics::State& from,
                                   const dynamics::State& target) const;

  // Second order with waypoint groups: the index into model().waypoint_groups() of the group
  // whose initial wheel speeds are nearest (Euclidean, m/s) to (v_left_mps, v_right_mps); -1
  // without groups.
  int NearestWaypointGroup(double v_left_mps, double v_right_mps) const;

  // Goal wheel speeds (m/s) drawn from the dataset's 2-D velocity histogram by the paper's bucket
  // walk: u uniform in [0, total count), subtract bucket counts in order until the remainder
  // falls in a bucket, then a point uniform in that bucket. First order: (0, 0).
  void SampleGoalWheelSpeeds(std::mt19937_64& rng, double* v_left_mps, double* v_right_mps) const;

  // Single network evaluation on already-normalised inputs in [-1, 1] (input_dim() entries);
  // writes the 3 normalised outputs, unclipped. For tests and evaluation.
  void ForwardNormalized(std::span<const float> inputs, std::span<float> outputs) const;

 private:
  struct Layer;
  Controller() = default;
  // Validates model_ and builds the run-time members from it, in named steps (each an error
  // naming `name` and what is wrong).
  absl::Status Init(std::string_view name);
  // model_.input_names must be FeatureNames() of the robot (lcplan/learn/features.h).
  absl::Status InitInputNames(std::string_view name);
  absl::Status InitNormalisation(std::string_view name);
  absl::Status InitLayers(std::string_view name);
  absl::Status CheckLayer(std::string_view name, int layer, int inputs) const;
  static std::shared_ptr<Layer> MakeLayer(const v1::DenseLayer& layer);
  absl::Status InitDurations(std::string_view name);
  absl::Status InitVelocityHistogram(std::string_view name);
  absl::Status InitReachableRegion(std::string_view name);
  Prediction Decode(const float* outputs) const;
  // Returns the index of the first input outside the trained range (kRangeSlack), or -1.
  int NormalizeInputs(const double* features, float* inputs) const;
  absl::Status InitWaypointGroups(std::string_view name);
  int GroupAxisCell(double v_mps) const;
  size_t GroupCell(double v_left_mps, double v_right_mps) const;
  dynamics::State SampleGroupWaypoint(const dynamics::State& from, std::mt19937_64& rng) const;
  // A body-frame end state (5 values) of a waypoint group, in the world frame of `from`.
  static dynamics::State FromBody(const dynamics::State& from, const float* end_state);

  v1::ControllerModel model_;
  dynamics::Robot robot_{dynamics::FirstOrderParams{}};
  int input_dim_ = 3;
  int parameter_count_ = 0;
  // PredictBatch uses the AVX2 + FMA kernel (detected at load time).
  bool use_avx2_ = false;
  int min_steps_ = 1;
  int max_steps_ = 1;
  std::vector<std::shared_ptr<const Layer>> layers_;
  // Normalisation: normalised = (value - offset) * scale, per input; physical = out * scale +
  // offset.
  std::vector<double> in_offset_, in_scale_, out_offset_, out_scale_;
  // Reachable-region sampling: cumulative area weights of the occupied cells.
  std::vector<double> region_cumulative_;
  // Velocity histogram counts (second order).
  std::vector<uint64_t> velocity_counts_;
  uint64_t velocity_total_ = 0;
  // Waypoint groups (second order): a square grid over initial wheel speeds
  // [-v_max, v_max]^2, group_grid_side_ cells a side, each listing the groups inside it.
  int group_grid_side_ = 0;
  std::vector<std::vector<int>> group_grid_;
};

// Robot parameters <-> proto, as stored in model and dataset files. RobotFromProto checks them
// (finite, positive track width / wheel speed / step, a step range within [1, 100000], a known
// system; second order: positive wheel acceleration; a footprint radius that is finite and >= 0);
// kDataLoss naming `name` otherwise.
v1::RobotParameters RobotToProto(const dynamics::Robot& robot);
absl::StatusOr<dynamics::Robot> RobotFromProto(const v1::RobotParameters& params,
                                               std::string_view name);

}  // namespace lcplan::learn

#endif  // LCPLAN_LEARN_CONTROLLER_H_
