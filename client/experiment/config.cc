#include "client/experiment/config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>

#include "nlohmann/json.hpp"
#include "yaml-cpp/yaml.h"

namespace lcplan::client::experiment {
namespace {

const std::set<std::string>& KnownKeys() {
  static const std::set<std::string> keys = {"name",      "map_dir",        "maps",
                                             "robots",    "planners",       "seeds",
                                             "budget_ms", "max_iterations", "problems_per_map",
                                             "inflight",  "problems",       "problems_file"};
  return keys;
}

struct Error {
  std::string what;
};

// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF), which the JSON
// the config is echoed into requires.
bool ValidUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = byte(i);
    int n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;  // cut short
    if (byte(i + 1) < lo || byte(i + 1) > hi) return false;
    for (int k = 2; k <= n; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return false;
    }
    i += n + 1;
  }
  return true;
}

template <typename T>
T As(const YAML::Node& node, const std::string& what) {
  T value;
  try {
    value = node.as<T>();
  } catch (const YAML::Exception&) {
    throw Error{what + " has the wrong type"};
  }
  if constexpr (std::is_same_v<T, std::string>) {
    if (!ValidUtf8(value)) throw Error{what + " is not valid UTF-8"};
  }
  return value;
}

std::vector<std::string> StringList(const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence() || node.size() == 0) throw Error{what + " must be a non-empty list"};
  std::vector<std::string> out;
  for (const YAML::Node& n : node) out.push_back(As<std::string>(n, what + " entry"));
  return out;
}

PlannerSpec ParsePlanner(const YAML::Node& node) {
  PlannerSpec p;
  if (node.IsScalar()) {
    p.name = As<std::string>(node, "planners entry");
  } else if (node.IsMap() && node["name"]) {
    p.name = As<std::string>(node["name"], "planners[].name");
    for (const auto& kv : node) {
      const std::string key = As<std::string>(kv.first, "a planners[] key");
      if (key != "name" && key != "blossom" && key != "params") {
        throw Error{"planners[] entry " + p.name + ": unknown key \"" + key +
                    "\" (an entry has name, blossom and params)"};
      }
    }
    if (const YAML::Node params = node["params"]) {
      if (!params.IsMap()) throw Error{"planners[].params of " + p.name + " must be a mapping"};
      for (const auto& kv : params) {
        const std::string key = As<std::string>(kv.first, "planners[].params key");
        p.params[key] = As<std::string>(kv.second, "planners[].params." + key);
      }
    }
    if (const YAML::Node b = node["blossom"]) {
      if (b.IsScalar()) {
        p.blossom.push_back(As<uint32_t>(b, "planners[].blossom"));
      } else {
        for (const YAML::Node& n : b) p.blossom.push_back(As<uint32_t>(n, "planners[].blossom"));
      }
    }
  } else {
    throw Error{"planners entries are a name or {name, blossom, params}"};
  }
  if (p.blossom.empty()) p.blossom.push_back(0);
  return p;
}

ProblemSpec ParseProblem(const YAML::Node& node, const std::string& what) {
  ProblemSpec p;
  const YAML::Node start = node["start"], goal = node["goal"];
  if (!start || !start.IsSequence() || (start.size() != 2 && start.size() != 3)) {
    throw Error{what + ".start must be [x, y] or [x, y, theta]"};
  }
  if (!goal || !goal.IsSequence() || goal.size() != 2) throw Error{what + ".goal must be [x, y]"};
  for (size_t i = 0; i < start.size(); ++i) p.start[i] = As<double>(start[i], what + ".start");
  for (size_t i = 0; i < 2; ++i) p.goal[i] = As<double>(goal[i], what + ".goal");
  if (node["tolerance_m"]) p.tolerance_m = As<double>(node["tolerance_m"], what + ".tolerance_m");
  if (node["lower_bound_s"]) {
    p.lower_bound_s = As<double>(node["lower_bound_s"], what + ".lower_bound_s");
  }
  if (node["bottleneck_clearance_m"]) {
    const std::string text = As<std::string>(node["bottleneck_clearance_m"], what);
    p.bottleneck_clearance_m = (text == "inf" || text == ".inf")
                                   ? std::numeric_limits<double>::infinity()
                                   : As<double>(node["bottleneck_clearance_m"], what);
  }
  return p;
}

