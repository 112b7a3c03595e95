// lcplan-bench-edges: how good are the edges each expansion function proposes? (Default: both
// shipped models, so `make bench` runs it as it is.)
//
// Over many random tree-like states on a map (position uniform in free space, heading uniform,
// second order: wheel speeds uniform in the robot's bounds) with a goal from the seeded problem
// generator, each expansion function (random, lc_sample, lc_ma) proposes a blossom of edges, as
// DIRT would ask for it. Reported per expansion function:
//   reach_eps     learned edges only: share whose end is within the paper's epsilon of the
//                 waypoint the controller aimed at (every part under its own epsilon; for lc_ma
//                 the blossom's medial-axis waypoint counts with its lc_sample ones)
//   reach_pos_m   median position error to that waypoint
//   duration_s    mean edge duration
//   progress_mps  mean (goal distance at the start - at the end) / duration over all edges
//   valid         share of edges free of collision
//   best_eff      for the edge DIRT keeps from the blossom (the first collision-free one in its
//                 order: exploit edge, then lowest h(end)), progress / (duration * max speed),
//                 1 = straight at top speed
//   best_dur_s    its duration
//   end_speed     second order: mean forward speed at the end of the chosen edge, m/s
// and the same split by the state's forward speed (slow < 0.25 m/s <= mid < 0.5 m/s <= fast).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/plan/expanders/expander.h"
#include "core/plan/expanders/learned_expanders.h"
#include "core/plan/planners.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/learn/controller.h"
#include "lcplan/learn/random.h"
#include "lcplan/medial/vector_field.h"
#include "lcplan/plan/problems.h"
#include "lcplan/stats/quantile.h"

namespace lcplan {
namespace {

using dynamics::State;

struct Sums {
  long edges = 0, valid = 0, aimed = 0, reached = 0, chosen = 0;
  double duration_s = 0, progress_mps = 0, best_eff = 0, best_dur_s = 0, end_speed = 0;
  std::vector<double> pos_err;
  void Add(const Sums& o) {
    edges += o.edges, valid += o.valid, aimed += o.aimed, reached += o.reached;
    chosen += o.chosen;
    duration_s += o.duration_s, progress_mps += o.progress_mps, best_eff += o.best_eff;
    best_dur_s += o.best_dur_s, end_speed += o.end_speed;
    pos_err.insert(pos_err.end(), o.pos_err.begin(), o.pos_err.end());
  }
};

const char* SpeedClass(const State& s) {
  const double v = 0.5 * (s.v_left + s.v_right);
  return v < 0.25 ? "slow" : v < 0.5 ? "mid" : "fast";
}

// dirt_ma's parameters at their registry defaults.
plan::ParamValues MedialDefaults() {
  return *plan::ParseParams(*plan::FindPlannerEntry("dirt_ma"), {});
}

// The expansion function `name` for `goal`, with dirt_ma's registry defaults for lc_ma.
absl::StatusOr<std::unique_ptr<plan::Expander>> MakeExpansion(const std::string& name,
                                                              const plan::PlanWorld& world,
                                                              const plan::GoalSpec& goal) {
  if (name == "random") return std::make_unique<plan::RandomExpander>(world.robot);
  if (name == "lc_sample") return std::make_unique<plan::LcSampleExpander>(world.controller);
  if (name != "lc_ma") {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown expansion '", name, "' (random, lc_sample, lc_ma)"));
  }
  const plan::ParamValues defaults = MedialDefaults();
  return plan::MakeMedialExpander(world, goal, defaults.Double("medial_weight"),
                                  defaults.Bool("medial_forward_speed"),
                                  defaults.Bool("medial_reachable"));
}

// The waypoint and edge a learned expansion aims at, exactly as the expanders build them.
struct Aimed {
  State waypoint;
  learn::Prediction p;
};

struct Args {
  std::string maps_dir = bundle::kDefaultBundleDir;
  std::string maps = "Berlin_1_512,Boston_1_512,London_1_512";
  std::string models = "models/first_order.lcm,models/second_order.lcm";
  std::string expansions = "random,lc_sample,lc_ma";
  int blossom = 8;
  int states = 2000;
  uint64_t seed = 1;
  bool json = false;
};

int RunModel(const Args& a, const std::string& model_path);

int Main(int argc, char** argv) {
  Args a;
  CLI::App app{"lcplan-bench-edges: edge quality of DIRT's expansion functions"};
  app.add_option("--maps", a.maps_dir, "directory of NAME.lcmap bundles");
  app.add_option("--map", a.maps, "map names, comma separated");
  app.add_option("--model", a.models,
                 "controller models (.lcm), comma separated; each fixes a robot");
  app.add_option("--expansions", a.expansions, "expansion functions, comma separated");
  app.add_option("--blossom", a.blossom, "edges per blossom")->check(CLI::Range(1, 64));
  app.add_option("--states", a.states, "random states per map")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", a.seed, "seed of states and expansions");
  app.add_flag("--json", a.json, "one JSON line per expansion function and speed class");
  CLI11_PARSE(app, argc, argv);
  const std::vector<std::string> models = absl::StrSplit(a.models, ',', absl::SkipEmpty());
  for (const std::string& m : models) {
    if (int rc = RunModel(a, m); rc != 0) return rc;
  }
  return 0;
}

// The report for one model (its robot) over every map.
int RunModel(const Args& a, const std::string& model_path) {
  auto controller = learn::Controller::Load(model_path);
  if (!controller.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(controller.status().message()).c_str());
    return 1;
  }
  const dynamics::Robot& robot = (*controller)->robot();
  const bool second = robot.system() == dynamics::System::kSecondOrder;
  const dynamics::Epsilon eps = dynamics::PaperEpsilon(robot);
  const std::vector<std::string> expansions = absl::StrSplit(a.expansions, ',', absl::SkipEmpty());
  const double medial_w = MedialDefaults().Double("medial_weight");
  // [expansion][speed class]
  std::map<std::string, std::map<std::string, Sums>> sums;

