#include "lcplan/learn/controller.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/learn/features.h"
#include "lcplan/learn/random.h"

namespace lcplan::learn {
namespace {

constexpr double kPi = std::numbers::pi;
// Columns per block in PredictBatch (activations of a block live on the stack).
constexpr int kBatchBlock = 64;
// Largest reachable-region grid accepted (cells).
constexpr uint64_t kMaxRegionCells = uint64_t{1} << 22;
// Relative tolerance of CheckRobot / duration-in-steps checks.
constexpr double kRelTol = 1e-9;
// OutOfRangeInput: how far past [-1, 1] a normalised input may lie and still count as inside the
// trained range (the range's extremes are stored as doubles of float-rounded data; an angle at
// +-pi rounds either way).
constexpr double kRangeSlack = 1e-6;

using Vec = Eigen::Matrix<float, Eigen::Dynamic, 1, 0, kMaxLayerWidth, 1>;

// Batched dense layer on a block of activations stored [feature][kBatchBlock] (row-major, 32-byte
// aligned), columns [0, 8 * groups): out = W a + b, W row-major outputs x inputs.
void DenseBlockGeneric(const float* w, const float* b, int n_in, int n_out, const float* a,
                       float* out, int groups) {
  const int cols = 8 * groups;
  for (int o = 0; o < n_out; ++o) {
    float* r = out + o * kBatchBlock;
    for (int j = 0; j < cols; ++j) r[j] = b[o];
    for (int i = 0; i < n_in; ++i) {
      const float wv = w[o * n_in + i];
      const float* ai = a + i * kBatchBlock;
      for (int j = 0; j < cols; ++j) r[j] += wv * ai[j];
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
#define LCPLAN_LEARN_HAVE_AVX2_KERNEL 1
// The same with AVX2 + FMA (selected at run time when the CPU has them): one output row at a
// time, `G` accumulators of 8 columns.
// tanh on 8 floats: Eigen 3.4's generic_fast_tanh_float rational approximation (FMA variant).
__attribute__((target("avx2,fma"))) inline __m256 TanhAvx2(__m256 a) {
  const __m256 x = _mm256_max_ps(_mm256_min_ps(a, _mm256_set1_ps(7.99881172180175781f)),
                                 _mm256_set1_ps(-7.99881172180175781f));
  const __m256 abs_a = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a);
  const __m256 tiny = _mm256_cmp_ps(abs_a, _mm256_set1_ps(0.0004f), _CMP_LT_OQ);
  const __m256 x2 = _mm256_mul_ps(x, x);
  __m256 p = _mm256_fmadd_ps(x2, _mm256_set1_ps(-2.76076847742355e-16f),
                             _mm256_set1_ps(2.00018790482477e-13f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(-8.60467152213735e-11f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(5.12229709037114e-08f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(1.48572235717979e-05f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(6.37261928875436e-04f));
  p = _mm256_fmadd_ps(x2, p, _mm256_set1_ps(4.89352455891786e-03f));
  p = _mm256_mul_ps(x, p);
  __m256 q = _mm256_fmadd_ps(x2, _mm256_set1_ps(1.19825839466702e-06f),
                             _mm256_set1_ps(1.18534705686654e-04f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(2.26843463243900e-03f));
  q = _mm256_fmadd_ps(x2, q, _mm256_set1_ps(4.89352518554385e-03f));
  return _mm256_blendv_ps(_mm256_div_ps(p, q), x, tiny);
}

template <int G>
__attribute__((target("avx2,fma"))) void DenseBlockAvx2(const float* w, const float* b, int n_in,
                                                        int n_out, const float* a, float* out,
                                                        bool tanh) {
  for (int o = 0; o < n_out; ++o) {
    __m256 acc[G];
    const __m256 bias = _mm256_set1_ps(b[o]);
    // Fully unrolled so the accumulators stay in registers.
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) acc[g] = bias;
    const float* wr = w + o * n_in;
    for (int i = 0; i < n_in; ++i) {
      const __m256 wv = _mm256_broadcast_ss(wr + i);
      const float* ai = a + i * kBatchBlock;
#pragma GCC unroll 8
      for (int g = 0; g < G; ++g) acc[g] = _mm256_fmadd_ps(wv, _mm256_load_ps(ai + 8 * g), acc[g]);
    }
    if (tanh) {
#pragma GCC unroll 8
      for (int g = 0; g < G; ++g) acc[g] = TanhAvx2(acc[g]);
    }
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) _mm256_store_ps(out + o * kBatchBlock + 8 * g, acc[g]);
  }
}

using Avx2Kernel = void (*)(const float*, const float*, int, int, const float*, float*, bool);
constexpr Avx2Kernel kAvx2Kernels[8] = {DenseBlockAvx2<1>, DenseBlockAvx2<2>, DenseBlockAvx2<3>,
                                        DenseBlockAvx2<4>, DenseBlockAvx2<5>, DenseBlockAvx2<6>,
                                        DenseBlockAvx2<7>, DenseBlockAvx2<8>};
#endif

bool CpuHasAvx2() {
#ifdef LCPLAN_LEARN_HAVE_AVX2_KERNEL
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

absl::Status Invalid(std::string_view name, std::string_view what) {
  return absl::DataLossError(absl::StrFormat("%s: invalid controller model: %s", name, what));
}

bool AllFinite(const google::protobuf::RepeatedField<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

bool Near(double a, double b) { return std::abs(a - b) <= kRelTol * std::max(1.0, std::abs(b)); }

}  // namespace

struct Controller::Layer {
  Eigen::MatrixXf weights;  // outputs x inputs
  Eigen::VectorXf bias;
  std::vector<float> weights_row_major;  // the same, row-major (batched kernel)
  bool tanh = false;
};

absl::StatusOr<std::shared_ptr<const Controller>> Controller::Load(const std::string& path) {
  v1::ControllerModel model;
  if (absl::Status s = artifact::ReadArtifact(path, &model); !s.ok()) return s;
  return FromProto(std::move(model), path);
}

absl::StatusOr<std::shared_ptr<const Controller>> Controller::FromProto(v1::ControllerModel model,
                                                                        std::string_view name) {
  std::shared_ptr<Controller> c(new Controller());
  c->model_ = std::move(model);
  if (absl::Status s = c->Init(name); !s.ok()) return s;
  return std::shared_ptr<const Controller>(std::move(c));
}

// The steps run in order; each sets the members it names and may rely on those before it.
absl::Status Controller::Init(std::string_view name) {
  absl::StatusOr<dynamics::Robot> robot = RobotFromProto(model_.robot(), name);
  if (!robot.ok()) return robot.status();
  robot_ = *robot;
  use_avx2_ = CpuHasAvx2();
  input_dim_ = FeatureCount(robot_.system());
  for (absl::Status (Controller::*step)(std::string_view) :
       {&Controller::InitInputNames, &Controller::InitNormalisation, &Controller::InitLayers,
        &Controller::InitDurations, &Controller::InitVelocityHistogram,
        &Controller::InitWaypointGroups, &Controller::InitReachableRegion}) {
    if (absl::Status s = (this->*step)(name); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status Controller::InitInputNames(std::string_view name) {
  const std::span<const std::string_view> want = FeatureNames(robot_.system());
  const auto& have = model_.input_names();
  if (std::equal(have.begin(), have.end(), want.begin(), want.end())) return absl::OkStatus();
  const auto join = [](const auto& names) {
    std::string out;
    for (const auto& n : names) absl::StrAppend(&out, out.empty() ? "" : ", ", std::string(n));
    return out;
  };
  return Invalid(name, absl::StrFormat("input_names [%s] differ from the feature layout [%s] "
                                       "(lcplan/learn/features.h)",
                                       join(have), join(want)));
}

absl::Status Controller::InitNormalisation(std::string_view name) {
  const auto check_range = [&](const auto& lo, const auto& hi, int n,
                               std::string_view what) -> absl::Status {
    if (lo.size() != n || hi.size() != n) {
      return Invalid(name, absl::StrFormat("%s_min/%s_max: %d/%d entries, want %d", what, what,
                                           lo.size(), hi.size(), n));
    }
    if (!AllFinite(lo) || !AllFinite(hi))
      return Invalid(name, absl::StrFormat("%s range: NaN", what));
    for (int i = 0; i < n; ++i) {
      if (!(lo[i] < hi[i])) {
        return Invalid(name,
                       absl::StrFormat("%s range %d: min %g >= max %g", what, i, lo[i], hi[i]));
      }
    }
    return absl::OkStatus();
  };
  if (absl::Status s = check_range(model_.input_min(), model_.input_max(), input_dim_, "input");
      !s.ok()) {
    return s;
  }
  if (absl::Status s = check_range(model_.output_min(), model_.output_max(), 3, "output");
      !s.ok()) {
    return s;
  }
  for (int i = 0; i < input_dim_; ++i) {
    in_offset_.push_back(0.5 * (model_.input_max(i) + model_.input_min(i)));
    in_scale_.push_back(2.0 / (model_.input_max(i) - model_.input_min(i)));
  }
  for (int i = 0; i < 3; ++i) {
    out_offset_.push_back(0.5 * (model_.output_max(i) + model_.output_min(i)));
    out_scale_.push_back(0.5 * (model_.output_max(i) - model_.output_min(i)));
  }
  return absl::OkStatus();
}

absl::Status Controller::InitLayers(std::string_view name) {
  if (model_.layers_size() < 1 || model_.layers_size() > kMaxLayers) {
    return Invalid(name,
                   absl::StrFormat("%d layers, want 1..%d", model_.layers_size(), kMaxLayers));
  }
  int width = input_dim_;
  parameter_count_ = 0;
  for (int l = 0; l < model_.layers_size(); ++l) {
    const v1::DenseLayer& dl = model_.layers(l);
    if (absl::Status s = CheckLayer(name, l, width); !s.ok()) return s;
    layers_.push_back(MakeLayer(dl));
    const int n_in = static_cast<int>(dl.inputs()), n_out = static_cast<int>(dl.outputs());
    parameter_count_ += n_in * n_out + n_out;
    width = n_out;
  }
  return absl::OkStatus();
}

absl::Status Controller::CheckLayer(std::string_view name, int l, int inputs) const {
  const v1::DenseLayer& dl = model_.layers(l);
  const bool last = l + 1 == model_.layers_size();
  if (static_cast<int>(dl.inputs()) != inputs) {
    return Invalid(name, absl::StrFormat("layer %d: %d inputs, want %d", l, dl.inputs(), inputs));
  }
  if (dl.outputs() < 1 || dl.outputs() > kMaxLayerWidth || (last && dl.outputs() != 3)) {
    return Invalid(name, absl::StrFormat("layer %d: %d outputs, want %s", l, dl.outputs(),
                                         last ? "3" : "1..64"));
  }
  const int n_in = static_cast<int>(dl.inputs()), n_out = static_cast<int>(dl.outputs());
  if (dl.weights_size() != n_in * n_out || dl.bias_size() != n_out) {
    return Invalid(name, absl::StrFormat("layer %d: %d weights and %d biases, want %d and %d", l,
                                         dl.weights_size(), dl.bias_size(), n_in * n_out, n_out));
  }
  if (!AllFinite(dl.weights()) || !AllFinite(dl.bias())) {
    return Invalid(name, absl::StrFormat("layer %d: non-finite weight or bias", l));
  }
  if (dl.activation() != v1::ACTIVATION_TANH && dl.activation() != v1::ACTIVATION_IDENTITY) {
    return Invalid(name, absl::StrFormat("layer %d: unknown activation %d", l,
                                         static_cast<int>(dl.activation())));
  }
  return absl::OkStatus();
}

std::shared_ptr<Controller::Layer> Controller::MakeLayer(const v1::DenseLayer& dl) {
  const int n_in = static_cast<int>(dl.inputs()), n_out = static_cast<int>(dl.outputs());
  auto layer = std::make_shared<Layer>();
  layer->weights.resize(n_out, n_in);
  for (int o = 0; o < n_out; ++o) {
    for (int i = 0; i < n_in; ++i) {
      layer->weights(o, i) = static_cast<float>(dl.weights(o * n_in + i));
    }
  }
  layer->bias = Eigen::Map<const Eigen::VectorXd>(dl.bias().data(), n_out).cast<float>();
  layer->tanh = dl.activation() == v1::ACTIVATION_TANH;
  layer->weights_row_major.resize(static_cast<size_t>(n_in) * n_out);
  for (int o = 0; o < n_out; ++o) {
    for (int i = 0; i < n_in; ++i) {
      layer->weights_row_major[static_cast<size_t>(o) * n_in + i] = layer->weights(o, i);
    }
  }
  return layer;
}

absl::Status Controller::InitDurations(std::string_view name) {
  const double step = robot_.step_s();
  const double lo = model_.t_min_s() / step, hi = model_.t_max_s() / step;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !Near(lo, std::round(lo)) ||
      !Near(hi, std::round(hi)) || std::round(lo) < robot_.timing().min_steps ||
      std::round(hi) > robot_.timing().max_steps || std::round(lo) > std::round(hi)) {
    return Invalid(name, absl::StrFormat("t_min_s %g / t_max_s %g: not whole steps within the "
                                         "robot's range",
                                         model_.t_min_s(), model_.t_max_s()));
  }
  min_steps_ = static_cast<int>(std::round(lo));
  max_steps_ = static_cast<int>(std::round(hi));
  return absl::OkStatus();
}

absl::Status Controller::InitVelocityHistogram(std::string_view name) {
  if (robot_.system() != dynamics::System::kSecondOrder) return absl::OkStatus();
  const v1::VelocityHistogram& h = model_.velocity_histogram();
  if (h.bins() < 1 || h.bins() > 1024 || h.counts_size() != static_cast<int>(h.bins() * h.bins()) ||
      !std::isfinite(h.v_min_mps()) || !std::isfinite(h.v_max_mps()) ||
      !(h.v_min_mps() < h.v_max_mps())) {
    return Invalid(name, "velocity_histogram: want bins^2 counts over a finite v range");
  }
  velocity_counts_.assign(h.counts().begin(), h.counts().end());
  velocity_total_ = 0;
  for (uint64_t count : velocity_counts_) {
    if (count > (uint64_t{1} << 40)) return Invalid(name, "velocity_histogram: count too large");
    velocity_total_ += count;
  }
  if (velocity_total_ == 0) return Invalid(name, "velocity_histogram: all counts are zero");
  return absl::OkStatus();
}

absl::Status Controller::InitReachableRegion(std::string_view name) {
  const v1::ReachableRegion& r = model_.reachable();
  const uint64_t cells = uint64_t{r.bins_r()} * r.bins_phi() * r.bins_theta();
  if (cells == 0 || cells > kMaxRegionCells || !std::isfinite(r.r_max_m()) || r.r_max_m() <= 0 ||
      r.occupied_size() == 0) {
    return Invalid(name, "reachable: want a non-empty grid with r_max_m > 0");
  }
  region_cumulative_.reserve(r.occupied_size());
  double total = 0.0;
  for (int k = 0; k < r.occupied_size(); ++k) {
    if (r.occupied(k) >= cells || (k > 0 && r.occupied(k) <= r.occupied(k - 1))) {
      return Invalid(name, "reachable: occupied cells must be ascending and inside the grid");
    }
    const double ir =
        static_cast<double>(r.occupied(k) / (uint64_t{r.bins_phi()} * r.bins_theta()));
    total += (ir + 1) * (ir + 1) - ir * ir;  // annulus area, up to a constant factor
    region_cumulative_.push_back(total);
  }
  return absl::OkStatus();
}

absl::Status Controller::InitWaypointGroups(std::string_view name) {
  const int n = model_.waypoint_groups_size();
  if (n == 0) return absl::OkStatus();
  if (robot_.system() != dynamics::System::kSecondOrder) {
    return Invalid(name, "waypoint_groups: only second-order models have them");
  }
  const double v = robot_.wheel_speed_max_mps();
  for (int i = 0; i < n; ++i) {
    const v1::WaypointGroup& g = model_.waypoint_groups(i);
    const bool finite = std::all_of(g.end_states().begin(), g.end_states().end(),
                                    [](float x) { return std::isfinite(x); });
    if (g.end_states_size() == 0 || g.end_states_size() % 5 != 0 || !finite ||
        !(std::abs(g.init_v_left_mps()) <= v) || !(std::abs(g.init_v_right_mps()) <= v)) {
      return Invalid(name, absl::StrFormat("waypoint_groups %d: want initial wheel speeds within "
                                           "+-%g m/s and a non-empty list of finite 5-value end "
                                           "states",
                                           i, v));
    }
  }
  group_grid_side_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
  group_grid_.assign(static_cast<size_t>(group_grid_side_) * group_grid_side_, {});
  for (int i = 0; i < n; ++i) {
    const v1::WaypointGroup& g = model_.waypoint_groups(i);
    group_grid_[GroupCell(g.init_v_left_mps(), g.init_v_right_mps())].push_back(i);
  }
  return absl::OkStatus();
}

size_t Controller::GroupCell(double v_left_mps, double v_right_mps) const {
  return static_cast<size_t>(GroupAxisCell(v_right_mps)) * group_grid_side_ +
         GroupAxisCell(v_left_mps);
}

int Controller::GroupAxisCell(double v_mps) const {
  const double v = robot_.wheel_speed_max_mps();
  const double c = std::floor((v_mps + v) / (2.0 * v) * group_grid_side_);
  // NaN goes to cell 0.
  return std::isnan(c) ? 0 : static_cast<int>(std::clamp(c, 0.0, group_grid_side_ - 1.0));
}

int Controller::NearestWaypointGroup(double v_left_mps, double v_right_mps) const {
  if (group_grid_side_ == 0) return -1;
  const double cell_mps = 2.0 * robot_.wheel_speed_max_mps() / group_grid_side_;
  const int cx = GroupAxisCell(v_left_mps), cy = GroupAxisCell(v_right_mps);
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  // Rings of cells around the query's cell; a group in ring k + 1 is at least k cells away.
  for (int k = 0; k <= group_grid_side_; ++k) {
    if (best >= 0 && best_d2 <= (k - 1) * cell_mps * (k - 1) * cell_mps) break;
    for (int y = cy - k; y <= cy + k; ++y) {
      for (int x = cx - k; x <= cx + k; ++x) {
        if (std::max(std::abs(x - cx), std::abs(y - cy)) != k) continue;
        if (x < 0 || y < 0 || x >= group_grid_side_ || y >= group_grid_side_) continue;
        for (int i : group_grid_[static_cast<size_t>(y) * group_grid_side_ + x]) {
          const v1::WaypointGroup& g = model_.waypoint_groups(i);
          const double dl = g.init_v_left_mps() - v_left_mps;
          const double dr = g.init_v_right_mps() - v_right_mps;
          const double d2 = dl * dl + dr * dr;
          if (d2 < best_d2 || (d2 == best_d2 && i < best)) {
            best_d2 = d2;
            best = i;
          }
        }
      }
    }
  }
  // Non-finite speeds: every distance is NaN; fall back to the first group.
  return best >= 0 ? best : 0;
}

absl::Status Controller::CheckRobot(const dynamics::Robot& robot) const {
  const auto mismatch = [](std::string_view field, double want, double got) {
    return absl::FailedPreconditionError(
        absl::StrFormat("controller model is for a different robot: %s is %g in the model, %g in "
                        "the robot",
                        field, want, got));
  };
  if (robot.system() != robot_.system()) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "controller model is for a %s robot, not %s", dynamics::SystemName(robot_.system()),
        dynamics::SystemName(robot.system())));
  }
  if (!Near(robot.track_width_m(), robot_.track_width_m())) {
    return mismatch("track_width_m", robot_.track_width_m(), robot.track_width_m());
  }
  if (!Near(robot.wheel_speed_max_mps(), robot_.wheel_speed_max_mps())) {
    return mismatch("wheel_speed_max_mps", robot_.wheel_speed_max_mps(),
                    robot.wheel_speed_max_mps());
  }
  if (!Near(robot.wheel_accel_max_mps2(), robot_.wheel_accel_max_mps2())) {
    return mismatch("wheel_accel_max_mps2", robot_.wheel_accel_max_mps2(),
                    robot.wheel_accel_max_mps2());
  }
  if (!Near(robot.step_s(), robot_.step_s())) {
    return mismatch("step_s", robot_.step_s(), robot.step_s());
  }
  if (robot.timing().min_steps != robot_.timing().min_steps ||
      robot.timing().max_steps != robot_.timing().max_steps) {
    return mismatch("min_steps/max_steps",
                    robot_.timing().min_steps * 1000.0 + robot_.timing().max_steps,
                    robot.timing().min_steps * 1000.0 + robot.timing().max_steps);
  }
  return absl::OkStatus();
}

void Controller::Features(const dynamics::State& from, const dynamics::State& waypoint,
                          std::span<double> f) const {
  const double dx = waypoint.x - from.x, dy = waypoint.y - from.y;
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  BodyFrameMove move;
  move.dx_m = c * dx + s * dy;
  move.dy_m = -s * dx + c * dy;
  move.dtheta_rad = waypoint.theta - from.theta;
  move.goal_v_left_mps = waypoint.v_left;
  move.goal_v_right_mps = waypoint.v_right;
  move.init_v_left_mps = from.v_left;
  move.init_v_right_mps = from.v_right;
  MoveFeatures(robot_.system(), move, f);
}

int Controller::OutOfRangeInput(const dynamics::State& from,
                                const dynamics::State& waypoint) const {
  double features[kMaxFeatures];
  float inputs[kMaxFeatures];
  Features(from, waypoint, features);
  return NormalizeInputs(features, inputs);
}

int Controller::NormalizeInputs(const double* features, float* inputs) const {
  int outside = -1;
  for (int i = 0; i < input_dim_; ++i) {
    // (value - offset) * scale is the normalised input: the trained range is [-1, 1].
    const double v = (features[i] - in_offset_[i]) * in_scale_[i];
    if (outside < 0 && !(std::abs(v) <= 1.0 + kRangeSlack)) outside = i;
    // NaN maps to 0 (the middle of the range) so the prediction stays in bounds.
    inputs[i] = std::isnan(v) ? 0.0f : static_cast<float>(std::clamp(v, -1.0, 1.0));
  }
  return outside;
}

Prediction Controller::Decode(const float* out) const {
  const auto phys = [&](int i) {
    const double v = static_cast<double>(out[i]);
    return (std::isnan(v) ? 0.0 : v) * out_scale_[i] + out_offset_[i];
  };
  Prediction p;
  p.control = robot_.ClampControl({phys(0), phys(1)});
  const double steps = std::round(phys(2) / robot_.step_s());
  p.steps = static_cast<int>(
      std::clamp(steps, static_cast<double>(min_steps_), static_cast<double>(max_steps_)));
  return p;
}

void Controller::ForwardNormalized(std::span<const float> inputs, std::span<float> outputs) const {
  Vec a = Eigen::Map<const Eigen::VectorXf>(inputs.data(), input_dim_);
  Vec next;
  for (const auto& layer : layers_) {
    next.noalias() = layer->weights * a;
    next += layer->bias;
    if (layer->tanh) next = next.array().tanh().matrix();
    a.swap(next);
  }
  std::copy_n(a.data(), 3, outputs.data());
}

Prediction Controller::Predict(const dynamics::State& from, const dynamics::State& waypoint) const {
  double features[7];
  float inputs[7];
  float outputs[3];
  Features(from, waypoint, features);
  const int outside = NormalizeInputs(features, inputs);
  ForwardNormalized({inputs, static_cast<size_t>(input_dim_)}, outputs);
  Prediction p = Decode(outputs);
  p.out_of_range_input = outside;
  return p;
}

bool Controller::PredictBatch(std::span<const dynamics::State> from,
                              std::span<const dynamics::State> waypoints,
                              std::span<Prediction> out) const {
  if (from.size() != waypoints.size() || from.size() != out.size()) return false;
  alignas(32) float buffers[2][kMaxLayerWidth * kBatchBlock];
  for (size_t start = 0; start < from.size(); start += kBatchBlock) {
    const int n = static_cast<int>(std::min<size_t>(kBatchBlock, from.size() - start));
    const int groups = (n + 7) / 8;
    float* a = buffers[0];
    float* next = buffers[1];
    int outside[kBatchBlock];
    for (int j = 0; j < 8 * groups; ++j) {
      double features[7] = {0, 0, 0, 0, 0, 0, 0};
      float inputs[7] = {0, 0, 0, 0, 0, 0, 0};
      if (j < n) {
        Features(from[start + j], waypoints[start + j], features);
        outside[j] = NormalizeInputs(features, inputs);
      }
      for (int k = 0; k < input_dim_; ++k) a[k * kBatchBlock + j] = inputs[k];
    }
    for (const auto& layer : layers_) {
      const int n_in = static_cast<int>(layer->weights.cols());
      const int n_out = static_cast<int>(layer->weights.rows());
#ifdef LCPLAN_LEARN_HAVE_AVX2_KERNEL
      const bool fused = use_avx2_;
      if (fused) {
        kAvx2Kernels[groups - 1](layer->weights_row_major.data(), layer->bias.data(), n_in, n_out,
                                 a, next, layer->tanh);
      } else {
        DenseBlockGeneric(layer->weights_row_major.data(), layer->bias.data(), n_in, n_out, a, next,
                          groups);
      }
#else
      const bool fused = false;
      DenseBlockGeneric(layer->weights_row_major.data(), layer->bias.data(), n_in, n_out, a, next,
                        groups);
#endif
      if (layer->tanh && !fused) {
        Eigen::Map<Eigen::ArrayXf> act(next, static_cast<Eigen::Index>(n_out) * kBatchBlock);
        act = act.tanh();
      }
      std::swap(a, next);
    }
    for (int j = 0; j < n; ++j) {
      const float o[3] = {a[j], a[kBatchBlock + j], a[2 * kBatchBlock + j]};
      out[start + j] = Decode(o);
      out[start + j].out_of_range_input = outside[j];
    }
  }
  return true;
}

void Controller::SampleGoalWheelSpeeds(std::mt19937_64& rng, double* v_left_mps,
                                       double* v_right_mps) const {
  if (velocity_total_ == 0) {
    *v_left_mps = 0.0;
    *v_right_mps = 0.0;
    return;
  }
  const v1::VelocityHistogram& h = model_.velocity_histogram();
  // The paper's bucket walk.
  double remaining = UniformUnit(rng) * static_cast<double>(velocity_total_);
  size_t bucket = 0;
  for (; bucket + 1 < velocity_counts_.size(); ++bucket) {
    remaining -= static_cast<double>(velocity_counts_[bucket]);
    if (remaining < 0.0) break;
  }
  // Never land in an empty bucket through rounding at the end of the walk.
  while (velocity_counts_[bucket] == 0 && bucket > 0) --bucket;
  const double width = (h.v_max_mps() - h.v_min_mps()) / h.bins();
  const size_t il = bucket / h.bins(), ir = bucket % h.bins();
  *v_left_mps = h.v_min_mps() + (static_cast<double>(il) + UniformUnit(rng)) * width;
  *v_right_mps = h.v_min_mps() + (static_cast<double>(ir) + UniformUnit(rng)) * width;
}

dynamics::State Controller::SampleWaypoint(const dynamics::State& from,
                                           std::mt19937_64& rng) const {
  if (group_grid_side_ > 0) return SampleGroupWaypoint(from, rng);
  const v1::ReachableRegion& r = model_.reachable();
  const double u = UniformUnit(rng) * region_cumulative_.back();
  const size_t k =
      std::min<size_t>(std::upper_bound(region_cumulative_.begin(), region_cumulative_.end(), u) -
                           region_cumulative_.begin(),
                       region_cumulative_.size() - 1);
  const uint32_t cell = r.occupied(static_cast<int>(k));
  const uint32_t it = cell % r.bins_theta();
  const uint32_t ip = (cell / r.bins_theta()) % r.bins_phi();
  const uint32_t ir = cell / (r.bins_theta() * r.bins_phi());
  const double dr = r.r_max_m() / r.bins_r();
  const double r_lo = ir * dr, r_hi = (ir + 1) * dr;
  const double radius = std::sqrt(r_lo * r_lo + UniformUnit(rng) * (r_hi * r_hi - r_lo * r_lo));
  const double phi = -kPi + (ip + UniformUnit(rng)) * (2.0 * kPi / r.bins_phi());
  const double dtheta = -kPi + (it + UniformUnit(rng)) * (2.0 * kPi / r.bins_theta());
  dynamics::State w;
  const double heading = from.theta + phi;
  w.x = from.x + radius * std::cos(heading);
  w.y = from.y + radius * std::sin(heading);
  w.theta = dynamics::WrapAngle(from.theta + dtheta);
  SampleGoalWheelSpeeds(rng, &w.v_left, &w.v_right);
  return w;
}

dynamics::State Controller::NearestReachable(const dynamics::State& from,
                                             const dynamics::State& target) const {
  if (group_grid_side_ == 0) return target;
  const v1::WaypointGroup& g =
      model_.waypoint_groups(NearestWaypointGroup(from.v_left, from.v_right));
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  // The target in from's body frame.
  const double dx = target.x - from.x, dy = target.y - from.y;
  const double tx = c * dx + s * dy, ty = -s * dx + c * dy;
  const double tt = dynamics::WrapAngle(target.theta - from.theta);
  const double inv_e = 1.0 / std::max(model_.datagen().epsilon_e_m(), 1e-6);
  const double inv_r = 1.0 / std::max(model_.datagen().epsilon_r_rad(), 1e-6);
  const float* e = g.end_states().data();
  const int count = g.end_states_size() / 5;
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const float* q = e + 5 * k;
    const double qx = q[0] - tx, qy = q[1] - ty;
    const double cost =
        std::sqrt(qx * qx + qy * qy) * inv_e + std::abs(dynamics::WrapAngle(q[2] - tt)) * inv_r;
    if (cost < best_cost) {
      best_cost = cost;
      best = k;
    }
  }
  return FromBody(from, e + 5 * best);
}

dynamics::State Controller::FromBody(const dynamics::State& from, const float* e) {
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  dynamics::State w;
  w.x = from.x + c * e[0] - s * e[1];
  w.y = from.y + s * e[0] + c * e[1];
  w.theta = dynamics::WrapAngle(from.theta + e[2]);
  w.v_left = e[3];
  w.v_right = e[4];
  return w;
}

dynamics::State Controller::SampleGroupWaypoint(const dynamics::State& from,
                                                std::mt19937_64& rng) const {
  const v1::WaypointGroup& g =
      model_.waypoint_groups(NearestWaypointGroup(from.v_left, from.v_right));
  const int count = g.end_states_size() / 5;
  const int k = std::min(count - 1, static_cast<int>(UniformUnit(rng) * count));
  return FromBody(from, g.end_states().data() + 5 * k);
}

}  // namespace lcplan::learn
