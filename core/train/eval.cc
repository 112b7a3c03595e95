#include "lcplan/train/eval.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/str_format.h"
#include "lcplan/learn/controller.h"
#include "lcplan/learn/random.h"
#include "lcplan/stats/quantile.h"
#include "lcplan/train/datagen.h"
#include "lcplan/train/train.h"

namespace lcplan::train {

using learn::Controller;
using learn::Prediction;
using learn::RobotFromProto;
using learn::UniformIn;
using learn::UniformUnit;

namespace {

constexpr double kPi = std::numbers::pi;

// stats::Quantile, 0 for an empty sample.
double Quantile(const std::vector<double>& v, double q) {
  return v.empty() ? 0.0 : stats::Quantile(v, q);
}

absl::Status Validation(const Controller& c, const v1::ControlDataset& data, EvalResult* r) {
  absl::StatusOr<dynamics::Robot> robot = RobotFromProto(data.robot(), "dataset");
  if (!robot.ok()) return absl::InvalidArgumentError(robot.status().message());
  if (absl::Status s = c.CheckRobot(*robot); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrFormat("dataset: %s", s.message()));
  }
  const v1::TrainingInfo& t = c.training();
  const int n = data.steps_size();
  if (t.dataset_examples() != 0 && t.dataset_examples() != static_cast<uint64_t>(n)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "dataset has %d examples, the model was trained on %d", n, t.dataset_examples()));
  }
  const v1::ControllerModel& m = c.model();
  const std::vector<int> val =
      ValidationIndices(n, t.seed(), t.validation_share() > 0 ? t.validation_share() : 0.1);
  const bool second = c.system() == dynamics::System::kSecondOrder;
  const double r_max = m.input_max(0), vmax = c.robot().wheel_speed_max_mps();
  double cd = 0.0, st = 0.0;
  for (int i : val) {
    double f[7];
    ExampleFeatures(data, i, f);
    float in[7], out[3];
    for (int k = 0; k < c.input_dim(); ++k) {
      in[k] = static_cast<float>(std::clamp(
          2.0 * (f[k] - m.input_min(k)) / (m.input_max(k) - m.input_min(k)) - 1.0, -1.0, 1.0));
    }
    c.ForwardNormalized({in, static_cast<size_t>(c.input_dim())}, out);
    const double target[3] = {data.control_left(i), data.control_right(i),
                              data.steps(i) * c.robot().step_s()};
    for (int k = 0; k < 3; ++k) {
      const double tn =
          2.0 * (target[k] - m.output_min(k)) / (m.output_max(k) - m.output_min(k)) - 1.0;
      const double e = std::clamp(static_cast<double>(out[k]), -1.0, 1.0) - tn;
      cd += e * e / 3.0;
    }
    dynamics::State start;
    start.v_left = data.init_v_left_mps(i);
    start.v_right = data.init_v_right_mps(i);
    dynamics::State goal{data.end_x_m(i), data.end_y_m(i), data.end_theta_rad(i),
                         data.end_v_left_mps(i), data.end_v_right_mps(i)};
    const Prediction p = c.Predict(start, goal);
    const dynamics::State s = c.robot().Propagate(start, p.control, p.steps);
    double parts[5] = {(s.x - goal.x) * 2.0 / r_max, (s.y - goal.y) * 2.0 / r_max,
                       dynamics::WrapAngle(s.theta - goal.theta) / kPi,
                       (s.v_left - goal.v_left) / vmax, (s.v_right - goal.v_right) / vmax};
    const int dims = second ? 5 : 3;
    for (int k = 0; k < dims; ++k) st += parts[k] * parts[k] / dims;
  }
  r->has_validation = true;
  r->validation_examples = static_cast<int>(val.size());
  r->control_duration_mse = cd / val.size();
  r->state_mse = st / val.size();
  r->combined_mse = r->control_duration_mse + r->state_mse;
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<EvalResult> EvaluateController(const Controller& c, const v1::ControlDataset* data,
                                              const EvalOptions& options) {
  EvalResult r;
  r.parameters = c.parameter_count();
  if (data != nullptr) {
    if (absl::Status s = Validation(c, *data, &r); !s.ok()) return s;
  }
  const dynamics::Robot& robot = c.robot();
  const bool second = robot.system() == dynamics::System::kSecondOrder;
  const dynamics::Epsilon eps{c.datagen().epsilon_e_m() > 0 ? c.datagen().epsilon_e_m() : 0.1,
                              c.datagen().epsilon_r_rad(),
                              second ? c.datagen().epsilon_v_mps() : 0};
  std::mt19937_64 rng(options.seed);
  const double m = robot.control_max(), vmax = robot.wheel_speed_max_mps();
  std::vector<double> pos, head, vel;
  int within = 0;
  for (int i = 0; i < options.targets; ++i) {
    dynamics::State start;
    start.x = UniformIn(rng, -10, 10);
    start.y = UniformIn(rng, -10, 10);
    start.theta = UniformIn(rng, -kPi, kPi);
    if (second) {
      start.v_left = UniformIn(rng, -vmax, vmax);
      start.v_right = UniformIn(rng, -vmax, vmax);
    }
    const dynamics::Control u{UniformIn(rng, -m, m), UniformIn(rng, -m, m)};
    const int span = c.max_steps() - c.min_steps() + 1;
    const int steps = c.min_steps() + std::min(span - 1, static_cast<int>(UniformUnit(rng) * span));
    const dynamics::State target = robot.Propagate(start, u, steps);
    const Prediction p = c.Predict(start, target);
    const dynamics::State reached = robot.Propagate(start, p.control, p.steps);
    pos.push_back(dynamics::DistanceE(reached, target));
    head.push_back(dynamics::DistanceR(reached, target));
    if (second) vel.push_back(dynamics::DistanceV(reached, target));
    within += dynamics::WithinEpsilon(reached, target, eps) ? 1 : 0;
    if (static_cast<int>(r.pairs.size()) < options.keep_pairs) {
      r.pairs.push_back({start, target, reached, p});
    }
  }
  r.median_position_error_m = Quantile(pos, 0.5);
  r.p90_position_error_m = Quantile(pos, 0.9);
  r.median_heading_error_rad = Quantile(head, 0.5);
  r.p90_heading_error_rad = Quantile(head, 0.9);
  r.median_velocity_error_mps = Quantile(vel, 0.5);
  r.within_epsilon_share = options.targets > 0 ? static_cast<double>(within) / options.targets : 0;
  return r;
}

}  // namespace lcplan::train
