// Differential-drive robot dynamics: first order (wheel-speed controls) and second order
// (wheel-acceleration controls), propagated at a fixed step, plus the paper's distance functions.
//
// Both robots share the kinematics of a 0.6 m track: v = (v_l + v_r) / 2, w = (v_r - v_l) / track.
// First order:  state (x, y, theta),           control (v_l, v_r) in [-0.7, 0.7]^2 m/s.
// Second order: state (x, y, theta, v_l, v_r), control (a_l, a_r) in [-0.2, 0.2]^2 m/s^2,
//               wheel speeds clamped to [-0.7, 0.7] m/s.
//
// Thread-safety: Robot is immutable after construction; every method is const and may be called
// from any number of threads at once. Propagation is deterministic: the same input gives
// bit-identical output on every call and thread.
#ifndef LCPLAN_DYNAMICS_DYNAMICS_H_
#define LCPLAN_DYNAMICS_DYNAMICS_H_

#include <string_view>
#include <vector>

namespace lcplan::dynamics {

// A robot state. Units: x, y metres (world frame); theta radians in (-pi, pi]; v_left, v_right
// wheel speeds in m/s (second order only; zero and ignored for first order).
struct State {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  double v_left = 0.0;
  double v_right = 0.0;
};

// A constant control. First order: wheel speeds, m/s. Second order: wheel accelerations, m/s^2.
struct Control {
  double left = 0.0;
  double right = 0.0;
};

enum class System { kFirstOrder, kSecondOrder };

// "first_order" / "second_order".
std::string_view SystemName(System system);
// Parses a system name; returns false (leaving *system alone) for anything else.
bool ParseSystem(std::string_view name, System* system);

// How durations are discretised. Durations are whole numbers of steps in [min_steps, max_steps]:
// 0.5 s to 5 s by default. At 0.7 m/s, 5 s reaches 3.5 m, a few robot lengths, so an edge stays
// local; 0.5 s keeps the tree from filling with tiny edges (the ML4KP random-edge range).
struct TimingParams {
  double step_s = 0.1;
  int min_steps = 5;
  int max_steps = 50;
};

// First-order differential drive.
struct FirstOrderParams {
  double track_width_m = 0.6;
  double wheel_speed_max_mps = 0.7;  // |v_l|, |v_r| <= this; controls are wheel speeds.
  TimingParams timing;
};

// Second-order differential drive.
struct SecondOrderParams {
  double track_width_m = 0.6;
  double wheel_speed_max_mps = 0.7;   // wheel speeds are clamped to [-this, this].
  double wheel_accel_max_mps2 = 0.2;  // |a_l|, |a_r| <= this; controls are wheel accelerations.
  TimingParams timing;
};

// Wraps an angle to (-pi, pi].
double WrapAngle(double theta_rad);

class Robot {
 public:
  explicit Robot(const FirstOrderParams& params);
  explicit Robot(const SecondOrderParams& params);

  System system() const { return system_; }
  // 3 for first order, 5 for second order.
  int state_dim() const { return system_ == System::kFirstOrder ? 3 : 5; }
  static constexpr int kControlDim = 2;

  double track_width_m() const { return track_width_m_; }
  double wheel_speed_max_mps() const { return wheel_speed_max_mps_; }
  // Second order only (0 for first order).
  double wheel_accel_max_mps2() const { return wheel_accel_max_mps2_; }
  const TimingParams& timing() const { return timing_; }
  double step_s() const { return timing_.step_s; }
  // The bound of each control entry: wheel_speed_max_mps (first order) or wheel_accel_max_mps2.
  double control_max() const;
  // Top forward speed of the body, m/s (= wheel_speed_max_mps): the heuristic's divisor.
  double max_speed_mps() const { return wheel_speed_max_mps_; }

  // Applies `control` for `steps` steps of step_s from `start` and returns the end state.
  // The control is clamped to its bounds first. If `trajectory` is non-null it is cleared and
  // receives the steps + 1 states from start to end (start included). steps <= 0 returns start.
  // Propagation is step by step, so Propagate(Propagate(s, u, a), u, b) == Propagate(s, u, a + b)
  // bit for bit.
  State Propagate(const State& start, const Control& control, int steps,
                  std::vector<State>* trajectory = nullptr) const;

  // One step of step_s. REQUIRES: control within bounds.
  State Step(const State& s, const Control& control) const;

  // Clamps a control to the bounds.
  Control ClampControl(const Control& control) const;
  // StepTravelBoundM (below) for this robot.
  double StepTravelBoundM(const State& a, const State& b) const;
  // True if every entry is finite and within its bounds (wheel speeds too for second order).
  bool IsValidState(const State& s) const;

 private:
  struct Trig {
    double sin;
    double cos;
  };
  State StepFirstOrder(const State& s, const Control& u, Trig* trig) const;
  State StepSecondOrder(const State& s, const Control& u, Trig* trig) const;

  System system_;
  double track_width_m_;
  double wheel_speed_max_mps_;
  double wheel_accel_max_mps2_;
  TimingParams timing_;
};

// A bound on the length of the path the body's centre travels in one step of step_s from state
// a to state b (consecutive step states of a propagation), metres. Second order: each wheel's
// speed is monotone within a step (constant acceleration, then clamped), and the centre's speed is
// at most the mean of the wheels' absolute speeds, so the bound is
// step_s * (max(|a.v_left|, |b.v_left|) + max(|a.v_right|, |b.v_right|)) / 2. First order (the
// state does not carry the speed): max_speed_mps * step_s. Never above max_speed_mps * step_s.
double StepTravelBoundM(System system, double max_speed_mps, double step_s, const State& a,
                        const State& b);

// The paper's distances. d_E: Euclidean over (x, y), metres. d_R: |theta_a - theta_b| wrapped to
// [0, pi], radians. d_V: Euclidean over (v_l, v_r), m/s.
double DistanceE(const State& a, const State& b);
double DistanceR(const State& a, const State& b);
double DistanceV(const State& a, const State& b);

// Per-part thresholds of the paper's "d < epsilon" test. A non-positive part is not tested.
struct Epsilon {
  double e_m = 0.1;
  double r_rad = 0.0;
  double v_mps = 0.0;
};
// The paper's values: first order e 0.1 m, r pi/6; second order e 0.2 m, r pi/6,
// v (v_max - v_min) / 4 = 0.35 m/s.
Epsilon PaperEpsilon(const Robot& robot);
// True iff every tested part is strictly under its epsilon.
bool WithinEpsilon(const State& a, const State& b, const Epsilon& eps);

}  // namespace lcplan::dynamics

#endif  // LCPLAN_DYNAMICS_DYNAMICS_H_
