#include "lcplan/train/train.h"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "absl/strings/str_format.h"
#include "lcplan/learn/controller.h"
#include "lcplan/learn/features.h"
#include "lcplan/learn/random.h"
#include "lcplan/train/datagen.h"
#include "lcplan/train/diff_dynamics.h"
#include "lcplan/train/network.h"

namespace lcplan::train {

using learn::MixSeed;
using learn::RobotFromProto;
using learn::UniformUnit;

namespace {

constexpr double kPi = std::numbers::pi;

// The training problem: normalised inputs/targets and the state targets of every example.
struct Problem {
  dynamics::Robot robot{dynamics::FirstOrderParams{}};
  int input_dim = 3;
  int state_dim = 3;
  std::vector<double> in_min, in_max, out_min, out_max;
  Eigen::MatrixXd x;       // input_dim x n, normalised
  Eigen::MatrixXd t;       // 3 x n, normalised
  Eigen::MatrixXd target;  // state_dim x n: x, y, theta[, v_l, v_r] (physical)
  Eigen::MatrixXd init;    // 2 x n: initial wheel speeds
  // Scales of the state residual (normalised units).
  std::vector<double> state_scale;
};

double Normalize(double v, double lo, double hi) {
  return std::clamp(2.0 * (v - lo) / (hi - lo) - 1.0, -1.0, 1.0);
}

// Second order: the dataset's end states grouped by initial wheel speeds, in order of first
// appearance (datagen writes one origin after another). Nothing for first order.
void AddWaypointGroups(const v1::ControlDataset& data, v1::ControllerModel* model) {
  if (data.robot().system() != v1::ROBOT_SYSTEM_SECOND_ORDER) return;
  std::map<std::pair<double, double>, v1::WaypointGroup*> groups;
  for (int i = 0; i < data.steps_size(); ++i) {
    const std::pair<double, double> init{data.init_v_left_mps(i), data.init_v_right_mps(i)};
    v1::WaypointGroup*& g = groups[init];
    if (g == nullptr) {
      g = model->add_waypoint_groups();
      g->set_init_v_left_mps(init.first);
      g->set_init_v_right_mps(init.second);
    }
    for (double v : {data.end_x_m(i), data.end_y_m(i), data.end_theta_rad(i),
                     data.end_v_left_mps(i), data.end_v_right_mps(i)}) {
      g->add_end_states(static_cast<float>(v));
    }
  }
}

absl::StatusOr<Problem> MakeProblem(const v1::ControlDataset& data) {
  absl::StatusOr<dynamics::Robot> robot = RobotFromProto(data.robot(), "dataset");
  if (!robot.ok()) return absl::InvalidArgumentError(robot.status().message());
  Problem p;
  p.robot = *robot;
  const bool second = p.robot.system() == dynamics::System::kSecondOrder;
  p.input_dim = learn::FeatureCount(p.robot.system());
  p.state_dim = second ? 5 : 3;
  const int n = data.steps_size();
  const auto same = [&](int size) { return size == n; };
  if (!same(data.control_left_size()) || !same(data.control_right_size()) ||
      !same(data.end_x_m_size()) || !same(data.end_y_m_size()) ||
      !same(data.end_theta_rad_size()) || !same(data.end_v_left_mps_size()) ||
      !same(data.end_v_right_mps_size()) || !same(data.init_v_left_mps_size()) ||
      !same(data.init_v_right_mps_size())) {
    return absl::InvalidArgumentError("dataset: per-example fields have different lengths");
  }
  if (n < 16)
    return absl::InvalidArgumentError(absl::StrFormat("dataset: %d examples, need 16", n));
  double r_max = 1e-6;
  for (int i = 0; i < n; ++i) r_max = std::max(r_max, std::hypot(data.end_x_m(i), data.end_y_m(i)));
  const double v = p.robot.wheel_speed_max_mps(), m = p.robot.control_max();
  p.in_min = {0.0, -kPi, -kPi};
  p.in_max = {r_max, kPi, kPi};
  if (second) {
    for (int k = 0; k < 4; ++k) {
      p.in_min.push_back(-v);
      p.in_max.push_back(v);
    }
  }
  p.out_min = {-m, -m, p.robot.timing().min_steps * p.robot.step_s()};
  p.out_max = {m, m, p.robot.timing().max_steps * p.robot.step_s()};
  p.state_scale = {2.0 / r_max, 2.0 / r_max, 1.0 / kPi};
  if (second) {
    p.state_scale.push_back(1.0 / v);
    p.state_scale.push_back(1.0 / v);
  }
  p.x.resize(p.input_dim, n);
  p.t.resize(3, n);
  p.target.resize(p.state_dim, n);
  p.init.resize(2, n);
  double f[learn::kMaxFeatures];
  for (int i = 0; i < n; ++i) {
    ExampleFeatures(data, i, f);
    for (int k = 0; k < p.input_dim; ++k) p.x(k, i) = Normalize(f[k], p.in_min[k], p.in_max[k]);
    const double phys[3] = {data.control_left(i), data.control_right(i),
                            data.steps(i) * p.robot.step_s()};
    for (int k = 0; k < 3; ++k) p.t(k, i) = Normalize(phys[k], p.out_min[k], p.out_max[k]);
    p.target(0, i) = data.end_x_m(i);
    p.target(1, i) = data.end_y_m(i);
    p.target(2, i) = data.end_theta_rad(i);
    if (second) {
      p.target(3, i) = data.end_v_left_mps(i);
      p.target(4, i) = data.end_v_right_mps(i);
    }
    p.init(0, i) = data.init_v_left_mps(i);
    p.init(1, i) = data.init_v_right_mps(i);
  }
  return p;
}

struct LossParts {
  double control_duration = 0.0;
  double state = 0.0;
};

// Loss of network outputs `out` (3 x B) for examples `idx`; if d_out is non-null, also dL/d(out)
// of L = cd + state_weight * state.
LossParts Loss(const Problem& p, const TrainOptions& o, const Eigen::MatrixXd& out,
               const std::vector<int>& idx, Eigen::MatrixXd* d_out) {
  const int b = static_cast<int>(idx.size());
  const double wsum = o.output_weights[0] + o.output_weights[1] + o.output_weights[2];
  LossParts loss;
  if (d_out != nullptr) d_out->setZero(3, b);
  const double half_t = 0.5 * (p.out_max[2] - p.out_min[2]),
               mid_t = 0.5 * (p.out_max[2] + p.out_min[2]);
  const double m = p.out_max[0];
  for (int j = 0; j < b; ++j) {
    const int i = idx[j];
    for (int k = 0; k < 3; ++k) {
      const double e = out(k, j) - p.t(k, i);
      loss.control_duration += o.output_weights[k] * e * e / wsum;
      if (d_out != nullptr) (*d_out)(k, j) += 2.0 * o.output_weights[k] * e / (wsum * b);
    }
    if (o.state_loss_weight <= 0.0) continue;
    // The state the clamped prediction reaches, with d/d(u_l, u_r, T).
    double oc[3];
    bool inside[3];
    for (int k = 0; k < 3; ++k) {
      oc[k] = std::clamp(out(k, j), -1.0, 1.0);
      inside[k] = out(k, j) > -1.0 && out(k, j) < 1.0;
    }
    const Dual3 ul(oc[0] * m, 3, 0), ur(oc[1] * m, 3, 1), tt(oc[2] * half_t + mid_t, 3, 2);
    const StateT<Dual3> s = Reach<Dual3>(p.robot, ul, ur, tt, p.init(0, i), p.init(1, i));
    const Dual3* parts[5] = {&s.x, &s.y, &s.theta, &s.v_left, &s.v_right};
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int k = 0; k < p.state_dim; ++k) {
      double diff = parts[k]->value() - p.target(k, i);
      if (k == 2) diff = dynamics::WrapAngle(diff);
      const double r = diff * p.state_scale[k];
      loss.state += r * r / p.state_dim;
      grad += (2.0 * r * p.state_scale[k] / p.state_dim) * parts[k]->derivatives();
    }
    if (d_out != nullptr) {
      const double dphys[3] = {m, m, half_t};
      for (int k = 0; k < 3; ++k) {
        if (inside[k]) (*d_out)(k, j) += o.state_loss_weight * grad(k) * dphys[k] / b;
      }
    }
  }
  loss.control_duration /= b;
  loss.state /= b;
  return loss;
}

Eigen::MatrixXd Columns(const Eigen::MatrixXd& m, const std::vector<int>& idx) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(idx.size()));
  for (size_t j = 0; j < idx.size(); ++j) out.col(static_cast<Eigen::Index>(j)) = m.col(idx[j]);
  return out;
}

