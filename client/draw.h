// --png: the map with the planned path and the robot's footprint along it.
// Uses core/image (cairo canvas, PNG or SVG) and core/mapfile's map readers only.
#ifndef LCPLAN_CLIENT_DRAW_H_
#define LCPLAN_CLIENT_DRAW_H_

#include <string>

#include "lcplan/v1/planner.pb.h"

namespace lcplan::client {

// Draws `map_file` (a MovingAI .map or plain image at info.resolution_m and origin, or a ROS
// map_server YAML) in the map's frame, scaled to about 1024 px, and under it a
// legend strip with a scale bar. The path is the answer's samples (the states the robot passes,
// Trajectory.samples) when it has them, else straight chords between the control-switch states
// (the legend says which); the footprint disc of info.radius_m at regular distances along it; the
// control-switch states as dots; the start (green) and the goal with its tolerance (red), each
// with its heading when it has one. For second-order models the path is coloured by the body's
// speed (viridis, 0 to model.wheel_speed_max_mps) with a colour bar. The request's world is
// drawn too (client/draw_scene.h): the occupancy patch as a translucent overlay, static obstacles
// filled, moving ones as their tracks with a dot every second, and at a few times each moving
// obstacle and the robot's footprint at that time in one colour, labelled. The format follows
// out_path's extension (.svg: SVG, else PNG). False with *error on failure.
bool DrawPlanPng(const std::string& map_file, const v1::MapInfo& info, const v1::ModelInfo& model,
                 const v1::PlanRequest& request, const v1::PlanResponse& response,
                 const std::string& out_path, std::string* error);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_DRAW_H_
