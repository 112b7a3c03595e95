#include "client/experiment/config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>

#include "absl/status/status.h"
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

// Every parse error is kInvalidArgument.
absl::Status Invalid(const std::string& message) { return absl::InvalidArgumentError(message); }

// `node` as T into *out: "<what> has the wrong type", or for a string "<what> is not valid UTF-8".
template <typename T>
absl::Status Read(const YAML::Node& node, const std::string& what, T* out) {
  try {
    *out = node.as<T>();
  } catch (const YAML::Exception&) {
    return Invalid(what + " has the wrong type");
  }
  if constexpr (std::is_same_v<T, std::string>) {
    if (!ValidUtf8(*out)) return Invalid(what + " is not valid UTF-8");
  }
  return absl::OkStatus();
}

// Read() when the key is given; *out keeps its default otherwise.
template <typename T>
absl::Status ReadIfGiven(const YAML::Node& node, const std::string& what, T* out) {
  return node ? Read(node, what, out) : absl::OkStatus();
}

// Every entry of `list` appended to *out.
template <typename T>
absl::Status ReadEach(const YAML::Node& list, const std::string& what, std::vector<T>* out) {
  for (const YAML::Node& n : list) {
    T value{};
    if (absl::Status s = Read(n, what, &value); !s.ok()) return s;
    out->push_back(std::move(value));
  }
  return absl::OkStatus();
}

