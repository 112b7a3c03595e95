// The robot dynamics written generically over the scalar type, so that training can
// differentiate the reached state with respect to the control and a continuous duration by
// forward-mode automatic differentiation (Eigen's AutoDiffScalar). Mirrors core/dynamics exactly:
// first order is the closed-form arc; second order is the same fixed-step integrator (exact wheel
// speeds with saturation kinks, exact heading, Simpson/RK4 position per piece), with a duration
// T = n * step_s + tau run as n full steps and one partial step of length tau.
//
// For whole-step durations the values equal dynamics::Robot::Propagate up to rounding (1e-12).
// Thread-safety: pure functions.
#ifndef LCPLAN_TRAIN_DIFF_DYNAMICS_H_
#define LCPLAN_TRAIN_DIFF_DYNAMICS_H_

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "lcplan/dynamics/dynamics.h"

namespace lcplan::train {

// Derivatives with respect to (control left, control right, duration).
using Dual3 = Eigen::AutoDiffScalar<Eigen::Vector3d>;

template <typename S>
struct StateT {
  S x, y, theta, v_left, v_right;
};

namespace diff_internal {

inline double ValueOf(double v) { return v; }
template <typename D>
double ValueOf(const Eigen::AutoDiffScalar<D>& v) {
  return v.value();
}

template <typename S>
S Clamp(const S& v, double lo, double hi) {
  if (v < lo) return S(lo);
  if (v > hi) return S(hi);
  return v;
}
template <typename S>
S Min(const S& a, const S& b) {
  return b < a ? b : a;
}

// sin(a) / a and (1 - cos(a)) / a, smooth through 0.
template <typename S>
S Sinc(const S& a) {
  using std::abs;
  using std::sin;
  if (abs(a) < 1e-4) return S(1.0) - a * a / 6.0;
  return sin(a) / a;
}
template <typename S>
S Cosc(const S& a) {
  using std::abs;
  using std::cos;
  if (abs(a) < 1e-4) return a / 2.0 - a * a * a / 24.0;
  return (S(1.0) - cos(a)) / a;
}

// Time in (0, h] at which a wheel starting at v0 with acceleration a reaches a bound, or h.
template <typename S>
S SaturationTime(const S& v0, const S& a, const S& h, double vmax) {
  if (a > 0.0 && v0 < vmax) return Min<S>(h, (S(vmax) - v0) / a);
  if (a < 0.0 && v0 > -vmax) return Min<S>(h, (S(-vmax) - v0) / a);
  return h;
}

template <typename S>
StateT<S> StepSecondOrder(const dynamics::Robot& robot, const StateT<S>& s, const S& ul,
                          const S& ur, const S& h) {
  using std::cos;
  using std::sin;
  const double vmax = robot.wheel_speed_max_mps(), track = robot.track_width_m();
  const S vl0 = Clamp<S>(s.v_left, -vmax, vmax), vr0 = Clamp<S>(s.v_right, -vmax, vmax);
  S c1 = SaturationTime<S>(vl0, ul, h, vmax), c2 = SaturationTime<S>(vr0, ur, h, vmax);
  if (c2 < c1) std::swap(c1, c2);
  const S cuts[4] = {S(0.0), c1, c2, h};
  S x = s.x, y = s.y, theta = s.theta;
  for (int i = 0; i < 3; ++i) {
    const S t0 = cuts[i];
    const S dt = cuts[i + 1] - t0;
    if (!(dt > 0.0)) continue;
    const S vl_a = Clamp<S>(vl0 + ul * t0, -vmax, vmax),
            vr_a = Clamp<S>(vr0 + ur * t0, -vmax, vmax);
    const S vl_b = Clamp<S>(vl0 + ul * (t0 + dt), -vmax, vmax);
    const S vr_b = Clamp<S>(vr0 + ur * (t0 + dt), -vmax, vmax);
    const S v_a = 0.5 * (vl_a + vr_a), v_b = 0.5 * (vl_b + vr_b);
    const S w_a = (vr_a - vl_a) / track, w_b = (vr_b - vl_b) / track;
    const S w_slope = (w_b - w_a) / dt;
    const S half = 0.5 * dt;
    const S th_m = theta + w_a * half + 0.5 * w_slope * half * half;
    const S th_b = theta + w_a * dt + 0.5 * w_slope * dt * dt;
    const S v_m = 0.5 * (v_a + v_b);
    x += dt / 6.0 * (v_a * cos(theta) + 4.0 * v_m * cos(th_m) + v_b * cos(th_b));
    y += dt / 6.0 * (v_a * sin(theta) + 4.0 * v_m * sin(th_m) + v_b * sin(th_b));
    theta = th_b;
  }
  StateT<S> next;
  next.x = x;
  next.y = y;
  next.theta = theta;  // not wrapped: callers compare wrapped differences
  next.v_left = Clamp<S>(vl0 + ul * h, -vmax, vmax);
  next.v_right = Clamp<S>(vr0 + ur * h, -vmax, vmax);
  return next;
}

}  // namespace diff_internal

// The state reached from (0, 0, 0, v_left0, v_right0) under constant control (ul, ur) for a
// duration of duration_s seconds (continuous, >= 0). theta is NOT wrapped. Controls are used as
// given (callers clamp them to the bounds first).
template <typename S>
StateT<S> Reach(const dynamics::Robot& robot, const S& ul, const S& ur, const S& duration_s,
                double v_left0 = 0.0, double v_right0 = 0.0) {
  StateT<S> s{S(0.0), S(0.0), S(0.0), S(v_left0), S(v_right0)};
  if (robot.system() == dynamics::System::kFirstOrder) {
    const S v = 0.5 * (ul + ur), w = (ur - ul) / robot.track_width_m();
    const S a = w * duration_s;
    s.x = v * duration_s * diff_internal::Sinc<S>(a);
    s.y = v * duration_s * diff_internal::Cosc<S>(a);
    s.theta = a;
    s.v_left = S(0.0);
    s.v_right = S(0.0);
    return s;
  }
  const double h = robot.step_s();
  const int n = static_cast<int>(std::floor(diff_internal::ValueOf(duration_s) / h + 1e-9));
  for (int k = 0; k < n; ++k) s = diff_internal::StepSecondOrder<S>(robot, s, ul, ur, S(h));
  const S tau = duration_s - static_cast<double>(n) * h;
  if (tau > 1e-12) s = diff_internal::StepSecondOrder<S>(robot, s, ul, ur, tau);
  return s;
}

}  // namespace lcplan::train

#endif  // LCPLAN_TRAIN_DIFF_DYNAMICS_H_
