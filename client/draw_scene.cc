#include "client/draw_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "client/scene.h"

namespace lcplan::client {
namespace {

constexpr image::Rgb kObstacle{190, 60, 40};
constexpr image::Rgb kObstacleEdge{110, 30, 20};
constexpr image::Rgb kMargin{245, 200, 190};
constexpr image::Rgb kTrack{120, 120, 120};
constexpr image::Rgb kPatchOccupied{235, 120, 0};
constexpr image::Rgb kPatchUnknown{140, 80, 210};
constexpr image::Rgb kPatchFree{0, 150, 200};
constexpr image::Rgb kInk{20, 20, 20};
constexpr double kTrackStepS = 0.1;  // the track's polyline resolution
constexpr double kTickS = 1.0;       // a dot on the track every this many seconds

std::vector<image::Point> PolygonPx(const v1::Polygon& polygon, Offset off, const Projection& p) {
  std::vector<image::Point> points;
  for (const v1::Point2& v : polygon.vertices()) {
    points.push_back({p.X(v.x_m() + off.dx_m), p.Y(v.y_m() + off.dy_m)});
  }
  return points;
}

// The shape's reference point (disc centre, the polygon's vertex mean) at offset 0.
void ReferencePoint(const v1::Obstacle& o, double* x_m, double* y_m) {
  if (o.has_disc()) {
    *x_m = o.disc().x_m();
    *y_m = o.disc().y_m();
    return;
  }
  *x_m = *y_m = 0.0;
  const int n = std::max(1, o.polygon().vertices_size());
  for (const v1::Point2& v : o.polygon().vertices()) {
    *x_m += v.x_m() / n;
    *y_m += v.y_m() / n;
  }
}

// The shape at `off`: filled with alpha when fill_alpha > 0, outlined thickness_px wide.
void DrawShape(const v1::Obstacle& o, Offset off, const Projection& p, image::Rgb fill,
               double fill_alpha, image::Rgb edge, double thickness_px, image::Canvas* canvas) {
  if (o.has_disc()) {
    const double x = p.X(o.disc().x_m() + off.dx_m), y = p.Y(o.disc().y_m() + off.dy_m);
    const double r = o.disc().radius_m() * p.px_per_m;
    if (fill_alpha > 0) canvas->Disc(x, y, r, fill, fill_alpha);
    canvas->Circle(x, y, r, edge, thickness_px);
    return;
  }
  const std::vector<image::Point> points = PolygonPx(o.polygon(), off, p);
  if (fill_alpha > 0) canvas->FillPolygon(points, fill, fill_alpha);
  canvas->Polyline(points, edge, thickness_px, /*closed=*/true);
}

// The shape grown by margin_m (its Minkowski sum with a disc), opaque.
void DrawMargin(const v1::Obstacle& o, double margin_m, const Projection& p,
                image::Canvas* canvas) {
  if (!(margin_m > 0)) return;
  if (o.has_disc()) {
    canvas->Disc(p.X(o.disc().x_m()), p.Y(o.disc().y_m()),
                 (o.disc().radius_m() + margin_m) * p.px_per_m, kMargin);
    return;
  }
  const std::vector<image::Point> points = PolygonPx(o.polygon(), {}, p);
  canvas->FillPolygon(points, kMargin);
  canvas->Polyline(points, kMargin, 2 * margin_m * p.px_per_m, /*closed=*/true);
}

// One run of equal cells in a patch row, drawn as one rectangle.
void DrawPatchRun(const v1::OccupancyGrid& g, int row, int col0, int col1, int8_t value,
                  const Projection& p, image::Canvas* canvas) {
  const image::Rgb color = value < 0 ? kPatchUnknown : value == 0 ? kPatchFree : kPatchOccupied;
  const double alpha = value == 0 ? 0.10 : 0.45;
  const double res = g.resolution_m();
  const double x0 = p.X(g.origin_x_m() + col0 * res), x1 = p.X(g.origin_x_m() + col1 * res);
  const double y_top = p.Y(g.origin_y_m() + (row + 1) * res);
  canvas->FillRect(x0, y_top, x1 - x0, res * p.px_per_m, color, alpha);
}

std::string SecondsLabel(double t_s) {
  char label[32];
  std::snprintf(label, sizeof(label), "%g s", std::round(t_s * 10) / 10);
  return label;
}

}  // namespace

std::vector<double> SnapshotTimes(double end_s, int count) {
  std::vector<double> times;
  if (!(end_s > 0) || count < 2) return times;
  const double target = end_s / (count - 1);
  double step = 1.0;
  for (double s : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0}) {
    step = s;
    if (s >= target) break;
  }
  for (double t = 0.0; t <= end_s + 1e-9; t += step) times.push_back(t);
  return times;
}