void Shuffle(std::vector<int>& v, std::mt19937_64& rng) {
  for (size_t i = v.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>(UniformUnit(rng) * static_cast<double>(i));
    std::swap(v[i - 1], v[std::min(j, i - 1)]);
  }
}

absl::Status CheckOptions(const TrainOptions& o) {
  const auto bad = [](std::string_view what) {
    return absl::InvalidArgumentError(absl::StrFormat("train options: %s", what));
  };
  if (o.max_epochs < 1) return bad("max_epochs must be >= 1");
  if (o.batch_size < 2) return bad("batch_size must be >= 2 (batch norm)");
  if (!(o.learning_rate > 0)) return bad("learning_rate must be > 0");
  if (!(o.validation_share > 0 && o.validation_share < 0.9)) {
    return bad("validation_share must be in (0, 0.9)");
  }
  for (int h : o.hidden) {
    if (h < 1 || h > 64) return bad("hidden sizes must be in [1, 64]");
  }
  if (o.hidden.size() > 4) return bad("at most 4 hidden layers");
  for (double w : o.output_weights) {
    if (!(w >= 0)) return bad("output_weights must be >= 0");
  }
  if (!(o.state_loss_weight >= 0)) return bad("state_loss_weight must be >= 0");
  return absl::OkStatus();
}

}  // namespace