// The first error of `steps`, in order (each step reads its own key, so all may run).
absl::Status FirstNotOk(std::initializer_list<absl::Status> steps) {
  for (const absl::Status& s : steps) {
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

// A non-empty list of strings, when given.
absl::Status ReadStringList(const YAML::Node& node, const std::string& what,
                            std::vector<std::string>* out) {
  if (!node) return absl::OkStatus();
  if (!node.IsSequence() || node.size() == 0) return Invalid(what + " must be a non-empty list");
  return ReadEach(node, what + " entry", out);
}

// A planner entry's keys are name, blossom and params.
absl::Status CheckPlannerKeys(const YAML::Node& node, const std::string& name) {
  for (const auto& kv : node) {
    std::string key;
    if (absl::Status s = Read(kv.first, "a planners[] key", &key); !s.ok()) return s;
    if (key != "name" && key != "blossom" && key != "params") {
      return Invalid("planners[] entry " + name + ": unknown key \"" + key +
                     "\" (an entry has name, blossom and params)");
    }
  }
  return absl::OkStatus();
}

absl::Status ReadPlannerParams(const YAML::Node& params, const std::string& name,
                               std::map<std::string, std::string>* out) {
  if (!params) return absl::OkStatus();
  if (!params.IsMap()) return Invalid("planners[].params of " + name + " must be a mapping");
  for (const auto& kv : params) {
    std::string key;
    absl::Status s = Read(kv.first, "planners[].params key", &key);
    if (s.ok()) s = Read(kv.second, "planners[].params." + key, &(*out)[key]);
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

// blossom: one size or a list of them.
absl::Status ReadBlossom(const YAML::Node& b, std::vector<uint32_t>* out) {
  if (!b) return absl::OkStatus();
  if (!b.IsScalar()) return ReadEach(b, "planners[].blossom", out);
  out->emplace_back();
  return Read(b, "planners[].blossom", &out->back());
}

absl::StatusOr<PlannerSpec> ParsePlanner(const YAML::Node& node) {
  PlannerSpec p;
  absl::Status s;
  if (node.IsScalar()) {
    s = Read(node, "planners entry", &p.name);
  } else if (node.IsMap() && node["name"]) {
    s = Read(node["name"], "planners[].name", &p.name);
    if (s.ok()) s = CheckPlannerKeys(node, p.name);
    if (s.ok()) s = ReadPlannerParams(node["params"], p.name, &p.params);
    if (s.ok()) s = ReadBlossom(node["blossom"], &p.blossom);
  } else {
    s = Invalid("planners entries are a name or {name, blossom, params}");
  }
  if (!s.ok()) return s;
  if (p.blossom.empty()) p.blossom.push_back(0);
  return p;
}

// The planners list, when given; an entry (name and blossom size) listed twice is refused.
absl::Status ParsePlanners(const YAML::Node& node, std::vector<PlannerSpec>* planners) {
  if (!node) return absl::OkStatus();
  if (!node.IsSequence()) return Invalid("planners must be a list");
  std::set<std::string> seen;
  for (const YAML::Node& n : node) {
    absl::StatusOr<PlannerSpec> p = ParsePlanner(n);
    if (!p.ok()) return p.status();
    for (uint32_t b : p->blossom) {
      const std::string label = p->name + " blossom " + std::to_string(b);
      if (!seen.insert(label).second) return Invalid("planners lists " + label + " twice");
    }
    planners->push_back(*std::move(p));
  }
  return absl::OkStatus();
}

// seeds: N (1..N, at most 100000) or a list.
absl::Status ParseSeeds(const YAML::Node& node, std::vector<uint64_t>* seeds) {
  if (!node) return absl::OkStatus();
  if (!node.IsScalar()) return ReadEach(node, "seeds entry", seeds);
  uint64_t n = 0;
  if (absl::Status s = Read(node, "seeds", &n); !s.ok()) return s;
  for (uint64_t i = 1; i <= n && i <= 100000; ++i) seeds->push_back(i);
  return absl::OkStatus();
}

// bottleneck_clearance_m: a number, or inf / .inf.
absl::Status ReadClearance(const YAML::Node& node, const std::string& what, double* out) {
  std::string text;
  if (absl::Status s = Read(node, what, &text); !s.ok()) return s;
  if (text != "inf" && text != ".inf") return Read(node, what, out);
  *out = std::numeric_limits<double>::infinity();
  return absl::OkStatus();
}

absl::StatusOr<ProblemSpec> ParseProblem(const YAML::Node& node, const std::string& what) {
  ProblemSpec p;
  const YAML::Node start = node["start"], goal = node["goal"];
  if (!start || !start.IsSequence() || (start.size() != 2 && start.size() != 3)) {
    return Invalid(what + ".start must be [x, y] or [x, y, theta]");
  }
  if (!goal || !goal.IsSequence() || goal.size() != 2)
    return Invalid(what + ".goal must be [x, y]");
  absl::Status s;
  for (size_t i = 0; s.ok() && i < start.size(); ++i)
    s = Read(start[i], what + ".start", &p.start[i]);
  for (size_t i = 0; s.ok() && i < 2; ++i) s = Read(goal[i], what + ".goal", &p.goal[i]);
  if (s.ok()) s = ReadIfGiven(node["tolerance_m"], what + ".tolerance_m", &p.tolerance_m);
  if (s.ok()) s = ReadIfGiven(node["lower_bound_s"], what + ".lower_bound_s", &p.lower_bound_s);
  if (s.ok() && node["bottleneck_clearance_m"]) {
    s = ReadClearance(node["bottleneck_clearance_m"], what, &p.bottleneck_clearance_m);
  }
  if (!s.ok()) return s;
  return p;
}

absl::Status ParseProblems(const YAML::Node& node, ExperimentConfig* c) {
  if (!node.IsMap()) return Invalid("problems must map each map name to a list");
  for (const auto& kv : node) {
    std::string map;
    if (absl::Status s = Read(kv.first, "problems key", &map); !s.ok()) return s;
    std::vector<ProblemSpec>& list = c->problems[map];
    int i = 0;
    for (const YAML::Node& n : kv.second) {
      absl::StatusOr<ProblemSpec> p =
          ParseProblem(n, "problems." + map + "[" + std::to_string(i++) + "]");
      if (!p.ok()) return p.status();
      list.push_back(*p);
    }
  }
  return absl::OkStatus();
}

// problems_file, relative to base_dir: a regular file with a problems: mapping.
absl::Status ParseProblemsFile(const YAML::Node& node, const std::string& base_dir,
                               ExperimentConfig* c) {
  std::string name;
  if (absl::Status s = Read(node, "problems_file", &name); !s.ok()) return s;
  const std::filesystem::path file = std::filesystem::path(base_dir) / name;
  const std::string what = "problems_file " + file.string();
  // A device or pipe (/dev/zero, a FIFO) would be read without end.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return Invalid(what + " is not a regular file");
  YAML::Node other;
  try {
    other = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    return Invalid(what + ": " + e.what());
  }
  if (!other.IsMap() || !other["problems"]) return Invalid(what + " has no problems: mapping");
  return ParseProblems(other["problems"], c);
}

absl::Status CheckProblemsPerMap(ExperimentConfig* c) {
  for (const std::string& m : c->maps) {
    auto it = c->problems.find(m);
    if (it == c->problems.end() || it->second.empty()) {
      return Invalid("no problems listed for map " + m);
    }
    if (c->problems_per_map > 0) {
      if (static_cast<int>(it->second.size()) < c->problems_per_map) {
        return Invalid("map " + m + " lists " + std::to_string(it->second.size()) +
                       " problems, fewer than problems_per_map");
      }
      it->second.resize(c->problems_per_map);
    }
  }
  return absl::OkStatus();
}

absl::Status Validate(ExperimentConfig* c) {
  if (c->maps.empty()) return Invalid("maps is missing");
  if (c->robots.empty()) return Invalid("robots is missing");
  if (c->planners.empty()) return Invalid("planners is missing");
  if (c->seeds.empty()) return Invalid("seeds is missing");
  if (!(c->budget_ms > 0)) return Invalid("budget_ms must be > 0");
  if (c->problems_per_map < 0) return Invalid("problems_per_map must be >= 0");
  if (c->inflight < 0) return Invalid("inflight must be >= 0");
  if (absl::Status s = CheckProblemsPerMap(c); !s.ok()) return s;
  // Problems of maps the experiment does not use play no part.
  for (auto it = c->problems.begin(); it != c->problems.end();) {
    bool used = false;
    for (const std::string& m : c->maps) used = used || m == it->first;
    it = used ? std::next(it) : c->problems.erase(it);
  }
  return absl::OkStatus();
}

absl::Status CheckKeys(const YAML::Node& root) {
  if (!root.IsMap()) return Invalid("the config must be a mapping");
  for (const auto& kv : root) {
    std::string key;
    if (absl::Status s = Read(kv.first, "a key", &key); !s.ok()) return s;
    if (!KnownKeys().count(key)) return Invalid("unknown key \"" + key + "\"");
  }
  return absl::OkStatus();
}

absl::Status ParseRoot(const YAML::Node& root, const std::string& base_dir, ExperimentConfig* c) {
  absl::Status s = CheckKeys(root);
  if (s.ok()) {
    s = FirstNotOk({ReadIfGiven(root["name"], "name", &c->name),
                    ReadIfGiven(root["map_dir"], "map_dir", &c->map_dir),
                    ReadStringList(root["maps"], "maps", &c->maps),
                    ReadStringList(root["robots"], "robots", &c->robots)});
  }
  if (s.ok()) s = ParsePlanners(root["planners"], &c->planners);
  if (s.ok()) s = ParseSeeds(root["seeds"], &c->seeds);
  if (s.ok()) {
    s = FirstNotOk({ReadIfGiven(root["budget_ms"], "budget_ms", &c->budget_ms),
                    ReadIfGiven(root["max_iterations"], "max_iterations", &c->max_iterations),
                    ReadIfGiven(root["problems_per_map"], "problems_per_map", &c->problems_per_map),
                    ReadIfGiven(root["inflight"], "inflight", &c->inflight)});
  }
  if (s.ok() && root["problems"]) s = ParseProblems(root["problems"], c);
  if (s.ok() && root["problems_file"]) s = ParseProblemsFile(root["problems_file"], base_dir, c);
  return s.ok() ? Validate(c) : s;
}

}  // namespace

std::string RunSpec::key() const {
  std::ostringstream out;
  out << robot << "/" << map << "/" << problem << "/" << planner << "/" << blossom << "/" << seed;
  return out.str();
}

absl::StatusOr<ExperimentConfig> ParseConfig(const std::string& text, const std::string& base_dir) {
  ExperimentConfig config;
  absl::Status s;
  try {
    s = ParseRoot(YAML::Load(text), base_dir, &config);
  } catch (const YAML::Exception& e) {  // yaml-cpp's own: syntax errors, a subscript of a scalar
    s = Invalid(e.what());
  }
  if (!s.ok()) return s;
  return config;
}

absl::StatusOr<ExperimentConfig> LoadConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  absl::StatusOr<ExperimentConfig> config = ParseConfig(text.str(), dir.empty() ? "." : dir);
  if (!config.ok()) {
    return absl::Status(config.status().code(),
                        path + ": " + std::string(config.status().message()));
  }
  return config;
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
