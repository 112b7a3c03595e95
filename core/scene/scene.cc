#include "lcplan/scene/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/scene/geometry.h"
#include "core/scene/validate.h"

namespace lcplan::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Side of an index cell, metres, at least (larger on large maps, see kMaxIndexCells).
constexpr double kIndexCellM = 2.0;
// Cells of one index table, at most.
constexpr double kMaxIndexCells = 65536.0;
// Time slab of the index, seconds, at least.
constexpr double kSlabS = 1.0;
// Offsets of all the index's tables together, at most (16 MiB of them).
constexpr double kMaxIndexEntries = 4.0 * 1024 * 1024;
// The patch's distances are exact up to this far beyond the robot's radius, metres; farther is
// reported as this (every use needs only >= radius + top speed * step).
constexpr double kPatchReachM = 0.5;

Box Union(Box a, const Box& b) {
  a.x_min_m = std::min(a.x_min_m, b.x_min_m);
  a.x_max_m = std::max(a.x_max_m, b.x_max_m);
  a.y_min_m = std::min(a.y_min_m, b.y_min_m);
  a.y_max_m = std::max(a.y_max_m, b.y_max_m);
  return a;
}

Box Shifted(Box b, Point d) {
  return {b.x_min_m + d.x_m, b.x_max_m + d.x_m, b.y_min_m + d.y_m, b.y_max_m + d.y_m};
}

Box Inflated(Box b, double by_m) {
  return {b.x_min_m - by_m, b.x_max_m + by_m, b.y_min_m - by_m, b.y_max_m + by_m};
}

}  // namespace

// One obstacle: its shape where it is given (offset 0) and its motion as a track of offsets.
struct Scene::Body {
  int spec_index = 0;
  std::string id;
  ShapeKind shape = ShapeKind::kDisc;
  Point centre;
  double radius_m = 0.0;
  std::vector<Point> vertices;
  Box box;                        // the shape's bounding box at offset 0
  std::vector<TimedPoint> track;  // offsets (t, dx, dy), t increasing; empty: static
  double speed_mps = 0.0;         // top speed over the track
  double margin_m = 0.0;          // safety margin kept from it (SceneSpec::start may lower it)

  bool moving() const { return !track.empty(); }

  // The shape's offset at time t: held before the first and after the last point.
  Point Offset(double t_s) const {
    if (track.empty() || t_s <= track.front().t_s) return {0.0, 0.0};
    if (t_s >= track.back().t_s) return {track.back().x_m, track.back().y_m};
    auto it = std::upper_bound(track.begin(), track.end(), t_s,
                               [](double t, const TimedPoint& p) { return t < p.t_s; });
    const TimedPoint& b = *it;
    const TimedPoint& a = *(it - 1);
    const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
    return {a.x_m + s * (b.x_m - a.x_m), a.y_m + s * (b.y_m - a.y_m)};
  }

  // Distance from (x, y) to the shape at time t, metres (disc: signed; polygon: 0 inside).
  double Distance(double x_m, double y_m, double t_s) const {
    const Point d = Offset(t_s);
    const Point p{x_m - d.x_m, y_m - d.y_m};
    if (shape == ShapeKind::kDisc) {
      // sqrt, not hypot: this runs for every candidate of every planner step.
      const double dx = p.x_m - centre.x_m, dy = p.y_m - centre.y_m;
      return std::sqrt(dx * dx + dy * dy) - radius_m;
    }
    return PolygonDistance(vertices, p);
  }

  // The box the shape sweeps during [t0, t1].
  Box Swept(double t0_s, double t1_s) const {
    Box b = Union(Shifted(box, Offset(t0_s)), Shifted(box, Offset(t1_s)));
    for (const TimedPoint& p : track) {
      if (p.t_s > t0_s && p.t_s < t1_s) b = Union(b, Shifted(box, {p.x_m, p.y_m}));
    }
    return b;
  }
};

