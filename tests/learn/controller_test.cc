// Loading (every failure names the file), prediction contract, sampling, thread-safety.
#include "lcplan/learn/controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <random>
#include <thread>

#include <unistd.h>

#include "lcplan/artifact/artifact.h"
#include "lcplan/learn/random.h"
#include "tests/train/test_models.h"

// Counts heap allocations (the whole test binary's operator new is replaced).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace lcplan::learn {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("lcplan_learn_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

class LearnControllerTest : public ::testing::TestWithParam<bool> {
 protected:
  static void SetUpTestSuite() {
    models_[0] = new v1::ControllerModel(train::TestModel(false));
    models_[1] = new v1::ControllerModel(train::TestModel(true));
  }
  static void TearDownTestSuite() {
    delete models_[0];
    delete models_[1];
  }
  const v1::ControllerModel& model() const { return *models_[GetParam() ? 1 : 0]; }
  std::shared_ptr<const Controller> Controller_() const {
    return *Controller::FromProto(model(), "test");
  }
  static v1::ControllerModel* models_[2];
};
v1::ControllerModel* LearnControllerTest::models_[2];

TEST_P(LearnControllerTest, LoadsWhatWasWritten) {
  const std::string path = TempPath("ok.lcm");
  ASSERT_TRUE(artifact::WriteArtifact(path, model()).ok());
  auto c = Controller::Load(path);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ((*c)->input_dim(), GetParam() ? 7 : 3);
  EXPECT_EQ((*c)->min_steps(), 5);
  EXPECT_EQ((*c)->max_steps(), 50);
  EXPECT_DOUBLE_EQ((*c)->t_min_s(), 0.5);
  EXPECT_DOUBLE_EQ((*c)->t_max_s(), 5.0);
  EXPECT_EQ((*c)->parameter_count(), GetParam() ? 7 * 64 + 64 + 64 * 32 + 32 + 32 * 3 + 3
                                                : 3 * 64 + 64 + 64 * 16 + 16 + 16 * 3 + 3);
  EXPECT_GT((*c)->training().train_examples(), 0u);
  EXPECT_TRUE((*c)->CheckRobot(train::TestRobot(GetParam())).ok());
  std::filesystem::remove(path);
}