void ParseProblems(const YAML::Node& node, ExperimentConfig* c) {
  if (!node.IsMap()) throw Error{"problems must map each map name to a list"};
  for (const auto& kv : node) {
    const std::string map = As<std::string>(kv.first, "problems key");
    std::vector<ProblemSpec>& list = c->problems[map];
    int i = 0;
    for (const YAML::Node& p : kv.second) {
      list.push_back(ParseProblem(p, "problems." + map + "[" + std::to_string(i++) + "]"));
    }
  }
}

void Validate(ExperimentConfig* c) {
  if (c->maps.empty()) throw Error{"maps is missing"};
  if (c->robots.empty()) throw Error{"robots is missing"};
  if (c->planners.empty()) throw Error{"planners is missing"};
  if (c->seeds.empty()) throw Error{"seeds is missing"};
  if (!(c->budget_ms > 0)) throw Error{"budget_ms must be > 0"};
  if (c->problems_per_map < 0) throw Error{"problems_per_map must be >= 0"};
  if (c->inflight < 0) throw Error{"inflight must be >= 0"};
  for (const std::string& m : c->maps) {
    auto it = c->problems.find(m);
    if (it == c->problems.end() || it->second.empty()) {
      throw Error{"no problems listed for map " + m};
    }
    if (c->problems_per_map > 0) {
      if (static_cast<int>(it->second.size()) < c->problems_per_map) {
        throw Error{"map " + m + " lists " + std::to_string(it->second.size()) +
                    " problems, fewer than problems_per_map"};
      }
      it->second.resize(c->problems_per_map);
    }
  }
  // Problems of maps the experiment does not use play no part.
  for (auto it = c->problems.begin(); it != c->problems.end();) {
    bool used = false;
    for (const std::string& m : c->maps) used = used || m == it->first;
    it = used ? std::next(it) : c->problems.erase(it);
  }
}

void ParseRoot(const YAML::Node& root, const std::string& base_dir, ExperimentConfig* c) {
  if (!root.IsMap()) throw Error{"the config must be a mapping"};
  for (const auto& kv : root) {
    const std::string key = As<std::string>(kv.first, "a key");
    if (!KnownKeys().count(key)) throw Error{"unknown key \"" + key + "\""};
  }
  if (root["name"]) c->name = As<std::string>(root["name"], "name");
  if (root["map_dir"]) c->map_dir = As<std::string>(root["map_dir"], "map_dir");
  if (root["maps"]) c->maps = StringList(root["maps"], "maps");
  if (root["robots"]) c->robots = StringList(root["robots"], "robots");
  if (const YAML::Node p = root["planners"]) {
    if (!p.IsSequence()) throw Error{"planners must be a list"};
    std::set<std::string> seen;
    for (const YAML::Node& n : p) {
      c->planners.push_back(ParsePlanner(n));
      for (uint32_t b : c->planners.back().blossom) {
        const std::string label = c->planners.back().name + " blossom " + std::to_string(b);
        if (!seen.insert(label).second) throw Error{"planners lists " + label + " twice"};
      }
    }
  }
  if (const YAML::Node s = root["seeds"]) {
    if (s.IsScalar()) {
      const uint64_t n = As<uint64_t>(s, "seeds");
      for (uint64_t i = 1; i <= n && i <= 100000; ++i) c->seeds.push_back(i);
    } else {
      for (const YAML::Node& n : s) c->seeds.push_back(As<uint64_t>(n, "seeds entry"));
    }
  }
  if (root["budget_ms"]) c->budget_ms = As<double>(root["budget_ms"], "budget_ms");
  if (root["max_iterations"]) {
    c->max_iterations = As<uint64_t>(root["max_iterations"], "max_iterations");
  }
  if (root["problems_per_map"]) {
    c->problems_per_map = As<int>(root["problems_per_map"], "problems_per_map");
  }
  if (root["inflight"]) c->inflight = As<int>(root["inflight"], "inflight");
  if (root["problems"]) ParseProblems(root["problems"], c);
  if (root["problems_file"]) {
    const std::filesystem::path file =
        std::filesystem::path(base_dir) / As<std::string>(root["problems_file"], "problems_file");
    // A device or pipe (/dev/zero, a FIFO) would be read without end.
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      throw Error{"problems_file " + file.string() + " is not a regular file"};
    }
    YAML::Node other;
    try {
      other = YAML::LoadFile(file.string());
    } catch (const YAML::Exception& e) {
      throw Error{"problems_file " + file.string() + ": " + e.what()};
    }
    if (!other.IsMap() || !other["problems"]) {
      throw Error{"problems_file " + file.string() + " has no problems: mapping"};
    }
    ParseProblems(other["problems"], c);
  }
  Validate(c);
}

}  // namespace

