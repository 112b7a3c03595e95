#include "client/check/trajectory_check.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

namespace lcplan::check {
namespace {

constexpr double kClearanceCapExtraM = 1.0;

std::string_view NextLine(std::string_view* text) {
  const size_t end = text->find('\n');
  std::string_view line = text->substr(0, end);
  *text = end == std::string_view::npos ? std::string_view() : text->substr(end + 1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

bool ParseHeaderInt(std::string_view line, std::string_view key, int* value) {
  if (line.substr(0, key.size()) != key) return false;
  const std::string rest(line.substr(key.size()));
  char* end = nullptr;
  const long v = std::strtol(rest.c_str(), &end, 10);
  if (end == rest.c_str() || v < 1 || v > 16384) return false;
  *value = static_cast<int>(v);
  return true;
}

double WrapAngle(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// The checker's own state: pose plus wheel speeds (constant for first order).
struct Pose {
  double x, y, theta, vl, vr;
};

// Wheel speed t seconds into a segment that starts at v0 with acceleration a (second order).
double WheelSpeed(double v0, double a, double t, double vmax) {
  return std::clamp(v0 + a * t, -vmax, vmax);
}

struct Deriv {
  double dx, dy, dtheta;
};

Deriv Rates(double theta, double vl, double vr, double track_m) {
  const double v = 0.5 * (vl + vr);
  return {v * std::cos(theta), v * std::sin(theta), (vr - vl) / track_m};
}

// One RK4 step of the pose from segment time t to t + h.
void Rk4Step(const RobotModel& robot, const Pose& seg_start, const double accel[2], double t,
             double h, Pose* p) {
  auto speeds = [&](double tt, double* vl, double* vr) {
    if (robot.system == System::kFirstOrder) {
      *vl = seg_start.vl;
      *vr = seg_start.vr;
    } else {
      *vl = WheelSpeed(seg_start.vl, accel[0], tt, robot.wheel_speed_max_mps);
      *vr = WheelSpeed(seg_start.vr, accel[1], tt, robot.wheel_speed_max_mps);
    }
  };
  double vl0, vr0, vlm, vrm, vl1, vr1;
  speeds(t, &vl0, &vr0);
  speeds(t + 0.5 * h, &vlm, &vrm);
  speeds(t + h, &vl1, &vr1);
  const Deriv k1 = Rates(p->theta, vl0, vr0, robot.track_m);
  const Deriv k2 = Rates(p->theta + 0.5 * h * k1.dtheta, vlm, vrm, robot.track_m);
  const Deriv k3 = Rates(p->theta + 0.5 * h * k2.dtheta, vlm, vrm, robot.track_m);
  const Deriv k4 = Rates(p->theta + h * k3.dtheta, vl1, vr1, robot.track_m);
  p->x += h / 6.0 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
  p->y += h / 6.0 * (k1.dy + 2 * k2.dy + 2 * k3.dy + k4.dy);
  p->theta += h / 6.0 * (k1.dtheta + 2 * k2.dtheta + 2 * k3.dtheta + k4.dtheta);
  p->vl = vl1;
  p->vr = vr1;
}

int StateDim(System s) { return s == System::kFirstOrder ? 3 : 5; }

double StateError(const Pose& p, const std::vector<double>& s, System system) {
  double e = std::max(std::abs(p.x - s[0]), std::abs(p.y - s[1]));
  e = std::max(e, std::abs(WrapAngle(p.theta - s[2])));
  if (system == System::kSecondOrder) {
    e = std::max({e, std::abs(p.vl - s[3]), std::abs(p.vr - s[4])});
  }
  return e;
}

Pose PoseOf(const std::vector<double>& s, System system) {
  Pose p{s[0], s[1], s[2], 0.0, 0.0};
  if (system == System::kSecondOrder) {
    p.vl = s[3];
    p.vr = s[4];
  }
  return p;
}

std::string Describe(const char* what, size_t index, double value) {
  std::ostringstream out;
  out.precision(9);
  out << what << " at segment " << index << ": " << value;
  return out.str();
}

bool CheckShapes(const RobotModel& robot, const Trajectory& t, CheckResult* r) {
  const size_t n = t.controls.size();
  if (t.states.size() != n + 1 || t.durations_s.size() != n || !(t.step_s > 0)) {
    r->verdict = Verdict::kMalformed;
    r->detail = "need |states| = |controls| + 1 = |durations_s| + 1 and step_s > 0";
    return false;
  }
  for (size_t i = 0; i < t.states.size(); ++i) {
    if (t.states[i].size() != static_cast<size_t>(StateDim(robot.system)) ||
        !AllFinite(t.states[i])) {
      r->verdict = Verdict::kMalformed;
      r->detail = Describe("bad state dimension or non-finite state", i, t.states[i].size());
      return false;
    }
  }
  const double bound =
      robot.system == System::kFirstOrder ? robot.wheel_speed_max_mps : robot.accel_max_mps2;
  for (size_t i = 0; i < n; ++i) {
    const std::vector<double>& u = t.controls[i];
    if (u.size() != 2 || !AllFinite(u) || !std::isfinite(t.durations_s[i])) {
      r->verdict = Verdict::kMalformed;
      r->detail = Describe("bad control", i, u.size());
      return false;
    }
    if (std::abs(u[0]) > bound + 1e-9 || std::abs(u[1]) > bound + 1e-9) {
      r->verdict = Verdict::kControlOutOfRange;
      r->detail = Describe("control beyond its bound", i, std::max(std::abs(u[0]), std::abs(u[1])));
      return false;
    }
    const double steps = t.durations_s[i] / t.step_s;
    if (steps < 0.5 || std::abs(steps - std::round(steps)) > 1e-6) {
      r->verdict = Verdict::kControlOutOfRange;
      r->detail = Describe("duration not a whole number of steps", i, t.durations_s[i]);
      return false;
    }
  }
  return true;
}

}  // namespace

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kValid:
      return "valid";
    case Verdict::kMalformed:
      return "malformed";
    case Verdict::kControlOutOfRange:
      return "control_out_of_range";
    case Verdict::kStateMismatch:
      return "state_mismatch";
    case Verdict::kCollision:
      return "collision";
    case Verdict::kObstacleCollision:
      return "obstacle_collision";
    case Verdict::kStartMismatch:
      return "start_mismatch";
    case Verdict::kGoalMissed:
      return "goal_missed";
  }
  return "unknown";
}

bool ParseMovingAiGrid(std::string_view text, double resolution_m, Grid* grid, std::string* error) {
  int height = 0, width = 0;
  int line_no = 0;
  for (;;) {
    if (text.empty()) {
      *error = "no 'map' line";
      return false;
    }
    const std::string_view line = NextLine(&text);
    ++line_no;
    if (line == "map") break;
    if (line.substr(0, 4) == "type") continue;
    if (!ParseHeaderInt(line, "height ", &height) && !ParseHeaderInt(line, "width ", &width)) {
      *error = "line " + std::to_string(line_no) + ": unexpected header";
      return false;
    }
  }
  if (width <= 0 || height <= 0 || !(resolution_m > 0)) {
    *error = "missing or bad width/height/resolution";
    return false;
  }
  grid->width = width;
  grid->height = height;
  grid->resolution_m = resolution_m;
  grid->blocked.assign(static_cast<size_t>(width) * height, 1);
  for (int text_row = 0; text_row < height; ++text_row) {
    const std::string_view line = NextLine(&text);
    ++line_no;
    if (static_cast<int>(line.size()) != width) {
      *error = "line " + std::to_string(line_no) + ": expected " + std::to_string(width) +
               " cells, got " + std::to_string(line.size());
      return false;
    }
    const int row = height - 1 - text_row;
    for (int col = 0; col < width; ++col) {
      const char c = line[col];
      grid->blocked[static_cast<size_t>(row) * width + col] =
          (c == '.' || c == 'G' || c == 'S') ? 0 : 1;
    }
  }
  return true;
}

namespace {

std::string Trim(std::string s) {
  const size_t hash = s.find('#');
  if (hash != std::string::npos) s.erase(hash);
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool ToDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(*v);
}

// The YAML's "key: value" lines.
bool ReadYamlKeys(const std::string& path, std::map<std::string, std::string>* keys,
                  std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  std::string line;
  while (std::getline(in, line)) {
    line = Trim(line);
    if (line.empty()) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    (*keys)[Trim(line.substr(0, colon))] = Trim(line.substr(colon + 1));
  }
  return true;
}

// PGM P5/P2 (maxval <= 255) into 0..255 values, top row first.
bool ReadPgm(const std::string& path, int* width, int* height, std::vector<int>* values,
             std::string* error) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  in >> magic;
  if (!in || (magic != "P5" && magic != "P2")) {
    *error = path + ": not a P5/P2 PGM";
    return false;
  }
  auto number = [&](long* v) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    return static_cast<bool>(in >> *v);
  };
  long w = 0, h = 0, maxval = 0;
  if (!number(&w) || !number(&h) || !number(&maxval) || w < 1 || h < 1 || w > 16384 || h > 16384 ||
      maxval < 1 || maxval > 255) {
    *error = path + ": bad PGM header";
    return false;
  }
  values->assign(static_cast<size_t>(w) * h, 0);
  if (magic == "P5") {
    in.get();  // the single whitespace before the pixels
    std::vector<unsigned char> bytes(values->size());
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (in.gcount() != static_cast<std::streamsize>(bytes.size())) {
      *error = path + ": truncated pixels";
      return false;
    }
    for (size_t i = 0; i < bytes.size(); ++i) (*values)[i] = bytes[i];
  } else {
    for (int& v : *values) {
      long p = 0;
      if (!(in >> p) || p < 0 || p > maxval) {
        *error = path + ": bad or missing pixel";
        return false;
      }
      v = static_cast<int>(p);
    }
  }
  for (int& v : *values) v = static_cast<int>((v * 255L * 2 + maxval) / (2 * maxval));
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return true;
}

}  // namespace