std::vector<double> SnapshotTimesWithEncounters(const v1::PlanRequest& request,
                                                const std::vector<PathPoint>& path, double end_s,
                                                int count) {
  std::vector<double> regular = SnapshotTimes(end_s, count);
  std::vector<double> encounters;
  for (const v1::Obstacle& o : request.obstacles()) {
    if (!IsMoving(o) || path.empty()) continue;
    double rx = 0, ry = 0;
    ReferencePoint(o, &rx, &ry);
    double best_t = 0.0, best_d = std::numeric_limits<double>::infinity();
    for (const PathPoint& q : path) {
      const Offset off = ObstacleOffsetAt(o, q.time_s);
      const double d = std::hypot(q.x_m - rx - off.dx_m, q.y_m - ry - off.dy_m);
      if (d < best_d) {
        best_d = d;
        best_t = q.time_s;
      }
    }
    encounters.push_back(std::round(best_t * 10) / 10);
  }
  const double step = regular.size() >= 2 ? regular[1] - regular[0] : end_s;
  std::vector<double> times = encounters;
  for (double t : regular) {
    const bool near = std::any_of(encounters.begin(), encounters.end(),
                                  [&](double e) { return std::abs(e - t) < step / 3; });
    if (!near) times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

PathPoint PathAt(const std::vector<PathPoint>& path, double t_s) {
  if (path.empty()) return {t_s, 0, 0, 0, 0};
  if (t_s <= path.front().time_s) return path.front();
  for (size_t i = 1; i < path.size(); ++i) {
    if (path[i].time_s < t_s) continue;
    const PathPoint &a = path[i - 1], &b = path[i];
    const double u = b.time_s > a.time_s ? (t_s - a.time_s) / (b.time_s - a.time_s) : 1.0;
    return {t_s, a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m),
            a.theta_rad + u * (b.theta_rad - a.theta_rad), a.speed_mps};
  }
  return path.back();
}

void DrawPatch(const v1::OccupancyGrid& g, const Projection& p, image::Canvas* canvas) {
  const int w = static_cast<int>(g.width()), h = static_cast<int>(g.height());
  if (w == 0 || h == 0 || g.data().size() != static_cast<size_t>(w) * h) return;
  for (int row = 0; row < h; ++row) {
    const char* cells = g.data().data() + static_cast<size_t>(row) * w;
    int start = 0;
    for (int col = 1; col <= w; ++col) {
      if (col < w && cells[col] == cells[start]) continue;
      DrawPatchRun(g, row, start, col, static_cast<int8_t>(cells[start]), p, canvas);
      start = col;
    }
  }
  const double res = g.resolution_m();
  const double x0 = p.X(g.origin_x_m()), y0 = p.Y(g.origin_y_m() + h * res);
  canvas->StrokeRect(x0, y0, w * res * p.px_per_m, h * res * p.px_per_m, kPatchUnknown, 1.5);
}

void DrawStaticObstacles(const v1::PlanRequest& request, const Projection& p,
                         image::Canvas* canvas) {
  for (const v1::Obstacle& o : request.obstacles()) {
    if (!IsMoving(o)) DrawMargin(o, request.safety_margin_m(), p, canvas);
  }
  for (const v1::Obstacle& o : request.obstacles()) {
    if (IsMoving(o)) continue;
    // A path of one point: held there, so static at that point.
    DrawShape(o, ObstacleOffsetAt(o, 0.0), p, kObstacle, 0.85, kObstacleEdge, 1.5, canvas);
  }
}

void DrawTracks(const v1::PlanRequest& request, double end_s, const Projection& p,
                image::Canvas* canvas) {
  for (const v1::Obstacle& o : request.obstacles()) {
    if (!IsMoving(o)) continue;
    double rx = 0, ry = 0;
    ReferencePoint(o, &rx, &ry);
    std::vector<double> times;
    for (double t = 0.0; t < end_s; t += kTrackStepS) times.push_back(t);
    times.push_back(end_s);
    if (o.has_path()) {
      for (const v1::TimedPoint& q : o.path().points()) {
        if (q.t_s() > 0 && q.t_s() < end_s) times.push_back(q.t_s());
      }
      std::sort(times.begin(), times.end());
    }
    std::vector<image::Point> track;
    for (double t : times) {
      const Offset off = ObstacleOffsetAt(o, t);
      track.push_back({p.X(rx + off.dx_m), p.Y(ry + off.dy_m)});
    }
    canvas->Polyline(track, kTrack, 2.0);
    for (double t = kTickS; t <= end_s + 1e-9; t += kTickS) {
      const Offset off = ObstacleOffsetAt(o, t);
      canvas->Disc(p.X(rx + off.dx_m), p.Y(ry + off.dy_m), 2.5, kTrack);
    }
    DrawShape(o, ObstacleOffsetAt(o, 0.0), p, kObstacle, 0.25, kObstacle, 1.0, canvas);
  }
}

image::Rgb SnapshotColor(size_t i, size_t n) {
  return image::Mix(image::Rgb{80, 20, 160}, image::Rgb{240, 120, 0},
                    n > 1 ? static_cast<double>(i) / (n - 1) : 0.0);
}

void DrawSnapshots(const v1::PlanRequest& request, const std::vector<PathPoint>& path,
                   const std::vector<double>& times, double radius_m, const Projection& p,
                   image::Canvas* canvas) {
  const image::TextStyle style{.size_px = 12.0, .bold = true};
  // Per obstacle, where the last snapshot drew it (a held obstacle is drawn once).
  std::vector<std::optional<Offset>> drawn(request.obstacles_size());
  for (size_t i = 0; i < times.size(); ++i) {
    const image::Rgb color = SnapshotColor(i, times.size());
    const std::string label = SecondsLabel(times[i]);
    for (int k = 0; k < request.obstacles_size(); ++k) {
      const v1::Obstacle& o = request.obstacles(k);
      if (!IsMoving(o)) continue;
      const Offset off = ObstacleOffsetAt(o, times[i]);
      if (drawn[k] && std::hypot(drawn[k]->dx_m - off.dx_m, drawn[k]->dy_m - off.dy_m) < 1e-9) {
        continue;
      }
      drawn[k] = off;
      DrawShape(o, off, p, color, 0.35, color, 2.0, canvas);
      double rx = 0, ry = 0;
      ReferencePoint(o, &rx, &ry);
      canvas->Text(p.X(rx + off.dx_m) + 6, p.Y(ry + off.dy_m) - 16, label, color, style);
    }
    if (path.empty()) continue;
    const PathPoint r = PathAt(path, times[i]);
    const double x = p.X(r.x_m), y = p.Y(r.y_m), rad = radius_m * p.px_per_m;
    canvas->Disc(x, y, rad, color, 0.2);
    canvas->Circle(x, y, rad, color, 2.5);
    canvas->Text(x + rad + 2, y + 2, label, color, style);
  }
}

bool HasScene(const v1::PlanRequest& request) {
  return request.obstacles_size() > 0 || request.occupancy().width() > 0;
}

bool HasMovingObstacles(const v1::PlanRequest& request) {
  return std::any_of(request.obstacles().begin(), request.obstacles().end(),
                     [](const v1::Obstacle& o) { return IsMoving(o); });
}

void DrawSceneLegend(double x, double y, const v1::PlanRequest& request,
                     const std::vector<double>& times, image::Canvas* canvas) {
  if (!HasScene(request)) return;
  const image::TextStyle style{.size_px = 14.0};
  const auto label = [&](const std::string& text) {
    canvas->Text(x, y - 8, text, kInk, style);
    x += canvas->MeasureText(text, style).width_px + 22;
  };
  if (request.obstacles_size() > 0) {
    canvas->Disc(x + 8, y, 8, kObstacle, 0.85);
    x += 22;
    label(request.safety_margin_m() > 0 ? "obstacle (pink: margin)" : "obstacle");
  }
  if (HasMovingObstacles(request)) {
    canvas->Line(x, y, x + 26, y, kTrack, 2.0);
    canvas->Disc(x + 13, y, 2.5, kTrack);
    x += 32;
    label("track (dot every 1 s)");
    for (size_t i = 0; i < times.size(); ++i) {
      canvas->Circle(x + 7, y, 7, SnapshotColor(i, times.size()), 2.5);
      x += 18;
    }
    label("obstacle and robot at one time");
  }
  if (request.occupancy().width() > 0) {
    canvas->FillRect(x, y - 7, 14, 14, kPatchOccupied, 0.45);
    canvas->FillRect(x + 16, y - 7, 14, 14, kPatchUnknown, 0.45);
    x += 36;
    label("patch: occupied, unknown");
  }
}

}  // namespace lcplan::client
