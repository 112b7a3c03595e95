#include "lcplan/map/free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "absl/strings/str_cat.h"

namespace lcplan::map {

FreeSpace FreeSpace::Compute(const DistanceField& field, double radius_m) {
  FreeSpace fs;
  fs.frame_ = field.frame();
  fs.width_ = field.width();
  fs.height_ = field.height();
  fs.resolution_m_ = field.resolution_m();
  fs.radius_m_ = radius_m;
  const size_t cells = static_cast<size_t>(fs.width_) * fs.height_;
  fs.labels_.assign(cells, kNotFree);
  constexpr int32_t kUnvisited = -2;
  for (size_t i = 0; i < cells; ++i) {
    if (field.clearance_m(i) >= radius_m) fs.labels_[i] = kUnvisited;
  }
  std::vector<uint32_t> stack;
  for (size_t i = 0; i < cells; ++i) {
    if (fs.labels_[i] != kUnvisited) continue;
    const int32_t label = fs.component_count_++;
    int64_t size = 0;
    fs.labels_[i] = label;
    stack.push_back(static_cast<uint32_t>(i));
    while (!stack.empty()) {
      const uint32_t c = stack.back();
      stack.pop_back();
      ++size;
      const int col = static_cast<int>(c % fs.width_), row = static_cast<int>(c / fs.width_);
      const int nbr[4][2] = {{col + 1, row}, {col - 1, row}, {col, row + 1}, {col, row - 1}};
      for (const auto& n : nbr) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= fs.width_ || n[1] >= fs.height_) continue;
        const size_t j = static_cast<size_t>(n[1]) * fs.width_ + n[0];
        if (fs.labels_[j] == kUnvisited) {
          fs.labels_[j] = label;
          stack.push_back(static_cast<uint32_t>(j));
        }
      }
    }
    fs.component_sizes_.push_back(size);
  }
  return fs;
}

int32_t FreeSpace::Label(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return kNotFree;
  return labels_[static_cast<size_t>(row) * width_ + col];
}

int32_t FreeSpace::LabelAt(double x_m, double y_m) const {
  int col = 0, row = 0;
  if (!frame_.WorldToCell(x_m, y_m, &col, &row)) return kNotFree;
  return Label(col, row);
}

bool FreeSpace::SameComponent(double ax_m, double ay_m, double bx_m, double by_m) const {
  const int32_t a = LabelAt(ax_m, ay_m);
  return a != kNotFree && a == LabelAt(bx_m, by_m);
}

absl::StatusOr<double> FreeSpace::ShortestPathLengthM(double ax_m, double ay_m, double bx_m,
                                                      double by_m) const {
  const int32_t la = LabelAt(ax_m, ay_m), lb = LabelAt(bx_m, by_m);
  if (la == kNotFree) {
    return absl::InvalidArgumentError(
        absl::StrCat("start (", ax_m, ", ", ay_m, ") is not in the free space"));
  }
  if (lb == kNotFree) {
    return absl::InvalidArgumentError(
        absl::StrCat("goal (", bx_m, ", ", by_m, ") is not in the free space"));
  }
  if (la != lb) {
    return absl::NotFoundError(absl::StrCat("start (", ax_m, ", ", ay_m, ") and goal (", bx_m, ", ",
                                            by_m, ") are in different components"));
  }
  int ac = 0, ar = 0, bc = 0, br = 0;
  frame_.WorldToCell(ax_m, ay_m, &ac, &ar);  // both inside: LabelAt found them
  frame_.WorldToCell(bx_m, by_m, &bc, &br);
  const double end_pieces =
      std::hypot(ax_m - frame_.CellCenterX(ac), ay_m - frame_.CellCenterY(ar)) +
      std::hypot(bx_m - frame_.CellCenterX(bc), by_m - frame_.CellCenterY(br));
  const size_t target = static_cast<size_t>(br) * width_ + bc;
  // 16-connected moves: (dx, dy) and the cells their segment crosses besides the ends.
  struct Move {
    int dx, dy;
    double len;
    int n;          // number of intermediate cells
    int via[2][2];  // intermediate cell offsets
  };
  std::vector<Move> moves;
  for (int dx = -2; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      const int ax = std::abs(dx), ay = std::abs(dy);
      if ((ax == 0 && ay == 0) || (ax == 2 && ay != 1) || (ay == 2 && ax != 1)) continue;
      Move m{dx, dy, std::hypot(dx, dy), 0, {{0, 0}, {0, 0}}};
      const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
      if (ax == 1 && ay == 1) {
        m.n = 2;
        m.via[0][0] = sx;  // both orthogonal neighbours: 4-connected path stays free
        m.via[1][1] = sy;
      } else if (ax == 2) {
        m.n = 2;
        m.via[0][0] = sx;
        m.via[1][0] = sx;
        m.via[1][1] = sy;
      } else if (ay == 2) {
        m.n = 2;
        m.via[0][1] = sy;
        m.via[1][0] = sx;
        m.via[1][1] = sy;
      }
      moves.push_back(m);
    }
  }
  const size_t cells = labels_.size();
  std::vector<double> dist(cells, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, uint32_t>;  // (f = g + h, cell)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto h = [&](int c, int r) { return std::hypot(c - bc, r - br); };
  const size_t start = static_cast<size_t>(ar) * width_ + ac;
  dist[start] = 0.0;
  open.push({h(ac, ar), static_cast<uint32_t>(start)});
  while (!open.empty()) {
    const auto [f, cell] = open.top();
    open.pop();
    const int c = static_cast<int>(cell % width_), r = static_cast<int>(cell / width_);
    const double g = dist[cell];
    if (f > g + h(c, r) + 1e-9) continue;  // stale
    if (cell == target) return g * resolution_m_ + end_pieces;
    for (const Move& m : moves) {
      const int nc = c + m.dx, nr = r + m.dy;
      if (Label(nc, nr) == kNotFree) continue;
      bool ok = true;
      for (int k = 0; k < m.n && ok; ++k) ok = Label(c + m.via[k][0], r + m.via[k][1]) != kNotFree;
      if (!ok) continue;
      const size_t j = static_cast<size_t>(nr) * width_ + nc;
      const double ng = g + m.len;
      if (ng < dist[j]) {
        dist[j] = ng;
        open.push({ng + h(nc, nr), static_cast<uint32_t>(j)});
      }
    }
  }
  return absl::NotFoundError("no grid path between start and goal");
}

