// Robot files: the shipped ones describe exactly the robots of core/dynamics' defaults and of the
// committed models (so training from them reproduces the datasets bit for bit), JSON works as
// well as YAML, every malformed file is refused naming the file and the key, and a dataset is
// checked against the robot it is trained for.
#include "lcplan/train/robot_file.h"

#include <string>

#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "lcplan/learn/controller.h"
#include "lcplan/train/datagen.h"

namespace lcplan::train {
namespace {

using ::google::protobuf::util::MessageDifferencer;
using ::testing::HasSubstr;

std::string RobotPath(const std::string& name) {
  return std::string(LCPLAN_SOURCE_DIR) + "/robots/" + name + ".yaml";
}

dynamics::Robot DefaultRobot(dynamics::System system) {
  return system == dynamics::System::kFirstOrder ? dynamics::Robot(dynamics::FirstOrderParams{})
                                                 : dynamics::Robot(dynamics::SecondOrderParams{});
}

class ShippedRobotTest : public ::testing::TestWithParam<dynamics::System> {};

TEST_P(ShippedRobotTest, FileEqualsTheDefaultsAndTheCommittedModelExactly) {
  const std::string name(dynamics::SystemName(GetParam()));
  absl::StatusOr<RobotDescription> d = LoadRobotFile(RobotPath(name));
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->name, name);
  EXPECT_EQ(d->footprint_radius_m, 0.3);
  // Every parameter bit for bit (MessageDifferencer compares doubles exactly).
  const v1::RobotParameters from_file = learn::RobotToProto(d->robot);
  EXPECT_TRUE(MessageDifferencer::Equals(from_file, learn::RobotToProto(DefaultRobot(GetParam()))))
      << from_file.DebugString();
  absl::StatusOr<std::shared_ptr<const learn::Controller>> model =
      learn::Controller::Load(std::string(LCPLAN_SOURCE_DIR) + "/models/" + name + ".lcm");
  ASSERT_TRUE(model.ok()) << model.status();
  // The committed model records the whole robot file: dynamics, footprint and name.
  EXPECT_TRUE(MessageDifferencer::Equals(ToProto(*d), (*model)->model().robot()))
      << (*model)->model().robot().DebugString();
  EXPECT_EQ((*model)->footprint_radius_m(), d->footprint_radius_m);
  // --robot FILE and --system NAME give the same dataset robot record.
  EXPECT_TRUE(
      MessageDifferencer::Equals(ToProto(*d), ToProto(DefaultRobotDescription(GetParam()))));
}

TEST_P(ShippedRobotTest, DatagenFromTheFileIsIdenticalToDatagenFromTheDefaults) {
  const std::string name(dynamics::SystemName(GetParam()));
  absl::StatusOr<RobotDescription> d = LoadRobotFile(RobotPath(name));
  ASSERT_TRUE(d.ok()) << d.status();
  DatagenOptions o;
  o.controls = 30000;
  o.origins = 4;
  o.probes = 200;
  o.seed = 7;
  absl::StatusOr<v1::ControlDataset> a = GenerateDataset(d->robot, o);
  absl::StatusOr<v1::ControlDataset> b = GenerateDataset(DefaultRobot(GetParam()), o);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_GT(a->steps_size(), 100);
  for (v1::ControlDataset* x : {&*a, &*b}) {  // wall-clock facts of the run, not the data
    x->mutable_info()->clear_elapsed_s();
    x->mutable_info()->clear_threads();
  }
  EXPECT_EQ(a->SerializeAsString(), b->SerializeAsString());
}

INSTANTIATE_TEST_SUITE_P(Robots, ShippedRobotTest,
                         ::testing::Values(dynamics::System::kFirstOrder,
                                           dynamics::System::kSecondOrder),
                         [](const auto& info) {
                           return std::string(dynamics::SystemName(info.param));
                         });

constexpr char kWide[] = R"(
# a faster robot on a narrower track
name: wide-1.0
system: second_order
track_width_m: 0.4
wheel_speed_max_mps: 1.0
wheel_accel_max_mps2: 0.5
step_s: 0.05
min_steps: 4
max_steps: 40
footprint_radius_m: 0.25
)";

TEST(RobotFileTest, ParsesEveryField) {
  absl::StatusOr<RobotDescription> d = ParseRobotFile(kWide, "wide.yaml");
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->name, "wide-1.0");
  EXPECT_EQ(d->robot.system(), dynamics::System::kSecondOrder);
  EXPECT_EQ(d->robot.track_width_m(), 0.4);
  EXPECT_EQ(d->robot.wheel_speed_max_mps(), 1.0);
  EXPECT_EQ(d->robot.wheel_accel_max_mps2(), 0.5);
  EXPECT_EQ(d->robot.step_s(), 0.05);
  EXPECT_EQ(d->robot.timing().min_steps, 4);
  EXPECT_EQ(d->robot.timing().max_steps, 40);
  EXPECT_EQ(d->footprint_radius_m, 0.25);
  const v1::RobotParameters p = ToProto(*d);
  EXPECT_EQ(p.footprint_radius_m(), 0.25);
  EXPECT_EQ(p.name(), "wide-1.0");
  // The datagen's eps_V default is a quarter of this robot's wheel-speed range.
  EXPECT_DOUBLE_EQ(EffectiveEpsilon(d->robot, DatagenOptions{}).v_mps, 0.5);
}

