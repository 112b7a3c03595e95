// lcplan-bench-obstacles: planning among request obstacles (PlanWorld::scene), core only. Two
// parts, each printing JSON lines (one per measurement, then a summary):
//   speed    DIRT iterations per second with 100 moving and 50 static discs against none, same
//            problems and seeds, iteration-capped, as a ratio measured in the same run; and the
//            time to merge a 200 x 200 occupancy patch (a 10 m local costmap at 5 cm) into a
//            plan's world (plan::SetScene).
//   quality  the scenario generator (lcplan/plan/scenarios.h) on each map: blocking, crossing and
//            both, against each problem's obstacle-free plan; each planner at --budget-ms; a
//            problem counts as solvable when any planner solves it (the ones nobody solved in the
//            budget get a --reference-ms run of every planner); every exact trajectory is
//            re-checked by brute force in space and time (the scene's distances at 1/50 of a
//            step). Reports dirt_ma's share of the solvable problems and the paired cost
//            dirt_ma / dirt_rand (geometric mean over problems both solved).
// `make bench` runs the speed part (a few seconds); the quality part is selected with
// --part quality (minutes per map and robot; see bench/plan/README.md for a measured run).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <CLI/CLI.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/learn/controller.h"
#include "lcplan/map/map_dir.h"
#include "lcplan/plan/plan.h"
#include "lcplan/plan/problems.h"
#include "lcplan/plan/scenarios.h"
#include "lcplan/scene/scene.h"
#include "lcplan/stats/quantile.h"
#include "tests/support/scene_clearance.h"

namespace lcplan::plan {
namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  std::string part = "speed";
  std::string maps_dir = map::kDefaultMapDir;
  std::string maps = "Berlin_1_512";
  std::string models_dir = "models";
  std::string robots = "second_order";
  std::string planners = "dirt_ma,dirt_rand,dirt_lc";
  std::string kinds = "blocking,crossing,both";
  int problems = 5;
  int only_problem = -1;  // quality: run this problem index alone (-1: all)
  std::string dump_dir;   // quality: write each scene as an `lcplan plan --obstacles` file here
  int seeds = 2;
  std::uint64_t iterations = 20000;  // speed: the cap of every run
  double budget_ms = 2000.0;         // quality
  // quality: an iteration cap of every planner's run, 0 = none (with a large --budget-ms the runs
  // are then repeatable on any machine and load: for comparing variants, not planners' speed)
  std::uint64_t quality_iterations = 0;
  double reference_ms = 10000.0;  // quality: for problems nobody solved in budget_ms
  // quality: the obstacle-free plan the scenes are made from, capped by iterations (so the scenes,
  // and with them the problems, are the same on every machine and run) and a budget, ms
  std::uint64_t free_plan_iterations = 100000;
  double free_plan_ms = 60000.0;
  int moving = 100;
  int statics = 50;
  int patch_cells = 200;
  int patch_repeats = 20;
};

void Print(const jsonl::Json& j) { jsonl::PrintJsonLine(j); }

absl::StatusOr<PlanWorld> LoadWorld(const Args& a, const std::string& map,
                                    const std::string& robot) {
  const std::string bundle_path = absl::StrCat(a.maps_dir, "/", map, ".lcmap");
  absl::StatusOr<std::shared_ptr<const bundle::Bundle>> bundle = bundle::LoadBundle(bundle_path);
  if (!bundle.ok()) {
    absl::StatusOr<map::GridMap> grid =
        map::LoadMovingAiMap(absl::StrCat(a.maps_dir, "/", map, ".map"));
    if (!grid.ok()) return grid.status();
    bundle = bundle::Bundle::Build(*std::move(grid), bundle::BundleOptions{});
    if (!bundle.ok()) return bundle.status();
  }
  absl::StatusOr<std::shared_ptr<const learn::Controller>> c =
      learn::Controller::Load(absl::StrCat(a.models_dir, "/", robot, ".lcm"));
  if (!c.ok()) return c.status();
  PlanWorld w;
  w.bundle = *bundle;
  w.controller = *c;
  w.robot = (*c)->robot();
  return w;
}

