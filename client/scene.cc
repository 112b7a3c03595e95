#include "client/scene.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "google/protobuf/util/json_util.h"
#include "lcplan/mapfile/map_file.h"
#include "nlohmann/json.hpp"
#include "yaml-cpp/yaml.h"

namespace lcplan::client {
namespace {

using Json = nlohmann::json;

bool ReadFile(const std::string& path, std::string* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *bytes = s.str();
  return static_cast<bool>(in) || in.eof();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A plain YAML scalar as the JSON value it reads as (YAML 1.2 core schema, roughly).
Json PlainScalarToJson(const std::string& s) {
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return nullptr;
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  const std::string l = Lower(s);
  if (l == ".nan") return "NaN";  // protobuf's JSON spelling of the special values
  if (l == ".inf" || l == "+.inf") return "Infinity";
  if (l == "-.inf") return "-Infinity";
  if (s.find_first_of("xX") != std::string::npos) return s;  // no hexadecimal numbers
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (end == s.c_str() + s.size() && errno == 0) return i;
  const double d = std::strtod(s.c_str(), &end);
  if (end == s.c_str() + s.size() && std::isfinite(d)) return d;
  return s;  // not a number: a string (protobuf says what is wrong with it)
}

bool YamlToJson(const YAML::Node& node, const std::string& where, Json* out, std::string* error) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      *out = nullptr;
      return true;
    case YAML::NodeType::Scalar:
      *out = node.Tag() == "!" ? Json(node.Scalar()) : PlainScalarToJson(node.Scalar());
      return true;
    case YAML::NodeType::Sequence:
      *out = Json::array();
      for (size_t i = 0; i < node.size(); ++i) {
        Json item;
        if (!YamlToJson(node[i], where + "[" + std::to_string(i) + "]", &item, error)) {
          return false;
        }
        out->push_back(std::move(item));
      }
      return true;
    case YAML::NodeType::Map:
      *out = Json::object();
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          *error = "line " + std::to_string(kv.first.Mark().line + 1) + ": " + where +
                   ": a key must be a name";
          return false;
        }
        const std::string key = kv.first.Scalar();
        const std::string path = where.empty() ? key : where + "." + key;
        if (out->contains(key)) {
          *error = "line " + std::to_string(kv.first.Mark().line + 1) + ": duplicate key " + path;
          return false;
        }
        Json value;
        if (!YamlToJson(kv.second, path, &value, error)) return false;
        (*out)[key] = std::move(value);
      }
      return true;
  }
  return true;
}

bool ParseYamlToJson(std::string_view text, Json* out, std::string* error) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    return YamlToJson(root, "", out, error);
  } catch (const YAML::Exception& e) {
    *error = "line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
}

// The structure protobuf's parser would accept silently or that belongs to the rest of a
// PlanRequest: other top-level keys, two shapes or two motions in one obstacle.
std::string CheckStructure(const Json& root) {
  if (!root.is_object()) return "expected a mapping with the key obstacles (and safety_margin_m)";
  static const std::set<std::string> kTop = {"obstacles", "safety_margin_m", "safetyMarginM"};
  for (const auto& [key, value] : root.items()) {
    if (kTop.count(key) == 0) {
      return "unknown key \"" + key + "\" (an obstacle file holds obstacles and safety_margin_m)";
    }
  }
  const auto it = root.find("obstacles");
  if (it == root.end() || !it->is_array()) return "obstacles: expected a list";
  for (size_t i = 0; i < it->size(); ++i) {
    const Json& o = (*it)[i];
    if (!o.is_object()) continue;  // protobuf names the problem
    const std::string at = "obstacles[" + std::to_string(i) + "]";
    if (o.contains("disc") && o.contains("polygon")) return at + ": both disc and polygon";
    if (o.contains("velocity") && o.contains("path")) return at + ": both velocity and path";
  }
  return "";
}

bool ParseJsonInto(const Json& root, v1::PlanRequest* parsed, std::string* error) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(root.dump(), parsed, options);
  if (!status.ok()) {
    *error = std::string(status.message());
    return false;
  }
  return true;
}

// --- Validation --------------------------------------------------------------------------------

std::string Num(double v) {
  std::ostringstream out;
  out.precision(9);
  out << v;
  return out.str();
}

std::string NotFinite(const std::string& field, double v) {
  return std::isfinite(v) ? "" : field + ": " + Num(v) + " is not a finite number";
}