// Obstacle lists per (time slab, cell), CSR: items[offsets[c] .. offsets[c + 1]) for cell c.
struct Scene::Index {
  struct Table {
    std::vector<std::uint32_t> offsets;
    std::vector<std::uint32_t> items;
  };
  double x0_m = 0.0, y0_m = 0.0, cell_m = kIndexCellM;
  int nx = 1, ny = 1;
  double slab_s = kSlabS;
  int slabs = 0;              // moving[k] covers [k * slab_s, (k + 1) * slab_s)
  Table statics;              // the static obstacles
  std::vector<Table> moving;  // slabs + 1 tables; the last covers t >= slabs * slab_s

  int CellX(double x_m) const {
    return std::clamp(static_cast<int>(std::floor((x_m - x0_m) / cell_m)), 0, nx - 1);
  }
  int CellY(double y_m) const {
    return std::clamp(static_cast<int>(std::floor((y_m - y0_m) / cell_m)), 0, ny - 1);
  }
  std::size_t Cell(double x_m, double y_m) const {
    return static_cast<std::size_t>(CellY(y_m)) * nx + CellX(x_m);
  }
  const Table* MovingAt(double t_s) const {
    if (moving.empty()) return nullptr;
    const double k = std::floor(t_s / slab_s);
    return &moving[static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(slabs)))];
  }

  // A table listing body b in every cell its box overlaps.
  Table Build(const std::vector<std::pair<std::uint32_t, Box>>& boxes) const {
    Table t;
    t.offsets.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
    auto for_cells = [this](const Box& b, auto&& fn) {
      if (b.x_max_m < x0_m || b.y_max_m < y0_m || b.x_min_m > x0_m + nx * cell_m ||
          b.y_min_m > y0_m + ny * cell_m) {
        return;
      }
      for (int cy = CellY(b.y_min_m); cy <= CellY(b.y_max_m); ++cy) {
        for (int cx = CellX(b.x_min_m); cx <= CellX(b.x_max_m); ++cx) {
          fn(static_cast<std::size_t>(cy) * nx + cx);
        }
      }
    };
    for (const auto& [body, box] : boxes)
      for_cells(box, [&t](std::size_t c) { ++t.offsets[c + 1]; });
    for (std::size_t c = 1; c < t.offsets.size(); ++c) t.offsets[c] += t.offsets[c - 1];
    t.items.resize(t.offsets.back());
    std::vector<std::uint32_t> fill(t.offsets.begin(), t.offsets.end() - 1);
    for (const auto& [body, box] : boxes) {
      for_cells(box, [&](std::size_t c) { t.items[fill[c]++] = body; });
    }
    return t;
  }
};

// The occupancy patch: the squared distance, in cells, from every cell centre of the padded grid
// to the nearest blocked cell centre (Felzenszwalb and Huttenlocher's exact transform). With
// blocked cells as full squares, the distance from p to the nearest one is at least
// D(c) - |p - c| - res * sqrt(2) / 2 for any cell centre c (D: centre distance), and Clearance
// takes the best of the four centres around p, capped at cap_m.
struct Scene::Patch {
  double x0_m = 0.0, y0_m = 0.0, res_m = 0.05;  // the padded grid's lower-left corner and cell
  int w = 0, h = 0;
  std::vector<double> dist_m;  // centre distance to the nearest blocked centre (huge: none)
  Box near;                    // beyond it every distance is >= cap_m
  double cap_m = 0.0;

  double Clearance(double x_m, double y_m) const {
    if (x_m < near.x_min_m || x_m > near.x_max_m || y_m < near.y_min_m || y_m > near.y_max_m) {
      return cap_m;
    }
    const double fx = (x_m - x0_m) / res_m - 0.5, fy = (y_m - y0_m) / res_m - 0.5;
    const int c0 = static_cast<int>(std::floor(fx)), r0 = static_cast<int>(std::floor(fy));
    double best = -kInf;
    for (int r = r0; r <= r0 + 1; ++r) {
      for (int c = c0; c <= c0 + 1; ++c) {
        if (c < 0 || r < 0 || c >= w || r >= h) continue;
        const double cx = x0_m + (c + 0.5) * res_m, cy = y0_m + (r + 0.5) * res_m;
        best = std::max(best, dist_m[static_cast<std::size_t>(r) * w + c] -
                                  std::sqrt((x_m - cx) * (x_m - cx) + (y_m - cy) * (y_m - cy)));
      }
    }
    return std::min(best - res_m * std::sqrt(0.5), cap_m);
  }
};