void ExampleFeatures(const v1::ControlDataset& data, int i, double* f) {
  // The dataset's moves start at the origin with heading 0: their end states are body-frame.
  learn::BodyFrameMove move;
  move.dx_m = data.end_x_m(i);
  move.dy_m = data.end_y_m(i);
  move.dtheta_rad = data.end_theta_rad(i);
  const bool second = data.robot().system() == v1::ROBOT_SYSTEM_SECOND_ORDER;
  if (second) {
    move.goal_v_left_mps = data.end_v_left_mps(i);
    move.goal_v_right_mps = data.end_v_right_mps(i);
    move.init_v_left_mps = data.init_v_left_mps(i);
    move.init_v_right_mps = data.init_v_right_mps(i);
  }
  const dynamics::System system =
      second ? dynamics::System::kSecondOrder : dynamics::System::kFirstOrder;
  learn::MoveFeatures(system, move, std::span<double>(f, learn::FeatureCount(system)));
}

double TrainingLoss(const v1::ControlDataset& data, const TrainOptions& options,
                    const Eigen::MatrixXd& outputs, const std::vector<int>& indices,
                    Eigen::MatrixXd* d_outputs, double* control_duration_mse, double* state_mse) {
  absl::StatusOr<Problem> p = MakeProblem(data);
  if (!p.ok()) return std::numeric_limits<double>::quiet_NaN();
  const LossParts l = Loss(*p, options, outputs, indices, d_outputs);
  if (control_duration_mse != nullptr) *control_duration_mse = l.control_duration;
  if (state_mse != nullptr) *state_mse = l.state;
  return l.control_duration + options.state_loss_weight * l.state;
}

std::vector<int> ValidationIndices(int n, uint64_t seed, double share) {
  std::vector<int> perm(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) perm[i] = i;
  std::mt19937_64 rng(MixSeed(seed, 101));
  Shuffle(perm, rng);
  const int n_val = std::max(1, static_cast<int>(std::lround(share * n)));
  perm.resize(static_cast<size_t>(std::min(n_val, n)));
  std::sort(perm.begin(), perm.end());
  return perm;
}