TEST_P(LearnControllerTest, FileErrorsNameTheFile) {
  const std::string path = TempPath("bad.lcm");
  ASSERT_TRUE(artifact::WriteArtifact(path, model()).ok());
  const std::string good = ReadBytes(path);
  // Truncated.
  WriteBytes(path, good.substr(0, good.size() / 2));
  auto c = Controller::Load(path);
  EXPECT_EQ(c.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(c.status().message().find(path), std::string::npos) << c.status();
  // Bad checksum: one payload byte flipped.
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x20);
  WriteBytes(path, flipped);
  c = Controller::Load(path);
  EXPECT_EQ(c.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(c.status().message().find(path), std::string::npos) << c.status();
  // Wrong version.
  v1::ArtifactEnvelope env;
  ASSERT_TRUE(env.ParseFromString(good));
  env.set_format_version(artifact::kFormatVersion + 1);
  WriteBytes(path, env.SerializeAsString());
  c = Controller::Load(path);
  EXPECT_EQ(c.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(c.status().message().find(path), std::string::npos) << c.status();
  // Missing.
  std::filesystem::remove(path);
  EXPECT_EQ(Controller::Load(path).status().code(), absl::StatusCode::kNotFound);
}

TEST_P(LearnControllerTest, InvalidContentIsRejectedWithTheField) {
  const std::string path = TempPath("content.lcm");
  const auto load = [&](const v1::ControllerModel& m) {
    EXPECT_TRUE(artifact::WriteArtifact(path, m).ok());
    return Controller::Load(path).status();
  };
  v1::ControllerModel nan = model();
  nan.mutable_layers(1)->set_weights(3, std::numeric_limits<double>::quiet_NaN());
  absl::Status s = load(nan);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(s.message().find(path), std::string::npos) << s;
  EXPECT_NE(s.message().find("layer 1"), std::string::npos) << s;

  v1::ControllerModel shape = model();
  shape.mutable_layers(1)->set_inputs(shape.layers(1).inputs() + 1);
  s = load(shape);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("inputs"), std::string::npos) << s;

  v1::ControllerModel short_weights = model();
  short_weights.mutable_layers(0)->mutable_weights()->RemoveLast();
  EXPECT_EQ(load(short_weights).code(), absl::StatusCode::kDataLoss);

  v1::ControllerModel last = model();
  last.mutable_layers()->RemoveLast();
  EXPECT_EQ(load(last).code(), absl::StatusCode::kDataLoss);

  v1::ControllerModel duration = model();
  duration.set_t_max_s(5.05);
  EXPECT_EQ(load(duration).code(), absl::StatusCode::kDataLoss);

  v1::ControllerModel range = model();
  range.set_input_max(0, range.input_min(0));
  EXPECT_EQ(load(range).code(), absl::StatusCode::kDataLoss);
  std::filesystem::remove(path);
}

TEST_P(LearnControllerTest, PredictionsStayInBoundsAndWholeSteps) {
  auto c = Controller_();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  const double m = c->robot().control_max();
  for (int i = 0; i < 2000; ++i) {
    dynamics::State from{u(rng), u(rng), dynamics::WrapAngle(u(rng)), u(rng) / 50, u(rng) / 50};
    dynamics::State to{from.x + u(rng) / (i % 2 ? 1 : 10), from.y + u(rng) / 10, u(rng), 0.5, -0.5};
    if (i == 7) to.x = std::numeric_limits<double>::quiet_NaN();
    const Prediction p = c->Predict(from, to);
    EXPECT_LE(std::abs(p.control.left), m);
    EXPECT_LE(std::abs(p.control.right), m);
    EXPECT_GE(p.steps, c->min_steps());
    EXPECT_LE(p.steps, c->max_steps());
  }
}

// OutOfRangeInput names the first input outside the model's input_min/input_max: inside for a
// waypoint SampleWaypoint drew, delta_r for one further than the dataset reached, a wheel speed
// beyond the dataset's for a model whose range is narrower than the robot's speeds, NaN too.
TEST_P(LearnControllerTest, OutOfRangeInputNamesTheFirstInputOutsideTheTrainingRange) {
  auto c = Controller_();
  std::mt19937_64 rng(3);
  const dynamics::State from{5.0, -2.0, 0.4, 0.0, 0.0};
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(c->OutOfRangeInput(from, c->SampleWaypoint(from, rng)), -1) << "sample " << i;
  }
  dynamics::State far = from;
  far.x += 2.0 * c->reach_m();
  EXPECT_EQ(c->OutOfRangeInput(from, far), 0) << "delta_r_m is input 0";
  dynamics::State nan = from;
  nan.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_GE(c->OutOfRangeInput(from, nan), 0);
  if (!GetParam()) return;  // wheel speeds: second order
  v1::ControllerModel narrow = model();
  const int v_init_left = 5;
  ASSERT_EQ(narrow.input_names(v_init_left), "v_init_left_mps");
  narrow.set_input_min(v_init_left, -0.1);
  narrow.set_input_max(v_init_left, 0.1);
  auto slow = *Controller::FromProto(narrow, "narrow");
  dynamics::State moving = from;
  const dynamics::State waypoint = c->SampleWaypoint(from, rng);
  EXPECT_EQ(slow->OutOfRangeInput(moving, waypoint), -1) << "at rest: inside";
  moving.v_left = 0.3;
  EXPECT_EQ(slow->OutOfRangeInput(moving, waypoint), v_init_left) << "0.3 m/s, trained on 0.1";
  moving.v_left = 0.05;
  EXPECT_EQ(slow->OutOfRangeInput(moving, waypoint), -1);
}

TEST_P(LearnControllerTest, BatchEqualsSingleAndIsFrameInvariant) {
  auto c = Controller_();
  std::mt19937_64 rng(2);
  std::vector<dynamics::State> from, to;
  for (int i = 0; i < 300; ++i) {
    const dynamics::State f{UniformIn(rng, -5, 5), UniformIn(rng, -5, 5), UniformIn(rng, -3, 3),
                            GetParam() ? UniformIn(rng, -0.7, 0.7) : 0.0,
                            GetParam() ? UniformIn(rng, -0.7, 0.7) : 0.0};
    from.push_back(f);
    to.push_back(c->SampleWaypoint(f, rng));
  }
  std::vector<Prediction> out(from.size());
  ASSERT_TRUE(c->PredictBatch(from, to, out));
  int same_steps = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    const Prediction p = c->Predict(from[i], to[i]);
    EXPECT_NEAR(out[i].control.left, p.control.left, 1e-5);
    EXPECT_NEAR(out[i].control.right, p.control.right, 1e-5);
    EXPECT_LE(std::abs(out[i].steps - p.steps), 1);
    // The same relative problem elsewhere in the world gives the same control.
    dynamics::State f2 = from[i], t2 = to[i];
    const double dx = 17.0, dy = -4.0, rot = 1.1;
    const auto move = [&](dynamics::State& s) {
      const double x = std::cos(rot) * s.x - std::sin(rot) * s.y + dx;
      const double y = std::sin(rot) * s.x + std::cos(rot) * s.y + dy;
      s.x = x;
      s.y = y;
      s.theta = dynamics::WrapAngle(s.theta + rot);
    };
    move(f2);
    move(t2);
    const Prediction q = c->Predict(f2, t2);
    EXPECT_NEAR(q.control.left, p.control.left, 1e-3);
    EXPECT_NEAR(q.control.right, p.control.right, 1e-3);
    same_steps += q.steps == p.steps;
  }
  EXPECT_GE(same_steps, 290);
  std::vector<Prediction> wrong(3);
  EXPECT_FALSE(c->PredictBatch(from, to, wrong));
}