std::string RunSpec::key() const {
  std::ostringstream out;
  out << robot << "/" << map << "/" << problem << "/" << planner << "/" << blossom << "/" << seed;
  return out.str();
}

bool ParseConfig(const std::string& text, const std::string& base_dir, ExperimentConfig* config,
                 std::string* error) {
  *config = ExperimentConfig{};
  try {
    ParseRoot(YAML::Load(text), base_dir, config);
  } catch (const Error& e) {
    *error = e.what;
    return false;
  } catch (const YAML::Exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

bool LoadConfig(const std::string& path, ExperimentConfig* config, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path;
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (!ParseConfig(text.str(), dir.empty() ? "." : dir, config, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

std::string CanonicalJson(const ExperimentConfig& c) {
  nlohmann::ordered_json j;
  j["name"] = c.name;
  j["maps"] = c.maps;
  j["robots"] = c.robots;
  nlohmann::ordered_json planners = nlohmann::ordered_json::array();
  for (const PlannerSpec& p : c.planners) {
    nlohmann::ordered_json planner = {{"name", p.name}, {"blossom", p.blossom}};
    // Only when given, so that a config without parameters keeps its canonical text.
    if (!p.params.empty()) planner["params"] = p.params;
    planners.push_back(std::move(planner));
  }
  j["planners"] = planners;
  j["seeds"] = c.seeds;
  j["budget_ms"] = c.budget_ms;
  j["max_iterations"] = c.max_iterations;
  nlohmann::ordered_json problems = nlohmann::ordered_json::object();
  for (const auto& [map, list] : c.problems) {
    nlohmann::ordered_json l = nlohmann::ordered_json::array();
    for (const ProblemSpec& p : list) {
      l.push_back({{"start", {p.start[0], p.start[1], p.start[2]}},
                   {"goal", {p.goal[0], p.goal[1]}},
                   {"tolerance_m", p.tolerance_m},
                   {"lower_bound_s", p.lower_bound_s},
                   {"bottleneck_clearance_m", std::isfinite(p.bottleneck_clearance_m)
                                                  ? nlohmann::ordered_json(p.bottleneck_clearance_m)
                                                  : nlohmann::ordered_json("inf")}});
    }
    problems[map] = l;
  }
  j["problems"] = problems;
  return j.dump();
}

std::vector<RunSpec> ExpandRuns(const ExperimentConfig& c) {
  std::vector<RunSpec> runs;
  for (const std::string& robot : c.robots) {
    for (const std::string& map : c.maps) {
      const int n = static_cast<int>(c.problems.at(map).size());
      for (int problem = 0; problem < n; ++problem) {
        for (uint64_t seed : c.seeds) {
          for (const PlannerSpec& p : c.planners) {
            for (uint32_t b : p.blossom) {
              runs.push_back(RunSpec{robot, map, p.name, b, problem, seed, p.params});
            }
          }
        }
      }
    }
  }
  return runs;
}

}  // namespace lcplan::client::experiment
