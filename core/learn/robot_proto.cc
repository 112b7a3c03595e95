#include <cmath>

#include "absl/strings/str_format.h"
#include "lcplan/learn/controller.h"

namespace lcplan::learn {

v1::RobotParameters RobotToProto(const dynamics::Robot& robot) {
  v1::RobotParameters p;
  p.set_system(robot.system() == dynamics::System::kFirstOrder ? v1::ROBOT_SYSTEM_FIRST_ORDER
                                                               : v1::ROBOT_SYSTEM_SECOND_ORDER);
  p.set_track_width_m(robot.track_width_m());
  p.set_wheel_speed_max_mps(robot.wheel_speed_max_mps());
  p.set_wheel_accel_max_mps2(robot.wheel_accel_max_mps2());
  p.set_step_s(robot.step_s());
  p.set_min_steps(static_cast<uint32_t>(robot.timing().min_steps));
  p.set_max_steps(static_cast<uint32_t>(robot.timing().max_steps));
  return p;
}

double FootprintRadiusM(const v1::RobotParameters& params) {
  return params.footprint_radius_m() > 0 ? params.footprint_radius_m() : kLegacyFootprintRadiusM;
}

namespace {
absl::Status Invalid(std::string_view name, std::string_view what) {
  return absl::DataLossError(absl::StrFormat("%s: invalid robot parameters: %s", name, what));
}
}  // namespace

absl::StatusOr<dynamics::Robot> RobotFromProto(const v1::RobotParameters& p,
                                               std::string_view name) {
  const bool finite = std::isfinite(p.track_width_m()) && std::isfinite(p.wheel_speed_max_mps()) &&
                      std::isfinite(p.wheel_accel_max_mps2()) && std::isfinite(p.step_s());
  if (!finite || p.track_width_m() <= 0 || p.wheel_speed_max_mps() <= 0 || p.step_s() <= 0) {
    return Invalid(name, "track_width_m, wheel_speed_max_mps and step_s must be > 0");
  }
  if (!std::isfinite(p.footprint_radius_m()) || p.footprint_radius_m() < 0) {
    return Invalid(name, "footprint_radius_m must be finite and >= 0");
  }
  if (p.min_steps() < 1 || p.max_steps() < p.min_steps() || p.max_steps() > 100000) {
    return Invalid(name, absl::StrFormat("bad step range [%d, %d]", p.min_steps(), p.max_steps()));
  }
  dynamics::TimingParams timing{p.step_s(), static_cast<int>(p.min_steps()),
                                static_cast<int>(p.max_steps())};
  if (p.system() == v1::ROBOT_SYSTEM_FIRST_ORDER) {
    return dynamics::Robot(
        dynamics::FirstOrderParams{p.track_width_m(), p.wheel_speed_max_mps(), timing});
  }
  if (p.system() == v1::ROBOT_SYSTEM_SECOND_ORDER) {
    if (p.wheel_accel_max_mps2() <= 0) return Invalid(name, "wheel_accel_max_mps2 <= 0");
    return dynamics::Robot(dynamics::SecondOrderParams{p.track_width_m(), p.wheel_speed_max_mps(),
                                                       p.wheel_accel_max_mps2(), timing});
  }
  return Invalid(name, absl::StrFormat("unknown system %d", static_cast<int>(p.system())));
}

}  // namespace lcplan::learn
