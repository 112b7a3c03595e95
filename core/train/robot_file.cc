#include "lcplan/train/robot_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "lcplan/learn/controller.h"

namespace lcplan::train {
namespace {

constexpr int kMaxSteps = 100000;

absl::Status Bad(std::string_view source, std::string_view key, std::string_view what) {
  return absl::InvalidArgumentError(absl::StrFormat("%s: %s: %s", source, key, what));
}

// Reads the scalar `key` of `root` as T; errors name the key.
template <typename T>
absl::StatusOr<T> Get(const YAML::Node& root, const char* key, std::string_view source) {
  const YAML::Node node = root[key];
  if (!node.IsDefined() || node.IsNull()) return Bad(source, key, "missing");
  if (!node.IsScalar()) return Bad(source, key, "must be a single value");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return Bad(source, key,
               absl::StrFormat("'%s' is not %s", node.Scalar(),
                               std::is_same_v<T, std::string> ? "a string"
                               : std::is_integral_v<T>        ? "a whole number"
                                                              : "a number"));
  }
}

absl::StatusOr<double> Positive(const YAML::Node& root, const char* key, std::string_view source) {
  absl::StatusOr<double> v = Get<double>(root, key, source);
  if (v.ok() && !(std::isfinite(*v) && *v > 0.0)) {
    return Bad(source, key, absl::StrFormat("must be a finite number > 0, got %g", *v));
  }
  return v;
}

absl::Status CheckKeys(const YAML::Node& root, dynamics::System system, std::string_view source) {
  std::set<std::string> known = {"name",   "system",    "track_width_m", "wheel_speed_max_mps",
                                 "step_s", "min_steps", "max_steps",     "footprint_radius_m"};
  if (system == dynamics::System::kSecondOrder) known.insert("wheel_accel_max_mps2");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (known.count(key) == 0) {
      return Bad(source, key,
                 absl::StrFormat("unknown key for a %s robot (known: %s)",
                                 dynamics::SystemName(system), absl::StrJoin(known, ", ")));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckName(const std::string& name, std::string_view source) {
  const bool ok = !name.empty() && name.size() <= 64 &&
                  name.find_first_not_of(
                      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                      "0123456789_.-") == std::string::npos;
  return ok ? absl::OkStatus()
            : Bad(source, "name", "must be 1 to 64 of the characters A-Z a-z 0-9 _ . -");
}

absl::StatusOr<dynamics::TimingParams> Timing(const YAML::Node& root, std::string_view source) {
  absl::StatusOr<double> step = Positive(root, "step_s", source);
  if (!step.ok()) return step.status();
  absl::StatusOr<long long> lo = Get<long long>(root, "min_steps", source);
  if (!lo.ok()) return lo.status();
  absl::StatusOr<long long> hi = Get<long long>(root, "max_steps", source);
  if (!hi.ok()) return hi.status();
  if (*lo < 1 || *lo > kMaxSteps) {
    return Bad(source, "min_steps", absl::StrFormat("must be in 1..%d, got %d", kMaxSteps, *lo));
  }
  if (*hi < *lo || *hi > kMaxSteps) {
    return Bad(source, "max_steps",
               absl::StrFormat("must be in min_steps..%d (%d..%d), got %d", kMaxSteps, *lo,
                               kMaxSteps, *hi));
  }
  return dynamics::TimingParams{*step, static_cast<int>(*lo), static_cast<int>(*hi)};
}

absl::StatusOr<RobotDescription> FromNode(const YAML::Node& root, std::string_view source) {
  if (!root.IsMap()) return Bad(source, "(top level)", "must be a mapping of key: value");
  RobotDescription d;
  absl::StatusOr<std::string> name = Get<std::string>(root, "name", source);
  if (!name.ok()) return name.status();
  if (absl::Status s = CheckName(*name, source); !s.ok()) return s;
  d.name = *name;
  absl::StatusOr<std::string> system_name = Get<std::string>(root, "system", source);
  if (!system_name.ok()) return system_name.status();
  dynamics::System system;
  if (!dynamics::ParseSystem(*system_name, &system)) {
    return Bad(source, "system",
               absl::StrFormat("must be first_order or second_order, not '%s'", *system_name));
  }
  if (absl::Status s = CheckKeys(root, system, source); !s.ok()) return s;
  absl::StatusOr<double> track = Positive(root, "track_width_m", source);
  if (!track.ok()) return track.status();
  absl::StatusOr<double> speed = Positive(root, "wheel_speed_max_mps", source);
  if (!speed.ok()) return speed.status();
  absl::StatusOr<dynamics::TimingParams> timing = Timing(root, source);
  if (!timing.ok()) return timing.status();
  absl::StatusOr<double> radius = Positive(root, "footprint_radius_m", source);
  if (!radius.ok()) return radius.status();
  d.footprint_radius_m = *radius;
  if (system == dynamics::System::kFirstOrder) {
    d.robot = dynamics::Robot(dynamics::FirstOrderParams{*track, *speed, *timing});
    return d;
  }
  absl::StatusOr<double> accel = Positive(root, "wheel_accel_max_mps2", source);
  if (!accel.ok()) return accel.status();
  d.robot = dynamics::Robot(dynamics::SecondOrderParams{*track, *speed, *accel, *timing});
  return d;
}

}  // namespace

absl::StatusOr<RobotDescription> ParseRobotFile(std::string_view text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: line %d, column %d: %s", source,
                                                      e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  try {
    return FromNode(root, source);
  } catch (const YAML::Exception& e) {  // e.g. a key that is itself a mapping
    return absl::InvalidArgumentError(absl::StrFormat("%s: line %d, column %d: %s", source,
                                                      e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

absl::StatusOr<RobotDescription> LoadRobotFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrFormat("%s: cannot read the robot file", path));
  std::stringstream text;
  text << in.rdbuf();
  return ParseRobotFile(text.str(), path);
}

RobotDescription DefaultRobotDescription(dynamics::System system) {
  RobotDescription d;
  d.name = std::string(dynamics::SystemName(system));
  d.robot = system == dynamics::System::kFirstOrder
                ? dynamics::Robot(dynamics::FirstOrderParams{})
                : dynamics::Robot(dynamics::SecondOrderParams{});
  d.footprint_radius_m = learn::kLegacyFootprintRadiusM;
  return d;
}

v1::RobotParameters ToProto(const RobotDescription& robot) {
  v1::RobotParameters p = learn::RobotToProto(robot.robot);
  p.set_footprint_radius_m(robot.footprint_radius_m);
  p.set_name(robot.name);
  return p;
}

absl::Status AdoptDatasetRobot(const RobotDescription& robot, std::string_view source,
                               v1::ControlDataset* data) {
  const v1::RobotParameters want = ToProto(robot);
  v1::RobotParameters* have = data->mutable_robot();
  const auto differs = [&](std::string_view field, const std::string& a, const std::string& b) {
    return absl::FailedPreconditionError(
        absl::StrFormat("%s: generated for a robot with %s %s, the robot file %s says %s", source,
                        field, a, robot.name, b));
  };
  const auto num = [](double v) {  // the shortest text that reads back as v
    std::string text;
    for (int digits : {6, 15, 17}) {
      text = absl::StrFormat("%.*g", digits, v);
      if (std::strtod(text.c_str(), nullptr) == v) break;
    }
    return text;
  };
  if (have->system() != want.system()) {
    return differs("system", v1::RobotSystem_Name(have->system()),
                   v1::RobotSystem_Name(want.system()));
  }
  const std::pair<const char*, std::pair<double, double>> fields[] = {
      {"track_width_m", {have->track_width_m(), want.track_width_m()}},
      {"wheel_speed_max_mps", {have->wheel_speed_max_mps(), want.wheel_speed_max_mps()}},
      {"wheel_accel_max_mps2", {have->wheel_accel_max_mps2(), want.wheel_accel_max_mps2()}},
      {"step_s", {have->step_s(), want.step_s()}},
      {"min_steps", {have->min_steps(), want.min_steps()}},
      {"max_steps", {have->max_steps(), want.max_steps()}},
  };
  for (const auto& [field, values] : fields) {
    if (values.first != values.second) return differs(field, num(values.first), num(values.second));
  }
  if (have->footprint_radius_m() > 0 && have->footprint_radius_m() != want.footprint_radius_m()) {
    return differs("footprint_radius_m", num(have->footprint_radius_m()),
                   num(want.footprint_radius_m()));
  }
  if (!have->name().empty() && have->name() != want.name()) {
    return differs("name", have->name(), want.name());
  }
  *have = want;
  return absl::OkStatus();
}

}  // namespace lcplan::train
