// --png: the map with the planned path and the robot's footprint along it.
// Uses core/image (canvas + PNG) and core/map's MovingAI .map parser only.
#ifndef LCPLAN_CLIENT_DRAW_H_
#define LCPLAN_CLIENT_DRAW_H_

#include <string>

#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

// Draws `map_file` (a MovingAI .map, at info.resolution_m) scaled to about 1024 px, the start
// (green), the goal and its tolerance (red), the trajectory (blue) with the footprint disc of
// info.radius_m every ~robot length, and a caption. False with *error on failure.
bool DrawPlanPng(const std::string& map_file, const v1::MapInfo& info,
                 const v1::PlanRequest& request, const v1::PlanResponse& response,
                 const std::string& png_path, std::string* error);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_DRAW_H_
