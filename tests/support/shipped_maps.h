// The shipped MovingAI maps (data/maps/<name>.map of the source tree) for tests: the grid, and
// its bundle built in memory with the default options (what `lcplan-prep bundle` writes).
// Requires LCPLAN_SOURCE_DIR (defined for every lcplan_test target) and a link to lcplan_bundle.
// Failures are returned (not asserted), naming the map.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_TESTS_SUPPORT_SHIPPED_MAPS_H_
#define LCPLAN_TESTS_SUPPORT_SHIPPED_MAPS_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/map/grid_map.h"

namespace lcplan::testing {

// data/maps/<name>.map, e.g. "Berlin_0_256".
inline absl::StatusOr<map::GridMap> LoadShippedMap(const std::string& name) {
  return map::LoadMovingAiMap(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + name + ".map");
}

// The bundle of data/maps/<name>.map with `options`.
inline absl::StatusOr<std::shared_ptr<const bundle::Bundle>> BuildShippedBundle(
    const std::string& name, const bundle::BundleOptions& options = {}) {
  absl::StatusOr<map::GridMap> grid = LoadShippedMap(name);
  if (!grid.ok()) return grid.status();
  return bundle::Bundle::Build(*std::move(grid), options);
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_SHIPPED_MAPS_H_
