#include "lcplan/medial/vector_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "absl/strings/str_cat.h"

namespace lcplan::medial {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

double Dist(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

Vec2 Normalized(Vec2 v) {
  const double n = std::sqrt(v.x * v.x + v.y * v.y);
  if (!(n > 1e-12)) return Vec2{};
  return Vec2{v.x / n, v.y / n};
}

}  // namespace

RepulsiveField ComputeRepulsiveField(const map::DistanceField& field) {
  RepulsiveField rep;
  const size_t cells = static_cast<size_t>(field.width()) * field.height();
  rep.x.assign(cells, 0.0f);
  rep.y.assign(cells, 0.0f);
  for (int r = 0; r < field.height(); ++r) {
    for (int c = 0; c < field.width(); ++c) {
      const map::Cell f = field.nearest_obstacle(c, r);
      const Vec2 v =
          Normalized(Vec2{static_cast<double>(c - f.col), static_cast<double>(r - f.row)});
      const size_t i = static_cast<size_t>(r) * field.width() + c;
      rep.x[i] = static_cast<float>(v.x);
      rep.y[i] = static_cast<float>(v.y);
    }
  }
  return rep;
}

VectorFields::VectorFields(const map::GridMap& map, const map::DistanceField& field,
                           const MedialGraph& graph, const RepulsiveField& repulsive,
                           const VectorFieldOptions& options)
    : map_(&map), field_(&field), graph_(&graph), repulsive_(&repulsive), options_(options) {
  buckets_x_ = (map.width() + bucket_cells_ - 1) / bucket_cells_;
  buckets_y_ = (map.height() + bucket_cells_ - 1) / bucket_cells_;
  const size_t buckets = static_cast<size_t>(buckets_x_) * buckets_y_;
  bucket_offsets_.assign(buckets + 1, 0);
  auto bucket_of = [&](const MedialNode& n) {
    const int c = static_cast<int>(n.cell % map.width()),
              r = static_cast<int>(n.cell / map.width());
    return static_cast<size_t>(r / bucket_cells_) * buckets_x_ + c / bucket_cells_;
  };
  for (const MedialNode& n : graph.nodes()) ++bucket_offsets_[bucket_of(n) + 1];
  for (size_t b = 0; b < buckets; ++b) bucket_offsets_[b + 1] += bucket_offsets_[b];
  bucket_nodes_.resize(graph.node_count());
  std::vector<uint32_t> fill(bucket_offsets_.begin(), bucket_offsets_.end() - 1);
  for (size_t i = 0; i < graph.node_count(); ++i) {
    bucket_nodes_[fill[bucket_of(graph.nodes()[i])]++] = static_cast<uint32_t>(i);
  }
}

Vec2 VectorFields::Repulsive(double x_m, double y_m) const {
  int c = 0, r = 0;
  if (!map_->WorldToCell(x_m, y_m, &c, &r)) return Vec2{};
  const size_t i = map_->Index(c, r);
  return Vec2{repulsive_->x[i], repulsive_->y[i]};
}

template <typename Fn>
void VectorFields::ForEachNodeNear(double x_m, double y_m, double radius_m, Fn&& fn) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !(radius_m >= 0.0) || radius_m > 1e6) return;
  const double bucket_m = bucket_cells_ * map_->resolution_m();
  // Buckets count from the map's origin.
  const double lx = map_->frame().LocalX(x_m), ly = map_->frame().LocalY(y_m);
  const int bx0 = std::max(0, static_cast<int>(std::floor((lx - radius_m) / bucket_m)));
  const int by0 = std::max(0, static_cast<int>(std::floor((ly - radius_m) / bucket_m)));
  const int bx1 =
      std::min(buckets_x_ - 1, static_cast<int>(std::floor((lx + radius_m) / bucket_m)));
  const int by1 =
      std::min(buckets_y_ - 1, static_cast<int>(std::floor((ly + radius_m) / bucket_m)));
  const double r2 = radius_m * radius_m;
  const std::vector<MedialNode>& nodes = graph_->nodes();
  for (int by = by0; by <= by1; ++by) {
    for (int bx = bx0; bx <= bx1; ++bx) {
      const size_t b = static_cast<size_t>(by) * buckets_x_ + bx;
      for (uint32_t k = bucket_offsets_[b]; k < bucket_offsets_[b + 1]; ++k) {
        const uint32_t id = bucket_nodes_[k];
        const double dx = nodes[id].x_m - x_m, dy = nodes[id].y_m - y_m;
        const double d2 = dx * dx + dy * dy;
        if (d2 <= r2) fn(id, d2);
      }
    }
  }
}

