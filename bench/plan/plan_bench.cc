// lcplan-plan-bench: runs planners on seeded (or .scen) problems of map bundles, core only (no
// server). One JSON line per run with --json; a summary per map and planner at the end (a JSON
// line with "summary" under --json, a table otherwise). --ompl-log writes OMPL's benchmark log
// format (one experiment per map) for ompl_benchmark_statistics / Planner Arena.
//
// --param name=value applies to the selected planners that declare `name`; a name that none of
// them declares is refused (exit 1, naming it and the planners that do declare it), so that a
// misspelt parameter cannot measure the default. Each run line records the parameter values the
// run used ("params": every parameter its planner declares, given or default).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <ompl/util/Console.h>
#include <CLI/CLI.hpp>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/jsonl/json_line.h"
#include "lcplan/learn/controller.h"
#include "lcplan/map/map_dir.h"
#include "lcplan/ompl_log/ompl_log.h"
#include "lcplan/plan/plan.h"
#include "lcplan/plan/problems.h"
#include "lcplan/stats/quantile.h"

namespace lcplan::plan {
namespace {

using jsonl::Json;
using Params = std::map<std::string, std::string>;  // name -> value as text

struct Args {
  std::string maps_dir = map::kDefaultMapDir;
  std::string maps = "Berlin_1_512";
  std::string model;
  std::string robot = "first_order";
  std::string planners = "dirt_rand,dirt_lc,dirt_ma,rrt_lc,sst,rrt";
  int blossom = 8;
  int problems = 10;
  int seeds = 3;
  std::uint64_t problem_seed = 1;
  double budget_ms = 2000.0;
  std::uint64_t max_iterations = 0;
  double min_separation_m = 20.0;
  bool scen = false;
  bool stop_at_first = false;
  int threads = 1;
  bool json = false;
  std::string ompl_log;
  std::string problems_yaml;  // write the problems here (an experiment config's list) and stop
  std::vector<std::string> params;  // key=value
};

struct Run {
  std::string map;
  std::string planner;
  Problem problem;
  std::uint64_t seed = 0;
  PlanResult result;
  bool valid = false;
};

// What every run is planned in and on.
struct Setup {
  PlanWorld base;     // robot and controller, no map
  std::string robot;  // dynamics::SystemName of base.robot
  std::vector<std::string> maps;
  std::vector<std::string> planners;
  Params params;  // --param, every name declared by a selected planner
  std::map<std::string, PlanWorld> worlds;
  std::map<std::string, std::vector<Problem>> problems;
};

int Fail(const absl::Status& s) {
  std::fprintf(stderr, "error: %s\n", std::string(s.message()).c_str());
  return 1;
}

template <typename T>
Json Opt(const std::optional<T>& v) {
  return v.has_value() ? Json(*v) : Json();
}

// The planners of ListPlanners() that declare a parameter `name`.
std::vector<std::string> PlannersDeclaring(const std::string& name) {
  std::vector<std::string> out;
  for (const PlannerInfo& info : ListPlanners()) {
    for (const ParamInfo& p : info.params) {
      if (p.name == name) out.push_back(info.name);
    }
  }
  return out;
}

// --param's name=value pairs. INVALID_ARGUMENT for a pair without '=', an unknown planner, or a
// name that none of `planners` declares (naming the planners that do declare it, if any).
absl::StatusOr<Params> ParseParams(const std::vector<std::string>& pairs,
                                   const std::vector<std::string>& planners) {
  for (const std::string& p : planners) {
    if (FindPlanner(p) == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("unknown planner '", p, "'"));
    }
  }
  Params params;
  for (const std::string& kv : pairs) {
    const std::vector<std::string> parts = absl::StrSplit(kv, absl::MaxSplits('=', 1));
    if (parts.size() != 2 || parts[0].empty()) {
      return absl::InvalidArgumentError(absl::StrCat("--param '", kv, "' is not name=value"));
    }
    const std::vector<std::string> declaring = PlannersDeclaring(parts[0]);
    const bool selected = std::any_of(planners.begin(), planners.end(), [&](const std::string& p) {
      return std::find(declaring.begin(), declaring.end(), p) != declaring.end();
    });
    if (!selected) {
      return absl::InvalidArgumentError(absl::StrCat(
          "unknown parameter '", parts[0], "': none of the selected planners (",
          absl::StrJoin(planners, ", "), ") declares it; ",
          declaring.empty() ? "no planner declares a parameter of that name"
                            : absl::StrCat("declared by ", absl::StrJoin(declaring, ", "))));
    }
    params[parts[0]] = parts[1];
  }
  return params;
}

// The parameters of `params` that `planner` declares (what its queries get).
Params ParamsFor(const std::string& planner, const Params& params) {
  Params out;
  const PlannerInfo* info = FindPlanner(planner);
  for (const ParamInfo& p : info->params) {
    if (auto it = params.find(p.name); it != params.end()) out[p.name] = it->second;
  }
  return out;
}

// Every parameter `planner` declares with the value a run of it used: given, else the default.
Json ParamsUsed(const std::string& planner, const Params& given) {
  Json out = Json::object();
  for (const ParamInfo& p : FindPlanner(planner)->params) {
    const auto it = given.find(p.name);
    out[p.name] = it != given.end() ? it->second : p.default_value;
  }
  return out;
}

// The planar length the robot's centre drives along `t`, metres: every propagation step of every
// control, re-propagated (a loop or a detour shows as length over the shortest path's).
double PathLengthM(const dynamics::Robot& robot, const Trajectory& t) {
  double length_m = 0.0;
  std::vector<dynamics::State> steps;
  for (std::size_t i = 0; i < t.controls.size(); ++i) {
    robot.Propagate(t.states[i], t.controls[i], t.steps[i], &steps);
    const dynamics::State* prev = &t.states[i];
    for (const dynamics::State& s : steps) {
      length_m += std::hypot(s.x - prev->x, s.y - prev->y);
      prev = &s;
    }
  }
  return length_m;
}

Json RunJson(const Args& a, const Setup& setup, const Run& r) {
  const PlanStats& s = r.result.stats;
  const bool solved = r.result.outcome == Outcome::kExactSolution;
  const double ips = s.elapsed_s > 0 ? s.iterations / s.elapsed_s : 0.0;
  Json j;
  j["map"] = r.map;
  j["robot"] = setup.robot;
  j["planner"] = r.planner;
  j["blossom"] = a.blossom;
  j["params"] = ParamsUsed(r.planner, setup.params);
  j["problem"] = r.problem.index;
  j["seed"] = r.seed;
  j["budget_ms"] = a.budget_ms;
  j["solved"] = solved;
  j["outcome"] = OutcomeName(r.result.outcome);
  j["valid"] = r.valid;
  j["cost_s"] = solved ? Json(s.cost_s) : Json();
  j["first_solution_s"] = Opt(s.first_solution_s);
  j["first_solution_iteration"] = Opt(s.first_solution_iteration);
  j["first_solution_cost_s"] = s.cost_trace.empty() ? Json() : Json(s.cost_trace.front().cost_s);
  j["iterations"] = s.iterations;
  j["tree_size"] = s.tree_size;
  j["elapsed_s"] = s.elapsed_s;
  j["iterations_per_s"] = ips;
  j["improvements"] = s.cost_trace.size();
  // The anytime curve: [iteration, time_s, cost_s] of every improvement. With an iteration cap the
  // run is deterministic, so a longer run's curve also gives every shorter cap's cost.
  Json trace = Json::array();
  for (const CostSample& c : s.cost_trace) trace.push_back({c.iteration, c.time_s, c.cost_s});
  j["cost_trace"] = trace;
  j["goal_distance_m"] = s.goal_distance_m;
  j["straight_line_bound_s"] = s.straight_line_bound_s;
  j["lower_bound_s"] = r.problem.lower_bound_s;
  j["answer_lower_bound_s"] = s.lower_bound_s;  // PlanStats::lower_bound_s (admissible)
  j["shortest_path_m"] = r.problem.shortest_path_m;
  j["refine_attempts"] = s.refine_attempts;
  j["refine_accepted"] = s.refine_accepted;
  j["refine_saved_s"] = s.refine_saved_s;
  j["refine_time_s"] = s.refine_time_s;
  j["path_length_m"] = solved ? Json(PathLengthM(setup.base.robot, r.result.trajectory)) : Json();
  j["bottleneck_clearance_m"] = r.problem.bottleneck_clearance_m;
  j["cost_over_lower_bound"] =
      solved && r.problem.lower_bound_s > 0 ? Json(s.cost_s / r.problem.lower_bound_s) : Json();
  return j;
}

struct Summary {
  int runs = 0, solved = 0;
  double median_cost_s, median_ratio_lb, median_first_s, median_first_it, iterations_per_s;
};

Summary Summarise(const std::vector<const Run*>& runs) {
  Summary s;
  std::vector<double> cost, ratio, first_s, first_it;
  double iterations = 0, elapsed = 0;
  for (const Run* r : runs) {
    ++s.runs;
    const PlanStats& st = r->result.stats;
    iterations += st.iterations;
    elapsed += st.elapsed_s;
    if (r->result.outcome != Outcome::kExactSolution) continue;
    ++s.solved;
    cost.push_back(st.cost_s);
    if (r->problem.lower_bound_s > 0) ratio.push_back(st.cost_s / r->problem.lower_bound_s);
    if (st.first_solution_s) first_s.push_back(*st.first_solution_s);
    if (st.first_solution_iteration) first_it.push_back(*st.first_solution_iteration);
  }
  s.median_cost_s = stats::Median(cost);
  s.median_ratio_lb = stats::Median(ratio);
  s.median_first_s = stats::Median(first_s);
  s.median_first_it = stats::Median(first_it);
  s.iterations_per_s = elapsed > 0 ? iterations / elapsed : 0;
  return s;
}

std::vector<const Run*> RunsOf(const std::vector<Run>& runs, const std::string& map,
                               const std::string& planner) {
  std::vector<const Run*> mine;
  for (const Run& r : runs) {
    if (r.map == map && r.planner == planner) mine.push_back(&r);
  }
  return mine;
}

// One run's values, in the order of the log's run_properties (OmplLogOf).
std::vector<std::string> OmplRunValues(const Run& r) {
  using ompl_log::Bool;
  using ompl_log::Number;
  const PlanStats& s = r.result.stats;
  const bool has = !r.result.trajectory.empty();
  return {Bool(r.result.outcome == Outcome::kApproximateSolution),
          has ? Bool(r.valid) : "",
          s.first_solution_iteration ? absl::StrCat(*s.first_solution_iteration) : "",
          s.first_solution_s ? Number(*s.first_solution_s) : "",
          absl::StrCat(s.tree_size),
          absl::StrCat(s.iterations),
          Number(r.problem.lower_bound_s),
          absl::StrCat(r.problem.index),
          absl::StrCat(r.seed),
          Number(has ? s.goal_distance_m : 0.0),
          has ? Number(s.cost_s) : "",
          absl::StrCat(r.result.trajectory.controls.size()),
          Bool(r.result.outcome == Outcome::kExactSolution),
          absl::StrCat(ompl_log::StatusOf(OutcomeName(r.result.outcome))),
          Number(s.elapsed_s)};
}

// The OMPL benchmark log of `map`'s runs (doc/markdown/benchmark.md).
ompl_log::Log OmplLogOf(const Args& a, const Setup& setup, const std::string& map,
                        const std::vector<Run>& runs, double total_s) {
  ompl_log::Log log;
  log.experiment = absl::StrCat("lcplan_", map, "_", setup.robot);
  log.experiment_properties = {absl::StrCat("blossom INTEGER = ", a.blossom),
                               absl::StrCat("problems INTEGER = ", a.problems),
                               absl::StrCat("seeds INTEGER = ", a.seeds)};
  log.host = ompl_log::HostName();
  log.start_date = ompl_log::UtcNow();
  log.setup = absl::StrCat("lcplan-plan-bench map ", map, " robot ", setup.robot, " budget_ms ",
                           ompl_log::Number(a.budget_ms), " blossom ", a.blossom);
  log.machine = absl::StrCat(std::thread::hardware_concurrency(), " hardware threads");
  log.random_seed = a.problem_seed;
  log.time_limit_s = a.budget_ms / 1000.0;
  log.runs_per_planner = static_cast<std::uint64_t>(a.problems) * a.seeds;
  log.total_s = total_s;
  log.run_properties = {"approximate solution BOOLEAN",
                        "correct solution BOOLEAN",
                        "first solution iterations INTEGER",
                        "first solution time REAL",
                        "graph states INTEGER",
                        "iterations INTEGER",
                        "lower bound REAL",
                        "problem INTEGER",
                        "seed INTEGER",
                        "solution difference REAL",
                        "solution length REAL",
                        "solution segments INTEGER",
                        "solved BOOLEAN",
                        "status ENUM",
                        "time REAL"};
  for (const std::string& p : setup.planners) {
    ompl_log::Planner planner;
    planner.name = p;
    planner.common_properties = {absl::StrCat("blossom = ", a.blossom)};
    for (const auto& [name, value] : ParamsFor(p, setup.params)) {
      planner.common_properties.push_back(absl::StrCat(name, " = ", value));
    }
    for (const Run* r : RunsOf(runs, map, p)) {
      planner.runs.push_back(OmplRunValues(*r));
      std::vector<std::pair<double, double>> progress;
      for (const CostSample& c : r->result.stats.cost_trace) {
        progress.emplace_back(c.cost_s, c.time_s);
      }
      planner.progress.push_back(std::move(progress));
    }
    log.planners.push_back(std::move(planner));
  }
  return log;
}

// The problems as the `problems:` mapping of an `lcplan experiment` config (map -> list), with the
// generator's arguments in a comment so that the list can be reproduced.
absl::Status WriteProblemsYaml(const std::string& path, const Args& a, const Setup& setup) {
  std::ofstream out(path);
  out.precision(17);
  out << "# lcplan-plan-bench --problems-yaml: robot " << setup.robot << ", problem seed "
      << a.problem_seed << ", min separation " << a.min_separation_m << " m, "
      << (a.scen ? "from NAME.map.scen" : "generated") << "\n";
  out << "problems:\n";
  for (const std::string& m : setup.maps) {
    out << "  " << m << ":\n";
    for (const Problem& p : setup.problems.at(m)) {
      out << "    - {start: [" << p.start.x << ", " << p.start.y << ", " << p.start.theta
          << "], goal: [" << p.goal.x_m << ", " << p.goal.y_m
          << "], tolerance_m: " << p.goal.tolerance_m << ", lower_bound_s: " << p.lower_bound_s
          << ", bottleneck_clearance_m: " << p.bottleneck_clearance_m << "}\n";
    }
  }
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("cannot write ", path));
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const bundle::Bundle>> LoadMap(const std::string& dir,
                                                              const std::string& name) {
  const std::string bundle = absl::StrCat(dir, "/", name, ".lcmap");
  if (std::filesystem::exists(bundle)) return bundle::LoadBundle(bundle);
  const std::string text = absl::StrCat(dir, "/", name, ".map");
  absl::StatusOr<map::GridMap> grid = map::LoadMovingAiMap(text);
  if (!grid.ok()) {
    return absl::NotFoundError(
        absl::StrCat("neither ", bundle, " nor a readable ", text, ": ", grid.status().message()));
  }
  return bundle::Bundle::Build(*std::move(grid), bundle::BundleOptions{});
}

void AddFlags(CLI::App& app, Args& a) {
  app.add_option("--maps", a.maps_dir, "directory of NAME.lcmap bundles or NAME.map files");
  app.add_option("--map", a.maps, "map names, comma separated (e.g. Berlin_1_512,Boston_1_512)");
  app.add_option("--model", a.model, "controller model (.lcm); fixes the robot");
  app.add_option("--robot", a.robot, "first_order | second_order (without --model)");
  app.add_option("--planners", a.planners, "planners, comma separated");
  app.add_option("--blossom", a.blossom, "blossom size / rrt k (1..64)");
  app.add_option("--problems", a.problems, "problems per map");
  app.add_option("--seeds", a.seeds, "planner seeds per problem (1..S)");
  app.add_option("--problem-seed", a.problem_seed, "seed of the problem generator");
  app.add_option("--budget-ms", a.budget_ms, "time budget per run, ms");
  app.add_option("--max-iterations", a.max_iterations, "iteration cap per run (0 = none)");
  app.add_option("--min-separation-m", a.min_separation_m, "start-goal distance, metres");
  app.add_flag("--scen", a.scen, "take problems from NAME.map.scen instead of generating them");
  app.add_flag("--stop-at-first", a.stop_at_first, "stop each run at its first solution");
  app.add_option("--threads", a.threads, "runs in parallel (each planner is single-threaded)");
  app.add_option("--param", a.params,
                 "planner parameter name=value (repeatable): applied to the selected planners "
                 "that declare it; refused when none does");
  app.add_flag("--json", a.json, "one JSON line per run, then one summary line");
  app.add_option("--ompl-log", a.ompl_log, "write OMPL benchmark log(s) to this file");
  app.add_option("--problems-yaml", a.problems_yaml,
                 "write the problems as an experiment config's `problems:` list and exit");
}

// The robot, controller, planners and parameters; no map yet.
absl::StatusOr<Setup> MakeSetup(const Args& a) {
  Setup setup;
  if (!a.model.empty()) {
    absl::StatusOr<std::shared_ptr<const learn::Controller>> c = learn::Controller::Load(a.model);
    if (!c.ok()) return c.status();
    setup.base.controller = *c;
    setup.base.robot = (*c)->robot();
  } else if (a.robot == "second_order") {
    setup.base.robot = dynamics::Robot(dynamics::SecondOrderParams{});
  } else if (a.robot != "first_order") {
    return absl::InvalidArgumentError("--robot must be first_order or second_order");
  }
  setup.robot = std::string(dynamics::SystemName(setup.base.robot.system()));
  setup.maps = absl::StrSplit(a.maps, ',', absl::SkipEmpty());
  setup.planners = absl::StrSplit(a.planners, ',', absl::SkipEmpty());
  absl::StatusOr<Params> params = ParseParams(a.params, setup.planners);
  if (!params.ok()) return params.status();
  setup.params = *std::move(params);
  return setup;
}

// Loads every map and makes its problems (generated, or from NAME.map.scen).
absl::Status LoadMapsAndProblems(const Args& a, Setup* setup) {
  for (const std::string& name : setup->maps) {
    absl::StatusOr<std::shared_ptr<const bundle::Bundle>> bundle = LoadMap(a.maps_dir, name);
    if (!bundle.ok()) return bundle.status();
    PlanWorld w = setup->base;
    w.bundle = *bundle;
    ProblemOptions po;
    po.min_separation_m = a.min_separation_m;
    absl::StatusOr<std::vector<Problem>> problems;
    if (a.scen) {
      auto entries = map::LoadScenarios(absl::StrCat(a.maps_dir, "/", name, ".map.scen"));
      if (!entries.ok()) return entries.status();
      problems = ProblemsFromScenarios(w, *entries, a.problems, po);
    } else {
      problems = GenerateProblems(w, a.problems, a.problem_seed, po);
    }
    if (!problems.ok()) {
      return absl::Status(problems.status().code(),
                          absl::StrCat(name, ": ", problems.status().message()));
    }
    setup->worlds[name] = w;
    setup->problems[name] = *std::move(problems);
  }
  return absl::OkStatus();
}

// Every run: map x problem x seed x planner.
std::vector<Run> MakeRuns(const Args& a, const Setup& setup) {
  std::vector<Run> runs;
  for (const std::string& name : setup.maps) {
    for (const Problem& p : setup.problems.at(name)) {
      for (int s = 1; s <= a.seeds; ++s) {
        for (const std::string& planner : setup.planners) {
          Run r;
          r.map = name;
          r.planner = planner;
          r.problem = p;
          r.seed = static_cast<std::uint64_t>(s);
          runs.push_back(std::move(r));
        }
      }
    }
  }
  return runs;
}

// Every run's query, validated before any time is spent (queries[i] is runs[i]'s).
absl::StatusOr<std::vector<ValidQuery>> MakeQueries(const Args& a, const Setup& setup,
                                                    const std::vector<Run>& runs) {
  std::vector<ValidQuery> queries;
  queries.reserve(runs.size());
  for (const Run& r : runs) {
    PlanQuery q;
    q.planner = r.planner;
    q.blossom = a.blossom;
    q.params = ParamsFor(r.planner, setup.params);
    q.start = r.problem.start;
    q.goal = r.problem.goal;
    q.budget_ms = a.budget_ms;
    q.max_iterations = a.max_iterations;
    q.seed = r.seed;
    q.stop_at_first_solution = a.stop_at_first;
    absl::StatusOr<ValidQuery> valid = ValidQuery::Create(setup.worlds.at(r.map), std::move(q));
    if (!valid.ok()) {
      return absl::Status(valid.status().code(),
                          absl::StrCat(r.map, " / ", r.planner, ": ", valid.status().message()));
    }
    queries.push_back(*std::move(valid));
  }
  return queries;
}

// Plans every run on `threads` threads, printing its JSON line as it ends (--json) and the count
// of runs done on a terminal's stderr. Returns the wall time, seconds.
double PlanAll(const Args& a, const Setup& setup, const std::vector<ValidQuery>& queries,
               std::vector<Run>& runs) {
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex out_mu;
  const bool tty = isatty(2) == 1;
  auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      Run& r = runs[i];
      const PlanWorld& w = setup.worlds.at(r.map);
      const PlanQuery& q = queries[i].query();
      r.result = Plan(w, queries[i], nullptr, nullptr);
      r.valid = !r.result.trajectory.empty() &&
                ValidateTrajectory(w, r.result.trajectory,
                                   r.result.outcome == Outcome::kExactSolution ? &q.goal : nullptr)
                    .ok();
      std::lock_guard<std::mutex> lock(out_mu);
      ++done;
      if (a.json) jsonl::PrintJsonLine(RunJson(a, setup, r));
      if (tty) {
        std::fprintf(stderr, "\r%zu/%zu runs\033[K", done, runs.size());
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, a.threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (tty) std::fprintf(stderr, "\n");
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The summary per map and planner: one JSON line under --json, a table otherwise.
void PrintSummary(const Args& a, const Setup& setup, const std::vector<Run>& runs, double total_s) {
  Json summary_json = Json::array();
  if (!a.json) {
    std::printf("%-14s %-10s %6s %10s %8s %9s %10s %10s\n", "map", "planner", "solved",
                "med_cost_s", "cost/lb", "first_s", "first_it", "it/s");
  }
  for (const std::string& m : setup.maps) {
    for (const std::string& p : setup.planners) {
      const Summary s = Summarise(RunsOf(runs, m, p));
      if (a.json) {
        Json j;
        j["map"] = m;
        j["planner"] = p;
        j["runs"] = s.runs;
        j["solved"] = s.solved;
        j["median_cost_s"] = s.median_cost_s;
        j["median_cost_over_lower_bound"] = s.median_ratio_lb;
        j["median_first_solution_s"] = s.median_first_s;
        j["median_first_solution_iteration"] = s.median_first_it;
        j["iterations_per_s"] = s.iterations_per_s;
        summary_json.push_back(std::move(j));
      } else {
        std::printf("%-14s %-10s %3d/%-3d %10.2f %8.2f %9.3f %10.0f %10.0f\n", m.c_str(), p.c_str(),
                    s.solved, s.runs, s.median_cost_s, s.median_ratio_lb, s.median_first_s,
                    s.median_first_it, s.iterations_per_s);
      }
    }
  }
  if (a.json) {
    Json j;
    j["summary"] = std::move(summary_json);
    j["robot"] = setup.robot;
    j["params"] = setup.params;  // --param as given (each run line has the values it used)
    j["total_s"] = total_s;
    jsonl::PrintJsonLine(j);
  }
}

absl::Status WriteOmplLogs(const Args& a, const Setup& setup, const std::vector<Run>& runs,
                           double total_s) {
  for (const std::string& m : setup.maps) {
    const std::string path = ompl_log::PathFor(a.ompl_log, setup.maps.size() == 1, m);
    if (absl::Status s = ompl_log::Write(path, OmplLogOf(a, setup, m, runs, total_s)); !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

int Main(int argc, char** argv) {
  Args a;
  CLI::App app{"lcplan-plan-bench: planners on map problems (core only)"};
  AddFlags(app, a);
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  absl::StatusOr<Setup> setup = MakeSetup(a);
  if (!setup.ok()) return Fail(setup.status());
  if (absl::Status s = LoadMapsAndProblems(a, &*setup); !s.ok()) return Fail(s);
  if (!a.problems_yaml.empty()) {
    absl::Status s = WriteProblemsYaml(a.problems_yaml, a, *setup);
    return s.ok() ? 0 : Fail(s);
  }
  std::vector<Run> runs = MakeRuns(a, *setup);
  absl::StatusOr<std::vector<ValidQuery>> queries = MakeQueries(a, *setup, runs);
  if (!queries.ok()) return Fail(queries.status());
  const double total_s = PlanAll(a, *setup, *queries, runs);
  PrintSummary(a, *setup, runs, total_s);
  if (!a.ompl_log.empty()) {
    if (absl::Status s = WriteOmplLogs(a, *setup, runs, total_s); !s.ok()) return Fail(s);
  }
  return 0;
}

}  // namespace
}  // namespace lcplan::plan

int main(int argc, char** argv) { return lcplan::plan::Main(argc, argv); }
