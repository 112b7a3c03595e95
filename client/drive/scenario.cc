#include "client/drive/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "client/scene.h"
#include "yaml-cpp/yaml.h"

namespace lcplan::client::drive {
namespace {

const std::set<std::string>& KnownKeys() {
  static const std::set<std::string> keys = {"map",
                                             "model",
                                             "planner",
                                             "blossom",
                                             "map_file",
                                             "start",
                                             "goal",
                                             "replan_period_s",
                                             "budget_ms",
                                             "deadline_ms",
                                             "duration_limit_s",
                                             "prediction",
                                             "switch_margin",
                                             "safety_margin_m",
                                             "actuation_noise",
                                             "seed",
                                             "reference_duration_s",
                                             "obstacles"};
  return keys;
}

// Reads a finite number at root[key] into *out when present. False with *error naming the key.
bool ReadNumber(const YAML::Node& root, const std::string& key, const std::string& source,
                double* out, std::string* error) {
  const YAML::Node n = root[key];
  if (!n) return true;
  try {
    *out = n.as<double>();
  } catch (const YAML::Exception&) {
    *error = source + ": " + key + ": not a number";
    return false;
  }
  if (!std::isfinite(*out)) {
    *error = source + ": " + key + ": not finite";
    return false;
  }
  return true;
}

bool ReadString(const YAML::Node& root, const std::string& key, const std::string& source,
                std::string* out, std::string* error) {
  const YAML::Node n = root[key];
  if (!n) return true;
  if (!n.IsScalar()) {
    *error = source + ": " + key + ": not a string";
    return false;
  }
  *out = n.as<std::string>();
  return true;
}

bool ReadGoal(const YAML::Node& g, const std::string& source, Scenario* s, std::string* error) {
  if (!g || !g.IsMap() || !g["x_m"] || !g["y_m"]) {
    *error = source + ": goal: needs {x_m, y_m[, tolerance_m]}";
    return false;
  }
  for (const auto& kv : g) {
    const std::string k = kv.first.as<std::string>();
    if (k != "x_m" && k != "y_m" && k != "tolerance_m") {
      *error = source + ": goal." + k + ": unknown key";
      return false;
    }
  }
  if (!ReadNumber(g, "x_m", source + ": goal", &s->goal_x_m, error)) return false;
  if (!ReadNumber(g, "y_m", source + ": goal", &s->goal_y_m, error)) return false;
  if (!ReadNumber(g, "tolerance_m", source + ": goal", &s->goal_tolerance_m, error)) return false;
  if (s->goal_tolerance_m <= 0) {
    *error = source + ": goal.tolerance_m: must be > 0";
    return false;
  }
  return true;
}

bool ReadStart(const YAML::Node& n, const std::string& source, Scenario* s, std::string* error) {
  if (!n || !n.IsSequence() || (n.size() != 3 && n.size() != 5)) {
    *error = source + ": start: needs [x, y, theta] or [x, y, theta, v_l, v_r]";
    return false;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      *error = source + ": start[" + std::to_string(i) + "]: not a number";
      return false;
    }
    if (!std::isfinite(v)) {
      *error = source + ": start[" + std::to_string(i) + "]: not finite";
      return false;
    }
    s->start.push_back(v);
  }
  return true;
}

// The obstacles: appears_at_s taken out of each, the rest parsed as an --obstacles file.
bool ReadObstacles(const YAML::Node& root, const std::string& source, Scenario* s,
                   std::string* error) {
  YAML::Node file(YAML::NodeType::Map);
  YAML::Node list(YAML::NodeType::Sequence);
  std::vector<double> appears;
  const YAML::Node obstacles = root["obstacles"];
  if (obstacles && !obstacles.IsSequence()) {
    *error = source + ": obstacles: not a list";
    return false;
  }
  for (size_t i = 0; obstacles && i < obstacles.size(); ++i) {
    YAML::Node copy(YAML::NodeType::Map);
    double at = 0.0;
    if (!obstacles[i].IsMap()) {
      *error = source + ": obstacles[" + std::to_string(i) + "]: not a map";
      return false;
    }
    for (const auto& kv : obstacles[i]) {
      if (kv.first.as<std::string>() == "appears_at_s") {
        if (!ReadNumber(obstacles[i], "appears_at_s",
                        source + ": obstacles[" + std::to_string(i) + "]", &at, error)) {
          return false;
        }
      } else {
        copy[kv.first] = kv.second;
      }
    }
    list.push_back(copy);
    appears.push_back(at);
  }
  file["obstacles"] = list;
  if (root["safety_margin_m"]) file["safety_margin_m"] = root["safety_margin_m"];
  YAML::Emitter out;
  out << file;
  v1::PlanRequest parsed;
  if (!ParseObstacles(out.c_str(), ObstacleFileFormat::kYaml, source, &parsed, error)) {
    return false;
  }
  s->safety_margin_m = parsed.safety_margin_m();
  for (int i = 0; i < parsed.obstacles_size(); ++i) {
    s->obstacles.push_back({parsed.obstacles(i), appears[static_cast<size_t>(i)]});
  }
  return true;
}

bool ReadScalars(const YAML::Node& root, const std::string& source, Scenario* s,
                 std::string* error) {
  std::string prediction;
  double blossom = 0, seed = static_cast<double>(s->seed);
  const bool ok = ReadString(root, "map", source, &s->map, error) &&
                  ReadString(root, "model", source, &s->model, error) &&
                  ReadString(root, "planner", source, &s->planner, error) &&
                  ReadString(root, "map_file", source, &s->map_file, error) &&
                  ReadString(root, "prediction", source, &prediction, error) &&
                  ReadNumber(root, "blossom", source, &blossom, error) &&
                  ReadNumber(root, "replan_period_s", source, &s->replan_period_s, error) &&
                  ReadNumber(root, "budget_ms", source, &s->budget_ms, error) &&
                  ReadNumber(root, "deadline_ms", source, &s->deadline_ms, error) &&
                  ReadNumber(root, "duration_limit_s", source, &s->duration_limit_s, error) &&
                  ReadNumber(root, "switch_margin", source, &s->switch_margin, error) &&
                  ReadNumber(root, "actuation_noise", source, &s->actuation_noise, error) &&
                  ReadNumber(root, "seed", source, &seed, error) &&
                  ReadNumber(root, "reference_duration_s", source, &s->reference_duration_s, error);
  if (!ok) return false;
  s->blossom = static_cast<uint32_t>(blossom);
  s->seed = static_cast<uint64_t>(seed);
  if (!prediction.empty() && !ParsePrediction(prediction, &s->prediction)) {
    *error = source + ": prediction: '" + prediction + "' is not perfect or constant_velocity";
    return false;
  }
  return true;
}

// The ranges of the numbers; empty when all are in range.
std::string CheckRanges(const Scenario& s) {
  if (s.map.empty()) return "map: missing";
  if (s.model.empty()) return "model: missing";
  if (s.replan_period_s <= 0) return "replan_period_s: must be > 0";
  if (s.budget_ms <= 0) return "budget_ms: must be > 0";
  if (s.deadline_ms < 0) return "deadline_ms: must be >= 0";
  if (s.duration_limit_s <= 0) return "duration_limit_s: must be > 0";
  if (s.switch_margin < 0 || s.switch_margin >= 1) return "switch_margin: must be in [0, 1)";
  if (s.actuation_noise < 0 || s.actuation_noise > 1) return "actuation_noise: must be in [0, 1]";
  return "";
}

}  // namespace