namespace {

// "No blocked cell": a squared distance far beyond any grid (finite, so the parabola
// intersections below stay finite).
constexpr double kFar = 1e30;

// One line of the 1-D squared distance transform (Felzenszwalb and Huttenlocher 2012):
// f[i] <- min_j (f[j] + (i - j)^2). v, z: scratch of at least n and n + 1 entries.
void DistanceTransform1D(std::vector<double>* f, std::vector<int>* v, std::vector<double>* z) {
  const int n = static_cast<int>(f->size());
  const std::vector<double>& in = *f;
  auto parabola_meet = [&in](int q, int p) {
    return ((in[q] + static_cast<double>(q) * q) - (in[p] + static_cast<double>(p) * p)) /
           (2.0 * (q - p));
  };
  int k = 0;
  (*v)[0] = 0;
  (*z)[0] = -kInf;
  (*z)[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s = parabola_meet(q, (*v)[k]);
    while (k > 0 && s <= (*z)[k]) {
      --k;
      s = parabola_meet(q, (*v)[k]);
    }
    ++k;
    (*v)[k] = q;
    (*z)[k] = s;
    (*z)[k + 1] = kInf;
  }
  std::vector<double> d(static_cast<std::size_t>(n));
  k = 0;
  for (int q = 0; q < n; ++q) {
    while ((*z)[k + 1] < q) ++k;
    const int p = (*v)[k];
    d[q] = static_cast<double>(q - p) * (q - p) + in[p];
  }
  *f = std::move(d);
}

// Squared centre distances (cells^2) of a w x h grid to its blocked cells, row-major.
std::vector<double> SquaredDistances(const std::vector<std::uint8_t>& blocked, int w, int h) {
  std::vector<double> g(blocked.size());
  for (std::size_t i = 0; i < blocked.size(); ++i) g[i] = blocked[i] ? 0.0 : kFar;
  const int n = std::max(w, h);
  std::vector<double> line;
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<double> z(static_cast<std::size_t>(n) + 1);
  for (int c = 0; c < w; ++c) {  // columns
    line.resize(static_cast<std::size_t>(h));
    for (int r = 0; r < h; ++r) line[r] = g[static_cast<std::size_t>(r) * w + c];
    DistanceTransform1D(&line, &v, &z);
    for (int r = 0; r < h; ++r) g[static_cast<std::size_t>(r) * w + c] = line[r];
  }
  for (int r = 0; r < h; ++r) {  // rows
    line.assign(g.begin() + static_cast<long>(r) * w, g.begin() + static_cast<long>(r + 1) * w);
    DistanceTransform1D(&line, &v, &z);
    std::copy(line.begin(), line.end(), g.begin() + static_cast<long>(r) * w);
  }
  return g;
}

}  // namespace

namespace {

// The body of spec `o`, with its velocity turned into a track that ends once the shape can no
// longer reach the map (held there, outside, it changes nothing).
Scene::Body MakeBody(int index, const ObstacleSpec& o, const Box& map, double reach_m) {
  Scene::Body b;
  b.spec_index = index;
  b.id = o.id;
  b.shape = o.shape;
  b.centre = o.centre;
  b.radius_m = o.radius_m;
  b.vertices = o.vertices;
  if (o.shape == ShapeKind::kDisc) {
    b.box = {o.centre.x_m - o.radius_m, o.centre.x_m + o.radius_m, o.centre.y_m - o.radius_m,
             o.centre.y_m + o.radius_m};
  } else {
    b.box = {kInf, -kInf, kInf, -kInf};
    for (const Point& p : o.vertices) b.box = Union(b.box, {p.x_m, p.x_m, p.y_m, p.y_m});
  }
  if (o.motion == MotionKind::kVelocity && (o.vx_mps != 0.0 || o.vy_mps != 0.0)) {
    const Box far = Inflated(map, reach_m);
    auto exit_time = [](double v, double lo, double hi, double far_lo, double far_hi) {
      if (v > 0.0) return (far_hi - lo) / v;
      if (v < 0.0) return (far_lo - hi) / v;
      return kInf;
    };
    const double t_exit = std::max(
        1e-3,
        std::min(exit_time(o.vx_mps, b.box.x_min_m, b.box.x_max_m, far.x_min_m, far.x_max_m),
                 exit_time(o.vy_mps, b.box.y_min_m, b.box.y_max_m, far.y_min_m, far.y_max_m)));
    b.track = {{0.0, 0.0, 0.0}, {t_exit, o.vx_mps * t_exit, o.vy_mps * t_exit}};
    b.speed_mps = std::hypot(o.vx_mps, o.vy_mps);
  } else if (o.motion == MotionKind::kPath && o.path.size() > 1) {
    const TimedPoint& p0 = o.path.front();
    for (const TimedPoint& p : o.path) b.track.push_back({p.t_s, p.x_m - p0.x_m, p.y_m - p0.y_m});
    for (std::size_t i = 1; i < o.path.size(); ++i) {
      const TimedPoint &a = o.path[i - 1], &c = o.path[i];
      b.speed_mps =
          std::max(b.speed_mps, std::hypot(c.x_m - a.x_m, c.y_m - a.y_m) / (c.t_s - a.t_s));
    }
  }
  return b;
}

}  // namespace

