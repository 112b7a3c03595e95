#include "lcplan/dynamics/dynamics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace lcplan::dynamics {
namespace {

constexpr double kPi = std::numbers::pi;
// Below this |omega| (rad/s) an arc is integrated as a straight line (the arc formula's
// R = v / omega loses precision; the straight-line error is below 1e-12 m per step).
constexpr double kStraightOmegaRadps = 1e-9;

// Wheel speed at time t after `v0` under constant acceleration `a`, clamped to [-vmax, vmax].
double ClampedSpeed(double v0, double a, double t, double vmax) {
  return std::clamp(v0 + a * t, -vmax, vmax);
}

// Time in (0, h) at which a wheel starting at v0 with acceleration a reaches a bound, or h.
double SaturationTime(double v0, double a, double h, double vmax) {
  if (a > 0.0 && v0 < vmax) return std::min(h, (vmax - v0) / a);
  if (a < 0.0 && v0 > -vmax) return std::min(h, (-vmax - v0) / a);
  return h;
}

}  // namespace

std::string_view SystemName(System system) {
  return system == System::kFirstOrder ? "first_order" : "second_order";
}

bool ParseSystem(std::string_view name, System* system) {
  if (name == "first_order") {
    *system = System::kFirstOrder;
    return true;
  }
  if (name == "second_order") {
    *system = System::kSecondOrder;
    return true;
  }
  return false;
}

double WrapAngle(double theta_rad) {
  if (theta_rad > -kPi && theta_rad <= kPi) return theta_rad;
  double wrapped = std::remainder(theta_rad, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

Robot::Robot(const FirstOrderParams& params)
    : system_(System::kFirstOrder),
      track_width_m_(params.track_width_m),
      wheel_speed_max_mps_(params.wheel_speed_max_mps),
      wheel_accel_max_mps2_(0.0),
      timing_(params.timing) {}

Robot::Robot(const SecondOrderParams& params)
    : system_(System::kSecondOrder),
      track_width_m_(params.track_width_m),
      wheel_speed_max_mps_(params.wheel_speed_max_mps),
      wheel_accel_max_mps2_(params.wheel_accel_max_mps2),
      timing_(params.timing) {}

double Robot::control_max() const {
  return system_ == System::kFirstOrder ? wheel_speed_max_mps_ : wheel_accel_max_mps2_;
}

Control Robot::ClampControl(const Control& control) const {
  const double m = control_max();
  return {std::clamp(control.left, -m, m), std::clamp(control.right, -m, m)};
}

bool Robot::IsValidState(const State& s) const {
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta)) return false;
  if (system_ == System::kFirstOrder) return true;
  return std::isfinite(s.v_left) && std::isfinite(s.v_right) &&
         std::abs(s.v_left) <= wheel_speed_max_mps_ && std::abs(s.v_right) <= wheel_speed_max_mps_;
}

State Robot::Propagate(const State& start, const Control& control, int steps,
                       std::vector<State>* trajectory) const {
  const Control u = ClampControl(control);
  State s = start;
  if (trajectory != nullptr) {
    trajectory->clear();
    trajectory->reserve(static_cast<size_t>(std::max(steps, 0)) + 1);
    trajectory->push_back(s);
  }
  Trig trig{std::sin(s.theta), std::cos(s.theta)};
  for (int i = 0; i < steps; ++i) {
    s = system_ == System::kFirstOrder ? StepFirstOrder(s, u, &trig) : StepSecondOrder(s, u, &trig);
    if (trajectory != nullptr) trajectory->push_back(s);
  }
  return s;
}

State Robot::Step(const State& s, const Control& u) const {
  Trig trig{std::sin(s.theta), std::cos(s.theta)};
  return system_ == System::kFirstOrder ? StepFirstOrder(s, u, &trig)
                                        : StepSecondOrder(s, u, &trig);
}

// Closed form: constant v and omega over the step, so the body moves on a straight line or a
// circular arc of radius v / omega. `trig` holds sin/cos of s.theta on entry and of the returned
// state's (wrapped) theta on exit, so a multi-step propagation evaluates one sin/cos pair per step;
// the values are those of the wrapped angle either way, so results do not depend on how a
// propagation is split into calls.
State Robot::StepFirstOrder(const State& s, const Control& u, Trig* trig) const {
  const double h = timing_.step_s;
  const double v = 0.5 * (u.left + u.right);
  const double omega = (u.right - u.left) / track_width_m_;
  State next = s;
  next.theta = WrapAngle(s.theta + omega * h);
  const double sin_end = std::sin(next.theta), cos_end = std::cos(next.theta);
  if (std::abs(omega) < kStraightOmegaRadps) {
    next.x = s.x + v * h * trig->cos;
    next.y = s.y + v * h * trig->sin;
  } else {
    const double radius = v / omega;
    next.x = s.x + radius * (sin_end - trig->sin);
    next.y = s.y - radius * (cos_end - trig->cos);
  }
  next.v_left = 0.0;
  next.v_right = 0.0;
  trig->sin = sin_end;
  trig->cos = cos_end;
  return next;
}

