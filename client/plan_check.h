// `lcplan plan|stream --check`: the answer handed to the independent checker (client/check), with
// everything the request asked for: the map (its .map or ROS YAML file, read by the checker's own
// readers), the request's obstacles, safety margin and occupancy patch, its start and, for an
// exact solution, its goal. This file only converts the wire types into the checker's own; the
// checker shares no code with the planner or with this client.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_CLIENT_PLAN_CHECK_H_
#define LCPLAN_CLIENT_PLAN_CHECK_H_

#include <optional>
#include <string>

#include "client/check/trajectory_check.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

// The wire's trajectory, unchanged.
check::Trajectory CheckTrajectoryOf(const v1::Trajectory& trajectory);

// One obstacle as the checker describes it (no shape set: a polygon with no vertices).
check::Obstacle CheckObstacleOf(const v1::Obstacle& obstacle);

// The patch's blocked cells (a value of -1, or >= its threshold, 0 meaning 65; any value outside
// -1..100 counts as blocked too); none when it has no cells. REQUIRES: data has width * height
// bytes (else none).
std::optional<check::Grid> CheckPatchOf(const v1::OccupancyGrid& grid);

// The request in the checker's terms: start, obstacles, margin, patch, and the goal (with
// planner.proto's defaults: tolerance 0.5 m, heading tolerance pi/6) only when `with_goal`.
check::Request CheckRequestOf(const v1::PlanRequest& request, bool with_goal);

// The robot of `model` (system, track, speed and acceleration bounds) with footprint radius_m.
check::RobotModel CheckRobotOf(const v1::ModelInfo& model, double radius_m);

// Reads the map as the checker does: a MovingAI .map at info.resolution_m, or a ROS map YAML
// (PGM only). False with *error naming the file, or when its size is not the server's map's.
bool LoadCheckGrid(const std::string& map_file, const v1::MapInfo& info, check::Grid* grid,
                   std::string* error);

// Checks response.trajectory against the map, the request and the robot (radius: the map's
// MapInfo.radius_m, else the model's footprint); the goal only for an exact solution.
check::CheckResult CheckAnswer(const check::Grid& grid, const v1::MapInfo& info,
                               const v1::ModelInfo& model, const v1::PlanRequest& request,
                               const v1::PlanResponse& response);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_PLAN_CHECK_H_