  const std::vector<std::string> map_names = absl::StrSplit(a.maps, ',', absl::SkipEmpty());
  for (const std::string& name : map_names) {
    auto bundle = bundle::LoadBundle(absl::StrCat(a.maps_dir, "/", name, ".lcmap"));
    if (!bundle.ok()) {
      std::fprintf(stderr, "error: %s\n", std::string(bundle.status().message()).c_str());
      return 1;
    }
    plan::PlanWorld world;
    world.bundle = *bundle;
    world.controller = *controller;
    world.robot = robot;
    auto problems = plan::GenerateProblems(world, 10, a.seed);
    if (!problems.ok()) {
      std::fprintf(stderr, "error: %s\n", std::string(problems.status().message()).c_str());
      return 1;
    }
    const map::GridMap& grid = (*bundle)->map();
    std::mt19937_64 rng(learn::MixSeed(a.seed, std::hash<std::string>{}(name)));
    for (const std::string& ex : expansions) {
      // One expander per problem (lc_ma's field is per goal).
      std::vector<std::unique_ptr<plan::Expander>> expanders;
      std::vector<std::shared_ptr<const medial::AttractiveField>> fields;
      for (const plan::Problem& pr : *problems) {
        auto e = MakeExpansion(ex, world, pr.goal);
        if (!e.ok()) {
          std::fprintf(stderr, "error: %s\n", std::string(e.status().message()).c_str());
          return 1;
        }
        expanders.push_back(*std::move(e));
        auto f = (*bundle)->fields().ForGoal(pr.goal.x_m, pr.goal.y_m);
        fields.push_back(f.ok() ? *f : nullptr);
      }
      std::mt19937_64 srng(learn::MixSeed(a.seed, 7));  // same states for every expansion
      std::vector<plan::Edge> edges;
      std::vector<State> traj;
      for (int i = 0; i < a.states; ++i) {
        const size_t k = static_cast<size_t>(learn::UniformUnit(srng) * problems->size());
        const plan::GoalSpec& goal = (*problems)[k].goal;
        State s;
        do {
          s.x = learn::UniformIn(srng, 0.0, grid.width_m());
          s.y = learn::UniformIn(srng, 0.0, grid.height_m());
        } while (!(*bundle)->collision().IsPositionValid(s.x, s.y));
        s.theta = learn::UniformIn(srng, -std::numbers::pi, std::numbers::pi);
        if (second) {
          s.v_left =
              learn::UniformIn(srng, -robot.wheel_speed_max_mps(), robot.wheel_speed_max_mps());
          s.v_right =
              learn::UniformIn(srng, -robot.wheel_speed_max_mps(), robot.wheel_speed_max_mps());
        }
        Sums& out = sums[ex][second ? SpeedClass(s) : "all"];
        const auto goal_d = [&](const State& x) {
          return std::hypot(x.x - goal.x_m, x.y - goal.y_m);
        };
        edges.clear();
        std::mt19937_64 erng(learn::MixSeed(a.seed, 1000 + i));
        expanders[k]->Expand(s, a.blossom, true, erng, &edges);
        double best_h = INFINITY;
        const plan::Edge* best = nullptr;
        State best_end;
        for (const plan::Edge& e : edges) {
          robot.Propagate(s, e.control, e.steps, &traj);
          const State& end = traj.back();
          const double dur = e.steps * robot.step_s();
          const bool valid = (*bundle)->collision().IsTrajectoryValid(traj);
          ++out.edges;
          out.valid += valid;
          out.duration_s += dur;
          out.progress_mps += (goal_d(s) - goal_d(end)) / dur;
          // DIRT's order: an exploit edge first, then the lowest h(end).
          const double rank = e.exploit ? -1.0 : goal_d(end);
          if (valid && rank < best_h) {
            best_h = rank;
            best = &e;
            best_end = end;
          }
        }
        if (best != nullptr) {
          const double dur = best->steps * robot.step_s();
          ++out.chosen;
          out.best_eff += (goal_d(s) - goal_d(best_end)) / (dur * robot.max_speed_mps());
          out.best_dur_s += dur;
          out.end_speed += 0.5 * (best_end.v_left + best_end.v_right);
        }
        // Waypoint reach of the learned expansion (the same calls the expanders make).
        if (ex == "random") continue;
        std::mt19937_64 wrng(learn::MixSeed(a.seed, 2000000 + i));
        for (int j = 0; j < a.blossom; ++j) {
          Aimed aim;
          if (ex == "lc_ma" && j == 0 && fields[k] != nullptr) {
            const medial::MedialWaypoint m =
                fields[k]->Waypoint(s, (*controller)->reach_m(), medial_w);
            if (m.stop == medial::WaypointStop::kNoDirection) continue;
            aim.waypoint.x = m.x_m;
            aim.waypoint.y = m.y_m;
            aim.waypoint.theta = m.heading_rad;
            aim.waypoint.v_left = aim.waypoint.v_right = second ? robot.wheel_speed_max_mps() : 0;
            // medial_reachable's default: the reachable state nearest to the medial waypoint.
            aim.waypoint = (*controller)->NearestReachable(s, aim.waypoint);
          } else {
            aim.waypoint = (*controller)->SampleWaypoint(s, wrng);
          }
          aim.p = (*controller)->Predict(s, aim.waypoint);
          const State end = robot.Propagate(s, aim.p.control, aim.p.steps);
          ++out.aimed;
          out.reached += dynamics::WithinEpsilon(end, aim.waypoint, eps);
          out.pos_err.push_back(dynamics::DistanceE(end, aim.waypoint));
        }
      }
    }
  }

