#include "core/scene/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"

namespace lcplan::scene {
namespace {

double Cross(Point o, Point a, Point b) {
  return (a.x_m - o.x_m) * (b.y_m - o.y_m) - (a.y_m - o.y_m) * (b.x_m - o.x_m);
}

int Sign(double v) { return (v > 0.0) - (v < 0.0); }

// q lies on the segment a-b, given that the three are collinear.
bool OnSegment(Point a, Point b, Point q) {
  return std::min(a.x_m, b.x_m) <= q.x_m && q.x_m <= std::max(a.x_m, b.x_m) &&
         std::min(a.y_m, b.y_m) <= q.y_m && q.y_m <= std::max(a.y_m, b.y_m);
}

// True iff the closed segments a-b and c-d share a point (touching counts).
bool SegmentsMeet(Point a, Point b, Point c, Point d) {
  const int d1 = Sign(Cross(c, d, a)), d2 = Sign(Cross(c, d, b));
  const int d3 = Sign(Cross(a, b, c)), d4 = Sign(Cross(a, b, d));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && OnSegment(c, d, a)) || (d2 == 0 && OnSegment(c, d, b)) ||
         (d3 == 0 && OnSegment(a, b, c)) || (d4 == 0 && OnSegment(a, b, d));
}

}  // namespace

double SegmentDistance(Point p, Point a, Point b) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double len2 = dx * dx + dy * dy;
  double s = 0.0;
  if (len2 > 0.0) s = std::clamp(((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / len2, 0.0, 1.0);
  const double ex = p.x_m - (a.x_m + s * dx), ey = p.y_m - (a.y_m + s * dy);
  return std::sqrt(ex * ex + ey * ey);
}

bool InsidePolygon(std::span<const Point> polygon, Point p) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point a = polygon[i], b = polygon[j];
    if ((a.y_m > p.y_m) != (b.y_m > p.y_m) &&
        p.x_m < (b.x_m - a.x_m) * (p.y_m - a.y_m) / (b.y_m - a.y_m) + a.x_m) {
      inside = !inside;
    }
  }
  return inside;
}

double PolygonDistance(std::span<const Point> polygon, Point p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    best = std::min(best, SegmentDistance(p, polygon[j], polygon[i]));
  }
  // On the boundary the distance is 0 whichever way the parity test rounds.
  return InsidePolygon(polygon, p) ? 0.0 : best;
}

double TwiceSignedArea(std::span<const Point> polygon) {
  double a = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    a += polygon[j].x_m * polygon[i].y_m - polygon[i].x_m * polygon[j].y_m;
  }
  return a;
}

absl::Status CheckSimplePolygon(std::span<const Point> polygon, const std::string& field) {
  const std::size_t n = polygon.size();
  if (!(std::abs(TwiceSignedArea(polygon)) > 1e-12)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: the polygon has zero area", field));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = polygon[i], b = polygon[(i + 1) % n], c = polygon[(i + 2) % n];
    // Adjacent edges a-b, b-c meet only at b: they must not fold back onto each other.
    if (Cross(a, b, c) == 0.0 &&
        (b.x_m - a.x_m) * (c.x_m - b.x_m) + (b.y_m - a.y_m) * (c.y_m - b.y_m) <= 0.0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: edges %d and %d overlap (vertex %d repeats or folds back)", field, i,
                          (i + 1) % n, (i + 1) % n));
    }
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through vertex 0
      if (SegmentsMeet(a, b, polygon[j], polygon[(j + 1) % n])) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s: the polygon is not simple (edges %d and %d meet)", field, i, j));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace lcplan::scene