std::string ContactName(const Contact& contact) {
  if (contact.obstacle < 0) return "the occupancy patch";
  return contact.id.empty()
             ? absl::StrCat("request obstacle ", contact.obstacle)
             : absl::StrCat("request obstacle ", contact.obstacle, " ('", contact.id, "')");
}

Scene::Scene(RobotDisc robot) : robot_(robot) {}
Scene::~Scene() = default;

std::size_t Scene::obstacle_count() const { return bodies_.size(); }

namespace {

// The index over `bodies` for `map`; inflate: how far from a box a step's first state may be
// and still meet the obstacle during the step (radius + margin + one step of the robot).
std::unique_ptr<Scene::Index> BuildIndex(const std::vector<Scene::Body>& bodies, const Box& map,
                                         double inflate_m, double step_s) {
  auto index = std::make_unique<Scene::Index>();
  Scene::Index& ix = *index;
  const double w = map.x_max_m - map.x_min_m, h = map.y_max_m - map.y_min_m;
  ix.cell_m = std::max(kIndexCellM, std::sqrt(w * h / kMaxIndexCells));
  ix.x0_m = map.x_min_m;
  ix.y0_m = map.y_min_m;
  ix.nx = std::max(1, static_cast<int>(std::ceil(w / ix.cell_m)));
  ix.ny = std::max(1, static_cast<int>(std::ceil(h / ix.cell_m)));
  std::vector<std::pair<std::uint32_t, Box>> statics;
  double t_end = 0.0;
  for (std::uint32_t i = 0; i < bodies.size(); ++i) {
    if (!bodies[i].moving()) statics.push_back({i, Inflated(bodies[i].box, inflate_m)});
    if (bodies[i].moving()) t_end = std::max(t_end, bodies[i].track.back().t_s);
  }
  ix.statics = ix.Build(statics);
  if (statics.size() == bodies.size()) return index;
  const double cells = static_cast<double>(ix.nx) * ix.ny + 1.0;
  const double max_slabs = std::max(1.0, std::floor(kMaxIndexEntries / cells) - 1.0);
  ix.slab_s = std::max(kSlabS, t_end / max_slabs);
  ix.slabs = static_cast<int>(std::ceil(t_end / ix.slab_s));
  for (int k = 0; k <= ix.slabs; ++k) {
    const double t0 = k * ix.slab_s;
    const double t1 = k < ix.slabs ? (k + 1) * ix.slab_s + step_s : kInf;
    std::vector<std::pair<std::uint32_t, Box>> boxes;
    for (std::uint32_t i = 0; i < bodies.size(); ++i) {
      if (!bodies[i].moving()) continue;
      const Box swept =
          t1 == kInf ? Shifted(bodies[i].box, bodies[i].Offset(kInf)) : bodies[i].Swept(t0, t1);
      boxes.push_back({i, Inflated(swept, inflate_m)});
    }
    ix.moving.push_back(ix.Build(boxes));
  }
  return index;
}

std::unique_ptr<Scene::Patch> BuildPatch(const OccupancySpec& p, double radius_m) {
  auto patch = std::make_unique<Scene::Patch>();
  patch->cap_m = radius_m + kPatchReachM;
  patch->res_m = p.resolution_m;
  // Free padding wide enough that every point of `near` has its four cell centres in the grid.
  const int pad = static_cast<int>(std::ceil(patch->cap_m / p.resolution_m)) + 2;
  patch->w = static_cast<int>(p.width) + 2 * pad;
  patch->h = static_cast<int>(p.height) + 2 * pad;
  patch->x0_m = p.origin_x_m - pad * p.resolution_m;
  patch->y0_m = p.origin_y_m - pad * p.resolution_m;
  const int threshold =
      p.occupied_threshold == 0 ? kDefaultOccupiedThreshold : p.occupied_threshold;
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(patch->w) * patch->h, 0);
  for (std::int64_t r = 0; r < p.height; ++r) {
    for (std::int64_t c = 0; c < p.width; ++c) {
      const std::int8_t v = p.data[static_cast<std::size_t>(r * p.width + c)];
      blocked[static_cast<std::size_t>(r + pad) * patch->w + (c + pad)] =
          (v < 0 || v >= threshold) ? 1 : 0;
    }
  }
  const std::vector<double> d2 = SquaredDistances(blocked, patch->w, patch->h);
  patch->dist_m.resize(d2.size());
  for (std::size_t i = 0; i < d2.size(); ++i) {
    patch->dist_m[i] = std::sqrt(d2[i]) * p.resolution_m;
  }
  const Box box{p.origin_x_m, p.origin_x_m + p.width * p.resolution_m, p.origin_y_m,
                p.origin_y_m + p.height * p.resolution_m};
  patch->near = Inflated(box, patch->cap_m);
  return patch;
}

}  // namespace