double Cross(const v1::Point2& a, const v1::Point2& b, const v1::Point2& c) {
  return (b.x_m() - a.x_m()) * (c.y_m() - a.y_m()) - (b.y_m() - a.y_m()) * (c.x_m() - a.x_m());
}

int Sign(double v) { return (v > 0) - (v < 0); }

// p is on segment ab, given that it is collinear with it.
bool WithinBox(const v1::Point2& a, const v1::Point2& b, const v1::Point2& p) {
  return std::min(a.x_m(), b.x_m()) <= p.x_m() && p.x_m() <= std::max(a.x_m(), b.x_m()) &&
         std::min(a.y_m(), b.y_m()) <= p.y_m() && p.y_m() <= std::max(a.y_m(), b.y_m());
}

bool OnSegment(const v1::Point2& a, const v1::Point2& b, const v1::Point2& p) {
  return Sign(Cross(a, b, p)) == 0 && WithinBox(a, b, p);
}

// Segments ab and cd cross or touch.
bool SegmentsMeet(const v1::Point2& a, const v1::Point2& b, const v1::Point2& c,
                  const v1::Point2& d) {
  const int o1 = Sign(Cross(a, b, c)), o2 = Sign(Cross(a, b, d));
  const int o3 = Sign(Cross(c, d, a)), o4 = Sign(Cross(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return OnSegment(a, b, c) || OnSegment(a, b, d) || OnSegment(c, d, a) || OnSegment(c, d, b);
}

std::string ValidatePolygon(const v1::Polygon& polygon, const std::string& at) {
  const int n = polygon.vertices_size();
  if (n < 3 || n > kMaxPolygonVertices) {
    return at + ".vertices: " + std::to_string(n) + " vertices (a polygon has 3 to " +
           std::to_string(kMaxPolygonVertices) + ")";
  }
  const auto& v = polygon.vertices();
  for (int i = 0; i < n; ++i) {
    const std::string vi = at + ".vertices[" + std::to_string(i) + "]";
    if (std::string e = NotFinite(vi + ".x_m", v[i].x_m()); !e.empty()) return e;
    if (std::string e = NotFinite(vi + ".y_m", v[i].y_m()); !e.empty()) return e;
  }
  for (int i = 0; i < n; ++i) {
    const v1::Point2 &a = v[i], &b = v[(i + 1) % n], &c = v[(i + 2) % n];
    const std::string edge = "edge " + std::to_string(i) + "-" + std::to_string((i + 1) % n);
    if (a.x_m() == b.x_m() && a.y_m() == b.y_m()) return at + ": " + edge + " has length 0";
    // Neighbours meet only at their shared vertex b.
    if (OnSegment(a, b, c) || OnSegment(b, c, a)) {
      return at + ": " + edge + " folds back onto the next edge (not a simple polygon)";
    }
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through vertex 0
      if (SegmentsMeet(a, b, v[j], v[(j + 1) % n])) {
        return at + ": " + edge + " meets edge " + std::to_string(j) + "-" +
               std::to_string((j + 1) % n) + " (not a simple polygon)";
      }
    }
  }
  return "";
}

std::string ValidateShape(const v1::Obstacle& o, const std::string& at) {
  switch (o.shape_case()) {
    case v1::Obstacle::kDisc: {
      const v1::Disc& d = o.disc();
      if (std::string e = NotFinite(at + ".disc.x_m", d.x_m()); !e.empty()) return e;
      if (std::string e = NotFinite(at + ".disc.y_m", d.y_m()); !e.empty()) return e;
      if (!(d.radius_m() > 0) || !std::isfinite(d.radius_m())) {
        return at + ".disc.radius_m: " + Num(d.radius_m()) + " is not a finite number > 0";
      }
      return "";
    }
    case v1::Obstacle::kPolygon:
      return ValidatePolygon(o.polygon(), at + ".polygon");
    case v1::Obstacle::SHAPE_NOT_SET:
      break;
  }
  return at + ": no shape (give disc or polygon)";
}

std::string ValidatePath(const v1::TimedPath& path, const std::string& at) {
  const int n = path.points_size();
  if (n < 1 || n > kMaxPathPoints) {
    return at + ".points: " + std::to_string(n) + " points (a path has 1 to " +
           std::to_string(kMaxPathPoints) + ")";
  }
  for (int i = 0; i < n; ++i) {
    const v1::TimedPoint& p = path.points(i);
    const std::string pi = at + ".points[" + std::to_string(i) + "]";
    for (const auto& [name, value] :
         {std::pair{".t_s", p.t_s()}, std::pair{".x_m", p.x_m()}, std::pair{".y_m", p.y_m()}}) {
      if (std::string e = NotFinite(pi + name, value); !e.empty()) return e;
    }
    if (i == 0) continue;
    const v1::TimedPoint& q = path.points(i - 1);
    if (!(p.t_s() > q.t_s())) {
      return pi + ".t_s: " + Num(p.t_s()) + " is not after the previous point's " + Num(q.t_s());
    }
    const double speed = std::hypot(p.x_m() - q.x_m(), p.y_m() - q.y_m()) / (p.t_s() - q.t_s());
    if (speed > kMaxPathSpeedMps) {
      return pi + ": the segment to it moves at " + Num(speed) + " m/s (at most " +
             Num(kMaxPathSpeedMps) + ")";
    }
  }
  return "";
}

std::string ValidateMotion(const v1::Obstacle& o, const std::string& at) {
  switch (o.motion_case()) {
    case v1::Obstacle::kVelocity:
      if (std::string e = NotFinite(at + ".velocity.vx_mps", o.velocity().vx_mps()); !e.empty()) {
        return e;
      }
      return NotFinite(at + ".velocity.vy_mps", o.velocity().vy_mps());
    case v1::Obstacle::kPath:
      return ValidatePath(o.path(), at + ".path");
    case v1::Obstacle::MOTION_NOT_SET:
      break;
  }
  return "";
}

std::string ValidateId(const std::string& id, const std::string& at) {
  if (id.size() > kMaxObstacleIdChars) {
    return at + ".id: " + std::to_string(id.size()) + " characters (at most " +
           std::to_string(kMaxObstacleIdChars) + ")";
  }
  for (char c : id) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') {
      return at + ".id: \"" + id + "\" has a character outside [A-Za-z0-9._-]";
    }
  }
  return "";
}