// `planner` is a planner name, or a variant "NAME@key=value+key=value" (its parameters set; the
// label names it in the output, so variants and their baseline run in one run).
PlanQuery QueryOf(const Problem& p, const std::string& planner, int seed, double budget_ms,
                  std::uint64_t iterations) {
  PlanQuery q;
  const std::vector<std::string> parts = absl::StrSplit(planner, '@');
  q.planner = parts.front();
  if (parts.size() > 1) {
    for (absl::string_view kv : absl::StrSplit(parts[1], '+', absl::SkipEmpty())) {
      const std::vector<std::string> key_value = absl::StrSplit(kv, absl::MaxSplits('=', 1));
      q.params[key_value.front()] = key_value.size() > 1 ? key_value[1] : "";
    }
  }
  q.start = p.start;
  q.goal = p.goal;
  q.budget_ms = budget_ms;
  q.max_iterations = iterations;
  q.seed = static_cast<std::uint64_t>(seed);
  return q;
}

PlanResult RunQuery(const PlanWorld& world, const PlanQuery& q) {
  absl::StatusOr<ValidQuery> valid = ValidQuery::Create(world, q);
  if (!valid.ok()) {
    PlanResult r;
    r.outcome = Outcome::kNoSolution;
    r.message = std::string(valid.status().message());
    return r;
  }
  return Plan(world, *valid, nullptr, nullptr);
}

// Discs uniform in the map's free space, clear of the problems' starts and goals; `moving` of
// them walk at 0.5-1.5 m/s in uniform directions.
scene::SceneSpec RandomDiscs(const PlanWorld& world, const std::vector<Problem>& problems,
                             int statics, int moving, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const map::GridFrame& f = world.bundle->map().frame();
  std::uniform_real_distribution<double> ux(f.min_x_m(), f.max_x_m()), uy(f.min_y_m(), f.max_y_m());
  std::uniform_real_distribution<double> ur(0.2, 0.5), us(0.5, 1.5), ua(-M_PI, M_PI);
  scene::SceneSpec spec;
  while (static_cast<int>(spec.obstacles.size()) < statics + moving) {
    scene::ObstacleSpec o;
    o.centre = {ux(rng), uy(rng)};
    o.radius_m = ur(rng);
    if (world.bundle->collision().ClearanceLowerBound(o.centre.x_m, o.centre.y_m) < o.radius_m) {
      continue;
    }
    bool near_end = false;
    for (const Problem& p : problems) {
      near_end = near_end || std::hypot(p.start.x - o.centre.x_m, p.start.y - o.centre.y_m) < 3.0 ||
                 std::hypot(p.goal.x_m - o.centre.x_m, p.goal.y_m - o.centre.y_m) < 3.0;
    }
    if (near_end) continue;
    if (static_cast<int>(spec.obstacles.size()) >= statics) {
      const double speed = us(rng), angle = ua(rng);
      o.motion = scene::MotionKind::kVelocity;
      o.vx_mps = speed * std::cos(angle);
      o.vy_mps = speed * std::sin(angle);
    }
    spec.obstacles.push_back(o);
  }
  return spec;
}

// Iterations per second of every (problem, seed) run of dirt_ma in `world`.
double IterationRate(const PlanWorld& world, const std::vector<Problem>& problems, const Args& a,
                     const char* label) {
  double iterations = 0.0, seconds = 0.0;
  for (const Problem& p : problems) {
    for (int seed = 1; seed <= a.seeds; ++seed) {
      const PlanResult r = RunQuery(world, QueryOf(p, "dirt_ma", seed, 600000.0, a.iterations));
      iterations += static_cast<double>(r.stats.iterations);
      seconds += r.stats.elapsed_s;
      Print({{"part", "speed"},
             {"world", label},
             {"problem", p.index},
             {"seed", seed},
             {"outcome", OutcomeName(r.outcome)},
             {"iterations", r.stats.iterations},
             {"refine_attempts", r.stats.refine_attempts},
             {"refine_accepted", r.stats.refine_accepted},
             {"refine_saved_s", r.stats.refine_saved_s},
             {"refine_time_s", r.stats.refine_time_s},
             {"elapsed_s", r.stats.elapsed_s},
             {"cost_s", r.stats.cost_s}});
    }
  }
  return iterations / std::max(seconds, 1e-9);
}