absl::StatusOr<std::shared_ptr<const Scene>> Scene::Create(const SceneSpec& spec, const Box& map,
                                                           const RobotDisc& robot,
                                                           const SceneLimits& limits) {
  if (absl::Status s = CheckSpec(spec, map, limits); !s.ok()) return s;
  std::shared_ptr<Scene> scene(new Scene(robot));
  const double inflate_m =
      robot.radius_m + spec.safety_margin_m + robot.max_speed_mps * robot.step_s + 1e-6;
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    scene->bodies_.push_back(
        MakeBody(static_cast<int>(i), spec.obstacles[i], map, inflate_m + 1.0));
    Body& body = scene->bodies_.back();
    body.margin_m = spec.safety_margin_m;
    if (spec.start.has_value()) {
      // Room for the first step in any direction: half a step of the robot, one of the obstacle.
      const double slack_m =
          0.5 * robot.max_speed_mps * robot.step_s + body.speed_mps * robot.step_s;
      const double kept_m = body.Distance(spec.start->x_m, spec.start->y_m, 0.0) - robot.radius_m;
      if (kept_m - slack_m < spec.safety_margin_m) {
        body.margin_m = std::max(0.0, kept_m - slack_m);
        scene->lowered_margins_.push_back({body.spec_index, body.id, body.margin_m});
      }
    }
    scene->has_moving_ = scene->has_moving_ || body.moving();
    scene->has_static_ = scene->has_static_ || !body.moving();
  }
  scene->index_ = BuildIndex(scene->bodies_, map, inflate_m, robot.step_s);
  if (spec.occupancy.has_value()) scene->patch_ = BuildPatch(*spec.occupancy, robot.radius_m);
  return std::shared_ptr<const Scene>(std::move(scene));
}