// --- Occupancy ---------------------------------------------------------------------------------

int8_t TrinaryValue(uint16_t color_sum, int channels, const mapfile::OccupancyRule& rule) {
  double v = static_cast<double>(color_sum) / channels;
  if (rule.negate) v = 255.0 - v;
  const double p = (255.0 - v) / 255.0;
  if (p > rule.occupied_thresh) return 100;
  if (p < rule.free_thresh) return 0;
  return -1;
}

}  // namespace

bool ParseObstacles(std::string_view text, ObstacleFileFormat format, const std::string& source,
                    v1::PlanRequest* request, std::string* error) {
  Json root;
  if (format == ObstacleFileFormat::kJson) {
    root = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (root.is_discarded()) {
      *error = source + ": not valid JSON";
      return false;
    }
  } else if (!ParseYamlToJson(text, &root, error)) {
    *error = source + ": " + *error;
    return false;
  }
  std::string problem = CheckStructure(root);
  v1::PlanRequest parsed;
  if (problem.empty() && !ParseJsonInto(root, &parsed, &problem)) {
    problem = "protobuf: " + problem;
  }
  if (problem.empty()) problem = ValidateObstacles(parsed);
  if (!problem.empty()) {
    *error = source + ": " + problem;
    return false;
  }
  *request->mutable_obstacles() = parsed.obstacles();
  request->set_safety_margin_m(parsed.safety_margin_m());
  return true;
}

bool LoadObstaclesFile(const std::string& path, v1::PlanRequest* request, std::string* error) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  ObstacleFileFormat format;
  if (ext == ".json") {
    format = ObstacleFileFormat::kJson;
  } else if (ext == ".yaml" || ext == ".yml") {
    format = ObstacleFileFormat::kYaml;
  } else {
    *error = path + ": an obstacle file is .yaml, .yml or .json";
    return false;
  }
  std::string text;
  if (!ReadFile(path, &text)) {
    *error = path + ": cannot read";
    return false;
  }
  return ParseObstacles(text, format, path, request, error);
}