TEST_P(LearnControllerTest, PredictionDoesNotAllocate) {
  auto c = Controller_();
  std::vector<dynamics::State> from(300), to(300);
  std::vector<Prediction> out(300);
  std::mt19937_64 rng(8);
  for (size_t i = 0; i < from.size(); ++i) to[i] = c->SampleWaypoint(from[i], rng);
  const long before = g_allocations.load();
  long sum = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    sum += c->Predict(from[i], to[i]).steps;
    sum += c->SampleWaypoint(from[i], rng).x > 0;
  }
  c->PredictBatch(from, to, out);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(sum, 0);
}

TEST_P(LearnControllerTest, ConcurrentPredictionsAgree) {
  auto c = Controller_();
  std::vector<dynamics::State> from(512), to(512);
  std::mt19937_64 rng(3);
  for (size_t i = 0; i < from.size(); ++i) {
    from[i].theta = UniformIn(rng, -3, 3);
    to[i] = c->SampleWaypoint(from[i], rng);
  }
  // Reference results from one thread: single calls, and the batch (which must not depend on
  // the batch size or position either).
  std::vector<Prediction> want_single, want_batch(from.size());
  for (size_t i = 0; i < from.size(); ++i) want_single.push_back(c->Predict(from[i], to[i]));
  c->PredictBatch(from, to, want_batch);
  const auto same = [](const Prediction& a, const Prediction& b) {
    return a.steps == b.steps && a.control.left == b.control.left &&
           a.control.right == b.control.right;
  };
  std::vector<std::thread> threads;
  std::vector<int> bad(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep) {
        for (size_t i = 0; i < from.size(); ++i) {
          std::vector<Prediction> one(1);
          c->PredictBatch({&from[i], 1}, {&to[i], 1}, one);
          bad[t] +=
              !same(c->Predict(from[i], to[i]), want_single[i]) || !same(one[0], want_batch[i]);
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int b : bad) EXPECT_EQ(b, 0);
}

TEST_P(LearnControllerTest, WaypointsLieInTheReachableRegionDeterministically) {
  auto c = Controller_();
  std::mt19937_64 a(5), b(5);
  const dynamics::State from{3.0, -2.0, 0.7, 0.1, 0.2};
  const v1::VelocityHistogram& h = c->model().velocity_histogram();
  for (int i = 0; i < 3000; ++i) {
    const dynamics::State w = c->SampleWaypoint(from, a);
    const dynamics::State w2 = c->SampleWaypoint(from, b);
    EXPECT_EQ(w.x, w2.x);
    EXPECT_EQ(w.v_left, w2.v_left);
    EXPECT_LE(std::hypot(w.x - from.x, w.y - from.y), c->reach_m() + 1e-9);
    if (GetParam()) {
      const double width = (h.v_max_mps() - h.v_min_mps()) / h.bins();
      const int il = static_cast<int>((w.v_left - h.v_min_mps()) / width);
      const int ir = static_cast<int>((w.v_right - h.v_min_mps()) / width);
      ASSERT_GE(il, 0);
      ASSERT_LT(il, static_cast<int>(h.bins()));
      ASSERT_GE(ir, 0);
      ASSERT_LT(ir, static_cast<int>(h.bins()));
      EXPECT_GT(h.counts(il * static_cast<int>(h.bins()) + ir), 0u);
    } else {
      EXPECT_EQ(w.v_left, 0.0);
    }
  }
}

// Second order: the model carries the dataset's end states per initial wheel-speed pair; every
// sampled waypoint is one of the nearest group's end states, mapped to the world frame.
TEST_P(LearnControllerTest, SecondOrderWaypointsComeFromTheNearestSpeedGroup) {
  auto c = Controller_();
  if (!GetParam()) {
    EXPECT_EQ(c->model().waypoint_groups_size(), 0);
    EXPECT_EQ(c->NearestWaypointGroup(0.1, 0.2), -1);
    return;
  }
  const auto& groups = c->model().waypoint_groups();
  ASSERT_EQ(groups.size(), 16);  // TestDataset's origins
  std::mt19937_64 rng(9);
  for (int i = 0; i < 500; ++i) {
    const dynamics::State from{UniformIn(rng, -5, 5), UniformIn(rng, -5, 5), UniformIn(rng, -3, 3),
                               UniformIn(rng, -0.7, 0.7), UniformIn(rng, -0.7, 0.7)};
    // Nearest group by brute force.
    int best = 0;
    for (int g = 1; g < groups.size(); ++g) {
      const auto d2 = [&](int k) {
        return std::pow(groups[k].init_v_left_mps() - from.v_left, 2) +
               std::pow(groups[k].init_v_right_mps() - from.v_right, 2);
      };
      if (d2(g) < d2(best)) best = g;
    }
    ASSERT_EQ(c->NearestWaypointGroup(from.v_left, from.v_right), best) << "state " << i;
    const dynamics::State w = c->SampleWaypoint(from, rng);
    // Back to the body frame: one of the group's end states.
    const double dx = w.x - from.x, dy = w.y - from.y;
    const double bx = std::cos(from.theta) * dx + std::sin(from.theta) * dy;
    const double by = -std::sin(from.theta) * dx + std::cos(from.theta) * dy;
    const auto& e = groups[best].end_states();
    bool found = false;
    for (int k = 0; k + 4 < e.size() && !found; k += 5) {
      found = std::abs(e[k] - bx) < 1e-5 && std::abs(e[k + 1] - by) < 1e-5 &&
              std::abs(dynamics::WrapAngle(e[k + 2] - (w.theta - from.theta))) < 1e-5 &&
              e[k + 3] == static_cast<float>(w.v_left) && e[k + 4] == static_cast<float>(w.v_right);
    }
    ASSERT_TRUE(found) << "state " << i;
  }
}

TEST_P(LearnControllerTest, BadWaypointGroupsAreRejected) {
  const std::string path = TempPath("groups.lcm");
  const auto load = [&](const v1::ControllerModel& m) {
    EXPECT_TRUE(artifact::WriteArtifact(path, m).ok());
    return Controller::Load(path).status();
  };
  v1::ControllerModel m = model();
  if (!GetParam()) {
    v1::WaypointGroup* g = m.add_waypoint_groups();
    for (int k = 0; k < 5; ++k) g->add_end_states(0.f);
  } else {
    m.mutable_waypoint_groups(3)->set_end_states(7, std::numeric_limits<float>::quiet_NaN());
  }
  absl::Status s = load(m);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << s;
  EXPECT_NE(s.message().find("waypoint_groups"), std::string::npos) << s;
  if (GetParam()) {
    v1::ControllerModel odd = model();
    odd.mutable_waypoint_groups(0)->add_end_states(0.f);
    EXPECT_EQ(load(odd).code(), absl::StatusCode::kDataLoss);
    v1::ControllerModel fast = model();
    fast.mutable_waypoint_groups(0)->set_init_v_left_mps(0.8);
    EXPECT_EQ(load(fast).code(), absl::StatusCode::kDataLoss);
  }
  std::filesystem::remove(path);
}

TEST_P(LearnControllerTest, RejectsAnotherRobot) {
  auto c = Controller_();
  dynamics::FirstOrderParams fo;
  fo.track_width_m = 0.5;
  dynamics::SecondOrderParams so;
  so.wheel_accel_max_mps2 = 0.3;
  const dynamics::Robot other = GetParam() ? dynamics::Robot(so) : dynamics::Robot(fo);
  EXPECT_EQ(c->CheckRobot(other).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(c->CheckRobot(train::TestRobot(!GetParam())).code(),
            absl::StatusCode::kFailedPrecondition);
}

INSTANTIATE_TEST_SUITE_P(Systems, LearnControllerTest, ::testing::Bool());

}  // namespace
}  // namespace lcplan::learn
