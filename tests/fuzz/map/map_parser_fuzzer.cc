// libFuzzer target: the MovingAI .map and .scen parsers never crash and either succeed with a
// consistent map or fail with kInvalidArgument.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lcplan/map/distance_field.h"
#include "lcplan/map/grid_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<lcplan::map::GridMap> m = lcplan::map::ParseMovingAiMap(text, "fuzz.map");
  if (m.ok()) {
    if (m->occupancy().size() != m->cell_count()) std::abort();
    if (m->cell_count() <= 4096) {
      const lcplan::map::DistanceField f = lcplan::map::DistanceField::Compute(*m);
      if (f.clearance().size() != m->cell_count()) std::abort();
    }
  } else if (m.status().code() != absl::StatusCode::kInvalidArgument) {
    std::abort();
  }
  (void)lcplan::map::ParseScenarios(text, "fuzz.scen");
  return 0;
}