bool ParsePrediction(const std::string& text, Prediction* out) {
  if (text == "perfect") {
    *out = Prediction::kPerfect;
  } else if (text == "constant_velocity") {
    *out = Prediction::kConstantVelocity;
  } else {
    return false;
  }
  return true;
}

const char* PredictionName(Prediction p) {
  return p == Prediction::kPerfect ? "perfect" : "constant_velocity";
}

bool ParseScenario(std::string_view text, const std::string& source, Scenario* out,
                   std::string* error) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    *error = source + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!root.IsMap()) {
    *error = source + ": not a YAML map";
    return false;
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (KnownKeys().count(key) == 0) {
      *error = source + ": " + key + ": unknown key";
      return false;
    }
  }
  Scenario s;
  if (!ReadScalars(root, source, &s, error)) return false;
  if (!ReadStart(root["start"], source, &s, error)) return false;
  if (!ReadGoal(root["goal"], source, &s, error)) return false;
  if (!ReadObstacles(root, source, &s, error)) return false;
  if (const std::string bad = CheckRanges(s); !bad.empty()) {
    *error = source + ": " + bad;
    return false;
  }
  *out = std::move(s);
  return true;
}

bool LoadScenario(const std::string& path, Scenario* out, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot read";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (!ParseScenario(text.str(), path, out, error)) return false;
  out->name = std::filesystem::path(path).stem().string();
  return true;
}

namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string ShapeYaml(const v1::Obstacle& o) {
  std::ostringstream s;
  if (o.has_disc()) {
    s << "disc: {x_m: " << Num(o.disc().x_m()) << ", y_m: " << Num(o.disc().y_m())
      << ", radius_m: " << Num(o.disc().radius_m()) << "}";
  } else {
    s << "polygon: {vertices: [";
    for (int i = 0; i < o.polygon().vertices_size(); ++i) {
      s << (i ? ", " : "") << "{x_m: " << Num(o.polygon().vertices(i).x_m())
        << ", y_m: " << Num(o.polygon().vertices(i).y_m()) << "}";
    }
    s << "]}";
  }
  return s.str();
}

std::string MotionYaml(const v1::Obstacle& o) {
  std::ostringstream s;
  if (o.has_velocity()) {
    s << "    velocity: {vx_mps: " << Num(o.velocity().vx_mps())
      << ", vy_mps: " << Num(o.velocity().vy_mps()) << "}\n";
  } else if (o.has_path()) {
    s << "    path:\n      points:\n";
    for (const v1::TimedPoint& p : o.path().points()) {
      s << "        - {t_s: " << Num(p.t_s()) << ", x_m: " << Num(p.x_m())
        << ", y_m: " << Num(p.y_m()) << "}\n";
    }
  }
  return s.str();
}

}  // namespace

