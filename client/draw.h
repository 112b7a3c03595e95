// --png: the map with the planned path and the robot's footprint along it.
// Uses core/image (cairo canvas, PNG or SVG) and core/mapfile's map readers only.
#ifndef LCPLAN_CLIENT_DRAW_H_
#define LCPLAN_CLIENT_DRAW_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/draw_scene.h"
#include "lcplan/image/image.h"
#include "lcplan/map/grid_map.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

// The colours of the map's cells: free cells are white.
inline constexpr image::Rgb kBlockedCellColor{60, 60, 60};
inline constexpr image::Rgb kUnknownCellColor{170, 170, 170};
// The path's colour when it is not coloured by speed.
inline constexpr image::Rgb kPathColor{40, 90, 220};

// The map a picture shows: its grid, and which of its blocked cells the file marks unknown (a
// ROS map or occupancy image in trinary mode: a value between free_thresh and occupied_thresh;
// MovingAI maps have none). `unknown` is empty or has one byte per cell (1: unknown), row-major
// with row 0 at the bottom, like GridMap::occupancy().
struct DrawnMap {
  map::GridMap grid;
  std::vector<uint8_t> unknown;
  size_t unknown_cells = 0;
};

// Reads `map_file` (a MovingAI .map or plain image at info.resolution_m and the map's origin, or a
// ROS map_server YAML). Errors: the reader's (naming the file), or kInvalidArgument when its size
// is not the server's map's (info.width_cells x info.height_cells, when given): then it is not
// the file the bundle was made from.
absl::StatusOr<DrawnMap> LoadDrawnMap(const std::string& map_file, const v1::MapInfo& info);

// A drawn picture and where the map lies in it.
struct PlanPicture {
  image::Canvas canvas;
  Projection projection;  // world metres -> the picture's pixels
};

// Draws the map in the map's frame, scaled to about 1024 px, with a header line above it (map,
// model, planner, outcome, cost, iterations: nothing covers the map) and under it a legend strip
// with a scale bar. Blocked cells are dark grey, unknown ones mid grey (with a legend entry when
// the map has any). The path is the answer's samples (the states the robot passes,
// Trajectory.samples) when it has them, else straight chords between the control-switch states
// (the legend says which); the footprint disc of info.radius_m at regular distances along it; the
// control-switch states as dots; the start (green) and the goal with its tolerance (red), each
// with its heading when it has one. For second-order models the path is coloured by the body's
// speed (viridis, 0 to model.wheel_speed_max_mps) with a colour bar, and the legend's path sample
// is that colour ramp. The request's world is drawn too (client/draw_scene.h): the occupancy
// patch as a translucent overlay, static obstacles filled, moving ones as their tracks with a dot
// every second, and at a few times each moving obstacle and the robot's footprint at that time in
// one colour, labelled.
PlanPicture DrawPlan(const DrawnMap& map, const v1::MapInfo& info, const v1::ModelInfo& model,
                     const v1::PlanRequest& request, const v1::PlanResponse& response);

// DrawPlan's picture written to out_path (.svg: SVG, else PNG). False with *error on failure.
bool WritePlanPicture(const DrawnMap& map, const v1::MapInfo& info, const v1::ModelInfo& model,
                      const v1::PlanRequest& request, const v1::PlanResponse& response,
                      const std::string& out_path, std::string* error);

// What the legend row shows.
struct LegendOptions {
  bool sampled = false;        // the path is the answer's samples (else chords between switches)
  bool by_speed = false;       // the path is coloured by speed: its sample is the viridis ramp
  bool unknown_cells = false;  // the map has unknown cells: an entry for them
};
// Legend entries in a row from (x, y) (the marks' centre line): a sample of each mark, then its
// label. The path's sample is the first mark, kLegendPathSamplePx wide from x.
inline constexpr double kLegendPathSamplePx = 36.0;
// Returns the x where the last label ends.
double DrawLegend(double x, double y, const LegendOptions& options, image::Canvas* canvas);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_DRAW_H_
