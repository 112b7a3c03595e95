// Collision checking of a disc robot against a DistanceField.
//
// Validity: a robot at p is valid iff clearance(p) >= radius_m, with clearance as defined in
// distance_field.h (blocked cells are full squares, the map border is blocked, outside the map
// is invalid). The checker never calls a colliding point valid:
//   * Position: clearance is 1-Lipschitz, so for each of the four cell centres c around p,
//     clearance(c) - |p - c| <= clearance(p); L(p) is the largest of the four and the position is
//     accepted iff L(p) >= radius_m. Four array reads; typically ~0.01 m conservative, never more
//     than sqrt(2) * resolution_m. (Far from obstacles the single-cell bound already suffices.)
//   * Trajectory (the states of one propagation, one step apart): every state is checked, and so is
//     the path BETWEEN consecutive states a, b: every point q on it is within arc length s of a and
//     l - s of b (l = path length of the step), so clearance(q) >= (L(a) + L(b) - l) / 2; the step
//     is accepted when that bound is >= radius_m. Otherwise the step is halved at the midpoint of
//     the constant-curvature arc from (a.x, a.y, a.theta) to (b.x, b.y, b.theta) (exactly the path
//     of a differential drive with constant wheel speeds) and each half is checked the same way,
//     down to pieces of min_piece_fraction * resolution_m; a piece whose bound still fails is
//     rejected. So the spacing between checked points adapts: with the defaults and 0.7 m/s at
//     0.1 s per step (0.07 m per step, under one cell) free space costs one bound per step, and
//     near obstacles the spacing shrinks to res / 8.
//   * path_deviation_m: an extra clearance every bound must show, for dynamics whose path between
//     two states is not exactly that arc. It is 0 unless the caller sets it, and no caller does:
//     one bundle's checker serves both robots. For first order the arc IS the path. For second
//     order the wheel speeds change by at most a_max * step_s within a step, so the path leaves
//     the arc by at most 0.5 * a_max * step_s^2 = 0.001 m (0.2 m/s^2, 0.1 s); that is not covered
//     by a margin here. It is covered in practice by the position bound's own conservatism
//     (typically ~0.01 m), and checked from outside: the tests re-propagate returned trajectories
//     of every planner and both robots with an independent integrator and measure their exact
//     clearance (client/check/trajectory_check.h).
// Thread-safety: immutable after construction; all methods are const and safe from any number of
// threads. The checker keeps a pointer to the DistanceField, which must outlive it.
#ifndef LCPLAN_MAP_COLLISION_H_
#define LCPLAN_MAP_COLLISION_H_

#include <cstddef>
#include <span>

#include "lcplan/dynamics/dynamics.h"
#include "lcplan/map/distance_field.h"

namespace lcplan::map {

struct CollisionOptions {
  // Robot disc radius, metres (DESIGN.md §3).
  double radius_m = 0.3;
  // Extra margin for paths that deviate from the per-step constant-curvature arc, metres (see
  // above: 0, also for second order).
  double path_deviation_m = 0.0;
  // Smallest piece of a step the trajectory check splits down to, as a fraction of resolution_m.
  double min_piece_fraction = 0.125;
};

class CollisionChecker {
 public:
  CollisionChecker(const DistanceField& field, const CollisionOptions& options);

  double radius_m() const { return options_.radius_m; }
  const CollisionOptions& options() const { return options_; }

  // Lower bound on clearance(p), metres; -infinity outside the map or for non-finite input.
  double ClearanceLowerBound(double x_m, double y_m) const;
  bool IsPositionValid(double x_m, double y_m) const {
    return ClearanceLowerBound(x_m, y_m) >= options_.radius_m;
  }
  bool IsStateValid(const dynamics::State& s) const { return IsPositionValid(s.x, s.y); }

  // True iff every state and the path between consecutive states are valid (rule above).
  // An empty span is valid.
  bool IsTrajectoryValid(std::span<const dynamics::State> states) const {
    return ValidPrefix(states) == states.size();
  }
  // Number of leading states n such that states[0..n) and the paths between them are valid:
  // states.size() if all is valid, 0 if states[0] is invalid.
  size_t ValidPrefix(std::span<const dynamics::State> states) const;

  // The straight segment from a to b, checked the same way (pieces split at their midpoint).
  bool IsSegmentValid(double ax_m, double ay_m, double bx_m, double by_m) const;

 private:
  struct Pose {
    double x, y, theta, lower_bound;
  };
  Pose MakePose(double x, double y, double theta) const;
  // clearance(centre of p's cell) - |p - centre|: a looser bound from one read.
  double FastLowerBound(double x_m, double y_m) const;
  bool IsStepValid(const Pose& a, const Pose& b, int depth) const;

  const DistanceField* field_;
  CollisionOptions options_;
  double min_piece_m_;
};

}  // namespace lcplan::map

#endif  // LCPLAN_MAP_COLLISION_H_
