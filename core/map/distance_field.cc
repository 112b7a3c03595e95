#include "lcplan/map/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"

namespace lcplan::map {
namespace {

int64_t FloorDiv(int64_t n, int64_t d) {  // d > 0
  return n >= 0 ? n / d : -((-n + d - 1) / d);
}

// Cells whose nearest obstacle centre is more than this many cells away get the safe bound
// (centre distance - half the cell diagonal) instead of the exact distance to the squares: they
// are metres from any gap a robot must squeeze through.
constexpr int kExactCells = 32;
// A square whose centre is at distance d is at least d - sqrt(2) / 2 away and the nearest centre's
// square at most D - 1 / 2: only centres within D + (sqrt(2) - 1) / 2 can hold the nearest square.
constexpr double kAnnulusCells = 0.20710678118654757;

struct Offset {
  int dx = 0;
  int dy = 0;
  double square_distance = 0.0;  // cells, from the origin cell's centre to the offset cell
};

// Integer offsets within kExactCells + 1 cells, ordered by centre distance, and for each squared
// centre distance the first offset at or beyond it. Built once, immutable.
struct OffsetTable {
  std::vector<Offset> offsets;
  std::vector<int64_t> d2;
  std::vector<size_t> first_at;  // indexed by squared distance
  OffsetTable() {
    const int m = kExactCells + 1;
    for (int dy = -m; dy <= m; ++dy) {
      for (int dx = -m; dx <= m; ++dx) {
        const int64_t q = int64_t{dx} * dx + int64_t{dy} * dy;
        if (q > int64_t{m} * m) continue;
        const double ex = std::max(std::abs(dx) - 0.5, 0.0), ey = std::max(std::abs(dy) - 0.5, 0.0);
        offsets.push_back({dx, dy, std::hypot(ex, ey)});
        d2.push_back(q);
      }
    }
    std::vector<size_t> order(offsets.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d2[a] < d2[b]; });
    std::vector<Offset> o;
    std::vector<int64_t> q;
    for (size_t i : order) {
      o.push_back(offsets[i]);
      q.push_back(d2[i]);
    }
    offsets = std::move(o);
    d2 = std::move(q);
    first_at.assign(static_cast<size_t>(m) * m + 2, offsets.size());
    for (size_t i = offsets.size(); i-- > 0;) first_at[d2[i]] = i;
    for (size_t k = first_at.size() - 1; k-- > 0;)
      first_at[k] = std::min(first_at[k], first_at[k + 1]);
  }
};

const OffsetTable& Offsets() {
  static const OffsetTable table;
  return table;
}

// Distance, in cells, from the centre of free cell (col, row) to the nearest blocked or outside
// square, given the squared distance d2 > 0 to the nearest blocked/outside cell CENTRE.
double SquareClearanceCells(const GridMap& map, int col, int row, int64_t d2) {
  const double d = std::sqrt(static_cast<double>(d2));
  if (d > kExactCells) return d - std::sqrt(0.5);
  const OffsetTable& t = Offsets();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = t.first_at[d2]; i < t.offsets.size(); ++i) {
    if (static_cast<double>(t.d2[i]) > (d + kAnnulusCells) * (d + kAnnulusCells) + 1e-9) break;
    const Offset& o = t.offsets[i];
    const int c = col + o.dx, r = row + o.dy;
    if (!map.InBounds(c, r) || map.IsBlocked(c, r)) best = std::min(best, o.square_distance);
  }
  return best;
}

}  // namespace

