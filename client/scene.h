// What a request says about the world besides the map (lcplan.v1.PlanRequest fields 14-16), read
// from the files `lcplan plan|stream --obstacles FILE --occupancy FILE.yaml` name, and checked
// before any request is sent.
//
// An obstacle file is a subset of PlanRequest in its own field names, YAML or JSON:
//
//   safety_margin_m: 0.1                      # optional, metres, in [0, 5]
//   obstacles:
//     - id: kiosk                             # optional label
//       disc: {x_m: 10.0, y_m: 20.0, radius_m: 0.8}
//     - polygon: {vertices: [{x_m: 1, y_m: 1}, {x_m: 2, y_m: 1}, {x_m: 2, y_m: 2}]}
//     - disc: {x_m: 5, y_m: 5, radius_m: 0.3}
//       velocity: {vx_mps: 1.2, vy_mps: 0}   # constant velocity from t = 0
//     - disc: {x_m: 5, y_m: 5, radius_m: 0.3}
//       path: {points: [{t_s: 0, x_m: 5, y_m: 5}, {t_s: 4, x_m: 9, y_m: 5}]}
//
// JSON is parsed by protobuf's own JSON parser (so its field names and its errors are
// protobuf's; lowerCamelCase names are accepted as protobuf accepts them); YAML is converted to
// the same JSON first (plain scalars that read as numbers become numbers, true/false booleans,
// .nan/.inf NaN/Infinity; quoted scalars stay strings). Any other top-level key is an error
// naming it; so are a duplicate key and two shapes or two motions in one obstacle.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_CLIENT_SCENE_H_
#define LCPLAN_CLIENT_SCENE_H_

#include <string>
#include <string_view>

#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

enum class ObstacleFileFormat { kYaml, kJson };

// Limits the API fixes (planner.proto); the number of obstacles is the server's to limit.
inline constexpr int kMaxPolygonVertices = 256;
inline constexpr int kMaxPathPoints = 1024;
inline constexpr double kMaxPathSpeedMps = 50.0;
inline constexpr double kMaxSafetyMarginM = 5.0;
inline constexpr size_t kMaxObstacleIdChars = 64;

// Parses an obstacle file's text into request->obstacles and request->safety_margin_m (replacing
// them; nothing else of *request changes), then ValidateObstacles. False with *error starting
// with `source` (the file's name) and naming the key, line or field ("f.yaml:
// obstacles[1].path.points[2].t_s: ...").
bool ParseObstacles(std::string_view text, ObstacleFileFormat format, const std::string& source,
                    v1::PlanRequest* request, std::string* error);

// Reads `path` (.json: JSON; .yaml or .yml: YAML; anything else an error) and ParseObstacles.
bool LoadObstaclesFile(const std::string& path, v1::PlanRequest* request, std::string* error);

// The request's obstacles and safety margin against planner.proto's rules: every number finite;
// a shape (disc radius > 0; a simple polygon of 3..256 vertices: no two edges crossing or
// touching but neighbours at their shared vertex); a path of 1..1024 points with strictly
// increasing times and segment speeds <= 50 m/s; ids of <= 64 characters of [A-Za-z0-9._-];
// safety_margin_m in [0, 5]. Empty when valid, else the first problem with its field path
// ("obstacles[3].path.points[2].t_s: 1.5 is not after the previous point's 2").
std::string ValidateObstacles(const v1::PlanRequest& request);

// Reads a map_server-style YAML (core/mapfile's ParseRosMapYaml: image, resolution, origin,
// negate, occupied_thresh, free_thresh; mode trinary, the default) and the PGM or PNG it names
// into an OccupancyGrid: origin and resolution from the YAML, rows from the bottom, one value a
// cell: 100 occupied (p > occupied_thresh), 0 free (p < free_thresh), -1 unknown in between, with
// p = (255 - v) / 255 of the pixel's mean v (255 - v with negate), as map_server does.
// occupied_threshold stays 0 (the default). False with *error naming the file (a mode other than
// trinary is refused: a patch's cells are free, occupied or unknown).
bool LoadOccupancyFile(const std::string& yaml_path, v1::OccupancyGrid* grid, std::string* error);

// `--obstacles` and `--occupancy`: each file, when its path is not empty, into *request
// (LoadObstaclesFile; LoadOccupancyFile into request->occupancy). False with *error naming the
// file.
bool AddSceneFiles(const std::string& obstacles_path, const std::string& occupancy_path,
                   v1::PlanRequest* request, std::string* error);

// Where the obstacle's shape has moved to at time t_s on the request's clock (planner.proto:
// static none; a velocity (vx, vy) * t; a timed path held at its first point before it and at its
// last after it, linear in between), metres.
struct Offset {
  double dx_m = 0.0;
  double dy_m = 0.0;
};
Offset ObstacleOffsetAt(const v1::Obstacle& obstacle, double t_s);

// True when the obstacle moves (a velocity other than 0, or a path of >= 2 points).
bool IsMoving(const v1::Obstacle& obstacle);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_SCENE_H_