std::string ValidateObstacles(const v1::PlanRequest& request) {
  const double margin = request.safety_margin_m();
  if (!std::isfinite(margin) || margin < 0 || margin > kMaxSafetyMarginM) {
    return "safety_margin_m: " + Num(margin) + " is not in [0, " + Num(kMaxSafetyMarginM) + "]";
  }
  for (int i = 0; i < request.obstacles_size(); ++i) {
    const v1::Obstacle& o = request.obstacles(i);
    const std::string at = "obstacles[" + std::to_string(i) + "]";
    for (const std::string& e :
         {ValidateId(o.id(), at), ValidateShape(o, at), ValidateMotion(o, at)}) {
      if (!e.empty()) return e;
    }
  }
  return "";
}

bool LoadOccupancyFile(const std::string& yaml_path, v1::OccupancyGrid* grid, std::string* error) {
  std::string text;
  if (!ReadFile(yaml_path, &text)) {
    *error = yaml_path + ": cannot read";
    return false;
  }
  absl::StatusOr<mapfile::RosMapYaml> yaml = mapfile::ParseRosMapYaml(text, yaml_path);
  if (!yaml.ok()) {
    *error = std::string(yaml.status().message());
    return false;
  }
  if (yaml->rule.mode != mapfile::OccupancyMode::kTrinary) {
    *error = yaml_path + ": mode: a patch is read as trinary (free, occupied, unknown)";
    return false;
  }
  std::filesystem::path image = yaml->image;
  if (image.is_relative()) image = std::filesystem::path(yaml_path).parent_path() / image;
  std::string bytes;
  if (!ReadFile(image.string(), &bytes)) {
    *error = yaml_path + ": image " + image.string() + ": cannot read";
    return false;
  }
  absl::StatusOr<mapfile::RasterImage> raster = mapfile::DecodeImage(bytes, image.string());
  if (!raster.ok()) {
    *error = yaml_path + ": " + std::string(raster.status().message());
    return false;
  }
  const int w = raster->width, h = raster->height;
  std::string data(static_cast<size_t>(w) * h, '\0');
  for (int iy = 0; iy < h; ++iy) {
    const size_t row = static_cast<size_t>(h - 1 - iy);  // image row 0 is the top
    for (int x = 0; x < w; ++x) {
      const uint16_t sum = raster->color_sum[static_cast<size_t>(iy) * w + x];
      data[row * w + x] = static_cast<char>(TrinaryValue(sum, raster->color_channels, yaml->rule));
    }
  }
  grid->Clear();
  grid->set_origin_x_m(yaml->origin.x_m);
  grid->set_origin_y_m(yaml->origin.y_m);
  grid->set_resolution_m(yaml->resolution_m);
  grid->set_width(static_cast<uint32_t>(w));
  grid->set_height(static_cast<uint32_t>(h));
  grid->set_data(std::move(data));
  return true;
}

bool AddSceneFiles(const std::string& obstacles_path, const std::string& occupancy_path,
                   v1::PlanRequest* request, std::string* error) {
  if (!obstacles_path.empty() && !LoadObstaclesFile(obstacles_path, request, error)) return false;
  if (!occupancy_path.empty() &&
      !LoadOccupancyFile(occupancy_path, request->mutable_occupancy(), error)) {
    return false;
  }
  return true;
}

Offset ObstacleOffsetAt(const v1::Obstacle& o, double t_s) {
  if (o.has_velocity()) return {o.velocity().vx_mps() * t_s, o.velocity().vy_mps() * t_s};
  if (!o.has_path() || o.path().points_size() == 0) return {};
  const auto& pts = o.path().points();
  const v1::TimedPoint& first = pts[0];
  const v1::TimedPoint* a = &first;
  const v1::TimedPoint* b = &first;
  for (const v1::TimedPoint& p : pts) {
    b = &p;
    if (p.t_s() >= t_s) break;
    a = &p;
  }
  double x = b->x_m(), y = b->y_m();
  if (t_s <= first.t_s()) {
    x = first.x_m();
    y = first.y_m();
  } else if (b->t_s() > t_s && b != a) {
    const double u = (t_s - a->t_s()) / (b->t_s() - a->t_s());
    x = a->x_m() + u * (b->x_m() - a->x_m());
    y = a->y_m() + u * (b->y_m() - a->y_m());
  }
  return {x - first.x_m(), y - first.y_m()};
}

bool IsMoving(const v1::Obstacle& o) {
  if (o.has_velocity()) return o.velocity().vx_mps() != 0.0 || o.velocity().vy_mps() != 0.0;
  return o.has_path() && o.path().points_size() >= 2;
}

}  // namespace lcplan::client
