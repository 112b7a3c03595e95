#include "core/plan/refine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

namespace lcplan::plan {
namespace {

int StateDim(dynamics::System system) { return system == dynamics::System::kFirstOrder ? 3 : 5; }

// a - b per state component (the heading wrapped to [-pi, pi]).
Eigen::VectorXd Residual(dynamics::System system, const dynamics::State& a,
                         const dynamics::State& b) {
  Eigen::VectorXd r(StateDim(system));
  r(0) = a.x - b.x;
  r(1) = a.y - b.y;
  r(2) = std::remainder(a.theta - b.theta, 2.0 * M_PI);
  if (system == dynamics::System::kSecondOrder) {
    r(3) = a.v_left - b.v_left;
    r(4) = a.v_right - b.v_right;
  }
  return r;
}

double& ControlEntry(std::vector<Edge>* window, int p) {
  dynamics::Control& u = (*window)[static_cast<std::size_t>(p / 2)].control;
  return p % 2 == 0 ? u.left : u.right;
}

}  // namespace

Refiner::Refiner(const dynamics::Robot& robot, const RefineOptions& options)
    : robot_(robot), options_(options), window_edges_(std::max(1, options.window_edges)) {}

dynamics::State Refiner::End(const std::vector<dynamics::State>& starts,
                             const std::vector<Edge>& window, std::size_t first) const {
  dynamics::State s = starts[first];
  for (std::size_t e = first; e < window.size(); ++e) {
    s = robot_.Propagate(s, window[e].control, window[e].steps);
  }
  return s;
}

bool Refiner::Shoot(const dynamics::State& from, const dynamics::State& target,
                    std::vector<Edge>* window) {
  const dynamics::System system = robot_.system();
  const int unknowns = 2 * static_cast<int>(window->size());
  const double bound = robot_.control_max();
  const double h = 1e-7 * bound;
  Eigen::MatrixXd jacobian(StateDim(system), unknowns);
  double last_error = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    // The window's edge start states (a control's change moves only what follows it).
    starts_.assign(1, from);
    for (const Edge& e : *window) {
      starts_.push_back(robot_.Propagate(starts_.back(), e.control, e.steps));
    }
    const Eigen::VectorXd r = Residual(system, starts_.back(), target);
    const double error = r.cwiseAbs().maxCoeff();
    if (error <= options_.tolerance) return true;
    // Newton converges fast where it converges: give up when it stops or runs out of iterations.
    if (it == options_.newton_iterations || !(error < 0.5 * last_error)) return false;
    last_error = error;
    for (int p = 0; p < unknowns; ++p) {
      double& u = ControlEntry(window, p);
      const double saved = u;
      const double step = saved + h <= bound ? h : -h;  // stay within the bounds
      u = saved + step;
      jacobian.col(p) =
          (Residual(system, End(starts_, *window, static_cast<std::size_t>(p / 2)), target) - r) /
          step;
      u = saved;
    }
    // A minimum-norm step; controls at a bound that it would push beyond are held there and the
    // step is solved again without them.
    Eigen::VectorXd delta;
    for (int pass = 0; pass < 3; ++pass) {
      Eigen::MatrixXd normal = jacobian * jacobian.transpose();
      normal.diagonal().array() += 1e-12;
      delta = -jacobian.transpose() * normal.ldlt().solve(r);
      bool held = false;
      for (int p = 0; p < unknowns; ++p) {
        const double u = ControlEntry(window, p) + delta(p);
        if ((u > bound || u < -bound) && jacobian.col(p).squaredNorm() > 0.0) {
          jacobian.col(p).setZero();
          held = true;
        }
      }
      if (!held) break;
    }
    if (!delta.allFinite()) return false;
    for (int p = 0; p < unknowns; ++p) {
      double& u = ControlEntry(window, p);
      u = std::clamp(u + delta(p), -bound, bound);
    }
  }
}

bool Refiner::Follow(Edge edge, const GoalSpec& goal, const EdgeValidFn& valid,
                     std::vector<Edge>* out, dynamics::State* at, long* steps, bool* at_goal) {
  robot_.Propagate(*at, edge.control, edge.steps, &traj_);
  *at_goal = false;
  for (std::size_t s = 1; s < traj_.size(); ++s) {
    if (GoalSatisfied(goal, traj_[s])) {
      traj_.resize(s + 1);
      edge.steps = static_cast<int>(s);
      *at_goal = true;
      break;
    }
  }
  if (!valid(traj_, *steps)) return false;
  edge.exploit = false;
  out->push_back(edge);
  *at = traj_.back();
  *steps += edge.steps;
  return true;
}

std::size_t Refiner::PickWindow(const std::vector<Edge>& edges, std::size_t w, Rng& rng) {
  // Window k's slack: its duration less the time its chord takes at top speed (plus a little,
  // so that every window can be drawn).
  const std::size_t count = edges.size() - w + 1;
  slack_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    int steps = 0;
    for (std::size_t e = k; e < k + w; ++e) steps += edges[e].steps;
    const double chord_s = dynamics::DistanceE(nodes_[k], nodes_[k + w]) / robot_.max_speed_mps();
    slack_[k] = std::max(0.0, steps * robot_.step_s() - chord_s) + robot_.step_s();
  }
  return std::discrete_distribution<std::size_t>(slack_.begin(), slack_.end())(rng);
}

bool Refiner::Attempt(const dynamics::State& start, const GoalSpec& goal, const EdgeValidFn& valid,
                      Rng& rng, std::vector<Edge>* edges) {
  const std::size_t n = edges->size();
  const std::size_t w = std::min<std::size_t>(static_cast<std::size_t>(window_edges_), n);
  if (w == 0) return false;
  nodes_.assign(1, start);
  for (const Edge& e : *edges)
    nodes_.push_back(robot_.Propagate(nodes_.back(), e.control, e.steps));
  const std::size_t i = PickWindow(*edges, w, rng);

  // 1. The window, d steps shorter.
  std::vector<Edge> window(edges->begin() + static_cast<std::ptrdiff_t>(i),
                           edges->begin() + static_cast<std::ptrdiff_t>(i + w));
  int window_steps = 0;
  for (const Edge& e : window) window_steps += e.steps;
  const int max_cut = std::max(1, static_cast<int>(options_.max_cut_share * window_steps));
  int cut = std::uniform_int_distribution<int>(1, max_cut)(rng);
  for (; cut > 0; --cut) {
    auto longest = std::max_element(window.begin(), window.end(),
                                    [](const Edge& a, const Edge& b) { return a.steps < b.steps; });
    if (longest->steps <= 1) return false;
    --longest->steps;
  }
  // 2. Shooting it back onto the old window's end.
  if (!Shoot(nodes_[i], nodes_[i + w], &window)) return false;

  // 3. The window and the rest, checked at their new times.
  std::vector<Edge> out(edges->begin(), edges->begin() + static_cast<std::ptrdiff_t>(i));
  long steps = 0;
  for (const Edge& e : out) steps += e.steps;
  dynamics::State at = nodes_[i];
  bool at_goal = false;
  for (std::size_t k = i; k < n && !at_goal; ++k) {
    const Edge& e = k < i + w ? window[k - i] : (*edges)[k];
    if (!Follow(e, goal, valid, &out, &at, &steps, &at_goal)) return false;
  }
  if (!at_goal) return false;
  *edges = std::move(out);
  return true;
}

}  // namespace lcplan::plan