std::string ScenarioYaml(const Scenario& sc) {
  std::ostringstream s;
  s << "map: " << sc.map << "\nmodel: " << sc.model << "\nplanner: " << sc.planner << "\n";
  if (sc.blossom) s << "blossom: " << sc.blossom << "\n";
  if (!sc.map_file.empty()) s << "map_file: " << sc.map_file << "\n";
  s << "start: [";
  for (size_t i = 0; i < sc.start.size(); ++i) s << (i ? ", " : "") << Num(sc.start[i]);
  s << "]\ngoal: {x_m: " << Num(sc.goal_x_m) << ", y_m: " << Num(sc.goal_y_m)
    << ", tolerance_m: " << Num(sc.goal_tolerance_m) << "}\n";
  s << "replan_period_s: " << Num(sc.replan_period_s) << "\nbudget_ms: " << Num(sc.budget_ms)
    << "\n";
  if (sc.deadline_ms > 0) s << "deadline_ms: " << Num(sc.deadline_ms) << "\n";
  s << "duration_limit_s: " << Num(sc.duration_limit_s)
    << "\nprediction: " << PredictionName(sc.prediction)
    << "\nswitch_margin: " << Num(sc.switch_margin)
    << "\nsafety_margin_m: " << Num(sc.safety_margin_m)
    << "\nactuation_noise: " << Num(sc.actuation_noise) << "\nseed: " << sc.seed << "\n";
  if (sc.reference_duration_s > 0) {
    s << "reference_duration_s: " << Num(sc.reference_duration_s) << "\n";
  }
  s << "obstacles:" << (sc.obstacles.empty() ? " []\n" : "\n");
  for (const WorldObstacle& w : sc.obstacles) {
    s << "  - id: " << w.obstacle.id() << "\n    " << ShapeYaml(w.obstacle) << "\n"
      << MotionYaml(w.obstacle);
    if (w.appears_at_s > 0) s << "    appears_at_s: " << Num(w.appears_at_s) << "\n";
  }
  return s.str();
}

namespace {

// The obstacle's shape moved by (dx, dy), without motion.
v1::Obstacle Moved(const v1::Obstacle& o, double dx, double dy) {
  v1::Obstacle out;
  out.set_id(o.id());
  if (o.has_disc()) {
    *out.mutable_disc() = o.disc();
    out.mutable_disc()->set_x_m(o.disc().x_m() + dx);
    out.mutable_disc()->set_y_m(o.disc().y_m() + dy);
  } else {
    for (const v1::Point2& v : o.polygon().vertices()) {
      v1::Point2* p = out.mutable_polygon()->add_vertices();
      p->set_x_m(v.x_m() + dx);
      p->set_y_m(v.y_m() + dy);
    }
  }
  return out;
}

v1::Obstacle SeenPerfect(const v1::Obstacle& o, double now_s) {
  if (o.has_path()) {
    v1::Obstacle out = o;
    for (v1::TimedPoint& p : *out.mutable_path()->mutable_points()) p.set_t_s(p.t_s() - now_s);
    return out;
  }
  const Offset at = ObstacleOffsetAt(o, now_s);
  v1::Obstacle out = Moved(o, at.dx_m, at.dy_m);
  if (o.has_velocity()) *out.mutable_velocity() = o.velocity();
  return out;
}

v1::Obstacle SeenConstantVelocity(const WorldObstacle& w, double now_s, double period_s) {
  const Offset at = ObstacleOffsetAt(w.obstacle, now_s);
  v1::Obstacle out = Moved(w.obstacle, at.dx_m, at.dy_m);
  const double before_s = std::max(now_s - period_s, w.appears_at_s);
  const double dt = now_s - before_s;
  if (dt <= 0) return out;
  const Offset prev = ObstacleOffsetAt(w.obstacle, before_s);
  const double vx = (at.dx_m - prev.dx_m) / dt;
  const double vy = (at.dy_m - prev.dy_m) / dt;
  if (vx != 0.0 || vy != 0.0) {
    out.mutable_velocity()->set_vx_mps(vx);
    out.mutable_velocity()->set_vy_mps(vy);
  }
  return out;
}

}  // namespace

std::vector<v1::Obstacle> SeenObstacles(const Scenario& scenario, double now_s, double period_s,
                                        Prediction prediction) {
  std::vector<v1::Obstacle> seen;
  for (const WorldObstacle& w : scenario.obstacles) {
    if (!Exists(w, now_s)) continue;
    seen.push_back(prediction == Prediction::kPerfect ? SeenPerfect(w.obstacle, now_s)
                                                      : SeenConstantVelocity(w, now_s, period_s));
  }
  return seen;
}

}  // namespace lcplan::client::drive