  const std::string robot_name(dynamics::SystemName(robot.system()));
  if (!a.json) {
    std::printf("%s (%s), %d states per map, blossom %d\n", robot_name.c_str(), model_path.c_str(),
                a.states, a.blossom);
    std::printf("%-10s %-6s %7s %9s %9s %8s %8s %8s %9s %9s %9s\n", "expansion", "speed", "edges",
                "reach_eps", "reach_pos", "dur_s", "prog_mps", "valid", "best_eff", "best_dur",
                "end_speed");
  }
  for (const std::string& ex : expansions) {
    Sums all;
    std::vector<std::pair<std::string, const Sums*>> rows;
    for (const auto& [cls, s] : sums[ex]) {
      all.Add(s);
      rows.push_back({cls, &s});
    }
    if (rows.size() > 1) rows.push_back({"all", &all});
    for (const auto& [cls, s] : rows) {
      const double reach = s->aimed ? static_cast<double>(s->reached) / s->aimed : NAN;
      const double n = std::max<long>(1, s->edges), c = std::max<long>(1, s->chosen);
      if (a.json) {
        jsonl::Json j;
        j["robot"] = robot_name;
        j["expansion"] = ex;
        j["speed_class"] = cls;
        j["edges"] = s->edges;
        j["reach_eps"] = reach;
        j["reach_pos_median_m"] = stats::Median(s->pos_err);
        j["duration_mean_s"] = s->duration_s / n;
        j["progress_mean_mps"] = s->progress_mps / n;
        j["valid_share"] = s->valid / n;
        j["best_efficiency"] = s->best_eff / c;
        j["best_duration_mean_s"] = s->best_dur_s / c;
        j["best_end_speed_mps"] = s->end_speed / c;
        jsonl::PrintJsonLine(j);
      } else {
        std::printf("%-10s %-6s %7ld %9.3f %9.3f %8.2f %8.3f %8.3f %9.3f %9.2f %9.3f\n", ex.c_str(),
                    cls.c_str(), s->edges, reach, stats::Median(s->pos_err), s->duration_s / n,
                    s->progress_mps / n, s->valid / n, s->best_eff / c, s->best_dur_s / c,
                    s->end_speed / c);
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace lcplan

int main(int argc, char** argv) { return lcplan::Main(argc, argv); }