void VectorFields::NodesNear(double x_m, double y_m, double radius_m,
                             std::vector<uint32_t>* out) const {
  out->clear();
  ForEachNodeNear(x_m, y_m, radius_m, [out](uint32_t id, double) { out->push_back(id); });
}

// Supercover walk (Amanatides-Woo, both cells at exact corner crossings).
bool VectorFields::LineOfSight(double ax_m, double ay_m, double bx_m, double by_m) const {
  return LineOfSight(ax_m, ay_m, bx_m, by_m, nullptr);
}

bool VectorFields::LineOfSight(double ax_m, double ay_m, double bx_m, double by_m,
                               const PointBlockedFn* blocked) const {
  const map::GridFrame& f = map_->frame();
  const double inv = 1.0 / f.resolution_m();
  const double ax = f.LocalX(ax_m) * inv, ay = f.LocalY(ay_m) * inv, bx = f.LocalX(bx_m) * inv,
               by = f.LocalY(by_m) * inv;
  const int w = map_->width(), h = map_->height();
  if (!(ax >= 0 && ay >= 0 && ax < w && ay < h && bx >= 0 && by >= 0 && bx < w && by < h)) {
    return false;
  }
  const float r = static_cast<float>(radius_m());
  int c = static_cast<int>(ax), row = static_cast<int>(ay);
  const int ec = static_cast<int>(bx), er = static_cast<int>(by);
  auto ok = [&](int cc, int rr) {
    return cc >= 0 && rr >= 0 && cc < w && rr < h && field_->clearance_m(cc, rr) >= r &&
           (blocked == nullptr || !(*blocked)(f.CellCenterX(cc), f.CellCenterY(rr)));
  };
  if (!ok(c, row)) return false;
  const double dx = bx - ax, dy = by - ay;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double tdx = dx != 0 ? std::abs(1.0 / dx) : std::numeric_limits<double>::infinity();
  const double tdy = dy != 0 ? std::abs(1.0 / dy) : std::numeric_limits<double>::infinity();
  double tx = dx != 0 ? ((sx > 0 ? (c + 1 - ax) : (ax - c)) * tdx)
                      : std::numeric_limits<double>::infinity();
  double ty = dy != 0 ? ((sy > 0 ? (row + 1 - ay) : (ay - row)) * tdy)
                      : std::numeric_limits<double>::infinity();
  const int steps = std::abs(ec - c) + std::abs(er - row);
  for (int k = 0; k < steps && (c != ec || row != er); ++k) {
    if (std::abs(tx - ty) < 1e-12) {
      // Exactly through a corner: the segment only touches the two side cells at that point;
      // one of them must be clear (as for 4-connected free space).
      if (!ok(c + sx, row) && !ok(c, row + sy)) return false;
      c += sx;
      row += sy;
      tx += tdx;
      ty += tdy;
      ++k;
    } else if (tx < ty) {
      c += sx;
      tx += tdx;
    } else {
      row += sy;
      ty += tdy;
    }
    if (!ok(c, row)) return false;
  }
  return c == ec && row == er;
}