bool LoadRosMapGrid(const std::string& yaml_path, Grid* grid, std::string* error) {
  std::map<std::string, std::string> keys;
  if (!ReadYamlKeys(yaml_path, &keys, error)) return false;
  for (const char* k : {"image", "resolution", "origin", "negate", "free_thresh"}) {
    if (keys.count(k) == 0) {
      *error = yaml_path + ": missing " + k;
      return false;
    }
  }
  if (keys.count("mode") != 0 && keys["mode"] != "trinary" && keys["mode"] != "scale") {
    *error = yaml_path + ": mode " + keys["mode"] + " is not read here";
    return false;
  }
  std::string origin = keys["origin"];
  for (char& c : origin) {
    if (c == '[' || c == ']' || c == ',') c = ' ';
  }
  std::istringstream os(origin);
  double ox = 0, oy = 0, yaw = 0, res = 0, free_thresh = 0;
  if (!(os >> ox >> oy >> yaw) || yaw != 0.0 || !ToDouble(keys["resolution"], &res) || !(res > 0) ||
      !ToDouble(keys["free_thresh"], &free_thresh)) {
    *error = yaml_path + ": bad origin, resolution or free_thresh";
    return false;
  }
  const bool negate = keys["negate"] == "1" || keys["negate"] == "true";
  std::string image = keys["image"];
  if (image.empty() || image[0] != '/') {
    const size_t slash = yaml_path.find_last_of('/');
    if (slash != std::string::npos) image = yaml_path.substr(0, slash + 1) + image;
  }
  int w = 0, h = 0;
  std::vector<int> values;
  if (!ReadPgm(image, &w, &h, &values, error)) return false;
  grid->width = w;
  grid->height = h;
  grid->resolution_m = res;
  grid->origin_x_m = ox;
  grid->origin_y_m = oy;
  grid->blocked.assign(values.size(), 1);
  for (int top_row = 0; top_row < h; ++top_row) {
    const int row = h - 1 - top_row;
    for (int col = 0; col < w; ++col) {
      int v = values[static_cast<size_t>(top_row) * w + col];
      if (negate) v = 255 - v;
      const bool free = (255.0 - v) / 255.0 < free_thresh;
      grid->blocked[static_cast<size_t>(row) * w + col] = free ? 0 : 1;
    }
  }
  return true;
}