// Wheel speeds are integrated exactly (linear, then clamped), theta exactly (the integral of a
// piecewise-linear omega), and x, y with RK4 over each piece between saturation kinks. The
// position ODE's right-hand side depends on time only, so RK4 is Simpson's rule here. `trig` as in
// StepFirstOrder: sin/cos of s.theta on entry, of the returned (wrapped) theta on exit. A piece's
// end values serve as the next piece's (and, unless theta wrapped, the next step's) start values,
// so a step costs two sin/cos pairs instead of three, with the same results as evaluating each.
State Robot::StepSecondOrder(const State& s, const Control& u, Trig* trig) const {
  const double h = timing_.step_s;
  const double vmax = wheel_speed_max_mps_;
  const double vl0 = std::clamp(s.v_left, -vmax, vmax);
  const double vr0 = std::clamp(s.v_right, -vmax, vmax);
  std::array<double, 4> cuts = {0.0, SaturationTime(vl0, u.left, h, vmax),
                                SaturationTime(vr0, u.right, h, vmax), h};
  std::sort(cuts.begin(), cuts.end());

  double x = s.x, y = s.y, theta = s.theta;
  Trig at = *trig;  // of theta, the start of the current piece
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double t0 = cuts[i];
    const double dt = cuts[i + 1] - t0;
    if (dt <= 0.0) continue;
    const double vl_a = ClampedSpeed(vl0, u.left, t0, vmax);
    const double vr_a = ClampedSpeed(vr0, u.right, t0, vmax);
    const double vl_b = ClampedSpeed(vl0, u.left, t0 + dt, vmax);
    const double vr_b = ClampedSpeed(vr0, u.right, t0 + dt, vmax);
    // Inside a piece both wheel speeds are linear in time.
    const double v_a = 0.5 * (vl_a + vr_a), v_b = 0.5 * (vl_b + vr_b);
    const double w_a = (vr_a - vl_a) / track_width_m_, w_b = (vr_b - vl_b) / track_width_m_;
    const double w_slope = (w_b - w_a) / dt;
    auto theta_at = [&](double tau) { return theta + w_a * tau + 0.5 * w_slope * tau * tau; };
    const double v_m = 0.5 * (v_a + v_b);
    const double th_m = theta_at(0.5 * dt);
    const double th_b = theta_at(dt);
    const Trig mid{std::sin(th_m), std::cos(th_m)};
    const Trig end{std::sin(th_b), std::cos(th_b)};
    x += dt / 6.0 * (v_a * at.cos + 4.0 * v_m * mid.cos + v_b * end.cos);
    y += dt / 6.0 * (v_a * at.sin + 4.0 * v_m * mid.sin + v_b * end.sin);
    theta = th_b;
    at = end;
  }
  State next;
  next.x = x;
  next.y = y;
  next.theta = WrapAngle(theta);
  next.v_left = ClampedSpeed(vl0, u.left, h, vmax);
  next.v_right = ClampedSpeed(vr0, u.right, h, vmax);
  *trig = next.theta == theta ? at : Trig{std::sin(next.theta), std::cos(next.theta)};
  return next;
}

double StepTravelBoundM(System system, double max_speed_mps, double step_s, const State& a,
                        const State& b) {
  const double cap_m = max_speed_mps * step_s;
  if (system == System::kFirstOrder) return cap_m;
  const double left = std::max(std::abs(a.v_left), std::abs(b.v_left));
  const double right = std::max(std::abs(a.v_right), std::abs(b.v_right));
  return std::min(cap_m, 0.5 * step_s * (left + right));
}

double Robot::StepTravelBoundM(const State& a, const State& b) const {
  return dynamics::StepTravelBoundM(system_, max_speed_mps(), step_s(), a, b);
}

// sqrt of the sum of squares, not std::hypot: these run in the planners' inner loops, where
// hypot's overflow-safe path took a fifth of DIRT's time; metres and m/s never come near
// overflow, and the two differ by at most an ulp.
double DistanceE(const State& a, const State& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

double DistanceR(const State& a, const State& b) { return std::abs(WrapAngle(a.theta - b.theta)); }

double DistanceV(const State& a, const State& b) {
  const double dl = a.v_left - b.v_left, dr = a.v_right - b.v_right;
  return std::sqrt(dl * dl + dr * dr);
}

Epsilon PaperEpsilon(const Robot& robot) {
  Epsilon eps;
  eps.r_rad = kPi / 6.0;
  if (robot.system() == System::kFirstOrder) {
    eps.e_m = 0.1;
  } else {
    eps.e_m = 0.2;
    eps.v_mps = 2.0 * robot.wheel_speed_max_mps() / 4.0;
  }
  return eps;
}

bool WithinEpsilon(const State& a, const State& b, const Epsilon& eps) {
  if (eps.e_m > 0.0 && !(DistanceE(a, b) < eps.e_m)) return false;
  if (eps.r_rad > 0.0 && !(DistanceR(a, b) < eps.r_rad)) return false;
  if (eps.v_mps > 0.0 && !(DistanceV(a, b) < eps.v_mps)) return false;
  return true;
}

}  // namespace lcplan::dynamics
