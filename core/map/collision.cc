#include "lcplan/map/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace lcplan::map {
namespace {

// x / sin(x) at x = pi / 6: bounds arc length / chord for turns |tau| <= pi / 3.
constexpr double kArcOverChordPi3 = (std::numbers::pi / 6.0) / 0.5;
constexpr int kMaxDepth = 40;

}  // namespace

CollisionChecker::CollisionChecker(const DistanceField& field, const CollisionOptions& options)
    : field_(&field),
      options_(options),
      min_piece_m_(std::max(options.min_piece_fraction, 1e-3) * field.resolution_m()) {}

double CollisionChecker::FastLowerBound(double x_m, double y_m) const {
  const GridFrame& f = field_->frame();
  const double inv = 1.0 / f.resolution_m();
  const double cx = f.LocalX(x_m) * inv, cy = f.LocalY(y_m) * inv;
  if (!(cx >= 0.0 && cy >= 0.0 && cx < field_->width() && cy < field_->height())) {
    return -std::numeric_limits<double>::infinity();
  }
  const int col = static_cast<int>(cx), row = static_cast<int>(cy);
  const double dx = (cx - col - 0.5) * field_->resolution_m();
  const double dy = (cy - row - 0.5) * field_->resolution_m();
  return field_->clearance_m(col, row) - std::sqrt(dx * dx + dy * dy);
}

double CollisionChecker::ClearanceLowerBound(double x_m, double y_m) const {
  const double res = field_->resolution_m();
  const double cx = field_->frame().CellX(x_m), cy = field_->frame().CellY(y_m);
  if (!(cx >= 0.0 && cy >= 0.0 && cx < field_->width() && cy < field_->height())) {
    return -std::numeric_limits<double>::infinity();
  }
  // The four cell centres around p; each gives clearance(c) - |p - c| <= clearance(p).
  const int c0 = static_cast<int>(std::floor(cx - 0.5)),
            r0 = static_cast<int>(std::floor(cy - 0.5));
  double best = -std::numeric_limits<double>::infinity();
  for (int r = r0; r <= r0 + 1; ++r) {
    for (int c = c0; c <= c0 + 1; ++c) {
      if (c < 0 || r < 0 || c >= field_->width() || r >= field_->height()) continue;
      const double dx = (cx - c - 0.5) * res, dy = (cy - r - 0.5) * res;
      best = std::max(best, field_->clearance_m(c, r) - std::sqrt(dx * dx + dy * dy));
    }
  }
  return best;
}

CollisionChecker::Pose CollisionChecker::MakePose(double x, double y, double theta) const {
  // The single-cell bound is cheaper; the four-cell bound is tighter near obstacles.
  const double fast = FastLowerBound(x, y);
  if (fast >= options_.radius_m + options_.path_deviation_m + field_->resolution_m()) {
    return Pose{x, y, theta, fast};
  }
  return Pose{x, y, theta, ClearanceLowerBound(x, y)};
}

// Every point of the path from a to b is within arc length s of a and l - s of b, so its
// clearance is >= max(L(a) - s, L(b) - (l - s)) >= (L(a) + L(b) - l) / 2.
bool CollisionChecker::IsStepValid(const Pose& a, const Pose& b, int depth) const {
  const double r = options_.radius_m + options_.path_deviation_m;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double chord = std::sqrt(dx * dx + dy * dy);
  const double tau = dynamics::WrapAngle(b.theta - a.theta);
  const double half = std::abs(tau) / 2.0;
  double length;
  if (half <= std::numbers::pi / 6.0) {
    length = chord * kArcOverChordPi3;  // cheap upper bound first
    if ((a.lower_bound + b.lower_bound - length) / 2.0 >= r) return true;
    length = half < 1e-9 ? chord : chord * half / std::sin(half);
  } else {
    length = chord * half / std::sin(half);
  }
  if ((a.lower_bound + b.lower_bound - length) / 2.0 >= r) return true;
  if (length <= min_piece_m_ || depth >= kMaxDepth || !std::isfinite(length)) return false;
  // Midpoint of the constant-curvature arc: |am| = chord / (2 cos(tau / 4)), direction of the
  // chord turned back by tau / 4; heading turned by tau / 2.
  const double phi = std::atan2(dy, dx) - tau / 4.0;
  const double am = chord / (2.0 * std::cos(tau / 4.0));
  const Pose m = MakePose(a.x + am * std::cos(phi), a.y + am * std::sin(phi), a.theta + tau / 2.0);
  if (!(m.lower_bound >= r)) return false;
  return IsStepValid(a, m, depth + 1) && IsStepValid(m, b, depth + 1);
}

size_t CollisionChecker::ValidPrefix(std::span<const dynamics::State> states) const {
  if (states.empty()) return 0;
  const double r = options_.radius_m + options_.path_deviation_m;
  Pose prev = MakePose(states[0].x, states[0].y, states[0].theta);
  if (!(prev.lower_bound >= r)) return 0;
  for (size_t k = 1; k < states.size(); ++k) {
    const Pose cur = MakePose(states[k].x, states[k].y, states[k].theta);
    if (!(cur.lower_bound >= r) || !IsStepValid(prev, cur, 0)) return k;
    prev = cur;
  }
  return states.size();
}

bool CollisionChecker::IsSegmentValid(double ax_m, double ay_m, double bx_m, double by_m) const {
  const Pose a = MakePose(ax_m, ay_m, 0.0), b = MakePose(bx_m, by_m, 0.0);
  const double r = options_.radius_m + options_.path_deviation_m;
  return a.lower_bound >= r && b.lower_bound >= r && IsStepValid(a, b, 0);
}

}  // namespace lcplan::map