namespace {

// Exact distance from (x_m, y_m) to the nearest blocked square of `grid`, capped at cap_m; cells
// outside the grid are blocked when outside_blocked (a map), free otherwise (a patch).
double GridClearanceM(const Grid& grid, double x_m, double y_m, double cap_m,
                      bool outside_blocked) {
  x_m -= grid.origin_x_m;  // from here on, metres from the grid's lower-left corner
  y_m -= grid.origin_y_m;
  const double res = grid.resolution_m;
  const int reach = static_cast<int>(std::ceil(cap_m / res)) + 1;
  // Clamped to a range that cannot overflow int; a point far away sees only outside cells.
  const double fx = std::clamp(std::floor(x_m / res), -1e8, 1e8);
  const double fy = std::clamp(std::floor(y_m / res), -1e8, 1e8);
  const int col0 = static_cast<int>(fx), row0 = static_cast<int>(fy);
  int row_lo = row0 - reach, row_hi = row0 + reach, col_lo = col0 - reach, col_hi = col0 + reach;
  if (!outside_blocked) {
    row_lo = std::max(row_lo, 0);
    col_lo = std::max(col_lo, 0);
    row_hi = std::min(row_hi, grid.height - 1);
    col_hi = std::min(col_hi, grid.width - 1);
  }
  double best2 = cap_m * cap_m;
  for (int row = row_lo; row <= row_hi; ++row) {
    for (int col = col_lo; col <= col_hi; ++col) {
      const bool outside = col < 0 || row < 0 || col >= grid.width || row >= grid.height;
      if (!outside && grid.blocked[static_cast<size_t>(row) * grid.width + col] == 0) continue;
      // Distance from the point to the square [col, col + 1) x [row, row + 1) * res.
      const double dx = std::max({col * res - x_m, 0.0, x_m - (col + 1) * res});
      const double dy = std::max({row * res - y_m, 0.0, y_m - (row + 1) * res});
      best2 = std::min(best2, dx * dx + dy * dy);
    }
  }
  return std::sqrt(best2);
}

double SegmentDistanceM(double px, double py, const Point& a, const Point& b) {
  const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m;
  const double len2 = ex * ex + ey * ey;
  double u = len2 > 0 ? ((px - a.x_m) * ex + (py - a.y_m) * ey) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(px - (a.x_m + u * ex), py - (a.y_m + u * ey));
}

// Even-odd rule (a horizontal ray to the right).
bool InsidePolygon(const std::vector<Point>& v, double px, double py) {
  bool inside = false;
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Point& a = v[i];
    const Point& b = v[j];
    if ((a.y_m > py) != (b.y_m > py)) {
      const double x_cross = a.x_m + (py - a.y_m) / (b.y_m - a.y_m) * (b.x_m - a.x_m);
      if (px < x_cross) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

double ExactClearanceM(const Grid& grid, double x_m, double y_m, double cap_m) {
  return GridClearanceM(grid, x_m, y_m, cap_m, /*outside_blocked=*/true);
}

double ExactPatchClearanceM(const Grid& patch, double x_m, double y_m, double cap_m) {
  return GridClearanceM(patch, x_m, y_m, cap_m, /*outside_blocked=*/false);
}

Point ObstacleOffsetAt(const Obstacle& o, double t_s) {
  switch (o.motion) {
    case Obstacle::Motion::kStatic:
      return {};
    case Obstacle::Motion::kVelocity:
      return {o.vx_mps * t_s, o.vy_mps * t_s};
    case Obstacle::Motion::kPath:
      break;
  }
  if (o.path.empty()) return {};
  const PathPoint& first = o.path.front();
  if (t_s <= first.t_s) return {};
  if (t_s >= o.path.back().t_s) {
    return {o.path.back().x_m - first.x_m, o.path.back().y_m - first.y_m};
  }
  const auto after = std::upper_bound(o.path.begin(), o.path.end(), t_s,
                                      [](double t, const PathPoint& q) { return t < q.t_s; });
  const PathPoint& b = *after;
  const PathPoint& a = *(after - 1);
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  return {a.x_m + u * (b.x_m - a.x_m) - first.x_m, a.y_m + u * (b.y_m - a.y_m) - first.y_m};
}

double ObstacleDistanceM(const Obstacle& o, double t_s, double x_m, double y_m) {
  const Point off = ObstacleOffsetAt(o, t_s);
  // Move the point back instead of the shape forward.
  const double px = x_m - off.x_m, py = y_m - off.y_m;
  if (o.shape == Obstacle::Shape::kDisc) {
    return std::max(0.0, std::hypot(px - o.centre.x_m, py - o.centre.y_m) - o.radius_m);
  }
  if (o.vertices.size() < 3 || InsidePolygon(o.vertices, px, py)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < o.vertices.size(); ++i) {
    best = std::min(
        best, SegmentDistanceM(px, py, o.vertices[i], o.vertices[(i + 1) % o.vertices.size()]));
  }
  return best;
}

namespace {

// An obstacle with what lets the sampler skip it cheaply: a reference point of its shape (at
// offset 0) and the largest distance from it to any point of the shape.
struct PreparedObstacle {
  const Obstacle* obstacle;
  Point ref;
  double bound_m;
};

std::vector<PreparedObstacle> Prepare(const std::vector<Obstacle>& obstacles) {
  std::vector<PreparedObstacle> out;
  for (const Obstacle& o : obstacles) {
    PreparedObstacle p{&o, o.centre, o.radius_m};
    if (o.shape == Obstacle::Shape::kPolygon) {
      p.ref = o.vertices.empty() ? Point{} : o.vertices.front();
      p.bound_m = 0.0;
      for (const Point& v : o.vertices) {
        p.bound_m = std::max(p.bound_m, std::hypot(v.x_m - p.ref.x_m, v.y_m - p.ref.y_m));
      }
    }
    out.push_back(p);
  }
  return out;
}

// The first failure decides the verdict; later ones are not reported.
void Fail(CheckResult* r, Verdict verdict, const std::string& detail, double time_s) {
  if (r->verdict != Verdict::kValid) return;
  r->verdict = verdict;
  r->detail = detail;
  r->violation_time_s = time_s;
}

// Samples the clearances at one position and time, recording the first violation.
class Sampler {
 public:
  Sampler(const Grid& grid, const RobotModel& robot, const Request& request,
          const CheckOptions& options, CheckResult* r)
      : grid_(grid),
        robot_(robot),
        request_(request),
        options_(options),
        obstacles_(Prepare(request.obstacles)),
        cap_m_(robot.radius_m + kClearanceCapExtraM),
        r_(r) {}

  void Sample(double x_m, double y_m, double t_s, size_t segment) {
    if (options_.polyline_every > 0 && r_->samples % options_.polyline_every == 0) {
      r_->polyline.emplace_back(x_m, y_m);
    }
    ++r_->samples;
    SampleMap(x_m, y_m, t_s, segment);
    for (size_t i = 0; i < obstacles_.size(); ++i) SampleObstacle(i, x_m, y_m, t_s, segment);
  }

 private:
  void SampleMap(double x_m, double y_m, double t_s, size_t segment) {
    const double map_c = ExactClearanceM(grid_, x_m, y_m, cap_m_);
    const double patch_c =
        request_.patch ? ExactPatchClearanceM(*request_.patch, x_m, y_m, cap_m_) : cap_m_;
    const double c = std::min(map_c, patch_c);
    r_->min_clearance_m = std::min(r_->min_clearance_m, c);
    if (c >= robot_.radius_m - options_.clearance_eps_m) return;
    std::ostringstream out;
    out << (patch_c < map_c ? "occupancy patch" : "map") << " clearance " << c << " m < radius "
        << robot_.radius_m << " m at (" << x_m << ", " << y_m << "), t = " << t_s << " s, segment "
        << segment;
    Fail(r_, Verdict::kCollision, out.str(), t_s);
  }

  void SampleObstacle(size_t i, double x_m, double y_m, double t_s, size_t segment) {
    const PreparedObstacle& p = obstacles_[i];
    const Point off = ObstacleOffsetAt(*p.obstacle, t_s);
    const double lower_m =
        std::hypot(x_m - p.ref.x_m - off.x_m, y_m - p.ref.y_m - off.y_m) - p.bound_m;
    if (lower_m - request_.safety_margin_m >= cap_m_) return;  // cannot lower the minimum
    const double d = ObstacleDistanceM(*p.obstacle, t_s, x_m, y_m);
    const double c = std::min(cap_m_, d - request_.safety_margin_m);
    r_->min_obstacle_clearance_m = std::min(r_->min_obstacle_clearance_m, c);
    if (c >= robot_.radius_m - options_.clearance_eps_m || r_->verdict != Verdict::kValid) return;
    std::ostringstream out;
    out << "obstacle " << i;
    if (!p.obstacle->id.empty()) out << " (" << p.obstacle->id << ")";
    out << " at t = " << t_s << " s: distance " << d << " m < radius " << robot_.radius_m
        << " m + safety margin " << request_.safety_margin_m << " m at (" << x_m << ", " << y_m
        << "), segment " << segment;
    Fail(r_, Verdict::kObstacleCollision, out.str(), t_s);
    r_->obstacle_index = static_cast<int>(i);
    r_->obstacle_id = p.obstacle->id;
  }

  const Grid& grid_;
  const RobotModel& robot_;
  const Request& request_;
  const CheckOptions& options_;
  const std::vector<PreparedObstacle> obstacles_;
  const double cap_m_;
  CheckResult* r_;
};

void CheckStart(const RobotModel& robot, const Request& request, const Trajectory& t,
                const CheckOptions& options, CheckResult* r) {
  if (request.start.empty()) return;
  if (request.start.size() != t.states[0].size()) {
    Fail(r, Verdict::kStartMismatch,
         "the requested start has " + std::to_string(request.start.size()) +
             " values, the trajectory's states " + std::to_string(t.states[0].size()),
         0.0);
    return;
  }
  const double err = StateError(PoseOf(request.start, robot.system), t.states[0], robot.system);
  if (err > options.state_tolerance) {
    Fail(r, Verdict::kStartMismatch,
         Describe("first state differs from the requested start", 0, err), 0.0);
  }
}

void CheckGoal(const RobotModel& robot, const Goal& g, const Trajectory& t, double end_s,
               CheckResult* r) {
  constexpr double kSlack = 1e-9;  // rounding of the server's own comparison
  const std::vector<double>& s = t.states.back();
  std::ostringstream out;
  out.precision(9);
  const double d = std::hypot(s[0] - g.x_m, s[1] - g.y_m);
  if (d > g.tolerance_m + kSlack) {
    out << "the last state (" << s[0] << ", " << s[1] << ") is " << d << " m from the goal ("
        << g.x_m << ", " << g.y_m << "), tolerance " << g.tolerance_m << " m";
  } else if (g.theta_rad &&
             std::abs(WrapAngle(s[2] - *g.theta_rad)) > g.heading_tolerance_rad + kSlack) {
    out << "the last heading " << s[2] << " rad is " << std::abs(WrapAngle(s[2] - *g.theta_rad))
        << " rad from the goal's " << *g.theta_rad << ", tolerance " << g.heading_tolerance_rad;
  } else if (g.wheel_speed_tolerance_mps && robot.system == System::kSecondOrder &&
             std::max(std::abs(s[3]), std::abs(s[4])) > *g.wheel_speed_tolerance_mps + kSlack) {
    out << "the last wheel speeds (" << s[3] << ", " << s[4] << ") m/s exceed the goal's "
        << "wheel-speed tolerance " << *g.wheel_speed_tolerance_mps << " m/s";
  } else {
    return;
  }
  Fail(r, Verdict::kGoalMissed, out.str(), end_s);
}

}  // namespace

CheckResult CheckTrajectory(const Grid& grid, const RobotModel& robot, const Trajectory& t,
                            const CheckOptions& options) {
  return CheckPlan(grid, robot, Request{}, t, options);
}

CheckResult CheckPlan(const Grid& grid, const RobotModel& robot, const Request& request,
                      const Trajectory& t, const CheckOptions& options) {
  CheckResult r;
  const double cap = robot.radius_m + kClearanceCapExtraM;
  r.min_clearance_m = cap;
  r.min_obstacle_clearance_m = cap;
  if (t.states.empty() && t.controls.empty()) return r;
  if (!CheckShapes(robot, t, &r)) return r;
  CheckStart(robot, request, t, options, &r);
  const System sys = robot.system;
  Sampler sampler(grid, robot, request, options, &r);
  Pose p = PoseOf(t.states[0], sys);
  sampler.Sample(p.x, p.y, 0.0, 0);
  for (size_t i = 0; i < t.controls.size(); ++i) {
    const Pose seg_start = sys == System::kFirstOrder
                               ? Pose{p.x, p.y, p.theta, t.controls[i][0], t.controls[i][1]}
                               : p;
    const double accel[2] = {t.controls[i][0], t.controls[i][1]};
    const int n =
        std::max(1, static_cast<int>(std::lround(t.durations_s[i] / options.fine_step_s)));
    const double h = t.durations_s[i] / n;
    const double t0 = r.duration_s;
    p = seg_start;
    for (int k = 0; k < n; ++k) {
      Rk4Step(robot, seg_start, accel, k * h, h, &p);
      sampler.Sample(p.x, p.y, t0 + (k + 1) * h, i);
    }
    r.duration_s += t.durations_s[i];
    const double err = StateError(p, t.states[i + 1], sys);
    r.max_state_error = std::max(r.max_state_error, err);
    if (err > options.state_tolerance) {
      Fail(&r, Verdict::kStateMismatch,
           Describe("re-propagated state differs from the returned one", i, err), r.duration_s);
    }
    if (sys == System::kFirstOrder) {
      p.vl = p.vr = 0.0;
    }
  }
  if (request.goal) CheckGoal(robot, *request.goal, t, r.duration_s, &r);
  return r;
}

}  // namespace lcplan::check