// Medians of SetScene with a 200 x 200 patch at 5 cm (about 15 % occupied in blobs), ms.
double PatchMergeMs(const PlanWorld& world, const Args& a) {
  std::mt19937_64 rng(5);
  scene::OccupancySpec patch;
  patch.width = patch.height = a.patch_cells;
  patch.resolution_m = 0.05;
  const map::GridFrame& f = world.bundle->map().frame();
  patch.origin_x_m = f.min_x_m() + 0.5 * f.width_m() - 0.5 * a.patch_cells * 0.05;
  patch.origin_y_m = f.min_y_m() + 0.5 * f.height_m() - 0.5 * a.patch_cells * 0.05;
  patch.data.assign(static_cast<size_t>(a.patch_cells) * a.patch_cells, 0);
  std::uniform_int_distribution<int> uc(0, a.patch_cells - 1);
  for (int blob = 0; blob < 60; ++blob) {
    const int cx = uc(rng), cy = uc(rng);
    for (int r = std::max(0, cy - 8); r < std::min(a.patch_cells, cy + 8); ++r) {
      for (int c = std::max(0, cx - 8); c < std::min(a.patch_cells, cx + 8); ++c) {
        patch.data[static_cast<size_t>(r) * a.patch_cells + c] = 100;
      }
    }
  }
  scene::SceneSpec spec;
  spec.occupancy = patch;
  std::vector<double> ms;
  for (int k = 0; k < a.patch_repeats; ++k) {
    PlanWorld w = world;
    const Clock::time_point t0 = Clock::now();
    const absl::Status s = SetScene(&w, spec, {});
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!s.ok()) std::fprintf(stderr, "patch: %s\n", std::string(s.message()).c_str());
  }
  return stats::Quantile(ms, 0.5);
}

int SpeedPart(const Args& a) {
  const std::vector<std::string> maps = absl::StrSplit(a.maps, ',', absl::SkipEmpty());
  absl::StatusOr<PlanWorld> world = LoadWorld(a, maps.front(), "second_order");
  if (!world.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(world.status().message()).c_str());
    return 1;
  }
  absl::StatusOr<std::vector<Problem>> problems = GenerateProblems(*world, a.problems, 1);
  if (!problems.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(problems.status().message()).c_str());
    return 1;
  }
  PlanWorld crowded = *world;
  if (absl::Status s =
          SetScene(&crowded, RandomDiscs(*world, *problems, a.statics, a.moving, 3), {});
      !s.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(s.message()).c_str());
    return 1;
  }
  const double none = IterationRate(*world, *problems, a, "none");
  const double with = IterationRate(crowded, *problems, a, "discs");
  const double patch_ms = PatchMergeMs(*world, a);
  Print({{"summary", "speed"},
         {"map", maps.front()},
         {"robot", "second_order"},
         {"planner", "dirt_ma"},
         {"iterations_cap", a.iterations},
         {"static_discs", a.statics},
         {"moving_discs", a.moving},
         {"iterations_per_s_none", none},
         {"iterations_per_s_discs", with},
         {"ratio", with / none},
         {"target_ratio_min", 0.7},
         {"patch_cells", a.patch_cells * a.patch_cells},
         {"patch_merge_ms_median", patch_ms},
         {"target_patch_merge_ms_max", 5.0}});
  return 0;
}

struct Tally {
  int problems = 0, solvable = 0, ma_solved = 0, rejected = 0;
  std::vector<double> log_ratio;  // dirt_ma / dirt_rand, both solved
  // The same for each dirt_ma variant ("dirt_ma@..." in --planners).
  std::map<std::string, std::vector<double>> variant_log_ratio;
};

// exp(mean(log ratios)), 0 when there are none.
double GeometricMean(const std::vector<double>& log_ratio) {
  if (log_ratio.empty()) return 0.0;
  double sum = 0.0;
  for (double v : log_ratio) sum += v;
  return std::exp(sum / static_cast<double>(log_ratio.size()));
}

// The scene as a client obstacles file (planner.proto's field names, JSON), with the problem's
// start and goal in its "comment" field, so `lcplan plan --obstacles FILE --png` shows it.
void DumpScene(const std::string& dir, const std::string& map, const std::string& robot,
               SceneKind kind, const Problem& p, const scene::SceneSpec& spec) {
  jsonl::Json obstacles = jsonl::Json::array();
  for (const scene::ObstacleSpec& o : spec.obstacles) {
    jsonl::Json j;
    if (o.shape == scene::ShapeKind::kDisc) {
      j["disc"] = {{"x_m", o.centre.x_m}, {"y_m", o.centre.y_m}, {"radius_m", o.radius_m}};
    } else {
      jsonl::Json vertices = jsonl::Json::array();
      for (const scene::Point& v : o.vertices) vertices.push_back({{"x_m", v.x_m}, {"y_m", v.y_m}});
      j["polygon"] = {{"vertices", vertices}};
    }
    if (o.motion == scene::MotionKind::kVelocity) {
      j["velocity"] = {{"vx_mps", o.vx_mps}, {"vy_mps", o.vy_mps}};
    } else if (o.motion == scene::MotionKind::kPath) {
      jsonl::Json points = jsonl::Json::array();
      for (const scene::TimedPoint& t : o.path) {
        points.push_back({{"t_s", t.t_s}, {"x_m", t.x_m}, {"y_m", t.y_m}});
      }
      j["path"] = {{"points", points}};
    }
    obstacles.push_back(j);
  }
  const std::string path =
      absl::StrCat(dir, "/", map, "_", robot, "_", SceneKindName(kind), "_", p.index, ".json");
  std::ofstream out(path);
  out << jsonl::Json{{"safety_margin_m", spec.safety_margin_m}, {"obstacles", obstacles}}.dump(1)
      << "\n";
  if (!out) std::fprintf(stderr, "--dump-dir: cannot write %s\n", path.c_str());
  std::fprintf(stderr,
               "%s: lcplan plan --map %s --model %s --start %.3f,%.3f,%.4f,0,0 --goal %.3f,%.3f\n",
               path.c_str(), map.c_str(), robot.c_str(), p.start.x, p.start.y, p.start.theta,
               p.goal.x_m, p.goal.y_m);
}