namespace {

// The examples not in `val`, in order.
std::vector<int> Complement(int n, const std::vector<int>& val) {
  std::vector<bool> is_val(static_cast<size_t>(n), false);
  for (int i : val) is_val[i] = true;
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    if (!is_val[i]) out.push_back(i);
  }
  return out;
}

// One pass over `train` (shuffled first) in mini-batches, one Adam step each; the mean training
// loss per example.
double TrainEpoch(const Problem& p, const TrainOptions& options, double learning_rate,
                  std::mt19937_64& shuffle_rng, std::vector<int>& train, Mlp& mlp) {
  Shuffle(train, shuffle_rng);
  double train_loss = 0.0;
  const int batches = std::max(1, static_cast<int>(train.size()) / options.batch_size);
  for (int bi = 0; bi < batches; ++bi) {
    // The last batch takes the remainder, so every example is used and no batch has size 1.
    const auto first = train.begin() + static_cast<long>(bi) * options.batch_size;
    const auto last = bi + 1 == batches ? train.end() : first + options.batch_size;
    const std::vector<int> idx(first, last);
    const Eigen::MatrixXd out = mlp.Forward(Columns(p.x, idx), true);
    Eigen::MatrixXd d_out;
    const LossParts l = Loss(p, options, out, idx, &d_out);
    train_loss += (l.control_duration + options.state_loss_weight * l.state) * idx.size();
    mlp.ZeroGrad();
    mlp.Backward(d_out);
    mlp.AdamStep(learning_rate);
  }
  return train_loss / train.size();
}

// Early stopping and learning-rate decay on the validation loss; keeps the best epoch's weights.
class BestEpoch {
 public:
  BestEpoch(const TrainOptions& options, const Mlp& mlp)
      : options_(options),
        learning_rate_(options.learning_rate),
        params_(mlp.Parameters()),
        running_stats_(mlp.RunningStats()) {}

  double learning_rate() const { return learning_rate_; }
  int epoch() const { return epoch_; }
  const EpochStats& stats() const { return stats_; }

  // Records epoch `st` of `mlp`; false when training should stop (patience exhausted).
  bool Update(const EpochStats& st, const Mlp& mlp) {
    if (st.validation_loss < best_) {
      best_ = st.validation_loss;
      epoch_ = st.epoch;
      params_ = mlp.Parameters();
      running_stats_ = mlp.RunningStats();
      stats_ = st;
      since_best_ = since_decay_ = 0;
      return true;
    }
    ++since_best_;
    if (++since_decay_ >= options_.plateau_epochs) {
      learning_rate_ = std::max(options_.min_learning_rate, 0.5 * learning_rate_);
      since_decay_ = 0;
    }
    return since_best_ < options_.patience_epochs;
  }
  // Puts the best epoch's weights back into `mlp`.
  void Restore(Mlp& mlp) const {
    mlp.SetParameters(params_);
    mlp.SetRunningStats(running_stats_);
  }

 private:
  const TrainOptions& options_;
  double learning_rate_;
  double best_ = std::numeric_limits<double>::infinity();
  int epoch_ = 0, since_best_ = 0, since_decay_ = 0;
  std::vector<double> params_, running_stats_;
  EpochStats stats_;
};

// The inference model: normalisation ranges, folded layers and the dataset's metadata.
void WriteModel(const Problem& p, const v1::ControlDataset& data, const Mlp& mlp,
                v1::ControllerModel* model) {
  *model->mutable_robot() = data.robot();
  const std::span<const std::string_view> in_names = learn::FeatureNames(p.robot.system());
  for (int k = 0; k < p.input_dim; ++k) {
    model->add_input_names(std::string(in_names[k]));
    model->add_input_min(p.in_min[k]);
    model->add_input_max(p.in_max[k]);
  }
  const bool first = p.input_dim == 3;
  const char* out_names[3] = {first ? "v_left_mps" : "a_left_mps2",
                              first ? "v_right_mps" : "a_right_mps2", "duration_s"};
  for (int k = 0; k < 3; ++k) {
    model->add_output_names(out_names[k]);
    model->add_output_min(p.out_min[k]);
    model->add_output_max(p.out_max[k]);
  }
  for (v1::DenseLayer& l : mlp.Fold()) *model->add_layers() = std::move(l);
  model->set_t_min_s(p.out_min[2]);
  model->set_t_max_s(p.out_max[2]);
  *model->mutable_velocity_histogram() = data.velocity_histogram();
  *model->mutable_datagen() = data.info();
  *model->mutable_reachable() = data.reachable();
  AddWaypointGroups(data, model);
}

}  // namespace

