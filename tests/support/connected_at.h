// Test-only, independent of map::BottleneckClearanceM: whether two cells are joined by a
// 4-connected chain of cells whose centre clearance is >= a threshold (plain BFS).
#ifndef LCPLAN_TESTS_SUPPORT_CONNECTED_AT_H_
#define LCPLAN_TESTS_SUPPORT_CONNECTED_AT_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "lcplan/map/distance_field.h"

namespace lcplan::testing {

// True iff cell (ac, ar) reaches cell (bc, br) through 4-neighbours with clearance >= t_m.
inline bool ConnectedAt(const map::DistanceField& f, int ac, int ar, int bc, int br, double t_m) {
  const int w = f.width(), h = f.height();
  std::vector<uint8_t> seen(static_cast<size_t>(w) * h, 0);
  std::vector<std::pair<int, int>> stack;
  if (f.clearance_m(ac, ar) >= t_m) stack.push_back({ac, ar});
  seen[static_cast<size_t>(ar) * w + ac] = 1;
  while (!stack.empty()) {
    const auto [c, r] = stack.back();
    stack.pop_back();
    if (c == bc && r == br) return true;
    const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int nc = c + dc[k], nr = r + dr[k];
      if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
      const size_t i = static_cast<size_t>(nr) * w + nc;
      if (seen[i] || f.clearance_m(nc, nr) < t_m) continue;
      seen[i] = 1;
      stack.push_back({nc, nr});
    }
  }
  return false;
}

// The same for the cells containing two points, metres.
inline bool ConnectedAtPoints(const map::DistanceField& f, double ax_m, double ay_m, double bx_m,
                              double by_m, double t_m) {
  const double res = f.resolution_m();
  return ConnectedAt(f, static_cast<int>(ax_m / res), static_cast<int>(ay_m / res),
                     static_cast<int>(bx_m / res), static_cast<int>(by_m / res), t_m);
}

}  // namespace lcplan::testing

#endif  // LCPLAN_TESTS_SUPPORT_CONNECTED_AT_H_