namespace {

// Union-find over cell indices (path halving, union by size).
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n), size_(n, 1) {
    for (size_t i = 0; i < n; ++i) parent_[i] = static_cast<uint32_t>(i);
  }
  uint32_t Find(uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void Union(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<uint32_t> parent_;
  std::vector<uint32_t> size_;
};

}  // namespace

absl::StatusOr<double> BottleneckClearanceM(const DistanceField& field, double ax_m, double ay_m,
                                            double bx_m, double by_m) {
  const int w = field.width(), h = field.height();
  const auto cell_of = [&](double x, double y, const char* which) -> absl::StatusOr<uint32_t> {
    int col = 0, row = 0;
    if (!field.frame().WorldToCell(x, y, &col, &row)) {
      return absl::InvalidArgumentError(absl::StrCat(which, " is outside the map"));
    }
    const uint32_t i = static_cast<uint32_t>(row * w + col);
    if (field.clearance_m(i) <= 0.0f) {
      return absl::InvalidArgumentError(absl::StrCat(which, " is in a blocked cell"));
    }
    return i;
  };
  absl::StatusOr<uint32_t> a = cell_of(ax_m, ay_m, "a"), b = cell_of(bx_m, by_m, "b");
  if (!a.ok()) return a.status();
  if (!b.ok()) return b.status();
  // Add cells from the widest down; the clearance at which a and b first join is the answer.
  std::vector<uint32_t> order;
  for (uint32_t i = 0; i < static_cast<uint32_t>(w) * h; ++i) {
    if (field.clearance_m(i) > 0.0f) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) {
    const float cx = field.clearance_m(x), cy = field.clearance_m(y);
    return cx != cy ? cx > cy : x < y;
  });
  DisjointSets sets(static_cast<size_t>(w) * h);
  std::vector<uint8_t> added(static_cast<size_t>(w) * h, 0);
  for (uint32_t i : order) {
    added[i] = 1;
    const int c = static_cast<int>(i % w), r = static_cast<int>(i / w);
    if (c > 0 && added[i - 1]) sets.Union(i, i - 1);
    if (c + 1 < w && added[i + 1]) sets.Union(i, i + 1);
    if (r > 0 && added[i - w]) sets.Union(i, i - w);
    if (r + 1 < h && added[i + w]) sets.Union(i, i + w);
    if (added[*a] && added[*b] && sets.Find(*a) == sets.Find(*b)) return field.clearance_m(i);
  }
  return 0.0;  // a and b lie in different components of the free cells
}

}  // namespace lcplan::map
