// `lcplan drive --svg`: the run as an animated SVG (SMIL, self-contained: no scripts, no external
// references), played in real time of the simulation and looping: the map (blocked cells from the
// map file), every obstacle moving along its TRUE track (hidden until it appears), each true track
// as a faint line, the robot's footprint and heading, the current plan after each replan (blue;
// red for a moment after a switch), the driven path, a clock and the replan's outcome.
// With still_at_s the same picture frozen at that time, without animation (to look at one frame,
// e.g. through rsvg-convert).
#ifndef LCPLAN_CLIENT_DRIVE_ANIMATION_H_
#define LCPLAN_CLIENT_DRIVE_ANIMATION_H_

#include <optional>
#include <string>

#include "client/check/trajectory_check.h"
#include "client/drive/drive.h"
#include "client/drive/scenario.h"

namespace lcplan::client::drive {

// The SVG text.
std::string DriveSvg(const check::Grid& grid, const Scenario& scenario, const DriveLog& log,
                     const DriveReport& report, double radius_m, std::optional<double> still_at_s);

// Writes DriveSvg to path. False with *error naming the file.
bool WriteDriveSvg(const std::string& path, const check::Grid& grid, const Scenario& scenario,
                   const DriveLog& log, const DriveReport& report, double radius_m,
                   std::optional<double> still_at_s, std::string* error);

}  // namespace lcplan::client::drive

#endif  // LCPLAN_CLIENT_DRIVE_ANIMATION_H_