TEST(RobotFileTest, JsonIsAcceptedToo) {
  absl::StatusOr<RobotDescription> d = ParseRobotFile(
      R"({"name": "j", "system": "first_order", "track_width_m": 0.4, "wheel_speed_max_mps": 1.0,
          "step_s": 0.1, "min_steps": 5, "max_steps": 50, "footprint_radius_m": 0.3})",
      "j.json");
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->robot.system(), dynamics::System::kFirstOrder);
  EXPECT_EQ(d->robot.track_width_m(), 0.4);
}

struct BadRow {
  const char* name;
  std::string text;
  const char* message_part;
};

std::string WideWith(const std::string& from, const std::string& to) {
  std::string s = kWide;
  const size_t at = s.find(from);
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

class BadRobotFileTest : public ::testing::TestWithParam<BadRow> {};

TEST_P(BadRobotFileTest, IsRefusedNamingTheFileAndTheKey) {
  absl::StatusOr<RobotDescription> d = ParseRobotFile(GetParam().text, "bad.yaml");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(d.status().message()), HasSubstr("bad.yaml: "));
  EXPECT_THAT(std::string(d.status().message()), HasSubstr(GetParam().message_part));
}

INSTANTIATE_TEST_SUITE_P(
    Rows, BadRobotFileTest,
    ::testing::Values(
        BadRow{"missing", WideWith("track_width_m: 0.4\n", ""), "track_width_m: missing"},
        BadRow{"typo", WideWith("track_width_m", "track_widht_m"), "track_widht_m: unknown key"},
        BadRow{"accel_on_first_order", WideWith("second_order", "first_order"),
               "wheel_accel_max_mps2: unknown key for a first_order robot"},
        BadRow{"negative", WideWith("0.4", "-0.4"), "track_width_m: must be a finite number > 0"},
        BadRow{"nan", WideWith("0.4", ".nan"), "track_width_m: must be a finite number > 0"},
        BadRow{"not_a_number", WideWith("0.4", "fast"), "track_width_m: 'fast' is not a number"},
        BadRow{"fractional_steps", WideWith("min_steps: 4", "min_steps: 4.5"),
               "min_steps: '4.5' is not a whole number"},
        BadRow{"range", WideWith("max_steps: 40", "max_steps: 3"), "max_steps: must be in"},
        BadRow{"zero_steps", WideWith("min_steps: 4", "min_steps: 0"), "min_steps: must be in"},
        BadRow{"system", WideWith("system: second_order", "system: third_order"),
               "system: must be first_order or second_order"},
        BadRow{"name", WideWith("wide-1.0", "wide robot/1"), "name: must be"},
        BadRow{"list_value", WideWith("0.4", "[0.4, 0.5]"), "track_width_m: must be a single"},
        BadRow{"syntax", "name: x\nsystem: [first_order\n", "line "},
        BadRow{"not_a_mapping", "- 1\n- 2\n", "must be a mapping"}, BadRow{"empty", "", "mapping"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RobotFileTest, MissingFileIsNotFound) {
  absl::StatusOr<RobotDescription> d = LoadRobotFile("/nonexistent/robot.yaml");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(d.status().message()), HasSubstr("/nonexistent/robot.yaml"));
}

TEST(RobotFileTest, DatasetMustMatchTheRobotItIsTrainedFor) {
  absl::StatusOr<RobotDescription> wide = ParseRobotFile(kWide, "wide.yaml");
  ASSERT_TRUE(wide.ok());
  v1::ControlDataset data;
  *data.mutable_robot() = ToProto(*wide);
  EXPECT_TRUE(AdoptDatasetRobot(*wide, "d.lcd", &data).ok());

  v1::ControlDataset other = data;
  other.mutable_robot()->set_track_width_m(0.6);
  absl::Status s = AdoptDatasetRobot(*wide, "d.lcd", &other);
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("d.lcd: generated for a robot with track_width_m"));

  other = data;
  other.mutable_robot()->set_footprint_radius_m(0.3);
  EXPECT_THAT(std::string(AdoptDatasetRobot(*wide, "d.lcd", &other).message()),
              HasSubstr("footprint_radius_m"));

  // A dataset written before datasets recorded footprint and name gets them from the file.
  v1::ControlDataset legacy;
  *legacy.mutable_robot() = learn::RobotToProto(wide->robot);
  ASSERT_TRUE(AdoptDatasetRobot(*wide, "old.lcd", &legacy).ok());
  EXPECT_EQ(legacy.robot().footprint_radius_m(), 0.25);
  EXPECT_EQ(legacy.robot().name(), "wide-1.0");
}

}  // namespace
}  // namespace lcplan::train
