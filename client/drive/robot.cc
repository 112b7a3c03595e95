#include "client/drive/robot.h"

#include <algorithm>
#include <cmath>

namespace lcplan::client::drive {
namespace {

struct Rates {
  double dx, dy, dtheta;
};

Rates RatesOf(double theta, double vl, double vr, double track_m) {
  const double v = 0.5 * (vl + vr);
  return {v * std::cos(theta), v * std::sin(theta), (vr - vl) / track_m};
}

// Wheel speeds tt seconds into a segment starting at (vl0, vr0) under control u.
void Speeds(const Robot& r, double vl0, double vr0, const double u[2], double tt, double* vl,
            double* vr) {
  if (r.model.system == check::System::kFirstOrder) {
    *vl = u[0];
    *vr = u[1];
    return;
  }
  const double vmax = r.model.wheel_speed_max_mps;
  *vl = std::clamp(vl0 + u[0] * tt, -vmax, vmax);
  *vr = std::clamp(vr0 + u[1] * tt, -vmax, vmax);
}

}  // namespace

Robot RobotOf(const v1::ModelInfo& model, double radius_m) {
  Robot r;
  r.model.system =
      model.system() == "second_order" ? check::System::kSecondOrder : check::System::kFirstOrder;
  r.model.track_m = model.track_width_m();
  r.model.wheel_speed_max_mps = model.wheel_speed_max_mps();
  r.model.radius_m = radius_m;
  r.control_max = model.control_max_size() > 0 ? model.control_max(0) : 0.7;
  r.model.accel_max_mps2 = r.control_max;
  r.step_s = model.step_s() > 0 ? model.step_s() : 0.1;
  return r;
}

RobotState StateOf(const std::vector<double>& v) {
  RobotState s;
  if (v.size() >= 3) {
    s.x_m = v[0];
    s.y_m = v[1];
    s.theta_rad = v[2];
  }
  if (v.size() >= 5) {
    s.v_left_mps = v[3];
    s.v_right_mps = v[4];
  }
  return s;
}

std::vector<double> ValuesOf(const Robot& robot, const RobotState& s) {
  const double theta = std::remainder(s.theta_rad, 2.0 * M_PI);
  if (robot.model.system == check::System::kFirstOrder) return {s.x_m, s.y_m, theta};
  return {s.x_m, s.y_m, theta, s.v_left_mps, s.v_right_mps};
}

RobotState Advance(const Robot& robot, const RobotState& s, const double u[2], double duration_s,
                   const FineCallback& on_fine) {
  const int n = std::max(1, static_cast<int>(std::lround(duration_s / robot.fine_step_s)));
  const double h = duration_s / n;
  RobotState p = s;
  const double vl0 = s.v_left_mps, vr0 = s.v_right_mps;
  const double track = robot.model.track_m;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    double vl_a, vr_a, vl_m, vr_m, vl_b, vr_b;
    Speeds(robot, vl0, vr0, u, t, &vl_a, &vr_a);
    Speeds(robot, vl0, vr0, u, t + 0.5 * h, &vl_m, &vr_m);
    Speeds(robot, vl0, vr0, u, t + h, &vl_b, &vr_b);
    const Rates k1 = RatesOf(p.theta_rad, vl_a, vr_a, track);
    const Rates k2 = RatesOf(p.theta_rad + 0.5 * h * k1.dtheta, vl_m, vr_m, track);
    const Rates k3 = RatesOf(p.theta_rad + 0.5 * h * k2.dtheta, vl_m, vr_m, track);
    const Rates k4 = RatesOf(p.theta_rad + h * k3.dtheta, vl_b, vr_b, track);
    p.x_m += h / 6.0 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
    p.y_m += h / 6.0 * (k1.dy + 2 * k2.dy + 2 * k3.dy + k4.dy);
    p.theta_rad += h / 6.0 * (k1.dtheta + 2 * k2.dtheta + 2 * k3.dtheta + k4.dtheta);
    p.v_left_mps = vl_b;
    p.v_right_mps = vr_b;
    if (on_fine) on_fine(t + h, p);
  }
  return p;
}

void BrakeControl(const Robot& robot, const RobotState& s, double u[2]) {
  if (robot.model.system == check::System::kFirstOrder) {
    u[0] = u[1] = 0.0;
    return;
  }
  const double a = robot.control_max;
  u[0] = std::clamp(-s.v_left_mps / robot.step_s, -a, a);
  u[1] = std::clamp(-s.v_right_mps / robot.step_s, -a, a);
}

double DurationS(const v1::Trajectory& plan) {
  double d = 0.0;
  for (double x : plan.durations_s()) d += x;
  return d;
}

bool ControlAt(const v1::Trajectory& plan, double offset_s, double u[2]) {
  constexpr double kEps = 1e-9;
  double t = 0.0;
  for (int i = 0; i < plan.controls_size() && i < plan.durations_s_size(); ++i) {
    t += plan.durations_s(i);
    if (offset_s < t - kEps) {
      u[0] = plan.controls(i).values(0);
      u[1] = plan.controls(i).values(1);
      return true;
    }
  }
  return false;
}

std::vector<RobotState> Rollout(const Robot& robot, const v1::Trajectory& plan, double offset_s,
                                const RobotState& from) {
  std::vector<RobotState> out{from};
  RobotState s = from;
  double u[2];
  for (double t = offset_s; ControlAt(plan, t, u); t += robot.step_s) {
    s = Advance(robot, s, u, robot.step_s, {});
    out.push_back(s);
  }
  return out;
}

}  // namespace lcplan::client::drive
