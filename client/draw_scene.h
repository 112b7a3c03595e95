// The request's world in --png pictures (client/draw.h): the occupancy patch as a translucent
// overlay, static obstacles filled (with their safety margin), moving obstacles as their tracks
// with a tick every second, and "snapshots": at a few times, each obstacle's shape and the
// robot's footprint at that same time, in one colour per time and labelled with it, so that a
// reader sees they never meet. Private to the client's drawing code.
#ifndef LCPLAN_CLIENT_DRAW_SCENE_H_
#define LCPLAN_CLIENT_DRAW_SCENE_H_

#include <vector>

#include "lcplan/image/image.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

// World metres -> pixel coordinates (y flipped: the image's row 0 is the map's top), from the
// map's origin (its bottom-left corner). The map area starts top_px below the picture's top.
struct Projection {
  double px_per_m;
  double height_px;  // of the map area
  map::MapOrigin origin;
  double top_px = 0.0;  // the map area's top edge in the picture
  double X(double x_m) const { return (x_m - origin.x_m) * px_per_m; }
  double Y(double y_m) const { return top_px + height_px - (y_m - origin.y_m) * px_per_m; }
};

// One point of the drawn path: time on the request's clock, position, heading and body speed.
struct PathPoint {
  double time_s, x_m, y_m, theta_rad, speed_mps;
};

// The times at which snapshots are drawn: 0 and then every round step (1, 2, 5, 10... s) up to
// end_s, at most about `count` of them; empty when end_s <= 0.
std::vector<double> SnapshotTimes(double end_s, int count);

// SnapshotTimes, and for each moving obstacle the time (to 0.1 s) at which the robot on `path`
// comes closest to it (its reference point), where a reader looks; regular times within a third
// of a step of one of those are dropped. Sorted.
std::vector<double> SnapshotTimesWithEncounters(const v1::PlanRequest& request,
                                                const std::vector<PathPoint>& path, double end_s,
                                                int count);

// The path's position at time t_s (linear between its points; held at its ends).
PathPoint PathAt(const std::vector<PathPoint>& path, double t_s);

// The patch as a translucent overlay (occupied orange, unknown violet, free a faint tint) with
// its border.
void DrawPatch(const v1::OccupancyGrid& patch, const Projection& p, image::Canvas* canvas);

// Static obstacles filled, their safety margin as a light band around them.
void DrawStaticObstacles(const v1::PlanRequest& request, const Projection& p,
                         image::Canvas* canvas);

// Each moving obstacle's track over [0, end_s]: its shape's reference point (disc centre, the
// polygon's vertex mean), a dot every second, the starting shape outlined.
void DrawTracks(const v1::PlanRequest& request, double end_s, const Projection& p,
                image::Canvas* canvas);

// At each of `times`, every moving obstacle's shape (unless it has not moved since the last
// snapshot that drew it: held) and the robot's footprint (radius_m) on `path`, in
// SnapshotColor(i, times.size()), with the time as a label.
void DrawSnapshots(const v1::PlanRequest& request, const std::vector<PathPoint>& path,
                   const std::vector<double>& times, double radius_m, const Projection& p,
                   image::Canvas* canvas);

// The colour of snapshot i of n (dark violet at the first, orange at the last).
image::Rgb SnapshotColor(size_t i, size_t n);

// The legend line for the world, from (x, y); returns nothing to draw when the request has no
// obstacles and no patch.
void DrawSceneLegend(double x, double y, const v1::PlanRequest& request,
                     const std::vector<double>& times, image::Canvas* canvas);

// True when the request has obstacles or a patch (the picture gets the extra legend line).
bool HasScene(const v1::PlanRequest& request);
// True when any obstacle moves.
bool HasMovingObstacles(const v1::PlanRequest& request);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_DRAW_SCENE_H_
