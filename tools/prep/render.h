// Pictures of a map bundle: the map, the robot's free space, the medial axis and the vector fields
// (the paper's Figure "Medial axis and vector fields"), drawn with core/image.
#ifndef LCPLAN_TOOLS_PREP_RENDER_H_
#define LCPLAN_TOOLS_PREP_RENDER_H_

#include <optional>

#include "absl/status/statusor.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/image/image.h"

namespace lcplan::prep {

struct RenderOptions {
  // World rectangle to draw, metres (x0, y0, x1, y1); the whole map when empty.
  std::optional<std::array<double, 4>> region;
  // Goal (x, y), metres: adds the attractive and integrated panels.
  std::optional<std::array<double, 2>> goal;
  // Longest side of one panel, pixels.
  int panel_px = 720;
  // Arrow lattice spacing, pixels.
  int arrow_spacing_px = 18;
};

// One panel per field, side by side, with titles and a legend. Errors: kInvalidArgument for a
// region outside the map or a goal the vector fields reject.
absl::StatusOr<image::Canvas> RenderBundle(const bundle::Bundle& bundle,
                                           const RenderOptions& options);

// The colour key printed by `lcplan-prep render --help`.
extern const char kRenderLegend[];

}  // namespace lcplan::prep

#endif  // LCPLAN_TOOLS_PREP_RENDER_H_