void QualityProblem(const PlanWorld& world, const Problem& p, const Trajectory& free_plan,
                    SceneKind kind, const std::vector<std::string>& planners, const Args& a,
                    const std::string& map, const std::string& robot, Tally* tally) {
  absl::StatusOr<scene::SceneSpec> spec =
      MakeScene(world, p, free_plan, kind, 1000 + static_cast<std::uint64_t>(p.index));
  PlanWorld w = world;
  if (!spec.ok() || !SetScene(&w, *spec, {}).ok()) return;
  if (!a.dump_dir.empty()) DumpScene(a.dump_dir, map, robot, kind, p, *spec);
  ++tally->problems;
  std::map<std::string, PlanResult> result;
  bool any = false;
  for (const std::string& planner : planners) {
    result[planner] = RunQuery(w, QueryOf(p, planner, 1, a.budget_ms, a.quality_iterations));
    any = any || result[planner].outcome == Outcome::kExactSolution;
  }
  bool reference = false;
  for (std::size_t k = 0; !any && k < planners.size(); ++k) {
    any = RunQuery(w, QueryOf(p, planners[k], 2, a.reference_ms, 0)).outcome ==
          Outcome::kExactSolution;
    reference = true;
  }
  tally->solvable += any ? 1 : 0;
  for (const auto& [planner, r] : result) {
    const bool exact = r.outcome == Outcome::kExactSolution;
    const double clearance = exact ? testing::SmallestSceneClearanceM(w, r.trajectory) : INFINITY;
    const bool rejected = exact && clearance < w.scene->robot().radius_m - 2e-3;
    tally->rejected += rejected ? 1 : 0;
    if (planner == "dirt_ma" && exact) ++tally->ma_solved;
    Print({{"part", "quality"},
           {"map", map},
           {"robot", robot},
           {"kind", SceneKindName(kind)},
           {"problem", p.index},
           {"obstacles", spec->obstacles.size()},
           {"planner", planner},
           {"outcome", OutcomeName(r.outcome)},
           {"cost_s", r.stats.cost_s},
           {"first_solution_s", r.stats.first_solution_s.value_or(-1.0)},
           {"iterations", r.stats.iterations},
           {"refine_attempts", r.stats.refine_attempts},
           {"refine_accepted", r.stats.refine_accepted},
           {"refine_saved_s", r.stats.refine_saved_s},
           {"refine_time_s", r.stats.refine_time_s},
           {"free_plan_cost_s", free_plan.cost_s()},
           {"check_clearance_m", exact ? clearance : -1.0},
           {"check_rejected", rejected},
           {"solvable", any},
           {"reference_run", reference}});
  }
  const auto rand = result.find("dirt_rand");
  if (rand == result.end() || rand->second.outcome != Outcome::kExactSolution) return;
  for (const auto& [planner, r] : result) {
    if (planner.rfind("dirt_ma", 0) != 0 || r.outcome != Outcome::kExactSolution) continue;
    const double log_ratio = std::log(r.stats.cost_s / rand->second.stats.cost_s);
    if (planner == "dirt_ma") tally->log_ratio.push_back(log_ratio);
    if (planner != "dirt_ma") tally->variant_log_ratio[planner].push_back(log_ratio);
  }
}

