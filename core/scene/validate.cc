// Scene::Create's checks of a SceneSpec, each error naming the field as the proto spells it.
#include "core/scene/validate.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/scene/geometry.h"

namespace lcplan::scene {
namespace {

// Largest |coordinate| of any obstacle position, metres (as map::kMaxAbsCoordinateM).
constexpr double kMaxAbsCoordinateM = 10000.0;
// Largest obstacle id, characters.
constexpr std::size_t kMaxIdChars = 64;
// Largest side of an occupancy patch, cells.
constexpr std::int64_t kMaxPatchSideCells = 8192;
// Smallest patch cell, metres (as map::kMinResolutionM).
constexpr double kMinPatchResolutionM = 1e-4;

absl::Status Invalid(const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", what));
}

absl::Status CheckCoordinate(const std::string& field, double v) {
  if (!std::isfinite(v)) return Invalid(field, "is not finite");
  if (std::abs(v) > kMaxAbsCoordinateM) {
    return Invalid(field, absl::StrFormat("%g m is beyond +-%g m", v, kMaxAbsCoordinateM));
  }
  return absl::OkStatus();
}

absl::Status CheckPoint(const std::string& field, Point p) {
  if (absl::Status s = CheckCoordinate(field + ".x_m", p.x_m); !s.ok()) return s;
  return CheckCoordinate(field + ".y_m", p.y_m);
}

absl::Status CheckId(const std::string& field, const std::string& id) {
  if (id.size() > kMaxIdChars) {
    return Invalid(field, absl::StrFormat("%d characters, at most %d", id.size(), kMaxIdChars));
  }
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return Invalid(field, "only [A-Za-z0-9._-] are allowed");
  }
  return absl::OkStatus();
}

absl::Status CheckShape(const std::string& field, const ObstacleSpec& o,
                        const SceneLimits& limits) {
  if (o.shape == ShapeKind::kDisc) {
    if (absl::Status s = CheckPoint(field + ".disc", o.centre); !s.ok()) return s;
    if (!std::isfinite(o.radius_m) || o.radius_m <= 0.0 || o.radius_m > kMaxAbsCoordinateM) {
      return Invalid(
          field + ".disc.radius_m",
          absl::StrFormat("must be finite, > 0 and <= %g, got %g", kMaxAbsCoordinateM, o.radius_m));
    }
    return absl::OkStatus();
  }
  const std::string vertices = field + ".polygon.vertices";
  const int n = static_cast<int>(o.vertices.size());
  if (n < 3 || n > limits.max_polygon_vertices) {
    return Invalid(vertices,
                   absl::StrFormat("%d vertices, need 3..%d", n, limits.max_polygon_vertices));
  }
  for (int i = 0; i < n; ++i) {
    if (absl::Status s = CheckPoint(absl::StrCat(vertices, "[", i, "]"), o.vertices[i]); !s.ok()) {
      return s;
    }
  }
  return CheckSimplePolygon(o.vertices, field + ".polygon");
}

absl::Status CheckSpeed(const std::string& field, double speed_mps, const SceneLimits& limits) {
  if (!(speed_mps <= limits.max_obstacle_speed_mps)) {
    return Invalid(field, absl::StrFormat("speed %g m/s is above %g m/s", speed_mps,
                                          limits.max_obstacle_speed_mps));
  }
  return absl::OkStatus();
}

absl::Status CheckPath(const std::string& field, const std::vector<TimedPoint>& path,
                       const SceneLimits& limits) {
  const std::string points = field + ".path.points";
  const int n = static_cast<int>(path.size());
  if (n < 1 || n > limits.max_path_points) {
    return Invalid(points, absl::StrFormat("%d points, need 1..%d", n, limits.max_path_points));
  }
  for (int i = 0; i < n; ++i) {
    const std::string p = absl::StrCat(points, "[", i, "]");
    if (!std::isfinite(path[i].t_s)) return Invalid(p + ".t_s", "is not finite");
    if (absl::Status s = CheckPoint(p, {path[i].x_m, path[i].y_m}); !s.ok()) return s;
    if (i == 0) continue;
    const double dt = path[i].t_s - path[i - 1].t_s;
    if (!(dt > 0.0)) {
      return Invalid(p + ".t_s", absl::StrFormat("%g s is not after the previous point's %g s",
                                                 path[i].t_s, path[i - 1].t_s));
    }
    const double d = std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m);
    if (absl::Status s = CheckSpeed(p, d / dt, limits); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status CheckObstacle(int index, const ObstacleSpec& o, const SceneLimits& limits) {
  const std::string field = absl::StrCat("obstacles[", index, "]");
  if (absl::Status s = CheckId(field + ".id", o.id); !s.ok()) return s;
  if (absl::Status s = CheckShape(field, o, limits); !s.ok()) return s;
  switch (o.motion) {
    case MotionKind::kStatic:
      return absl::OkStatus();
    case MotionKind::kVelocity:
      if (!std::isfinite(o.vx_mps)) return Invalid(field + ".velocity.vx_mps", "is not finite");
      if (!std::isfinite(o.vy_mps)) return Invalid(field + ".velocity.vy_mps", "is not finite");
      return CheckSpeed(field + ".velocity", std::hypot(o.vx_mps, o.vy_mps), limits);
    case MotionKind::kPath:
      return CheckPath(field, o.path, limits);
  }
  return absl::OkStatus();
}

absl::Status CheckPatchValues(const OccupancySpec& p) {
  for (std::size_t i = 0; i < p.data.size(); ++i) {
    if (p.data[i] < -1 || p.data[i] > 100) {
      return Invalid("occupancy.data",
                     absl::StrFormat("cell %d (column %d, row %d) is %d, not -1..100", i,
                                     static_cast<std::int64_t>(i) % p.width,
                                     static_cast<std::int64_t>(i) / p.width, p.data[i]));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckPatch(const OccupancySpec& p, const Box& map, const SceneLimits& limits) {
  if (absl::Status s = CheckCoordinate("occupancy.origin_x_m", p.origin_x_m); !s.ok()) return s;
  if (absl::Status s = CheckCoordinate("occupancy.origin_y_m", p.origin_y_m); !s.ok()) return s;
  if (!std::isfinite(p.resolution_m) || p.resolution_m < kMinPatchResolutionM) {
    return Invalid("occupancy.resolution_m", absl::StrFormat("must be finite and >= %g m, got %g",
                                                             kMinPatchResolutionM, p.resolution_m));
  }
  if (p.width < 1 || p.width > kMaxPatchSideCells || p.height < 1 ||
      p.height > kMaxPatchSideCells) {
    return Invalid("occupancy.width / occupancy.height",
                   absl::StrFormat("%d x %d cells, each side must be 1..%d", p.width, p.height,
                                   kMaxPatchSideCells));
  }
  if (p.width * p.height > limits.max_occupancy_cells) {
    return Invalid("occupancy", absl::StrFormat("%d cells, more than the server's limit of %d",
                                                p.width * p.height, limits.max_occupancy_cells));
  }
  if (static_cast<std::int64_t>(p.data.size()) != p.width * p.height) {
    return Invalid("occupancy.data", absl::StrFormat("%d values, width * height is %d",
                                                     p.data.size(), p.width * p.height));
  }
  if (p.occupied_threshold < 0 || p.occupied_threshold > 100) {
    return Invalid("occupancy.occupied_threshold",
                   absl::StrFormat("%d is outside 0..100", p.occupied_threshold));
  }
  const double x1 = p.origin_x_m + p.width * p.resolution_m;
  const double y1 = p.origin_y_m + p.height * p.resolution_m;
  if (!(x1 > map.x_min_m && p.origin_x_m < map.x_max_m && y1 > map.y_min_m &&
        p.origin_y_m < map.y_max_m)) {
    return Invalid("occupancy",
                   absl::StrFormat("the patch (x %g..%g m, y %g..%g m) lies wholly outside the "
                                   "map (x %g..%g m, y %g..%g m)",
                                   p.origin_x_m, x1, p.origin_y_m, y1, map.x_min_m, map.x_max_m,
                                   map.y_min_m, map.y_max_m));
  }
  return CheckPatchValues(p);
}

}  // namespace

absl::Status CheckSpec(const SceneSpec& spec, const Box& map, const SceneLimits& limits) {
  if (static_cast<int>(spec.obstacles.size()) > limits.max_obstacles) {
    return Invalid("obstacles", absl::StrFormat("%d obstacles, more than the server's limit of %d",
                                                spec.obstacles.size(), limits.max_obstacles));
  }
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    if (absl::Status s = CheckObstacle(static_cast<int>(i), spec.obstacles[i], limits); !s.ok()) {
      return s;
    }
  }
  if (!std::isfinite(spec.safety_margin_m) || spec.safety_margin_m < 0.0 ||
      spec.safety_margin_m > limits.max_safety_margin_m) {
    return Invalid("safety_margin_m",
                   absl::StrFormat("must be finite and in [0, %g] m, got %g",
                                   limits.max_safety_margin_m, spec.safety_margin_m));
  }
  if (spec.occupancy.has_value()) return CheckPatch(*spec.occupancy, map, limits);
  return absl::OkStatus();
}

}  // namespace lcplan::scene