bool Scene::PathFree(std::span<const dynamics::State> states, long start_steps) const {
  const double r = robot_.radius_m, dt = robot_.step_s;
  if (states.size() == 1) {
    return ClearanceM(states[0].x, states[0].y, static_cast<double>(start_steps) * dt) >= r;
  }
  // Step k: from states[k] at ta to states[k + 1] at tb; free iff the bound of the file comment
  // holds for every candidate obstacle and the patch.
  for (std::size_t k = 0; k + 1 < states.size(); ++k) {
    const dynamics::State &a = states[k], &b = states[k + 1];
    const double ta = static_cast<double>(start_steps + static_cast<long>(k)) * dt;
    const double tb = static_cast<double>(start_steps + static_cast<long>(k) + 1) * dt;
    const double travel_m =
        dynamics::StepTravelBoundM(robot_.system, robot_.max_speed_mps, dt, a, b);
    const std::size_t cell = index_->Cell(a.x, a.y);
    const std::array<const Index::Table*, 2> tables = {&index_->statics, index_->MovingAt(ta)};
    for (const Index::Table* table : tables) {
      if (table == nullptr) continue;
      for (std::uint32_t j = table->offsets[cell]; j < table->offsets[cell + 1]; ++j) {
        const Body& body = bodies_[table->items[j]];
        const double da = body.Distance(a.x, a.y, ta) - body.margin_m;
        const double db = body.Distance(b.x, b.y, tb) - body.margin_m;
        if (!(0.5 * (da + db - travel_m - body.speed_mps * dt) >= r)) return false;
      }
    }
    if (patch_ != nullptr &&
        !(0.5 * (patch_->Clearance(a.x, a.y) + patch_->Clearance(b.x, b.y) - travel_m) >= r)) {
      return false;
    }
  }
  return true;
}

bool Scene::StaticallyFree(double x_m, double y_m, double margin_m) const {
  const double need_m = robot_.radius_m + margin_m;
  const Index::Table& t = index_->statics;
  const std::size_t cell = index_->Cell(x_m, y_m);
  for (std::uint32_t j = t.offsets[cell]; j < t.offsets[cell + 1]; ++j) {
    const Body& b = bodies_[t.items[j]];
    if (!(b.Distance(x_m, y_m, 0.0) - b.margin_m >= need_m)) return false;
  }
  return patch_ == nullptr || patch_->Clearance(x_m, y_m) >= need_m;
}

std::vector<std::uint8_t> Scene::StaticMask(double x0_m, double y0_m, double resolution_m,
                                            int width, int height, double margin_m) const {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) * height, 0);
  const auto rasterise = [&](const Box& b, double grow_m) {
    const Box g = Inflated(b, grow_m + resolution_m);
    const int c0 = std::max(0, static_cast<int>(std::floor((g.x_min_m - x0_m) / resolution_m)));
    const int c1 =
        std::min(width - 1, static_cast<int>(std::ceil((g.x_max_m - x0_m) / resolution_m)));
    const int r0 = std::max(0, static_cast<int>(std::floor((g.y_min_m - y0_m) / resolution_m)));
    const int r1 =
        std::min(height - 1, static_cast<int>(std::ceil((g.y_max_m - y0_m) / resolution_m)));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        std::uint8_t& m = mask[static_cast<std::size_t>(r) * width + c];
        if (m == 0 && !StaticallyFree(x0_m + (c + 0.5) * resolution_m,
                                      y0_m + (r + 0.5) * resolution_m, margin_m)) {
          m = 1;
        }
      }
    }
  };
  for (const Body& b : bodies_) {
    if (!b.moving()) rasterise(b.box, robot_.radius_m + b.margin_m + std::max(0.0, margin_m));
  }
  if (patch_ != nullptr) rasterise(patch_->near, 0.0);
  return mask;
}

namespace {

void Keep(double clearance_m, int obstacle, const std::string& id, double* best, Contact* contact) {
  if (!(clearance_m < *best)) return;
  *best = clearance_m;
  if (contact != nullptr) *contact = {obstacle, id, clearance_m};
}

}  // namespace

double Scene::ClearanceM(double x_m, double y_m, double t_s, Contact* contact) const {
  double best = kInf;
  for (const Body& b : bodies_) {
    Keep(b.Distance(x_m, y_m, t_s) - b.margin_m, b.spec_index, b.id, &best, contact);
  }
  if (patch_ != nullptr) Keep(patch_->Clearance(x_m, y_m), -1, "", &best, contact);
  return best;
}

double Scene::StaticClearanceM(double x_m, double y_m, Contact* contact) const {
  double best = kInf;
  for (const Body& b : bodies_) {
    if (!b.moving()) {
      Keep(b.Distance(x_m, y_m, 0.0) - b.margin_m, b.spec_index, b.id, &best, contact);
    }
  }
  if (patch_ != nullptr) Keep(patch_->Clearance(x_m, y_m), -1, "", &best, contact);
  return best;
}

}  // namespace lcplan::scene