absl::StatusOr<TrainResult> TrainController(const v1::ControlDataset& data,
                                            const TrainOptions& options) {
  if (absl::Status s = CheckOptions(options); !s.ok()) return s;
  absl::StatusOr<Problem> problem = MakeProblem(data);
  if (!problem.ok()) return problem.status();
  const Problem& p = *problem;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  // 1. The split and the network.
  const int n = static_cast<int>(p.x.cols());
  const std::vector<int> val = ValidationIndices(n, options.seed, options.validation_share);
  std::vector<int> train = Complement(n, val);
  std::vector<int> hidden = options.hidden;
  if (hidden.empty()) {
    hidden = p.input_dim == 3 ? std::vector<int>{64, 16} : std::vector<int>{64, 32};
  }
  Mlp mlp(p.input_dim, hidden, 3, MixSeed(options.seed, 102));
  std::mt19937_64 shuffle_rng(MixSeed(options.seed, 103));
  const Eigen::MatrixXd x_val = Columns(p.x, val);

  // 2. Epochs until the validation loss stops improving.
  TrainResult result;
  BestEpoch best(options, mlp);
  for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
    EpochStats st;
    st.epoch = epoch;
    st.learning_rate = best.learning_rate();
    st.train_loss = TrainEpoch(p, options, st.learning_rate, shuffle_rng, train, mlp);
    const LossParts vl = Loss(p, options, mlp.Forward(x_val, false), val, nullptr);
    st.validation_control_duration_mse = vl.control_duration;
    st.validation_state_mse = vl.state;
    st.validation_loss = vl.control_duration + options.state_loss_weight * vl.state;
    st.elapsed_s = elapsed_s();
    result.curve.push_back(st);
    if (options.on_epoch) options.on_epoch(st);
    if (!best.Update(st, mlp)) break;
  }
  best.Restore(mlp);

  // 3. The model and how it was made.
  WriteModel(p, data, mlp, &result.model);
  const EpochStats& b = best.stats();
  v1::TrainingInfo* info = result.model.mutable_training();
  info->set_seed(options.seed);
  info->set_epochs(static_cast<uint32_t>(result.curve.size()));
  info->set_batch_size(static_cast<uint32_t>(options.batch_size));
  info->set_learning_rate(options.learning_rate);
  info->set_train_examples(train.size());
  info->set_validation_examples(val.size());
  info->set_train_loss(b.train_loss);
  info->set_validation_loss(b.validation_loss);
  info->set_control_duration_mse(b.validation_control_duration_mse);
  info->set_state_mse(b.validation_state_mse);
  info->set_combined_mse(b.validation_control_duration_mse + b.validation_state_mse);
  info->set_created_unix_s(static_cast<int64_t>(std::time(nullptr)));
  info->set_command(options.command);
  info->set_elapsed_s(elapsed_s());
  info->set_state_loss_weight(options.state_loss_weight);
  for (double w : options.output_weights) info->add_output_weights(w);
  info->set_best_epoch(static_cast<uint32_t>(best.epoch()));
  for (int h : hidden) info->add_hidden_sizes(static_cast<uint32_t>(h));
  info->set_validation_share(options.validation_share);
  info->set_max_epochs(static_cast<uint32_t>(options.max_epochs));
  info->set_dataset_examples(static_cast<uint64_t>(n));
  return result;
}

}  // namespace lcplan::train