// Meijster, Roerdink, Hesselink (2000) on the grid padded with a blocked ring, keeping the nearest
// obstacle of every cell (feature transform).
DistanceField DistanceField::Compute(const GridMap& map) {
  DistanceField f;
  f.frame_ = map.frame();
  const int pw = f.width() + 2, ph = f.height() + 2;
  const size_t padded = static_cast<size_t>(pw) * ph;
  // Phase 1: per padded column, distance to (and row of) the nearest obstacle in the column.
  std::vector<int32_t> g(padded), grow(padded);
  auto blocked = [&](int pc, int pr) { return map.IsBlocked(pc - 1, pr - 1); };
  for (int pc = 0; pc < pw; ++pc) {
    g[pc] = 0;
    grow[pc] = 0;
    for (int pr = 1; pr < ph; ++pr) {
      const size_t i = static_cast<size_t>(pr) * pw + pc;
      if (blocked(pc, pr)) {
        g[i] = 0;
        grow[i] = pr;
      } else {
        g[i] = g[i - pw] + 1;
        grow[i] = grow[i - pw];
      }
    }
    for (int pr = ph - 2; pr >= 0; --pr) {
      const size_t i = static_cast<size_t>(pr) * pw + pc;
      if (g[i + pw] + 1 < g[i]) {
        g[i] = g[i + pw] + 1;
        grow[i] = grow[i + pw];
      }
    }
  }
  // Phase 2: per map row, lower envelope of the column parabolas.
  f.feature_.resize(map.cell_count());
  f.clearance_m_.resize(map.cell_count());
  std::vector<int32_t> s(pw), t(pw);
  std::vector<int64_t> g2(pw);
  for (int pr = 1; pr < ph - 1; ++pr) {
    const size_t base = static_cast<size_t>(pr) * pw;
    for (int x = 0; x < pw; ++x) g2[x] = static_cast<int64_t>(g[base + x]) * g[base + x];
    auto fval = [&](int64_t x, int i) { return (x - i) * (x - i) + g2[i]; };
    int q = 0;
    s[0] = 0;
    t[0] = 0;
    for (int u = 1; u < pw; ++u) {
      while (q >= 0 && fval(t[q], s[q]) > fval(t[q], u)) --q;
      if (q < 0) {
        q = 0;
        s[0] = u;
      } else {
        const int64_t i = s[q];
        const int64_t w =
            1 + FloorDiv(static_cast<int64_t>(u) * u - i * i + g2[u] - g2[i], 2 * (u - i));
        if (w < pw) {
          ++q;
          s[q] = u;
          t[q] = static_cast<int32_t>(w);
        }
      }
    }
    const int row = pr - 1;
    for (int u = pw - 1; u >= 0; --u) {
      const int fc = s[q];
      if (u >= 1 && u <= f.width()) {
        const size_t cell = static_cast<size_t>(row) * f.width() + (u - 1);
        const int fr = grow[base + fc];
        f.feature_[cell] = static_cast<uint32_t>(fr) * pw + fc;
        const int64_t dx = u - fc, dy = pr - fr;
        const int64_t d2 = dx * dx + dy * dy;
        f.clearance_m_[cell] =
            d2 == 0
                ? 0.0f
                : static_cast<float>(SquareClearanceCells(map, u - 1, row, d2) * f.resolution_m());
      }
      if (u == t[q]) --q;
    }
  }
  return f;
}

absl::StatusOr<DistanceField> DistanceField::FromClearance(const GridFrame& frame,
                                                           std::vector<float> clearance_m) {
  const int width = frame.width(), height = frame.height();
  const size_t cells = static_cast<size_t>(std::max(width, 0)) * std::max(height, 0);
  if (width < 1 || height < 1 || clearance_m.size() != cells) {
    return absl::InvalidArgumentError(absl::StrCat("clearance_m has ", clearance_m.size(),
                                                   " entries, expected ", width, "x", height));
  }
  for (size_t i = 0; i < cells; ++i) {
    if (!std::isfinite(clearance_m[i]) || clearance_m[i] < 0.0f) {
      return absl::InvalidArgumentError(
          absl::StrCat("clearance_m[", i, "] = ", clearance_m[i], " is not a distance"));
    }
  }
  DistanceField f;
  f.frame_ = frame;
  f.clearance_m_ = std::move(clearance_m);
  return f;
}

int64_t DistanceField::squared_distance_cells(int col, int row) const {
  const Cell c = nearest_obstacle(col, row);
  const int64_t dx = c.col - col, dy = c.row - row;
  return dx * dx + dy * dy;
}

Cell DistanceField::nearest_obstacle(int col, int row) const {
  const uint32_t p = feature_[Index(col, row)];
  const int pw = width() + 2;
  return Cell{static_cast<int>(p % pw) - 1, static_cast<int>(p / pw) - 1};
}

}  // namespace lcplan::map