absl::Status VectorFields::CheckGoal(double goal_x_m, double goal_y_m) const {
  int c = 0, r = 0;
  if (!map_->WorldToCell(goal_x_m, goal_y_m, &c, &r)) {
    return absl::InvalidArgumentError(
        absl::StrCat("goal (", goal_x_m, ", ", goal_y_m, ") is outside the map ", map_->name()));
  }
  if (field_->clearance_m(c, r) < radius_m()) {
    return absl::InvalidArgumentError(
        absl::StrCat("goal (", goal_x_m, ", ", goal_y_m, ") has clearance ",
                     field_->clearance_m(c, r), " m, below the robot radius ", radius_m(), " m"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const AttractiveField>> VectorFields::ForGoal(
    double goal_x_m, double goal_y_m) const {
  if (absl::Status s = CheckGoal(goal_x_m, goal_y_m); !s.ok()) return s;
  const std::pair<double, double> key{goal_x_m, goal_y_m};
  {
    sync::MutexLock lock(&cache_mu_);
    for (auto it = cache_.begin(); it != cache_.end(); ++it) {
      if (it->first == key) {
        cache_.splice(cache_.begin(), cache_, it);
        return cache_.front().second;
      }
    }
  }
  std::shared_ptr<const AttractiveField> field = Compute(goal_x_m, goal_y_m, nullptr);
  sync::MutexLock lock(&cache_mu_);
  for (const auto& entry : cache_) {
    if (entry.first == key) return entry.second;  // another thread was faster
  }
  cache_.emplace_front(key, field);
  while (static_cast<int>(cache_.size()) > std::max(options_.cache_goals, 1)) cache_.pop_back();
  return field;
}

absl::StatusOr<std::shared_ptr<const AttractiveField>> VectorFields::ForGoal(
    double goal_x_m, double goal_y_m, PointBlockedFn blocked) const {
  if (!blocked) return ForGoal(goal_x_m, goal_y_m);
  if (absl::Status s = CheckGoal(goal_x_m, goal_y_m); !s.ok()) return s;
  return Compute(goal_x_m, goal_y_m, std::move(blocked));
}

std::shared_ptr<const AttractiveField> VectorFields::Compute(double gx, double gy,
                                                             PointBlockedFn blocked) const {
  std::shared_ptr<AttractiveField> af(new AttractiveField(this, gx, gy));
  af->blocked_ = std::move(blocked);
  const PointBlockedFn* extra = af->blocked_ ? &af->blocked_ : nullptr;
  af->cost_m_.assign(graph_->node_count(), kInf);
  // Nodes the extra obstacles block stay unreachable: the search never enters them.
  std::vector<uint8_t> closed(graph_->node_count(), 0);
  if (extra != nullptr) {
    for (size_t i = 0; i < graph_->node_count(); ++i) {
      const MedialNode& node = graph_->nodes()[i];
      closed[i] = (*extra)(node.x_m, node.y_m) ? 1 : 0;
    }
  }
  using Item = std::pair<float, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::vector<uint32_t> near;
  for (double radius = options_.goal_link_radius_m;; radius *= 2.0) {
    NodesNear(gx, gy, radius, &near);
    for (uint32_t n : near) {
      const MedialNode& node = graph_->nodes()[n];
      if (closed[n] || af->cost_m_[n] < kInf || !LineOfSight(gx, gy, node.x_m, node.y_m, extra)) {
        continue;
      }
      af->cost_m_[n] = static_cast<float>(std::hypot(node.x_m - gx, node.y_m - gy));
      open.push({af->cost_m_[n], n});
      ++af->goal_links_;
    }
    af->link_radius_m_ = radius;
    if (af->goal_links_ > 0 || radius >= options_.max_search_radius_m) break;
  }
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > af->cost_m_[n]) continue;
    for (const MedialGraph::Neighbor& nb : graph_->Neighbors(n)) {
      const float nd = d + nb.length_m;
      if (!closed[nb.node] && nd < af->cost_m_[nb.node]) {
        af->cost_m_[nb.node] = nd;
        open.push({nd, nb.node});
      }
    }
  }
  return af;
}

AttractiveField::AttractiveField(const VectorFields* fields, double gx, double gy)
    : fields_(fields), goal_x_m_(gx), goal_y_m_(gy) {}

bool AttractiveField::CellFree(double x_m, double y_m) const {
  const map::GridMap& map = fields_->map();
  int c = 0, r = 0;
  if (!map.WorldToCell(x_m, y_m, &c, &r) ||
      fields_->distance_field().clearance_m(c, r) < static_cast<float>(fields_->radius_m())) {
    return false;
  }
  return !blocked_ || !blocked_(map.CellCenterX(c), map.CellCenterY(r));
}

AttractiveField::Target AttractiveField::FindTarget(double x_m, double y_m) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return Target{};
  const VectorFieldOptions& opt = fields_->options();
  const double min_d = 0.5 * fields_->map().resolution_m();
  struct Cand {
    double key;
    double dist;
    int32_t node;  // -1: the goal
  };
  auto worse = [](const Cand& a, const Cand& b) {
    return a.key > b.key || (a.key == b.key && a.dist < b.dist);
  };
  std::vector<Cand> cands;
  cands.reserve(256);
  const double goal_d = Dist(goal_x_m_ - x_m, goal_y_m_ - y_m);
  const double min_d2 = min_d * min_d;
  for (double radius = opt.search_radius_m;; radius *= 2.0) {
    cands.clear();
    fields_->ForEachNodeNear(x_m, y_m, radius, [&](uint32_t n, double d2) {
      if (d2 < min_d2 || !(cost_m_[n] < kInf)) return;
      const double d = std::sqrt(d2);
      cands.push_back(Cand{cost_m_[n] + d, d, static_cast<int32_t>(n)});
    });
    // Nodes linked straight to the goal continue to the goal itself: it is a candidate within
    // the link radius too.
    if (goal_d <= std::max(radius, link_radius_m_)) cands.push_back(Cand{goal_d, goal_d, -1});
    std::make_heap(cands.begin(), cands.end(), worse);
    while (!cands.empty()) {
      std::pop_heap(cands.begin(), cands.end(), worse);
      const Cand c = cands.back();
      cands.pop_back();
      Target t;
      if (c.node < 0) {
        t.x_m = goal_x_m_;
        t.y_m = goal_y_m_;
        t.is_goal = true;
      } else {
        const MedialNode& node = fields_->graph().nodes()[c.node];
        t.x_m = node.x_m;
        t.y_m = node.y_m;
        t.node = c.node;
      }
      if (fields_->LineOfSight(x_m, y_m, t.x_m, t.y_m, blocked_ ? &blocked_ : nullptr)) {
        t.found = true;
        t.cost_m = c.key;
        return t;
      }
    }
    if (radius >= opt.max_search_radius_m) return Target{};
  }
}

Vec2 AttractiveField::Attractive(double x_m, double y_m) const {
  const Target t = FindTarget(x_m, y_m);
  if (!t.found) return Vec2{};
  return Normalized(Vec2{t.x_m - x_m, t.y_m - y_m});
}

Vec2 AttractiveField::Integrated(double x_m, double y_m, double w) const {
  w = std::clamp(w, 0.0, 1.0);
  const Vec2 rep = fields_->Repulsive(x_m, y_m);
  const Vec2 att = w < 1.0 ? Attractive(x_m, y_m) : Vec2{};
  return Normalized(Vec2{w * rep.x + (1.0 - w) * att.x, w * rep.y + (1.0 - w) * att.y});
}

MedialWaypoint AttractiveField::Waypoint(const dynamics::State& s, double reach_m) const {
  return Waypoint(s, reach_m, fields_->options().w);
}

MedialWaypoint AttractiveField::Waypoint(const dynamics::State& s, double reach_m, double w) const {
  MedialWaypoint out;
  out.x_m = s.x;
  out.y_m = s.y;
  out.heading_rad = s.theta;
  Vec2 u = Integrated(s.x, s.y, w);
  if (u.x == 0.0 && u.y == 0.0) u = Attractive(s.x, s.y);
  if ((u.x == 0.0 && u.y == 0.0) || !(reach_m > 0.0)) return out;

  const map::GridMap& map = fields_->map();
  const double res = map.resolution_m();
  auto near_axis = [&](double x, double y) {
    int c = 0, r = 0;
    if (!map.WorldToCell(x, y, &c, &r)) return false;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (fields_->graph().IsMedialCell(c + dc, r + dr)) return true;
      }
    }
    return false;
  };
  bool prev_on_axis = near_axis(s.x, s.y);
  double px = s.x, py = s.y;
  out.stop = WaypointStop::kReach;
  for (int k = 1;; ++k) {
    const double d = std::min(k * res, reach_m);
    const double x = s.x + d * u.x, y = s.y + d * u.y;
    if (!CellFree(x, y)) {
      out.stop = WaypointStop::kObstacle;
      break;
    }
    px = x;
    py = y;
    if (Dist(goal_x_m_ - x, goal_y_m_ - y) <= res &&
        Dist(goal_x_m_ - s.x, goal_y_m_ - s.y) <= reach_m) {
      px = goal_x_m_;
      py = goal_y_m_;
      out.stop = WaypointStop::kGoal;
      break;
    }
    const bool on_axis = near_axis(x, y);
    if (on_axis && !prev_on_axis) {
      out.stop = WaypointStop::kMedialAxis;
      break;
    }
    prev_on_axis = on_axis;
    if (d >= reach_m) break;
  }
  out.x_m = px;
  out.y_m = py;
  out.distance_m = std::hypot(px - s.x, py - s.y);
  Vec2 next = out.stop == WaypointStop::kGoal ? Vec2{} : Integrated(px, py, w);
  if (next.x == 0.0 && next.y == 0.0) next = Normalized(Vec2{px - s.x, py - s.y});
  if (next.x == 0.0 && next.y == 0.0) next = u;
  out.heading_rad = std::atan2(next.y, next.x);
  if (out.distance_m == 0.0) out.stop = WaypointStop::kObstacle;
  return out;
}

}  // namespace lcplan::medial