int QualityPart(const Args& a) {
  const std::vector<std::string> maps = absl::StrSplit(a.maps, ',', absl::SkipEmpty());
  const std::vector<std::string> robots = absl::StrSplit(a.robots, ',', absl::SkipEmpty());
  const std::vector<std::string> planners = absl::StrSplit(a.planners, ',', absl::SkipEmpty());
  const std::vector<std::string> kinds = absl::StrSplit(a.kinds, ',', absl::SkipEmpty());
  for (const std::string& robot : robots) {
    for (const std::string& map : maps) {
      absl::StatusOr<PlanWorld> world = LoadWorld(a, map, robot);
      if (!world.ok()) {
        std::fprintf(stderr, "error: %s\n", std::string(world.status().message()).c_str());
        return 1;
      }
      absl::StatusOr<std::vector<Problem>> problems = GenerateProblems(*world, a.problems, 1);
      if (!problems.ok()) return 1;
      std::map<std::string, Tally> tallies;
      for (const Problem& p : *problems) {
        if (a.only_problem >= 0 && p.index != a.only_problem) continue;
        const PlanResult free =
            RunQuery(*world, QueryOf(p, "dirt_ma", 1, a.free_plan_ms, a.free_plan_iterations));
        if (free.outcome != Outcome::kExactSolution) continue;
        for (const std::string& name : kinds) {
          absl::StatusOr<SceneKind> kind = SceneKindFromName(name);
          if (!kind.ok()) return 1;
          QualityProblem(*world, p, free.trajectory, *kind, planners, a, map, robot,
                         &tallies[name]);
        }
      }
      for (const auto& [kind, t] : tallies) {
        jsonl::Json variants = jsonl::Json::object();
        for (const auto& [planner, ratios] : t.variant_log_ratio) {
          variants[planner] = {{"paired_cost_over_rand", GeometricMean(ratios)},
                               {"paired_problems", ratios.size()}};
        }
        Print({{"summary", "quality"},
               {"map", map},
               {"robot", robot},
               {"kind", kind},
               {"budget_ms", a.budget_ms},
               {"quality_iterations", a.quality_iterations},
               {"problems", t.problems},
               {"solvable", t.solvable},
               {"dirt_ma_solved", t.ma_solved},
               {"dirt_ma_share_of_solvable", t.solvable ? double(t.ma_solved) / t.solvable : 0.0},
               {"paired_cost_ma_over_rand", GeometricMean(t.log_ratio)},
               {"paired_problems", t.log_ratio.size()},
               {"dirt_ma_variants", variants},
               {"check_rejected", t.rejected}});
      }
    }
  }
  return 0;
}

int Main(int argc, char** argv) {
  Args a;
  CLI::App app{"lcplan-bench-obstacles: planning among request obstacles (core only, JSON lines)"};
  app.add_option("--part", a.part, "speed | quality")->check(CLI::IsMember({"speed", "quality"}));
  app.add_option("--maps", a.maps_dir, "directory of NAME.lcmap bundles or NAME.map files");
  app.add_option("--map", a.maps, "map names, comma separated (speed: the first)");
  app.add_option("--models", a.models_dir, "directory of ROBOT.lcm models");
  app.add_option("--robots", a.robots, "quality: first_order,second_order");
  app.add_option("--planners", a.planners,
                 "quality: planners (dirt_ma and dirt_rand for the pairs); a variant is "
                 "NAME@key=value+key=value (paired against dirt_rand too)");
  app.add_option("--kinds", a.kinds, "quality: blocking,crossing,both");
  app.add_option("--problems", a.problems, "problems per map");
  app.add_option("--only-problem", a.only_problem,
                 "quality: run only the problem of this index (of the --problems generated)");
  app.add_option("--dump-dir", a.dump_dir,
                 "quality: write each scene here as an `lcplan plan --obstacles` JSON file (the "
                 "command that plans it goes to stderr)");
  app.add_option("--seeds", a.seeds, "speed: seeds per problem");
  app.add_option("--iterations", a.iterations, "speed: iteration cap of every run");
  app.add_option("--budget-ms", a.budget_ms, "quality: budget of every planner, ms");
  app.add_option("--quality-iterations", a.quality_iterations,
                 "quality: iteration cap of every planner's run (0: none; with a large --budget-ms "
                 "repeatable on any machine, for comparing variants)");
  app.add_option("--reference-ms", a.reference_ms,
                 "quality: budget of the runs that decide whether nobody could solve it, ms");
  app.add_option("--free-plan-iterations", a.free_plan_iterations,
                 "quality: the obstacle-free plan's iteration cap (deterministic scenes)")
      ->capture_default_str();
  app.add_option("--free-plan-ms", a.free_plan_ms,
                 "quality: the obstacle-free plan's budget, ms (a guard; the cap ends it)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return a.part == "speed" ? SpeedPart(a) : QualityPart(a);
}

}  // namespace
}  // namespace lcplan::plan

int main(int argc, char** argv) { return lcplan::plan::Main(argc, argv); }
