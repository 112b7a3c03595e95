// Plane geometry of the request's obstacles: distances to discs, segments and simple polygons,
// and the simple-polygon test. Pure functions; thread-safe.
#ifndef LCPLAN_CORE_SCENE_GEOMETRY_H_
#define LCPLAN_CORE_SCENE_GEOMETRY_H_

#include <span>
#include <string>

#include "absl/status/status.h"
#include "lcplan/scene/scene.h"

namespace lcplan::scene {

// Distance from p to the segment a-b, metres.
double SegmentDistance(Point p, Point a, Point b);
// True iff p lies inside the polygon or on its boundary (even-odd rule over its edges).
bool InsidePolygon(std::span<const Point> polygon, Point p);
// Distance from p to the polygon's region, metres: 0 inside or on the boundary, else the distance
// to its nearest edge. 1-Lipschitz in p.
double PolygonDistance(std::span<const Point> polygon, Point p);
// Twice the signed area (positive counter-clockwise).
double TwiceSignedArea(std::span<const Point> polygon);
// OK iff the polygon (>= 3 vertices, finite) is simple: non-zero area, no two non-adjacent edges
// meet, and no two adjacent edges overlap. INVALID_ARGUMENT "<field>: ..." naming the edges
// otherwise.
absl::Status CheckSimplePolygon(std::span<const Point> polygon, const std::string& field);

}  // namespace lcplan::scene

#endif  // LCPLAN_CORE_SCENE_GEOMETRY_H_
